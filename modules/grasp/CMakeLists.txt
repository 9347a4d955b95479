# grasp: gripper model, Algorithm 1 (Kwok et al., ICRA 2016), FCL collision, ranking.
# FCL stays private to src/fcl_checker.cpp (no public header includes it).
find_package(fcl 0.7 REQUIRED)
# Visible to bench/ and the test too (a static library's private deps are linked by its users).
set_target_properties(fcl PROPERTIES IMPORTED_GLOBAL TRUE)

ropecage_module(grasp
  SOURCES src/gripper.cpp src/soft_two_finger.cpp src/rope.cpp src/frame.cpp src/section.cpp src/collision.cpp
          src/fcl_checker.cpp src/planner.cpp
  DEPS ropecage::rings ropecage::core
  PRIVATE_DEPS fcl yaml-cpp
  TESTS test/test_gripper.cpp test/test_frame.cpp test/test_section.cpp test/test_planner.cpp
  TEST_DEPS fcl)
if(TARGET test_grasp)
  target_compile_definitions(test_grasp PRIVATE ROPECAGE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs")
endif()
