// The pose and rotation manifolds satisfy Ceres' manifold invariants
// (ceres/manifold_test_utils.h: Plus/Minus identities and both Jacobians
// against numeric differentiation) at random points, near the cut locus
// (relative rotations of angle ≈ π), at rotations of angle ≈ π and at the
// identity; their Plus is what the name says and keeps the stored
// quaternion's sign.
#include "liegraph/manifold/ceres_manifolds.h"

#include <ceres/manifold_test_utils.h>
#include <ceres/product_manifold.h>
#include <gtest/gtest.h>

#include <random>

#include "liegraph/manifold/se3.h"
#include "liegraph/tests/support/lie_test_support.h"

namespace liegraph {
namespace {

// The four ways of moving a 7-double pose block that the solver offers
// (solver/parametrization.h), built here from the manifold layer alone.
enum class PoseManifold { kSe3, kSe3Left, kSo3xR3, kQuaternion };

const char* Name(PoseManifold p) {
  switch (p) {
    case PoseManifold::kSe3:
      return "se3";
    case PoseManifold::kSe3Left:
      return "se3_left";
    case PoseManifold::kSo3xR3:
      return "so3xr3";
    case PoseManifold::kQuaternion:
      return "quaternion";
  }
  return "?";
}

std::unique_ptr<ceres::Manifold> MakePoseManifold(PoseManifold p) {
  switch (p) {
    case PoseManifold::kSe3:
      return std::make_unique<SE3Manifold>();
    case PoseManifold::kSe3Left:
      return std::make_unique<SE3LeftManifold>();
    case PoseManifold::kSo3xR3:
      return std::make_unique<
          ceres::ProductManifold<ceres::EuclideanManifold<3>, SO3Manifold>>();
    case PoseManifold::kQuaternion:
      break;
  }
  return std::make_unique<ceres::ProductManifold<
      ceres::EuclideanManifold<3>, ceres::EigenQuaternionManifold>>();
}

// Test names and failure messages print the manifold by name.
void PrintTo(PoseManifold p, std::ostream* os) { *os << Name(p); }

using ceres::Matrix;
using ceres::Vector;
using testing::kPi;
using testing::RandomPose;
using testing::RandomTwist;
using testing::RandomUnitVector;

constexpr double kTolerance = 1e-9;

// Ceres 2.1's macro names its matchers unqualified and declares a local, so
// it runs inside a function of its own with the ceres namespace visible.
void ExpectManifoldInvariants(const ceres::Manifold& manifold, const Vector& x,
                              const Vector& delta, const Vector& y) {
  using namespace ceres;  // NOLINT(build/namespaces): required by the 2.1 macro
  EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(manifold, x, delta, y, kTolerance);
}

Vector PoseVector(const SE3d& g) {
  Vector x(7);
  g.ToArray(x.data());
  return x;
}

// Base points: the identity, random poses, and a rotation of angle π − 1e-2
// (w ≈ 5e-3: Ridders steps of Plus do not flip the quaternion sign).
std::vector<SE3d> BasePoses(std::mt19937_64* rng) {
  std::vector<SE3d> poses = {SE3d()};
  for (int k = 0; k < 10; ++k) poses.push_back(RandomPose(rng));
  Vector6<double> xi;
  xi << 1.0, -2.0, 0.5, (kPi - 1e-2) * RandomUnitVector(rng);
  poses.push_back(se3::Exp(xi));
  return poses;
}

// Rotations of angle π − 1e-6, π − 1e-9, π (rounded) and an exact half-turn
// (w = 0), where a Plus that canonicalised the sign (w ≥ 0) would jump for
// steps of either sign, so that Ceres' numeric derivative of Plus would
// fail there.
std::vector<SE3d> HalfTurnPoses(std::mt19937_64* rng) {
  std::vector<SE3d> poses;
  for (double theta : {kPi - 1e-6, kPi - 1e-9, kPi}) {
    Vector6<double> xi;
    xi << 1.0, -2.0, 0.5, theta * RandomUnitVector(rng);
    poses.push_back(se3::Exp(xi));
  }
  poses.push_back(
      SE3d(Eigen::Quaterniond(0, 0.6, 0, 0.8), Eigen::Vector3d(3, 2, 1)));
  return poses;
}

// The largest tangent rotation for which Minus(Plus(x, δ), x) = δ: full
// angles for liegraph's manifolds, half angles for Ceres' quaternion.
double MaxTangentRotation(PoseManifold p) {
  return p == PoseManifold::kQuaternion ? (kPi - 1e-3) / 2 : kPi - 1e-3;
}

class PoseManifoldTest : public ::testing::TestWithParam<PoseManifold> {};

TEST_P(PoseManifoldTest, InvariantsHold) {
  const std::unique_ptr<ceres::Manifold> manifold_ptr =
      MakePoseManifold(GetParam());
  const ceres::Manifold& manifold = *manifold_ptr;
  ASSERT_EQ(manifold.AmbientSize(), 7);
  ASSERT_EQ(manifold.TangentSize(), 6);
  std::mt19937_64 rng(42);
  const double max_rotation = MaxTangentRotation(GetParam());
  for (const SE3d& base : BasePoses(&rng)) {
    const Vector x = PoseVector(base);
    // A random step, and one at the largest rotation (y near the cut locus).
    for (double angle : {-1.0, max_rotation}) {
      Vector delta = RandomTwist(&rng, max_rotation);
      if (angle > 0) delta.tail<3>() = angle * RandomUnitVector(&rng);
      Vector y(7);
      const Vector step =
          angle > 0 ? delta : Vector(RandomTwist(&rng, max_rotation));
      ASSERT_TRUE(manifold.Plus(x.data(), step.data(), y.data()));
      ExpectManifoldInvariants(manifold, x, delta, y);
    }
  }
}

TEST_P(PoseManifoldTest, InvariantsHoldAtHalfTurns) {
  const std::unique_ptr<ceres::Manifold> manifold =
      MakePoseManifold(GetParam());
  std::mt19937_64 rng(43);
  for (const SE3d& base : HalfTurnPoses(&rng)) {
    for (const double sign : {1.0, -1.0}) {  // stored as q and as −q
      Vector x = PoseVector(base);
      x.tail<4>() *= sign;
      const Vector delta = RandomTwist(&rng, MaxTangentRotation(GetParam()));
      Vector y(7);
      ASSERT_TRUE(manifold->Plus(x.data(), delta.data(), y.data()));
      ExpectManifoldInvariants(*manifold, x, delta, y);
    }
  }
}

// A small step changes the stored numbers a little, whatever the sign of
// the stored quaternion: Ceres' gradient and step norms are measured so.
TEST_P(PoseManifoldTest, PlusKeepsTheStoredQuaternionSign) {
  const std::unique_ptr<ceres::Manifold> manifold =
      MakePoseManifold(GetParam());
  std::mt19937_64 rng(44);
  std::vector<SE3d> bases = BasePoses(&rng);
  for (const SE3d& pose : HalfTurnPoses(&rng)) bases.push_back(pose);
  for (const SE3d& base : bases) {
    for (const double sign : {1.0, -1.0}) {
      Vector x = PoseVector(base);
      x.tail<4>() *= sign;
      Vector6<double> step = 1e-3 * RandomTwist(&rng, 1.0);
      Vector y(7);
      ASSERT_TRUE(manifold->Plus(x.data(), step.data(), y.data()));
      EXPECT_LT((y - x).lpNorm<Eigen::Infinity>(), 1e-2);
      EXPECT_GT(y.tail<4>().dot(x.tail<4>()), 0.99);
    }
  }
}

TEST_P(PoseManifoldTest, MinusIgnoresTheQuaternionSign) {
  if (GetParam() == PoseManifold::kQuaternion)
    GTEST_SKIP()
        << "Ceres' EigenQuaternionManifold::Minus depends on the sign of q";
  const std::unique_ptr<ceres::Manifold> manifold =
      MakePoseManifold(GetParam());
  std::mt19937_64 rng(7);
  for (int k = 0; k < 20; ++k) {
    const Vector x = PoseVector(RandomPose(&rng));
    Vector y = PoseVector(RandomPose(&rng));
    Vector d1(6), d2(6);
    ASSERT_TRUE(manifold->Minus(y.data(), x.data(), d1.data()));
    y.tail<4>() *= -1.0;  // the same rotation
    ASSERT_TRUE(manifold->Minus(y.data(), x.data(), d2.data()));
    EXPECT_LT((d1 - d2).norm(), 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(AllParametrizations, PoseManifoldTest,
                         ::testing::Values(PoseManifold::kSe3,
                                           PoseManifold::kSe3Left,
                                           PoseManifold::kSo3xR3,
                                           PoseManifold::kQuaternion),
                         [](const auto& info) { return Name(info.param); });

TEST(SO3Manifold, InvariantsHold) {
  const SO3Manifold manifold;
  std::mt19937_64 rng(3);
  for (const SE3d& base : BasePoses(&rng)) {
    Vector x(4);
    x << base.rotation().x(), base.rotation().y(), base.rotation().z(),
        base.rotation().w();
    for (double angle : {1.0, kPi - 1e-3}) {
      const Vector delta = angle * RandomUnitVector(&rng);
      Vector y(4);
      ASSERT_TRUE(manifold.Plus(x.data(), delta.data(), y.data()));
      ExpectManifoldInvariants(manifold, x, delta, y);
    }
  }
}

TEST(PoseManifolds, PlusIsTheDocumentedPerturbation) {
  std::mt19937_64 rng(9);
  for (int k = 0; k < 20; ++k) {
    const SE3d g = RandomPose(&rng);
    const Vector6<double> xi = RandomTwist(&rng, 2.0);
    const Vector x = PoseVector(g);
    Vector out(7);
    SE3Manifold().Plus(x.data(), xi.data(), out.data());
    EXPECT_LT(
        (SE3d::FromArray(out.data()).Matrix() - (g * se3::Exp(xi)).Matrix())
            .norm(),
        1e-12);
    EXPECT_GT(out.tail<4>().dot(x.tail<4>()), 0.0);  // the sign of x's
    SE3LeftManifold().Plus(x.data(), xi.data(), out.data());
    EXPECT_LT(
        (SE3d::FromArray(out.data()).Matrix() - (se3::Exp(xi) * g).Matrix())
            .norm(),
        1e-12);
    EXPECT_GT(out.tail<4>().dot(x.tail<4>()), 0.0);
    // SO(3)×R³: t + δt, R Exp(ω).
    MakePoseManifold(PoseManifold::kSo3xR3)
        ->Plus(x.data(), xi.data(), out.data());
    const SE3d h = SE3d::FromArray(out.data());
    EXPECT_LT((h.translation() - (g.translation() + xi.head<3>())).norm(),
              1e-14);
    EXPECT_LT((h.RotationMatrix() - g.RotationMatrix() * so3::Exp(xi.tail<3>()))
                  .norm(),
              1e-12);
  }
}

}  // namespace
}  // namespace liegraph
