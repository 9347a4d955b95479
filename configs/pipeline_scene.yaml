# The LCM pipeline for whole scenes (issue 10): as configs/pipeline.yaml, but
# without an up override, so up comes from the support plane of each frame and
# every object on it gets its own mesh_t (object_id, num_objects), ring set and
# grasp set. The bundled real frame datasets/logs/milk_scene.lcmlog replays
# through it (scripts/run-pipeline.sh).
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
  rc-rings:
    config: rings.yaml       # planner options (relative to this file)
  rc-grasp:
    gripper: gripper/soft_two_finger.yaml   # or gripper/rope.yaml
