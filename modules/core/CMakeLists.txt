include(CGAL_Eigen3_support)

# CGAL stays private to the few translation units that need it (io, repair):
# they are the slow ones to compile.
ropecage_module(core
  SOURCES src/mesh.cpp src/io.cpp src/validate.cpp src/repair.cpp src/shapes.cpp src/log.cpp src/direction.cpp
  DEPS Eigen3::Eigen spdlog::spdlog
  PRIVATE_DEPS CGAL::CGAL CGAL::Eigen3_support
  TESTS test/test_mesh.cpp test/test_io.cpp test/test_validate.cpp test/test_repair.cpp test/test_shapes.cpp
        test/test_registry.cpp)
