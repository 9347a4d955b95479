# The LCM pipeline: URL, channel names and per-stage settings. Read by rc-launch
# and by every stage (--config configs/pipeline.yaml).
#
# lcm_url: "" uses LCM_DEFAULT_URL (or LCM's default udpm://239.255.76.67:7667?ttl=0).
# ttl=0 keeps every packet on this host; to run one stage per machine on a LAN,
# use ttl=1 on every host (same group and port) — multicast then reaches them all.
# recv_buf_size: a 4 MB socket buffer, so large messages (meshes, grasp sets of
# a thousand candidates) are not dropped in bursts (capped by net.core.rmem_max).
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
    views_per_mesh: 1        # views fused into one mesh; 1 = every view on its own
    up: z                    # an up override: constrains the support-plane search and lets an object-only crop
                             #   (no plane: the bundled Kinect mug) through with the ground at its lowest point.
                             #   Leave it out for whole scenes: up is then the support plane's normal
                             #   (configs/pipeline_scene.yaml).
  rc-rings:
    config: rings.yaml       # planner options (relative to this file)
  rc-grasp:
    gripper: gripper/soft_two_finger.yaml   # or gripper/rope.yaml
