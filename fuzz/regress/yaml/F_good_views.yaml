F# A views file (rc-plan --views): one entry per PLY/PNG view.
views:
  - file: side.ply
    sensor_pose: {position: [0.6, 0, 0.3], orientation: [0.5, -0.5, 0.5, -0.5]}
  - file: top.png
    sensor_pose: {position: [0, 0, 0.8], orientation: [0, 1, 0, 0]}
    width: 640
    height: 480
    fx: 525
    fy: 525
    cx: 319.5
    cy: 239.5
    depth_scale: 0.001
