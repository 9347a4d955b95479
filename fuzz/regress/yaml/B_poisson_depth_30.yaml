Bpoisson:
  backend: pcl_poisson
  depth: 30
