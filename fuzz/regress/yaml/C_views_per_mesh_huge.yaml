Cstages:
  rc-reconstruct:
    views_per_mesh: 2000000000
