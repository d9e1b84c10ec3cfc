// The algorithms on a graph's topology that the solver's stages share:
// union–find, connected components, breadth-first spanning forests, and the
// numbering of the vertices that are not held fixed. Edges are taken as
// undirected.
#ifndef LIEGRAPH_CORE_GRAPH_ALGORITHMS_H_
#define LIEGRAPH_CORE_GRAPH_ALGORITHMS_H_

#include <utility>
#include <vector>

#include "liegraph/core/pose_graph.h"

namespace liegraph {

// Which edges an algorithm may use, one entry per edge (non-zero: usable);
// empty means every edge.
using EdgeMask = std::vector<char>;

// Union–find over the elements 0 … count−1, with path halving and union by
// size.
class DisjointSets {
 public:
  explicit DisjointSets(int count);
  // The representative of x's set.
  int Find(int x);
  // Merges the sets of a and b.
  void Unite(int a, int b);

 private:
  std::vector<int> parent_;
  std::vector<int> size_;
};

// For each vertex the number of its connected component, the components
// numbered 0, 1, … in the order of their first vertex. Returns how many
// there are.
int ConnectedComponents(const GraphTopology& topology,
                        std::vector<int>* component = nullptr);

// `wanted` (one entry per edge) and as few other usable edges as give it the
// connected components of the usable edges: wanted edges first, then, in
// edge order, each usable edge that joins two of their components
// (Kruskal's rule). A solver that leaves edges out keeps every vertex tied
// to an anchor this way.
EdgeMask KeepConnected(const GraphTopology& topology, EdgeMask wanted,
                       const EdgeMask& usable = {});

// A breadth-first spanning forest grown from all `roots` at once over the
// usable edges.
struct SpanningForest {
  // The reached vertices that are not roots, every vertex after its parent.
  std::vector<int> order;
  // The edge through which each vertex was reached; -1 for roots and for
  // vertices no root reaches.
  std::vector<int> parent_edge;
  int unreached = 0;         // vertices no root reaches
  int first_unreached = -1;  // the lowest such vertex index
};
SpanningForest BreadthFirstForest(const GraphTopology& topology,
                                  const std::vector<int>& roots,
                                  const EdgeMask& usable = {});

// The vertices that are not held fixed, numbered 0, 1, … in vertex order.
struct FreeVertices {
  std::vector<int> position;  // per vertex: its number, -1 if held
  std::vector<int> vertices;  // per number: the vertex
  int count() const { return static_cast<int>(vertices.size()); }
};
FreeVertices NumberFreeVertices(int num_vertices, const std::vector<int>& held);

// The (free number, free number) pairs of the usable edges whose two ends
// are free: the off-diagonal block pattern of a least-squares problem over
// the free vertices.
std::vector<std::pair<int, int>> FreeCouplings(const GraphTopology& topology,
                                               const FreeVertices& free,
                                               const EdgeMask& usable = {});

}  // namespace liegraph

#endif  // LIEGRAPH_CORE_GRAPH_ALGORITHMS_H_
