# Offline planner library (configs and result files) and the executables.
add_library(ropecage_planio src/plan_io.cpp)
target_include_directories(ropecage_planio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ropecage_planio PUBLIC ropecage::reconstruct ropecage::cloud ropecage::grasp ropecage::rings ropecage::core nlohmann_json::nlohmann_json
                      PRIVATE yaml-cpp)
target_compile_options(ropecage_planio PRIVATE -Wall -Wextra)

add_executable(rc-plan rc_plan.cpp)
target_link_libraries(rc-plan PRIVATE ropecage_planio ropecage::report CLI11::CLI11 spdlog::spdlog)

if(ROPECAGE_BUILD_LCM)
  # Stage logic (socket-free, unit-tested with the in-memory transport) and the stage executables.
  add_library(ropecage_stages src/stages.cpp src/stage_main.cpp)
  target_include_directories(ropecage_stages PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(ropecage_stages PUBLIC ropecage_planio ropecage::transport ropecage::grasp ropecage::reconstruct PRIVATE ropecage::dataset yaml-cpp CLI11::CLI11)
  target_compile_options(ropecage_stages PRIVATE -Wall -Wextra)

  add_executable(rc-rings rc_rings.cpp)
  target_link_libraries(rc-rings PRIVATE ropecage_stages CLI11::CLI11 spdlog::spdlog)

  # rc-plan --log: views straight from a recorded LCM log, converted like rc-reconstruct does.
  target_link_libraries(rc-plan PRIVATE ropecage_stages)
  target_compile_definitions(rc-plan PRIVATE ROPECAGE_HAVE_LCM=1)

  add_executable(rc-reconstruct rc_reconstruct.cpp)
  target_link_libraries(rc-reconstruct PRIVATE ropecage_stages)

  add_executable(rc-grasp rc_grasp.cpp)
  target_link_libraries(rc-grasp PRIVATE ropecage_stages CLI11::CLI11 spdlog::spdlog)

  add_executable(rc-source rc_source.cpp)
  target_link_libraries(rc-source PRIVATE ropecage_stages ropecage::dataset CLI11::CLI11 spdlog::spdlog)

  add_executable(rc-collect rc_collect.cpp)
  target_link_libraries(rc-collect PRIVATE ropecage_stages ropecage::report CLI11::CLI11)

  add_executable(rc-launch rc_launch.cpp)
  target_link_libraries(rc-launch PRIVATE CLI11::CLI11 yaml-cpp)

  if(ROPECAGE_BUILD_TESTS)
    add_executable(test_pipeline test/test_stages.cpp)
    target_link_libraries(test_pipeline PRIVATE ropecage_stages GTest::gtest GTest::gtest_main)
    target_compile_definitions(test_pipeline PRIVATE ROPECAGE_DATA_DIR="${ROPECAGE_DATA_DIR}")
    gtest_discover_tests(test_pipeline DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endif()
