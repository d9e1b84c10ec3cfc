// The pose-graph data model: vertices (poses g_i = T_world_i with integer
// ids), edges i→j measuring Z_ij ≈ g_i⁻¹ g_j with an information matrix, and
// the vertices held fixed. A graph is immutable and valid by construction:
// it is made only by BasicPoseGraphBuilder (pose_graph_builder.h), which the
// readers and generators use too, so its id index is built once and can
// never be stale. Templated on the pose group: PoseGraph is the 3-D graph
// (SE3d), PoseGraph2D the planar one (SE2d).
#ifndef LIEGRAPH_CORE_POSE_GRAPH_H_
#define LIEGRAPH_CORE_POSE_GRAPH_H_

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "liegraph/manifold/se2.h"
#include "liegraph/manifold/se3.h"

namespace liegraph {

using Matrix6d = Matrix6<double>;
using Vector6d = Vector6<double>;

template <typename Group>
class BasicPoseGraphBuilder;

// The information matrix of an edge of a graph over `Group`, one row and
// column per tangent coordinate of the measurement (SE3d: over g2o's
// [t; vec(q)], t first; SE2d: over g2o's [x y θ]).
template <typename Group>
using InformationOf = Eigen::Matrix<double, Group::kDof, Group::kDof>;

// The two ends of an edge as vertex indices.
struct EdgeEnds {
  int from = -1;
  int to = -1;
};

// The shape of a graph without its geometry: the number of vertices, the
// ends of every edge as vertex indices, and the vertex id → index map.
class GraphTopology {
 public:
  int num_vertices() const { return num_vertices_; }
  int num_edges() const { return static_cast<int>(ends_.size()); }
  const EdgeEnds& ends(int edge) const { return ends_[edge]; }
  const std::vector<EdgeEnds>& all_ends() const { return ends_; }
  // The index of the vertex with this id, -1 if there is none.
  int IndexOf(int64_t id) const;

 private:
  template <typename Group>
  friend class BasicPoseGraphBuilder;
  int num_vertices_ = 0;
  std::vector<EdgeEnds> ends_;
  // Empty when the ids are 0, 1, …, n − 1 in vertex order (the common case,
  // which then needs no map).
  std::unordered_map<int64_t, int> index_;
};

template <typename Group>
struct BasicVertex {
  int64_t id = 0;
  Group pose;  // T_world_vertex: maps vertex-frame points to the world
};

template <typename Group>
struct BasicEdge {
  int64_t from = 0;   // vertex id of i
  int64_t to = 0;     // vertex id of j
  Group measurement;  // Z_ij ≈ g_i⁻¹ g_j
  InformationOf<Group> information = InformationOf<Group>::Identity();
  // 1-based line of the source file; 0 for an edge made in code.
  int line = 0;
  // Whether the whole information matrix is positive definite (its
  // translation and rotation blocks always are: the builder checks them).
  bool information_positive_definite = true;
};

template <typename Group>
class BasicPoseGraph {
 public:
  using Pose = Group;
  using Vertex = BasicVertex<Group>;
  using Edge = BasicEdge<Group>;
  using Information = InformationOf<Group>;

  // The empty graph.
  BasicPoseGraph() : shared_(std::make_shared<const Shared>()) {}

  // In file (or generation) order.
  const std::vector<Vertex>& vertices() const { return vertices_; }
  const std::vector<Edge>& edges() const { return shared_->edges; }
  int num_vertices() const { return static_cast<int>(vertices_.size()); }
  int num_edges() const { return static_cast<int>(shared_->edges.size()); }
  // Indices of the vertices held fixed (FIX lines), ascending.
  const std::vector<int>& fixed() const { return shared_->fixed; }
  // The file it was read from, or a description of how it was made.
  const std::string& source() const { return shared_->source; }
  // How many vertices no vertex line gave, made by the builder from the
  // edges that name them (ImplyMissingVertices), at the identity: an
  // edge-only file has no initial guess.
  int implied_vertices() const { return implied_vertices_; }

  const GraphTopology& topology() const { return shared_->topology; }
  int IndexOf(int64_t id) const { return shared_->topology.IndexOf(id); }
  const EdgeEnds& ends(int edge) const { return shared_->topology.ends(edge); }

  // The poses, indexed like vertices().
  std::vector<Group> poses() const {
    std::vector<Group> result;
    result.reserve(vertices_.size());
    for (const Vertex& vertex : vertices_) result.push_back(vertex.pose);
    return result;
  }
  // The same graph with vertex k moved to poses[k] (vertices beyond
  // poses.size() keep theirs). Edges and topology are shared, not copied.
  // Given a pose for every vertex, none counts as implied any more.
  BasicPoseGraph WithPoses(const std::vector<Group>& poses) const {
    BasicPoseGraph result = *this;
    if (poses.size() >= vertices_.size()) result.implied_vertices_ = 0;
    for (size_t k = 0; k < result.vertices_.size() && k < poses.size(); ++k)
      result.vertices_[k].pose = poses[k];
    return result;
  }

 private:
  friend class BasicPoseGraphBuilder<Group>;
  struct Shared {
    std::vector<Edge> edges;
    std::vector<int> fixed;
    std::string source;
    GraphTopology topology;
  };
  std::shared_ptr<const Shared> shared_;
  std::vector<Vertex> vertices_;
  int implied_vertices_ = 0;
};

using PoseGraph = BasicPoseGraph<SE3d>;
using Vertex = BasicVertex<SE3d>;
using Edge = BasicEdge<SE3d>;
using PoseGraph2D = BasicPoseGraph<SE2d>;
using Vertex2D = BasicVertex<SE2d>;
using Edge2D = BasicEdge<SE2d>;

}  // namespace liegraph

#endif  // LIEGRAPH_CORE_POSE_GRAPH_H_
