// Measures of a pose-graph estimate (see metrics.h): chordal weights, g2o χ²,
// SE-Sync objective, trajectory errors against a ground truth.
#include "liegraph/solver/metrics.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "liegraph/solver/internal/edge_sums.h"

namespace liegraph {
namespace {

constexpr double kRadiansToDegrees = 57.29577951308232;

// tr(Ω⁻¹) of a symmetric 3×3 block (lower triangle read), or +∞ when the
// block is not positive definite or not finite.
double TraceOfInverse(const Eigen::Matrix3d& block) {
  if (!block.allFinite()) return HUGE_VAL;
  const Eigen::LLT<Eigen::Matrix3d> llt(block);
  if (llt.info() != Eigen::Success) return HUGE_VAL;
  const double trace = llt.solve(Eigen::Matrix3d::Identity()).diagonal().sum();
  return std::isfinite(trace) && trace > 0 ? trace : HUGE_VAL;
}

using internal::SumOverEdges;

// A vertex of the estimate and the truth vertex with the same id.
struct Match {
  int64_t id;
  int estimate;
  int truth;
};

// The matches sorted by id; invalid input for a non-finite matched pose.
Status MatchById(const PoseGraph& estimate, const PoseGraph& truth,
                 std::vector<Match>* matches) {
  for (int k = 0; k < estimate.num_vertices(); ++k) {
    const int64_t id = estimate.vertices()[k].id;
    const int t = truth.IndexOf(id);
    if (t < 0) continue;
    if (!estimate.vertices()[k].pose.IsFinite() ||
        !truth.vertices()[t].pose.IsFinite())
      return InvalidInputError("vertex " + std::to_string(id) +
                               " has a non-finite pose");
    matches->push_back(Match{id, k, t});
  }
  std::sort(matches->begin(), matches->end(),
            [](const Match& a, const Match& b) { return a.id < b.id; });
  return Status::Ok();
}

// The rigid motion that moves the estimate's matched positions onto the
// truth's in the least-squares sense (Horn/Umeyama, det +1, no scale).
SE3d RigidAlignment(const PoseGraph& estimate, const PoseGraph& truth,
                    const std::vector<Match>& matches) {
  Eigen::Vector3d mean_estimate = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_truth = Eigen::Vector3d::Zero();
  for (const Match& match : matches) {
    mean_estimate += estimate.vertices()[match.estimate].pose.translation();
    mean_truth += truth.vertices()[match.truth].pose.translation();
  }
  mean_estimate /= static_cast<double>(matches.size());
  mean_truth /= static_cast<double>(matches.size());
  Eigen::Matrix3d cross_covariance = Eigen::Matrix3d::Zero();
  for (const Match& match : matches) {
    cross_covariance +=
        (truth.vertices()[match.truth].pose.translation() - mean_truth) *
        (estimate.vertices()[match.estimate].pose.translation() - mean_estimate)
            .transpose();
  }
  const Eigen::Matrix3d rotation = so3::NearestRotation(cross_covariance);
  return SE3d(rotation, mean_truth - rotation * mean_estimate);
}

}  // namespace

ChordalWeights ChordalWeightsOf(const Matrix6d& information) {
  const Eigen::Matrix3d translation_block = information.topLeftCorner<3, 3>();
  const Eigen::Matrix3d rotation_block = information.bottomRightCorner<3, 3>();
  // 3 / +∞ is 0: a degenerate block contributes nothing.
  return ChordalWeights{3.0 / (2.0 * TraceOfInverse(rotation_block)),
                        3.0 / TraceOfInverse(translation_block)};
}

double G2oChi2(const PoseGraph& graph, const std::vector<SE3d>& poses) {
  return SumOverEdges(
      graph, poses, [](const Edge& edge, const SE3d& gi, const SE3d& gj) {
        const SE3d error = edge.measurement.Inverse() * (gi.Inverse() * gj);
        Vector6<double> e;
        e.head<3>() = error.translation();
        e.tail<3>() = error.rotation().vec();  // w ≥ 0
        return e.dot(edge.information * e);
      });
}

double ChordalObjective(const PoseGraph& graph,
                        const std::vector<SE3d>& poses) {
  return SumOverEdges(
      graph, poses, [](const Edge& edge, const SE3d& gi, const SE3d& gj) {
        const ChordalWeights w = ChordalWeightsOf(edge.information);
        const Eigen::Matrix3d Ri = gi.RotationMatrix();
        const Eigen::Matrix3d rotation_residual =
            gj.RotationMatrix() - Ri * edge.measurement.RotationMatrix();
        const Eigen::Vector3d translation_residual =
            gj.translation() - gi.translation() -
            Ri * edge.measurement.translation();
        return w.kappa * rotation_residual.squaredNorm() +
               w.tau * translation_residual.squaredNorm();
      });
}

Status CompareToGroundTruth(const PoseGraph& estimate, const PoseGraph& truth,
                            TrajectoryErrors* errors) {
  if (errors == nullptr) return InvalidArgumentError("errors must not be null");
  *errors = TrajectoryErrors();
  std::vector<Match> matches;
  const Status matched = MatchById(estimate, truth, &matches);
  if (!matched.ok()) return matched;
  const int m = static_cast<int>(matches.size());
  if (m < 3) {
    return InvalidInputError("only " + std::to_string(m) +
                             " vertices match the ground truth by id (need 3)");
  }
  const SE3d alignment = RigidAlignment(estimate, truth, matches);
  double position_sum = 0;
  double angle_sum = 0;
  double relative_sum = 0;
  for (int k = 0; k < m; ++k) {
    const SE3d& truth_pose = truth.vertices()[matches[k].truth].pose;
    const SE3d& estimate_pose = estimate.vertices()[matches[k].estimate].pose;
    const SE3d aligned = alignment * estimate_pose;
    position_sum +=
        (aligned.translation() - truth_pose.translation()).squaredNorm();
    const double angle =
        so3::LogQuaternion(
            Eigen::Quaterniond(truth_pose.rotation().conjugate() *
                               aligned.rotation()))
            .norm();
    angle_sum += angle * angle;
    if (k + 1 == m) continue;
    const SE3d truth_motion =
        truth_pose.Inverse() * truth.vertices()[matches[k + 1].truth].pose;
    const SE3d estimate_motion =
        estimate_pose.Inverse() *
        estimate.vertices()[matches[k + 1].estimate].pose;
    relative_sum +=
        (truth_motion.Inverse() * estimate_motion).translation().squaredNorm();
  }
  errors->matched = m;
  errors->ate_rmse_m = std::sqrt(position_sum / m);
  errors->rotation_rmse_deg = kRadiansToDegrees * std::sqrt(angle_sum / m);
  errors->rpe_rmse_m = std::sqrt(relative_sum / (m - 1));
  return Status::Ok();
}

OutlierClassification ClassifyOutliers(const PoseGraph& graph,
                                       const std::vector<int>& outlier_edges,
                                       const PoseGraph& truth) {
  // The true edges, by their ends (as ids, unordered), with multiplicity.
  std::map<std::pair<int64_t, int64_t>, int> true_edges;
  const auto key = [](int64_t a, int64_t b) {
    return std::make_pair(std::min(a, b), std::max(a, b));
  };
  for (const Edge& edge : truth.edges()) ++true_edges[key(edge.from, edge.to)];
  std::vector<char> truly_outlier(graph.num_edges(), 0);
  OutlierClassification result;
  for (int e = 0; e < graph.num_edges(); ++e) {
    const Edge& edge = graph.edges()[e];
    int& count = true_edges[key(edge.from, edge.to)];
    if (count > 0) {
      --count;
    } else {
      truly_outlier[e] = 1;
      ++result.true_outliers;
    }
  }
  result.found = static_cast<int>(outlier_edges.size());
  for (const int e : outlier_edges) result.true_positives += truly_outlier[e];
  if (result.found > 0)
    result.precision =
        static_cast<double>(result.true_positives) / result.found;
  if (result.true_outliers > 0)
    result.recall =
        static_cast<double>(result.true_positives) / result.true_outliers;
  return result;
}

}  // namespace liegraph
