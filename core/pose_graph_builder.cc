// BasicPoseGraphBuilder: the rules of the pose-graph model (see
// pose_graph_builder.h) and GraphTopology's id index.
#include "liegraph/core/pose_graph_builder.h"

#include <algorithm>
#include <limits>

#include "liegraph/core/information.h"

namespace liegraph {

int GraphTopology::IndexOf(int64_t id) const {
  // The builder leaves the map empty only for the ids 0 … n − 1.
  if (index_.empty())
    return id >= 0 && id < num_vertices_ ? static_cast<int>(id) : -1;
  const auto found = index_.find(id);
  return found == index_.end() ? -1 : found->second;
}

template <typename Group>
BasicPoseGraphBuilder<Group>::BasicPoseGraphBuilder(std::string source)
    : source_(source.empty() ? "graph" : std::move(source)) {}

template <typename Group>
void BasicPoseGraphBuilder<Group>::Reserve(size_t vertices, size_t edges) {
  vertices_.reserve(vertices);
  vertex_lines_.reserve(vertices);
  edges_.reserve(edges);
}

template <typename Group>
std::string BasicPoseGraphBuilder<Group>::Where(int line) const {
  return line > 0 ? source_ + ":" + std::to_string(line) + ": "
                  : source_ + ": ";
}

template <typename Group>
std::string BasicPoseGraphBuilder<Group>::VertexWhere(int64_t id,
                                                      int line) const {
  return Where(line) + "vertex " + std::to_string(id);
}

template <typename Group>
std::string BasicPoseGraphBuilder<Group>::EdgeWhere(int64_t from, int64_t to,
                                                    int line) const {
  return Where(line) + "edge " + std::to_string(from) + " -> " +
         std::to_string(to);
}

template <typename Group>
Status BasicPoseGraphBuilder<Group>::Remember(Status status) {
  if (!status.ok() && first_error_.ok()) first_error_ = status;
  return status;
}

template <typename Group>
int BasicPoseGraphBuilder<Group>::FindVertex(int64_t id) const {
  if (dense_)
    return id >= 0 && id < static_cast<int64_t>(vertices_.size())
               ? static_cast<int>(id)
               : -1;
  const auto found = index_.find(id);
  return found == index_.end() ? -1 : found->second;
}

template <typename Group>
void BasicPoseGraphBuilder<Group>::IndexVertex(int64_t id, int position) {
  if (dense_ && id == position) return;
  if (dense_) {  // the first id out of sequence: materialise the map
    dense_ = false;
    index_.reserve(vertices_.capacity());
    for (int k = 0; k < position; ++k) index_.emplace(k, k);
  }
  index_.emplace(id, position);
}

template <typename Group>
Status BasicPoseGraphBuilder<Group>::AddVertex(int64_t id, const Group& pose,
                                               int line) {
  const int existing = FindVertex(id);
  if (existing >= 0) {
    const int first_line = vertex_lines_[existing];
    return Remember(InvalidInputError(
        Where(line) + "duplicate vertex id " + std::to_string(id) +
        (first_line > 0 ? " (first at line " + std::to_string(first_line) + ")"
                        : "")));
  }
  if (!pose.IsFinite())
    return Remember(
        InvalidInputError(VertexWhere(id, line) + ": the pose is not finite"));
  const int position = static_cast<int>(vertices_.size());
  IndexVertex(id, position);
  vertices_.push_back({id, pose});
  vertex_lines_.push_back(line);
  return Status::Ok();
}

template <typename Group>
Status BasicPoseGraphBuilder<Group>::AddEdge(int64_t from, int64_t to,
                                             const Group& measurement,
                                             const Information& information,
                                             int line) {
  // Messages are built only on error: this runs once per edge of large files.
  const auto fail = [&](const std::string& reason) {
    return Remember(InvalidInputError(EdgeWhere(from, to, line) + reason));
  };
  if (from == to) return fail(" is a self-loop");
  if (!measurement.IsFinite()) return fail(": the measurement is not finite");
  if (!information.allFinite())
    return fail(": the information matrix is not finite");
  BasicEdge<Group> edge;
  edge.from = from;
  edge.to = to;
  edge.measurement = measurement;
  // Symmetrised only when it is not symmetric already (so the reader's
  // matrices are kept bit for bit), as ½Ω + ½Ωᵀ, which cannot overflow.
  edge.information = information;
  if (information != information.transpose())
    edge.information = 0.5 * information + 0.5 * information.transpose();
  edge.line = line;
  constexpr int kT = Group::kTranslationSize;
  constexpr int kR = Group::kRotationDof;
  if (!IsPositiveDefinite(edge.information.template topLeftCorner<kT, kT>()))
    return fail(
        ": the translation block of the information matrix is not positive "
        "definite");
  if (!IsPositiveDefinite(
          edge.information.template bottomRightCorner<kR, kR>()))
    return fail(
        ": the rotation block of the information matrix is not positive "
        "definite");
  edge.information_positive_definite = IsPositiveDefinite(edge.information);
  edges_.push_back(edge);
  return Status::Ok();
}

template <typename Group>
Status BasicPoseGraphBuilder<Group>::Fix(int64_t id, int line) {
  fixed_.emplace_back(id, line);
  return Status::Ok();
}

// The first reference to a missing vertex, edges and FIX lines alike, in
// line order (lines of elements made in code count as 0: edges first).
template <typename Group>
Status BasicPoseGraphBuilder<Group>::ResolveReferences() {
  if (imply_missing_vertices_) {
    std::vector<int64_t> missing;
    for (const BasicEdge<Group>& edge : edges_)
      for (const int64_t id : {edge.from, edge.to})
        if (FindVertex(id) < 0) missing.push_back(id);
    std::sort(missing.begin(), missing.end());
    missing.erase(std::unique(missing.begin(), missing.end()), missing.end());
    implied_vertices_ += static_cast<int>(missing.size());
    for (const int64_t id : missing) {
      IndexVertex(id, static_cast<int>(vertices_.size()));
      vertices_.push_back({id, Group()});
      vertex_lines_.push_back(0);
    }
  }
  int error_line = std::numeric_limits<int>::max();
  Status error;
  for (const BasicEdge<Group>& edge : edges_) {
    for (const int64_t id : {edge.from, edge.to}) {
      if (FindVertex(id) >= 0) continue;
      error_line = edge.line;
      error = InvalidInputError(EdgeWhere(edge.from, edge.to, edge.line) +
                                ": unknown vertex " + std::to_string(id));
      break;
    }
    if (!error.ok()) break;
  }
  for (const auto& [id, line] : fixed_) {
    if (line >= error_line) break;
    if (FindVertex(id) >= 0) continue;
    error = InvalidInputError(Where(line) + "FIX of unknown vertex " +
                              std::to_string(id));
    break;
  }
  return error;
}

template <typename Group>
Status BasicPoseGraphBuilder<Group>::Build(Graph* graph) {
  Status status = first_error_;
  if (status.ok()) status = ResolveReferences();
  if (status.ok()) {
    auto shared = std::make_shared<typename Graph::Shared>();
    GraphTopology& topology = shared->topology;
    topology.num_vertices_ = static_cast<int>(vertices_.size());
    topology.ends_.reserve(edges_.size());
    for (const BasicEdge<Group>& edge : edges_)
      topology.ends_.push_back({FindVertex(edge.from), FindVertex(edge.to)});
    for (const auto& fix : fixed_)
      shared->fixed.push_back(FindVertex(fix.first));
    if (!dense_) topology.index_ = std::move(index_);
    std::sort(shared->fixed.begin(), shared->fixed.end());
    shared->fixed.erase(std::unique(shared->fixed.begin(), shared->fixed.end()),
                        shared->fixed.end());
    shared->edges = std::move(edges_);
    shared->source = source_;

    graph->shared_ = std::move(shared);
    graph->vertices_ = std::move(vertices_);
    graph->implied_vertices_ = implied_vertices_;
  }
  *this = BasicPoseGraphBuilder(source_);
  return status;
}

template class BasicPoseGraphBuilder<SE3d>;
template class BasicPoseGraphBuilder<SE2d>;

}  // namespace liegraph
