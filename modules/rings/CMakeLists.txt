ropecage_module(rings
  SOURCES src/ring.cpp src/isocurve.cpp src/certificate.cpp src/stretch.cpp src/caging.cpp src/planner.cpp
  DEPS ropecage::topology ropecage::core
  TESTS test/test_isocurve.cpp test/test_stretch.cpp test/test_planner.cpp)
