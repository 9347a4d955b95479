# fuzz/: a harness per reader and decoder (common.hpp states the contract).
#
# Every build with tests: replay_<name> (the harness + replay_main.cpp) and
# the ctest fuzz.regress.<name>, which replays regress/<name>/ (the
# reproducers of issue 13 and the inputs fuzzing found, plus good seeds).
# With -DROPECAGE_FUZZ=ON (clang): fuzz_<name>, the libFuzzer binaries
# (-fsanitize=fuzzer,address,undefined); scripts/fuzz.sh runs each for a
# bounded time (FUZZING.md).
#
# The LCM and log harnesses compile the transport sources they test
# themselves (wire.cpp, log.cpp, views.cpp need only the generated headers,
# lcm, spdlog): they build in seconds, without the geometry libraries.
# LIGHT: the harness loads no plugin, so it does not wait for them to build.
set(ROPECAGE_LCM_FUZZ_TYPES header_t pose_t depth_frame_t point_cloud_t mesh_t ring_t ring_set_t grasp_t grasp_set_t
    stage_status_t)
set(_tsrc ${PROJECT_SOURCE_DIR}/modules/transport/src)
set(_tinc ${PROJECT_SOURCE_DIR}/modules/transport/include ${PROJECT_SOURCE_DIR}/modules/sensing/include
    ${PROJECT_SOURCE_DIR}/modules/core/include)

function(ropecage_fuzz_harness name)
  cmake_parse_arguments(H "LIGHT" "" "SOURCES;LINK;DEFS;INCLUDES" ${ARGN})
  set(_targets)
  if(ROPECAGE_BUILD_TESTS)
    add_executable(replay_${name} ${H_SOURCES} replay_main.cpp)
    list(APPEND _targets replay_${name})
    add_test(NAME fuzz.regress.${name} COMMAND replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/regress/${name})
    set_tests_properties(fuzz.regress.${name} PROPERTIES TIMEOUT 120 LABELS "fuzz;regress;replay_${name}")
  endif()
  if(ROPECAGE_FUZZ)
    add_executable(fuzz_${name} ${H_SOURCES})
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    list(APPEND _targets fuzz_${name})
  endif()
  foreach(t ${_targets})
    target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${H_INCLUDES})
    target_link_libraries(${t} PRIVATE ${H_LINK})
    target_compile_definitions(${t} PRIVATE ${H_DEFS})
    target_compile_options(${t} PRIVATE -Wall -Wextra)
    if(H_LIGHT)
      set_target_properties(${t} PROPERTIES ROPECAGE_NO_PLUGINS ON)  # loads no plugin: does not wait for them
    endif()
  endforeach()
endfunction()

if(ROPECAGE_BUILD_LCM)
  foreach(type ${ROPECAGE_LCM_FUZZ_TYPES})
    ropecage_fuzz_harness(lcm_${type} LIGHT SOURCES fuzz_lcm.cpp ${_tsrc}/wire.cpp INCLUDES ${_tinc}
                          LINK ropecage_lcm_types Eigen3::Eigen DEFS ROPECAGE_FUZZ_TYPE=${type})
  endforeach()
  ropecage_fuzz_harness(log LIGHT SOURCES fuzz_log.cpp ${_tsrc}/log.cpp ${_tsrc}/views.cpp ${_tsrc}/wire.cpp
                        INCLUDES ${_tinc} LINK ropecage_lcm_types Eigen3::Eigen spdlog::spdlog)
  ropecage_fuzz_harness(yaml SOURCES fuzz_yaml.cpp LINK ropecage_stages ropecage::reconstruct ropecage::sensing)
endif()
ropecage_fuzz_harness(mesh LIGHT SOURCES fuzz_mesh.cpp LINK ropecage::core)
ropecage_fuzz_harness(pcd LIGHT SOURCES fuzz_pcd.cpp LINK ropecage::sensing)
ropecage_fuzz_harness(ply_cloud LIGHT SOURCES fuzz_ply_cloud.cpp LINK ropecage::sensing)
ropecage_fuzz_harness(depth_png LIGHT SOURCES fuzz_depth_png.cpp LINK ropecage::sensing)

# Writes the regression corpus's generated entries (make_regress.cpp says
# which reproducer each is); the files are committed, this re-makes them.
if(ROPECAGE_BUILD_LCM AND ROPECAGE_BUILD_TESTS)
  add_executable(fuzz_make_regress make_regress.cpp)
  target_link_libraries(fuzz_make_regress PRIVATE ropecage_lcm_types)
  set_target_properties(fuzz_make_regress PROPERTIES ROPECAGE_NO_PLUGINS ON)
endif()
