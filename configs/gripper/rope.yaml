# A rope (0.56 m, 6 mm thick) used as a caging "gripper": a thin closed loop
# laid around the ring and pulled tight (paper §V, rope experiments).
#
# How the loop maps onto the two-finger model (see grasp/planner.hpp):
#   * palm   = the back of the loop, the straight piece of rope held by the
#              hand across the opening: rope-thick along x_p and z_p, as wide
#              as the open loop plus both sides (max_opening + 2·thickness);
#   * finger = each side of the loop (half of the rest of the rope), as thick
#              and as wide as the rope;
#   * max_opening = the loop laid open to its width (here 0.15 m);
#   * curl   = a rope bends freely: the sides may close all the way across the
#              opening (curl = max_opening);
#   * the two "fingertips" are where the sides meet behind the ring; the
#     model's fingertip gap (|tau_0 − tau_1|, which must stay below the ring's
#     extent) is the part of the loop the two-finger model leaves open —
#     the real loop is closed there, so tau_tip is just one rope thickness.
# Rope length ≈ palm.y + 2·finger.length = 0.162 + 0.4 ≈ 0.56 m. Metres.
name: rope

palm:
  x: 0.006
  y: 0.162
  z: 0.006

finger:
  length: 0.2
  width: 0.006
  thickness: 0.006
  max_opening: 0.15
  curl: 0.15

thresholds:
  tau_g: 0.005
  tau_f: 0.15
  tau_tip: 0.006
  samples_per_ring: 32
