# reconstruct: the surface back-end interface and registry, trimming, repair,
# cut and cap, alpha-wrap fallback. The Poisson back-ends are plugins, one per
# heavy library, so loading one does not load the other's libraries:
# ropecage_pcl_poisson.so (PCL, src/pcl_poisson.cpp) and
# ropecage_open3d_poisson.so (Open3D, src/open3d_poisson.cpp). CGAL stays
# private to src/cgal_ops.cpp. The public headers need Eigen, yaml-cpp and
# ropecage only.
set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)  # see modules/sensing/CMakeLists.txt
find_package(PCL 1.13 REQUIRED COMPONENTS common io filters sample_consensus segmentation features search kdtree surface)
find_package(Open3D REQUIRED)  # its version file accepts exact versions only (0.16.1 on Debian 12)
if(Open3D_VERSION VERSION_LESS 0.16)
  message(FATAL_ERROR "ropecage needs Open3D >= 0.16 (found ${Open3D_VERSION})")
endif()

ropecage_module(reconstruct
  SOURCES src/reconstructor.cpp src/cgal_ops.cpp src/surface.cpp src/reconstruct.cpp src/config.cpp
  DEPS ropecage::sensing ropecage::core Eigen3::Eigen yaml-cpp
  PRIVATE_DEPS CGAL::CGAL
  TESTS test/test_surface.cpp test/test_backends.cpp test/test_reconstruct.cpp test/test_scenes.cpp
  TEST_DEPS ropecage::sensing ropecage::testing ropecage::rings)

# PCL 1.13's Poisson leaks a table per call; libropecage_sensing (loaded
# before libpcl_surface: libropecage_reconstruct needs it) replaces the
# leaking call, modules/sensing/src/pcl_poisson_leak.cpp.
ropecage_in_tree_plugin(ropecage_pcl_poisson SOURCES src/pcl_poisson.cpp LINK ropecage::reconstruct pcl_common pcl_surface)
ropecage_in_tree_plugin(ropecage_open3d_poisson SOURCES src/open3d_poisson.cpp LINK ropecage::reconstruct Open3D::Open3D)
