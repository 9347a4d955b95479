# rc-dataset: makes the bundled datasets (see datasets/README.md and datasets/make_datasets.sh).
add_executable(rc-dataset rc_dataset.cpp)
target_link_libraries(rc-dataset PRIVATE ropecage::sensing ropecage::transport ropecage::core CLI11::CLI11 spdlog::spdlog)
target_compile_options(rc-dataset PRIVATE -Wall -Wextra)

# Command-line tests: ctest --test-dir build -R rc_dataset --output-on-failure
if(ROPECAGE_BUILD_TESTS)
  find_program(ROPECAGE_BASH bash)
  if(ROPECAGE_BASH)
    foreach(case help usage_errors bad_input simulate_roundtrip bundled_reproducible)
      add_test(NAME rc_dataset.${case}
               COMMAND ${ROPECAGE_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/rc_dataset_cli.sh ${case} $<TARGET_FILE:rc-dataset>
                       ${ROPECAGE_DATA_DIR} ${CMAKE_CURRENT_BINARY_DIR}/rc_dataset/${case})
      set_tests_properties(rc_dataset.${case} PROPERTIES TIMEOUT 300 LABELS "integration;rc_dataset")
    endforeach()
  endif()
endif()
