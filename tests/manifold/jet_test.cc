// The Lie core instantiated with ceres::Jet: it compiles for every function,
// and automatic derivatives through Exp/Log equal the analytic Jacobians at
// every special angle (including θ = 0, where a naive implementation takes
// sqrt(0) and produces NaN derivatives).
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <random>

#include "liegraph/manifold/se3.h"
#include "liegraph/manifold/twist.h"
#include "liegraph/tests/support/lie_test_support.h"

namespace liegraph {
namespace {

using testing::kPi;
using testing::RandomUnitVector;
using testing::RelativeError;
using testing::SpecialAngles;

using Vec3 = Eigen::Vector3d;
using Vec6 = Vector6<double>;
using Jet3 = ceres::Jet<double, 3>;
using Jet6 = ceres::Jet<double, 6>;

template <typename J, int N>
Eigen::Matrix<J, N, 1> Seed(const Eigen::Matrix<double, N, 1>& x) {
  Eigen::Matrix<J, N, 1> result;
  for (int k = 0; k < N; ++k) result(k) = J(x(k), k);
  return result;
}

template <typename J, int M>
Eigen::Matrix<double, M, J::DIMENSION> Derivatives(
    const Eigen::Matrix<J, M, 1>& y) {
  Eigen::Matrix<double, M, J::DIMENSION> D;
  for (int r = 0; r < M; ++r) D.row(r) = y(r).v.transpose();
  return D;
}

std::vector<Vec3> RotationVectors() {
  std::mt19937_64 rng(5);
  std::vector<Vec3> result;
  for (double theta : SpecialAngles())
    for (int k = 0; k < 3; ++k)
      result.push_back(theta * RandomUnitVector(&rng));
  return result;
}

TEST(Jet, So3DerivativesEqualTheAnalyticJacobians) {
  for (const Vec3& w : RotationVectors()) {
    // d/dδ Log(Exp(ω)ᵀ Exp(ω + δ)) at δ = 0 is Jr(ω).
    const Eigen::Matrix<Jet3, 3, 1> d = Seed<Jet3, 3>(Vec3::Zero().eval());
    const Matrix3<Jet3> Rt = so3::Exp(w).transpose().cast<Jet3>();
    const Eigen::Matrix<Jet3, 3, 1> r = so3::Log(Matrix3<Jet3>(
        Rt * so3::Exp(Eigen::Matrix<Jet3, 3, 1>(w.cast<Jet3>() + d))));
    const Eigen::Matrix3d Jr = Derivatives(r);
    ASSERT_TRUE(Jr.allFinite()) << w.transpose();
    EXPECT_LT(RelativeError(Jr, so3::RightJacobian(w)), 1e-9) << w.transpose();
    // d/dδ Log(Exp(ω) Exp(δ)) at δ = 0 is Jr⁻¹(ω) (θ < π: Log is smooth).
    if (w.norm() < kPi - 1e-6) {
      const Eigen::Matrix<Jet3, 3, 1> l =
          so3::LogQuaternion(Eigen::Quaternion<Jet3>(
              so3::ExpQuaternion(w).cast<Jet3>() * so3::ExpQuaternion(d)));
      EXPECT_LT(RelativeError(Eigen::Matrix3d(Derivatives(l)),
                              so3::RightJacobianInverse(w)),
                1e-9)
          << w.transpose();
    }
    // The Jacobians themselves instantiate with Jets and agree in value.
    const Matrix3<Jet3> JrJet = so3::RightJacobianInverse(w.cast<Jet3>() + d);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        EXPECT_NEAR(JrJet(i, j).a, so3::RightJacobianInverse(w)(i, j), 1e-15);
        EXPECT_TRUE(JrJet(i, j).v.allFinite());
      }
  }
}

TEST(Jet, Se3DerivativesEqualTheAnalyticJacobians) {
  std::mt19937_64 rng(6);
  for (const Vec3& w : RotationVectors()) {
    Vec6 xi;
    xi << 2.0 * testing::RandomVector3(&rng), w;
    const Eigen::Matrix<Jet6, 6, 1> d = Seed<Jet6, 6>(Vec6::Zero().eval());
    const SE3<Jet6> inverse = se3::Exp(xi).Inverse().cast<Jet6>();
    const Eigen::Matrix<Jet6, 6, 1> r = se3::Log(
        inverse * se3::Exp(Eigen::Matrix<Jet6, 6, 1>(xi.cast<Jet6>() + d)));
    const Matrix6<double> Jr = Derivatives(r);
    ASSERT_TRUE(Jr.allFinite()) << xi.transpose();
    EXPECT_LT(RelativeError(Jr, se3::RightJacobian(xi)), 1e-9)
        << xi.transpose();
    if (w.norm() < kPi - 1e-6) {
      const Eigen::Matrix<Jet6, 6, 1> l =
          se3::Log(se3::Exp(xi).cast<Jet6>() * se3::Exp(d));
      EXPECT_LT(RelativeError(Matrix6<double>(Derivatives(l)),
                              se3::RightJacobianInverse(xi)),
                1e-9)
          << xi.transpose();
    }
    // Everything else instantiates.
    const SE3<Jet6> g =
        se3::Exp(Eigen::Matrix<Jet6, 6, 1>(xi.cast<Jet6>() + d));
    EXPECT_TRUE(se3::Adjoint(g)(0, 0).v.allFinite());
    EXPECT_TRUE(se3::LeftJacobianInverse(
                    Eigen::Matrix<Jet6, 6, 1>(xi.cast<Jet6>() + d))(0, 5)
                    .v.allFinite());
    EXPECT_TRUE(se3::SmallAdjoint(d)(0, 0).v.allFinite());
    EXPECT_TRUE(ChangeObserver(g, d)(0).v.allFinite());
    EXPECT_TRUE(se3::Interpolate(g, g.Inverse(), Jet6(0.5))
                    .translation()(0)
                    .v.allFinite());
  }
}

}  // namespace
}  // namespace liegraph
