include(CGAL_Eigen3_support)

# CGAL stays private to the few translation units that need it (io, repair):
# they are the slow ones to compile. yaml-cpp is public: the registries hand
# each back-end factory its YAML options node (registry.hpp).
ropecage_module(core
  SOURCES src/mesh.cpp src/io.cpp src/validate.cpp src/repair.cpp src/shapes.cpp src/log.cpp src/direction.cpp src/plugin.cpp
  DEPS Eigen3::Eigen spdlog::spdlog yaml-cpp
  PRIVATE_DEPS CGAL::CGAL CGAL::Eigen3_support ${CMAKE_DL_LIBS}
  TESTS test/test_mesh.cpp test/test_io.cpp test/test_validate.cpp test/test_repair.cpp test/test_shapes.cpp
        test/test_registry.cpp test/test_plugin.cpp
  TEST_DEPS ropecage::testing)

if(TARGET test_core)
  # Plugins built for test_plugin.cpp (not installed): a "shape" registry in a
  # small shared library both the test and the plugins link, a good plugin,
  # one that clashes with it, one built for another API version, and two that
  # lack the entry points.
  set(_tp ${CMAKE_CURRENT_BINARY_DIR}/test_plugins)
  add_library(ropecage_test_shapes SHARED test/plugins/shapes.cpp)
  target_include_directories(ropecage_test_shapes PUBLIC test/plugins)
  target_link_libraries(ropecage_test_shapes PUBLIC ropecage::core)
  ropecage_add_plugin(test_shapes_plugin SOURCES test/plugins/shapes_plugin.cpp LINK ropecage_test_shapes
                      OUTPUT_DIRECTORY ${_tp}/good)
  ropecage_add_plugin(test_clash_plugin SOURCES test/plugins/clash_plugin.cpp LINK ropecage_test_shapes
                      OUTPUT_DIRECTORY ${_tp}/bad)
  ropecage_add_plugin(test_future_plugin SOURCES test/plugins/future_plugin.cpp LINK ropecage_test_shapes
                      OUTPUT_DIRECTORY ${_tp}/bad)
  ropecage_add_plugin(test_no_symbols_plugin SOURCES test/plugins/no_symbols_plugin.cpp OUTPUT_DIRECTORY ${_tp}/bad)
  ropecage_add_plugin(test_no_register_plugin SOURCES test/plugins/no_register_plugin.cpp LINK ropecage::core
                      OUTPUT_DIRECTORY ${_tp}/bad)
  target_link_libraries(test_core PRIVATE ropecage_test_shapes)
  target_compile_definitions(test_core PRIVATE ROPECAGE_TEST_PLUGIN_DIR="${_tp}")
  add_dependencies(test_core test_shapes_plugin test_clash_plugin test_future_plugin test_no_symbols_plugin
                   test_no_register_plugin)
endif()
