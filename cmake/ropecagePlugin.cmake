# ropecage_add_plugin(NAME SOURCES src... [LINK targets...] [OUTPUT_DIRECTORY dir] [INSTALL_DESTINATION dir])
#
# Builds a ropecage plugin: a MODULE library (no "lib" prefix: NAME.so) that
# exports ropecage_plugin_api_version() and ropecage_register_plugin() (write
# both with the ROPECAGE_PLUGIN macro of ropecage/core/plugin.hpp). It links
# the ropecage libraries it registers into (e.g. ropecage::reconstruct) and
# finds them at run time through its RPATH: $ORIGIN/../.. (the plugins
# directory <prefix>/lib/ropecage/plugins is two levels below <prefix>/lib),
# plus the directories of the libraries it was linked against.
#
# Used for the in-tree back-ends and installed with ropecageConfig.cmake, so an
# out-of-tree plugin is built the same way after find_package(ropecage).
include_guard(GLOBAL)

function(ropecage_add_plugin name)
  cmake_parse_arguments(P "" "OUTPUT_DIRECTORY;INSTALL_DESTINATION" "SOURCES;LINK" ${ARGN})
  if(NOT P_SOURCES)
    message(FATAL_ERROR "ropecage_add_plugin(${name}): no SOURCES")
  endif()
  add_library(${name} MODULE ${P_SOURCES})
  target_link_libraries(${name} PRIVATE ${P_LINK})
  set_target_properties(${name} PROPERTIES
    PREFIX ""
    POSITION_INDEPENDENT_CODE ON
    INSTALL_RPATH "$ORIGIN/../.."
    INSTALL_RPATH_USE_LINK_PATH ON)
  if(P_OUTPUT_DIRECTORY)
    set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${P_OUTPUT_DIRECTORY}")
  endif()
  if(P_INSTALL_DESTINATION)
    install(TARGETS ${name} LIBRARY DESTINATION "${P_INSTALL_DESTINATION}")
  endif()
endfunction()
