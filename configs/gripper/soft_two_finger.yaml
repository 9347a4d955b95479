# Two-finger soft gripper (paper §IV: two silicone-rubber fingers bent by a
# cable each, driven by a linear motor; a back board as palm). The paper gives
# no dimensions: these are the defaults (= grasp::GripperModel{}).
# Loaded with grasp::loadGripper(): every key is required; unknown keys, wrong
# types and invalid values are rejected with the key's name. Metres, degrees.
#
# Hand frame: x_p = the approach (towards the ring, in the ring's local plane,
# perpendicular to its tangent), y_p = the ring's tangent (the fingers open and
# close along it), z_p = x_p × y_p (normal of the loop plane). Sizes are along
# these axes. Model: modules/grasp/include/ropecage/grasp/soft_two_finger.hpp.
type: soft_two_finger   # gripper kind: soft_two_finger | rope
name: soft_two_finger   # free text, copied to the output

palm:              # box whose front face is centred on the hand position p_g
  x: 0.03          # depth along x_p; > 0
  y: 0.10          # span along y_p; >= finger.max_opening + 2 × finger.thickness
  z: 0.04          # height along z_p; > 0

finger:            # both fingers; mounted on the palm front at y = ±(max_opening + thickness)/2
  length: 0.09     # along the finger's centre line; > 0 (limits how far behind the ring the palm may stay)
  width: 0.02      # along z_p, across the loop plane; > 0 (what must fit through a handle's hole)
  thickness: 0.01  # along y_p, in the loop plane; > 0
  max_opening: 0.08  # free space between the open fingers' inner faces; > 0
  curl: 0.05       # largest inward travel of a fingertip when fully curled; > 0
  tip_margin: 0.008  # the touching fingertips' centres this far past the ring's far side (its depth along x_p); > 0

placement:         # sampling and the stand-off search (common to every gripper kind)
  samples_per_ring: 32  # candidates per ring, evenly spaced by arc length; in [3, 1024]
  min_standoff: 0.003   # first gap tried between the ring point and the palm front; >= 0
  standoff_step: 0.004  # the gap grows by this until palm and wrist clear the object and the table; > 0
  max_standoff: 0.05    # last gap tried; >= min_standoff, at most 256 steps

reach:             # reachability (common)
  max_approach_up_deg: 10  # the approach may point at most this much upward (no grasp from below); in [-90, 90]
  wrist_radius: 0.03       # the wrist / arm: a cylinder behind the palm along -x_p; > 0
  wrist_length: 0.15       # its length; > 0

ranking:           # non-maximum suppression of accepted grasps (common)
  nms_distance: 0.01   # hand positions closer than this …; >= 0
  nms_angle_deg: 15    # … with orientations closer than this are one grasp; in [0, 180]
