// The planar pose manifolds (SE2Manifold, SE2LeftManifold and the Ceres
// pose_graph_2d baseline PlanarAngleManifold) satisfy Ceres' manifold
// invariants (ceres/manifold_test_utils.h) at random poses and at angles
// near ±π; their Plus is the documented perturbation; the Lie manifolds keep
// the stored angle continuous (no jump of 2π when a step crosses ±π) while
// the baseline wraps it; and both analytic Jacobians match central
// differences, also at stored angles outside (−π, π].
#include <ceres/manifold_test_utils.h>
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <vector>

#include "liegraph/manifold/ceres_manifolds.h"
#include "liegraph/manifold/se2.h"
#include "liegraph/tests/support/lie_test_support.h"

namespace liegraph {
namespace {

using ceres::Matrix;
using ceres::Vector;
using testing::CentralDifference;
using testing::kPi;
using testing::RelativeError;

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

enum class PlanarManifold { kSe2, kSe2Left, kPlanarAngle };

const char* Name(PlanarManifold p) {
  switch (p) {
    case PlanarManifold::kSe2:
      return "se2";
    case PlanarManifold::kSe2Left:
      return "se2_left";
    case PlanarManifold::kPlanarAngle:
      return "planar_angle";
  }
  return "?";
}

void PrintTo(PlanarManifold p, std::ostream* os) { *os << Name(p); }

std::unique_ptr<ceres::Manifold> MakeManifold(PlanarManifold p) {
  switch (p) {
    case PlanarManifold::kSe2:
      return std::make_unique<SE2Manifold>();
    case PlanarManifold::kSe2Left:
      return std::make_unique<SE2LeftManifold>();
    case PlanarManifold::kPlanarAngle:
      break;
  }
  return std::make_unique<PlanarAngleManifold>();
}

constexpr double kTolerance = 1e-9;

// Ceres 2.1's macro names its matchers unqualified and declares a local, so
// it runs inside a function of its own with the ceres namespace visible.
void ExpectManifoldInvariants(const ceres::Manifold& manifold, const Vector& x,
                              const Vector& delta, const Vector& y) {
  using namespace ceres;  // NOLINT(build/namespaces): required by the 2.1 macro
  EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(manifold, x, delta, y, kTolerance);
}

Vector Stored(double x, double y, double theta) {
  Vector v(3);
  v << x, y, theta;
  return v;
}

Vector Stored(const SE2d& g) {
  Vector v(3);
  g.ToArray(v.data());
  return v;
}

SE2d RandomPose(std::mt19937_64* rng) {
  std::normal_distribution<double> n(0.0, 3.0);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  return SE2d(angle(*rng), Vec2(n(*rng), n(*rng)));
}

// A tangent step with |δθ| ≤ max_angle.
Vector RandomStep(std::mt19937_64* rng, double max_angle) {
  std::normal_distribution<double> n(0.0, 2.0);
  std::uniform_real_distribution<double> angle(-max_angle, max_angle);
  return Stored(n(*rng), n(*rng), angle(*rng));
}

// The largest tangent angle for which Minus(Plus(x, δ), x) = δ.
constexpr double kMaxStepAngle = kPi - 1e-3;

// The identity and random poses.
std::vector<Vector> GenericPoints(std::mt19937_64* rng) {
  std::vector<Vector> points = {Stored(0, 0, 0)};
  for (int k = 0; k < 10; ++k) points.push_back(Stored(RandomPose(rng)));
  return points;
}

// Stored angles at and near ±π. The baseline's Plus wraps its angle, so it
// is discontinuous in δ where θ + δθ crosses π: its points stay 1e-2 away
// from ±π, which Ceres' Ridders steps (the largest is 1e-4·2⁵ = 3.2e-3) and
// the central differences here (1e-6) do not cross. (At π − 1e-3 Ceres'
// numeric PlusJacobian of the baseline is off by a factor ~2000.)
std::vector<Vector> HalfTurnPoints(PlanarManifold p) {
  std::vector<double> angles = {kPi - 1e-2, -kPi + 1e-2};
  if (p != PlanarManifold::kPlanarAngle) {
    for (double theta : {kPi - 1e-3, kPi - 1e-6, kPi - 1e-9, kPi, -kPi + 1e-9,
                         -kPi + 1e-6, -kPi + 1e-3})
      angles.push_back(theta);
  }
  std::vector<Vector> points;
  for (double theta : angles) points.push_back(Stored(1.5, -2.0, theta));
  return points;
}

// Stored angles outside (−π, π], as a sign-keeping Plus leaves them after
// steps across ±π: the Lie manifolds read any of them (the baseline's Plus
// would wrap them back at once, so it is not tested there).
std::vector<Vector> UnwrappedPoints() {
  return {Stored(1.5, -2.0, kPi + 1e-3), Stored(0.5, 1.0, -kPi - 1e-6),
          Stored(-1.0, 3.0, 7.0), Stored(2.0, 0.0, -20.0)};
}

class PlanarManifoldTest : public ::testing::TestWithParam<PlanarManifold> {};

TEST_P(PlanarManifoldTest, InvariantsHold) {
  const std::unique_ptr<ceres::Manifold> manifold = MakeManifold(GetParam());
  ASSERT_EQ(manifold->AmbientSize(), 3);
  ASSERT_EQ(manifold->TangentSize(), 3);
  std::mt19937_64 rng(42);
  for (const Vector& x : GenericPoints(&rng)) {
    // A random step, and steps at the largest angle either way (for the
    // baseline: y's angle wraps).
    for (double angle : {0.0, kMaxStepAngle, -kMaxStepAngle}) {
      Vector delta = RandomStep(&rng, kMaxStepAngle);
      if (angle != 0.0) delta(2) = angle;
      Vector y(3);
      ASSERT_TRUE(manifold->Plus(x.data(), delta.data(), y.data()));
      ExpectManifoldInvariants(*manifold, x, delta, y);
    }
  }
}

TEST_P(PlanarManifoldTest, InvariantsHoldNearHalfTurns) {
  const std::unique_ptr<ceres::Manifold> manifold = MakeManifold(GetParam());
  std::mt19937_64 rng(43);
  std::vector<Vector> points = HalfTurnPoints(GetParam());
  if (GetParam() != PlanarManifold::kPlanarAngle)
    for (const Vector& x : UnwrappedPoints()) points.push_back(x);
  for (const Vector& x : points) {
    // Small steps that cross ±π, and large ones.
    for (double angle : {2e-3, -2e-3, 1.0, kMaxStepAngle, -kMaxStepAngle}) {
      Vector delta = RandomStep(&rng, 1.0);
      delta(2) = angle;
      Vector y(3);
      ASSERT_TRUE(manifold->Plus(x.data(), delta.data(), y.data()));
      ExpectManifoldInvariants(*manifold, x, delta, y);
    }
  }
}

// The analytic PlusJacobian (3×3, row-major) against central differences of
// Plus(x, ·) at 0, and MinusJacobian against those of Minus(·, x) at x.
TEST_P(PlanarManifoldTest, JacobiansMatchCentralDifferences) {
  const std::unique_ptr<ceres::Manifold> manifold = MakeManifold(GetParam());
  std::mt19937_64 rng(44);
  std::vector<Vector> points = GenericPoints(&rng);
  for (const Vector& x : HalfTurnPoints(GetParam())) points.push_back(x);
  if (GetParam() != PlanarManifold::kPlanarAngle)
    for (const Vector& x : UnwrappedPoints()) points.push_back(x);
  for (const Vector& x : points) {
    const Vec3 x3 = x;
    RowMat3 plus_jacobian, minus_jacobian;
    ASSERT_TRUE(manifold->PlusJacobian(x.data(), plus_jacobian.data()));
    ASSERT_TRUE(manifold->MinusJacobian(x.data(), minus_jacobian.data()));
    const Mat3 numeric_plus = CentralDifference<3, 3>(
        [&](const Vec3& delta) {
          Vec3 out;
          manifold->Plus(x.data(), delta.data(), out.data());
          return out;
        },
        Vec3::Zero().eval());
    const Mat3 numeric_minus = CentralDifference<3, 3>(
        [&](const Vec3& y) {
          Vec3 out;
          manifold->Minus(y.data(), x.data(), out.data());
          return out;
        },
        x3);
    EXPECT_LT(RelativeError(Mat3(plus_jacobian), numeric_plus), 1e-9)
        << x.transpose() << "\n"
        << plus_jacobian << "\nvs\n"
        << numeric_plus;
    EXPECT_LT(RelativeError(Mat3(minus_jacobian), numeric_minus), 1e-9)
        << x.transpose() << "\n"
        << minus_jacobian << "\nvs\n"
        << numeric_minus;
    // Minus undoes Plus to first order.
    EXPECT_LT((minus_jacobian * plus_jacobian - Mat3::Identity()).norm(),
              1e-15);
  }
}

// Minus does not care which of the angles θ + 2πk either point stores.
TEST_P(PlanarManifoldTest, MinusIgnoresWholeTurnsInTheStoredAngles) {
  const std::unique_ptr<ceres::Manifold> manifold = MakeManifold(GetParam());
  std::mt19937_64 rng(45);
  for (int k = 0; k < 50; ++k) {
    const Vector x = Stored(RandomPose(&rng)), y = Stored(RandomPose(&rng));
    Vector d(3), d_turned(3);
    ASSERT_TRUE(manifold->Minus(y.data(), x.data(), d.data()));
    Vector x_turned = x, y_turned = y;
    x_turned(2) -= 2 * kPi;
    y_turned(2) += 4 * kPi;
    ASSERT_TRUE(
        manifold->Minus(y_turned.data(), x_turned.data(), d_turned.data()));
    // (Equal unless the relative angle is within rounding of ±π.)
    EXPECT_LT((d - d_turned).norm(), 1e-12)
        << x.transpose() << " " << y.transpose();
    EXPECT_GT(d(2), -kPi);
    EXPECT_LE(d(2), kPi);
  }
}

INSTANTIATE_TEST_SUITE_P(AllPlanarParametrizations, PlanarManifoldTest,
                         ::testing::Values(PlanarManifold::kSe2,
                                           PlanarManifold::kSe2Left,
                                           PlanarManifold::kPlanarAngle),
                         [](const auto& info) { return Name(info.param); });

TEST(PlanarManifolds, PlusIsTheDocumentedPerturbation) {
  std::mt19937_64 rng(9);
  for (int k = 0; k < 50; ++k) {
    const SE2d g = RandomPose(&rng);
    const Vector delta = RandomStep(&rng, 2.0);
    const Vec3 xi = delta;
    const Vector x = Stored(g);
    Vector out(3);
    SE2Manifold().Plus(x.data(), delta.data(), out.data());
    EXPECT_LT(
        (SE2d::FromArray(out.data()).Matrix() - (g * se2::Exp(xi)).Matrix())
            .norm(),
        1e-13);
    SE2LeftManifold().Plus(x.data(), delta.data(), out.data());
    EXPECT_LT(
        (SE2d::FromArray(out.data()).Matrix() - (se2::Exp(xi) * g).Matrix())
            .norm(),
        1e-13);
    // The baseline: the translation moves in the world frame, by δt itself.
    PlanarAngleManifold().Plus(x.data(), delta.data(), out.data());
    EXPECT_EQ(out(0), x(0) + delta(0));
    EXPECT_EQ(out(1), x(1) + delta(1));
    EXPECT_EQ(out(2), so2::NormalizeAngle(x(2) + delta(2)));
    // Minus inverts each.
    Vector back(3);
    for (PlanarManifold p : {PlanarManifold::kSe2, PlanarManifold::kSe2Left,
                             PlanarManifold::kPlanarAngle}) {
      const std::unique_ptr<ceres::Manifold> manifold = MakeManifold(p);
      ASSERT_TRUE(manifold->Plus(x.data(), delta.data(), out.data()));
      ASSERT_TRUE(manifold->Minus(out.data(), x.data(), back.data()));
      EXPECT_LT((back - delta).norm(), 1e-13) << Name(p);
    }
  }
}

// A step across ±π: the Lie manifolds store the angle nearest to x's, so a
// small step is a small change of the stored numbers (Ceres measures steps
// and gradients in them); the baseline wraps to (−π, π] and jumps by 2π.
TEST(PlanarManifolds, StoredAngleStaysContinuousAcrossAHalfTurn) {
  const SE2Manifold right;
  const SE2LeftManifold left;
  const PlanarAngleManifold baseline;
  for (double sign : {1.0, -1.0}) {
    const Vector x = Stored(1.0, -0.5, sign * (kPi - 1e-3));
    const Vector step = Stored(0.01, -0.02, sign * 2e-3);
    for (const ceres::Manifold* manifold :
         {static_cast<const ceres::Manifold*>(&right),
          static_cast<const ceres::Manifold*>(&left)}) {
      Vector y(3);
      ASSERT_TRUE(manifold->Plus(x.data(), step.data(), y.data()));
      EXPECT_NEAR(y(2), sign * (kPi + 1e-3), 1e-15) << sign;
      EXPECT_LT((y - x).lpNorm<Eigen::Infinity>(), 0.05);
      // The same pose as the wrapped angle would give.
      EXPECT_NEAR(SE2d::FromArray(y.data()).angle(), -sign * (kPi - 1e-3),
                  1e-15);
      // Minus from either side is the step's angle.
      Vector d(3);
      ASSERT_TRUE(manifold->Minus(y.data(), x.data(), d.data()));
      EXPECT_NEAR(d(2), sign * 2e-3, 1e-15);
      EXPECT_LT((d - step).norm(), 1e-14);
    }
    Vector y(3);
    ASSERT_TRUE(baseline.Plus(x.data(), step.data(), y.data()));
    EXPECT_NEAR(y(2), -sign * (kPi - 1e-3), 1e-15) << sign;
    Vector d(3);
    ASSERT_TRUE(baseline.Minus(y.data(), x.data(), d.data()));
    EXPECT_NEAR(d(2), sign * 2e-3, 1e-15);
  }
}

// Many small steps one way: the stored angle is the running sum of the steps
// (never jumping by 2π), and the pose is the product of the steps.
TEST(PlanarManifolds, StoredAngleAccumulatesOverManyTurns) {
  const SE2Manifold right;
  const SE2LeftManifold left;
  for (const ceres::Manifold* manifold :
       {static_cast<const ceres::Manifold*>(&right),
        static_cast<const ceres::Manifold*>(&left)}) {
    Vector x = Stored(0.3, 0.4, 0.1);
    SE2d product = SE2d::FromArray(x.data());
    const Vector step = Stored(2e-3, 1e-3, 1e-2);
    for (int k = 0; k < 2000; ++k) {  // 20 rad ≈ 3.2 turns
      Vector y(3);
      ASSERT_TRUE(manifold->Plus(x.data(), step.data(), y.data()));
      ASSERT_LT(std::abs(y(2) - x(2) - 1e-2), 1e-12) << k;
      x = y;
      product = manifold == &right ? product * se2::Exp(Vec3(step))
                                   : se2::Exp(Vec3(step)) * product;
    }
    EXPECT_NEAR(x(2), 0.1 + 20.0, 1e-10);
    EXPECT_LT((SE2d::FromArray(x.data()).Matrix() - product.Matrix()).norm(),
              1e-10);
  }
}

}  // namespace
}  // namespace liegraph
