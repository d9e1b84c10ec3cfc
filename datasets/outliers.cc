// AddOutliers and ScaleInformation (outliers.h).
#include "liegraph/datasets/outliers.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <utility>

#include "liegraph/core/pose_graph_builder.h"
#include "liegraph/datasets/internal/noise.h"
#include "liegraph/datasets/internal/random.h"

namespace liegraph {
namespace {

using internal::kOutlierStream;
using internal::Noise;
using internal::TrajectoryScale;

constexpr double kPi = 3.14159265358979323846;

// A unit vector uniform on the sphere (circle), from Gaussians.
template <int N>
Eigen::Matrix<double, N, 1> UniformDirection(Random* random) {
  Eigen::Matrix<double, N, 1> v;
  do {
    for (int k = 0; k < N; ++k) v(k) = random->Gaussian();
  } while (v.norm() < 1e-12);
  return v.normalized();
}

// What the offset policies need of each group.
template <typename Group>
struct Wrong;

template <>
struct Wrong<SE3d> {
  static SE3d Offset(double translation, double rotation, Random* random) {
    const Eigen::Vector3d axis = UniformDirection<3>(random);
    const Eigen::Vector3d direction = UniformDirection<3>(random);
    return SE3d(Eigen::Quaterniond(Eigen::AngleAxisd(rotation, axis)),
                translation * direction);
  }
  // An error motion E whose g2o error [t(E); vec(q(E))] is drawn from
  // N(0, Ω⁻¹) (`factor`: the lower Cholesky factor of Ω⁻¹).
  static SE3d Error(const Matrix6d& factor, Random* random) {
    Vector6<double> z;
    for (int k = 0; k < 6; ++k) z(k) = random->Gaussian();
    const Vector6<double> e = factor * z;
    Eigen::Vector3d v = e.tail<3>();
    if (v.norm() > 1) v.normalize();  // vec(q) of a unit quaternion
    const double w = std::sqrt(std::max(0.0, 1 - v.squaredNorm()));
    return SE3d(Eigen::Quaterniond(w, v(0), v(1), v(2)), e.head<3>());
  }
};

template <>
struct Wrong<SE2d> {
  static SE2d Offset(double translation, double rotation, Random* random) {
    const double sign = random->Uniform() < 0.5 ? -1.0 : 1.0;
    return SE2d(sign * rotation, translation * UniformDirection<2>(random));
  }
  static SE2d Error(const Eigen::Matrix3d& factor, Random* random) {
    Eigen::Vector3d z;
    for (int k = 0; k < 3; ++k) z(k) = random->Gaussian();
    const Eigen::Vector3d e = factor * z;
    return SE2d(e(2), e.head<2>());
  }
};

Status CheckOptions(const OutlierOptions& options) {
  if (options.count < 0)
    return InvalidArgumentError("add_outliers must be >= 0 (got " +
                                std::to_string(options.count) + ")");
  if (NameOf(options.policy) == "unknown")
    return InvalidArgumentError("unknown outlier policy");
  if (options.group_size < 1)
    return InvalidArgumentError("outlier group_size must be >= 1 (got " +
                                std::to_string(options.group_size) + ")");
  if (options.neighborhood < 2)
    return InvalidArgumentError("outlier neighborhood must be >= 2 (got " +
                                std::to_string(options.neighborhood) + ")");
  if (!(options.offset_translation >= 0) ||
      !std::isfinite(options.offset_translation))
    return InvalidArgumentError(
        "outlier offset_translation must be finite and >= 0");
  if (!(options.offset_rotation >= 0 && options.offset_rotation <= kPi))
    return InvalidArgumentError("outlier offset_rotation must be in [0, pi]");
  return Status::Ok();
}

bool Grouped(OutlierPolicy policy) {
  return policy == OutlierPolicy::kRandomGrouped ||
         policy == OutlierPolicy::kLocalGrouped;
}
bool Local(OutlierPolicy policy) {
  return policy == OutlierPolicy::kLocal ||
         policy == OutlierPolicy::kLocalGrouped;
}

template <typename Group>
class OutlierMaker {
 public:
  OutlierMaker(const BasicPoseGraph<Group>& graph,
               const OutlierOptions& options,
               const std::vector<Group>& reference)
      : graph_(graph),
        options_(options),
        reference_(reference.empty() ? graph.poses() : reference),
        random_(Random::StreamSeed(options.seed, kOutlierStream)),
        sequence_(graph.num_vertices()) {
    std::iota(sequence_.begin(), sequence_.end(), 0);
    std::sort(sequence_.begin(), sequence_.end(), [&](int a, int b) {
      return graph.vertices()[a].id < graph.vertices()[b].id;
    });
    // The information of the edge of median trace.
    std::vector<std::pair<double, int>> traces;
    for (int e = 0; e < graph.num_edges(); ++e)
      traces.emplace_back(graph.edges()[e].information.trace(), e);
    std::nth_element(traces.begin(), traces.begin() + traces.size() / 2,
                     traces.end());
    information_ = graph.edges()[traces[traces.size() / 2].second].information;
    noise_factor_ = information_.inverse().llt().matrixL();
  }

  // Appends the outliers to *builder, one `true` per edge to *outlier.
  Status Add(BasicPoseGraphBuilder<Group>* builder,
             std::vector<bool>* outlier) {
    const int n = graph_.num_vertices();
    if (options_.count == 0) return Status::Ok();
    if (n < 2 || (n == 2 && Consecutive(0, 1)))
      return InvalidArgumentError(
          "add_outliers needs a graph with an edge and two vertices whose ids "
          "are not consecutive (a loop closure, not odometry)");
    if (options_.policy == OutlierPolicy::kRandom)
      return AddRandom(builder, outlier);
    const int needed = Grouped(options_.policy) ? options_.group_size + 2 : 3;
    if (n < needed)
      return InvalidArgumentError(
          "add_outliers: a group of " + std::to_string(options_.group_size) +
          " closures needs at least " + std::to_string(needed) + " vertices");
    const int size = Grouped(options_.policy) ? options_.group_size : 1;
    for (int added = 0; added < options_.count;) {
      const int members = std::min(size, options_.count - added);
      int a = 0, b = 0;
      if (!PickStretches(members, &a, &b))
        return InvalidArgumentError(
            "add_outliers: found no pair of stretches for the policy " +
            std::string(NameOf(options_.policy)) +
            " (the graph is too small or its ids too sparse)");
      const Group offset = Wrong<Group>::Offset(
          options_.offset_translation, options_.offset_rotation, &random_);
      const Group& anchor = reference_[sequence_[a]];
      // A world motion that carries stretch b onto the wrong place.
      const Group moved = anchor * offset * anchor.Inverse();
      for (int m = 0; m < members; ++m) {
        const int i = sequence_[a + m], j = sequence_[b + m];
        const Group measured =
            (reference_[i].Inverse() * moved * reference_[j] *
             Wrong<Group>::Error(noise_factor_, &random_))
                .Normalized();
        builder->AddEdge(graph_.vertices()[i].id, graph_.vertices()[j].id,
                         measured, information_);
        outlier->push_back(true);
      }
      added += members;
    }
    return Status::Ok();
  }

 private:
  bool Consecutive(int i, int j) const {
    const int64_t gap = graph_.vertices()[i].id - graph_.vertices()[j].id;
    return gap == 1 || gap == -1;
  }

  // The earlier AddOutliers, draw for draw.
  Status AddRandom(BasicPoseGraphBuilder<Group>* builder,
                   std::vector<bool>* outlier) {
    const double scale = TrajectoryScale(graph_.poses());
    const uint64_t n = static_cast<uint64_t>(graph_.num_vertices());
    for (int k = 0; k < options_.count; ++k) {
      uint64_t i = 0, j = 0;
      do {
        i = random_.UniformIndex(n);
        j = (i + 1 + random_.UniformIndex(n - 1)) % n;  // ≠ i
      } while (Consecutive(static_cast<int>(i), static_cast<int>(j)));
      builder->AddEdge(graph_.vertices()[i].id, graph_.vertices()[j].id,
                       Noise<Group>::RandomRelativePose(scale, &random_),
                       information_);
      outlier->push_back(true);
    }
    return Status::Ok();
  }

  // Sequence positions a, b of two stretches of `members` vertices whose
  // pairs (a+m, b+m) are no odometry: b − a at least 2 apart, within the
  // neighbourhood for the local policies.
  bool PickStretches(int members, int* a, int* b) {
    const int n = graph_.num_vertices();
    const int last = n - members;  // the largest start
    for (int attempt = 0; attempt < 1000; ++attempt) {
      const int first = static_cast<int>(random_.UniformIndex(last + 1));
      int second = 0;
      if (Local(options_.policy)) {
        const int gap =
            2 +
            static_cast<int>(random_.UniformIndex(options_.neighborhood - 1));
        second = random_.Uniform() < 0.5 ? first + gap : first - gap;
      } else {
        second = static_cast<int>(random_.UniformIndex(last + 1));
      }
      if (second < 0 || second > last || std::abs(second - first) < 2) continue;
      bool odometry = false;
      for (int m = 0; m < members && !odometry; ++m)
        odometry = Consecutive(sequence_[first + m], sequence_[second + m]);
      if (odometry) continue;
      *a = first;
      *b = second;
      return true;
    }
    return false;
  }

  const BasicPoseGraph<Group>& graph_;
  const OutlierOptions& options_;
  const std::vector<Group> reference_;
  Random random_;
  std::vector<int> sequence_;  // vertex indices in the order of their ids
  typename Noise<Group>::Information information_;
  typename Noise<Group>::Information noise_factor_;
};

template <typename Group>
Status AddOutliersTo(const BasicPoseGraph<Group>& graph,
                     const OutlierOptions& options,
                     const std::vector<Group>& reference,
                     BasicPoseGraph<Group>* out,
                     std::vector<bool>* is_outlier) {
  Status status = CheckOptions(options);
  if (!status.ok()) return status;
  if (!reference.empty() &&
      static_cast<int>(reference.size()) != graph.num_vertices())
    return InvalidArgumentError(
        "add_outliers: " + std::to_string(reference.size()) +
        " reference poses for a graph of " +
        std::to_string(graph.num_vertices()) + " vertices");
  const std::string policy =
      options.policy == OutlierPolicy::kRandom
          ? ""
          : std::string(" ") + std::string(NameOf(options.policy));
  BasicPoseGraphBuilder<Group> builder(
      graph.source() + " with " + std::to_string(options.count) + policy +
      " outliers (seed " + std::to_string(options.seed) + ")");
  builder.Reserve(graph.num_vertices(), graph.num_edges() + options.count);
  for (const auto& vertex : graph.vertices())
    builder.AddVertex(vertex.id, vertex.pose);
  for (const auto& edge : graph.edges())
    builder.AddEdge(edge.from, edge.to, edge.measurement, edge.information,
                    edge.line);
  for (const int v : graph.fixed()) builder.Fix(graph.vertices()[v].id);
  builder.KeepImpliedCount(graph.implied_vertices());
  std::vector<bool> outlier(graph.num_edges(), false);
  if (options.count > 0 && graph.num_edges() > 0) {
    OutlierMaker<Group> maker(graph, options, reference);
    status = maker.Add(&builder, &outlier);
  } else if (options.count > 0) {
    status = InvalidArgumentError(
        "add_outliers needs a graph with an edge and two vertices whose ids "
        "are not consecutive (a loop closure, not odometry)");
  }
  if (!status.ok()) return status;
  BasicPoseGraph<Group> result;
  status = builder.Build(&result);
  if (!status.ok()) return status;
  *out = std::move(result);
  if (is_outlier != nullptr) *is_outlier = std::move(outlier);
  return Status::Ok();
}

template <typename Group>
Status ScaleInformationOf(const BasicPoseGraph<Group>& graph, double factor,
                          BasicPoseGraph<Group>* out) {
  if (!(factor > 0) || !std::isfinite(factor))
    return InvalidArgumentError(
        "information scale must be finite and > 0 (got " +
        std::to_string(factor) + ")");
  BasicPoseGraphBuilder<Group> builder(graph.source());
  builder.Reserve(graph.num_vertices(), graph.num_edges());
  for (const auto& vertex : graph.vertices())
    builder.AddVertex(vertex.id, vertex.pose);
  for (const auto& edge : graph.edges())
    builder.AddEdge(edge.from, edge.to, edge.measurement,
                    factor * edge.information, edge.line);
  for (const int v : graph.fixed()) builder.Fix(graph.vertices()[v].id);
  builder.KeepImpliedCount(graph.implied_vertices());
  return builder.Build(out);
}

}  // namespace

Status AddOutliers(const PoseGraph& graph, const OutlierOptions& options,
                   const std::vector<SE3d>& reference, PoseGraph* out,
                   std::vector<bool>* is_outlier) {
  return AddOutliersTo(graph, options, reference, out, is_outlier);
}
Status AddOutliers(const PoseGraph2D& graph, const OutlierOptions& options,
                   const std::vector<SE2d>& reference, PoseGraph2D* out,
                   std::vector<bool>* is_outlier) {
  return AddOutliersTo(graph, options, reference, out, is_outlier);
}
Status AddOutliers(const PoseGraph& graph, int count, uint64_t seed,
                   PoseGraph* out, std::vector<bool>* is_outlier) {
  OutlierOptions options;
  options.count = count;
  options.seed = seed;
  return AddOutliersTo(graph, options, {}, out, is_outlier);
}
Status AddOutliers(const PoseGraph2D& graph, int count, uint64_t seed,
                   PoseGraph2D* out, std::vector<bool>* is_outlier) {
  OutlierOptions options;
  options.count = count;
  options.seed = seed;
  return AddOutliersTo(graph, options, {}, out, is_outlier);
}

Status ScaleInformation(const PoseGraph& graph, double factor, PoseGraph* out) {
  return ScaleInformationOf(graph, factor, out);
}
Status ScaleInformation(const PoseGraph2D& graph, double factor,
                        PoseGraph2D* out) {
  return ScaleInformationOf(graph, factor, out);
}

}  // namespace liegraph
