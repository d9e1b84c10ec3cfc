# core/: the graph core every layer above the Lie groups builds on (Eigen and
# the Lie core only):
#
#   status.h               Status with a code (errors as values)
#   enum_names.h           one name table per enumeration
#   information.h          positive definiteness, nearest positive definite
#   pose_graph.h           the immutable pose graph and its topology
#   pose_graph_builder.h   the one place graphs are made and checked
#   graph_algorithms.h     components, spanning forests, free vertices
liegraph_library(core SOURCES pose_graph_builder.cc graph_algorithms.cc
                 DEPS liegraph::lie)
