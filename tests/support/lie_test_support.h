// Shared helpers for tests of the Lie core: random draws, the special angles
// every Jacobian is checked at, and central differences.
#ifndef LIEGRAPH_TESTS_SUPPORT_LIE_TEST_SUPPORT_H_
#define LIEGRAPH_TESTS_SUPPORT_LIE_TEST_SUPPORT_H_

#include <Eigen/Core>
#include <cmath>
#include <random>
#include <vector>

#include "liegraph/manifold/se3.h"

namespace liegraph {
namespace testing {

inline constexpr double kPi = 3.14159265358979323846;

// The angles at which every function and Jacobian is checked: 0, tiny,
// around the series cut-over (θ = 1), generic, and close to / at π.
inline std::vector<double> SpecialAngles() {
  return {0.0,        1e-15, 1e-12,      1e-8,    1e-4,       1e-2,       0.5,
          1.0 - 1e-9, 1.0,   1.0 + 1e-9, kPi / 2, kPi - 1e-6, kPi - 1e-9, kPi};
}

// Uniform in [−1, 1]³ from the test's own generator (not Eigen's Random(),
// which draws from the global std::rand state and so depends on run order).
inline Eigen::Vector3d RandomVector3(std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return Eigen::Vector3d(u(*rng), u(*rng), u(*rng));
}

// A uniformly random unit quaternion (normalised 4-D Gaussian).
inline Eigen::Quaterniond RandomQuaternion(std::mt19937_64* rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(*rng), n(*rng), n(*rng), n(*rng)).normalized();
}

inline Eigen::Vector3d RandomUnitVector(std::mt19937_64* rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d u(n(*rng), n(*rng), n(*rng));
  return u.normalized();
}

// A rotation vector with a uniformly random axis and angle in [0, max_angle].
inline Eigen::Vector3d RandomRotationVector(std::mt19937_64* rng,
                                            double max_angle = kPi) {
  std::uniform_real_distribution<double> u(0.0, max_angle);
  return RandomUnitVector(rng) * u(*rng);
}

inline Vector6<double> RandomTwist(std::mt19937_64* rng, double max_angle = kPi,
                                   double translation_scale = 3.0) {
  std::normal_distribution<double> n(0.0, translation_scale);
  Vector6<double> xi;
  xi.head<3>() = Eigen::Vector3d(n(*rng), n(*rng), n(*rng));
  xi.tail<3>() = RandomRotationVector(rng, max_angle);
  return xi;
}

// exp of a Gaussian twist: translation and rotation parts with standard
// deviations translation_scale and rotation_scale (the solver tests' draw).
inline SE3d RandomPose(std::mt19937* rng, double rotation_scale,
                       double translation_scale) {
  std::normal_distribution<double> normal;
  Vector6<double> xi;
  for (int k = 0; k < 3; ++k) xi(k) = translation_scale * normal(*rng);
  for (int k = 3; k < 6; ++k) xi(k) = rotation_scale * normal(*rng);
  return se3::Exp(xi);
}

inline SE3d RandomPose(std::mt19937_64* rng) {
  return se3::Exp(RandomTwist(rng));
}

// Central differences of f: R^n -> R^m at x (fixed sizes), step h.
template <int M, int N, typename F>
Eigen::Matrix<double, M, N> CentralDifference(
    const F& f, const Eigen::Matrix<double, N, 1>& x, double h = 1e-6) {
  Eigen::Matrix<double, M, N> J;
  for (int k = 0; k < N; ++k) {
    Eigen::Matrix<double, N, 1> xp = x, xm = x;
    xp(k) += h;
    xm(k) -= h;
    J.col(k) = (f(xp) - f(xm)) / (2 * h);
  }
  return J;
}

// ‖a − b‖ / max(1, ‖b‖): the relative error used for Jacobians.
template <typename A, typename B>
double RelativeError(const A& a, const B& b) {
  return (a - b).norm() / std::max(1.0, static_cast<double>(b.norm()));
}

}  // namespace testing
}  // namespace liegraph

#endif  // LIEGRAPH_TESTS_SUPPORT_LIE_TEST_SUPPORT_H_
