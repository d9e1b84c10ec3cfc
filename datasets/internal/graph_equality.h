// Exact comparison of pose graphs, for round-trip checks (tests, fuzzing).
#ifndef LIEGRAPH_DATASETS_INTERNAL_GRAPH_EQUALITY_H_
#define LIEGRAPH_DATASETS_INTERNAL_GRAPH_EQUALITY_H_

#include <string>

#include "liegraph/core/pose_graph.h"

namespace liegraph {

// "" when `a` and `b` have the same vertices (ids and poses), edges (ids,
// measurements, information, positive-definite flags) in the same order
// and the same fixed set, all doubles compared with ==. Otherwise the first
// difference, e.g. "vertex 3: poses differ". Edge::line and source are not
// compared.
std::string FirstDifference(const PoseGraph& a, const PoseGraph& b);

}  // namespace liegraph

#endif  // LIEGRAPH_DATASETS_INTERNAL_GRAPH_EQUALITY_H_
