// Held-out edges that agree with each other (internal/consistent_groups.h).
#include "liegraph/solver/internal/consistent_groups.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <utility>

#include "liegraph/core/graph_algorithms.h"
#include "liegraph/manifold/se2.h"
#include "liegraph/manifold/se3.h"
#include "liegraph/solver/objectives.h"

namespace liegraph {
namespace internal {
namespace {

// A held-out edge with its ends as vertex indices, low < high.
struct HeldOut {
  int edge;
  int low, high;
};

// The logarithm of each group, and the edge's information over it: g2o's
// 3-D information is over [t; vec(q)], vec(q) ≈ ω/2 (objectives.h); the
// planar one over [x, y, θ] already.
Vector6d LogOf(const SE3d& g) { return se3::Log(g); }
Eigen::Vector3d LogOf(const SE2d& g) { return se2::Log(g); }
Matrix6d TangentInformation(const Matrix6d& information) {
  return InformationOverRotationVector(information);
}
const Eigen::Matrix3d& TangentInformation(const Eigen::Matrix3d& information) {
  return information;
}

template <typename Group>
bool Agree(const BasicPoseGraph<Group>& graph, const std::vector<Group>& poses,
           int e, int f, double bound, int window) {
  const EdgeEnds& ends_e = graph.ends(e);
  const EdgeEnds& ends_f = graph.ends(f);
  // f as k → l with k near e's from, l near e's to.
  Group z_f = graph.edges()[f].measurement;
  int k = ends_f.from, l = ends_f.to;
  if (std::abs(k - ends_e.from) > window || std::abs(l - ends_e.to) > window) {
    std::swap(k, l);
    z_f = z_f.Inverse();
  }
  const int i = ends_e.from, j = ends_e.to;
  const Group cycle = (poses[j].Inverse() * poses[l]) * z_f.Inverse() *
                      (poses[k].Inverse() * poses[i]) *
                      graph.edges()[e].measurement;
  const auto r = LogOf(cycle);
  const double squared =
      r.dot(TangentInformation(graph.edges()[e].information) * r);
  return std::isfinite(squared) && 0.5 * squared <= bound;
}

// The groups of the `candidate` edges (internal/consistent_groups.h).
template <typename Group>
std::vector<std::vector<int>> ConsistentGroupsOf(
    const BasicPoseGraph<Group>& graph, const std::vector<Group>& poses,
    const std::vector<char>& candidate, double bound, int window) {
  std::vector<HeldOut> held;
  for (int e = 0; e < graph.num_edges(); ++e) {
    const EdgeEnds& ends = graph.ends(e);
    if (!candidate[e] || ends.from == ends.to) continue;
    held.push_back(
        {e, std::min(ends.from, ends.to), std::max(ends.from, ends.to)});
  }
  std::sort(held.begin(), held.end(), [](const HeldOut& a, const HeldOut& b) {
    return a.low != b.low ? a.low < b.low : a.edge < b.edge;
  });
  const int n = static_cast<int>(held.size());
  DisjointSets sets(n);
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n && held[b].low <= held[a].low + window; ++b)
      if (std::abs(held[b].high - held[a].high) <= window &&
          Agree(graph, poses, held[a].edge, held[b].edge, bound, window))
        sets.Unite(a, b);
  std::vector<std::vector<int>> by_root(n);
  for (int a = 0; a < n; ++a) by_root[sets.Find(a)].push_back(held[a].edge);
  std::vector<std::vector<int>> groups;
  for (auto& group : by_root) {
    if (group.size() < 2) continue;
    std::sort(group.begin(), group.end());
    groups.push_back(std::move(group));
  }
  std::sort(groups.begin(), groups.end(),
            [](const std::vector<int>& a, const std::vector<int>& b) {
              return a.size() != b.size() ? a.size() > b.size() : a[0] < b[0];
            });
  return groups;
}

// The untrusted edges held out (weight below ½) or, `kept`, the others.
std::vector<char> UntrustedByWeight(const std::vector<double>& weights,
                                    const std::vector<char>& trusted,
                                    bool kept) {
  std::vector<char> candidate(weights.size(), 0);
  for (size_t e = 0; e < weights.size(); ++e)
    candidate[e] = !trusted[e] && (kept ? weights[e] >= 0.5 : weights[e] < 0.5);
  return candidate;
}

}  // namespace

template <typename Group>
std::vector<std::vector<int>> ConsistentHeldOutGroups(
    const BasicPoseGraph<Group>& graph, const std::vector<Group>& poses,
    const std::vector<double>& weights, const std::vector<char>& trusted,
    double bound, int window) {
  return ConsistentGroupsOf(
      graph, poses, UntrustedByWeight(weights, trusted, false), bound, window);
}

template <typename Group>
std::vector<std::vector<int>> ConsistentKeptGroups(
    const BasicPoseGraph<Group>& graph, const std::vector<Group>& poses,
    const std::vector<double>& weights, const std::vector<char>& trusted,
    double bound, int window) {
  return ConsistentGroupsOf(
      graph, poses, UntrustedByWeight(weights, trusted, true), bound, window);
}

template std::vector<std::vector<int>> ConsistentHeldOutGroups(
    const BasicPoseGraph<SE3d>&, const std::vector<SE3d>&,
    const std::vector<double>&, const std::vector<char>&, double, int);
template std::vector<std::vector<int>> ConsistentHeldOutGroups(
    const BasicPoseGraph<SE2d>&, const std::vector<SE2d>&,
    const std::vector<double>&, const std::vector<char>&, double, int);
template std::vector<std::vector<int>> ConsistentKeptGroups(
    const BasicPoseGraph<SE3d>&, const std::vector<SE3d>&,
    const std::vector<double>&, const std::vector<char>&, double, int);
template std::vector<std::vector<int>> ConsistentKeptGroups(
    const BasicPoseGraph<SE2d>&, const std::vector<SE2d>&,
    const std::vector<double>&, const std::vector<char>&, double, int);

}  // namespace internal
}  // namespace liegraph
