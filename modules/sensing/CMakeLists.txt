# sensing: views and depth frames (header-only types, view.hpp), their files
# (PCD/PLY through PCL, 16-bit depth PNGs through OpenCV, the frame YAML),
# the back-projection (OpenCV rgbd), the simulated Kinect (CGAL AABB ray
# casting), and the tabletop recipe (PCL filters, support plane, clusters,
# normals). Each heavy library stays private to the translation units that
# need it: PCL io in src/pcl_io.cpp, PCL filters/segmentation/features in
# src/tabletop.cpp, OpenCV imgcodecs in src/depth_png.cpp, OpenCV rgbd in
# src/backproject.cpp, CGAL in src/raycast.cpp.
#
# PCL's CMake config pulls in VTK, whose VTK::mpi target fails to configure on
# Debian 12; nothing here needs VTK (no visualization), so it is disabled.
set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)
find_package(PCL 1.13 REQUIRED COMPONENTS common io filters sample_consensus segmentation features search kdtree surface)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs rgbd)
find_package(OpenMP)

# The data types alone (no library to link): for modules that carry views
# without processing them (transport).
add_library(ropecage_sensing_types INTERFACE)
add_library(ropecage::sensing_types ALIAS ropecage_sensing_types)
target_include_directories(ropecage_sensing_types INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ropecage_sensing_types INTERFACE ropecage::core Eigen3::Eigen)
set_target_properties(ropecage_sensing_types PROPERTIES EXPORT_NAME sensing_types)
install(TARGETS ropecage_sensing_types EXPORT ropecageTargets)

ropecage_module(sensing
  SOURCES src/backproject.cpp src/depth_png.cpp src/frame_yaml.cpp src/pcl_io.cpp src/views.cpp src/raycast.cpp
          src/simulator.cpp src/tabletop.cpp src/pcl_poisson_leak.cpp
  DEPS ropecage::sensing_types ropecage::core Eigen3::Eigen
  PRIVATE_DEPS ${PCL_LIBRARIES} ${OpenCV_LIBS} CGAL::CGAL yaml-cpp
  TESTS test/test_files.cpp test/test_simulator.cpp test/test_tabletop.cpp
  TEST_DEPS ropecage::testing)
target_include_directories(ropecage_sensing PRIVATE ${PCL_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
if(OpenMP_CXX_FOUND)
  target_link_libraries(ropecage_sensing PRIVATE OpenMP::OpenMP_CXX)
endif()
if(TARGET test_sensing)
  # test_files writes odd PNGs (8-bit, 3 channels) with OpenCV itself.
  target_include_directories(test_sensing PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(test_sensing PRIVATE ${OpenCV_LIBS})
endif()
