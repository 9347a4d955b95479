# An out-of-tree ropecage plugin: the "ball_pivoting" surface back-end.
# Needs nothing of the ropecage source tree: only an installed ropecage
# (cmake --install <build> --prefix <P>) and Open3D.
#
#   cmake -S examples/plugin -B build-plugin -DCMAKE_PREFIX_PATH=<P> -DCMAKE_BUILD_TYPE=Release
#   cmake --build build-plugin -j2            # -> build-plugin/ropecage_ball_pivoting.so
#   cmake --install build-plugin --prefix <Q>  # -> <Q>/lib/ropecage/plugins/ropecage_ball_pivoting.so
cmake_minimum_required(VERSION 3.16)
project(ropecage_ball_pivoting LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(ropecage 0.1 REQUIRED COMPONENTS core reconstruct)
find_package(Open3D REQUIRED)  # Debian's config accepts exact versions only: no version here

# ropecage_add_plugin (from ropecageConfig.cmake): a MODULE library without
# the "lib" prefix whose RPATH finds the ropecage libraries it was linked against.
ropecage_add_plugin(ropecage_ball_pivoting
  SOURCES ball_pivoting.cpp
  LINK ropecage::reconstruct ropecage::core Open3D::Open3D
  INSTALL_DESTINATION lib/ropecage/plugins)
