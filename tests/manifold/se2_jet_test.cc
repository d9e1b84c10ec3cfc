// The planar Lie core instantiated with ceres::Jet: automatic derivatives
// through so2/se2 Exp and Log are finite and equal the analytic Jacobians at
// every signed special angle, θ = 0 and the tiny angles included (where a
// closed form such as sin ω/ω would give 0/0 and NaN derivatives), and
// through the angle normalisation at and beyond ±π.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "liegraph/manifold/se2.h"
#include "liegraph/tests/support/lie_test_support.h"

namespace liegraph {
namespace {

using testing::kPi;
using testing::RelativeError;
using testing::SpecialAngles;

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat2 = Eigen::Matrix2d;
using Mat3 = Eigen::Matrix3d;
using Jet1 = ceres::Jet<double, 1>;
using Jet3 = ceres::Jet<double, 3>;
using JetVec3 = Eigen::Matrix<Jet3, 3, 1>;

// x with the k-th coordinate's derivative seeded as e_k.
JetVec3 Seed(const Vec3& x) {
  JetVec3 result;
  for (int k = 0; k < 3; ++k) result(k) = Jet3(x(k), k);
  return result;
}

Mat3 Derivatives(const JetVec3& y) {
  Mat3 D;
  for (int r = 0; r < 3; ++r) D.row(r) = y(r).v.transpose();
  return D;
}

// The stored numbers [x y θ] of a Jet pose.
JetVec3 Stored(const SE2<Jet3>& g) {
  JetVec3 out;
  g.ToArray(out.data());
  return out;
}

std::vector<double> SignedSpecialAngles() {
  std::vector<double> result;
  for (double theta : SpecialAngles()) {
    result.push_back(theta);
    if (theta != 0.0) result.push_back(-theta);
  }
  return result;
}

std::vector<Vec3> Twists() {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::vector<Vec3> result;
  for (double theta : SignedSpecialAngles()) {
    for (int k = 0; k < 2; ++k) result.push_back(Vec3(u(rng), u(rng), theta));
    result.push_back(Vec3(0, 0, theta));
  }
  return result;
}

// [R 0; 0 1]: how a right perturbation moves the stored numbers.
Mat3 RotationBlock(double angle) {
  Mat3 M = Mat3::Identity();
  M.topLeftCorner<2, 2>() = so2::Exp(angle);
  return M;
}

TEST(Se2Jet, DerivativesOfExpAndLogEqualTheAnalyticJacobians) {
  for (const Vec3& xi : Twists()) {
    const JetVec3 d = Seed(Vec3::Zero());
    const JetVec3 xi_plus_d = xi.cast<Jet3>() + d;
    const SE2d g = se2::Exp(xi);
    const SE2<Jet3> g_jet = g.cast<Jet3>(), inverse = g.Inverse().cast<Jet3>();
    // d/dδ Log(Exp(ξ)⁻¹ Exp(ξ + δ)) = Jr(ξ), d/dδ Log(Exp(ξ + δ) Exp(ξ)⁻¹)
    // = Jl(ξ).
    const Mat3 Jr = Derivatives(se2::Log(inverse * se2::Exp(xi_plus_d)));
    const Mat3 Jl = Derivatives(se2::Log(se2::Exp(xi_plus_d) * inverse));
    ASSERT_TRUE(Jr.allFinite()) << xi.transpose();
    ASSERT_TRUE(Jl.allFinite()) << xi.transpose();
    EXPECT_LT(RelativeError(Jr, se2::RightJacobian(xi)), 1e-14)
        << xi.transpose();
    EXPECT_LT(RelativeError(Jl, se2::LeftJacobian(xi)), 1e-14)
        << xi.transpose();
    // Exp itself: the stored numbers of Exp(ξ + δ) = Exp(ξ) Exp(Jr δ) move
    // by [R 0; 0 1] Jr(ξ).
    const Mat3 dexp = Derivatives(Stored(se2::Exp(xi_plus_d)));
    ASSERT_TRUE(dexp.allFinite()) << xi.transpose();
    EXPECT_LT(RelativeError(dexp, Mat3(RotationBlock(g.angle()) *
                                       se2::RightJacobian(xi))),
              1e-14)
        << xi.transpose();
    // Where Log is smooth (|θ| < π): d/dδ Log(g Exp(δ)) = Jr(ξ)⁻¹,
    // d/dδ Log(Exp(δ) g) = Jl(ξ)⁻¹, and d Log/d(stored numbers) =
    // Jr(ξ)⁻¹ [Rᵀ 0; 0 1].
    if (std::abs(xi(2)) < kPi - 1e-6) {
      const Mat3 right = Derivatives(se2::Log(g_jet * se2::Exp(d)));
      const Mat3 left = Derivatives(se2::Log(se2::Exp(d) * g_jet));
      EXPECT_LT(RelativeError(right, se2::RightJacobianInverse(xi)), 1e-14)
          << xi.transpose();
      EXPECT_LT(RelativeError(left, se2::LeftJacobianInverse(xi)), 1e-14)
          << xi.transpose();
      Vec3 stored;
      g.ToArray(stored.data());
      const JetVec3 stored_jet = Seed(stored);
      const Mat3 dlog =
          Derivatives(se2::Log(SE2<Jet3>::FromArray(stored_jet.data())));
      EXPECT_LT(RelativeError(dlog, Mat3(se2::RightJacobianInverse(xi) *
                                         RotationBlock(g.angle()).transpose())),
                1e-14)
          << xi.transpose();
    }
  }
}

TEST(Se2Jet, TheJacobiansThemselvesHaveFiniteDerivatives) {
  for (const Vec3& xi : Twists()) {
    const JetVec3 x = Seed(xi);
    const Matrix3<Jet3> maps[] = {se2::LeftJacobian(x), se2::RightJacobian(x),
                                  se2::LeftJacobianInverse(x),
                                  se2::RightJacobianInverse(x)};
    const Mat3 values[] = {se2::LeftJacobian(xi), se2::RightJacobian(xi),
                           se2::LeftJacobianInverse(xi),
                           se2::RightJacobianInverse(xi)};
    for (int m = 0; m < 4; ++m)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          EXPECT_NEAR(maps[m](i, j).a, values[m](i, j),
                      1e-15 * std::max(1.0, std::abs(values[m](i, j))));
          EXPECT_TRUE(maps[m](i, j).v.allFinite())
              << m << " " << xi.transpose();
        }
  }
}

// d/dω V(ω) and d/dω V(ω)⁻¹ against central differences, and at ω = 0 their
// limits: V = I + (ω/2)Ĵ + O(ω²), V⁻¹ = I − (ω/2)Ĵ + O(ω²).
TEST(Se2Jet, TranslationCouplingDerivatives) {
  const Mat2 half_generator = 0.5 * so2::Generator<double>();
  for (double omega : SignedSpecialAngles()) {
    const Matrix2<Jet1> V = se2::TranslationCoupling(Jet1(omega, 0));
    const Matrix2<Jet1> V_inverse =
        se2::TranslationCouplingInverse(Jet1(omega, 0));
    Mat2 dV, dV_inverse;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) {
        dV(i, j) = V(i, j).v(0);
        dV_inverse(i, j) = V_inverse(i, j).v(0);
      }
    ASSERT_TRUE(dV.allFinite()) << omega;
    ASSERT_TRUE(dV_inverse.allFinite()) << omega;
    const double h = 1e-6;
    const Mat2 numeric = (se2::TranslationCoupling(omega + h) -
                          se2::TranslationCoupling(omega - h)) /
                         (2 * h);
    const Mat2 numeric_inverse = (se2::TranslationCouplingInverse(omega + h) -
                                  se2::TranslationCouplingInverse(omega - h)) /
                                 (2 * h);
    EXPECT_LT((dV - numeric).norm(), 1e-8) << omega;
    EXPECT_LT((dV_inverse - numeric_inverse).norm(), 1e-8) << omega;
    if (std::abs(omega) <= 1e-8) {
      EXPECT_LT((dV - half_generator).norm(), 1e-8) << omega;
      EXPECT_LT((dV_inverse + half_generator).norm(), 1e-8) << omega;
    }
  }
  // Exactly at 0.
  const Matrix2<Jet1> V0 = se2::TranslationCoupling(Jet1(0.0, 0));
  const Matrix2<Jet1> W0 = se2::TranslationCouplingInverse(Jet1(0.0, 0));
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      EXPECT_EQ(V0(i, j).v(0), half_generator(i, j));
      EXPECT_EQ(W0(i, j).v(0), -half_generator(i, j));
    }
}

TEST(Se2Jet, AngleNormalisationKeepsTheDerivative) {
  std::vector<double> angles = SignedSpecialAngles();
  for (double theta : {3 * kPi, -3 * kPi, kPi + 1e-9, -kPi - 1e-9, 7.0, 1e6})
    angles.push_back(theta);
  for (double theta : angles) {
    const Jet1 normalised = so2::NormalizeAngle(Jet1(theta, 0));
    EXPECT_EQ(normalised.a, so2::NormalizeAngle(theta)) << theta;
    EXPECT_EQ(normalised.v(0), 1.0) << theta;
    // d Log(Exp(θ))/dθ = 1, through atan2, on both sides of the cut.
    const Jet1 log = so2::Log(so2::Exp(Jet1(theta, 0)));
    EXPECT_NEAR(log.v(0), 1.0, 1e-15) << theta;
    EXPECT_EQ(log.a, so2::Log(so2::Exp(theta))) << theta;
    // The pose's angle too.
    const SE2<Jet1> g(Jet1(theta, 0), Vector2<Jet1>(Jet1(1.0), Jet1(2.0)));
    EXPECT_EQ(g.angle().v(0), 1.0) << theta;
  }
}

TEST(Se2Jet, EverythingElseInstantiates) {
  std::mt19937_64 rng(32);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (const Vec3& xi : Twists()) {
    const JetVec3 x = Seed(xi);
    const SE2<Jet3> g = se2::Exp(x);
    EXPECT_TRUE(g.IsFinite());
    EXPECT_TRUE(se2::Adjoint(g)(0, 2).v.allFinite());
    EXPECT_TRUE(se2::SmallAdjoint(x)(0, 2).v.allFinite());
    EXPECT_TRUE(se2::Vee(se2::Hat(x))(2).v.allFinite());
    Matrix3<Jet3> J;
    EXPECT_TRUE(se2::Log(g, &J)(0).v.allFinite());
    EXPECT_TRUE(J(0, 2).v.allFinite());
    const SE2<Jet3> h = SE2d(u(rng), Vec2(u(rng), u(rng))).cast<Jet3>();
    const SE2<Jet3> mid = se2::Interpolate(h, g, Jet3(0.5));
    EXPECT_TRUE(mid.IsFinite());
    EXPECT_TRUE(mid.translation()(0).v.allFinite()) << xi.transpose();
    EXPECT_TRUE(mid.angle().v.allFinite()) << xi.transpose();
    EXPECT_TRUE(g.Inverse().TransformPoint(h.translation())(1).v.allFinite());
    const SE2<Jet3> from_matrix = SE2<Jet3>::FromMatrix(g.Matrix());
    EXPECT_NEAR(from_matrix.angle().a, g.angle().a, 1e-15);
  }
}

}  // namespace
}  // namespace liegraph
