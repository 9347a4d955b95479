# The LCM pipeline for a 16-view simulated log with the rope as the gripper
# (scripts/run-pipeline.sh replays datasets/logs/sim_spool.lcmlog with it: the
# spool's neck is a waist, a length cage for a tightened rope loop, which the
# soft two-finger gripper cannot hold). Otherwise as pipeline_multiview.yaml.
lcm_url: "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304"
channels:
  cloud: ROPECAGE_CLOUD      # point_cloud_t: rc-source -> rc-reconstruct
  depth: ROPECAGE_DEPTH      # depth_frame_t: recorded / simulated frames
  mesh: ROPECAGE_MESH        # mesh_t: rc-reconstruct -> rc-rings
  rings: ROPECAGE_RINGS      # ring_set_t: rc-rings -> rc-grasp
  grasps: ROPECAGE_GRASPS    # grasp_set_t: rc-grasp -> consumers
  status: ROPECAGE_STATUS    # stage_status_t: every stage, one per input seq
stages:
  rc-reconstruct:
    config: reconstruct.yaml # cloud processing, Poisson back-end, repair (relative to this file)
    views_per_mesh: 16       # the bundled simulated logs hold 16 views of one object
    up: z                    # up when no support plane is found
  rc-rings:
    config: rings.yaml       # planner options (relative to this file)
  rc-grasp:
    gripper: gripper/rope.yaml
