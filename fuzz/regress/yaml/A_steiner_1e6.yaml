Afield:
  method: steiner
  steiner_points: 1000000
