ropecage_module(topology
  SOURCES src/field.cpp src/critical.cpp src/homology.cpp
  DEPS ropecage::core
  TESTS test/test_field.cpp test/test_critical.cpp test/test_homology.cpp)
