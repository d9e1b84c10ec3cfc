// Sums of a per-edge term over a graph of either dimension: what the
// metrics (G2oChi2, ChordalObjective; metrics.h, planar.h) are made of.
#ifndef LIEGRAPH_SOLVER_INTERNAL_EDGE_SUMS_H_
#define LIEGRAPH_SOLVER_INTERNAL_EDGE_SUMS_H_

#include <algorithm>
#include <vector>

#include "liegraph/core/pose_graph.h"

namespace liegraph {
namespace internal {

// Σ over the edges whose two ends have a pose of term(edge, g_i, g_j).
template <typename Group, typename EdgeTerm>
double SumOverEdges(const BasicPoseGraph<Group>& graph,
                    const std::vector<Group>& poses, const EdgeTerm& term) {
  const int n =
      static_cast<int>(std::min(poses.size(), graph.vertices().size()));
  double sum = 0;
  for (int e = 0; e < graph.num_edges(); ++e) {
    const EdgeEnds& ends = graph.ends(e);
    if (ends.from >= n || ends.to >= n) continue;
    sum += term(graph.edges()[e], poses[ends.from], poses[ends.to]);
  }
  return sum;
}

}  // namespace internal
}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_INTERNAL_EDGE_SUMS_H_
