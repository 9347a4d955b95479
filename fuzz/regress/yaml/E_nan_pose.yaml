Eframe_name: w
sensor_pose:
  position: [.nan, 0, 0]
  orientation: [1, 0, 0, 0]
