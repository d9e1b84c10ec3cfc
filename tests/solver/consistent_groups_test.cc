// Held-out edges that agree with each other (internal/consistent_groups.h):
// right closures between two stretches of a trajectory form one group
// however far the solution has drifted between the stretches; wrong
// closures, lone closures, kept and trusted edges are in none.
#include "liegraph/solver/internal/consistent_groups.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "liegraph/core/pose_graph_builder.h"
#include "liegraph/manifold/se2.h"
#include "liegraph/manifold/se3.h"

namespace liegraph {
namespace {

using internal::ConsistentHeldOutGroups;
using ::testing::ElementsAre;
using ::testing::IsEmpty;

constexpr int kPoses = 40;

// A helix: pose k turned by 2πk/kPoses about z, on a circle of radius 10.
SE3d HelixPose(int k) {
  const double angle = 2 * M_PI * k / kPoses;
  return SE3d(
      Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ())),
      Eigen::Vector3d(10 * std::cos(angle), 10 * std::sin(angle), 0.2 * k));
}

// The graph: odometry 0 → 1 → …, then the closures, from the truth and
// moved by `error` at their end (Z Exp(error)): edges kPoses − 1 … are the
// closures in this order. Every edge has the information `scale` · I.
struct Closure {
  int from, to;
  Vector6d error = Vector6d::Zero();
};
// A wrong closure's error: metres and a fraction of a radian.
const Vector6d kWrong =
    (Vector6d() << 2.5, -1.5, 1.0, 0.4, 0.3, -0.5).finished();
PoseGraph Helix(const std::vector<Closure>& closures, double scale = 100) {
  PoseGraphBuilder builder("helix");
  for (int k = 0; k < kPoses; ++k)
    EXPECT_TRUE(builder.AddVertex(k, HelixPose(k)).ok());
  const Matrix6d information = scale * Matrix6d::Identity();
  for (int k = 0; k + 1 < kPoses; ++k)
    builder.AddEdge(k, k + 1, HelixPose(k).Inverse() * HelixPose(k + 1),
                    information);
  for (const Closure& c : closures)
    builder.AddEdge(
        c.from, c.to,
        HelixPose(c.from).Inverse() * HelixPose(c.to) * se3::Exp(c.error),
        information);
  PoseGraph graph;
  EXPECT_TRUE(builder.Build(&graph).ok());
  return graph;
}

// The truth with the second half of the trajectory moved rigidly (turned
// 20° about x and shifted by 3 m): a start whose drift leaves the closures
// between the halves far from fitting.
std::vector<SE3d> Drifted() {
  const SE3d drift(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitX())),
      Eigen::Vector3d(3, -1, 2));
  std::vector<SE3d> poses;
  for (int k = 0; k < kPoses; ++k)
    poses.push_back(k < kPoses / 2 ? HelixPose(k) : drift * HelixPose(k));
  return poses;
}

std::vector<char> OdometryTrusted(const PoseGraph& graph) {
  std::vector<char> trusted(graph.num_edges(), 0);
  for (int e = 0; e < kPoses - 1; ++e) trusted[e] = 1;
  return trusted;
}

// ½ Log(C)ᵀ Ω Log(C) of a right pair is 0 up to rounding; 4 c̄² with
// c̄² = 27.86 is the bound GNC uses.
constexpr double kBound = 4 * 27.86;

TEST(ConsistentHeldOutGroupsTest, RightClosuresBetweenTwoStretchesAgree) {
  // Right: 1 → 38, 2 → 37, 3 → 36 (start to end) and, reversed, 35 → 4;
  // wrong: 2 → 36; alone: 15 → 22 (right, but nothing near it).
  const PoseGraph graph =
      Helix({{1, 38}, {2, 37}, {3, 36}, {35, 4}, {2, 36, kWrong}, {15, 22}});
  const int first = kPoses - 1;  // the first closure's edge index
  const std::vector<double> held_out(graph.num_edges(), 0.0);
  const std::vector<SE3d> poses = Drifted();
  // Each right closure alone misfits at the drifted poses by more than the
  // single-edge readmission would try.
  const SE3d misfit = graph.edges()[first].measurement.Inverse() *
                      poses[1].Inverse() * poses[38];
  EXPECT_GT(100 * se3::Log(misfit).squaredNorm(), kBound);
  const auto groups = ConsistentHeldOutGroups(graph, poses, held_out,
                                              OdometryTrusted(graph), kBound);
  EXPECT_THAT(groups,
              ElementsAre(ElementsAre(first, first + 1, first + 2, first + 3)));
  // The same at the truth: agreement does not depend on the drift.
  std::vector<SE3d> truth;
  for (int k = 0; k < kPoses; ++k) truth.push_back(HelixPose(k));
  EXPECT_EQ(ConsistentHeldOutGroups(graph, truth, held_out,
                                    OdometryTrusted(graph), kBound),
            groups);
}

TEST(ConsistentHeldOutGroupsTest, OnlyHeldOutUntrustedEdgesWithinTheWindow) {
  const PoseGraph graph = Helix({{1, 38}, {2, 37}, {3, 36}, {30, 5}});
  const int first = kPoses - 1;
  const std::vector<SE3d> poses = Drifted();
  std::vector<double> weights(graph.num_edges(), 0.0);
  const std::vector<char> trusted = OdometryTrusted(graph);
  // 1 → 38 kept (weight 1): the others still agree.
  weights[first] = 1;
  EXPECT_THAT(ConsistentHeldOutGroups(graph, poses, weights, trusted, kBound),
              ElementsAre(ElementsAre(first + 1, first + 2, first + 3)));
  // A window of 0: only closures with the same ends would meet.
  weights[first] = 0;
  EXPECT_THAT(
      ConsistentHeldOutGroups(graph, poses, weights, trusted, kBound, 0),
      IsEmpty());
  // 30 → 5 is right, 2 and 6 vertices from 3 → 36 and farther from the
  // others: outside a window of 5, inside one of 10 (the default).
  EXPECT_THAT(
      ConsistentHeldOutGroups(graph, poses, weights, trusted, kBound, 5),
      ElementsAre(ElementsAre(first, first + 1, first + 2)));
  EXPECT_THAT(ConsistentHeldOutGroups(graph, poses, weights, trusted, kBound),
              ElementsAre(ElementsAre(first, first + 1, first + 2, first + 3)));
  // Trusted edges never: with everything trusted there is nothing.
  EXPECT_THAT(
      ConsistentHeldOutGroups(graph, poses, weights,
                              std::vector<char>(graph.num_edges(), 1), kBound),
      IsEmpty());
}

TEST(ConsistentHeldOutGroupsTest,
     RotationIsWeighedAsTheSe3LogObjectiveWeighsIt) {
  // 1 → 38 exact and 2 → 38 turned by δ about x at its end: the cycle is
  // Exp(−[0; δ]) in 38's frame. The information, 10⁴ I over g2o's
  // [t; vec(q)], is 2500 I over the rotation vector, so the statistic is
  // ½ · 2500 δ²: 50 for δ = 0.2 (agree), 153 for δ = 0.35 (not); over
  // vec(q) read as ω it would have been 200 already at δ = 0.2.
  for (const double delta : {0.2, 0.35}) {
    SCOPED_TRACE("delta = " + std::to_string(delta));
    const Vector6d turn = (Vector6d() << 0, 0, 0, delta, 0, 0).finished();
    const PoseGraph graph = Helix({{1, 38}, {2, 38, turn}}, 1e4);
    const auto groups = ConsistentHeldOutGroups(
        graph, Drifted(), std::vector<double>(graph.num_edges(), 0.0),
        OdometryTrusted(graph), kBound);
    if (delta < 0.3) {
      EXPECT_THAT(groups, ElementsAre(ElementsAre(kPoses - 1, kPoses)));
    } else {
      EXPECT_THAT(groups, IsEmpty());
    }
  }
}

TEST(ConsistentHeldOutGroupsTest, PlanarClosuresToo) {
  const auto pose = [](int k) {
    const double angle = 2 * M_PI * k / kPoses;
    return SE2d(angle + M_PI / 2,
                Eigen::Vector2d(10 * std::cos(angle), 10 * std::sin(angle)));
  };
  PoseGraph2DBuilder builder("circle");
  for (int k = 0; k < kPoses; ++k)
    ASSERT_TRUE(builder.AddVertex(k, pose(k)).ok());
  const Eigen::Matrix3d information = 100 * Eigen::Matrix3d::Identity();
  for (int k = 0; k + 1 < kPoses; ++k)
    builder.AddEdge(k, k + 1, pose(k).Inverse() * pose(k + 1), information);
  builder.AddEdge(0, 39, pose(0).Inverse() * pose(39), information);
  builder.AddEdge(1, 38, pose(1).Inverse() * pose(38), information);
  builder.AddEdge(
      0, 38,
      pose(0).Inverse() * pose(38) * se2::Exp(Eigen::Vector3d(2.0, -1.5, 0.6)),
      information);
  PoseGraph2D graph;
  ASSERT_TRUE(builder.Build(&graph).ok());
  std::vector<SE2d> drifted;
  for (int k = 0; k < kPoses; ++k)
    drifted.push_back(k < 20 ? pose(k)
                             : SE2d(0.3, Eigen::Vector2d(2, -1)) * pose(k));
  std::vector<char> trusted(graph.num_edges(), 0);
  for (int e = 0; e < kPoses - 1; ++e) trusted[e] = 1;
  EXPECT_THAT(ConsistentHeldOutGroups(
                  graph, drifted, std::vector<double>(graph.num_edges(), 0.0),
                  trusted, 4 * 21.1),
              ElementsAre(ElementsAre(kPoses - 1, kPoses)));
}

}  // namespace
}  // namespace liegraph
