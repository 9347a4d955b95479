# The executables, each linking only what its stage needs:
#   rc-plan          plan (+ the views front end, for depth-camera views)
#   rc-rings, rc-grasp, rc-collect   plan + transport: no PCL, Open3D, VTK or OpenCV
#   rc-reconstruct   + reconstruct, sensing
#   rc-source        sensing + transport
#   rc-launch        yaml-cpp only
# Stage logic lives in libraries (socket-free, unit-tested with the
# in-memory transport).

# rc-plan's views front end (views or an LCM log -> a closed mesh): a plugin,
# so rc-plan on a mesh never loads PCL, Open3D, OpenCV or LCM.
if(ROPECAGE_BUILD_LCM)
  ropecage_in_tree_plugin(ropecage_views_frontend SOURCES src/views_frontend.cpp
                          LINK ropecage::plan ropecage::reconstruct ropecage::sensing ropecage::transport spdlog::spdlog)
endif()

add_executable(rc-plan rc_plan.cpp)
target_link_libraries(rc-plan PRIVATE ropecage::plan ropecage::report CLI11::CLI11 spdlog::spdlog)

if(ROPECAGE_BUILD_LCM)
  # Every stage: configuration, the one-status-per-input base, the ring and grasp stages, main().
  add_library(ropecage_stages src/config.cpp src/stage.cpp src/rings_stage.cpp src/grasp_stage.cpp src/stage_main.cpp)
  target_include_directories(ropecage_stages PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(ropecage_stages PUBLIC ropecage::plan ropecage::transport PRIVATE yaml-cpp CLI11::CLI11 spdlog::spdlog)
  target_compile_options(ropecage_stages PRIVATE -Wall -Wextra)
  if(ROPECAGE_TEST_HOOKS)
    set_source_files_properties(src/stage_main.cpp PROPERTIES COMPILE_DEFINITIONS ROPECAGE_TEST_HOOKS=1)
  endif()

  # The reconstruction stage (PCL, Open3D, OpenCV): rc-reconstruct only.
  add_library(ropecage_reconstruct_stage src/reconstruct_stage.cpp)
  target_link_libraries(ropecage_reconstruct_stage PUBLIC ropecage_stages ropecage::reconstruct ropecage::sensing
                        PRIVATE spdlog::spdlog)
  target_compile_options(ropecage_reconstruct_stage PRIVATE -Wall -Wextra)


  add_executable(rc-rings rc_rings.cpp)
  target_link_libraries(rc-rings PRIVATE ropecage_stages)

  add_executable(rc-grasp rc_grasp.cpp)
  target_link_libraries(rc-grasp PRIVATE ropecage_stages)

  add_executable(rc-reconstruct rc_reconstruct.cpp)
  target_link_libraries(rc-reconstruct PRIVATE ropecage_reconstruct_stage)

  add_executable(rc-source rc_source.cpp)
  target_link_libraries(rc-source PRIVATE ropecage_stages ropecage::sensing CLI11::CLI11 spdlog::spdlog)

  add_executable(rc-collect rc_collect.cpp)
  target_link_libraries(rc-collect PRIVATE ropecage_stages ropecage::report CLI11::CLI11)

  add_executable(rc-launch rc_launch.cpp)
  target_link_libraries(rc-launch PRIVATE CLI11::CLI11 yaml-cpp)

  if(ROPECAGE_BUILD_TESTS)
    add_executable(test_pipeline test/test_stages.cpp)
    target_link_libraries(test_pipeline PRIVATE ropecage_reconstruct_stage ropecage::testing GTest::gtest GTest::gtest_main)
    target_compile_definitions(test_pipeline PRIVATE ROPECAGE_DATA_DIR="${ROPECAGE_DATA_DIR}")
    gtest_discover_tests(test_pipeline DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS test_pipeline)
  endif()
endif()
