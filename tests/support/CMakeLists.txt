# Test support shared by every test binary (header-only): temporary files,
# small meshes, simulated tabletop scenes. The shell harness for the
# command-line tests is cli.sh next to this file.
add_library(ropecage_testing INTERFACE)
add_library(ropecage::testing ALIAS ropecage_testing)
target_include_directories(ropecage_testing INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ropecage_testing INTERFACE ropecage::core GTest::gtest)
