Eframe_name: w
sensor_pose:
  position: [.nan, 0, 0]
? ororieation: [1, 0, 0, 0]
