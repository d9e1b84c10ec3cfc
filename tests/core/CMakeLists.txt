# tests/core/: the graph core (builder rules, topology, algorithms,
# information matrices, Status, enum names).
liegraph_test(core_pose_graph_test SOURCES pose_graph_test.cc DEPS liegraph::core)
