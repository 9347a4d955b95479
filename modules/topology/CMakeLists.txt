ropecage_module(topology
  SOURCES src/field.cpp src/critical.cpp src/homology.cpp
  DEPS ropecage::core
  TESTS test/test_field.cpp test/test_critical.cpp test/test_homology.cpp
  TEST_DEPS ropecage::testing)

# The field back-ends ("steiner", "edge_graph") as an in-tree plugin.
ropecage_in_tree_plugin(ropecage_field_solvers SOURCES src/field_solvers.cpp LINK ropecage::topology)
