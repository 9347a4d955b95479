# grasp: gripper models, Algorithm 1 (Kwok et al., ICRA 2016), collision, ranking.
# Two plugin families: the collision checker (in-tree "fcl":
# ropecage_fcl_checker.so, the only code that links FCL) and the gripper
# kinds (in-tree "soft_two_finger" and "rope": ropecage_grippers.so registers
# the kinds this library implements).
find_package(fcl 0.7 REQUIRED)
set_target_properties(fcl PROPERTIES IMPORTED_GLOBAL TRUE)  # the test uses FCL directly as a reference

ropecage_module(grasp
  SOURCES src/gripper.cpp src/soft_two_finger.cpp src/rope.cpp src/frame.cpp src/section.cpp src/collision.cpp
          src/planner.cpp
  DEPS ropecage::rings ropecage::core yaml-cpp
  PRIVATE_DEPS
  TESTS test/test_gripper.cpp test/test_frame.cpp test/test_section.cpp test/test_planner.cpp
  TEST_DEPS fcl)
if(TARGET test_grasp)
  target_compile_definitions(test_grasp PRIVATE ROPECAGE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs")
endif()

ropecage_in_tree_plugin(ropecage_fcl_checker SOURCES src/fcl_checker.cpp LINK ropecage::grasp fcl)
ropecage_in_tree_plugin(ropecage_grippers SOURCES src/grippers_plugin.cpp LINK ropecage::grasp)
