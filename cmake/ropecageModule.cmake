# In-tree build helpers (not installed).
#
# ropecage_module(NAME SOURCES ... DEPS ... PRIVATE_DEPS ... TESTS ... TEST_DEPS ...)
#   One shared library per concern, libropecage_NAME.so in build/lib/ (SONAME
#   libropecage_NAME.so.MAJOR.MINOR), with include/ropecage/NAME/, src/, test/
#   (one gtest binary per module). Its headers and the library are installed
#   and exported as ropecage::NAME (ropecageConfig.cmake).
#
# ropecage_in_tree_plugin(NAME SOURCES ... LINK ...)
#   A back-end plugin in build/lib/ropecage/plugins/ (installed into
#   <prefix>/lib/ropecage/plugins/), where core::Registry finds it by name.
include_guard(GLOBAL)
include(${CMAKE_CURRENT_LIST_DIR}/ropecagePlugin.cmake)

set_property(GLOBAL PROPERTY ROPECAGE_EXPORTED_MODULES "")
# Every in-tree plugin; every test and executable depends on it, so
# `cmake --build build --target test_rings` builds the plugins it loads.
# Every test carries the label of its binary (ctest -L '^test_rings$').
add_custom_target(ropecage_plugins)

function(ropecage_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS;PRIVATE_DEPS;TESTS;TEST_DEPS" ${ARGN})
  add_library(ropecage_${name} SHARED ${M_SOURCES})
  add_library(ropecage::${name} ALIAS ropecage_${name})
  set_target_properties(ropecage_${name} PROPERTIES
    EXPORT_NAME ${name}
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
    INSTALL_RPATH "$ORIGIN")
  target_include_directories(ropecage_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(ropecage_${name} PUBLIC ${M_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  target_compile_options(ropecage_${name} PRIVATE -Wall -Wextra)
  install(TARGETS ropecage_${name} EXPORT ropecageTargets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include)
    install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
  set_property(GLOBAL APPEND PROPERTY ROPECAGE_EXPORTED_MODULES ${name})
  if(ROPECAGE_BUILD_TESTS AND M_TESTS)
    add_executable(test_${name} ${M_TESTS})
    target_link_libraries(test_${name} PRIVATE ropecage_${name} ${M_TEST_DEPS} GTest::gtest GTest::gtest_main)
    target_compile_definitions(test_${name} PRIVATE ROPECAGE_DATA_DIR="${ROPECAGE_DATA_DIR}")
    gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS test_${name})
  endif()
endfunction()

# Makes every executable target defined under `dir` (recursively) depend on
# ropecage_plugins (called once, at the end of the top-level CMakeLists.txt).
# ROPECAGE_PLUGIN_DEPS=OFF drops these dependencies: a build of chosen test
# targets must then name the plugins they load (scripts/sanitize.sh does, so its
# CI set does not compile the PCL/Open3D back-ends it never loads).
option(ROPECAGE_PLUGIN_DEPS "Every executable and test depends on every in-tree plugin" ON)
function(ropecage_executables_need_plugins dir)
  if(NOT ROPECAGE_PLUGIN_DEPS)
    return()
  endif()
  get_property(_targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(_t ${_targets})
    get_target_property(_type ${_t} TYPE)
    get_target_property(_no_plugins ${_t} ROPECAGE_NO_PLUGINS)
    if(_type STREQUAL "EXECUTABLE" AND NOT _no_plugins)  # ROPECAGE_NO_PLUGINS: loads none (fuzz/, test_wire)
      add_dependencies(${_t} ropecage_plugins)
    endif()
  endforeach()
  get_property(_subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(_d ${_subdirs})
    ropecage_executables_need_plugins(${_d})
  endforeach()
endfunction()

function(ropecage_in_tree_plugin name)
  ropecage_add_plugin(${name} ${ARGN}
    OUTPUT_DIRECTORY ${ROPECAGE_PLUGIN_OUTPUT_DIR}
    INSTALL_DESTINATION ${ROPECAGE_INSTALL_PLUGINDIR})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  add_dependencies(ropecage_plugins ${name})
  set_property(GLOBAL APPEND PROPERTY ROPECAGE_IN_TREE_PLUGINS ${name})
endfunction()
