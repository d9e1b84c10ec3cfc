// Writing g2o 3D pose graphs and TUM trajectories (FormatG2o, WriteG2o,
// FormatTum, WriteTum).
#include <algorithm>
#include <array>
#include <numeric>

#include "liegraph/datasets/atomic_file.h"
#include "liegraph/datasets/g2o.h"
#include "liegraph/datasets/internal/text_fields.h"
#include "liegraph/datasets/internal/upper_triangle.h"

namespace liegraph {
namespace {

// " tx ty tz qx qy qz qw".
void AppendPose(const SE3d& pose, std::string* out) {
  double values[7];
  pose.ToArray(values);
  for (const double value : values) {
    out->push_back(' ');
    AppendDouble(value, out);
  }
}

// Why the reader would not read the graph back, or "": only poses moved by
// WithPoses can break a rule of the model.
std::string UnwritableReason(const PoseGraph& graph) {
  for (const Vertex& vertex : graph.vertices())
    if (!vertex.pose.IsFinite())
      return "vertex " + std::to_string(vertex.id) + " has a non-finite pose";
  return "";
}

Status Write(const PoseGraph& graph, const std::string& path,
             std::string (*format)(const PoseGraph&)) {
  const std::string reason = UnwritableReason(graph);
  if (!reason.empty())
    return InvalidInputError(path + ": cannot write: " + reason);
  return WriteFileAtomically(path, format(graph));
}

}  // namespace

std::string FormatG2o(const PoseGraph& graph) {
  std::string out;
  out.reserve(80 * graph.vertices().size() + 400 * graph.edges().size());
  for (const Vertex& vertex : graph.vertices()) {
    out += "VERTEX_SE3:QUAT ";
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
  for (const Edge& edge : graph.edges()) {
    out += "EDGE_SE3:QUAT ";
    AppendInt64(edge.from, &out);
    out.push_back(' ');
    AppendInt64(edge.to, &out);
    AppendPose(edge.measurement, &out);
    for (const double value : UpperTriangle(edge.information)) {
      out.push_back(' ');
      AppendDouble(value, &out);
    }
    out.push_back('\n');
  }
  return out;
}

Status WriteG2o(const PoseGraph& graph, const std::string& path) {
  return Write(graph, path, FormatG2o);
}

std::string FormatTum(const PoseGraph& graph) {
  const std::vector<Vertex>& vertices = graph.vertices();
  std::vector<int> order(vertices.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&vertices](int a, int b) {
    return vertices[a].id < vertices[b].id;
  });
  std::string out;
  out.reserve(80 * vertices.size());
  for (const int k : order) {
    AppendInt64(vertices[k].id, &out);
    AppendPose(vertices[k].pose, &out);
    out.push_back('\n');
  }
  return out;
}

Status WriteTum(const PoseGraph& graph, const std::string& path) {
  return Write(graph, path, FormatTum);
}

}  // namespace liegraph
