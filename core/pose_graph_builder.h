// Building a pose graph, with every rule of the model checked once, here:
//
//   PoseGraphBuilder builder("square");           // the graph's source
//   builder.AddVertex(0, SE3d());
//   builder.AddVertex(1, SE3d());
//   builder.AddEdge(0, 1, measurement, information);
//   builder.Fix(0);
//   PoseGraph graph;
//   Status status = builder.Build(&graph);        // "square: …" on error
//
// Rules (each error names the element: "source:line: reason" for elements
// given a line, "source: vertex 7: reason" or "source: edge 3 -> 4: reason"
// otherwise):
// - vertex ids are unique and poses finite;
// - edges join two different vertices that exist (they may be added before
//   those vertices), with a finite measurement and a finite information
//   matrix whose translation and rotation blocks are positive definite; the
//   matrix is symmetrised (½(Ω + Ωᵀ)) and whether all of it is positive
//   definite is recorded in Edge::information_positive_definite;
// - fixed ids are vertices (fixing one twice is the same as once).
// AddVertex, AddEdge and Fix check what they can at once and return that
// error; the builder keeps the first error of all, and Build returns it, so
// callers may check every call or only Build. References (an edge or FIX to
// a vertex that never comes) are resolved by Build: the first in line order
// is reported.
#ifndef LIEGRAPH_CORE_POSE_GRAPH_BUILDER_H_
#define LIEGRAPH_CORE_POSE_GRAPH_BUILDER_H_

#include <cstdint>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "liegraph/core/pose_graph.h"
#include "liegraph/core/status.h"

namespace liegraph {

template <typename Group>
class BasicPoseGraphBuilder {
 public:
  using Graph = BasicPoseGraph<Group>;
  using Information = InformationOf<Group>;

  // `source` names the graph in messages ("graph" if empty).
  explicit BasicPoseGraphBuilder(std::string source = "");

  void Reserve(size_t vertices, size_t edges);
  Status AddVertex(int64_t id, const Group& pose, int line = 0);
  Status AddEdge(int64_t from, int64_t to, const Group& measurement,
                 const Information& information, int line = 0);
  Status Fix(int64_t id, int line = 0);
  // Vertices that edges name but that were never added will be created by
  // Build with the identity pose, after the added ones in increasing id
  // order (for files that list only edges).
  void ImplyMissingVertices() { imply_missing_vertices_ = true; }
  // For copies of a graph: its vertices count as `count` implied ones.
  void KeepImpliedCount(int count) { implied_vertices_ = count; }

  int num_vertices() const { return static_cast<int>(vertices_.size()); }
  int num_edges() const { return static_cast<int>(edges_.size()); }
  // The first error so far (ok if none).
  const Status& status() const { return first_error_; }

  // Checks the references and makes the graph; on error *graph is
  // untouched. The builder is left empty either way.
  Status Build(Graph* graph);

 private:
  std::string Where(int line) const;
  std::string VertexWhere(int64_t id, int line) const;
  std::string EdgeWhere(int64_t from, int64_t to, int line) const;
  Status Remember(Status status);
  // The index of `id` among the added vertices, -1 if none.
  int FindVertex(int64_t id) const;
  void IndexVertex(int64_t id, int position);
  Status ResolveReferences();

  std::string source_;
  std::vector<BasicVertex<Group>> vertices_;
  std::vector<int> vertex_lines_;
  std::vector<BasicEdge<Group>> edges_;
  std::vector<std::pair<int64_t, int>> fixed_;  // (id, line)
  // Empty while the ids added are 0, 1, 2, … in order.
  std::unordered_map<int64_t, int> index_;
  bool dense_ = true;
  bool imply_missing_vertices_ = false;
  int implied_vertices_ = 0;
  Status first_error_;
};

using PoseGraphBuilder = BasicPoseGraphBuilder<SE3d>;
extern template class BasicPoseGraphBuilder<SE3d>;
using PoseGraph2DBuilder = BasicPoseGraphBuilder<SE2d>;
extern template class BasicPoseGraphBuilder<SE2d>;

// `graph` with only the edges e with keep[e] (every vertex and the fixed
// ones kept, the same source).
template <typename Group>
BasicPoseGraph<Group> KeepEdges(const BasicPoseGraph<Group>& graph,
                                const std::vector<char>& keep) {
  BasicPoseGraphBuilder<Group> builder(graph.source());
  for (const auto& vertex : graph.vertices())
    builder.AddVertex(vertex.id, vertex.pose);
  for (int e = 0; e < graph.num_edges(); ++e) {
    if (!keep[e]) continue;
    const auto& edge = graph.edges()[e];
    builder.AddEdge(edge.from, edge.to, edge.measurement, edge.information,
                    edge.line);
  }
  for (const int v : graph.fixed()) builder.Fix(graph.vertices()[v].id);
  builder.KeepImpliedCount(graph.implied_vertices());
  BasicPoseGraph<Group> result;
  builder.Build(&result);  // valid: a part of a valid graph
  return result;
}

}  // namespace liegraph

#endif  // LIEGRAPH_CORE_POSE_GRAPH_BUILDER_H_
