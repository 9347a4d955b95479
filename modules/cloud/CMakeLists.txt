# cloud: views (PCD/PLY through PCL, depth PNGs through OpenCV), filtering,
# support plane, clustering, normals; and a simulated depth camera.
# PCL stays private to src/pcl_cloud.cpp and OpenCV to src/depth.cpp (slow to
# compile); the public headers only need Eigen.
#
# PCL's CMake config pulls in VTK, whose VTK::mpi target fails to configure on
# Debian 12; nothing here needs VTK (no visualization), so it is disabled.
set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)
find_package(PCL 1.13 REQUIRED COMPONENTS common io filters sample_consensus segmentation features search kdtree surface)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs rgbd)
find_package(OpenMP)

ropecage_module(cloud
  SOURCES src/pcl_cloud.cpp src/depth.cpp src/views.cpp src/simulate.cpp
  DEPS ropecage::core Eigen3::Eigen
  PRIVATE_DEPS ${PCL_LIBRARIES} ${OpenCV_LIBS} yaml-cpp
  TESTS test/test_io.cpp test/test_process.cpp test/test_simulate.cpp)
if(OpenMP_CXX_FOUND)
  target_link_libraries(ropecage_cloud PRIVATE OpenMP::OpenMP_CXX)
endif()
