ropecage_module(rings
  SOURCES src/ring.cpp src/isocurve.cpp src/certificate.cpp src/stretch.cpp src/caging.cpp src/linking.cpp
          src/stability.cpp src/simplify.cpp src/schedule.cpp src/cages.cpp src/explore.cpp src/planner.cpp src/parallel.cpp
  DEPS ropecage::topology ropecage::core Threads::Threads
  TESTS test/test_isocurve.cpp test/test_stretch.cpp test/test_linking.cpp test/test_stability.cpp test/test_simplify.cpp test/test_planner.cpp
        test/test_parallel.cpp)
