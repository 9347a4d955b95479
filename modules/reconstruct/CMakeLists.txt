# reconstruct: Poisson back-ends behind one interface (pcl_poisson,
# open3d_poisson), trimming, repair, cut and cap, alpha-wrap fallback.
# Each heavy library stays private to one translation unit: PCL to
# src/pcl_poisson.cpp, Open3D to src/open3d_poisson.cpp, CGAL to
# src/cgal_ops.cpp. The public headers need Eigen and ropecage only.
set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)  # see modules/sensing/CMakeLists.txt
find_package(PCL 1.13 REQUIRED COMPONENTS common io filters sample_consensus segmentation features search kdtree surface)
find_package(Open3D REQUIRED)  # its version file accepts exact versions only (0.16.1 on Debian 12)
if(Open3D_VERSION VERSION_LESS 0.16)
  message(FATAL_ERROR "ropecage needs Open3D >= 0.16 (found ${Open3D_VERSION})")
endif()

ropecage_module(reconstruct
  SOURCES src/reconstructor.cpp src/pcl_poisson.cpp src/open3d_poisson.cpp src/cgal_ops.cpp src/surface.cpp
          src/reconstruct.cpp src/config.cpp
  DEPS ropecage::sensing ropecage::core Eigen3::Eigen
  PRIVATE_DEPS pcl_common pcl_surface Open3D::Open3D CGAL::CGAL yaml-cpp
  TESTS test/test_surface.cpp test/test_backends.cpp test/test_reconstruct.cpp
  TEST_DEPS ropecage::sensing ropecage::testing)
