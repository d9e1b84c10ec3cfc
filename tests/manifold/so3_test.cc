// Tests of manifold/so3.h and series.h: exp/log round trips at every special
// angle, agreement with the matrix exponential series, Jacobians against
// central differences and their identities, the series cut-over, and finite
// results for extreme inputs.
#include "liegraph/manifold/so3.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "liegraph/tests/support/lie_test_support.h"

namespace liegraph {
namespace {

using testing::CentralDifference;
using testing::kPi;
using testing::RandomRotationVector;
using testing::RandomUnitVector;
using testing::RelativeError;
using testing::SpecialAngles;

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// Unit axes used at every special angle: the coordinate axes and random ones.
std::vector<Vec3> TestAxes() {
  std::mt19937_64 rng(7);
  std::vector<Vec3> axes = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
  for (int k = 0; k < 5; ++k) axes.push_back(RandomUnitVector(&rng));
  return axes;
}

std::vector<Vec3> TestRotationVectors() {
  std::vector<Vec3> result;
  for (double theta : SpecialAngles())
    for (const Vec3& axis : TestAxes()) result.push_back(theta * axis);
  std::mt19937_64 rng(11);
  for (int k = 0; k < 200; ++k) result.push_back(RandomRotationVector(&rng));
  return result;
}

// exp(ω̂) by its power series, summed to convergence in long double.
Mat3 MatrixExponentialSeries(const Vec3& w) {
  using M = Eigen::Matrix<long double, 3, 3>;
  const M W = so3::Hat(w.cast<long double>());
  M sum = M::Identity(), term = M::Identity();
  for (int k = 1; k < 60; ++k) {
    term = (term * W) / static_cast<long double>(k);
    sum += term;
    if (term.norm() < 1e-30L) break;
  }
  return sum.cast<double>();
}

TEST(So3Hat, IsTheCrossProductAndVeeInvertsIt) {
  std::mt19937_64 rng(1);
  for (int k = 0; k < 20; ++k) {
    const Vec3 w = testing::RandomVector3(&rng),
               v = testing::RandomVector3(&rng);
    EXPECT_LT((so3::Hat(w) * v - w.cross(v)).norm(), 1e-15);
    EXPECT_EQ(so3::Vee(so3::Hat(w)), w);
    EXPECT_EQ(Mat3(so3::Hat(w).transpose()), Mat3(-so3::Hat(w)));
  }
}

TEST(So3Exp, IsARotationAndMatchesTheMatrixExponentialSeries) {
  for (const Vec3& w : TestRotationVectors()) {
    const Mat3 R = so3::Exp(w);
    EXPECT_LT((R.transpose() * R - Mat3::Identity()).norm(), 4e-15)
        << w.transpose();
    EXPECT_NEAR(R.determinant(), 1.0, 4e-15);
    EXPECT_LT((R - MatrixExponentialSeries(w)).norm(), 4e-15) << w.transpose();
    // The quaternion route gives the same rotation.
    EXPECT_LT((so3::MatrixFromQuaternion(so3::ExpQuaternion(w)) - R).norm(),
              4e-15);
  }
}

TEST(So3Log, InvertsExpInsideTheInjectivityRadius) {
  std::mt19937_64 rng(3);
  std::vector<Vec3> ws;
  for (const Vec3& w : TestRotationVectors())
    if (w.norm() <= kPi - 1e-9) ws.push_back(w);
  for (int k = 0; k < 1000; ++k)
    ws.push_back(RandomRotationVector(&rng, kPi - 1e-9));
  // Relative: full accuracy at θ = 1e-15 and 1e-12 too (a Log that
  // returned 0 at tiny angles would fail here).
  for (const Vec3& w : ws) {
    const double tolerance = 1e-13 * w.norm();
    EXPECT_LE((so3::Log(so3::Exp(w)) - w).norm(), tolerance) << w.transpose();
    EXPECT_LE((so3::LogQuaternion(so3::ExpQuaternion(w)) - w).norm(), tolerance)
        << w.transpose();
  }
}

TEST(So3Log, HalfTurnGivesOneOfTheTwoLogarithms) {
  // The exact half-turn about a: R = 2aaᵀ − I, q = (0, a). Both ±πa are
  // logarithms; either is accepted, and its angle is exactly π.
  for (const Vec3& a : TestAxes()) {
    const Mat3 R = 2 * a * a.transpose() - Mat3::Identity();
    for (const Vec3& w : {so3::Log(R), so3::LogQuaternion(Eigen::Quaterniond(
                                           0, a.x(), a.y(), a.z()))}) {
      EXPECT_NEAR(w.norm(), kPi, 1e-15);
      EXPECT_LT(std::min((w - kPi * a).norm(), (w + kPi * a).norm()), 1e-14)
          << w.transpose() << " vs ±" << (kPi * a).transpose();
      EXPECT_LT((so3::Exp(w) - R).norm(), 1e-14);
    }
  }
  // Exp(π a) with π rounded in double stays on the +a side.
  const Vec3 a = Vec3(1, 2, 3).normalized();
  EXPECT_LT((so3::Log(so3::Exp(Vec3(kPi * a))) - kPi * a).norm(), 1e-12);
}

TEST(So3Log, ExpOfLogIsTheRotation) {
  std::mt19937_64 rng(5);
  std::vector<Mat3> rotations;
  for (const Vec3& w : TestRotationVectors()) rotations.push_back(so3::Exp(w));
  for (int k = 0; k < 1000; ++k)
    rotations.push_back(testing::RandomQuaternion(&rng).toRotationMatrix());
  for (const Mat3& R : rotations) {
    const Vec3 w = so3::Log(R);
    EXPECT_LE(w.norm(), kPi * (1 + 1e-15));
    EXPECT_LT((so3::Exp(w) - R).norm(), 1e-14);
  }
}

TEST(So3Quaternion, CanonicalisationIsIdempotentBitForBit) {
  // What makes read → write (%.17g) → read of a pose exact: a quaternion
  // that CanonicalQuaternion returned is returned unchanged the next time.
  std::mt19937_64 engine(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 20000; ++k) {
    const double scale = std::pow(10.0, u(engine) * 8);
    const Eigen::Quaterniond q(scale * u(engine), scale * u(engine),
                               scale * u(engine), scale * u(engine));
    const Eigen::Quaterniond once = so3::CanonicalQuaternion(q);
    ASSERT_EQ(so3::CanonicalQuaternion(once).coeffs(), once.coeffs())
        << q.coeffs().transpose();
    ASSERT_GE(once.w(), 0.0);
  }
}

TEST(So3Quaternion, ConversionsNormaliseAndCanonicalise) {
  const Eigen::Quaterniond q(-0.5, 0.1, -0.2, 0.3);  // not unit, w < 0
  const Eigen::Quaterniond c = so3::CanonicalQuaternion(q);
  EXPECT_NEAR(c.norm(), 1.0, 1e-15);
  EXPECT_GT(c.w(), 0.0);
  EXPECT_LT(
      (so3::MatrixFromQuaternion(q) - q.normalized().toRotationMatrix()).norm(),
      1e-15);
  EXPECT_EQ(so3::CanonicalQuaternion(Eigen::Quaterniond(0, 0, 0, 0)).coeffs(),
            Eigen::Quaterniond::Identity().coeffs());
  // w = 0: the first non-zero vector coordinate is made positive.
  const Eigen::Quaterniond h =
      so3::CanonicalQuaternion(Eigen::Quaterniond(0, 0, -1, 1));
  EXPECT_GT(h.y(), 0.0);
  EXPECT_LT(h.z(), 0.0);
  for (const Vec3& w : TestRotationVectors()) {
    const Eigen::Quaterniond from_matrix =
        so3::QuaternionFromMatrix(so3::Exp(w));
    EXPECT_GE(from_matrix.w(), 0.0);
    EXPECT_LT((from_matrix.toRotationMatrix() - so3::Exp(w)).norm(), 4e-15);
  }
}

// The right Jacobian by central differences of the closed-form maps:
// Jr(ω) δ ≈ Log(Exp(ω)ᵀ Exp(ω + δ)).
Mat3 NumericRightJacobian(const Vec3& w) {
  const Mat3 Rt = so3::Exp(w).transpose();
  return CentralDifference<3, 3>(
      [&](const Vec3& d) { return so3::Log(Mat3(Rt * so3::Exp(Vec3(w + d)))); },
      Vec3::Zero().eval());
}
Mat3 NumericLeftJacobian(const Vec3& w) {
  const Mat3 Rt = so3::Exp(w).transpose();
  return CentralDifference<3, 3>(
      [&](const Vec3& d) { return so3::Log(Mat3(so3::Exp(Vec3(w + d)) * Rt)); },
      Vec3::Zero().eval());
}

TEST(So3Jacobians, MatchCentralDifferences) {
  for (const Vec3& w : TestRotationVectors()) {
    const Mat3 Jr = NumericRightJacobian(w), Jl = NumericLeftJacobian(w);
    EXPECT_LT(RelativeError(so3::RightJacobian(w), Jr), 1e-6) << w.transpose();
    EXPECT_LT(RelativeError(so3::LeftJacobian(w), Jl), 1e-6) << w.transpose();
    // The inverses against the inverse of the numeric Jacobian (valid at
    // every angle, also at π where Log itself is not differentiable) ...
    EXPECT_LT(RelativeError(so3::RightJacobianInverse(w), Mat3(Jr.inverse())),
              1e-6);
    EXPECT_LT(RelativeError(so3::LeftJacobianInverse(w), Mat3(Jl.inverse())),
              1e-6);
    // ... and, away from π, against the derivative of Log itself.
    if (w.norm() < kPi - 1e-3) {
      const Mat3 R = so3::Exp(w);
      const Mat3 dlog = CentralDifference<3, 3>(
          [&](const Vec3& d) {
            return so3::Log(Mat3(R * so3::Exp(Vec3(d - w))));
          },
          w);
      EXPECT_LT(RelativeError(so3::RightJacobianInverse(w), dlog), 1e-6)
          << w.transpose();
    }
  }
}

// Σ_k (s ω̂)^k / (k + 1)! in long double: Jl for s = +1, Jr for s = −1, the
// series the closed forms sum (an independent reference for both, which
// the library computes one from the other).
Mat3 JacobianSeries(const Vec3& w, int s) {
  using M = Eigen::Matrix<long double, 3, 3>;
  const M W = static_cast<long double>(s) * so3::Hat(w.cast<long double>());
  M sum = M::Identity(), power = M::Identity();
  long double factorial = 1;
  for (int k = 1; k < 80; ++k) {
    power = power * W;
    factorial *= k + 1;
    const M term = power / factorial;
    sum += term;
    if (term.norm() < 1e-30L * (1 + sum.norm())) break;
  }
  return sum.cast<double>();
}

TEST(So3Jacobians, EqualTheirSeries) {
  for (const Vec3& w : TestRotationVectors()) {
    EXPECT_LT(RelativeError(so3::LeftJacobian(w), JacobianSeries(w, 1)), 1e-14)
        << w.transpose();
    EXPECT_LT(RelativeError(so3::RightJacobian(w), JacobianSeries(w, -1)),
              1e-14)
        << w.transpose();
  }
}

TEST(So3Jacobians, Identities) {
  for (const Vec3& w : TestRotationVectors()) {
    const Mat3 Jr = so3::RightJacobian(w), Jl = so3::LeftJacobian(w);
    EXPECT_LT((Jl - Jr.transpose()).norm(), 1e-15);
    EXPECT_LT((Jl - so3::Exp(w) * Jr).norm(), 1e-14);
    EXPECT_LT((Jr * so3::RightJacobianInverse(w) - Mat3::Identity()).norm(),
              1e-13);
    EXPECT_LT((Jl * so3::LeftJacobianInverse(w) - Mat3::Identity()).norm(),
              1e-13);
    EXPECT_LT((Jr * w - w).norm(), 1e-15 * std::max(1.0, w.norm()));
  }
}

// Beyond π the inverse Jacobians are still exact (up to 2π − 1e-3, where Jl
// becomes singular at 2π); beyond that they are those of the principal
// rotation vector of the same rotation, and finite.
TEST(So3Jacobians, InversesBeyondAHalfTurn) {
  for (const Vec3& axis : TestAxes()) {
    for (double theta : {kPi + 1e-3, 4.0, 5.0, 6.0, 2 * kPi - 2e-3}) {
      const Vec3 w = theta * axis;
      for (const int s : {1, -1}) {
        const Mat3 J = JacobianSeries(w, s);
        const Mat3 inverse =
            s > 0 ? so3::LeftJacobianInverse(w) : so3::RightJacobianInverse(w);
        EXPECT_LT((J * inverse - Mat3::Identity()).norm(),
                  1e-9 * J.norm() * inverse.norm())
            << theta;
      }
    }
    for (double theta : {2 * kPi - 0.9e-3, 2 * kPi, 2 * kPi + 0.5, 10.0, 1e5}) {
      const Vec3 w = theta * axis;
      const Vec3 principal = so3::LogQuaternion(so3::ExpQuaternion(w));
      ASSERT_LE(principal.norm(), kPi + 1e-12);
      EXPECT_LT((so3::Exp(principal) - so3::Exp(w)).norm(), 1e-9);
      EXPECT_LT(
          (so3::LeftJacobianInverse(w) - so3::LeftJacobianInverse(principal))
              .norm(),
          1e-9)
          << theta;
      EXPECT_LT(
          (so3::RightJacobianInverse(w) - so3::RightJacobianInverse(principal))
              .norm(),
          1e-9)
          << theta;
      EXPECT_TRUE(so3::LeftJacobianInverse(w).allFinite());
    }
  }
}

// Each series coefficient against its closed form in long double, on both
// sides of each cut-over (θ = 1, or θ = 2 for the two highest-order
// coefficients; from where the long double closed form is
// itself accurate to better than 1e-15).
TEST(So3Series, CoefficientsAgreeWithClosedFormsAcrossTheCutover) {
  using L = long double;
  struct Case {
    const char* name;
    double (*value)(const double&);
    L (*closed)(L);
    double min_theta;
  };
  const Case cases[] = {
      {"sin/θ", internal::SinOverTheta<double>, [](L t) { return sinl(t) / t; },
       1e-3},
      {"(1-cos)/θ²", internal::OneMinusCosOverTheta2<double>,
       [](L t) { return (1 - cosl(t)) / (t * t); }, 1e-3},
      {"(θ-sin)/θ³", internal::ThetaMinusSinOverTheta3<double>,
       [](L t) { return (t - sinl(t)) / (t * t * t); }, 0.1},
      {"(θ²/2+cos-1)/θ⁴", internal::CosMinusOnePlusHalfTheta2OverTheta4<double>,
       [](L t) { return (t * t / 2 + cosl(t) - 1) / (t * t * t * t); }, 0.3},
      {"(2θ-3sin+θcos)/2θ⁵", internal::SeQuarticCoefficient<double>,
       [](L t) {
         return (2 * t - 3 * sinl(t) + t * cosl(t)) / (2 * t * t * t * t * t);
       },
       0.5},
      {"(1-(θ/2)cot(θ/2))/θ²", internal::InverseJacobianCoefficient<double>,
       [](L t) { return (1 - (t / 2) * cosl(t / 2) / sinl(t / 2)) / (t * t); },
       0.1},
  };
  for (const Case& c : cases) {
    for (double theta : {0.1, 0.3, 0.5, 0.9, 1.0 - 1e-9, 1.0, 1.0 + 1e-9, 1.5,
                         2.0 - 1e-9, 2.0, 2.0 + 1e-9, 2.5, 3.0, kPi}) {
      if (theta < c.min_theta) continue;
      const L expected = c.closed(theta);
      const double got = c.value(theta * theta);
      EXPECT_LT(std::abs((got - expected) / expected), 5e-15L)
          << c.name << " at θ=" << theta;
    }
  }
  // The limits at θ = 0.
  EXPECT_EQ(internal::SinOverTheta(0.0), 1.0);
  EXPECT_EQ(internal::OneMinusCosOverTheta2(0.0), 0.5);
  EXPECT_EQ(internal::ThetaMinusSinOverTheta3(0.0), 1.0 / 6);
  EXPECT_EQ(internal::CosMinusOnePlusHalfTheta2OverTheta4(0.0), 1.0 / 24);
  EXPECT_EQ(internal::SeQuarticCoefficient(0.0), 1.0 / 120);
  EXPECT_EQ(internal::InverseJacobianCoefficient(0.0), 1.0 / 12);
  EXPECT_NEAR(internal::InverseJacobianCoefficient(kPi * kPi), 1 / (kPi * kPi),
              1e-16);
}

bool AllFinite(const Eigen::MatrixXd& m) { return m.allFinite(); }

TEST(So3Numerics, NoNanOrInfForAnyFiniteInput) {
  const double big = std::numeric_limits<double>::max();
  std::vector<Vec3> inputs = {
      Vec3(1e-300, 0, 0),         Vec3(1e-160, -1e-160, 1e-170),
      Vec3(5e5, 3e5, -1e5),       Vec3(1e6, 0, 0),
      Vec3(1e10, -2e10, 3e9),     Vec3(1e100, 1e100, -1e100),
      Vec3(1e300, -1e300, 1e300), Vec3(big, big, -big),
      Vec3(2 * kPi, 0, 0),        Vec3(0, 4 * kPi, 0)};
  for (const Vec3& w : inputs) {
    const Mat3 R = so3::Exp(w);
    EXPECT_TRUE(AllFinite(R)) << w.transpose();
    EXPECT_LT((R.transpose() * R - Mat3::Identity()).norm(), 1e-14)
        << w.transpose();
    EXPECT_TRUE(so3::ExpQuaternion(w).coeffs().allFinite());
    EXPECT_TRUE(so3::Log(R).allFinite());
    EXPECT_TRUE(AllFinite(so3::LeftJacobian(w)));
    EXPECT_TRUE(AllFinite(so3::RightJacobian(w)));
    EXPECT_TRUE(AllFinite(so3::LeftJacobianInverse(w)));
    EXPECT_TRUE(AllFinite(so3::RightJacobianInverse(w)));
  }
  for (const Eigen::Quaterniond& q :
       {Eigen::Quaterniond(1e-300, 1e-300, 0, 0),
        Eigen::Quaterniond(1e300, -1e300, 1e300, 0),
        Eigen::Quaterniond(0, 0, 0, 0),
        Eigen::Quaterniond(big, big, big, big)}) {
    EXPECT_TRUE(so3::LogQuaternion(q).allFinite());
    EXPECT_TRUE(so3::CanonicalQuaternion(q).coeffs().allFinite());
    EXPECT_NEAR(so3::CanonicalQuaternion(q).norm(), 1.0, 1e-15);
  }
  EXPECT_LT((so3::LogQuaternion(Eigen::Quaterniond(1e300, -1e300, 0, 0)) -
             Vec3(-kPi / 2, 0, 0))
                .norm(),
            1e-15);
  EXPECT_TRUE(so3::Log(Mat3::Zero()).allFinite());
}

TEST(So3Numerics, LargeAnglePathAgreesWithTheReducedAngle) {
  // Past θ² = 1e12 the angle–axis path is used; it must give the rotation of
  // the angle reduced modulo 2π (reduction error ~1e-10 at θ = 1e6).
  for (double theta : {1e6 * (1 - 1e-12), 1e6 * (1 + 1e-12), 3e7}) {
    const Vec3 axis = Vec3(0.3, -0.5, 0.8).normalized();
    const long double reduced =
        fmodl(static_cast<long double>(theta),
              2 * 3.14159265358979323846264338327950288L);
    const Vec3 w_reduced = static_cast<double>(reduced) * axis;
    EXPECT_LT((so3::Exp(Vec3(theta * axis)) - so3::Exp(w_reduced)).norm(),
              1e-8);
    // Jl at large θ against the closed form in long double.
    using L = long double;
    const L t = theta;
    const Eigen::Matrix<L, 3, 3> A = so3::Hat(axis.cast<L>());
    const Eigen::Matrix<L, 3, 3> Jl = Eigen::Matrix<L, 3, 3>::Identity() +
                                      ((1 - cosl(t)) / t) * A +
                                      (1 - sinl(t) / t) * (A * A);
    EXPECT_LT(
        (so3::LeftJacobian(Vec3(theta * axis)) - Jl.cast<double>()).norm(),
        1e-12);
  }
}

}  // namespace
}  // namespace liegraph
