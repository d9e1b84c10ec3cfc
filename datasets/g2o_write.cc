// Writing g2o pose graphs (3-D and planar) and TUM trajectories
// (FormatG2o, WriteG2o, FormatTum, WriteTum).
#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "liegraph/datasets/atomic_file.h"
#include "liegraph/datasets/g2o.h"
#include "liegraph/datasets/internal/text_fields.h"
#include "liegraph/datasets/internal/upper_triangle.h"

namespace liegraph {
namespace {

// The g2o tags of each dimension.
template <typename Group>
struct G2oTags;
template <>
struct G2oTags<SE3d> {
  static constexpr const char* kVertex = "VERTEX_SE3:QUAT ";
  static constexpr const char* kEdge = "EDGE_SE3:QUAT ";
};
template <>
struct G2oTags<SE2d> {
  static constexpr const char* kVertex = "VERTEX_SE2 ";
  static constexpr const char* kEdge = "EDGE_SE2 ";
};

void AppendValues(const double* values, int count, std::string* out) {
  for (int k = 0; k < count; ++k) {
    out->push_back(' ');
    AppendDouble(values[k], out);
  }
}

// " tx ty tz qx qy qz qw".
void AppendPose(const SE3d& pose, std::string* out) {
  double values[7];
  pose.ToArray(values);
  AppendValues(values, 7, out);
}

// " x y θ".
void AppendPose(const SE2d& pose, std::string* out) {
  double values[3];
  pose.ToArray(values);
  AppendValues(values, 3, out);
}

// The TUM pose of a planar one: z = 0, the rotation about z.
void AppendTumPose(const SE3d& pose, std::string* out) {
  AppendPose(pose, out);
}
void AppendTumPose(const SE2d& pose, std::string* out) {
  const double half = pose.angle() / 2;
  const double values[7] = {
      pose.translation()(0), pose.translation()(1), 0.0, 0.0, 0.0,
      std::sin(half),        std::cos(half)};
  AppendValues(values, 7, out);
}

// Why the reader would not read the graph back, or "": only poses moved by
// WithPoses can break a rule of the model.
template <typename Group>
std::string UnwritableReason(const BasicPoseGraph<Group>& graph) {
  for (const auto& vertex : graph.vertices())
    if (!vertex.pose.IsFinite())
      return "vertex " + std::to_string(vertex.id) + " has a non-finite pose";
  return "";
}

template <typename Group>
Status Write(const BasicPoseGraph<Group>& graph, const std::string& path,
             std::string (*format)(const BasicPoseGraph<Group>&)) {
  const std::string reason = UnwritableReason(graph);
  if (!reason.empty())
    return InvalidInputError(path + ": cannot write: " + reason);
  return WriteFileAtomically(path, format(graph));
}

template <typename Group>
std::string FormatG2oOf(const BasicPoseGraph<Group>& graph) {
  std::string out;
  out.reserve(80 * graph.vertices().size() + 400 * graph.edges().size());
  for (const auto& vertex : graph.vertices()) {
    out += G2oTags<Group>::kVertex;
    AppendInt64(vertex.id, &out);
    AppendPose(vertex.pose, &out);
    out.push_back('\n');
  }
  std::vector<int64_t> fixed_ids;
  for (const int v : graph.fixed()) fixed_ids.push_back(graph.vertices()[v].id);
  std::sort(fixed_ids.begin(), fixed_ids.end());
  for (const int64_t id : fixed_ids) {
    out += "FIX ";
    AppendInt64(id, &out);
    out.push_back('\n');
  }
  for (const auto& edge : graph.edges()) {
    out += G2oTags<Group>::kEdge;
    AppendInt64(edge.from, &out);
    out.push_back(' ');
    AppendInt64(edge.to, &out);
    AppendPose(edge.measurement, &out);
    const auto upper = UpperTriangle(edge.information);
    AppendValues(upper.data(), static_cast<int>(upper.size()), &out);
    out.push_back('\n');
  }
  return out;
}

template <typename Group>
std::string FormatTumOf(const BasicPoseGraph<Group>& graph) {
  const auto& vertices = graph.vertices();
  std::vector<int> order(vertices.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&vertices](int a, int b) {
    return vertices[a].id < vertices[b].id;
  });
  std::string out;
  out.reserve(80 * vertices.size());
  for (const int k : order) {
    AppendInt64(vertices[k].id, &out);
    AppendTumPose(vertices[k].pose, &out);
    out.push_back('\n');
  }
  return out;
}

}  // namespace

std::string FormatG2o(const PoseGraph& graph) { return FormatG2oOf(graph); }
std::string FormatG2o(const PoseGraph2D& graph) { return FormatG2oOf(graph); }
std::string FormatTum(const PoseGraph& graph) { return FormatTumOf(graph); }
std::string FormatTum(const PoseGraph2D& graph) { return FormatTumOf(graph); }

Status WriteG2o(const PoseGraph& graph, const std::string& path) {
  return Write(graph, path, FormatG2o);
}
Status WriteG2o(const PoseGraph2D& graph, const std::string& path) {
  return Write(graph, path, FormatG2o);
}
Status WriteTum(const PoseGraph& graph, const std::string& path) {
  return Write(graph, path, FormatTum);
}
Status WriteTum(const PoseGraph2D& graph, const std::string& path) {
  return Write(graph, path, FormatTum);
}

}  // namespace liegraph
