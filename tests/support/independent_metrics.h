// The g2o χ² and the SE-Sync objective computed a second way, for tests to
// check the library's against: through 4×4 matrices, Eigen's angle–axis of
// the error rotation, and explicit inverses of the information blocks.
#ifndef LIEGRAPH_TESTS_SUPPORT_INDEPENDENT_METRICS_H_
#define LIEGRAPH_TESTS_SUPPORT_INDEPENDENT_METRICS_H_

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <vector>

#include "liegraph/core/pose_graph.h"

namespace liegraph {
namespace testing {

// eᵀΩe of one edge, e = [t(E); sin(θ/2)·axis(E)], E = Z⁻¹ g_i⁻¹ g_j, the
// angle θ ∈ [0, π] (so the quaternion's w = cos(θ/2) ≥ 0).
inline double IndependentEdgeChi2(const SE3d& gi, const SE3d& gj,
                                  const SE3d& z, const Matrix6d& information) {
  const Eigen::Matrix4d E =
      z.Matrix().inverse() * gi.Matrix().inverse() * gj.Matrix();
  const Eigen::AngleAxisd angle_axis(Eigen::Matrix3d(E.topLeftCorner<3, 3>()));
  Vector6d e;
  e.head<3>() = E.topRightCorner<3, 1>();
  e.tail<3>() = std::sin(angle_axis.angle() / 2) * angle_axis.axis();
  return e.dot(information * e);
}

// κ‖R_j − R_i R̃‖²_F + τ‖t_j − t_i − R_i t̃‖² of one edge, κ = 3/(2 tr(Ω_R⁻¹)),
// τ = 3/tr(Ω_t⁻¹).
inline double IndependentEdgeChordal(const SE3d& gi, const SE3d& gj,
                                     const SE3d& z,
                                     const Matrix6d& information) {
  const Eigen::Matrix3d t_block = information.topLeftCorner<3, 3>();
  const Eigen::Matrix3d r_block = information.bottomRightCorner<3, 3>();
  const double tau = 3.0 / t_block.inverse().trace();
  const double kappa = 3.0 / (2.0 * r_block.inverse().trace());
  const Eigen::Matrix4d Gi = gi.Matrix(), Gj = gj.Matrix(), Z = z.Matrix();
  const Eigen::Matrix3d Ri = Gi.topLeftCorner<3, 3>();
  const Eigen::Matrix3d D =
      Gj.topLeftCorner<3, 3>() - Ri * Z.topLeftCorner<3, 3>();
  const Eigen::Vector3d d = Gj.topRightCorner<3, 1>() -
                            Gi.topRightCorner<3, 1>() -
                            Ri * Z.topRightCorner<3, 1>();
  return kappa * (D.array() * D.array()).sum() + tau * d.squaredNorm();
}

// The sums over the graph's edges at `poses` (indexed like its vertices).
inline double IndependentG2oChi2(const PoseGraph& graph,
                                 const std::vector<SE3d>& poses) {
  double sum = 0;
  for (int e = 0; e < graph.num_edges(); ++e)
    sum += IndependentEdgeChi2(poses[graph.ends(e).from],
                               poses[graph.ends(e).to],
                               graph.edges()[e].measurement,
                               graph.edges()[e].information);
  return sum;
}

inline double IndependentChordalObjective(const PoseGraph& graph,
                                          const std::vector<SE3d>& poses) {
  double sum = 0;
  for (int e = 0; e < graph.num_edges(); ++e)
    sum += IndependentEdgeChordal(poses[graph.ends(e).from],
                                  poses[graph.ends(e).to],
                                  graph.edges()[e].measurement,
                                  graph.edges()[e].information);
  return sum;
}

}  // namespace testing
}  // namespace liegraph

#endif  // LIEGRAPH_TESTS_SUPPORT_INDEPENDENT_METRICS_H_
