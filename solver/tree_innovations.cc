// Loop closures against a spanning tree's start, and the start's noise
// (internal/tree_innovations.h).
#include "liegraph/solver/internal/tree_innovations.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "liegraph/manifold/se2.h"
#include "liegraph/manifold/se3.h"
#include "liegraph/solver/initialize.h"
#include "liegraph/solver/internal/noise_scale.h"
#include "liegraph/solver/internal/solve_stages.h"
#include "liegraph/solver/objectives.h"
#include "liegraph/solver/planar.h"
#include "liegraph/solver/robust.h"

namespace liegraph {
namespace internal {
namespace {

// The information over the tangent [v; ω] the group's Log and Adjoint use:
// g2o's 3-D information is over [t; vec(q)], vec(q) ≈ ω/2; the planar one
// is over [x, y, θ] already.
Matrix6d TangentInformation(const Matrix6d& information) {
  return InformationOverRotationVector(information);
}
Eigen::Matrix3d TangentInformation(const Eigen::Matrix3d& information) {
  return information;
}
Vector6d LogOf(const SE3d& g) { return se3::Log(g); }
Eigen::Vector3d LogOf(const SE2d& g) { return se2::Log(g); }
Matrix6d AdjointOf(const SE3d& g) { return se3::Adjoint(g); }
Eigen::Matrix3d AdjointOf(const SE2d& g) { return se2::Adjoint(g); }

// The lowest common ancestor of two vertices of a forest, by binary lifting;
// -1 for vertices of different trees.
class Ancestors {
 public:
  Ancestors(const std::vector<int>& parent, const std::vector<int>& order)
      : depth_(parent.size(), 0) {
    int levels = 1;
    while ((size_t{1} << levels) < parent.size()) ++levels;
    up_.assign(levels, parent);
    for (const int v : order) depth_[v] = depth_[parent[v]] + 1;
    for (int k = 1; k < levels; ++k)
      for (size_t v = 0; v < parent.size(); ++v)
        up_[k][v] = up_[k - 1][up_[k - 1][v]];
  }
  int Lowest(int a, int b) const {
    if (depth_[a] < depth_[b]) std::swap(a, b);
    for (int k = static_cast<int>(up_.size()) - 1; k >= 0; --k)
      if (depth_[a] - (1 << k) >= depth_[b]) a = up_[k][a];
    if (a == b) return a;
    for (int k = static_cast<int>(up_.size()) - 1; k >= 0; --k)
      if (up_[k][a] != up_[k][b]) {
        a = up_[k][a];
        b = up_[k][b];
      }
    return up_[0][a] == up_[0][b] ? up_[0][a] : -1;
  }

 private:
  std::vector<int> depth_;
  std::vector<std::vector<int>> up_;  // up_[k][v]: the 2ᵏ-th ancestor
};

// A covariance split into what α, β and √(αβ) scale.
template <typename Group>
struct Blocks {
  using Matrix = InformationOf<Group>;
  Matrix t = Matrix::Zero(), r = Matrix::Zero(), x = Matrix::Zero();

  static Blocks Of(const Matrix& covariance) {
    constexpr int kT = Group::kTranslationSize, kR = Group::kRotationDof;
    Blocks b;
    b.t.template topLeftCorner<kT, kT>() =
        covariance.template topLeftCorner<kT, kT>();
    b.r.template bottomRightCorner<kR, kR>() =
        covariance.template bottomRightCorner<kR, kR>();
    b.x = covariance - b.t - b.r;
    return b;
  }
  Blocks Transported(const Matrix& a) const {
    return {a * t * a.transpose(), a * r * a.transpose(),
            a * x * a.transpose()};
  }
  Blocks operator+(const Blocks& o) const {
    return {t + o.t, r + o.r, x + o.x};
  }
  Blocks operator-(const Blocks& o) const {
    return {t - o.t, r - o.r, x - o.x};
  }
  Blocks operator*(double s) const { return {s * t, s * r, s * x}; }
  Matrix At(double alpha, double beta) const {
    return alpha * t + beta * r + std::sqrt(alpha * beta) * x;
  }
};

// Every untrusted edge's error at the tree and its covariance's blocks, so
// that m can be had at any (α, β).
template <typename Group>
class Innovations {
 public:
  using Matrix = InformationOf<Group>;
  using Vector = Eigen::Matrix<double, Group::kDof, 1>;

  Innovations(const BasicPoseGraph<Group>& graph,
              const std::vector<Group>& poses, const SpanningForest& forest,
              const std::vector<char>& trusted)
      : edges_(graph.num_edges()) {
    const int n = graph.num_vertices();
    std::vector<int> parent(n);
    for (int v = 0; v < n; ++v) parent[v] = v;
    std::vector<Blocks<Group>> path(n);
    std::vector<char> in_forest(graph.num_edges(), 0);
    for (const int v : forest.order) {
      const int e = forest.parent_edge[v];
      in_forest[e] = 1;
      const EdgeEnds& ends = graph.ends(e);
      parent[v] = ends.from == v ? ends.to : ends.from;
      path[v] = path[parent[v]] +
                Covariance(graph, e).Transported(AdjointOf(poses[ends.to]));
    }
    const Ancestors ancestors(parent, forest.order);
    for (int e = 0; e < graph.num_edges(); ++e) {
      if (in_forest[e] || trusted[e]) continue;
      const EdgeEnds& ends = graph.ends(e);
      const int lowest = ancestors.Lowest(ends.from, ends.to);
      if (lowest < 0) {
        unjoined_.push_back(e);
        continue;
      }
      const Group& xi = poses[ends.from];
      const Group& xj = poses[ends.to];
      Entry entry;
      entry.edge = e;
      entry.error =
          LogOf(graph.edges()[e].measurement.Inverse() * (xi.Inverse() * xj));
      entry.covariance = Covariance(graph, e) +
                         (path[ends.from] + path[ends.to] - path[lowest] * 2)
                             .Transported(AdjointOf(xj.Inverse()));
      entries_.push_back(std::move(entry));
    }
  }

  size_t size() const { return entries_.size(); }

  // m of the entries at (α, β), in their order; +∞ where not finite.
  std::vector<double> At(double alpha, double beta) const {
    std::vector<double> m;
    m.reserve(entries_.size());
    for (const Entry& entry : entries_) {
      const Matrix covariance = entry.covariance.At(alpha, beta);
      const double value =
          entry.error.dot(Eigen::LDLT<Matrix>(covariance).solve(entry.error));
      m.push_back(std::isfinite(value)
                      ? std::max(value, 0.0)
                      : std::numeric_limits<double>::infinity());
    }
    return m;
  }
  // The rotation part's m at β = 1 (it depends on β alone).
  std::vector<double> RotationAtOne() const {
    constexpr int kR = Group::kRotationDof;
    std::vector<double> m;
    m.reserve(entries_.size());
    for (const Entry& entry : entries_) {
      const Eigen::Matrix<double, kR, kR> covariance =
          entry.covariance.r.template bottomRightCorner<kR, kR>();
      const Eigen::Matrix<double, kR, 1> error =
          entry.error.template tail<kR>();
      const double value = error.dot(
          Eigen::LDLT<Eigen::Matrix<double, kR, kR>>(covariance).solve(error));
      m.push_back(std::isfinite(value)
                      ? std::max(value, 0.0)
                      : std::numeric_limits<double>::infinity());
    }
    return m;
  }
  // Per edge of the graph: the entries' values, 0 elsewhere, NaN for the
  // edges the tree does not join.
  std::vector<double> PerEdge(const std::vector<double>& values) const {
    std::vector<double> out(edges_, 0.0);
    for (size_t k = 0; k < entries_.size(); ++k)
      out[entries_[k].edge] = values[k];
    for (const int e : unjoined_)
      out[e] = std::numeric_limits<double>::quiet_NaN();
    return out;
  }

 private:
  struct Entry {
    int edge = 0;
    Vector error;
    Blocks<Group> covariance;
  };
  static Blocks<Group> Covariance(const BasicPoseGraph<Group>& graph, int e) {
    return Blocks<Group>::Of(
        TangentInformation(graph.edges()[e].information).inverse());
  }

  int edges_;
  std::vector<Entry> entries_;
  std::vector<int> unjoined_;
};

Status ComposeTree(const PoseGraph& graph, const std::vector<int>& anchors,
                   const std::vector<char>& trusted, std::vector<SE3d>* poses) {
  return InitializeOdometry(graph, anchors, trusted, poses);
}
Status ComposeTree(const PoseGraph2D& graph, const std::vector<int>& anchors,
                   const std::vector<char>& trusted, std::vector<SE2d>* poses) {
  return InitializePlanarOdometry(graph, anchors, poses, trusted);
}

}  // namespace

template <typename Group>
InformationOf<Group> ScaleInformationBlocks(
    const InformationOf<Group>& information, double alpha, double beta) {
  constexpr int kT = Group::kTranslationSize, kR = Group::kRotationDof;
  InformationOf<Group> scaled = information;
  scaled.template topLeftCorner<kT, kT>() /= alpha;
  scaled.template bottomRightCorner<kR, kR>() /= beta;
  const double cross = std::sqrt(alpha * beta);
  scaled.template topRightCorner<kT, kR>() /= cross;
  scaled.template bottomLeftCorner<kR, kT>() /= cross;
  return scaled;
}

template <typename Group>
StartNoise EstimateStartNoise(const BasicPoseGraph<Group>& graph,
                              const SolveOptions& options,
                              const std::vector<int>& anchors) {
  if (options.robust == Robust::kNone ||
      options.inlier_scale != InlierScale::kEstimated)
    return {};
  const std::vector<char> trusted = TrustedEdgeMask(graph, options);
  std::vector<Group> poses;
  if (!ComposeTree(graph, anchors, trusted, &poses).ok()) return {};
  std::vector<int> roots = anchors;
  std::sort(roots.begin(), roots.end());
  const Innovations<Group> innovations(
      graph, poses, BreadthFirstForest(graph.topology(), roots, trusted),
      trusted);
  if (innovations.size() < static_cast<size_t>(kMinimumStartEdges)) return {};
  constexpr double q = kStartInnovationQuantile;
  constexpr int kR = Group::kRotationDof;
  // β: the rotation parts' q-quantile matched to χ²'s, over the closures
  // plausible at the β before (the rotation part's m within the start's
  // margin of its c̄²). Over all of them, the q-quantile is the right
  // closures' q/ρ-quantile when a fraction ρ of the closures is right (their
  // median at 80 % wrong); the wrong ones a tighter β rules out stop
  // counting, and β falls to where the right ones' own quantile is.
  const std::vector<double> rotation = innovations.RotationAtOne();
  const double rotation_bound =
      kStartInnovationMargin * ChiSquareQuantile(options.inlier_threshold, kR);
  const double rotation_target = ChiSquareQuantile(q, kR);
  double beta = FiniteQuantile(rotation, q) / rotation_target;
  std::vector<char> plausible(rotation.size(), 1);
  for (int round = 0; round < kStartScaleRounds; ++round) {
    if (!(beta > 0) || !std::isfinite(beta)) return {};
    std::vector<double> kept;
    for (size_t k = 0; k < rotation.size(); ++k) {
      plausible[k] = rotation[k] <= rotation_bound * beta;
      if (plausible[k]) kept.push_back(rotation[k]);
    }
    if (kept.size() < static_cast<size_t>(kMinimumStartEdges)) break;
    const double next = FiniteQuantile(kept, q) / rotation_target;
    if (!(next > 0) || std::abs(next / beta - 1) < 1e-3) break;
    beta = next;
  }
  if (!(beta > 0) || !std::isfinite(beta)) return {};
  // α: where the plausible closures' q-quantile is χ²'s; it falls as α
  // grows. Where the drift that rotations carry into translations explains
  // the innovations whatever α is (long loops: sphere2500), α is not in the
  // data within kMaximumBlockRatio of β, and β stands for both.
  const double target = ChiSquareQuantile(q, Group::kDof);
  const auto quantile_at = [&](double log_alpha) {
    const std::vector<double> m = innovations.At(std::exp(log_alpha), beta);
    std::vector<double> kept;
    for (size_t k = 0; k < m.size(); ++k)
      if (plausible[k]) kept.push_back(m[k]);
    return FiniteQuantile(kept, q);
  };
  double low = std::log(beta / kMaximumBlockRatio);
  double high = std::log(beta * kMaximumBlockRatio);
  double alpha = beta;
  if (quantile_at(low) > target && quantile_at(high) < target) {
    for (int k = 0; k < 40 && high - low > 1e-3; ++k) {
      const double middle = 0.5 * (low + high);
      (quantile_at(middle) > target ? low : high) = middle;
    }
    alpha = std::exp(0.5 * (low + high));
  }
  StartNoise noise;
  noise.translation_scale = alpha;
  noise.rotation_scale = beta;
  noise.innovations = innovations.PerEdge(
      innovations.At(noise.translation_scale, noise.rotation_scale));
  noise.valid = true;
  return noise;
}

std::vector<char> ClassifyAtTreeStart(const std::vector<char>& trusted,
                                      const std::vector<double>& squared,
                                      double threshold,
                                      const StartNoise& noise) {
  std::vector<char> out(squared.size(), 0);
  if (!noise.valid) {
    for (size_t e = 0; e < squared.size(); ++e)
      out[e] = !trusted[e] && !(squared[e] <= threshold);
    return out;
  }
  const double bound = kStartInnovationMargin * threshold;
  std::vector<double> kept;
  for (size_t e = 0; e < squared.size(); ++e) {
    out[e] = !trusted[e] && !(noise.innovations[e] <= bound);
    if (!trusted[e] && !out[e]) kept.push_back(squared[e]);
  }
  const double first = FiniteQuantile(kept, kStartFirstQuantile);
  for (size_t e = 0; e < squared.size(); ++e)
    if (!trusted[e] && !out[e] && squared[e] > first) out[e] = 1;
  return out;
}

template Matrix6d ScaleInformationBlocks<SE3d>(const Matrix6d&, double, double);
template Eigen::Matrix3d ScaleInformationBlocks<SE2d>(const Eigen::Matrix3d&,
                                                      double, double);
template StartNoise EstimateStartNoise(const PoseGraph&, const SolveOptions&,
                                       const std::vector<int>&);
template StartNoise EstimateStartNoise(const PoseGraph2D&, const SolveOptions&,
                                       const std::vector<int>&);

}  // namespace internal
}  // namespace liegraph
