# transport: the LCM wrapper (Transport interface, LCM and in-memory
# implementations) and every LCM message <-> C++ conversion (meshes, rings,
# grasps, statuses: convert.cpp; views and depth frames: views.cpp; event
# logs: log.cpp). The only module that includes LCM headers. It carries
# sensing's data types without linking the sensing library (no PCL/OpenCV).
ropecage_module(transport
  SOURCES src/transport.cpp src/convert.cpp src/views.cpp src/log.cpp src/wire.cpp
  DEPS ropecage::plan ropecage::grasp ropecage::rings ropecage::core ropecage::sensing_types ropecage_lcm_types
  PRIVATE_DEPS spdlog::spdlog
  TESTS test/test_transport.cpp test/test_log.cpp
  TEST_DEPS ropecage::sensing ropecage::testing)
if(TARGET test_transport)
  find_program(ROPECAGE_LCM_LOGPLAYER lcm-logplayer)
  target_compile_definitions(test_transport PRIVATE ROPECAGE_LCM_LOGPLAYER="${ROPECAGE_LCM_LOGPLAYER}")
endif()
# The checked decoding alone (wire.cpp needs only the generated headers), so
# its test and the LCM fuzz harnesses (fuzz/) build in seconds.
if(ROPECAGE_BUILD_TESTS)
  add_executable(test_wire test/test_wire.cpp src/wire.cpp)
  target_include_directories(test_wire PRIVATE include)
  target_link_libraries(test_wire PRIVATE ropecage_lcm_types GTest::gtest GTest::gtest_main)
  target_compile_options(test_wire PRIVATE -Wall -Wextra)
  set_target_properties(test_wire PROPERTIES ROPECAGE_NO_PLUGINS ON)
  gtest_discover_tests(test_wire DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS test_wire)
endif()
