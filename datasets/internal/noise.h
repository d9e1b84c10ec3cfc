// What the generators need of each dimension's group: Gaussian noise in the
// tangent space, random relative poses, the information of given sigmas,
// and the trajectory's extent. Shared by generate.cc and outliers.cc.
#ifndef LIEGRAPH_DATASETS_INTERNAL_NOISE_H_
#define LIEGRAPH_DATASETS_INTERNAL_NOISE_H_

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "liegraph/datasets/internal/random.h"
#include "liegraph/manifold/eigen_types.h"
#include "liegraph/manifold/se2.h"
#include "liegraph/manifold/se3.h"

namespace liegraph {
namespace internal {

// Independent random streams (Random::StreamSeed).
enum Stream : uint64_t {
  kShapeStream = 1,
  kNoiseStream = 2,
  kOutlierStream = 3
};

// The diagonal of the bounding box of the positions (at least 1 m).
template <typename Group>
double TrajectoryScale(const std::vector<Group>& poses) {
  if (poses.empty()) return 1.0;
  auto low = poses[0].translation(), high = low;
  for (const Group& pose : poses) {
    low = low.cwiseMin(pose.translation());
    high = high.cwiseMax(pose.translation());
  }
  return std::max(1.0, (high - low).norm());
}

// What the generator needs of each dimension's group.
template <typename Group>
struct Noise;

template <>
struct Noise<SE3d> {
  using Information = Matrix6d;
  static SE3d FromTrajectory(const SE3d& pose) { return pose; }
  // Z_true · Exp([n_v; n_ω]).
  static SE3d Perturb(const SE3d& exact, double translation_sigma,
                      double rotation_sigma, Random* random) {
    Vector6<double> xi;
    for (int k = 0; k < 3; ++k) xi(k) = translation_sigma * random->Gaussian();
    for (int k = 3; k < 6; ++k) xi(k) = rotation_sigma * random->Gaussian();
    return (exact * se3::Exp(xi)).Normalized();
  }
  static SE3d RandomRelativePose(double scale, Random* random) {
    const Eigen::Quaterniond rotation = random->UniformRotation();
    Eigen::Vector3d translation;
    for (int k = 0; k < 3; ++k)
      translation(k) = random->Uniform(-0.5 * scale, 0.5 * scale);
    return SE3d(rotation, translation);
  }
  // diag((1/σ_t)² I, (2/σ_r)² I): see generate.h. Computed as squares of
  // the inverses, which round better (400, not 399.99999999999994, for
  // 0.05).
  static Matrix6d InformationFromSigmas(double translation_sigma,
                                        double rotation_sigma) {
    const double inverse_translation_sigma = 1.0 / translation_sigma;
    const double inverse_half_rotation_sigma = 2.0 / rotation_sigma;
    Matrix6d information = Matrix6d::Zero();
    information.topLeftCorner<3, 3>().diagonal().setConstant(
        inverse_translation_sigma * inverse_translation_sigma);
    information.bottomRightCorner<3, 3>().diagonal().setConstant(
        inverse_half_rotation_sigma * inverse_half_rotation_sigma);
    return information;
  }
};

template <>
struct Noise<SE2d> {
  using Information = Eigen::Matrix3d;
  // The yaw and position of a pose of a planar trajectory.
  static SE2d FromTrajectory(const SE3d& pose) {
    const Eigen::Matrix3d R = pose.RotationMatrix();
    return SE2d(std::atan2(R(1, 0), R(0, 0)), pose.translation().head<2>());
  }
  static SE2d Perturb(const SE2d& exact, double translation_sigma,
                      double rotation_sigma, Random* random) {
    Eigen::Vector3d xi;
    for (int k = 0; k < 2; ++k) xi(k) = translation_sigma * random->Gaussian();
    xi(2) = rotation_sigma * random->Gaussian();
    return exact * se2::Exp(xi);
  }
  static SE2d RandomRelativePose(double scale, Random* random) {
    const double angle = random->Uniform(-so2::kPi, so2::kPi);
    Eigen::Vector2d translation;
    for (int k = 0; k < 2; ++k)
      translation(k) = random->Uniform(-0.5 * scale, 0.5 * scale);
    return SE2d(angle, translation);
  }
  // diag((1/σ_t)², (1/σ_t)², (1/σ_r)²) over [x, y, θ].
  static Eigen::Matrix3d InformationFromSigmas(double translation_sigma,
                                               double rotation_sigma) {
    const double inverse_translation_sigma = 1.0 / translation_sigma;
    const double inverse_rotation_sigma = 1.0 / rotation_sigma;
    return Eigen::Vector3d(
               inverse_translation_sigma * inverse_translation_sigma,
               inverse_translation_sigma * inverse_translation_sigma,
               inverse_rotation_sigma * inverse_rotation_sigma)
        .asDiagonal();
  }
};

}  // namespace internal
}  // namespace liegraph

#endif  // LIEGRAPH_DATASETS_INTERNAL_NOISE_H_
