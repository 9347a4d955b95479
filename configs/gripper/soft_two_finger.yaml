# Two-finger soft gripper (paper §IV: two silicone-rubber fingers bent by a
# cable each, driven by a linear motor; a back board as palm). The paper gives
# no dimensions: these are the defaults (= grasp::GripperModel{}).
# Loaded with grasp::loadGripper(): every key is required, unknown keys, wrong
# types and invalid values are rejected with the key's name. Metres.
#
# Hand frame (Algorithm 1): x_p = the ring's inward normal at the sample (the
# approach direction), y_p along the ring (the fingers open and close along
# it), z_p = x_p × y_p (across the ring). Sizes are along these axes.
name: soft_two_finger

palm:              # box whose front face is centred on the hand position p_g = p_r − tau_g·x_p
  x: 0.03          # depth along x_p; > 0
  y: 0.10          # span along y_p; > 0
  z: 0.04          # height along z_p; > 0

finger:            # both fingers; mounted on the palm front at y = ±(max_opening + thickness)/2
  length: 0.09     # along the finger's centre line; > thresholds.tau_f
  width: 0.02      # along z_p; > 0
  thickness: 0.01  # along y_p (in the finger plane); > 0
  max_opening: 0.08  # free space between the open (straight) fingers' inner faces; > 0
  curl: 0.05       # largest inward travel of a fingertip when the finger is fully curled; > 0

thresholds:        # Algorithm 1
  tau_g: 0.005     # gap between hand and ring; > 0
  tau_f: 0.06      # fingertip depth past the ring point along x_p; > 0 and < finger.length
  tau_tip: 0.005   # fingertips close this far inside the ring's extent along y_p; > 0
  samples_per_ring: 32  # samples per ring, evenly spaced by arc length; >= 3
