// The checks every initialisation (3-D and planar) makes of its anchors and
// of the reach of its spanning forest, with one wording.
#ifndef LIEGRAPH_SOLVER_INTERNAL_ANCHORS_H_
#define LIEGRAPH_SOLVER_INTERNAL_ANCHORS_H_

#include <algorithm>
#include <string>
#include <vector>

#include "liegraph/core/graph_algorithms.h"
#include "liegraph/core/status.h"

namespace liegraph {
namespace internal {

// Checks the anchors and returns them sorted, without repeats.
template <typename Graph>
Status NormalizeAnchors(const Graph& graph, const std::vector<int>& anchors,
                        std::vector<int>* sorted) {
  const int n = graph.num_vertices();
  for (int a : anchors) {
    if (a < 0 || a >= n) {
      return InvalidInputError("anchor index " + std::to_string(a) +
                               " is not a vertex index (graph has " +
                               std::to_string(n) + " vertices)");
    }
  }
  *sorted = anchors;
  std::sort(sorted->begin(), sorted->end());
  sorted->erase(std::unique(sorted->begin(), sorted->end()), sorted->end());
  if (sorted->empty() && n > 0)
    return InvalidInputError("no anchor vertex given");
  return Status::Ok();
}

// The error for vertices the forest does not reach; `through` says over
// which edges (e.g. " through the trusted edges", or "").
template <typename Graph>
Status UnreachedError(const Graph& graph, const SpanningForest& forest,
                      const char* through) {
  return InvalidInputError(
      std::to_string(forest.unreached) + " vertices (e.g. id " +
      std::to_string(graph.vertices()[forest.first_unreached].id) +
      ") are not connected to an anchor" + through +
      "; fix one vertex per connected component");
}

// Invalid argument unless `mask` is empty or has one entry per edge.
template <typename Graph>
Status CheckEdgeMask(const Graph& graph, const EdgeMask& mask) {
  if (mask.empty() || static_cast<int>(mask.size()) == graph.num_edges())
    return Status::Ok();
  return InvalidArgumentError("the edge mask has " +
                              std::to_string(mask.size()) +
                              " entries, not one per edge");
}

}  // namespace internal
}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_INTERNAL_ANCHORS_H_
