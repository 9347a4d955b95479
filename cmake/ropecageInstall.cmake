# cmake --install build --prefix P: the SDK. Public headers (include/ropecage/),
# the shared libraries (lib/libropecage_*.so), the in-tree plugins
# (lib/ropecage/plugins/), the executables (bin/), the shipped configs
# (share/ropecage/configs/) and lib/cmake/ropecage/ropecageConfig.cmake with
# one ropecage::<module> target per module and ropecage_add_plugin().
include(CMakePackageConfigHelpers)

get_property(_rc_modules GLOBAL PROPERTY ROPECAGE_EXPORTED_MODULES)
get_property(_rc_plugins GLOBAL PROPERTY ROPECAGE_IN_TREE_PLUGINS)

install(EXPORT ropecageTargets NAMESPACE ropecage:: DESTINATION ${ROPECAGE_INSTALL_CMAKEDIR})
set(ROPECAGE_CONFIG_MODULES "${_rc_modules}")
set(ROPECAGE_CONFIG_PLUGINS "${_rc_plugins}")
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/ropecageConfig.cmake.in
  ${PROJECT_BINARY_DIR}/ropecageConfig.cmake
  INSTALL_DESTINATION ${ROPECAGE_INSTALL_CMAKEDIR}
  PATH_VARS CMAKE_INSTALL_INCLUDEDIR CMAKE_INSTALL_LIBDIR ROPECAGE_INSTALL_PLUGINDIR)
# 0.x: minor versions may break the API (and the plugin API version says so).
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ropecageConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ropecageConfig.cmake ${PROJECT_BINARY_DIR}/ropecageConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/ropecagePlugin.cmake
        DESTINATION ${ROPECAGE_INSTALL_CMAKEDIR})

# Executables (their RPATH $ORIGIN/../lib finds the libraries, and the
# loader finds the plugins next to libropecage_core.so).
foreach(_rc_exe rc-plan rc-reconstruct rc-rings rc-grasp rc-source rc-collect rc-launch rc-dataset)
  if(TARGET ${_rc_exe})
    install(TARGETS ${_rc_exe} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ropecage/configs)
