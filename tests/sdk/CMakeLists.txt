# The installed SDK, as an out-of-tree plugin author uses it (issue 9):
# stage `cmake --install` of this build into build/tests/sdk/stage, build
# examples/plugin against it with find_package(ropecage) (Release, -j2), and
# select its back-end by config in the installed rc-plan on a real Kinect
# view: once through the config's `plugins:` list, once through
# ROPECAGE_PLUGIN_PATH. Checks the back-end's name and a closed mesh in
# result.json. Run it with
#   ctest --test-dir build -R sdk --output-on-failure
find_program(ROPECAGE_BASH bash)
if(NOT ROPECAGE_BASH)
  return()
endif()
add_test(NAME sdk.out_of_tree_plugin
         COMMAND ${ROPECAGE_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree_plugin.sh
                 ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work ${CMAKE_COMMAND}
                 ${CMAKE_GENERATOR})
# Heavy on the disk and the compiler for a short while; the rest of the suite can run beside it.
set_tests_properties(sdk.out_of_tree_plugin PROPERTIES TIMEOUT 900 LABELS "integration;sdk"
                     PASS_REGULAR_EXPRESSION "sdk: out-of-tree plugin OK")
