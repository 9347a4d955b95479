# Sensor pose of coffee_mug_1_4_186.pcd (Washington RGB-D Object Dataset format,
# from the public GitHub repository adityag6994/3D_Object_Seg_CNN).
# The PCD's VIEWPOINT is the identity, but its points are not in the optical
# frame: they are in the Kinect's own frame with x right, y forward (depth) and
# z up, camera at the origin -- fitted from the imX/imY columns:
#   x / y = (imX - 320) / 570.3,   z / y = -(imY - 240) / 570.3.
# The optical frame (z forward, x right, y down) is that frame rotated by
# -90 degrees about x: quaternion (w, x, y, z) = (cos 45°, -sin 45°, 0, 0).
# The frame is camera-centred, not table-aligned (the table is not z = 0).
frame_name: kinect
sensor_pose:
  position: [0, 0, 0]
  orientation: [0.70710678118654757, -0.70710678118654757, 0, 0]
