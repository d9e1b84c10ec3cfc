// FirstDifference: exact, field-by-field comparison of two pose graphs.
#include "liegraph/datasets/internal/graph_equality.h"

namespace liegraph {
namespace {

bool SamePose(const SE3d& a, const SE3d& b) {
  return a.rotation().coeffs() == b.rotation().coeffs() &&
         a.translation() == b.translation();
}

}  // namespace

std::string FirstDifference(const PoseGraph& a, const PoseGraph& b) {
  if (a.vertices().size() != b.vertices().size())
    return "vertex counts differ: " + std::to_string(a.vertices().size()) +
           " vs " + std::to_string(b.vertices().size());
  if (a.edges().size() != b.edges().size())
    return "edge counts differ: " + std::to_string(a.edges().size()) + " vs " +
           std::to_string(b.edges().size());
  for (size_t k = 0; k < a.vertices().size(); ++k) {
    const Vertex& u = a.vertices()[k];
    const Vertex& v = b.vertices()[k];
    const std::string where =
        "vertex #" + std::to_string(k) + " (id " + std::to_string(u.id) + "): ";
    if (u.id != v.id) return where + "ids differ";
    if (!SamePose(u.pose, v.pose)) return where + "poses differ";
  }
  for (size_t k = 0; k < a.edges().size(); ++k) {
    const Edge& e = a.edges()[k];
    const Edge& f = b.edges()[k];
    const std::string where = "edge #" + std::to_string(k) + " (" +
                              std::to_string(e.from) + " -> " +
                              std::to_string(e.to) + "): ";
    if (e.from != f.from || e.to != f.to) return where + "ends differ";
    if (!SamePose(e.measurement, f.measurement))
      return where + "measurements differ";
    if (e.information != f.information) return where + "information differs";
    if (e.information_positive_definite != f.information_positive_definite)
      return where + "positive-definite flags differ";
  }
  if (a.fixed() != b.fixed()) return "fixed sets differ";
  return "";
}

}  // namespace liegraph
