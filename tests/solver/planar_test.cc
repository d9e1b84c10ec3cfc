// The planar solver (solver/planar.h): the analytic planar costs against
// autodiff and central differences (at generic points and at the special
// angles), their squared norms against the planar metrics, the chordal
// weights, exact chordal and odometry initialisation, SolvePlanar with each
// planar parametrization, the options' planar names and every refusal; and
// the 3-D Solve()'s side of the dimension rules (planar choices refused,
// edge-only graphs solved from the chordal start).
#include "liegraph/solver/planar.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "liegraph/core/pose_graph_builder.h"
#include "liegraph/datasets/generate.h"
#include "liegraph/datasets/outliers.h"
#include "liegraph/solver/initialize.h"
#include "liegraph/solver/objectives.h"
#include "liegraph/solver/solve.h"
#include "liegraph/tests/support/lie_test_support.h"

namespace liegraph {
namespace {

using ::testing::HasSubstr;
using Matrix3d = Eigen::Matrix3d;
using Vector3d = Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
constexpr Objective kPlanarObjectives[] = {Objective::kSe2Log, Objective::kG2o,
                                           Objective::kChordal};
constexpr PoseParametrization kPlanarParametrizations[] = {
    PoseParametrization::kSe2, PoseParametrization::kSe2Left,
    PoseParametrization::kAngleR2};
// The angles every planar Jacobian is checked at.
constexpr double kSpecialAngles[] = {0.0, 1e-9, kPi - 1e-6, kPi, -kPi + 1e-9};

double Uniform(std::mt19937_64* rng, double low, double high) {
  return std::uniform_real_distribution<double>(low, high)(*rng);
}

// A fully non-diagonal positive-definite information over [x, y, θ], with
// blocks of different scales as in real files.
Matrix3d NonDiagonalInformation(std::mt19937_64* rng) {
  Matrix3d A;
  for (int k = 0; k < 9; ++k) A(k) = Uniform(rng, -1, 1);
  Matrix3d omega = A * A.transpose() + 0.3 * Matrix3d::Identity();
  const Vector3d scale(Uniform(rng, 2, 8), Uniform(rng, 2, 8),
                       Uniform(rng, 5, 20));
  omega = scale.asDiagonal() * omega * scale.asDiagonal();
  return 0.5 * (omega + omega.transpose());
}

SE2d RandomPose2(std::mt19937_64* rng, double spread = 3.0) {
  return SE2d(Uniform(rng, -kPi, kPi),
              Eigen::Vector2d(Uniform(rng, -spread, spread),
                              Uniform(rng, -spread, spread)));
}

Vector3d Block(const SE2d& pose) {
  Vector3d x;
  pose.ToArray(x.data());
  return x;
}

// One edge's cost inputs: the two stored blocks [x y θ] (θ not necessarily
// in (−π, π]), the measurement and the information.
struct CostCase {
  std::string name;
  Vector3d xi, xj;
  SE2d measurement;
  Matrix3d information;
};

std::vector<CostCase> CostCases() {
  std::mt19937_64 rng(7);
  std::vector<CostCase> cases;
  for (int k = 0; k < 6; ++k) {
    CostCase c{"random " + std::to_string(k), Block(RandomPose2(&rng)),
               Block(RandomPose2(&rng)), RandomPose2(&rng),
               NonDiagonalInformation(&rng)};
    // Stored angles a few turns away: the blocks a manifold that does not
    // wrap leaves behind.
    c.xi(2) += 2 * kPi * (k - 3);
    c.xj(2) -= 2 * kPi * (k % 2);
    cases.push_back(c);
  }
  for (const double a : kSpecialAngles) {
    // Both poses at the angle (a generic error).
    CostCase at_pose{"pose angles " + std::to_string(a),
                     Block(RandomPose2(&rng)), Block(RandomPose2(&rng)),
                     RandomPose2(&rng), NonDiagonalInformation(&rng)};
    at_pose.xi(2) = a;
    at_pose.xj(2) = a;
    cases.push_back(at_pose);
    // The error E = Z⁻¹ g_i⁻¹ g_j at the angle, exactly: θ_i = θ_Z = 0,
    // θ_j = a; also the relative pose's angle.
    CostCase at_error{"error angle " + std::to_string(a),
                      Block(RandomPose2(&rng)), Block(RandomPose2(&rng)),
                      SE2d(0.0, RandomPose2(&rng).translation()),
                      NonDiagonalInformation(&rng)};
    at_error.xi(2) = 0;
    at_error.xj(2) = a;
    const SE2d E = at_error.measurement.Inverse() *
                   (SE2d::FromArray(at_error.xi.data()).Inverse() *
                    SE2d::FromArray(at_error.xj.data()));
    EXPECT_EQ(E.angle(), a == -kPi ? kPi : a) << at_error.name;
    cases.push_back(at_error);
  }
  return cases;
}

struct Evaluation {
  Eigen::VectorXd residual;
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> d_i, d_j;
};

Evaluation Evaluate(const ceres::CostFunction& cost, const Vector3d& xi,
                    const Vector3d& xj) {
  const int m = cost.num_residuals();
  Evaluation e{Eigen::VectorXd(m), decltype(Evaluation::d_i)(m, 3),
               decltype(Evaluation::d_j)(m, 3)};
  const double* parameters[2] = {xi.data(), xj.data()};
  double* jacobians[2] = {e.d_i.data(), e.d_j.data()};
  EXPECT_TRUE(cost.Evaluate(parameters, e.residual.data(), jacobians));
  return e;
}

Eigen::VectorXd Residual(const ceres::CostFunction& cost, const Vector3d& xi,
                         const Vector3d& xj) {
  Eigen::VectorXd r(cost.num_residuals());
  const double* parameters[2] = {xi.data(), xj.data()};
  EXPECT_TRUE(cost.Evaluate(parameters, r.data(), nullptr));
  return r;
}

double Relative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / std::max(1.0, b.norm());
}

// The angle of E = Z⁻¹ g_i⁻¹ g_j.
double ErrorAngle(const SE2d& measurement, const Vector3d& xi,
                  const Vector3d& xj) {
  return (measurement.Inverse() *
          (SE2d::FromArray(xi.data()).Inverse() * SE2d::FromArray(xj.data())))
      .angle();
}

// ∂r/∂(block's stored [x y θ]) by central differences, step h. Where a step
// would carry the error angle across ±π (where se2log's and g2o's
// residuals jump from one branch of the angle to the other), the
// second-order one-sided difference on the side that stays is used: the
// residual at ±π is the limit from inside (−π, π].
Eigen::MatrixXd NumericJacobian(const ceres::CostFunction& cost,
                                const CostCase& c, int block, double h = 1e-6) {
  const int m = cost.num_residuals();
  Eigen::MatrixXd J(m, 3);
  auto moved = [&](int k, double step) {
    Vector3d xi = c.xi, xj = c.xj;
    (block == 0 ? xi : xj)(k) += step;
    return std::make_pair(xi, xj);
  };
  auto r = [&](int k, double step) {
    const auto [xi, xj] = moved(k, step);
    return Residual(cost, xi, xj);
  };
  auto angle = [&](int k, double step) {
    const auto [xi, xj] = moved(k, step);
    return ErrorAngle(c.measurement, xi, xj);
  };
  const double center = angle(0, 0);
  for (int k = 0; k < 3; ++k) {
    if (std::abs(angle(k, h) - center) > 1) {  // the + side jumps
      J.col(k) = (3 * r(k, 0) - 4 * r(k, -h) + r(k, -2 * h)) / (2 * h);
    } else if (std::abs(angle(k, -h) - center) > 1) {  // the − side jumps
      J.col(k) = (-3 * r(k, 0) + 4 * r(k, h) - r(k, 2 * h)) / (2 * h);
    } else {
      J.col(k) = (r(k, h) - r(k, -h)) / (2 * h);
    }
  }
  return J;
}

// ------------------------------------------------------------------- costs

TEST(PlanarEdgeCosts, AnalyticEqualsAutodiff) {
  for (const Objective objective : kPlanarObjectives) {
    for (const CostCase& c : CostCases()) {
      SCOPED_TRACE(std::string(NameOf(objective)) + ", " + c.name);
      const auto analytic = MakePlanarEdgeCost(objective, Jacobians::kAnalytic,
                                               c.measurement, c.information);
      const auto autodiff = MakePlanarEdgeCost(objective, Jacobians::kAutodiff,
                                               c.measurement, c.information);
      ASSERT_NE(analytic, nullptr);
      ASSERT_NE(autodiff, nullptr);
      EXPECT_EQ(analytic->num_residuals(), PlanarResidualSize(objective));
      EXPECT_EQ(autodiff->num_residuals(), PlanarResidualSize(objective));
      const Evaluation a = Evaluate(*analytic, c.xi, c.xj),
                       d = Evaluate(*autodiff, c.xi, c.xj);
      EXPECT_LT(Relative(a.residual, d.residual), 1e-12);
      EXPECT_LT(Relative(a.d_i, d.d_i), 1e-9);
      EXPECT_LT(Relative(a.d_j, d.d_j), 1e-9);
    }
  }
}

TEST(PlanarEdgeCosts, JacobiansMatchCentralDifferences) {
  for (const Objective objective : kPlanarObjectives) {
    for (const CostCase& c : CostCases()) {
      SCOPED_TRACE(std::string(NameOf(objective)) + ", " + c.name);
      const auto cost = MakePlanarEdgeCost(objective, Jacobians::kAnalytic,
                                           c.measurement, c.information);
      ASSERT_NE(cost, nullptr);
      const Evaluation e = Evaluate(*cost, c.xi, c.xj);
      EXPECT_LT(Relative(e.d_i, NumericJacobian(*cost, c, 0)), 1e-6);
      EXPECT_LT(Relative(e.d_j, NumericJacobian(*cost, c, 1)), 1e-6);
    }
  }
}

TEST(PlanarEdgeCosts, ResidualsAreTheDefinitions) {
  // Independently of the costs' code: homogeneous matrices, atan2 and the
  // weights from their formulas.
  for (const CostCase& c : CostCases()) {
    SCOPED_TRACE(c.name);
    const SE2d gi = SE2d::FromArray(c.xi.data()),
               gj = SE2d::FromArray(c.xj.data());
    const Matrix3d E =
        c.measurement.Matrix().inverse() * gi.Matrix().inverse() * gj.Matrix();
    const Vector3d e(E(0, 2), E(1, 2), std::atan2(E(1, 0), E(0, 0)));
    const auto g2o = MakePlanarEdgeCost(Objective::kG2o, Jacobians::kAnalytic,
                                        c.measurement, c.information);
    // At an error angle of ±π atan2 may take the other branch than the
    // costs' (−π, π]: the g2o and se2log residuals are compared away from it
    // (the autodiff and metrics tests cover it).
    const bool near_pi = std::abs(e(2)) > kPi - 1e-3;
    if (!near_pi) {
      EXPECT_NEAR(Residual(*g2o, c.xi, c.xj).squaredNorm(),
                  e.dot(c.information * e), 1e-10 * e.dot(c.information * e));
    }
    const double kappa = c.information(2, 2);
    const double tau =
        2 / c.information.topLeftCorner<2, 2>().inverse().trace();
    const ChordalWeights weights = PlanarChordalWeightsOf(c.information);
    EXPECT_NEAR(weights.kappa, kappa, 1e-14 * kappa);
    EXPECT_NEAR(weights.tau, tau, 1e-12 * tau);
    const Eigen::Matrix2d Ri = gi.Matrix().topLeftCorner<2, 2>();
    const Eigen::Matrix2d Rj = gj.Matrix().topLeftCorner<2, 2>();
    const double chordal =
        kappa * (Rj - Ri * c.measurement.Matrix().topLeftCorner<2, 2>())
                    .squaredNorm() +
        tau * (gj.translation() - gi.translation() -
               Ri * c.measurement.translation())
                  .squaredNorm();
    const auto chordal_cost =
        MakePlanarEdgeCost(Objective::kChordal, Jacobians::kAnalytic,
                           c.measurement, c.information);
    EXPECT_NEAR(Residual(*chordal_cost, c.xi, c.xj).squaredNorm(), chordal,
                1e-10 * std::max(1.0, chordal));
    const auto se2log = MakePlanarEdgeCost(
        Objective::kSe2Log, Jacobians::kAnalytic, c.measurement, c.information);
    const Vector3d log = se2::Log(SE2d::FromMatrix(E));
    if (!near_pi) {
      EXPECT_NEAR(Residual(*se2log, c.xi, c.xj).squaredNorm(),
                  log.dot(c.information * log),
                  1e-9 * std::max(1.0, log.dot(c.information * log)));
    }
  }
}

// The chordal weights of an anisotropic translation block: τ = 2/tr(Ω_t⁻¹),
// the harmonic mean of its eigenvalues.
TEST(PlanarEdgeCosts, ChordalWeightsOfAnAnisotropicEdge) {
  Matrix3d information;
  information << 4, 0, 0.5, 0, 1, 0.25, 0.5, 0.25, 30;
  const ChordalWeights w = PlanarChordalWeightsOf(information);
  EXPECT_DOUBLE_EQ(w.kappa, 30);
  EXPECT_DOUBLE_EQ(w.tau, 2 / (0.25 + 1.0));  // 1.6
}

Matrix3d NotPositiveDefinite() {
  Matrix3d information = Matrix3d::Identity();
  information(0, 2) = information(2, 0) = 2;  // eigenvalues 1 ± 2
  return information;
}

TEST(PlanarEdgeCosts, NullForObjectivesOrInformationTheyCannotUse) {
  for (const Jacobians j : {Jacobians::kAnalytic, Jacobians::kAutodiff}) {
    SCOPED_TRACE(NameOf(j));
    EXPECT_EQ(
        MakePlanarEdgeCost(Objective::kSe3Log, j, SE2d(), Matrix3d::Identity()),
        nullptr);
    EXPECT_EQ(MakePlanarEdgeCost(Objective::kSo3R3Log, j, SE2d(),
                                 Matrix3d::Identity()),
              nullptr);
    // The full matrix weights se2log and g2o; chordal reads only its blocks.
    EXPECT_EQ(MakePlanarEdgeCost(Objective::kSe2Log, j, SE2d(),
                                 NotPositiveDefinite()),
              nullptr);
    EXPECT_EQ(
        MakePlanarEdgeCost(Objective::kG2o, j, SE2d(), NotPositiveDefinite()),
        nullptr);
    EXPECT_NE(MakePlanarEdgeCost(Objective::kChordal, j, SE2d(),
                                 NotPositiveDefinite()),
              nullptr);
    // And the 3-D costs have no se2log.
    EXPECT_EQ(MakeEdgeCost(Objective::kSe2Log, j, SE3d(), Matrix6d::Identity()),
              nullptr);
  }
}

// ----------------------------------------------------------------- metrics

PoseGraph2D OneEdgeGraph(const CostCase& c) {
  PoseGraph2DBuilder builder("one-edge");
  builder.AddVertex(3, SE2d::FromArray(c.xi.data()));
  builder.AddVertex(8, SE2d::FromArray(c.xj.data()));
  builder.AddEdge(3, 8, c.measurement, c.information);
  PoseGraph2D graph;
  const Status status = builder.Build(&graph);
  EXPECT_TRUE(status.ok()) << status.message();
  return graph;
}

TEST(PlanarMetrics, SquaredResidualsAreTheG2oChi2AndTheChordalObjective) {
  for (const CostCase& c : CostCases()) {
    SCOPED_TRACE(c.name);
    const PoseGraph2D graph = OneEdgeGraph(c);
    const std::vector<SE2d> poses = graph.poses();
    for (const Jacobians j : {Jacobians::kAnalytic, Jacobians::kAutodiff}) {
      const auto g2o =
          MakePlanarEdgeCost(Objective::kG2o, j, c.measurement, c.information);
      const double chi2 = G2oChi2(graph, poses);
      EXPECT_NEAR(Residual(*g2o, c.xi, c.xj).squaredNorm(), chi2, 1e-12 * chi2);
      const auto chordal = MakePlanarEdgeCost(Objective::kChordal, j,
                                              c.measurement, c.information);
      const double objective = ChordalObjective(graph, poses);
      EXPECT_NEAR(Residual(*chordal, c.xi, c.xj).squaredNorm(), objective,
                  1e-12 * std::max(1.0, objective));
    }
  }
}

// ---------------------------------------------------------- initialisation

// A planar graph with its true poses: a loop of n poses (angles all round
// the circle, some at ±π) with chords, ids neither contiguous nor in
// order, measurements exact unless noise is given; every vertex but the
// anchor (the lowest id) starts at the identity, the anchor at its truth.
struct PlanarTestGraph {
  PoseGraph2D graph;
  std::vector<SE2d> truth;  // indexed like graph.vertices()
};

PlanarTestGraph MakeLoop(int n, uint64_t seed, double angle_noise = 0,
                         double translation_noise = 0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  std::vector<int64_t> ids;
  std::vector<SE2d> truth;
  for (int k = 0; k < n; ++k) {
    ids.push_back(k == 0 ? 5 : 1000 - 7 * k);
    const double angle = k == 3 ? kPi : k == 4 ? -kPi + 1e-9 : 2 * kPi * k / n;
    truth.push_back(
        SE2d(angle, Eigen::Vector2d(10 * std::cos(2 * kPi * k / n),
                                    10 * std::sin(2 * kPi * k / n))));
  }
  PoseGraph2DBuilder builder("loop");
  for (int k = 0; k < n; ++k)
    builder.AddVertex(ids[k], k == 0 ? truth[0] : SE2d());
  auto add = [&](int i, int j) {
    SE2d Z = truth[i].Inverse() * truth[j];
    if (angle_noise > 0 || translation_noise > 0)
      Z = Z * SE2d(angle_noise * normal(rng),
                   Eigen::Vector2d(translation_noise * normal(rng),
                                   translation_noise * normal(rng)));
    // Odometry in both directions, as real files have it.
    if (j == i + 1 && i % 2 == 1)
      builder.AddEdge(ids[j], ids[i], Z.Inverse(),
                      NonDiagonalInformation(&rng));
    else
      builder.AddEdge(ids[i], ids[j], Z, NonDiagonalInformation(&rng));
  };
  for (int k = 0; k + 1 < n; ++k) add(k, k + 1);
  add(n - 1, 0);
  for (int k = 0; k + 5 < n; k += 3) add(k, k + 5);
  PlanarTestGraph result;
  const Status status = builder.Build(&result.graph);
  EXPECT_TRUE(status.ok()) << status.message();
  result.truth = truth;
  return result;
}

double AngleDistance(double a, double b) {
  return std::abs(so2::NormalizeAngle(a - b));
}

TEST(PlanarInitialize, ChordalIsExactOnNoiseFreeMeasurements) {
  const PlanarTestGraph test = MakeLoop(12, 3);
  const std::vector<int> anchors = GaugeVertices(test.graph, false);
  ASSERT_EQ(anchors, std::vector<int>({0}));  // id 5, the lowest
  std::vector<SE2d> poses;
  const Status status = InitializePlanarChordal(test.graph, anchors, &poses);
  ASSERT_TRUE(status.ok()) << status.message();
  ASSERT_EQ(poses.size(), test.truth.size());
  EXPECT_EQ(poses[0].angle(), test.truth[0].angle());  // held
  EXPECT_EQ(poses[0].translation(), test.truth[0].translation());
  for (size_t k = 0; k < poses.size(); ++k) {
    EXPECT_LT(AngleDistance(poses[k].angle(), test.truth[k].angle()), 1e-9)
        << k;
    EXPECT_LT((poses[k].translation() - test.truth[k].translation()).norm(),
              1e-9)
        << k;
  }
  EXPECT_LT(ChordalObjective(test.graph, poses), 1e-16);
}

TEST(PlanarInitialize, ChordalIsExactWithTheAnchorAnywhere) {
  // FIX a vertex in the middle whose stored pose is its truth.
  const PlanarTestGraph loop = MakeLoop(9, 4);
  PoseGraph2DBuilder builder("fixed");
  for (int k = 0; k < loop.graph.num_vertices(); ++k)
    builder.AddVertex(loop.graph.vertices()[k].id,
                      k == 4 ? loop.truth[4] : SE2d(1.0, {2, 3}));
  for (const Edge2D& e : loop.graph.edges())
    builder.AddEdge(e.from, e.to, e.measurement, e.information);
  builder.Fix(loop.graph.vertices()[4].id);
  PoseGraph2D graph;
  ASSERT_TRUE(builder.Build(&graph).ok());
  const std::vector<int> anchors = GaugeVertices(graph, false);
  ASSERT_EQ(anchors, std::vector<int>({4}));
  std::vector<SE2d> poses;
  ASSERT_TRUE(InitializePlanarChordal(graph, anchors, &poses).ok());
  for (size_t k = 0; k < poses.size(); ++k) {
    EXPECT_LT(AngleDistance(poses[k].angle(), loop.truth[k].angle()), 1e-9)
        << k;
    EXPECT_LT((poses[k].translation() - loop.truth[k].translation()).norm(),
              1e-9)
        << k;
  }
}

TEST(PlanarInitialize, OdometryComposesAlongAChain) {
  // 0 → 1 ← 2 → 3: forwards g_j = g_i Z, backwards g_j = g_i Z⁻¹.
  std::mt19937_64 rng(9);
  const SE2d start(0.4, Eigen::Vector2d(1, -2));
  const SE2d Z[3] = {RandomPose2(&rng), RandomPose2(&rng), RandomPose2(&rng)};
  PoseGraph2DBuilder builder("chain");
  builder.AddVertex(0, start);
  for (int k = 1; k < 4; ++k) builder.AddVertex(k, SE2d(2.0, {5, 5}));
  builder.AddEdge(0, 1, Z[0], Matrix3d::Identity());
  builder.AddEdge(2, 1, Z[1], Matrix3d::Identity());
  builder.AddEdge(2, 3, Z[2], Matrix3d::Identity());
  PoseGraph2D graph;
  ASSERT_TRUE(builder.Build(&graph).ok());
  std::vector<SE2d> poses;
  ASSERT_TRUE(InitializePlanarOdometry(graph, {0}, &poses).ok());
  ASSERT_EQ(poses.size(), 4u);
  // Composed here with homogeneous matrices.
  std::vector<Matrix3d> expected(4);
  expected[0] = start.Matrix();
  expected[1] = expected[0] * Z[0].Matrix();
  expected[2] = expected[1] * Z[1].Matrix().inverse();
  expected[3] = expected[2] * Z[2].Matrix();
  EXPECT_EQ(poses[0].Matrix(), start.Matrix());
  for (int k = 1; k < 4; ++k)
    EXPECT_LT((poses[k].Matrix() - expected[k]).norm(), 1e-12) << k;
  // Anchored elsewhere, the anchor keeps its pose and the rest follow.
  ASSERT_TRUE(InitializePlanarOdometry(graph, {3}, &poses).ok());
  EXPECT_EQ(poses[3].Matrix(), graph.vertices()[3].pose.Matrix());
  EXPECT_LT(
      (poses[2].Matrix() - poses[3].Matrix() * Z[2].Matrix().inverse()).norm(),
      1e-12);
}

TEST(PlanarInitialize, RefusesVerticesNotReachedFromAnAnchor) {
  PoseGraph2DBuilder builder("split");
  for (int k = 0; k < 4; ++k) builder.AddVertex(k, SE2d());
  builder.AddEdge(0, 1, SE2d(), Matrix3d::Identity());
  builder.AddEdge(2, 3, SE2d(), Matrix3d::Identity());
  PoseGraph2D graph;
  ASSERT_TRUE(builder.Build(&graph).ok());
  std::vector<SE2d> poses;
  Status status = InitializePlanarChordal(graph, {0}, &poses);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_EQ(status.message(),
            "2 vertices (e.g. id 2) are not connected to an anchor through "
            "edges with usable information; fix one vertex per connected "
            "component");
  status = InitializePlanarOdometry(graph, {0}, &poses);
  EXPECT_EQ(status.message(),
            "2 vertices (e.g. id 2) are not connected to an anchor; fix one "
            "vertex per connected component");
  EXPECT_TRUE(poses.empty());
  // Anchors are checked, as in 3-D, before anything is indexed by them.
  for (const std::vector<int>& anchors :
       {std::vector<int>{}, std::vector<int>{7}, std::vector<int>{-1}}) {
    EXPECT_EQ(InitializePlanarChordal(graph, anchors, &poses).code(),
              StatusCode::kInvalidInput);
    EXPECT_EQ(InitializePlanarOdometry(graph, anchors, &poses).code(),
              StatusCode::kInvalidInput);
  }
  EXPECT_EQ(
      InitializePlanarOdometry(graph, {0, 2}, &poses, EdgeMask{1}).message(),
      "the edge mask has 1 entries, not one per edge");
  EXPECT_TRUE(poses.empty());
}

TEST(PlanarInitialize, ChordalReportsEachStageAndStopsWhenCancelled) {
  GenerateOptions generate;
  generate.shape = GeneratorShape::kManhattan;
  generate.poses = 300;
  GeneratedGraph2D generated;
  ASSERT_TRUE(GeneratePlanar(generate, &generated).ok());
  std::vector<std::string> stages;
  ChordalOptions options;
  options.on_stage = [&stages](const ChordalStageProgress& progress) {
    stages.push_back(progress.stage);
    EXPECT_EQ(progress.solve, 0);
    EXPECT_FALSE(progress.used_cg);
    EXPECT_GE(progress.seconds, 0);
  };
  std::vector<SE2d> poses;
  ASSERT_TRUE(
      InitializePlanarChordal(generated.graph, {0}, &poses, options).ok());
  EXPECT_THAT(stages, ::testing::ElementsAre("rotations", "translations"));

  // A cancel during the rotations stops before the translations.
  CancelFlag cancel{false};
  stages.clear();
  options.cancel = &cancel;
  options.on_stage = [&](const ChordalStageProgress& progress) {
    stages.push_back(progress.stage);
    cancel = true;
  };
  poses.clear();
  const Status status =
      InitializePlanarChordal(generated.graph, {0}, &poses, options);
  EXPECT_EQ(status.code(), StatusCode::kCancelled);
  EXPECT_EQ(status.message(), "interrupted during the chordal initialisation");
  EXPECT_THAT(stages, ::testing::ElementsAre("rotations"));
  EXPECT_TRUE(poses.empty());

  // Through SolvePlanar, as through Solve: on_init_stage hears the stages,
  // and a cancel before the optimiser is an error without a report.
  SolveOptions solve;
  stages.clear();
  cancel = false;
  solve.cancel = &cancel;
  solve.on_init_stage = [&](const ChordalStageProgress& progress) {
    stages.push_back(progress.stage);
    if (stages.size() == 2) cancel = true;
  };
  PlanarSolveReport report;
  EXPECT_EQ(SolvePlanar(generated.graph, solve, &report).code(),
            StatusCode::kCancelled);
  EXPECT_THAT(stages, ::testing::ElementsAre("rotations", "translations"));
}

// ------------------------------------------------------------------- solve

SolveOptions Tight() {
  SolveOptions options;
  options.max_iterations = 200;
  options.function_tolerance = 1e-15;
  options.gradient_tolerance = 1e-15;
  options.parameter_tolerance = 1e-15;
  options.num_threads = 1;
  return options;
}

PlanarSolveReport SolveOrDie(const PoseGraph2D& graph,
                             const SolveOptions& options) {
  PlanarSolveReport report;
  const Status status = SolvePlanar(graph, options, &report);
  EXPECT_TRUE(status.ok()) << status.message();
  return report;
}

TEST(PlanarSolve, EveryParametrizationReachesTheSameMinimum) {
  const PlanarTestGraph test = MakeLoop(40, 11, 0.02, 0.05);
  for (const Objective objective : kPlanarObjectives) {
    SolveOptions reference_options = Tight();
    reference_options.objective = objective;
    const PlanarSolveReport reference =
        SolveOrDie(test.graph, reference_options);
    ASSERT_TRUE(reference.usable) << reference.message;
    EXPECT_EQ(reference.termination, "CONVERGENCE");
    EXPECT_LT(reference.final_cost, 0.9 * reference.initial_cost);
    for (const PoseParametrization p : kPlanarParametrizations) {
      for (const Jacobians j : {Jacobians::kAnalytic, Jacobians::kAutodiff}) {
        SCOPED_TRACE(std::string(NameOf(objective)) + " " +
                     std::string(NameOf(p)) + " " + std::string(NameOf(j)));
        SolveOptions options = reference_options;
        options.parametrization = p;
        options.jacobians = j;
        const PlanarSolveReport report = SolveOrDie(test.graph, options);
        EXPECT_TRUE(report.usable);
        EXPECT_EQ(report.termination, "CONVERGENCE") << report.message;
        EXPECT_NEAR(report.initial_cost, reference.initial_cost,
                    1e-12 * reference.initial_cost);  // the same start
        EXPECT_NEAR(report.final_cost, reference.final_cost,
                    1e-8 * reference.final_cost);
        // The anchor (id 5) did not move.
        EXPECT_EQ(report.poses[0].Matrix(), test.truth[0].Matrix());
      }
    }
  }
}

TEST(PlanarSolve, ReportedMetricsAreThoseOfTheReportedPoses) {
  const PlanarTestGraph test = MakeLoop(30, 12, 0.03, 0.1);
  SolveOptions options = Tight();
  options.objective = Objective::kG2o;
  PlanarSolveReport report = SolveOrDie(test.graph, options);
  // Ceres' cost is ½Σ‖r‖².
  EXPECT_NEAR(report.g2o_chi2_final, 2 * report.final_cost,
              1e-9 * report.g2o_chi2_final);
  EXPECT_NEAR(report.g2o_chi2_initial, 2 * report.initial_cost,
              1e-9 * report.g2o_chi2_initial);
  EXPECT_NEAR(report.g2o_chi2_final, G2oChi2(test.graph, report.poses),
              1e-12 * report.g2o_chi2_final);
  options.objective = Objective::kChordal;
  report = SolveOrDie(test.graph, options);
  EXPECT_NEAR(report.chordal_final, 2 * report.final_cost,
              1e-9 * report.chordal_final);
  EXPECT_NEAR(report.chordal_final, ChordalObjective(test.graph, report.poses),
              1e-12 * report.chordal_final);
  EXPECT_NEAR(report.chordal_initial,
              ChordalObjective(test.graph, report.initial_poses),
              1e-12 * report.chordal_initial);
}

TEST(PlanarSolve, NoiseFreeEdgeOnlyGraphSolvesToTheTruthFromChordal) {
  // The loop's measurements without its vertex lines: every vertex implied
  // at the identity, the lowest id the anchor.
  const PlanarTestGraph loop = MakeLoop(15, 13);
  PoseGraph2DBuilder builder("edges.g2o");
  builder.ImplyMissingVertices();
  for (const Edge2D& e : loop.graph.edges())
    builder.AddEdge(e.from, e.to, e.measurement, e.information);
  PoseGraph2D graph;
  ASSERT_TRUE(builder.Build(&graph).ok());
  ASSERT_EQ(graph.implied_vertices(), 15);
  const PlanarSolveReport report = SolveOrDie(graph, SolveOptions());
  ASSERT_TRUE(report.usable) << report.message;
  EXPECT_LT(report.final_cost, 1e-18);
  // The truth seen from the anchor, which stays at the identity.
  const int anchor = loop.graph.IndexOf(graph.vertices()[0].id);
  for (int k = 0; k < graph.num_vertices(); ++k) {
    const SE2d expected =
        loop.truth[anchor].Inverse() *
        loop.truth[loop.graph.IndexOf(graph.vertices()[k].id)];
    EXPECT_LT(AngleDistance(report.poses[k].angle(), expected.angle()), 1e-9);
    EXPECT_LT((report.poses[k].translation() - expected.translation()).norm(),
              1e-9);
  }
}

TEST(PlanarSolve, PlanarOptionsNameThePlanarTwins) {
  // The 3-D default objective stands for the planar default, a planar
  // objective (se2log or g2o).
  EXPECT_NE(ObjectiveDimension(kDefaultPlanarObjective), 3);
  SolveOptions options;
  EXPECT_EQ(PlanarOptions(options).objective, kDefaultPlanarObjective);
  EXPECT_EQ(PlanarOptions(options).parametrization, PoseParametrization::kSe2);
  options.objective = Objective::kSe2Log;
  EXPECT_EQ(PlanarOptions(options).objective, Objective::kSe2Log);
  options.parametrization = PoseParametrization::kSe3Left;
  options.objective = Objective::kG2o;
  EXPECT_EQ(PlanarOptions(options).parametrization,
            PoseParametrization::kSe2Left);
  EXPECT_EQ(PlanarOptions(options).objective, Objective::kG2o);
  options.parametrization = PoseParametrization::kAngleR2;
  options.objective = Objective::kChordal;
  options.max_iterations = 17;
  const SolveOptions planar = PlanarOptions(options);
  EXPECT_EQ(planar.parametrization, PoseParametrization::kAngleR2);
  EXPECT_EQ(planar.objective, Objective::kChordal);
  EXPECT_EQ(planar.max_iterations, 17);
  // 3-D-only choices are left for SolvePlanar to refuse.
  options.parametrization = PoseParametrization::kQuaternion;
  options.objective = Objective::kSo3R3Log;
  EXPECT_EQ(PlanarOptions(options).parametrization,
            PoseParametrization::kQuaternion);
  EXPECT_EQ(PlanarOptions(options).objective, Objective::kSo3R3Log);
  // The defaults solve a planar graph with the planar default on se2, and
  // the 3-D default objective does not stand for the others.
  const PlanarTestGraph test = MakeLoop(10, 1, 0.01, 0.01);
  SolveOptions defaults = Tight();
  SolveOptions spelt_out = Tight();
  spelt_out.objective = kDefaultPlanarObjective;
  spelt_out.parametrization = PoseParametrization::kSe2;
  const double default_cost = SolveOrDie(test.graph, defaults).final_cost;
  EXPECT_EQ(default_cost, SolveOrDie(test.graph, spelt_out).final_cost);
  for (const Objective other : kPlanarObjectives) {
    if (other == kDefaultPlanarObjective) continue;
    spelt_out.objective = other;
    EXPECT_NE(default_cost, SolveOrDie(test.graph, spelt_out).final_cost)
        << NameOf(other);
  }
}

TEST(PlanarSolve, ThreeDimensionalChoicesAreInvalidArguments) {
  const PlanarTestGraph test = MakeLoop(6, 2);
  const std::string objectives = "planar graphs take se2log, g2o or chordal";
  const std::string manifolds = "planar graphs take se2, se2_left or angle_r2";
  SolveOptions options;
  options.objective = Objective::kSo3R3Log;
  PlanarSolveReport report;
  Status status = SolvePlanar(test.graph, options, &report);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(status.message(),
            "objective so3r3log is for 3-D graphs; " + objectives);
  for (const PoseParametrization p :
       {PoseParametrization::kQuaternion, PoseParametrization::kSo3xR3}) {
    options = SolveOptions();
    options.parametrization = p;
    status = SolvePlanar(test.graph, options, &report);
    EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
    EXPECT_EQ(status.message(), "parametrization " + std::string(NameOf(p)) +
                                    " is for 3-D graphs; " + manifolds);
  }
  EXPECT_TRUE(report.poses.empty());  // no report on error
}

// A generated manhattan world (400 poses) with 30 % of its loop closures
// replaced by random poses: the wrong edges and the graph without them.
struct ManhattanWithWrongClosures {
  GeneratedGraph2D generated;
  std::vector<int> wrong;
  PoseGraph2D clean;
};
ManhattanWithWrongClosures MakeManhattanWithWrongClosures(uint64_t seed) {
  GenerateOptions generate;
  generate.shape = GeneratorShape::kManhattan;
  generate.poses = 400;
  generate.seed = seed;
  generate.outlier_ratio = 0.3;
  ManhattanWithWrongClosures world;
  EXPECT_TRUE(GeneratePlanar(generate, &world.generated).ok());
  const PoseGraph2D& graph = world.generated.graph;
  std::vector<char> keep(graph.num_edges());
  for (int e = 0; e < graph.num_edges(); ++e) {
    if (world.generated.edge_is_outlier[e]) world.wrong.push_back(e);
    keep[e] = !world.generated.edge_is_outlier[e];
  }
  world.clean = KeepEdges(graph, keep);
  return world;
}

// GNC on a generated manhattan world with 30 % of its loop closures
// replaced by random poses: from the robust chordal start and from the
// trusted tree it judges exactly the wrong ones outliers (from the
// least-squares start it may not: that start is pulled by them) and lands
// where the solve of the outlier-free graph does.
TEST(PlanarRobust, FindsTheWrongClosuresOfAGeneratedWorld) {
  const ManhattanWithWrongClosures world = MakeManhattanWithWrongClosures(5);
  const GeneratedGraph2D& generated = world.generated;
  const std::vector<int>& wrong = world.wrong;
  ASSERT_GT(wrong.size(), 20u);
  const PoseGraph2D& clean = world.clean;
  const std::vector<SE2d> reference = SolveOrDie(clean, Tight()).poses;
  for (const GncStart start : {GncStart::kChordal, GncStart::kTrustedTree}) {
    SCOPED_TRACE(NameOf(start));
    SolveOptions options = Tight();
    options.robust = Robust::kGncTls;
    options.gnc_start = start;
    const PlanarSolveReport report = SolveOrDie(generated.graph, options);
    EXPECT_EQ(report.outlier_edges, wrong);
    EXPECT_NEAR(report.inlier_threshold_squared,
                ChiSquareQuantile(options.inlier_threshold, 3) *
                    report.inlier_scale_factor,
                1e-9 * report.inlier_threshold_squared);
    double largest = 0;
    for (size_t v = 0; v < reference.size(); ++v)
      largest = std::max(
          largest,
          (report.poses[v].translation() - reference[v].translation()).norm());
    EXPECT_LT(largest, 1e-4);
  }
  // Without GNC the wrong closures pull the solution metres away.
  const PlanarSolveReport plain = SolveOrDie(generated.graph, Tight());
  double largest = 0;
  for (size_t v = 0; v < reference.size(); ++v)
    largest = std::max(
        largest,
        (plain.poses[v].translation() - reference[v].translation()).norm());
  EXPECT_GT(largest, 1.0);
}

// The same world with every information matrix × k, k in 0.01 … 100: the
// same edges rejected, the start's scales × k; and without the wrong
// closures, nothing rejected and the plain solve's χ².
TEST(PlanarRobust, InformationOfAnyScaleRejectsTheSameEdges) {
  const ManhattanWithWrongClosures world = MakeManhattanWithWrongClosures(6);
  const GeneratedGraph2D& generated = world.generated;
  const std::vector<int>& wrong = world.wrong;
  const PoseGraph2D& clean = world.clean;
  SolveOptions options = Tight();
  options.robust = Robust::kGncTls;
  const PlanarSolveReport one = SolveOrDie(generated.graph, options);
  EXPECT_EQ(one.outlier_edges, wrong);
  for (const double k : {1e-2, 1e-1, 10.0, 1e2}) {
    SCOPED_TRACE("information x " + std::to_string(k));
    PoseGraph2D scaled, scaled_clean;
    ASSERT_TRUE(ScaleInformation(generated.graph, k, &scaled).ok());
    ASSERT_TRUE(ScaleInformation(clean, k, &scaled_clean).ok());
    const PlanarSolveReport report = SolveOrDie(scaled, options);
    EXPECT_EQ(report.outlier_edges, wrong);
    EXPECT_NEAR(report.inlier_rotation_scale / k, one.inlier_rotation_scale,
                1e-9 * one.inlier_rotation_scale);
    const PlanarSolveReport plain = SolveOrDie(scaled_clean, Tight());
    const PlanarSolveReport robust = SolveOrDie(scaled_clean, options);
    EXPECT_TRUE(robust.outlier_edges.empty());
    EXPECT_NEAR(robust.g2o_chi2_final, plain.g2o_chi2_final,
                1e-9 * plain.g2o_chi2_final);
  }
}

TEST(PlanarRobust, RejectsNothingOnACleanGraphAndMapsTheJointStart) {
  const PlanarTestGraph test = MakeLoop(12, 3, 0.01, 0.01);
  // (The loop's ids are not consecutive: no odometry to trust, so no
  // trusted tree either.)
  for (const GncStart start : {GncStart::kChordal, GncStart::kLeastSquares}) {
    SolveOptions options = Tight();
    options.robust = Robust::kGncGm;
    options.gnc_start = start;
    const PlanarSolveReport report = SolveOrDie(test.graph, options);
    EXPECT_TRUE(report.outlier_edges.empty()) << NameOf(start);
    EXPECT_GT(report.gnc_iterations, 0);
  }
  SolveOptions options;
  options.gnc_start = GncStart::kJointChordal;
  EXPECT_EQ(PlanarOptions(options).gnc_start, GncStart::kChordal);
  // Robust solves take no loss, as in 3-D; a loss alone is fine.
  options = SolveOptions();
  options.robust = Robust::kGncTls;
  options.loss = Loss::kCauchy;
  PlanarSolveReport report;
  EXPECT_EQ(SolvePlanar(test.graph, options, &report).code(),
            StatusCode::kInvalidArgument);
  options.robust = Robust::kNone;
  EXPECT_TRUE(SolveOrDie(test.graph, options).usable);
}

TEST(PlanarSolve, InitFileOnAnEdgeOnlyGraphIsRefused) {
  PoseGraph2DBuilder builder("edges.g2o");
  builder.ImplyMissingVertices();
  builder.AddEdge(1, 2, SE2d(0.1, {1, 0}), Matrix3d::Identity());
  builder.AddEdge(2, 3, SE2d(0.1, {1, 0}), Matrix3d::Identity());
  PoseGraph2D graph;
  ASSERT_TRUE(builder.Build(&graph).ok());
  SolveOptions options;
  options.init = Initialization::kFile;
  PlanarSolveReport report;
  const Status status = SolvePlanar(graph, options, &report);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_EQ(status.message(),
            "edges.g2o: no vertex lines (3 vertices implied by the edges): "
            "init file has no poses to start from");
  EXPECT_EQ(status.suggested_option(), "init=chordal");
  // Odometry and chordal make their own start.
  for (const Initialization init :
       {Initialization::kOdometry, Initialization::kChordal}) {
    options.init = init;
    EXPECT_TRUE(SolveOrDie(graph, options).usable) << NameOf(init);
  }
}

TEST(PlanarSolve, RefusesInformationTheObjectiveCannotUse) {
  PoseGraph2DBuilder builder("made.g2o");
  for (int k = 0; k < 3; ++k) builder.AddVertex(k, SE2d());
  builder.AddEdge(0, 1, SE2d(0, {1, 0}), Matrix3d::Identity(), 7);
  builder.AddEdge(1, 2, SE2d(0, {1, 0}), NotPositiveDefinite(), 8);
  PoseGraph2D graph;
  ASSERT_TRUE(builder.Build(&graph).ok());
  PlanarSolveReport report;
  Status status = SolvePlanar(graph, SolveOptions(), &report);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(status.message(), HasSubstr("made.g2o:8: "));
  EXPECT_EQ(status.suggested_option(), "information_fix=clamp");
  SolveOptions options;
  options.information_fix = InformationFix::kClamp;
  report = SolveOrDie(graph, options);
  EXPECT_EQ(report.information_clamped, 1);
  options = SolveOptions();
  options.objective = Objective::kChordal;
  report = SolveOrDie(graph, options);
  EXPECT_EQ(report.information_clamped, 0);
}

// ----------------------------------------------------- the 3-D side of it

TEST(SpatialSolveDimension, RefusesPlanarObjectiveAndParametrizations) {
  PoseGraphBuilder builder("cube");
  builder.AddVertex(0, SE3d());
  builder.AddVertex(1, SE3d(Eigen::Quaterniond::Identity(), {1, 0, 0}));
  builder.AddEdge(0, 1, SE3d(Eigen::Quaterniond::Identity(), {1, 0, 0}),
                  Matrix6d::Identity());
  PoseGraph graph;
  ASSERT_TRUE(builder.Build(&graph).ok());
  SolveOptions options;
  options.objective = Objective::kSe2Log;
  SolveReport report;
  Status status = Solve(graph, options, &report);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(status.message(),
            "objective se2log is for planar graphs; 3-D graphs take se3log, "
            "so3r3log, g2o or chordal");
  for (const PoseParametrization p :
       {PoseParametrization::kSe2, PoseParametrization::kSe2Left,
        PoseParametrization::kAngleR2}) {
    options = SolveOptions();
    options.parametrization = p;
    status = Solve(graph, options, &report);
    EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
    EXPECT_EQ(status.message(),
              "parametrization " + std::string(NameOf(p)) +
                  " is for planar graphs; 3-D graphs take se3, se3_left, "
                  "so3xr3 or quaternion");
  }
}

TEST(SpatialSolveDimension, EdgeOnlyGraphSolvesFromChordal) {
  std::mt19937_64 rng(17);
  const int n = 12;
  std::vector<SE3d> truth;
  for (int k = 0; k < n; ++k) truth.push_back(testing::RandomPose(&rng));
  PoseGraphBuilder builder("edges3d.g2o");
  builder.ImplyMissingVertices();
  for (int k = 0; k < n; ++k) {
    for (const int j : {(k + 1) % n, (k + 4) % n}) {
      Matrix6d information = Matrix6d::Identity();
      information.bottomRightCorner<3, 3>() *= 50;
      builder.AddEdge(10 * k, 10 * j, truth[k].Inverse() * truth[j],
                      information);
    }
  }
  PoseGraph graph;
  ASSERT_TRUE(builder.Build(&graph).ok());
  ASSERT_EQ(graph.implied_vertices(), n);
  SolveOptions options;
  options.init = Initialization::kFile;
  SolveReport report;
  const Status status = Solve(graph, options, &report);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(status.message(),
              HasSubstr("edges3d.g2o: no vertex lines (12 vertices implied "
                        "by the edges)"));
  EXPECT_EQ(status.suggested_option(), "init=chordal");
  ASSERT_TRUE(Solve(graph, SolveOptions(), &report).ok());
  ASSERT_TRUE(report.usable) << report.message;
  EXPECT_LT(report.final_cost, 1e-16);
  for (int k = 0; k < n; ++k) {
    // Implied in id order (10 k), the anchor (id 0) at the identity.
    const SE3d expected = truth[0].Inverse() * truth[k];
    EXPECT_LT((report.poses[k].Matrix() - expected.Matrix()).norm(), 1e-8) << k;
  }
}

}  // namespace
}  // namespace liegraph
