// Tests of manifold/se3.h: the pose type, Exp against the 4×4 matrix
// exponential series (which pins the note's misprinted eq. 59), Log, the
// adjoints, the Jacobians against central differences and their identities,
// interpolation, and finite results for extreme inputs.
#include "liegraph/manifold/se3.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "liegraph/tests/support/lie_test_support.h"

namespace liegraph {
namespace {

using testing::CentralDifference;
using testing::kPi;
using testing::RandomPose;
using testing::RandomTwist;
using testing::RandomUnitVector;
using testing::RelativeError;
using testing::SpecialAngles;

using Vec3 = Eigen::Vector3d;
using Vec6 = Vector6<double>;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Mat6 = Matrix6<double>;

std::vector<Vec6> TestTwists() {
  std::mt19937_64 rng(17);
  std::vector<Vec6> result;
  for (double theta : SpecialAngles()) {
    for (int k = 0; k < 4; ++k) {
      Vec6 xi;
      xi.head<3>() = 2.0 * testing::RandomVector3(&rng);
      xi.tail<3>() = theta * RandomUnitVector(&rng);
      result.push_back(xi);
    }
    Vec6 pure_rotation = Vec6::Zero();
    pure_rotation.tail<3>() = theta * Vec3::UnitZ();
    result.push_back(pure_rotation);
  }
  Vec6 pure_translation = Vec6::Zero();
  pure_translation.head<3>() = Vec3(1, -2, 3);
  result.push_back(pure_translation);
  for (int k = 0; k < 200; ++k) result.push_back(RandomTwist(&rng));
  return result;
}

// exp(ξ̂) by the power series of the 4×4 matrix (note eq. 58), long double.
Mat4 MatrixExponentialSeries(const Vec6& xi) {
  using M = Eigen::Matrix<long double, 4, 4>;
  const M X = se3::Hat(xi.cast<long double>());
  M sum = M::Identity(), term = M::Identity();
  for (int k = 1; k < 80; ++k) {
    term = (term * X) / static_cast<long double>(k);
    sum += term;
    if (term.norm() < 1e-30L) break;
  }
  return sum.cast<double>();
}

TEST(Se3Exp, MatchesTheMatrixExponentialSeries) {
  for (const Vec6& xi : TestTwists()) {
    const Mat4 expected = MatrixExponentialSeries(xi);
    EXPECT_LT((se3::Exp(xi).Matrix() - expected).norm(),
              1e-13 * std::max(1.0, xi.norm()))
        << xi.transpose();
  }
}

TEST(Se3Exp, CorrectedEquation59AndTheMisprint) {
  // docs/math.md: the translation is ((I − Exp(ω̂)) ω̂ v + ω ωᵀ v) / ‖ω‖²; the
  // note divides by ‖ω‖, which agrees only when ‖ω‖ = 1.
  const Vec3 v(0.3, -1.2, 2.0);
  for (double theta : {0.3, 1.0, 2.5}) {
    const Vec3 w = theta * Vec3(1, 2, -2).normalized();
    Vec6 xi;
    xi << v, w;
    const Mat3 R = so3::Exp(w);
    const Vec3 numerator =
        (Mat3::Identity() - R) * so3::Hat(w) * v + w * w.dot(v);
    const Vec3 truth = MatrixExponentialSeries(xi).topRightCorner<3, 1>();
    EXPECT_LT((numerator / w.squaredNorm() - truth).norm(), 1e-14);
    EXPECT_LT((se3::Exp(xi).translation() - truth).norm(), 1e-14);
    const double misprint_error = (numerator / w.norm() - truth).norm();
    if (theta == 1.0) {
      EXPECT_LT(misprint_error, 1e-14);
    } else {
      EXPECT_GT(misprint_error, 1e-2);
    }
  }
}

TEST(Se3Log, InvertsExp) {
  for (const Vec6& xi : TestTwists()) {
    const SE3d g = se3::Exp(xi);
    if (xi.tail<3>().norm() <= kPi - 1e-9) {
      EXPECT_LT((se3::Log(g) - xi).norm(), 1e-12 * std::max(1.0, xi.norm()))
          << xi.transpose();
    }
    EXPECT_LT((se3::Exp(se3::Log(g)).Matrix() - g.Matrix()).norm(),
              1e-13 * std::max(1.0, xi.norm()));
  }
}

TEST(Se3Log, FusedInverseJacobianEqualsTheSeparateOne) {
  for (const Vec6& xi : TestTwists()) {
    if (xi.tail<3>().norm() > kPi - 1e-9) continue;
    const SE3d g = se3::Exp(xi);
    Mat6 J;
    const Vec6 log = se3::Log(g, &J);
    EXPECT_EQ(log, se3::Log(g));
    EXPECT_LT((J - se3::RightJacobianInverse(log)).norm(),
              1e-14 * std::max(1.0, log.squaredNorm()));
  }
}

TEST(Se3Pose, CompositionInverseAndActions) {
  std::mt19937_64 rng(3);
  for (int k = 0; k < 100; ++k) {
    const SE3d a = RandomPose(&rng), b = RandomPose(&rng);
    EXPECT_LT(((a * b).Matrix() - a.Matrix() * b.Matrix()).norm(), 1e-13);
    EXPECT_LT((a.Inverse().Matrix() - a.Matrix().inverse()).norm(), 1e-13);
    EXPECT_LT(((a * a.Inverse()).Matrix() - Mat4::Identity()).norm(), 1e-14);
    const Vec3 x = testing::RandomVector3(&rng);
    EXPECT_LT(
        (a.TransformPoint(x) - (a.Matrix() * x.homogeneous()).head<3>()).norm(),
        1e-13);
    Eigen::Vector4d free_vector;
    free_vector << x, 0.0;
    EXPECT_LT((a.RotateVector(x) - (a.Matrix() * free_vector).head<3>()).norm(),
              1e-14);
    EXPECT_LT((SE3d::FromMatrix(a.Matrix()).Matrix() - a.Matrix()).norm(),
              1e-14);
    double array[7];
    a.ToArray(array);
    EXPECT_EQ(SE3d::FromArray(array).Matrix(), a.Matrix());
    EXPECT_GE((a * b).rotation().w(), 0.0);
  }
  // The storage order [tx ty tz qx qy qz qw]; non-unit quaternions normalised.
  const double raw[7] = {1, 2, 3, 0, 0, 2, 0};  // 2·(half-turn about z)
  const SE3d g = SE3d::FromArray(raw);
  EXPECT_EQ(g.translation(), Vec3(1, 2, 3));
  EXPECT_LT((g.RotationMatrix() -
             Eigen::Vector3d(-1, -1, 1).asDiagonal().toDenseMatrix())
                .norm(),
            1e-15);
}

TEST(Se3Hat, VeeInvertsHat) {
  std::mt19937_64 rng(4);
  for (int k = 0; k < 20; ++k) {
    const Vec6 xi = RandomTwist(&rng);
    EXPECT_EQ(se3::Vee(se3::Hat(xi)), xi);
    EXPECT_EQ(se3::Hat(xi).row(3), Eigen::RowVector4d::Zero());
  }
}

TEST(Se3Adjoint, ConjugatesTwistsAndIsAHomomorphism) {
  std::mt19937_64 rng(5);
  for (int k = 0; k < 100; ++k) {
    const SE3d g = RandomPose(&rng), h = RandomPose(&rng);
    const Vec6 xi = RandomTwist(&rng, 2.0);
    // Ad_g ξ = Vee(g ξ̂ g⁻¹) and g Exp(ξ) g⁻¹ = Exp(Ad_g ξ).
    const Mat6 A = se3::Adjoint(g);
    EXPECT_LT((A * xi -
               se3::Vee(Mat4(g.Matrix() * se3::Hat(xi) * g.Inverse().Matrix())))
                  .norm(),
              1e-12);
    EXPECT_LT(((g * se3::Exp(xi) * g.Inverse()).Matrix() -
               se3::Exp(Vec6(A * xi)).Matrix())
                  .norm(),
              1e-11);
    EXPECT_LT((se3::Adjoint(g * h) - A * se3::Adjoint(h)).norm(), 1e-12);
    EXPECT_LT((se3::Adjoint(g.Inverse()) - A.inverse()).norm(), 1e-11);
    // ad(ξ) η = Vee([ξ̂, η̂]).
    const Vec6 eta = RandomTwist(&rng);
    const Mat4 X = se3::Hat(xi), Y = se3::Hat(eta);
    EXPECT_LT(
        (se3::SmallAdjoint(xi) * eta - se3::Vee(Mat4(X * Y - Y * X))).norm(),
        1e-12);
  }
}

Mat6 NumericRightJacobian(const Vec6& xi) {
  const SE3d inverse = se3::Exp(xi).Inverse();
  return CentralDifference<6, 6>(
      [&](const Vec6& d) { return se3::Log(inverse * se3::Exp(Vec6(xi + d))); },
      Vec6::Zero().eval());
}
Mat6 NumericLeftJacobian(const Vec6& xi) {
  const SE3d inverse = se3::Exp(xi).Inverse();
  return CentralDifference<6, 6>(
      [&](const Vec6& d) { return se3::Log(se3::Exp(Vec6(xi + d)) * inverse); },
      Vec6::Zero().eval());
}

TEST(Se3Jacobians, MatchCentralDifferences) {
  for (const Vec6& xi : TestTwists()) {
    const Mat6 Jr = NumericRightJacobian(xi), Jl = NumericLeftJacobian(xi);
    EXPECT_LT(RelativeError(se3::RightJacobian(xi), Jr), 1e-6)
        << xi.transpose();
    EXPECT_LT(RelativeError(se3::LeftJacobian(xi), Jl), 1e-6) << xi.transpose();
    EXPECT_LT(RelativeError(se3::RightJacobianInverse(xi), Mat6(Jr.inverse())),
              1e-6);
    EXPECT_LT(RelativeError(se3::LeftJacobianInverse(xi), Mat6(Jl.inverse())),
              1e-6);
    if (xi.tail<3>().norm() < kPi - 1e-3) {
      // d Log(g Exp(δ)) / dδ at δ = 0 is Jr⁻¹(Log g).
      const SE3d g = se3::Exp(xi);
      const Mat6 dlog = CentralDifference<6, 6>(
          [&](const Vec6& d) { return se3::Log(g * se3::Exp(d)); },
          Vec6::Zero().eval());
      EXPECT_LT(RelativeError(se3::RightJacobianInverse(xi), dlog), 1e-6)
          << xi.transpose();
    }
  }
}

// Σ_k (s·ad ξ)^k / (k + 1)! in long double, with ad(ξ) = [ω̂ v̂; 0 ω̂] built
// here: Jl(ξ) for s = +1, Jr(ξ) for s = −1 (an independent reference for
// both, which the library computes one from the other).
Mat6 JacobianSeries(const Vec6& xi, int s) {
  using M = Eigen::Matrix<long double, 6, 6>;
  const Eigen::Matrix<long double, 6, 1> x = xi.cast<long double>();
  M ad = M::Zero();
  ad.topLeftCorner<3, 3>() =
      so3::Hat(Eigen::Matrix<long double, 3, 1>(x.tail<3>()));
  ad.bottomRightCorner<3, 3>() = ad.topLeftCorner<3, 3>();
  ad.topRightCorner<3, 3>() =
      so3::Hat(Eigen::Matrix<long double, 3, 1>(x.head<3>()));
  ad *= static_cast<long double>(s);
  M sum = M::Identity(), power = M::Identity();
  long double factorial = 1;
  for (int k = 1; k < 100; ++k) {
    power = power * ad;
    factorial *= k + 1;
    const M term = power / factorial;
    sum += term;
    if (term.norm() < 1e-30L * (1 + sum.norm())) break;
  }
  return sum.cast<double>();
}

TEST(Se3Jacobians, EqualTheirSeries) {
  for (const Vec6& xi : TestTwists()) {
    EXPECT_LT(RelativeError(se3::LeftJacobian(xi), JacobianSeries(xi, 1)),
              1e-13)
        << xi.transpose();
    EXPECT_LT(RelativeError(se3::RightJacobian(xi), JacobianSeries(xi, -1)),
              1e-13)
        << xi.transpose();
  }
}

TEST(Se3Jacobians, Identities) {
  for (const Vec6& xi : TestTwists()) {
    const Mat6 Jr = se3::RightJacobian(xi), Jl = se3::LeftJacobian(xi);
    const double scale = std::max(1.0, xi.squaredNorm());
    EXPECT_LT((se3::Adjoint(se3::Exp(xi)) * Jr - Jl).norm(), 1e-13 * scale)
        << xi.transpose();
    EXPECT_LT((Jr * se3::RightJacobianInverse(xi) - Mat6::Identity()).norm(),
              1e-12 * scale);
    EXPECT_LT((Jl * se3::LeftJacobianInverse(xi) - Mat6::Identity()).norm(),
              1e-12 * scale);
  }
}

TEST(Se3Interpolate, FollowsTheGeodesic) {
  std::mt19937_64 rng(8);
  for (int k = 0; k < 50; ++k) {
    const SE3d g0 = RandomPose(&rng);
    const SE3d g1 = g0 * se3::Exp(RandomTwist(&rng, 3.0));
    EXPECT_LT((se3::Interpolate(g0, g1, 0.0).Matrix() - g0.Matrix()).norm(),
              1e-14);
    EXPECT_LT((se3::Interpolate(g0, g1, 1.0).Matrix() - g1.Matrix()).norm(),
              1e-12);
    // Equal steps: the midpoint is as far (in twist) from both ends.
    const SE3d mid = se3::Interpolate(g0, g1, 0.5);
    EXPECT_LT(
        (se3::Log(g0.Inverse() * mid) - se3::Log(mid.Inverse() * g1)).norm(),
        1e-11);
  }
}

TEST(Se3Numerics, NoNanOrInfForAnyFiniteInput) {
  const double big = 1e300;
  const std::vector<Vec6> inputs = {
      (Vec6() << 0, 0, 0, 0, 0, 0).finished(),
      (Vec6() << 1e-300, 0, 0, 1e-300, 0, 0).finished(),
      (Vec6() << 1e10, -1e10, 1, 1e6, 0, 1).finished(),
      (Vec6() << 1e100, 1, 1, 1e100, -1e100, 3).finished(),
      (Vec6() << 1, 2, 3, big, big, -big).finished(),
      (Vec6() << 1e150, -1e150, 1e150, 2 * kPi, 0, 0).finished(),
  };
  for (const Vec6& xi : inputs) {
    const SE3d g = se3::Exp(xi);
    EXPECT_TRUE(g.Matrix().allFinite()) << xi.transpose();
    EXPECT_TRUE(se3::Log(g).allFinite()) << xi.transpose();
    EXPECT_TRUE(se3::LeftJacobian(xi).allFinite()) << xi.transpose();
    EXPECT_TRUE(se3::RightJacobian(xi).allFinite()) << xi.transpose();
    EXPECT_TRUE(se3::LeftJacobianInverse(xi).allFinite()) << xi.transpose();
    EXPECT_TRUE(se3::RightJacobianInverse(xi).allFinite()) << xi.transpose();
    EXPECT_TRUE(se3::Adjoint(g).allFinite());
    EXPECT_TRUE(se3::SmallAdjoint(xi).allFinite()) << xi.transpose();
    for (const SE3d& from : {SE3d(), se3::Exp(Vec6(0.5 * xi))})
      for (const double s : {0.0, 0.3, 1.0})
        EXPECT_TRUE(se3::Interpolate(from, g, s).Matrix().allFinite())
            << xi.transpose() << " s " << s;
  }
  // The large-angle coupling block agrees with the ordinary one where both
  // are accurate (θ² just below the switch, evaluated in long double).
  const Vec3 v(0.5, -1, 2), axis = Vec3(1, 1, -1).normalized();
  const double theta = 1e6 * (1 + 1e-9);
  using L = long double;
  const L t = theta;
  const Eigen::Matrix<L, 3, 3> V = so3::Hat(v.cast<L>()),
                               W = so3::Hat(Vec3(theta * axis).cast<L>());
  const L c1 = (t - sinl(t)) / (t * t * t),
          c2 = (t * t / 2 + cosl(t) - 1) / (t * t * t * t),
          c3 = (2 * t - 3 * sinl(t) + t * cosl(t)) / (2 * t * t * t * t * t);
  const Eigen::Matrix<L, 3, 3> Q =
      V / 2 + c1 * (W * V + V * W + W * V * W) +
      c2 * (W * W * V + V * W * W - 3 * W * V * W) +
      c3 * (W * V * W * W + W * W * V * W);
  EXPECT_LT((se3::internal::LeftJacobianCoupling(v, Vec3(theta * axis)) -
             Q.cast<double>())
                .norm(),
            1e-12);
}

}  // namespace
}  // namespace liegraph
