Bnormals:
  k: 100000000
