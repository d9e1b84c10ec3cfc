// Tests of solver/certificate.h and its matrices: M against the SE-Sync
// objective, Λ against central differences of an objective written over
// raw matrices, S annihilating a solved X, and the verdicts: certified at
// the optimum of generated graphs (3-D and planar), with λ_min checked
// against a dense eigen-decomposition of the translation-reduced Q − Λ;
// not certified at a winding local minimum and a saddle, with the
// negative eigenvalue and its direction matching the dense ones.
#include "liegraph/solver/certificate.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "liegraph/core/pose_graph_builder.h"
#include "liegraph/datasets/generate.h"
#include "liegraph/solver/internal/certificate_matrices.h"
#include "liegraph/solver/metrics.h"
#include "liegraph/solver/planar.h"
#include "liegraph/solver/solve.h"
#include "liegraph/tests/support/graph_test_support.h"
#include "liegraph/tests/support/lie_test_support.h"

namespace liegraph {
namespace {

constexpr double kPi = 3.14159265358979323846;

using internal::ChordalProblem;
using internal::ChordalProblemOf;
using internal::StackPoses;

GeneratedGraph SmallSphere(uint64_t seed, double translation_sigma = 0.05) {
  GenerateOptions options;
  options.shape = GeneratorShape::kSphere;
  options.rings = 8;
  options.per_ring = 10;
  options.seed = seed;
  options.translation_sigma = translation_sigma;
  GeneratedGraph generated;
  EXPECT_TRUE(Generate(options, &generated).ok());
  return generated;
}

GeneratedGraph2D SmallManhattan(uint64_t seed) {
  GenerateOptions options;
  options.shape = GeneratorShape::kManhattan;
  options.poses = 150;
  options.seed = seed;
  GeneratedGraph2D generated;
  EXPECT_TRUE(GeneratePlanar(options, &generated).ok());
  return generated;
}

// Q − Λ, dense: S with the first translation held, its translations
// eliminated (the Schur complement). For graphs of one component.
Eigen::MatrixXd DenseReducedCertificate(const ChordalProblem& problem,
                                        const Eigen::MatrixXd& X) {
  const int n = problem.num_poses;
  const int d = problem.dimension;
  const internal::CertificateMatrix M = internal::DataMatrix(problem);
  const Eigen::MatrixXd S = Eigen::MatrixXd(internal::CertificateMatrixOf(
      M, internal::LagrangeMultipliers(M, X, d), n, d));
  const int t = n - 1;
  const Eigen::MatrixXd A = S.block(1, 1, t, t);
  const Eigen::MatrixXd B = S.block(1, n, t, d * n);
  const Eigen::MatrixXd C = S.block(n, n, d * n, d * n);
  const Eigen::MatrixXd Q = C - B.transpose() * A.llt().solve(B);
  return 0.5 * (Q + Q.transpose());
}

double DenseMinEigenvalue(const Eigen::MatrixXd& symmetric) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(symmetric,
                                                        Eigen::EigenvaluesOnly)
      .eigenvalues()(0);
}

TEST(DataMatrix, GivesTheSeSyncObjectiveAtRandomPoses) {
  std::mt19937 rng(5);
  const PoseGraph graph = SmallSphere(2).graph;
  std::vector<SE3d> poses;
  for (int i = 0; i < graph.num_vertices(); ++i)
    poses.push_back(testing::RandomPose(&rng, 1.0, 3.0));
  const ChordalProblem problem = ChordalProblemOf(graph);
  const Eigen::MatrixXd X = StackPoses(poses);
  const internal::CertificateMatrix M = internal::DataMatrix(problem);
  const double expected = ChordalObjective(graph, poses);
  EXPECT_NEAR((X * M * X.transpose()).trace(), expected, 1e-11 * expected);
  EXPECT_NEAR(internal::ObjectiveOfStack(problem, X), expected,
              1e-13 * expected);

  const PoseGraph2D planar = SmallManhattan(3).graph;
  std::vector<SE2d> planar_poses;
  std::uniform_real_distribution<double> uniform(-kPi, kPi);
  for (int i = 0; i < planar.num_vertices(); ++i)
    planar_poses.emplace_back(uniform(rng),
                              Eigen::Vector2d(uniform(rng), uniform(rng)));
  const Eigen::MatrixXd X2 = StackPoses(planar_poses);
  const internal::CertificateMatrix M2 =
      internal::DataMatrix(ChordalProblemOf(planar));
  const double expected2 = ChordalObjective(planar, planar_poses);
  EXPECT_NEAR((X2 * M2 * X2.transpose()).trace(), expected2, 1e-11 * expected2);
}

TEST(DataMatrix, IsSymmetricSemidefiniteAndBlindToACommonShift) {
  const ChordalProblem problem = ChordalProblemOf(SmallSphere(4).graph);
  const Eigen::MatrixXd M = Eigen::MatrixXd(internal::DataMatrix(problem));
  const double scale = M.diagonal().maxCoeff();
  // Symmetric up to the order the triplets were summed in.
  EXPECT_LT((M - M.transpose()).norm(), 1e-14 * M.norm());
  EXPECT_GT(DenseMinEigenvalue(M), -1e-12 * scale);
  // Moving every translation by the same vector changes nothing.
  Eigen::VectorXd shift = Eigen::VectorXd::Zero(M.rows());
  shift.head(problem.num_poses).setOnes();
  EXPECT_LT((M * shift).norm(), 1e-12 * scale);
}

// Λ_i = sym(R_iᵀ G_i)/2, G_i the Euclidean gradient of f in R_i's entries.
TEST(LagrangeMultipliers, MatchCentralDifferencesOfTheObjective) {
  std::mt19937 rng(9);
  const PoseGraph graph = SmallSphere(6).graph;
  std::vector<SE3d> poses;
  for (int i = 0; i < graph.num_vertices(); ++i)
    poses.push_back(testing::RandomPose(&rng, 0.5, 2.0));
  const ChordalProblem problem = ChordalProblemOf(graph);
  const Eigen::MatrixXd X = StackPoses(poses);
  const Eigen::MatrixXd lambda = internal::LagrangeMultipliers(
      internal::DataMatrix(problem), X, problem.dimension);
  const int n = problem.num_poses;
  for (const int i : {0, 7, n - 1}) {
    Eigen::Matrix3d G;
    const double h = 1e-6;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        Eigen::MatrixXd plus = X, minus = X;
        plus(r, n + 3 * i + c) += h;
        minus(r, n + 3 * i + c) -= h;
        G(r, c) = (internal::ObjectiveOfStack(problem, plus) -
                   internal::ObjectiveOfStack(problem, minus)) /
                  (2 * h);
      }
    const Eigen::Matrix3d Ri = X.middleCols(n + 3 * i, 3);
    const Eigen::Matrix3d B = Ri.transpose() * G / 2;
    const Eigen::Matrix3d expected = (B + B.transpose()) / 2;
    EXPECT_LT((lambda.middleCols(3 * i, 3) - expected).norm(),
              1e-6 * (1 + expected.norm()))
        << "vertex " << i;
  }
}

SolveReport SolveChordal(const PoseGraph& graph) {
  SolveOptions options;
  options.objective = Objective::kChordal;
  options.max_iterations = 200;
  SolveReport report;
  EXPECT_TRUE(Solve(graph, options, &report).ok());
  return report;
}

TEST(CertificateMatrix, AnnihilatesTheSolvedPoses) {
  const PoseGraph graph = SmallSphere(7).graph;
  const SolveReport report = SolveChordal(graph);
  const ChordalProblem problem = ChordalProblemOf(graph);
  const Eigen::MatrixXd X = StackPoses(report.poses);
  const internal::CertificateMatrix M = internal::DataMatrix(problem);
  const internal::CertificateMatrix S = internal::CertificateMatrixOf(
      M, internal::LagrangeMultipliers(M, X, 3), problem.num_poses, 3);
  // S Xᵀ vanishes at a critical point (X M = X Λ); elsewhere it is of the
  // size of M Xᵀ.
  const double scale =
      (Eigen::MatrixXd(M) * X.transpose()).norm() + Eigen::MatrixXd(M).norm();
  EXPECT_LT((S * X.transpose()).norm(), 1e-6 * scale);
}

TEST(CertifyChordal, CertifiesTheOptimumOfAGeneratedSphere) {
  // Low and high translation noise.
  for (const double sigma : {0.05, 1.0}) {
    const PoseGraph graph = SmallSphere(11, sigma).graph;
    const SolveReport report = SolveChordal(graph);
    Certificate certificate;
    ASSERT_TRUE(
        CertifyChordal(graph, report.poses, CertifyOptions(), &certificate)
            .ok());
    EXPECT_TRUE(certificate.certified) << "sigma " << sigma;
    EXPECT_NEAR(certificate.objective, report.chordal_final,
                1e-12 * report.chordal_final);
    // The bound is weak duality's, tr Λ − η n d, with tr Λ = f at the
    // optimum.
    const double nd = 3.0 * graph.num_vertices();
    EXPECT_NEAR(certificate.lower_bound,
                certificate.dual_value - nd * certificate.eta,
                1e-12 * certificate.objective);
    EXPECT_NEAR(certificate.dual_value, certificate.objective,
                1e-8 * certificate.objective);
    EXPECT_LE(certificate.relative_suboptimality_bound, 1e-6);
    EXPECT_EQ(certificate.factorizations, 1);
    // The dense reduced certificate agrees: λ_min ≥ −η.
    const double dense_min = DenseMinEigenvalue(DenseReducedCertificate(
        ChordalProblemOf(graph), StackPoses(report.poses)));
    EXPECT_GE(dense_min, -certificate.eta);
    EXPECT_LT(dense_min, 1e-6);  // the gauge's null vectors
  }
}

TEST(CertifyChordal, CertifiesTheOptimumOfAGeneratedPlanarGraph) {
  const PoseGraph2D graph = SmallManhattan(12).graph;
  SolveOptions options;
  options.objective = Objective::kChordal;
  PlanarSolveReport report;
  ASSERT_TRUE(SolvePlanar(graph, options, &report).ok());
  Certificate certificate;
  ASSERT_TRUE(
      CertifyChordal(graph, report.poses, CertifyOptions(), &certificate).ok());
  EXPECT_TRUE(certificate.certified);
  EXPECT_NEAR(certificate.objective, report.chordal_final,
              1e-12 * report.chordal_final);
  const double dense_min = DenseMinEigenvalue(DenseReducedCertificate(
      ChordalProblemOf(graph), StackPoses(report.poses)));
  EXPECT_GE(dense_min, -certificate.eta);
}

// A noise-free graph at its true poses: f is rounding, 0 up to it; the
// certificate says so in absolute terms.
TEST(CertifyChordal, CertifiesANoiseFreeGraphAtItsTruePoses) {
  const PoseGraph truth = SmallSphere(16).ground_truth;
  Certificate certificate;
  ASSERT_TRUE(
      CertifyChordal(truth, truth.poses(), CertifyOptions(), &certificate)
          .ok());
  EXPECT_LT(certificate.objective, 1e-20);
  EXPECT_TRUE(certificate.certified);
  EXPECT_LE(certificate.suboptimality_bound, certificate.objective);
  EXPECT_GE(certificate.lower_bound, 0);
}

using testing::WindingCycle;

void ExpectNegativeCurvatureLikeDense(const ChordalProblem& problem,
                                      const Eigen::MatrixXd& X,
                                      const Certificate& certificate) {
  const Eigen::MatrixXd reduced = DenseReducedCertificate(problem, X);
  const double dense_min = DenseMinEigenvalue(reduced);
  ASSERT_LT(dense_min, -1e-3);
  EXPECT_FALSE(certificate.certified);
  ASSERT_TRUE(certificate.min_eigenvalue_exact);
  EXPECT_NEAR(certificate.min_eigenvalue, dense_min, 1e-8 * -dense_min);
  ASSERT_EQ(certificate.negative_curvature_direction.size(),
            static_cast<size_t>(reduced.rows()));
  const Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(
      certificate.negative_curvature_direction.data(), reduced.rows());
  EXPECT_NEAR(v.norm(), 1.0, 1e-9);
  EXPECT_NEAR(v.dot(reduced * v), dense_min, 1e-8 * -dense_min);
  // Weak duality still holds: the bound is below the optimum, 0.
  EXPECT_LE(certificate.lower_bound, 1e-12);
  EXPECT_GT(certificate.relative_suboptimality_bound, 0.5);
}

TEST(CertifyChordal, RefusesAWindingCriticalPoint) {
  const PoseGraph graph = WindingCycle(8);
  const std::vector<SE3d> poses = graph.poses();
  Certificate certificate;
  ASSERT_TRUE(
      CertifyChordal(graph, poses, CertifyOptions(), &certificate).ok());
  const double kappa = ChordalWeightsOf(Matrix6d::Identity()).kappa;
  EXPECT_NEAR(certificate.objective,
              8 * 8 * kappa * std::pow(std::sin(kPi / 8), 2), 1e-12);
  // Critical: the dual value equals the objective.
  EXPECT_NEAR(certificate.dual_value, certificate.objective, 1e-12);
  ExpectNegativeCurvatureLikeDense(ChordalProblemOf(graph), StackPoses(poses),
                                   certificate);
}

TEST(CertifyChordal, RefusesAWindingLocalMinimumOfAPlanarCycle) {
  // In SO(2) the winding of an 8-cycle is a strict local minimum.
  const int n = 8;
  PoseGraph2DBuilder builder("winding");
  for (int k = 0; k < n; ++k)
    builder.AddVertex(k, SE2d(2 * kPi * k / n, Eigen::Vector2d::Zero()));
  for (int k = 0; k < n; ++k)
    builder.AddEdge(k, (k + 1) % n, SE2d(), Eigen::Matrix3d::Identity(), 0);
  PoseGraph2D graph;
  ASSERT_TRUE(builder.Build(&graph).ok());
  Certificate certificate;
  ASSERT_TRUE(
      CertifyChordal(graph, graph.poses(), CertifyOptions(), &certificate)
          .ok());
  ExpectNegativeCurvatureLikeDense(ChordalProblemOf(graph),
                                   StackPoses(graph.poses()), certificate);
}

// The winding local minimum of a planar 8-cycle whose measured steps go
// round a regular polygon (so the translations fit exactly), with
// translation weight τ and rotation weight κ: f = 8 κ ‖I − R(π/4)‖²_F
// = 64 κ sin²(π/8) is κ's alone, while M's largest diagonal entries are τ's.
PoseGraph2D WindingPolygon(double tau, double kappa) {
  const int n = 8;
  PoseGraph2DBuilder builder("winding polygon");
  Eigen::Vector2d t = Eigen::Vector2d::Zero();
  const Eigen::Vector2d step(1, 0);
  for (int k = 0; k < n; ++k) {
    const SE2d pose(2 * kPi * k / n, t);
    builder.AddVertex(k, pose);
    t += pose.RotationMatrix() * step;
  }
  const Eigen::Matrix3d information =
      Eigen::Vector3d(tau, tau, kappa).asDiagonal();
  for (int k = 0; k < n; ++k)
    builder.AddEdge(k, (k + 1) % n, SE2d(0, step), information, 0);
  PoseGraph2D graph;
  EXPECT_TRUE(builder.Build(&graph).ok());
  return graph;
}

// Issue "A certificate is never vacuous": with κ ≪ τ the objective is far
// below n d · 1e-12 · M's largest diagonal entry, which once counted as
// rounding and certified a local minimum with a relative bound of 1. Its
// λ_min(Q − Λ) is κ's size, far above the rounding of Q.
TEST(CertifyChordal, RefusesALocalMinimumWhoseRotationsWeighFarLess) {
  for (const double kappa : {1.0, 1e-6}) {
    SCOPED_TRACE(kappa);
    const PoseGraph2D graph = WindingPolygon(1e6, kappa);
    const ChordalProblem problem = ChordalProblemOf(graph);
    const Eigen::MatrixXd X = StackPoses(graph.poses());
    const double dense_min =
        DenseMinEigenvalue(DenseReducedCertificate(problem, X));
    ASSERT_LT(dense_min, -0.1 * kappa);
    Certificate certificate;
    ASSERT_TRUE(
        CertifyChordal(graph, graph.poses(), CertifyOptions(), &certificate)
            .ok());
    EXPECT_NEAR(certificate.objective,
                64 * kappa * std::pow(std::sin(kPi / 8), 2), 1e-9 * kappa);
    EXPECT_FALSE(certificate.certified);
    EXPECT_EQ(certificate.verdict, CertificateVerdict::kNegativeCurvature);
    EXPECT_GT(certificate.relative_suboptimality_bound,
              CertifyOptions().relative_tolerance);
    EXPECT_LT(certificate.objective_resolution, 1e-9 * certificate.objective);
    // Both eigenvalues carry the rounding of a Schur complement of entries
    // of τ's size (about 1e-11 here).
    ASSERT_TRUE(certificate.min_eigenvalue_exact);
    EXPECT_NEAR(certificate.min_eigenvalue, dense_min, 1e-4 * -dense_min);
  }
}

// The graph: 15 poses on a random planar walk, 14 odometry edges
// and 7 closures, translations measured exactly and rotations with 0.3 rad
// of noise, information diag(1e6, 1e6, 1e-6): the objective is κ's, tiny
// beside M's τ-sized entries. From the file's poses scattered at random,
// the chordal solve ends at different critical points; no certificate may
// have a bound above the tolerance, each certified bound must hold against
// every f found, and each certified point must be second-order critical by
// a dense eigen-decomposition.
PoseGraph2D TinyKappaGraph(uint64_t start_seed) {
  std::mt19937 walk(21);
  std::normal_distribution<double> turn(0, 0.6), noise(0, 0.3);
  std::mt19937 scatter(start_seed);
  std::normal_distribution<double> offset(0, 2);
  const int n = 15;
  std::vector<SE2d> truth(1);
  for (int k = 1; k < n; ++k)
    truth.push_back(truth.back() * SE2d(turn(walk), Eigen::Vector2d(1, 0)));
  std::vector<std::pair<int, int>> edges;
  for (int k = 0; k + 1 < n; ++k) edges.push_back({k, k + 1});
  std::uniform_int_distribution<int> vertex(0, n - 1);
  while (edges.size() < 21) {
    int i = vertex(walk), j = vertex(walk);
    if (i > j) std::swap(i, j);
    if (j - i > 1 && std::find(edges.begin(), edges.end(),
                               std::make_pair(i, j)) == edges.end())
      edges.push_back({i, j});
  }
  PoseGraph2DBuilder builder("tiny kappa");
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector2d moved =
        truth[k].translation() +
        Eigen::Vector2d(offset(scatter), offset(scatter));
    builder.AddVertex(
        k, k == 0 ? truth[k] : SE2d(truth[k].angle() + offset(scatter), moved));
  }
  const Eigen::Matrix3d information =
      Eigen::Vector3d(1e6, 1e6, 1e-6).asDiagonal();
  for (const auto& [i, j] : edges) {
    const SE2d exact = truth[i].Inverse() * truth[j];
    builder.AddEdge(i, j,
                    SE2d(exact.angle() + noise(walk), exact.translation()),
                    information, 0);
  }
  builder.Fix(0);
  PoseGraph2D graph;
  EXPECT_TRUE(builder.Build(&graph).ok());
  return graph;
}

TEST(SolveCertify, NoCertificateOfATinyKappaGraphIsVacuous) {
  SolveOptions options;
  options.objective = Objective::kChordal;
  options.init = Initialization::kFile;
  options.certify = true;
  std::vector<PlanarSolveReport> reports;
  std::vector<ChordalProblem> problems;
  double best = std::numeric_limits<double>::infinity();
  for (const uint64_t start : {101, 102, 103, 104}) {
    const PoseGraph2D graph = TinyKappaGraph(start);
    PlanarSolveReport report;
    ASSERT_TRUE(SolvePlanar(graph, options, &report).ok());
    ASSERT_TRUE(report.certificate.has_value());
    best = std::min(best, report.certificate->objective);
    problems.push_back(ChordalProblemOf(graph));
    reports.push_back(std::move(report));
  }
  for (size_t k = 0; k < reports.size(); ++k) {
    SCOPED_TRACE(k);
    const Certificate& c = *reports[k].certificate;
    EXPECT_EQ(c.certified,
              c.relative_suboptimality_bound <= options.certify_tolerance);
    EXPECT_EQ(c.certified, c.verdict == CertificateVerdict::kCertified);
    EXPECT_LE(c.lower_bound, best + 1e-12 * best);
    if (!c.certified) continue;
    EXPECT_LE(c.objective, best * (1 + options.certify_tolerance));
    const double dense_min = DenseMinEigenvalue(
        DenseReducedCertificate(problems[k], StackPoses(reports[k].poses)));
    EXPECT_GE(dense_min, -c.eta - c.eigenvalue_resolution);
  }
}

// A certified optimum moved off its critical point (every translation by
// up to 6 cm), certified with a loose tolerance (0.2): S + η D still
// factors at that η (λ_min ≥ −η), but f − tr Λ is above the tolerance's
// share, so the proved bound misses it: not certified, as not critical.
TEST(CertifyChordal, RefusesAPointThatIsNotCritical) {
  const PoseGraph graph = SmallSphere(17).graph;
  SolveOptions options;
  options.objective = Objective::kChordal;
  SolveReport report;
  ASSERT_TRUE(Solve(graph, options, &report).ok());
  CertifyOptions loose;
  loose.relative_tolerance = 0.2;
  Certificate at_optimum;
  ASSERT_TRUE(CertifyChordal(graph, report.poses, loose, &at_optimum).ok());
  ASSERT_TRUE(at_optimum.certified);
  std::vector<SE3d> moved = report.poses;
  for (size_t v = 1; v < moved.size(); ++v)
    moved[v] = SE3d(
        moved[v].rotation(),
        moved[v].translation() +
            Eigen::Vector3d(0.06 * std::sin(static_cast<double>(v)), 0, 0));
  Certificate certificate;
  ASSERT_TRUE(CertifyChordal(graph, moved, loose, &certificate).ok());
  EXPECT_FALSE(certificate.certified);
  EXPECT_EQ(certificate.verdict, CertificateVerdict::kNotCritical);
  EXPECT_EQ(certificate.factorizations, 1);
  EXPECT_EQ(certificate.min_eigenvalue, -certificate.eta);
  EXPECT_GT(certificate.objective - certificate.dual_value,
            0.5 * loose.relative_tolerance * certificate.objective);
  EXPECT_GT(certificate.relative_suboptimality_bound, loose.relative_tolerance);
  // Weak duality holds whatever the point.
  EXPECT_LE(certificate.lower_bound, at_optimum.objective);
}

// Solve with the chordal objective on a noise-free graph (exact
// measurements): Newton stops when no step can lower f's rounding, and the
// certificate holds within the objective's resolution.
TEST(SolveCertify, CertifiesTheSolveOfANoiseFreeGraph) {
  const PoseGraph truth = SmallSphere(18).ground_truth;
  SolveOptions options;
  options.objective = Objective::kChordal;
  options.certify = true;
  SolveReport report;
  ASSERT_TRUE(Solve(truth, options, &report).ok());
  EXPECT_TRUE(report.chordal_newton);
  EXPECT_EQ(report.termination, "CONVERGENCE") << report.message;
  ASSERT_TRUE(report.certificate.has_value());
  EXPECT_TRUE(report.certificate->certified);
  EXPECT_LE(report.certificate->suboptimality_bound,
            report.certificate->objective_resolution);
  EXPECT_LT(report.certificate->objective,
            report.certificate->objective_resolution);
}

TEST(CertifyChordal, RefusesASaddle) {
  // Two poses, one edge: pose 1 turned by π about x from the measurement,
  // its translation where it is best for that rotation.
  const SE3d measurement(
      Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized())
          .toRotationMatrix(),
      Eigen::Vector3d(1, -2, 0.5));
  const Eigen::Matrix3d turned =
      measurement.RotationMatrix() *
      Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  testing::GraphDraft draft;
  draft.vertices.push_back({0, SE3d()});
  draft.vertices.push_back({1, SE3d(turned, measurement.translation())});
  draft.edges.push_back(testing::MakeEdge(0, 1, measurement));
  const PoseGraph graph = draft.Build();
  Certificate certificate;
  ASSERT_TRUE(
      CertifyChordal(graph, graph.poses(), CertifyOptions(), &certificate)
          .ok());
  ExpectNegativeCurvatureLikeDense(ChordalProblemOf(graph),
                                   StackPoses(graph.poses()), certificate);
}

TEST(CertifyChordal, DoesNotCertifyPosesThatAreNotFinite) {
  const PoseGraph graph = WindingCycle(5);
  std::vector<SE3d> poses = graph.poses();
  poses[2] =
      SE3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(std::nan(""), 0, 0));
  Certificate certificate;
  ASSERT_TRUE(
      CertifyChordal(graph, poses, CertifyOptions(), &certificate).ok());
  EXPECT_FALSE(certificate.certified);
  EXPECT_EQ(certificate.lower_bound, 0);
}

TEST(CertifyChordal, StopsWhenCancelled) {
  const PoseGraph graph = WindingCycle(8);
  CancelFlag cancel(true);
  CertifyOptions options;
  options.cancel = &cancel;
  Certificate certificate;
  // The first factorisation fails (a critical point, not the minimum); the
  // search for the negative eigenvalue is where it stops.
  EXPECT_EQ(CertifyChordal(graph, graph.poses(), options, &certificate).code(),
            StatusCode::kCancelled);
}

TEST(CertifyChordal, RefusesBadArguments) {
  const PoseGraph graph = WindingCycle(5);
  Certificate certificate;
  std::vector<SE3d> poses = graph.poses();
  poses.pop_back();
  EXPECT_EQ(
      CertifyChordal(graph, poses, CertifyOptions(), &certificate).message(),
      "certify: 4 poses for a graph of 5 vertices");
  CertifyOptions options;
  options.relative_tolerance = 0;
  EXPECT_FALSE(
      CertifyChordal(graph, graph.poses(), options, &certificate).ok());
}

TEST(SolveCertify, CertifiesTheChordalStageOfTheDefaultObjective) {
  const PoseGraph graph = SmallSphere(13).graph;
  SolveOptions options;
  options.certify = true;
  SolveReport report;
  ASSERT_TRUE(Solve(graph, options, &report).ok());
  ASSERT_TRUE(report.certificate.has_value());
  EXPECT_EQ(report.certificate_of, "chordal_stage");
  EXPECT_TRUE(report.certificate->certified);
  EXPECT_GT(report.chordal_stage_iterations, 0);
  // The final se3log solve started from the certified chordal optimum and
  // ends at the se3log optimum the plain solve reaches.
  SolveReport plain;
  options.certify = false;
  ASSERT_TRUE(Solve(graph, options, &plain).ok());
  EXPECT_FALSE(plain.certificate.has_value());
  EXPECT_NEAR(report.final_cost, plain.final_cost, 1e-8 * plain.final_cost);
  // The certificate's objective is the chordal stage's, not the final one's.
  EXPECT_LT(report.certificate->objective, report.chordal_final);
}

TEST(SolveCertify, CertifiesTheSolutionOfTheChordalObjective) {
  const PoseGraph graph = SmallSphere(14).graph;
  SolveOptions options;
  options.certify = true;
  options.objective = Objective::kChordal;
  SolveReport report;
  ASSERT_TRUE(Solve(graph, options, &report).ok());
  ASSERT_TRUE(report.certificate.has_value());
  EXPECT_EQ(report.certificate_of, "solution");
  EXPECT_TRUE(report.certificate->certified);
  EXPECT_NEAR(report.certificate->objective, report.chordal_final,
              1e-12 * report.chordal_final);
  EXPECT_EQ(report.chordal_stage_iterations, 0);
}

TEST(SolveCertify, RefusesRobustSolvesAndBadTolerances) {
  const PoseGraph graph = SmallSphere(15).graph;
  SolveOptions options;
  options.certify = true;
  options.robust = Robust::kGncTls;
  SolveReport report;
  EXPECT_EQ(Solve(graph, options, &report).message(),
            "certify needs robust none: the certificate is for the "
            "least-squares SE-Sync objective over every edge");
  options.robust = Robust::kNone;
  options.certify_tolerance = 1;
  EXPECT_EQ(Solve(graph, options, &report).message(),
            "certify_tolerance must be in (0, 1) (got 1)");
  options.certify_tolerance = 1e-6;
  options.objective = Objective::kChordal;
  options.loss = Loss::kHuber;
  EXPECT_EQ(Solve(graph, options, &report).message(),
            "certify needs loss none with objective chordal: the certificate "
            "is for the least-squares SE-Sync objective");
  // With another objective the loss is the final solve's; the chordal stage
  // runs without it, and is certified.
  options.objective = Objective::kSe3Log;
  ASSERT_TRUE(Solve(graph, options, &report).ok());
  ASSERT_TRUE(report.certificate.has_value());
  EXPECT_TRUE(report.certificate->certified);
}

}  // namespace
}  // namespace liegraph
