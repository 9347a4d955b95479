E# Frame metadata of coffee_mug_1_4_186.pcd (Washington RGB-D Object Dataset
# format, from the public GitHub repository adityag6994/3D_Object_Seg_CNN),
# in ropecage's frame YAML (modules/sensing/include/ropecage/sensing/frame_yaml.hpp).
# The PCD's points are in the Kinect's own frame -- x right, y forward
# (depth), z up, camera at the origin -- fitted from the imX/imY columns:
#   x / y = (imX - 320) / 570.3,   z / y = -(imY - 240) / 570.3.
# That frame is the sensor frame of the file and its VIEWPOINT is the
# identity (PCL's convention: points in the sensor frame, VIEWPOINT its pose
# in the world), so the world frame is that same camera-centred, z-up frame
# (not table-aligned: the table is not z = 0).
frame_name: kinect
sensor_pose:
  position: [0, 0, 0]
  orientation: [1, 0, 0, 0]
