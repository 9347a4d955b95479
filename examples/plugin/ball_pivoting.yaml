# configs/reconstruct.yaml for the ball_pivoting back-end of this example:
# only what differs from the defaults. `plugins:` lists plugin files relative
# to this file (here: the example built into ./build); the back-end's own
# options sit beside `backend:` and are checked by its factory.
plugins: [build/ropecage_ball_pivoting.so]
poisson:
  backend: ball_pivoting
  radii: [1.5, 2.5, 4.0]   # ball radii, multiples of the mean point spacing; ascending; 1 to 8 in (0, 100]
  close: true              # core::repairMesh right after pivoting
