// Tests of manifold/twist.h: body and spatial velocities of trajectories,
// the change of observer and eq. 81 of the seminar note (docs/math.md,
// "Velocities"), numerically; finite results at extreme inputs.
#include "liegraph/manifold/twist.h"

#include <gtest/gtest.h>

#include <random>

#include "liegraph/tests/support/lie_test_support.h"

namespace liegraph {
namespace {

using testing::RandomPose;
using testing::RandomTwist;

using Vec3 = Eigen::Vector3d;
using Vec6 = Vector6<double>;
using Mat4 = Eigen::Matrix4d;

// A smooth trajectory that is neither a pure body nor a pure spatial screw:
// g(t) = Exp(t a) g0 Exp(t² b).
struct Trajectory {
  Vec6 a, b;
  SE3d g0;
  SE3d operator()(double t) const {
    return se3::Exp(Vec6(t * a)) * g0 * se3::Exp(Vec6(t * t * b));
  }
  // ġ by central differences of the 4×4 matrix.
  Mat4 Derivative(double t, double h = 1e-5) const {
    return ((*this)(t + h).Matrix() - (*this)(t - h).Matrix()) / (2 * h);
  }
};

Trajectory RandomTrajectory(std::mt19937_64* rng) {
  return {RandomTwist(rng, 1.0, 1.0), RandomTwist(rng, 1.0, 1.0),
          RandomPose(rng)};
}

TEST(Twist, ScrewMotionsHaveConstantVelocities) {
  std::mt19937_64 rng(1);
  for (int k = 0; k < 20; ++k) {
    const SE3d g0 = RandomPose(&rng);
    const Vec6 xi = RandomTwist(&rng, 1.0, 1.0);
    const double t = 0.7, h = 1e-5;
    // g(t) = g0 Exp(t ξ): body velocity ξ.
    auto body = [&](double s) { return g0 * se3::Exp(Vec6(s * xi)); };
    const Mat4 body_dot =
        (body(t + h).Matrix() - body(t - h).Matrix()) / (2 * h);
    EXPECT_LT((BodyVelocity(body(t), body_dot) - xi).norm(), 1e-8);
    // g(t) = Exp(t ξ) g0: spatial velocity ξ.
    auto spatial = [&](double s) { return se3::Exp(Vec6(s * xi)) * g0; };
    const Mat4 spatial_dot =
        (spatial(t + h).Matrix() - spatial(t - h).Matrix()) / (2 * h);
    EXPECT_LT((SpatialVelocity(spatial(t), spatial_dot) - xi).norm(), 1e-8);
    // A constant twist between two samples.
    EXPECT_LT((BodyVelocityBetween(body(0.2), body(0.7), 0.5) - xi).norm(),
              1e-12);
  }
}

TEST(Twist, SpatialVelocityIsTheAdjointOfTheBodyVelocity) {
  std::mt19937_64 rng(2);
  for (int k = 0; k < 20; ++k) {
    const Trajectory traj = RandomTrajectory(&rng);
    const double t = 0.3;
    const SE3d g = traj(t);
    const Mat4 g_dot = traj.Derivative(t);
    EXPECT_LT(
        (SpatialVelocity(g, g_dot) - ChangeObserver(g, BodyVelocity(g, g_dot)))
            .norm(),
        1e-8);
  }
}

TEST(Twist, ChangeOfObserverMovesPointVelocities) {
  // Eq. 78: a point with X(t) = g_cw(t) X0 seen by an observer displaced by
  // g has Y = g X, and Ẏ = V̂ Y with V = Ad_g Vᶜ_cw.
  std::mt19937_64 rng(3);
  for (int k = 0; k < 20; ++k) {
    const Trajectory g_cw = RandomTrajectory(&rng);
    const SE3d g = RandomPose(&rng);
    const Vec3 X0 = testing::RandomVector3(&rng);
    const double t = 0.4, h = 1e-5;
    const Vec6 V_c = SpatialVelocity(g_cw(t), g_cw.Derivative(t));
    const Vec6 V = ChangeObserver(g, V_c);
    const Vec3 Y = g.TransformPoint(g_cw(t).TransformPoint(X0));
    const Vec3 Y_dot = (g.TransformPoint(g_cw(t + h).TransformPoint(X0)) -
                        g.TransformPoint(g_cw(t - h).TransformPoint(X0))) /
                       (2 * h);
    EXPECT_LT((Y_dot - (se3::Hat(V) * Y.homogeneous()).head<3>()).norm(), 1e-7);
  }
}

TEST(Twist, Equation81) {
  // Vᶜ_cw = ad_{g_cw}(−Vʷ_wc), with Vᶜ_cw = ġ_cw g_cw⁻¹, g_wc = g_cw⁻¹ and
  // Vʷ_wc = ġ_wc g_wc⁻¹.
  std::mt19937_64 rng(4);
  for (int k = 0; k < 20; ++k) {
    const Trajectory g_cw = RandomTrajectory(&rng);
    const double t = 0.6, h = 1e-5;
    auto g_wc = [&](double s) { return g_cw(s).Inverse(); };
    const Mat4 g_wc_dot =
        (g_wc(t + h).Matrix() - g_wc(t - h).Matrix()) / (2 * h);
    const Vec6 V_c_cw = SpatialVelocity(g_cw(t), g_cw.Derivative(t));
    const Vec6 V_w_wc = SpatialVelocity(g_wc(t), g_wc_dot);
    EXPECT_LT((V_c_cw - ChangeObserver(g_cw(t), Vec6(-V_w_wc))).norm(), 1e-8);
    // The same twist is minus the body velocity of g_wc.
    EXPECT_LT((V_c_cw + BodyVelocity(g_wc(t), g_wc_dot)).norm(), 1e-8);
  }
}

// Finite in, finite out, wherever the exact result is representable: poses
// and velocities up to 1e150 (their products then stay below 1e300), and
// down to 1e-300.
TEST(Twist, NoNanOrInfAtExtremeInputs) {
  const double inputs[] = {0.0, 1e-300, 1e-150, 1e-8, 1.0, 1e8, 1e150};
  for (const double scale : inputs) {
    Vec6 xi;
    xi << scale, -scale, 0.5 * scale, 2.0, -1.0, 0.5;
    const SE3d g = se3::Exp(xi);
    Mat4 g_dot = g.Matrix() * se3::Hat(Vec6(scale * Vec6::Ones()));
    EXPECT_TRUE(SpatialVelocity(g, g_dot).allFinite()) << scale;
    EXPECT_TRUE(BodyVelocity(g, g_dot).allFinite()) << scale;
    EXPECT_TRUE(ChangeObserver(g, Vec6(scale * Vec6::Ones())).allFinite())
        << scale;
    for (const double dt : {1e-100, 1.0, 1e100})
      EXPECT_TRUE(BodyVelocityBetween(SE3d(), g, dt).allFinite())
          << scale << " " << dt;
  }
  // A rotation of 1e300 rad (reduced inside Exp) moved by a small pose.
  Vec6 huge_turn;
  huge_turn << 1, 2, 3, 1e300, -1e300, 1e300;
  const SE3d g = se3::Exp(huge_turn);
  EXPECT_TRUE(ChangeObserver(g, huge_turn).allFinite());
}

}  // namespace
}  // namespace liegraph
