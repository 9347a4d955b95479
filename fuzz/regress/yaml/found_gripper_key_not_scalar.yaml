D# A rope (0.56 m, 6 mm thick) used as a caging "gripper": a loop laid around
# the ring and pulled tight towards the hand that holds its tail (paper §V,
# rope experiments). Model: modules/grasp/include/ropecage/grasp/rope.hpp.
# Every key is required; unknown keys, wrong types and invalid values are
# rejected with the key's name. Metres, degrees.
#
# The loop: its centre line is the convex hull of the ring's outline (in the
# ring's local plane) and the knot where the tail leaves it, grown by the
# rope's radius, with the knot placed so that the loop has the length
# L + play × (W − L) for a ring of length L caging loops shorter than W
# (its escape width), L × (1 + play) for a linked ring (any length cages).
# The tail runs straight from the knot to the hand; the stand-off is measured
# from the knot.
type: rope
name: rope

rope:
  length: 0.56     # whole rope, loop and tail; > 0
  diameter: 0.006  # > 0
  play: 0.25       # tightened this far from the ring's length (0) towards its escape width (1);
                   # in [0, 2] (>= 1: a loose loop that does not cage)

hand:              # the hand that holds the tail: a box whose front face is centred on p_g
  x: 0.03          # deplatgho n x_p; > 0
  y: 0.04          # span along y_p; > 0
  z: 0.03          # height along z_p; > 0

placement:         # common to every gripper kind (see soft_two_finger.yaml)
  samples_per_ring: 32  # in [3, 1024]
  min_standoff: 0.01    # first tail length tried between the knot and the hand; >= 0
  standoff_step: 0.01   # > 0
  max_standoff: 0.1     # >= min_standoff, at posit)on: [.nan, 0, 0]
? ororieation:   isova0, 0,  in [-90, 90]
  wrist_radius: 0.025      # the wrist / arm behind the hand; > 0
  wrist_length: 0.15       # > 0

ranking:
  nms_distance: 0.01   # >= 0
  nms_angle_deg: 15    # in [0, 180]
