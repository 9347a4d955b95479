# Recorded datasets: simulated depth camera (CGAL AABB ray casting + Kinect
# noise), importers of real captures (PCD/PLY via PCL, 16-bit depth PNGs via
# OpenCV), LCM event-log writer/reader. Heavy headers stay in one TU each:
# CGAL in src/raycast.cpp, PCL in src/import_cloud.cpp, OpenCV in src/depth_png.cpp.
# PCL's CMake config pulls in VTK, whose VTK::mpi target fails to configure on
# Debian 12; nothing here needs VTK, so it is disabled (as in modules/cloud).
set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)
find_package(PCL 1.13 REQUIRED COMPONENTS common io)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)

ropecage_module(dataset
  SOURCES src/types.cpp src/raycast.cpp src/simulator.cpp src/lcm_log.cpp src/yaml_io.cpp src/depth_png.cpp
          src/import_cloud.cpp
  DEPS ropecage::core ropecage_lcm_types lcm Eigen3::Eigen
  PRIVATE_DEPS CGAL::CGAL yaml-cpp ${OpenCV_LIBS} ${PCL_LIBRARIES}
  TESTS test/test_simulator.cpp test/test_log.cpp test/test_importers.cpp)
target_include_directories(ropecage_dataset PRIVATE ${PCL_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
if(TARGET test_dataset)
  find_program(ROPECAGE_LCM_LOGPLAYER lcm-logplayer)
  target_compile_definitions(test_dataset PRIVATE
    ROPECAGE_LCM_LOGPLAYER="${ROPECAGE_LCM_LOGPLAYER}")
  target_link_libraries(test_dataset PRIVATE ${OpenCV_LIBS})
  target_include_directories(test_dataset PRIVATE ${OpenCV_INCLUDE_DIRS})
endif()
