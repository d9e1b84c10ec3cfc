// Tests of solver/initialize.h: gauge choice, odometry and chordal
// initialisation on graphs built here (exact and noisy measurements), both
// linear solvers of the chordal initialisation, error cases, and — when the
// g2o reader and the shared datasets are present — the chordal objective
// reached on the public benchmarks.
#include "liegraph/solver/initialize.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "liegraph/core/pose_graph.h"
#include "liegraph/datasets/g2o.h"
#include "liegraph/manifold/se3.h"
#include "liegraph/solver/metrics.h"
#include "liegraph/tests/support/graph_test_support.h"
#include "liegraph/tests/support/lie_test_support.h"

namespace liegraph {
namespace {

using LinearSolver = ChordalOptions::LinearSolver;

using ::liegraph::testing::RandomPose;

// Symmetric positive definite, every entry non-zero, blocks of different
// scales so that κ and τ vary from edge to edge.
Matrix6d RandomInformation(std::mt19937* rng) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::uniform_real_distribution<double> scale(1.0, 30.0);
  Matrix6d B;
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) B(r, c) = uniform(*rng);
  Matrix6d information = B * B.transpose() + 0.5 * Matrix6d::Identity();
  Vector6<double> d;
  d << scale(*rng), scale(*rng), scale(*rng), 4 * scale(*rng), 4 * scale(*rng),
      4 * scale(*rng);
  return d.asDiagonal() * information * d.asDiagonal();
}

double RotationDistance(const SE3d& a, const SE3d& b) {
  return so3::LogQuaternion(
             Eigen::Quaterniond(a.rotation().conjugate() * b.rotation()))
      .norm();
}

// A graph with its true poses. The vertices hold `initial` (not the truth);
// ids are non-contiguous and not in increasing order. `draft` is edited,
// `graph` is what it built.
struct TestGraph {
  testing::GraphDraft draft;
  PoseGraph graph;
  std::vector<SE3d> truth;
  void Build() { graph = draft.Build(); }
};

void AddEdge(TestGraph* test, int i, int j, std::mt19937* rng,
             double rotation_noise, double translation_noise) {
  Edge edge;
  edge.from = test->draft.vertices[i].id;
  edge.to = test->draft.vertices[j].id;
  edge.measurement = test->truth[i].Inverse() * test->truth[j];
  if (rotation_noise > 0 || translation_noise > 0) {
    edge.measurement =
        edge.measurement * RandomPose(rng, rotation_noise, translation_noise);
  }
  edge.information = RandomInformation(rng);
  test->draft.edges.push_back(edge);
}

// n random poses, a chain (edges in both directions) plus chords.
TestGraph MakeGraph(int n, std::mt19937* rng, double rotation_noise = 0,
                    double translation_noise = 0) {
  TestGraph test;
  for (int k = 0; k < n; ++k) {
    Vertex vertex;
    vertex.id = 1000 - 7 * k;  // lowest id is the last vertex
    test.truth.push_back(RandomPose(rng, 1.5, 3.0));
    vertex.pose = RandomPose(rng, 2.0, 10.0);  // garbage start
    test.draft.vertices.push_back(vertex);
  }
  for (int k = 1; k < n; ++k) {
    if (k % 3 == 0) {
      AddEdge(&test, k, k - 1, rng, rotation_noise, translation_noise);
    } else {
      AddEdge(&test, k - 1, k, rng, rotation_noise, translation_noise);
    }
  }
  for (int k = 4; k < n; k += 3)
    AddEdge(&test, k - 4, k, rng, rotation_noise, translation_noise);
  test.Build();
  return test;
}

// A side³ 3D lattice (the structure of the public grid benchmarks), poses
// near the lattice points, noisy measurements.
TestGraph MakeLattice(int side, std::mt19937* rng, double rotation_noise,
                      double translation_noise) {
  TestGraph test;
  auto index = [side](int x, int y, int z) {
    return (z * side + y) * side + x;
  };
  for (int z = 0; z < side; ++z) {
    for (int y = 0; y < side; ++y) {
      for (int x = 0; x < side; ++x) {
        Vertex vertex;
        vertex.id = index(x, y, z);
        test.truth.push_back(
            SE3d(RandomPose(rng, 3.0, 0).rotation(), Eigen::Vector3d(x, y, z)));
        vertex.pose = test.truth.back();
        test.draft.vertices.push_back(vertex);
      }
    }
  }
  for (int z = 0; z < side; ++z) {
    for (int y = 0; y < side; ++y) {
      for (int x = 0; x < side; ++x) {
        const int k = index(x, y, z);
        if (x + 1 < side)
          AddEdge(&test, k, index(x + 1, y, z), rng, rotation_noise,
                  translation_noise);
        if (y + 1 < side)
          AddEdge(&test, index(x, y + 1, z), k, rng, rotation_noise,
                  translation_noise);
        if (z + 1 < side)
          AddEdge(&test, k, index(x, y, z + 1), rng, rotation_noise,
                  translation_noise);
      }
    }
  }
  test.Build();
  return test;
}

// Puts the anchors at their true poses.
void PlaceAnchors(const std::vector<int>& anchors, TestGraph* test) {
  for (int a : anchors) test->draft.vertices[a].pose = test->truth[a];
  test->Build();
}

void ExpectPosesNear(const std::vector<SE3d>& actual,
                     const std::vector<SE3d>& expected, double rotation_tol,
                     double translation_tol) {
  ASSERT_EQ(actual.size(), expected.size());
  for (size_t k = 0; k < actual.size(); ++k) {
    EXPECT_LE(RotationDistance(actual[k], expected[k]), rotation_tol)
        << "vertex " << k;
    EXPECT_LE((actual[k].translation() - expected[k].translation()).norm(),
              translation_tol)
        << "vertex " << k;
  }
}

void ExpectExactlyAt(const SE3d& actual, const SE3d& expected) {
  EXPECT_EQ(actual.rotation().coeffs(), expected.rotation().coeffs());
  EXPECT_EQ(actual.translation(), expected.translation());
}

// ---------------------------------------------------------------------------
// GaugeVertices

testing::GraphDraft GraphWithIds(const std::vector<int64_t>& ids) {
  testing::GraphDraft graph;
  for (int64_t id : ids) graph.vertices.push_back(Vertex{id, SE3d()});
  return graph;
}

void Connect(testing::GraphDraft* graph, int64_t from, int64_t to) {
  graph->edges.push_back(testing::MakeEdge(from, to));
}

TEST(GaugeVerticesTest, LowestIdWhenNothingIsFixed) {
  testing::GraphDraft graph = GraphWithIds({17, 5, 42, 9});
  Connect(&graph, 17, 5);
  Connect(&graph, 5, 42);
  Connect(&graph, 42, 9);
  EXPECT_EQ(GaugeVertices(graph.Build(), false), std::vector<int>({1}));
  EXPECT_EQ(GaugeVertices(graph.Build(), true), std::vector<int>({1}));
  testing::GraphDraft negative = GraphWithIds({3, -8, 0});
  Connect(&negative, 3, -8);
  Connect(&negative, 0, -8);
  EXPECT_EQ(GaugeVertices(negative.Build(), false), std::vector<int>({1}));
}

TEST(GaugeVerticesTest, FixedIdsWhenThereAreAny) {
  testing::GraphDraft graph = GraphWithIds({17, 5, 42, 9, 30});
  Connect(&graph, 17, 5);
  Connect(&graph, 5, 42);
  Connect(&graph, 42, 9);
  Connect(&graph, 9, 30);
  graph.fixed = {42, 30};
  EXPECT_EQ(GaugeVertices(graph.Build(), false), std::vector<int>({2, 4}));
  EXPECT_EQ(GaugeVertices(graph.Build(), true), std::vector<int>({2, 4}));
  // (A fixed id that is not a vertex cannot get into a graph: the builder
  // refuses it, PoseGraphBuilderTest.RefusesWhatBreaksTheModel….)
}

TEST(GaugeVerticesTest, OneVertexPerComponentWhenAsked) {
  // Components {17, 5}, {42, 9, 30}, {8}, {100, 64}; FIX 30.
  testing::GraphDraft graph = GraphWithIds({17, 5, 42, 9, 30, 8, 100, 64});
  Connect(&graph, 17, 5);
  Connect(&graph, 42, 9);
  Connect(&graph, 30, 9);
  Connect(&graph, 64, 100);
  graph.fixed = {30};
  EXPECT_EQ(GaugeVertices(graph.Build(), false), std::vector<int>({4}));
  // 5 (lowest of its component), 30 (fixed), 8 (alone), 64.
  EXPECT_EQ(GaugeVertices(graph.Build(), true), std::vector<int>({1, 4, 5, 7}));
  graph.fixed.clear();
  // The global lowest id (5) anchors its component; 9, 8 and 64 the others.
  EXPECT_EQ(GaugeVertices(graph.Build(), false), std::vector<int>({1}));
  EXPECT_EQ(GaugeVertices(graph.Build(), true), std::vector<int>({1, 3, 5, 7}));
}

TEST(GaugeVerticesTest, EmptyGraph) {
  EXPECT_TRUE(GaugeVertices(PoseGraph(), true).empty());
}

// ---------------------------------------------------------------------------
// Exact measurements: both initialisations recover the truth.

TEST(InitializeTest, ExactMeasurementsReproduceTheTruth) {
  std::mt19937 rng(1);
  TestGraph test = MakeGraph(40, &rng);
  const std::vector<int> anchors = GaugeVertices(test.graph, false);
  ASSERT_EQ(anchors, std::vector<int>({39}));
  PlaceAnchors(anchors, &test);

  std::vector<SE3d> chordal;
  ChordalReport report;
  ASSERT_TRUE(InitializeChordal(test.graph, anchors, ChordalOptions(), &chordal,
                                &report)
                  .ok());
  EXPECT_FALSE(report.rotation_used_cg);  // small graph: sparse Cholesky
  EXPECT_FALSE(report.translation_used_cg);
  ExpectPosesNear(chordal, test.truth, 1e-9, 1e-9);

  std::vector<SE3d> odometry;
  ASSERT_TRUE(InitializeOdometry(test.graph, anchors, &odometry).ok());
  ExpectPosesNear(odometry, test.truth, 1e-9, 1e-9);

  // The three-argument overload is the automatic solver.
  std::vector<SE3d> chordal3;
  ASSERT_TRUE(InitializeChordal(test.graph, anchors, &chordal3).ok());
  ExpectPosesNear(chordal3, chordal, 0, 0);
}

// The joint [R | t] system (ChordalOptions::joint): with exact measurements
// the truth has no residual, so its normal equations (a general C W Cᵀ
// block form, unlike the two stages' orthogonal couplings) must return it,
// by Cholesky and by conjugate gradients, and GNC rejects nothing.
TEST(InitializeTest, ExactMeasurementsThroughTheJointSystem) {
  for (const LinearSolver solver :
       {LinearSolver::kSparseCholesky, LinearSolver::kConjugateGradient}) {
    std::mt19937 rng(3);
    TestGraph test = MakeGraph(40, &rng);
    const std::vector<int> anchors = GaugeVertices(test.graph, false);
    PlaceAnchors(anchors, &test);
    ChordalOptions options;
    options.linear_solver = solver;
    options.robust = Robust::kGncTls;
    options.joint = true;
    options.joint_threshold = ChordalJointThreshold(0.9999);
    std::vector<SE3d> poses;
    ChordalReport report;
    ASSERT_TRUE(
        InitializeChordal(test.graph, anchors, options, &poses, &report).ok());
    ExpectPosesNear(poses, test.truth, 1e-7, 1e-7);
    EXPECT_EQ(std::count(report.outliers.begin(), report.outliers.end(), 1), 0);
    EXPECT_GE(report.joint_gnc_iterations, 1);
    EXPECT_EQ(report.rotation_gnc_iterations, 0);
  }
}

TEST(InitializeTest, ExactMeasurementsWithConjugateGradients) {
  std::mt19937 rng(2);
  TestGraph test = MakeLattice(6, &rng, 0, 0);
  const std::vector<int> anchors = {0};
  ChordalOptions options;
  options.linear_solver = LinearSolver::kConjugateGradient;
  options.cg_relative_tolerance = 1e-14;
  std::vector<SE3d> poses;
  ChordalReport report;
  ASSERT_TRUE(
      InitializeChordal(test.graph, anchors, options, &poses, &report).ok());
  EXPECT_TRUE(report.rotation_used_cg);
  EXPECT_TRUE(report.translation_used_cg);
  ExpectPosesNear(poses, test.truth, 1e-9, 1e-9);
}

TEST(InitializeTest, AnchorsKeepTheirPoseExactly) {
  std::mt19937 rng(3);
  TestGraph test = MakeGraph(30, &rng, 0.02, 0.05);
  // Anchors away from the truth: they are still not moved.
  const std::vector<int> anchors = {3, 17, 3};
  std::vector<SE3d> chordal;
  ASSERT_TRUE(InitializeChordal(test.graph, anchors, &chordal).ok());
  std::vector<SE3d> odometry;
  ASSERT_TRUE(InitializeOdometry(test.graph, anchors, &odometry).ok());
  for (int a : {3, 17}) {
    ExpectExactlyAt(chordal[a], test.graph.vertices()[a].pose);
    ExpectExactlyAt(odometry[a], test.graph.vertices()[a].pose);
  }
}

TEST(InitializeTest, SeveralFixedAnchorsAreHonoured) {
  std::mt19937 rng(4);
  TestGraph test = MakeGraph(35, &rng);
  test.draft.fixed = {test.draft.vertices[5].id, test.draft.vertices[20].id,
                      test.draft.vertices[34].id};
  test.Build();
  const std::vector<int> anchors = GaugeVertices(test.graph, false);
  ASSERT_EQ(anchors, std::vector<int>({5, 20, 34}));
  PlaceAnchors(anchors, &test);
  for (LinearSolver solver :
       {LinearSolver::kSparseCholesky, LinearSolver::kConjugateGradient}) {
    ChordalOptions options;
    options.linear_solver = solver;
    options.cg_relative_tolerance = 1e-14;
    std::vector<SE3d> poses;
    ASSERT_TRUE(InitializeChordal(test.graph, anchors, options, &poses).ok());
    ExpectPosesNear(poses, test.truth, 1e-9, 1e-9);
    for (int a : anchors) ExpectExactlyAt(poses[a], test.truth[a]);
  }
  // Inconsistent anchors (one moved off the truth) are still kept.
  test.draft.vertices[20].pose = test.truth[20] * RandomPose(&rng, 0.3, 1.0);
  test.Build();
  std::vector<SE3d> poses;
  ASSERT_TRUE(InitializeChordal(test.graph, anchors, &poses).ok());
  for (int a : anchors)
    ExpectExactlyAt(poses[a], test.graph.vertices()[a].pose);
}

TEST(InitializeTest, OdometryComposesAlongABreadthFirstTree) {
  // With inconsistent measurements, a vertex one edge away from the anchor
  // is placed through that edge (whichever its direction), not through a
  // longer path.
  std::mt19937 rng(5);
  TestGraph test = MakeGraph(20, &rng, 0.1, 0.2);
  const int anchor = 10;
  std::vector<SE3d> poses;
  ASSERT_TRUE(InitializeOdometry(test.graph, {anchor}, &poses).ok());
  const SE3d& g = test.graph.vertices()[anchor].pose;
  int checked = 0;
  for (const Edge& edge : test.graph.edges()) {
    const int i = test.graph.IndexOf(edge.from);
    const int j = test.graph.IndexOf(edge.to);
    if (i == anchor) {
      ExpectPosesNear({poses[j]}, {g * edge.measurement}, 1e-12, 1e-12);
      ++checked;
    } else if (j == anchor) {
      ExpectPosesNear({poses[i]}, {g * edge.measurement.Inverse()}, 1e-12,
                      1e-12);
      ++checked;
    }
  }
  EXPECT_GE(checked, 2);
}

// ---------------------------------------------------------------------------
// Noisy measurements.

TEST(InitializeChordalTest, NoisyMeasurementsStayCloseToTheTruth) {
  std::mt19937 rng(6);
  TestGraph test = MakeGraph(60, &rng, 0.01, 0.01);
  const std::vector<int> anchors = GaugeVertices(test.graph, false);
  PlaceAnchors(anchors, &test);
  std::vector<SE3d> poses;
  ASSERT_TRUE(InitializeChordal(test.graph, anchors, &poses).ok());
  // Noise of ~0.017 rad and ~0.017 m per edge along a ~60-edge chain with
  // chords (seen: ≤ 0.072 rad, ≤ 0.41 m).
  ExpectPosesNear(poses, test.truth, 0.12, 0.8);
  double rotation_error = 0;
  for (size_t k = 0; k < poses.size(); ++k)
    rotation_error += RotationDistance(poses[k], test.truth[k]);
  EXPECT_LT(rotation_error / poses.size(), 0.05);
  EXPECT_LT(ChordalObjective(test.graph, poses),
            ChordalObjective(test.graph, test.truth));
}

TEST(InitializeChordalTest, TranslationsMinimiseTheObjectiveGivenTheRotations) {
  // Step 2 is an exact least-squares solve: moving any free translation
  // raises the chordal objective.
  std::mt19937 rng(7);
  TestGraph test = MakeGraph(25, &rng, 0.05, 0.1);
  const std::vector<int> anchors = GaugeVertices(test.graph, false);
  std::vector<SE3d> poses;
  ASSERT_TRUE(InitializeChordal(test.graph, anchors, &poses).ok());
  const double best = ChordalObjective(test.graph, poses);
  for (int k : {0, 7, 12, 23}) {
    for (int axis = 0; axis < 3; ++axis) {
      for (double step : {-1e-4, 1e-4}) {
        std::vector<SE3d> moved = poses;
        Eigen::Vector3d t = moved[k].translation();
        t(axis) += step;
        moved[k] = SE3d(moved[k].rotation(), t);
        EXPECT_GT(ChordalObjective(test.graph, moved), best);
      }
    }
  }
}

TEST(InitializeChordalTest, ConjugateGradientsAgreeWithCholeskyOnAGrid) {
  std::mt19937 rng(8);
  TestGraph test = MakeLattice(12, &rng, 0.02, 0.05);
  const std::vector<int> anchors = {0};
  ChordalOptions direct;
  direct.linear_solver = LinearSolver::kSparseCholesky;
  ChordalOptions iterative;
  iterative.linear_solver = LinearSolver::kConjugateGradient;
  iterative.cg_relative_tolerance = 1e-10;
  std::vector<SE3d> direct_poses;
  std::vector<SE3d> iterative_poses;
  ChordalReport direct_report;
  ChordalReport iterative_report;
  ASSERT_TRUE(InitializeChordal(test.graph, anchors, direct, &direct_poses,
                                &direct_report)
                  .ok());
  ASSERT_TRUE(InitializeChordal(test.graph, anchors, iterative,
                                &iterative_poses, &iterative_report)
                  .ok());
  EXPECT_FALSE(direct_report.rotation_used_cg);
  EXPECT_EQ(direct_report.rotation_cg_iterations, 0);
  EXPECT_TRUE(iterative_report.rotation_used_cg);
  EXPECT_TRUE(iterative_report.translation_used_cg);
  // Jacobi-preconditioned CG on the Schur complement of half of a 12³
  // lattice (seen: 132 and 85; 246 and 167 on the whole system).
  EXPECT_GT(iterative_report.rotation_cg_iterations, 1);
  EXPECT_LT(iterative_report.rotation_cg_iterations, 180);
  EXPECT_LT(iterative_report.translation_cg_iterations, 130);
  ExpectPosesNear(iterative_poses, direct_poses, 1e-7, 1e-6);
  const double objective = ChordalObjective(test.graph, direct_poses);
  EXPECT_NEAR(ChordalObjective(test.graph, iterative_poses), objective,
              1e-8 * objective);
  EXPECT_LT(objective, ChordalObjective(test.graph, test.truth));
}

TEST(InitializeChordalTest, AutomaticSolverChoice) {
  std::mt19937 rng(14);
  // Large and well connected (13³ = 2197 vertices, average degree 5.5):
  // conjugate gradients, at the default tolerance as good as the Cholesky.
  TestGraph lattice = MakeLattice(13, &rng, 0.02, 0.05);
  std::vector<SE3d> poses;
  ChordalReport report;
  ASSERT_TRUE(
      InitializeChordal(lattice.graph, {0}, ChordalOptions(), &poses, &report)
          .ok());
  EXPECT_TRUE(report.rotation_used_cg);
  EXPECT_TRUE(report.translation_used_cg);
  ChordalOptions direct;
  direct.linear_solver = LinearSolver::kSparseCholesky;
  std::vector<SE3d> direct_poses;
  ASSERT_TRUE(
      InitializeChordal(lattice.graph, {0}, direct, &direct_poses).ok());
  const double objective = ChordalObjective(lattice.graph, direct_poses);
  EXPECT_NEAR(ChordalObjective(lattice.graph, poses), objective,
              1e-6 * objective);
  ExpectPosesNear(poses, direct_poses, 1e-4, 1e-4);
  // Large but chain-like (average degree 2.7): the sparse Cholesky.
  TestGraph chain = MakeGraph(3000, &rng, 0.01, 0.01);
  ASSERT_TRUE(
      InitializeChordal(chain.graph, {0}, ChordalOptions(), &poses, &report)
          .ok());
  EXPECT_FALSE(report.rotation_used_cg);
  EXPECT_FALSE(report.translation_used_cg);
  // Large and of high degree (6) but banded, like a corridor walked with
  // many short loop closures: no fill, so the sparse Cholesky, on which
  // Jacobi-CG would be slow.
  TestGraph band;
  for (int k = 0; k < 3000; ++k) {
    Vertex vertex;
    vertex.id = k;
    band.truth.push_back(SE3d(RandomPose(&rng, 3.0, 0).rotation(),
                              Eigen::Vector3d(0.5 * k, 0, 0)));
    vertex.pose = band.truth.back();
    band.draft.vertices.push_back(vertex);
  }
  for (int k = 0; k < 3000; ++k)
    for (int step = 1; step <= 3 && k + step < 3000; ++step)
      AddEdge(&band, k, k + step, &rng, 0.01, 0.01);
  band.Build();
  ASSERT_TRUE(
      InitializeChordal(band.graph, {0}, ChordalOptions(), &poses, &report)
          .ok());
  EXPECT_FALSE(report.rotation_used_cg);
  EXPECT_FALSE(report.translation_used_cg);
}

TEST(InitializeChordalTest, ConjugateGradientsThatDoNotConvergeAreAnError) {
  std::mt19937 rng(15);
  TestGraph test = MakeLattice(6, &rng, 0.05, 0.1);
  ChordalOptions options;
  options.linear_solver = LinearSolver::kConjugateGradient;
  options.cg_max_iterations = 2;
  std::vector<SE3d> poses;
  const Status status = InitializeChordal(test.graph, {0}, options, &poses);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("did not converge"), std::string::npos)
      << status.message();
  EXPECT_TRUE(poses.empty());
}

TEST(InitializeChordalTest, SeveralComponents) {
  std::mt19937 rng(9);
  TestGraph a = MakeGraph(12, &rng);
  TestGraph b = MakeGraph(9, &rng);
  // One graph of two components; b's ids shifted to stay distinct.
  TestGraph both = a;
  for (size_t k = 0; k < b.draft.vertices.size(); ++k) {
    Vertex vertex = b.draft.vertices[k];
    vertex.id += 5000;
    both.draft.vertices.push_back(vertex);
    both.truth.push_back(b.truth[k]);
  }
  for (Edge edge : b.draft.edges) {
    edge.from += 5000;
    edge.to += 5000;
    both.draft.edges.push_back(edge);
  }
  both.Build();

  std::vector<SE3d> poses;
  const std::vector<int> one = GaugeVertices(both.graph, false);
  ASSERT_EQ(one.size(), 1u);
  Status status = InitializeChordal(both.graph, one, &poses);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("not connected"), std::string::npos)
      << status.message();
  EXPECT_TRUE(poses.empty());  // untouched on error
  status = InitializeOdometry(both.graph, one, &poses);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("not connected"), std::string::npos)
      << status.message();

  const std::vector<int> each = GaugeVertices(both.graph, true);
  ASSERT_EQ(each.size(), 2u);
  PlaceAnchors(each, &both);
  ASSERT_TRUE(InitializeChordal(both.graph, each, &poses).ok());
  ExpectPosesNear(poses, both.truth, 1e-9, 1e-9);
  ASSERT_TRUE(InitializeOdometry(both.graph, each, &poses).ok());
  ExpectPosesNear(poses, both.truth, 1e-9, 1e-9);
}

// ---------------------------------------------------------------------------
// Errors.

TEST(InitializeTest, UnreachableVertexIsAnError) {
  std::mt19937 rng(10);
  TestGraph test = MakeGraph(10, &rng);
  test.draft.vertices.push_back(Vertex{77777, SE3d()});
  test.Build();
  std::vector<SE3d> poses;
  for (const Status& status : {InitializeChordal(test.graph, {0}, &poses),
                               InitializeOdometry(test.graph, {0}, &poses)}) {
    EXPECT_FALSE(status.ok());
    EXPECT_NE(status.message().find("77777"), std::string::npos)
        << status.message();
  }
}

TEST(InitializeChordalTest, EdgesWithoutInformationAreNotUsed) {
  std::mt19937 rng(11);
  TestGraph test = MakeGraph(10, &rng);
  PlaceAnchors({9}, &test);
  // An edge with (numerically) no information that contradicts the others
  // changes nothing: its blocks are positive definite, as the model
  // requires, but so small that their inverses overflow, so κ = τ = 0.
  Edge wrong = test.draft.edges[2];
  wrong.measurement = RandomPose(&rng, 2.0, 5.0);
  wrong.information = 1e-320 * Matrix6d::Identity();
  EXPECT_EQ(ChordalWeightsOf(wrong.information).kappa, 0.0);
  test.draft.edges.push_back(wrong);
  test.Build();
  std::vector<SE3d> poses;
  ASSERT_TRUE(InitializeChordal(test.graph, {9}, &poses).ok());
  ExpectPosesNear(poses, test.truth, 1e-9, 1e-9);
  // If such an edge is a vertex's only link, the vertex is unreachable.
  test.draft.vertices.push_back(Vertex{4242, SE3d()});
  Edge only = wrong;
  only.to = 4242;
  test.draft.edges.push_back(only);
  test.Build();
  const Status status = InitializeChordal(test.graph, {9}, &poses);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("4242"), std::string::npos)
      << status.message();
  // Odometry does not look at the information.
  EXPECT_TRUE(InitializeOdometry(test.graph, {9}, &poses).ok());
}

TEST(InitializeTest, BadArgumentsAreErrors) {
  std::mt19937 rng(12);
  TestGraph test = MakeGraph(6, &rng);
  std::vector<SE3d> poses;
  EXPECT_FALSE(InitializeChordal(test.graph, {}, &poses).ok());
  EXPECT_FALSE(InitializeOdometry(test.graph, {}, &poses).ok());
  EXPECT_FALSE(InitializeChordal(test.graph, {6}, &poses).ok());
  EXPECT_FALSE(InitializeOdometry(test.graph, {-1}, &poses).ok());
  EXPECT_FALSE(InitializeChordal(test.graph, {0}, nullptr).ok());
  EXPECT_TRUE(poses.empty());
  // (An edge to an unknown vertex cannot get into a graph: the builder
  // refuses it, PoseGraphBuilderTest.RefusesWhatBreaksTheModel….)
  // An empty graph needs no anchor.
  EXPECT_TRUE(InitializeChordal(PoseGraph(), {}, &poses).ok());
  EXPECT_TRUE(poses.empty());
}

TEST(InitializeChordalTest, AllVerticesAnchored) {
  std::mt19937 rng(13);
  TestGraph test = MakeGraph(5, &rng);
  std::vector<SE3d> poses;
  ASSERT_TRUE(InitializeChordal(test.graph, {0, 1, 2, 3, 4}, &poses).ok());
  for (int k = 0; k < 5; ++k)
    ExpectExactlyAt(poses[k], test.graph.vertices()[k].pose);
}

// ---------------------------------------------------------------------------
// The public benchmarks (for the record: chordal objective after
// initialisation vs SE-Sync's certified optima).

struct Benchmark {
  const char* file;
  double optimum;  // SE-Sync's certified global optimum of the objective
};

TEST(InitializeChordalDatasetTest, PublicBenchmarks) {
  const std::string folder = LIEGRAPH_DATASETS_DIR;
  if (!std::filesystem::is_directory(folder))
    GTEST_SKIP() << "shared datasets not found in " << folder;
  for (const Benchmark& benchmark :
       {Benchmark{"sphere2500.g2o", 1.687e3}, Benchmark{"torus3D.g2o", 2.423e4},
        Benchmark{"parking-garage.g2o", 1.263e0}}) {
    SCOPED_TRACE(benchmark.file);
    const std::string path = folder + "/" + benchmark.file;
    // A datasets folder without one of its graphs is broken, not absent.
    PoseGraph graph;
    const Status read = ReadG2o(path, &graph);
    ASSERT_TRUE(read.ok()) << read.message();
    std::vector<SE3d> initial;
    for (const Vertex& vertex : graph.vertices())
      initial.push_back(vertex.pose);
    const std::vector<int> anchors = GaugeVertices(graph, true);
    std::vector<SE3d> poses;
    ChordalReport report;
    const auto start = std::chrono::steady_clock::now();
    const Status status =
        InitializeChordal(graph, anchors, ChordalOptions(), &poses, &report);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    ASSERT_TRUE(status.ok()) << status.message();
    const double file_objective = ChordalObjective(graph, initial);
    const double objective = ChordalObjective(graph, poses);
    std::printf(
        "[   INFO   ] %-20s chordal objective: file vertices %.4e, chordal "
        "init %.4e, SE-Sync optimum %.4e (ratio %.3f); g2o chi2 %.4e; "
        "%.3f s (%s)\n",
        benchmark.file, file_objective, objective, benchmark.optimum,
        objective / benchmark.optimum, G2oChi2(graph, poses), seconds,
        report.rotation_used_cg ? "CG" : "Cholesky");
    EXPECT_LT(objective, 1e-2 * file_objective);
    // Never below the certified optimum (4 significant digits), and close.
    EXPECT_GT(objective, 0.999 * benchmark.optimum);
    EXPECT_LT(objective, 1.5 * benchmark.optimum);
  }
}

}  // namespace
}  // namespace liegraph
