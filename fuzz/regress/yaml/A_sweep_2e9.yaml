Acaging:
  sweep_levels: 2000000000
