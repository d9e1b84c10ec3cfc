// Tests of solver/metrics.h: chordal weights, g2o χ² and the SE-Sync
// objective against independent computations, and the trajectory errors
// (alignment, known values, alignment-free RPE).
#include "liegraph/solver/metrics.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <vector>

#include "liegraph/core/pose_graph.h"
#include "liegraph/manifold/se3.h"
#include "liegraph/tests/support/graph_test_support.h"
#include "liegraph/tests/support/independent_metrics.h"
#include "liegraph/tests/support/lie_test_support.h"

namespace liegraph {
namespace {

constexpr double kPi = 3.14159265358979323846;

using ::liegraph::testing::RandomPose;

// A symmetric positive-definite 6×6 matrix with every entry non-zero.
Matrix6d RandomInformation(std::mt19937* rng) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Matrix6d B;
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) B(r, c) = uniform(*rng);
  return B * B.transpose() + 0.5 * Matrix6d::Identity();
}

// Rotation about a unit axis by an angle, built without the library.
Eigen::Matrix3d AxisAngle(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

// A graph on random poses: a chain plus chords, exact measurements, full
// information matrices. Ids are not contiguous.
struct TestGraph {
  PoseGraph graph;
  std::vector<SE3d> poses;
};

TestGraph MakeGraph(int n, std::mt19937* rng) {
  TestGraph test;
  testing::GraphDraft draft;
  for (int k = 0; k < n; ++k) {
    Vertex vertex;
    vertex.id = 10 + 3 * k;
    vertex.pose = RandomPose(rng, 1.0, 2.0);
    draft.vertices.push_back(vertex);
    test.poses.push_back(vertex.pose);
  }
  auto add = [&](int i, int j) {
    draft.edges.push_back(testing::MakeEdge(
        draft.vertices[i].id, draft.vertices[j].id,
        test.poses[i].Inverse() * test.poses[j], RandomInformation(rng)));
  };
  for (int k = 1; k < n; ++k) add(k - 1, k);
  for (int k = 3; k < n; k += 2) add(k, k - 3);
  test.graph = draft.Build();
  return test;
}

using testing::IndependentEdgeChi2;

TEST(ChordalWeightsOfTest, DiagonalInformationHasTheClosedForm) {
  Matrix6d information = Matrix6d::Zero();
  information.diagonal() << 100, 50, 25, 400, 200, 800;
  const ChordalWeights w = ChordalWeightsOf(information);
  EXPECT_NEAR(w.tau, 3.0 / (1.0 / 100 + 1.0 / 50 + 1.0 / 25), 1e-12);
  EXPECT_NEAR(w.kappa, 3.0 / (2.0 * (1.0 / 400 + 1.0 / 200 + 1.0 / 800)),
              1e-12);
  // Isotropic blocks: τ is the translation precision, κ half the rotation's.
  information.diagonal() << 7, 7, 7, 40, 40, 40;
  EXPECT_NEAR(ChordalWeightsOf(information).tau, 7, 1e-12);
  EXPECT_NEAR(ChordalWeightsOf(information).kappa, 20, 1e-12);
}

TEST(ChordalWeightsOfTest, FullInformationUsesTheTraceOfTheBlockInverses) {
  // Blocks V diag(λ) Vᵀ with known eigenvalues: tr(Ω⁻¹) = Σ 1/λ; the
  // off-diagonal 3×3 blocks must not matter.
  const Eigen::Matrix3d V = AxisAngle(Eigen::Vector3d(1, 2, 3), 0.7);
  const Eigen::Matrix3d W = AxisAngle(Eigen::Vector3d(-2, 1, 0.5), 2.1);
  Matrix6d information;
  information.topLeftCorner<3, 3>() =
      V * Eigen::Vector3d(2, 5, 10).asDiagonal() * V.transpose();
  information.bottomRightCorner<3, 3>() =
      W * Eigen::Vector3d(100, 300, 600).asDiagonal() * W.transpose();
  information.topRightCorner<3, 3>() << 0.3, -0.2, 0.1, 0.05, 0.4, -0.3, 0.2,
      0.1, 0.25;
  information.bottomLeftCorner<3, 3>() =
      information.topRightCorner<3, 3>().transpose();
  const ChordalWeights w = ChordalWeightsOf(information);
  EXPECT_NEAR(w.tau, 3.0 / (1.0 / 2 + 1.0 / 5 + 1.0 / 10), 1e-10);
  EXPECT_NEAR(w.kappa, 3.0 / (2.0 * (1.0 / 100 + 1.0 / 300 + 1.0 / 600)), 1e-9);
}

TEST(ChordalWeightsOfTest, NonPositiveDefiniteBlocksGiveZeroWeight) {
  Matrix6d information = Matrix6d::Identity();
  information(1, 1) = -1;
  EXPECT_EQ(ChordalWeightsOf(information).tau, 0);
  EXPECT_EQ(ChordalWeightsOf(information).kappa, 0.5);  // 3 / (2·3)
  information = Matrix6d::Identity();
  information(5, 5) = std::nan("");
  EXPECT_EQ(ChordalWeightsOf(information).kappa, 0);
  EXPECT_EQ(ChordalWeightsOf(Matrix6d::Zero()).tau, 0);
}

TEST(G2oChi2Test, MatchesAnIndependentComputation) {
  std::mt19937 rng(3);
  TestGraph test = MakeGraph(12, &rng);
  std::vector<SE3d> perturbed = test.poses;
  for (SE3d& pose : perturbed) pose = pose * RandomPose(&rng, 0.3, 0.5);
  double expected = 0;
  for (const Edge& edge : test.graph.edges()) {
    expected += IndependentEdgeChi2(perturbed[test.graph.IndexOf(edge.from)],
                                    perturbed[test.graph.IndexOf(edge.to)],
                                    edge.measurement, edge.information);
  }
  EXPECT_GT(expected, 1.0);
  EXPECT_NEAR(G2oChi2(test.graph, perturbed), expected, 1e-10 * expected);
}

TEST(G2oChi2Test, ZeroAtExactMeasurements) {
  std::mt19937 rng(4);
  const TestGraph test = MakeGraph(15, &rng);
  EXPECT_NEAR(G2oChi2(test.graph, test.poses), 0, 1e-20);
}

TEST(G2oChi2Test, ErrorQuaternionTakenWithNonNegativeW) {
  // g_i = I, g_j a 170° turn about z, Z a −170° turn: Z⁻¹ g_j turns by 340°,
  // whose quaternion from the product of the two (w ≥ 0) quaternions has
  // w = cos 170° < 0; g2o's error is the −20° turn.
  const Eigen::Vector3d z_axis(0, 0, 1);
  const SE3d gi;
  const SE3d gj(Eigen::Quaterniond(Eigen::AngleAxisd(170 * kPi / 180, z_axis)),
                Eigen::Vector3d(1, 2, 3));
  const SE3d z(Eigen::Quaterniond(Eigen::AngleAxisd(-170 * kPi / 180, z_axis)),
               Eigen::Vector3d(0.5, 2.5, 2));
  const Eigen::Quaterniond product = z.rotation().conjugate() * gj.rotation();
  ASSERT_LT(product.w(), 0);  // the case under test

  Matrix6d information = Matrix6d::Identity();
  information(2, 5) = information(5, 2) = 0.5;  // couples t_z and q_z
  const PoseGraph graph =
      testing::BuildGraph({Vertex{1, gi}, Vertex{2, gj}},
                          {testing::MakeEdge(1, 2, z, information)});
  const double chi2 = G2oChi2(graph, {gi, gj});

  const double expected = IndependentEdgeChi2(gi, gj, z, information);
  EXPECT_NEAR(chi2, expected, 1e-12);
  // Against the unflipped quaternion the value would differ.
  const SE3d E = z.Inverse() * gj;
  Vector6<double> wrong;
  wrong.head<3>() = E.translation();
  wrong.tail<3>() = product.vec();
  EXPECT_GT(std::abs(wrong.dot(information * wrong) - expected), 0.1);
  // The −20° turn: |vec q| = sin 10°.
  EXPECT_NEAR(E.rotation().vec().norm(), std::sin(10 * kPi / 180), 1e-12);
}

TEST(ChordalObjectiveTest, MatchesADirectFrobeniusComputation) {
  std::mt19937 rng(5);
  TestGraph test = MakeGraph(10, &rng);
  // Information with known weights: τ from eigenvalues (1, 2, 4), κ from
  // (10, 20, 40), rotated blocks, plus cross terms that must not matter.
  const double tau = 3.0 / (1.0 + 0.5 + 0.25);
  const double kappa = 3.0 / (2.0 * (0.1 + 0.05 + 0.025));
  std::vector<Edge> edges = test.graph.edges();
  for (Edge& edge : edges) {
    const Eigen::Matrix3d V = RandomPose(&rng, 2.0, 0).RotationMatrix();
    Matrix6d information = Matrix6d::Zero();
    information.topLeftCorner<3, 3>() =
        V * Eigen::Vector3d(1, 2, 4).asDiagonal() * V.transpose();
    information.bottomRightCorner<3, 3>() =
        V.transpose() * Eigen::Vector3d(10, 20, 40).asDiagonal() * V;
    information(0, 4) = information(4, 0) = 0.1;
    edge.information = information;
  }
  test.graph = testing::BuildGraph(test.graph.vertices(), edges);
  std::vector<SE3d> perturbed = test.poses;
  for (SE3d& pose : perturbed) pose = RandomPose(&rng, 0.2, 0.3) * pose;
  double expected = 0;
  for (const Edge& edge : test.graph.edges()) {
    const Eigen::Matrix4d gi =
        perturbed[test.graph.IndexOf(edge.from)].Matrix();
    const Eigen::Matrix4d gj = perturbed[test.graph.IndexOf(edge.to)].Matrix();
    const Eigen::Matrix4d zij = edge.measurement.Matrix();
    const Eigen::Matrix3d Ri = gi.topLeftCorner<3, 3>();
    const Eigen::Matrix3d D =
        gj.topLeftCorner<3, 3>() - Ri * zij.topLeftCorner<3, 3>();
    double frobenius2 = 0;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) frobenius2 += D(r, c) * D(r, c);
    const Eigen::Vector3d d = gj.topRightCorner<3, 1>() -
                              gi.topRightCorner<3, 1>() -
                              Ri * zij.topRightCorner<3, 1>();
    expected += kappa * frobenius2 + tau * d.squaredNorm();
  }
  EXPECT_GT(expected, 1.0);
  EXPECT_NEAR(ChordalObjective(test.graph, perturbed), expected,
              1e-10 * expected);
}

TEST(ChordalObjectiveTest, ZeroAtExactMeasurements) {
  std::mt19937 rng(6);
  const TestGraph test = MakeGraph(15, &rng);
  EXPECT_NEAR(ChordalObjective(test.graph, test.poses), 0, 1e-20);
}

TEST(MetricsTest, InvariantToAGlobalRigidMotion) {
  std::mt19937 rng(7);
  const TestGraph test = MakeGraph(14, &rng);
  std::vector<SE3d> perturbed = test.poses;
  for (SE3d& pose : perturbed) pose = pose * RandomPose(&rng, 0.2, 0.3);
  const SE3d h = RandomPose(&rng, 2.0, 5.0);
  std::vector<SE3d> moved = perturbed;
  for (SE3d& pose : moved) pose = h * pose;
  const double chi2 = G2oChi2(test.graph, perturbed);
  const double objective = ChordalObjective(test.graph, perturbed);
  EXPECT_NEAR(G2oChi2(test.graph, moved), chi2, 1e-9 * chi2);
  EXPECT_NEAR(ChordalObjective(test.graph, moved), objective, 1e-9 * objective);
}

TEST(MetricsTest, EdgesToVerticesWithoutAPoseAreSkipped) {
  // Poses for the first vertices only: the edges among them count, edges to
  // the others do not (an edge to an unknown vertex cannot get into a graph:
  // the builder refuses it).
  std::mt19937 rng(8);
  TestGraph test = MakeGraph(8, &rng);
  std::vector<SE3d> perturbed = test.poses;
  for (SE3d& pose : perturbed) pose = pose * RandomPose(&rng, 0.2, 0.3);
  perturbed.resize(5);
  double chi2 = 0;
  int counted = 0;
  for (int e = 0; e < test.graph.num_edges(); ++e) {
    const EdgeEnds& ends = test.graph.ends(e);
    if (ends.from >= 5 || ends.to >= 5) continue;
    const Edge& edge = test.graph.edges()[e];
    chi2 += IndependentEdgeChi2(perturbed[ends.from], perturbed[ends.to],
                                edge.measurement, edge.information);
    ++counted;
  }
  ASSERT_GT(counted, 0);
  ASSERT_LT(counted, test.graph.num_edges());
  EXPECT_NEAR(G2oChi2(test.graph, perturbed), chi2, 1e-10 * chi2);
  EXPECT_GT(ChordalObjective(test.graph, perturbed), 0);
}

// ---------------------------------------------------------------------------

PoseGraph GraphOf(const std::vector<int64_t>& ids,
                  const std::vector<SE3d>& poses) {
  std::vector<Vertex> vertices;
  for (size_t k = 0; k < ids.size(); ++k)
    vertices.push_back(Vertex{ids[k], poses[k]});
  return testing::BuildGraph(vertices, {});
}

std::vector<int64_t> Iota(int n) {
  std::vector<int64_t> ids(n);
  for (int k = 0; k < n; ++k) ids[k] = k;
  return ids;
}

TEST(CompareToGroundTruthTest, RigidlyMovedTruthHasNoError) {
  std::mt19937 rng(9);
  std::vector<SE3d> truth_poses;
  for (int k = 0; k < 30; ++k)
    truth_poses.push_back(RandomPose(&rng, 1.0, 3.0));
  const SE3d h = RandomPose(&rng, 2.5, 10.0);
  std::vector<SE3d> moved;
  for (const SE3d& pose : truth_poses) moved.push_back(h * pose);
  TrajectoryErrors errors;
  ASSERT_TRUE(CompareToGroundTruth(GraphOf(Iota(30), moved),
                                   GraphOf(Iota(30), truth_poses), &errors)
                  .ok());
  EXPECT_EQ(errors.matched, 30);
  EXPECT_NEAR(errors.ate_rmse_m, 0, 1e-9);
  EXPECT_NEAR(errors.rotation_rmse_deg, 0, 1e-7);
  EXPECT_NEAR(errors.rpe_rmse_m, 0, 1e-9);
}

TEST(CompareToGroundTruthTest, KnownValuesOfAScaledTrajectory) {
  // Estimate positions: the truth's scaled by 1 + ε about its centroid and
  // shifted; rotations R_gt Exp(θ_k a_k) with known θ_k. The cross-covariance
  // is then (1 + ε)·(symmetric positive definite), so the alignment is the
  // pure shift (no scale is fitted): ATE = ε·RMS‖p − p̄‖, rotation RMSE =
  // RMS θ_k.
  std::mt19937 rng(12);
  const int n = 40;
  const double epsilon = 0.05;
  std::vector<SE3d> truth_poses;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) {
    truth_poses.push_back(RandomPose(&rng, 1.5, 4.0));
    centroid += truth_poses.back().translation() / n;
  }
  const Eigen::Vector3d shift(3, -1, 2);
  std::vector<SE3d> estimate_poses;
  double spread = 0;
  double angle_sum = 0;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d offset = truth_poses[k].translation() - centroid;
    spread += offset.squaredNorm();
    const double angle = 0.002 * k;
    angle_sum += angle * angle;
    const Eigen::Vector3d axis = RandomPose(&rng, 1, 1).translation();
    estimate_poses.emplace_back(
        Eigen::Matrix3d(truth_poses[k].RotationMatrix() *
                        AxisAngle(axis, angle)),
        Eigen::Vector3d(centroid + shift + (1 + epsilon) * offset));
  }
  TrajectoryErrors errors;
  ASSERT_TRUE(CompareToGroundTruth(GraphOf(Iota(n), estimate_poses),
                                   GraphOf(Iota(n), truth_poses), &errors)
                  .ok());
  EXPECT_EQ(errors.matched, n);
  EXPECT_NEAR(errors.ate_rmse_m, epsilon * std::sqrt(spread / n), 1e-9);
  EXPECT_NEAR(errors.rotation_rmse_deg, std::sqrt(angle_sum / n) * 180 / kPi,
              1e-7);
}

TEST(CompareToGroundTruthTest, KnownRelativeErrorOfAStretchedLine) {
  // Truth: steps s along x; estimate: steps s(1 + ε), each pose turned about
  // its own x axis (which moves no position). Δ_est = (·, (s(1 + ε), 0, 0))
  // and Δ_gt = (I, (s, 0, 0)), so t(Δ_gt⁻¹ Δ_est) = (sε, 0, 0) every step.
  const int n = 21;
  const double s = 0.5;
  const double epsilon = 0.1;
  std::vector<SE3d> truth_poses;
  std::vector<SE3d> estimate_poses;
  double spread = 0;
  for (int k = 0; k < n; ++k) {
    truth_poses.emplace_back(Eigen::Quaterniond::Identity(),
                             Eigen::Vector3d(s * k, 0, 0));
    estimate_poses.emplace_back(
        Eigen::Quaterniond(
            Eigen::AngleAxisd(0.01 * (k % 5), Eigen::Vector3d::UnitX())),
        Eigen::Vector3d(s * (1 + epsilon) * k - 7.0, 0, 0));
    const double x = s * (k - (n - 1) / 2.0);
    spread += x * x;
  }
  TrajectoryErrors errors;
  ASSERT_TRUE(CompareToGroundTruth(GraphOf(Iota(n), estimate_poses),
                                   GraphOf(Iota(n), truth_poses), &errors)
                  .ok());
  EXPECT_NEAR(errors.rpe_rmse_m, s * epsilon, 1e-12);
  // Collinear positions: the alignment's turn about x is not determined, but
  // the positions' error is.
  EXPECT_NEAR(errors.ate_rmse_m, epsilon * std::sqrt(spread / n), 1e-9);
  EXPECT_TRUE(std::isfinite(errors.rotation_rmse_deg));
}

TEST(CompareToGroundTruthTest, RelativeErrorIsAlignmentFree) {
  std::mt19937 rng(10);
  std::vector<SE3d> truth_poses;
  std::vector<SE3d> estimate_poses;
  for (int k = 0; k < 25; ++k) {
    truth_poses.push_back(RandomPose(&rng, 1.0, 3.0));
    estimate_poses.push_back(truth_poses.back() * RandomPose(&rng, 0.05, 0.1));
  }
  const PoseGraph truth = GraphOf(Iota(25), truth_poses);
  TrajectoryErrors errors;
  ASSERT_TRUE(
      CompareToGroundTruth(GraphOf(Iota(25), estimate_poses), truth, &errors)
          .ok());
  // Each estimate moved by its own rigid motion about the origin: RPE of
  // consecutive poses changes only with the motions, so a common motion
  // keeps it, while ATE and rotation RMSE are undone by the alignment.
  const SE3d h = RandomPose(&rng, 2.0, 20.0);
  std::vector<SE3d> moved;
  for (const SE3d& pose : estimate_poses) moved.push_back(h * pose);
  TrajectoryErrors moved_errors;
  ASSERT_TRUE(
      CompareToGroundTruth(GraphOf(Iota(25), moved), truth, &moved_errors)
          .ok());
  EXPECT_NEAR(moved_errors.rpe_rmse_m, errors.rpe_rmse_m, 1e-9);
  EXPECT_NEAR(moved_errors.ate_rmse_m, errors.ate_rmse_m, 1e-9);
  EXPECT_NEAR(moved_errors.rotation_rmse_deg, errors.rotation_rmse_deg, 1e-7);
  // RPE computed independently with 4×4 matrices.
  double sum = 0;
  for (int k = 0; k + 1 < 25; ++k) {
    const Eigen::Matrix4d gt =
        truth_poses[k].Matrix().inverse() * truth_poses[k + 1].Matrix();
    const Eigen::Matrix4d est =
        estimate_poses[k].Matrix().inverse() * estimate_poses[k + 1].Matrix();
    sum += (gt.inverse() * est).topRightCorner<3, 1>().squaredNorm();
  }
  EXPECT_NEAR(errors.rpe_rmse_m, std::sqrt(sum / 24), 1e-12);
  EXPECT_GT(errors.rpe_rmse_m, 0.01);
}

TEST(CompareToGroundTruthTest, MatchesByIdAndNeedsThreeMatches) {
  std::mt19937 rng(11);
  std::vector<SE3d> poses;
  for (int k = 0; k < 6; ++k) poses.push_back(RandomPose(&rng, 1.0, 3.0));
  const PoseGraph truth = GraphOf({5, 9, 2, 40, 7, 11}, poses);
  // The estimate lists the same poses in another order, with an extra id.
  const PoseGraph estimate = GraphOf(
      {11, 2, 9, 5, 7, 40, 1234},
      {poses[5], poses[2], poses[1], poses[0], poses[4], poses[3], SE3d()});
  TrajectoryErrors errors;
  ASSERT_TRUE(CompareToGroundTruth(estimate, truth, &errors).ok());
  EXPECT_EQ(errors.matched, 6);
  EXPECT_NEAR(errors.ate_rmse_m, 0, 1e-9);
  EXPECT_NEAR(errors.rpe_rmse_m, 0, 1e-9);

  const PoseGraph two = GraphOf({5, 9, 77}, {poses[0], poses[1], SE3d()});
  const Status status = CompareToGroundTruth(two, truth, &errors);
  EXPECT_FALSE(status.ok());
  EXPECT_EQ(status.message(),
            "only 2 vertices match the ground truth by id (need 3)");
}

TEST(CompareToGroundTruthTest, NonFinitePoseIsAnError) {
  // Only WithPoses can put a non-finite pose into a graph (the builder
  // refuses one), as a failed solve might.
  std::vector<SE3d> poses(4);
  poses[2] =
      SE3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(std::nan(""), 0, 0));
  const PoseGraph truth = GraphOf(Iota(4), std::vector<SE3d>(4));
  TrajectoryErrors errors;
  const Status status =
      CompareToGroundTruth(truth.WithPoses(poses), truth, &errors);
  EXPECT_EQ(status.message(), "vertex 2 has a non-finite pose");
}

}  // namespace
}  // namespace liegraph
