// Tests of manifold/se2.h: the pose type against 3×3 homogeneous matrices,
// Hat/Vee, Exp against the matrix exponential series, Log, V(ω) and its
// inverse, the adjoints, the Jacobians against central differences of Log
// (their definition) and against their series, their identities, the series
// cut-over at θ = 1, interpolation, and finite results at θ = 0.
#include "liegraph/manifold/se2.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "liegraph/tests/support/lie_test_support.h"

namespace liegraph {
namespace {

using testing::CentralDifference;
using testing::kPi;
using testing::RelativeError;
using testing::SpecialAngles;

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat2 = Eigen::Matrix2d;
using Mat3 = Eigen::Matrix3d;
using L = long double;
using MatL2 = Eigen::Matrix<L, 2, 2>;
using MatL3 = Eigen::Matrix<L, 3, 3>;

// The special angles and their negatives (−π included).
std::vector<double> SignedSpecialAngles() {
  std::vector<double> result;
  for (double theta : SpecialAngles()) {
    result.push_back(theta);
    if (theta != 0.0) result.push_back(-theta);
  }
  return result;
}

Vec3 Twist(const Vec2& v, double omega) { return Vec3(v.x(), v.y(), omega); }

// At every signed special angle: random translations and a pure rotation;
// then a pure translation and random twists with θ uniform in [−π, π].
std::vector<Vec3> TestTwists() {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::normal_distribution<double> n(0.0, 3.0);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::vector<Vec3> result;
  for (double theta : SignedSpecialAngles()) {
    for (int k = 0; k < 3; ++k)
      result.push_back(Twist(Vec2(u(rng), u(rng)), theta));
    result.push_back(Twist(Vec2::Zero(), theta));
  }
  result.push_back(Vec3(1.0, -2.0, 0.0));
  for (int k = 0; k < 200; ++k)
    result.push_back(Twist(Vec2(n(rng), n(rng)), angle(rng)));
  return result;
}

SE2d RandomPose(std::mt19937_64* rng) {
  std::normal_distribution<double> n(0.0, 3.0);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  return SE2d(angle(*rng), Vec2(n(*rng), n(*rng)));
}

bool InPrincipalRange(double theta) { return theta > -kPi && theta <= kPi; }

// ξ̂ written out here, not through se2::Hat.
MatL3 HatL(const Vec3& xi) {
  MatL3 X;
  X << 0, -static_cast<L>(xi(2)), xi(0), static_cast<L>(xi(2)), 0, xi(1), 0, 0,
      0;
  return X;
}

// Σ Xᵏ/(k + offset)! in long double, summed to convergence.
template <int N>
Eigen::Matrix<L, N, N> FactorialSeries(const Eigen::Matrix<L, N, N>& X,
                                       int offset) {
  using M = Eigen::Matrix<L, N, N>;
  L factorial = 1;
  for (int i = 2; i <= offset; ++i) factorial *= i;
  M sum = M::Identity() / factorial, power = M::Identity();
  for (int k = 1; k < 200; ++k) {
    power = power * X;
    factorial *= k + offset;
    const M term = power / factorial;
    sum += term;
    if (term.norm() < 1e-30L * (1 + sum.norm())) break;
  }
  return sum;
}

// exp(ξ̂) (offset 0).
Mat3 MatrixExponentialSeries(const Vec3& xi) {
  return FactorialSeries<3>(HatL(xi), 0).cast<double>();
}

// V(ω) = Σ (ωĴ)ᵏ/(k+1)!.
MatL2 TranslationCouplingSeries(double omega) {
  MatL2 W;
  W << 0, -static_cast<L>(omega), static_cast<L>(omega), 0;
  return FactorialSeries<2>(W, 1);
}

// ad(ξ) = [ωĴ  −Ĵv; 0 0] written out, and Σ (s·ad ξ)ᵏ/(k+1)!: Jl(ξ) for
// s = +1, Jr(ξ) for s = −1 (independent of the library's closed forms, which
// compute one from the other).
MatL3 JacobianSeries(const Vec3& xi, int s) {
  MatL3 ad;
  ad << 0, -static_cast<L>(xi(2)), xi(1), static_cast<L>(xi(2)), 0, -xi(0), 0,
      0, 0;
  return FactorialSeries<3>(MatL3(static_cast<L>(s) * ad), 1);
}

TEST(Se2Pose, CompositionInverseAndActionsMatchHomogeneousMatrices) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 3.0);
  for (int k = 0; k < 200; ++k) {
    const SE2d a = RandomPose(&rng), b = RandomPose(&rng);
    const double c = std::cos(a.angle()), s = std::sin(a.angle());
    const Mat3 A = (Mat3() << c, -s, a.translation().x(), s, c,
                    a.translation().y(), 0, 0, 1)
                       .finished();
    EXPECT_EQ(a.Matrix(), A);
    EXPECT_LT(((a * b).Matrix() - a.Matrix() * b.Matrix()).norm(), 1e-14);
    EXPECT_LT((a.Inverse().Matrix() - a.Matrix().inverse()).norm(), 1e-14);
    EXPECT_LT(((a * a.Inverse()).Matrix() - Mat3::Identity()).norm(), 1e-14);
    EXPECT_LT(((a.Inverse() * a).Matrix() - Mat3::Identity()).norm(), 1e-14);
    // The composed and inverted angles stay in (−π, π].
    EXPECT_TRUE(InPrincipalRange((a * b).angle())) << (a * b).angle();
    EXPECT_TRUE(InPrincipalRange(a.Inverse().angle()));
    const Vec2 x(n(rng), n(rng));
    EXPECT_LT((a.TransformPoint(x) - (A * x.homogeneous()).head<2>()).norm(),
              1e-14);
    EXPECT_LT((a.RotateVector(x) - A.topLeftCorner<2, 2>() * x).norm(), 1e-14);
    EXPECT_EQ(a.RotationMatrix(), Mat2(A.topLeftCorner<2, 2>()));
    EXPECT_LT((SE2d::FromMatrix(A).Matrix() - A).norm(), 1e-15);
    EXPECT_NEAR(SE2d(Mat2(A.topLeftCorner<2, 2>()), a.translation()).angle(),
                a.angle(), 1e-15);
    double array[3];
    a.ToArray(array);
    EXPECT_EQ(array[0], a.translation().x());
    EXPECT_EQ(array[1], a.translation().y());
    EXPECT_EQ(array[2], a.angle());
    EXPECT_EQ(SE2d::FromArray(array).Matrix(), A);
    EXPECT_EQ(a.Normalized().Matrix(), A);
    EXPECT_EQ(a.cast<long double>().cast<double>().Matrix(), A);
  }
  // The storage order [x y θ]; the angle is normalised on construction.
  const double raw[3] = {1.0, 2.0, 1.5 * kPi};
  const SE2d g = SE2d::FromArray(raw);
  EXPECT_EQ(g.translation(), Vec2(1, 2));
  EXPECT_NEAR(g.angle(), -0.5 * kPi, 1e-15);
  EXPECT_EQ(SE2d(-kPi, Vec2(0, 0)).angle(), kPi);
  EXPECT_EQ(SE2d(kPi, Vec2(0, 0)).angle(), kPi);
  EXPECT_NEAR(SE2d(7.0, Vec2(0, 0)).angle(), 7.0 - 2 * kPi, 1e-15);
  EXPECT_EQ(SE2d().Matrix(), Mat3::Identity());
  // Two turns of 3 rad compose to 6 − 2π.
  EXPECT_NEAR((SE2d(3.0, Vec2::Zero()) * SE2d(3.0, Vec2::Zero())).angle(),
              6.0 - 2 * kPi, 1e-15);
  EXPECT_TRUE(g.IsFinite());
  EXPECT_FALSE(SE2d(std::nan(""), Vec2::Zero()).IsFinite());
  EXPECT_FALSE(SE2d(0.0, Vec2(HUGE_VAL, 0)).IsFinite());
}

TEST(Se2Hat, VeeInvertsHat) {
  for (const Vec3& xi : TestTwists()) {
    const Mat3 X = se2::Hat(xi);
    EXPECT_EQ(X, HatL(xi).cast<double>());
    EXPECT_EQ(se2::Vee(X), xi);
  }
}

TEST(Se2Exp, MatchesTheMatrixExponentialSeries) {
  std::vector<Vec3> twists = TestTwists();
  for (double omega : {4.0, -5.0, 2 * kPi - 1e-3, 10.0})
    twists.push_back(Vec3(0.5, -1.5, omega));
  for (const Vec3& xi : twists) {
    const SE2d g = se2::Exp(xi);
    EXPECT_LT((g.Matrix() - MatrixExponentialSeries(xi)).norm(),
              1e-15 * std::max(1.0, xi.squaredNorm()))
        << xi.transpose();
    EXPECT_TRUE(InPrincipalRange(g.angle())) << xi.transpose();
  }
}

TEST(Se2Exp, TranslationCouplingAndItsInverse) {
  std::vector<double> omegas = SignedSpecialAngles();
  for (double omega : {2.0, -2.5, 4.0, -5.0, 6.0, 2 * kPi - 1e-3})
    omegas.push_back(omega);
  for (double omega : omegas) {
    const Mat2 V = se2::TranslationCoupling(omega);
    const Mat2 V_inverse = se2::TranslationCouplingInverse(omega);
    const Mat2 reference = TranslationCouplingSeries(omega).cast<double>();
    EXPECT_LT((V - reference).norm(), 2e-16 * std::max(1.0, std::abs(omega)))
        << omega;
    // The inverse is exact for |ω| < 2π; V shrinks like |2π − ω|, so the
    // residual grows like the condition number.
    const double condition = V.norm() * V_inverse.norm();
    EXPECT_LT((V * V_inverse - Mat2::Identity()).norm(), 1e-15 * condition)
        << omega;
    EXPECT_LT((V_inverse * V - Mat2::Identity()).norm(), 1e-15 * condition)
        << omega;
    // V⁻¹ = (ω/2)cot(ω/2) I − (ω/2) Ĵ (the form docs/math.md gives).
    if (std::abs(omega) >= 1e-2) {
      const L half = static_cast<L>(omega) / 2;
      MatL2 closed;
      closed << half * cosl(half) / sinl(half), half, -half,
          half * cosl(half) / sinl(half);
      EXPECT_LT((V_inverse - closed.cast<double>()).norm(),
                1e-15 * std::max(1.0, static_cast<double>(closed.norm())))
          << omega;
    }
  }
  // At a half-turn the diagonal of V⁻¹ vanishes: V(π)⁻¹ = −(π/2) Ĵ.
  for (double omega : {kPi, -kPi}) {
    const Mat2 V_inverse = se2::TranslationCouplingInverse(omega);
    EXPECT_LT(std::abs(V_inverse(0, 0)), 1e-15);
    EXPECT_EQ(V_inverse(0, 0), V_inverse(1, 1));
    EXPECT_EQ(V_inverse(0, 1), omega / 2);
    EXPECT_EQ(V_inverse(1, 0), -omega / 2);
  }
  // At 0 both are exactly the identity.
  EXPECT_EQ(se2::TranslationCoupling(0.0), Mat2::Identity());
  EXPECT_EQ(se2::TranslationCouplingInverse(0.0), Mat2::Identity());
}

TEST(Se2Log, InvertsExpOnThePrincipalRange) {
  for (const Vec3& xi : TestTwists()) {
    const SE2d g = se2::Exp(xi);
    const Vec3 log = se2::Log(g);
    EXPECT_TRUE(InPrincipalRange(log(2))) << xi.transpose();
    if (xi(2) > -kPi) {
      // Relative in the angle (full accuracy at 1e-15), and in v.
      EXPECT_LE(std::abs(log(2) - xi(2)), 2e-16 * std::abs(xi(2)))
          << xi.transpose();
      EXPECT_LT((log - xi).head<2>().norm(),
                2e-15 * std::max(1.0, xi.head<2>().norm()))
          << xi.transpose();
    } else {
      EXPECT_EQ(log(2), kPi);  // −π comes back as +π ...
    }
    // ... and in every case Exp(Log g) = g.
    EXPECT_LT((se2::Exp(log).Matrix() - g.Matrix()).norm(),
              1e-15 * std::max(1.0, xi.norm()))
        << xi.transpose();
  }
}

TEST(Se2Log, HalfTurnGivesPlusPi) {
  const Vec2 t(1.5, -0.5);
  for (double angle : {kPi, -kPi, 3 * kPi}) {
    const SE2d g(angle, t);
    EXPECT_EQ(g.angle(), kPi);
    const Vec3 log = se2::Log(g);
    EXPECT_EQ(log(2), kPi);
    // v = V(π)⁻¹ t = −(π/2) Ĵ t.
    EXPECT_LT(
        (log.head<2>() - (-kPi / 2) * so2::Generator<double>() * t).norm(),
        1e-15);
    EXPECT_LT((se2::Exp(log).Matrix() - g.Matrix()).norm(), 1e-15);
  }
  // −I with a negative zero below the diagonal.
  const SE2d minus_identity((Mat2() << -1, 0, -0.0, -1).finished(), t);
  EXPECT_EQ(minus_identity.angle(), kPi);
  EXPECT_EQ(se2::Log(minus_identity)(2), kPi);
}

TEST(Se2Log, ExpOfLogIsThePose) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int k = 0; k < 500; ++k) {
    const SE2d g(u(rng), Vec2(u(rng), u(rng)));
    const Vec3 log = se2::Log(g);
    EXPECT_TRUE(InPrincipalRange(log(2)));
    EXPECT_LT((se2::Exp(log).Matrix() - g.Matrix()).norm(), 1e-14);
  }
}

TEST(Se2Log, FusedInverseJacobianIsTheDerivativeOfLog) {
  std::mt19937_64 rng(6);
  for (int k = 0; k < 100; ++k) {
    const SE2d g = RandomPose(&rng);
    Mat3 J;
    const Vec3 log = se2::Log(g, &J);
    EXPECT_EQ(log, se2::Log(g));
    EXPECT_EQ(J, se2::RightJacobianInverse(log));
    if (std::abs(g.angle()) > kPi - 1e-3) continue;
    const Mat3 dlog = CentralDifference<3, 3>(
        [&](const Vec3& d) { return se2::Log(g * se2::Exp(d)); },
        Vec3::Zero().eval());
    EXPECT_LT(RelativeError(J, dlog), 1e-8);
  }
}

TEST(Se2Adjoint, ConjugatesTwistsAndIsAHomomorphism) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 2.0);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int k = 0; k < 200; ++k) {
    const SE2d g = RandomPose(&rng), h = RandomPose(&rng);
    const Vec3 xi(n(rng), n(rng), angle(rng)), eta(n(rng), n(rng), angle(rng));
    const Mat3 A = se2::Adjoint(g);
    // Ad_g ξ = Vee(g ξ̂ g⁻¹), and g Exp(ξ) g⁻¹ = Exp(Ad_g ξ).
    EXPECT_LT((A * xi -
               se2::Vee(Mat3(g.Matrix() * se2::Hat(xi) * g.Inverse().Matrix())))
                  .norm(),
              1e-13);
    EXPECT_LT(((g * se2::Exp(xi) * g.Inverse()).Matrix() -
               se2::Exp(Vec3(A * xi)).Matrix())
                  .norm(),
              1e-13);
    EXPECT_LT((se2::Adjoint(g * h) - A * se2::Adjoint(h)).norm(), 1e-13);
    EXPECT_LT((se2::Adjoint(g.Inverse()) - A.inverse()).norm(), 1e-13);
    // Exp(ξ) fixes its own twist.
    EXPECT_LT((se2::Adjoint(se2::Exp(xi)) * xi - xi).norm(), 1e-13);
    // ad(ξ) η = Vee([ξ̂, η̂]), and ad(ξ) ξ = 0.
    const Mat3 X = se2::Hat(xi), Y = se2::Hat(eta);
    EXPECT_LT(
        (se2::SmallAdjoint(xi) * eta - se2::Vee(Mat3(X * Y - Y * X))).norm(),
        1e-14);
    EXPECT_LT((se2::SmallAdjoint(xi) * xi).norm(), 1e-15);
    // ad is the derivative of Ad along Exp: d/ds Ad(Exp(sξ)) at s = 0.
    const double s = 1e-6;
    const Mat3 dAd = (se2::Adjoint(se2::Exp(Vec3(s * xi))) -
                      se2::Adjoint(se2::Exp(Vec3(-s * xi)))) /
                     (2 * s);
    EXPECT_LT((dAd - se2::SmallAdjoint(xi)).norm(), 1e-8);
  }
}

// The Jacobians by central differences of the closed-form maps (their
// definition): Jr(ξ) δ ≈ Log(Exp(ξ)⁻¹ Exp(ξ + δ)), Jl(ξ) δ ≈
// Log(Exp(ξ + δ) Exp(ξ)⁻¹).
Mat3 NumericRightJacobian(const Vec3& xi) {
  const SE2d inverse = se2::Exp(xi).Inverse();
  return CentralDifference<3, 3>(
      [&](const Vec3& d) { return se2::Log(inverse * se2::Exp(Vec3(xi + d))); },
      Vec3::Zero().eval());
}
Mat3 NumericLeftJacobian(const Vec3& xi) {
  const SE2d inverse = se2::Exp(xi).Inverse();
  return CentralDifference<3, 3>(
      [&](const Vec3& d) { return se2::Log(se2::Exp(Vec3(xi + d)) * inverse); },
      Vec3::Zero().eval());
}

TEST(Se2Jacobians, MatchCentralDifferencesOfLog) {
  for (const Vec3& xi : TestTwists()) {
    const Mat3 Jr = NumericRightJacobian(xi), Jl = NumericLeftJacobian(xi);
    EXPECT_LT(RelativeError(se2::RightJacobian(xi), Jr), 1e-8)
        << xi.transpose();
    EXPECT_LT(RelativeError(se2::LeftJacobian(xi), Jl), 1e-8) << xi.transpose();
    // The inverses against the numeric Jacobians' inverses (at every angle,
    // π included) ...
    EXPECT_LT(RelativeError(se2::RightJacobianInverse(xi), Mat3(Jr.inverse())),
              1e-8)
        << xi.transpose();
    EXPECT_LT(RelativeError(se2::LeftJacobianInverse(xi), Mat3(Jl.inverse())),
              1e-8)
        << xi.transpose();
    // ... and, where Log is smooth, against the derivative of Log itself:
    // Log(g Exp(δ)) ≈ ξ + Jr(ξ)⁻¹ δ, Log(Exp(δ) g) ≈ ξ + Jl(ξ)⁻¹ δ.
    if (std::abs(xi(2)) < kPi - 1e-3) {
      const SE2d g = se2::Exp(xi);
      const Mat3 right = CentralDifference<3, 3>(
          [&](const Vec3& d) { return se2::Log(g * se2::Exp(d)); },
          Vec3::Zero().eval());
      const Mat3 left = CentralDifference<3, 3>(
          [&](const Vec3& d) { return se2::Log(se2::Exp(d) * g); },
          Vec3::Zero().eval());
      EXPECT_LT(RelativeError(se2::RightJacobianInverse(xi), right), 1e-8)
          << xi.transpose();
      EXPECT_LT(RelativeError(se2::LeftJacobianInverse(xi), left), 1e-8)
          << xi.transpose();
    }
  }
}

TEST(Se2Jacobians, EqualTheirSeries) {
  for (const Vec3& xi : TestTwists()) {
    EXPECT_LT(RelativeError(se2::LeftJacobian(xi),
                            Mat3(JacobianSeries(xi, 1).cast<double>())),
              4e-16)
        << xi.transpose();
    EXPECT_LT(RelativeError(se2::RightJacobian(xi),
                            Mat3(JacobianSeries(xi, -1).cast<double>())),
              4e-16)
        << xi.transpose();
  }
}

// The closed form docs/math.md gives, in long double from sin and cos (for
// |ω| ≥ 0.1, where that is accurate): Jl = [V  p v − q Ĵv; 0 1] with
// p = (ω − sin ω)/ω², q = (1 − cos ω)/ω².
TEST(Se2Jacobians, EqualTheDocumentedClosedForm) {
  for (const Vec3& xi : TestTwists()) {
    const L w = xi(2);
    if (std::abs(w) < 0.1L) continue;
    const L p = (w - sinl(w)) / (w * w), q = (1 - cosl(w)) / (w * w);
    const L a = sinl(w) / w, b = (1 - cosl(w)) / w;
    const L vx = xi(0), vy = xi(1);
    MatL3 Jl;
    Jl << a, -b, p * vx + q * vy, b, a, p * vy - q * vx, 0, 0, 1;
    EXPECT_LT(RelativeError(se2::LeftJacobian(xi), Mat3(Jl.cast<double>())),
              1e-15)
        << xi.transpose();
    // Jr = Jl(−ξ) = [Vᵀ  p v + q Ĵv; 0 1].
    MatL3 Jr;
    Jr << a, b, p * vx - q * vy, -b, a, p * vy + q * vx, 0, 0, 1;
    EXPECT_LT(RelativeError(se2::RightJacobian(xi), Mat3(Jr.cast<double>())),
              1e-15)
        << xi.transpose();
  }
}

TEST(Se2Jacobians, Identities) {
  for (const Vec3& xi : TestTwists()) {
    const Mat3 Jr = se2::RightJacobian(xi), Jl = se2::LeftJacobian(xi);
    const double scale = std::max(1.0, xi.squaredNorm());
    EXPECT_LT((Jr - se2::LeftJacobian(Vec3(-xi))).norm(), 1e-15 * scale);
    EXPECT_LT((se2::Adjoint(se2::Exp(xi)) * Jr - Jl).norm(), 1e-14 * scale)
        << xi.transpose();
    // Also at θ = ±π, where the inverses are still finite and exact.
    EXPECT_LT((Jr * se2::RightJacobianInverse(xi) - Mat3::Identity()).norm(),
              1e-14 * scale)
        << xi.transpose();
    EXPECT_LT((Jl * se2::LeftJacobianInverse(xi) - Mat3::Identity()).norm(),
              1e-14 * scale)
        << xi.transpose();
    EXPECT_LT((se2::LeftJacobianInverse(xi) * Jl - Mat3::Identity()).norm(),
              1e-14 * scale)
        << xi.transpose();
    // Both fix ξ (ad(ξ) ξ = 0).
    EXPECT_LT((Jr * xi - xi).norm(), 1e-15 * scale);
    EXPECT_LT((Jl * xi - xi).norm(), 1e-15 * scale);
    // The rotation block of Jl is V(ω), that of Jr is V(ω)ᵀ.
    EXPECT_EQ(Mat2(Jl.topLeftCorner<2, 2>()), se2::TranslationCoupling(xi(2)));
    EXPECT_LT((Mat2(Jr.topLeftCorner<2, 2>()) -
               se2::TranslationCoupling(xi(2)).transpose())
                  .norm(),
              1e-16);
    EXPECT_EQ(Jl.row(2), Eigen::RowVector3d(0, 0, 1));
  }
}

// The series branch (θ² < 1) and the closed forms (θ² ≥ 1) meet at θ = 1:
// across 1 ± 1e-9 each map changes by what its long-double series changes
// by, to ~1e-15 (a jump at the cut-over would show here).
TEST(Se2Series, ContinuousAcrossTheCutover) {
  const double h = 1e-9;
  const Vec2 v(0.7, -1.3);
  for (double sign : {1.0, -1.0}) {
    const Vec3 below = Twist(v, sign * (1.0 - h)),
               above = Twist(v, sign * (1.0 + h));
    struct Map {
      const char* name;
      Mat3 (*value)(const Vec3&);
      MatL3 (*reference)(const Vec3&);
    };
    const Map maps[] = {
        {"Jl", [](const Vec3& x) { return Mat3(se2::LeftJacobian(x)); },
         [](const Vec3& x) { return JacobianSeries(x, 1); }},
        {"Jr", [](const Vec3& x) { return Mat3(se2::RightJacobian(x)); },
         [](const Vec3& x) { return JacobianSeries(x, -1); }},
        {"Jl⁻¹",
         [](const Vec3& x) { return Mat3(se2::LeftJacobianInverse(x)); },
         [](const Vec3& x) { return MatL3(JacobianSeries(x, 1).inverse()); }},
        {"Jr⁻¹",
         [](const Vec3& x) { return Mat3(se2::RightJacobianInverse(x)); },
         [](const Vec3& x) { return MatL3(JacobianSeries(x, -1).inverse()); }},
        {"Exp", [](const Vec3& x) { return Mat3(se2::Exp(x).Matrix()); },
         [](const Vec3& x) { return FactorialSeries<3>(HatL(x), 0); }},
    };
    for (const Map& map : maps) {
      const Mat3 jump = map.value(above) - map.value(below);
      const Mat3 expected =
          (map.reference(above) - map.reference(below)).cast<double>();
      EXPECT_LT((jump - expected).norm(), 2e-15) << map.name << " " << sign;
      EXPECT_LT((map.value(above) - map.reference(above).cast<double>()).norm(),
                2e-15)
          << map.name;
      EXPECT_LT((map.value(below) - map.reference(below).cast<double>()).norm(),
                2e-15)
          << map.name;
    }
    // V and V⁻¹ directly.
    const double w0 = sign * (1.0 - h), w1 = sign * (1.0 + h);
    const Mat2 jump =
        se2::TranslationCoupling(w1) - se2::TranslationCoupling(w0);
    EXPECT_LT(
        (jump - (TranslationCouplingSeries(w1) - TranslationCouplingSeries(w0))
                    .cast<double>())
            .norm(),
        1e-15);
    const Mat2 inverse_jump = se2::TranslationCouplingInverse(w1) -
                              se2::TranslationCouplingInverse(w0);
    EXPECT_LT((inverse_jump - (MatL2(TranslationCouplingSeries(w1).inverse()) -
                               MatL2(TranslationCouplingSeries(w0).inverse()))
                                  .cast<double>())
                  .norm(),
              1e-15);
  }
}

TEST(Se2Interpolate, FollowsTheGeodesic) {
  std::mt19937_64 rng(8);
  std::normal_distribution<double> n(0.0, 2.0);
  std::uniform_real_distribution<double> angle(-(kPi - 1e-6), kPi - 1e-6);
  for (int k = 0; k < 100; ++k) {
    const SE2d g0 = RandomPose(&rng);
    const Vec3 xi(n(rng), n(rng), k == 0 ? kPi - 1e-6 : angle(rng));
    const SE2d g1 = g0 * se2::Exp(xi);
    EXPECT_LT((se2::Interpolate(g0, g1, 0.0).Matrix() - g0.Matrix()).norm(),
              1e-15);
    EXPECT_LT((se2::Interpolate(g0, g1, 1.0).Matrix() - g1.Matrix()).norm(),
              1e-13);
    // Along the geodesic: g(s) = g0 Exp(s ξ), the angle moving linearly.
    for (double s : {0.25, 0.5, 0.75}) {
      const SE2d gs = se2::Interpolate(g0, g1, s);
      EXPECT_LT((gs.Matrix() - (g0 * se2::Exp(Vec3(s * xi))).Matrix()).norm(),
                1e-12);
      EXPECT_TRUE(InPrincipalRange(gs.angle()));
      EXPECT_NEAR(so2::NormalizeAngle(gs.angle() - g0.angle() - s * xi(2)), 0.0,
                  1e-12);
    }
    // Equal steps: the midpoint is as far (in twist) from both ends.
    const SE2d mid = se2::Interpolate(g0, g1, 0.5);
    EXPECT_LT(
        (se2::Log(g0.Inverse() * mid) - se2::Log(mid.Inverse() * g1)).norm(),
        1e-12);
  }
}

TEST(Se2Numerics, ExactAndFiniteAtZeroAndTinyAngles) {
  const Vec3 zero = Vec3::Zero();
  EXPECT_EQ(se2::Exp(zero).Matrix(), Mat3::Identity());
  EXPECT_EQ(se2::Log(SE2d()), zero);
  EXPECT_EQ(se2::LeftJacobian(zero), Mat3::Identity());
  EXPECT_EQ(se2::RightJacobian(zero), Mat3::Identity());
  EXPECT_EQ(se2::LeftJacobianInverse(zero), Mat3::Identity());
  EXPECT_EQ(se2::RightJacobianInverse(zero), Mat3::Identity());
  EXPECT_EQ(se2::Adjoint(SE2d()), Mat3::Identity());
  EXPECT_EQ(se2::SmallAdjoint(zero), Mat3::Zero());
  // A pure translation: Exp(v, 0) = (0, v), and the Jacobians' columns are
  // ∓½ Ĵv (p = 0, q = ½ at ω = 0).
  const Vec2 v(0.6, -1.8);
  EXPECT_EQ(se2::Exp(Twist(v, 0.0)).translation(), v);
  EXPECT_EQ(se2::Exp(Twist(v, 0.0)).angle(), 0.0);
  EXPECT_EQ(se2::Log(SE2d(0.0, v)), Twist(v, 0.0));
  const Vec2 half_turned = 0.5 * so2::Generator<double>() * v;
  EXPECT_EQ(Vec2(se2::LeftJacobian(Twist(v, 0.0)).topRightCorner<2, 1>()),
            Vec2(-half_turned));
  EXPECT_EQ(Vec2(se2::RightJacobian(Twist(v, 0.0)).topRightCorner<2, 1>()),
            half_turned);
  for (double omega : {0.0, 1e-300, -1e-300, 1e-160, 1e-15, -1e-12, 1e-8}) {
    const Vec3 xi = Twist(v, omega);
    const SE2d g = se2::Exp(xi);
    EXPECT_TRUE(g.IsFinite()) << omega;
    EXPECT_TRUE(se2::Log(g).allFinite()) << omega;
    EXPECT_TRUE(se2::LeftJacobian(xi).allFinite()) << omega;
    EXPECT_TRUE(se2::RightJacobian(xi).allFinite()) << omega;
    EXPECT_TRUE(se2::LeftJacobianInverse(xi).allFinite()) << omega;
    EXPECT_TRUE(se2::RightJacobianInverse(xi).allFinite()) << omega;
    EXPECT_TRUE(se2::TranslationCoupling(omega).allFinite()) << omega;
    EXPECT_TRUE(se2::TranslationCouplingInverse(omega).allFinite()) << omega;
    EXPECT_TRUE(se2::Interpolate(SE2d(), g, 0.5).IsFinite()) << omega;
    EXPECT_EQ(g.angle(), omega);
    EXPECT_LT((se2::Log(g) - xi).norm(), 1e-15) << omega;
  }
  // Large but finite inputs.
  for (const Vec3& xi : {Vec3(1e150, -1e150, 0.5), Vec3(1, 2, 1e6),
                         Vec3(1e100, 1, -1e10), Vec3(0, 0, 2 * kPi)}) {
    const SE2d g = se2::Exp(xi);
    EXPECT_TRUE(g.IsFinite()) << xi.transpose();
    EXPECT_TRUE(se2::Log(g).allFinite()) << xi.transpose();
    EXPECT_TRUE(se2::LeftJacobian(xi).allFinite()) << xi.transpose();
    EXPECT_TRUE(se2::RightJacobian(xi).allFinite()) << xi.transpose();
    EXPECT_TRUE(se2::Adjoint(g).allFinite()) << xi.transpose();
    EXPECT_TRUE(se2::SmallAdjoint(xi).allFinite()) << xi.transpose();
  }
}

}  // namespace
}  // namespace liegraph
