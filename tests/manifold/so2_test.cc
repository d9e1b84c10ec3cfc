// Tests of manifold/so2.h: the angle normalisation to (−π, π] (range,
// idempotence, the right multiple of 2π, also far from the origin and an ulp
// away from odd multiples of π), Hat/Vee and the generator, Exp against the
// matrix exponential series, Log∘Exp and Exp∘Log, and the half-turn, whose
// logarithm is +π whichever the sign of the matrix' zero.
#include "liegraph/manifold/so2.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <limits>
#include <random>
#include <vector>

#include "liegraph/tests/support/lie_test_support.h"

namespace liegraph {
namespace {

using testing::kPi;
using testing::SpecialAngles;

using Mat2 = Eigen::Matrix2d;
using Vec2 = Eigen::Vector2d;
using L = long double;

// The special angles and their negatives (−π included).
std::vector<double> SignedSpecialAngles() {
  std::vector<double> result;
  for (double theta : SpecialAngles()) {
    result.push_back(theta);
    if (theta != 0.0) result.push_back(-theta);
  }
  return result;
}

// The special angles, their negatives and random angles in [−π, π].
std::vector<double> TestAngles() {
  std::vector<double> result = SignedSpecialAngles();
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-kPi, kPi);
  for (int k = 0; k < 200; ++k) result.push_back(u(rng));
  return result;
}

bool InPrincipalRange(double theta) { return theta > -kPi && theta <= kPi; }

// How far x − r is from a whole number of the turns 2π (the double 2·kPi the
// code subtracts), in long double, and the number of turns.
L TurnResidual(double x, double r, long long* turns) {
  const L two_pi = 2 * static_cast<L>(kPi);
  const L difference = static_cast<L>(x) - static_cast<L>(r);
  *turns = std::llround(difference / two_pi);
  return std::fabs(difference - two_pi * static_cast<L>(*turns));
}

TEST(So2NormalizeAngle, LeavesThePrincipalRangeUntouched) {
  for (double theta : TestAngles()) {
    if (!InPrincipalRange(theta)) continue;
    EXPECT_EQ(so2::NormalizeAngle(theta), theta);
  }
  EXPECT_EQ(so2::NormalizeAngle(kPi), kPi);
  EXPECT_EQ(so2::NormalizeAngle(-kPi), kPi);  // −π is the same angle as π
  EXPECT_EQ(so2::NormalizeAngle(std::nextafter(-kPi, 0.0)),
            std::nextafter(-kPi, 0.0));
  EXPECT_EQ(so2::NormalizeAngle(0.0), 0.0);
}

TEST(So2NormalizeAngle, SubtractsWholeTurnsIntoTheRangeAndIsIdempotent) {
  std::vector<double> inputs;
  for (double theta : TestAngles())
    for (long long k : {1LL, -1LL, 2LL, -3LL, 17LL, -1000LL, 1000000LL,
                        -123456789LL, 1000000000LL})
      inputs.push_back(theta + 2 * kPi * static_cast<double>(k));
  // An ulp or two either side of odd multiples of π, where a rounded
  // 2π·turns can leave the result just outside (−π, π].
  for (long long k = -20000; k <= 20000; k += 7) {
    const double odd = static_cast<double>(2 * k + 1) * kPi;
    double below = odd, above = odd;
    for (int step = 0; step < 3; ++step) {
      inputs.push_back(below);
      inputs.push_back(above);
      below = std::nextafter(below, -HUGE_VAL);
      above = std::nextafter(above, HUGE_VAL);
    }
  }
  for (double x :
       {3 * kPi, -3 * kPi, 5 * kPi, -5 * kPi, 7.0, -7.0, 1e3, 1e6, -1e9})
    inputs.push_back(x);
  for (double x : inputs) {
    const double r = so2::NormalizeAngle(x);
    ASSERT_TRUE(InPrincipalRange(r))
        << std::setprecision(17) << x << " -> " << r;
    EXPECT_EQ(so2::NormalizeAngle(r), r) << std::setprecision(17) << x;
    // x − r is a whole number of turns, up to the rounding of x itself.
    long long turns = 0;
    const L residual = TurnResidual(x, r, &turns);
    EXPECT_LE(residual, 4 * std::numeric_limits<double>::epsilon() *
                            std::max(1.0, std::abs(x)))
        << std::setprecision(17) << x << " -> " << r;
    if (InPrincipalRange(x)) {
      EXPECT_EQ(turns, 0);
    }
  }
  // Whole turns from an angle well inside the range give it back (to the
  // rounding of x, which grows with |x|).
  for (long long k : {1LL, -7LL, 1000LL, -1000000LL}) {
    const double x = 0.75 + 2 * kPi * static_cast<double>(k);
    EXPECT_NEAR(so2::NormalizeAngle(x), 0.75,
                4 * std::numeric_limits<double>::epsilon() * std::abs(x));
  }
}

TEST(So2NormalizeAngle, HugeInputsStayFiniteAndInRange) {
  for (double x : {1e15, -1e15, 4e15, 1e16, -3e16, 1e17, 1e100, -1e300,
                   std::numeric_limits<double>::max(),
                   std::numeric_limits<double>::lowest()}) {
    const double r = so2::NormalizeAngle(x);
    EXPECT_TRUE(std::isfinite(r)) << x;
    EXPECT_TRUE(InPrincipalRange(r))
        << std::setprecision(17) << x << " -> " << r;
  }
}

TEST(So2Hat, VeeInvertsHatAndTheGeneratorIsAQuarterTurn) {
  const Mat2 J = so2::Generator<double>();
  EXPECT_EQ(J, (Mat2() << 0, -1, 1, 0).finished());
  EXPECT_EQ(Mat2(J * J), Mat2(-Mat2::Identity()));
  EXPECT_LT((J - so2::Exp(kPi / 2)).norm(), 1e-16);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int k = 0; k < 50; ++k) {
    const double theta = u(rng);
    const Vec2 v(u(rng), u(rng));
    EXPECT_EQ(so2::Hat(theta), (Mat2() << 0, -theta, theta, 0).finished());
    EXPECT_EQ(so2::Vee(so2::Hat(theta)), theta);
    // Ĵv is v turned by +90°: orthogonal, same length, positive orientation.
    const Vec2 w = J * v;
    EXPECT_EQ(w.dot(v), 0.0);
    EXPECT_EQ(w.norm(), v.norm());
    EXPECT_GT(v.x() * w.y() - v.y() * w.x(), 0.0);
    // Vee reads the skew part of a matrix that is not exactly skew.
    const double a = u(rng), b = u(rng), e = 1e-3 * u(rng);
    EXPECT_NEAR(so2::Vee((Mat2() << a, -theta + e, theta + e, b).finished()),
                theta, 1e-15);
  }
  for (double theta : SignedSpecialAngles())
    EXPECT_EQ(so2::Vee(so2::Hat(theta)), theta);
}

// exp(θĴ) by its power series in long double: independent of sin/cos.
Mat2 MatrixExponentialSeries(double theta) {
  using M = Eigen::Matrix<L, 2, 2>;
  const M W = so2::Hat(static_cast<L>(theta));
  M sum = M::Identity(), term = M::Identity();
  for (int k = 1; k < 200; ++k) {
    term = (term * W) / static_cast<L>(k);
    sum += term;
    if (term.norm() < 1e-30L) break;
  }
  return sum.cast<double>();
}

TEST(So2Exp, IsARotationAndMatchesTheMatrixExponentialSeries) {
  // (Beyond |θ| ≈ 7 the long-double series itself cancels too much.)
  std::vector<double> angles = TestAngles();
  for (double theta : {4.0, -5.5, 2 * kPi, 7.0, -7.0}) angles.push_back(theta);
  for (double theta : angles) {
    const Mat2 R = so2::Exp(theta);
    EXPECT_LT((R.transpose() * R - Mat2::Identity()).norm(), 4e-16) << theta;
    EXPECT_NEAR(R.determinant(), 1.0, 4e-16);
    EXPECT_LT((R - MatrixExponentialSeries(theta)).norm(), 4e-16) << theta;
    // A positive angle turns counter-clockwise.
    if (theta > 0 && theta < kPi) {
      EXPECT_GT(R(1, 0), 0.0) << theta;
    }
  }
  // A one-parameter group: Exp(a) Exp(b) = Exp(a + b).
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  for (int k = 0; k < 100; ++k) {
    const double a = u(rng), b = u(rng);
    EXPECT_LT((so2::Exp(a) * so2::Exp(b) - so2::Exp(a + b)).norm(), 1e-15);
  }
}

TEST(So2Log, InvertsExpOnThePrincipalRange) {
  for (double theta : TestAngles()) {
    const double log = so2::Log(so2::Exp(theta));
    if (theta == -kPi) {
      EXPECT_EQ(log, kPi);
      continue;
    }
    // Relative near 0 (a Log that returned 0 at 1e-15 would fail), ~1 ulp
    // of π near a half-turn.
    EXPECT_LE(std::abs(log - theta), std::max(2e-16 * std::abs(theta), 1e-300))
        << theta;
    EXPECT_TRUE(InPrincipalRange(log));
  }
  // Beyond the range: the principal angle.
  for (double theta : {4.0, -4.0, 7.5, -100.0, 1e4}) {
    const double log = so2::Log(so2::Exp(theta));
    EXPECT_TRUE(InPrincipalRange(log));
    EXPECT_NEAR(log, so2::NormalizeAngle(theta),
                1e-15 * std::max(1.0, std::abs(theta)))
        << theta;
  }
}

TEST(So2Log, HalfTurnIsPlusPi) {
  // −I with either sign of zero below the diagonal, and the rounded Exp(±π).
  EXPECT_EQ(so2::Log((Mat2() << -1, 0, 0, -1).finished()), kPi);
  EXPECT_EQ(so2::Log((Mat2() << -1, 0, -0.0, -1).finished()), kPi);
  EXPECT_EQ(so2::Log((Mat2() << -1, -0.0, -0.0, -1).finished()), kPi);
  EXPECT_EQ(so2::Log(so2::Exp(kPi)), kPi);
  EXPECT_EQ(so2::Log(so2::Exp(-kPi)), kPi);
  // 3·kPi is not 3π: its sine is +3.7e-16, so its Log is just below π.
  EXPECT_NEAR(so2::Log(so2::Exp(3 * kPi)), kPi, 1e-15);
  EXPECT_LE(so2::Log(so2::Exp(3 * kPi)), kPi);
  // Just past the half-turn on either side: ≈ ∓π, continuous in R.
  EXPECT_NEAR(so2::Log(so2::Exp(kPi + 1e-9)), -kPi + 1e-9, 1e-15);
  EXPECT_NEAR(so2::Log(so2::Exp(-kPi - 1e-9)), kPi - 1e-9, 1e-15);
}

TEST(So2Log, ExpOfLogIsTheRotationAndNeedsNoExactOrthogonality) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  std::vector<double> angles = TestAngles();
  for (int k = 0; k < 200; ++k) angles.push_back(u(rng));
  for (double theta : angles) {
    const Mat2 R = so2::Exp(theta);
    const double log = so2::Log(R);
    EXPECT_TRUE(InPrincipalRange(log)) << theta;
    EXPECT_LT((so2::Exp(log) - R).norm(), 4e-16) << theta;
    // A positive multiple of R has the same angle.
    EXPECT_NEAR(so2::Log(Mat2(3.5 * R)), log, 1e-15) << theta;
  }
  // Relative rotation: Log(R(a)ᵀ R(b)) = b − a wrapped.
  for (int k = 0; k < 100; ++k) {
    const double a = u(rng), b = u(rng);
    const double log = so2::Log(Mat2(so2::Exp(a).transpose() * so2::Exp(b)));
    EXPECT_NEAR(so2::NormalizeAngle(log - (b - a)), 0.0, 1e-14)
        << a << " " << b;
  }
}

}  // namespace
}  // namespace liegraph
