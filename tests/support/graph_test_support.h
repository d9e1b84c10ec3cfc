// Pose graphs made in test code: the vertices and edges spelt out as
// structs, built through PoseGraphBuilder, the test failing if the builder
// refuses them.
#ifndef LIEGRAPH_TESTS_SUPPORT_GRAPH_TEST_SUPPORT_H_
#define LIEGRAPH_TESTS_SUPPORT_GRAPH_TEST_SUPPORT_H_

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "liegraph/core/pose_graph_builder.h"

namespace liegraph {
namespace testing {

// The graph with these vertices, edges (Edge::from, to, measurement,
// information and line are used) and fixed ids, or what the builder says
// is wrong with it.
inline Status TryBuildGraph(const std::vector<Vertex>& vertices,
                            const std::vector<Edge>& edges,
                            const std::vector<int64_t>& fixed, PoseGraph* graph,
                            const std::string& source = "test") {
  PoseGraphBuilder builder(source);
  for (const Vertex& v : vertices) builder.AddVertex(v.id, v.pose);
  for (const Edge& e : edges)
    builder.AddEdge(e.from, e.to, e.measurement, e.information, e.line);
  for (const int64_t id : fixed) builder.Fix(id);
  return builder.Build(graph);
}

inline PoseGraph BuildGraph(const std::vector<Vertex>& vertices,
                            const std::vector<Edge>& edges,
                            const std::vector<int64_t>& fixed = {},
                            const std::string& source = "test") {
  PoseGraph graph;
  const Status status = TryBuildGraph(vertices, edges, fixed, &graph, source);
  EXPECT_TRUE(status.ok()) << status.message();
  return graph;
}

// An edge from → to with this measurement and information (identity by
// default).
inline Edge MakeEdge(int64_t from, int64_t to, const SE3d& measurement = SE3d(),
                     const Matrix6d& information = Matrix6d::Identity()) {
  Edge edge;
  edge.from = from;
  edge.to = to;
  edge.measurement = measurement;
  edge.information = information;
  return edge;
}

// A graph being put together in a test: plain vectors to edit, built on
// demand.
struct GraphDraft {
  std::vector<Vertex> vertices;
  std::vector<Edge> edges;
  std::vector<int64_t> fixed;
  std::string source = "test";
  PoseGraph Build() const { return BuildGraph(vertices, edges, fixed, source); }
};

// The draft a graph would be built from (to change it and build again).
inline GraphDraft DraftOf(const PoseGraph& graph) {
  GraphDraft draft;
  draft.vertices = graph.vertices();
  draft.edges = graph.edges();
  for (const int v : graph.fixed())
    draft.fixed.push_back(graph.vertices()[v].id);
  draft.source = graph.source();
  return draft;
}

// A cycle of n poses whose measurements are all the identity, the rotations
// winding once around z: R_k = Rz(2πk/n), every translation 0. A critical
// point of the SE-Sync objective (R_kᵀ(R_k−1 + R_k+1) is symmetric) of
// value 8 n κ sin²(π/n), whose global optimum is 0: a saddle in 3-D.
inline PoseGraph WindingCycle(int n) {
  GraphDraft draft;
  for (int k = 0; k < n; ++k) {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(2 * 3.14159265358979323846 * k / n,
                          Eigen::Vector3d::UnitZ())
            .toRotationMatrix();
    draft.vertices.push_back({k, SE3d(R, Eigen::Vector3d::Zero())});
    draft.edges.push_back(MakeEdge(k, (k + 1) % n));
  }
  return draft.Build();
}

// The ids of the fixed vertices.
inline std::set<int64_t> FixedIds(const PoseGraph& graph) {
  std::set<int64_t> ids;
  for (const int v : graph.fixed()) ids.insert(graph.vertices()[v].id);
  return ids;
}

}  // namespace testing
}  // namespace liegraph

#endif  // LIEGRAPH_TESTS_SUPPORT_GRAPH_TEST_SUPPORT_H_
