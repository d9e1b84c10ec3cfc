// Tests of solver/staircase.h: the lifted objective's gradient and exact
// Hessian at rank r > d against central differences of f along the
// retraction (3-D and planar); the lift along the certificate's direction
// descends with curvature λ_min (the translations' completion included);
// the rounding of a rotated, reflected rank-r embedding gives back the
// objective and proper rotations; the staircase takes a 3-D winding
// critical point and a planar winding local minimum (with translations) to
// the certified global optimum, holding the gauge vertex; through Solve()
// (SolveOptions::staircase on and off); bad arguments and cancel.
#include "liegraph/solver/staircase.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <atomic>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "liegraph/core/pose_graph_builder.h"
#include "liegraph/datasets/generate.h"
#include "liegraph/manifold/stiefel.h"
#include "liegraph/solver/certificate.h"
#include "liegraph/solver/internal/certificate_matrices.h"
#include "liegraph/solver/planar.h"
#include "liegraph/solver/solve.h"
#include "liegraph/tests/support/graph_test_support.h"

namespace liegraph {
namespace {

constexpr double kPi = 3.14159265358979323846;

using Eigen::MatrixXd;
using Eigen::VectorXd;
using internal::ChordalProblem;
using internal::ChordalProblemOf;
using internal::StackPoses;

using testing::WindingCycle;

// A planar 8-cycle whose edges step forward without turning, the poses
// winding once around a circle: rotation weight 100 against translation
// weight 1 keeps the winding a local minimum.
PoseGraph2D PlanarWindingCycle() {
  const int n = 8;
  PoseGraph2DBuilder builder("winding");
  for (int k = 0; k < n; ++k) {
    const double angle = 2 * kPi * k / n;
    builder.AddVertex(
        k, SE2d(angle, Eigen::Vector2d(std::cos(angle), std::sin(angle))));
  }
  const Eigen::Matrix3d information = Eigen::Vector3d(1, 1, 100).asDiagonal();
  // Unequal steps, so that no symmetry zeroes the translations of the
  // certificate's direction.
  for (int k = 0; k < n; ++k)
    builder.AddEdge(k, (k + 1) % n,
                    SE2d(0.0, Eigen::Vector2d(1 + 0.2 * k, 0.1 * k)),
                    information, 0);
  PoseGraph2D graph;
  EXPECT_TRUE(builder.Build(&graph).ok());
  return graph;
}

PoseGraph SmallGrid(uint64_t seed) {
  GenerateOptions options;
  options.shape = GeneratorShape::kGrid;
  options.poses = 8;
  options.seed = seed;
  GeneratedGraph generated;
  EXPECT_TRUE(Generate(options, &generated).ok());
  return generated.graph;
}

// A random stack of rank r over the problem's poses: translations and
// Stiefel blocks.
MatrixXd RandomStack(const ChordalProblem& problem, int r, std::mt19937* rng) {
  std::normal_distribution<double> normal;
  const int n = problem.num_poses;
  const int d = problem.dimension;
  MatrixXd X(r, n * (1 + d));
  for (int k = 0; k < X.size(); ++k) X.data()[k] = normal(*rng);
  for (int v = 0; v < n; ++v)
    X.middleCols(n + d * v, d) = stiefel::Project(X.middleCols(n + d * v, d));
  return X;
}

void ExpectDerivativesLikeCentralDifferences(const ChordalProblem& problem,
                                             int r,
                                             const std::vector<int>& held) {
  std::mt19937 rng(7 * r + problem.dimension);
  const MatrixXd X = RandomStack(problem, r, &rng);
  VectorXd g;
  Eigen::SparseMatrix<double> H;
  internal::LiftedGradientAndHessian(problem, held, X, &g, &H);
  const MatrixXd dense = H;
  ASSERT_EQ(g.size(), dense.rows());
  auto f = [&](const VectorXd& step) {
    return internal::ObjectiveOfStack(
        problem, internal::LiftedRetract(problem, held, X, step));
  };
  const int size = static_cast<int>(g.size());
  const double h = 1e-4;
  VectorXd e = VectorXd::Zero(size);
  double scale = dense.cwiseAbs().maxCoeff();
  for (int a = 0; a < size; ++a) {
    e.setZero();
    e(a) = h;
    EXPECT_NEAR(g(a), (f(e) - f(-e)) / (2 * h), 1e-6 * scale) << "entry " << a;
  }
  // Every entry of the Hessian.
  for (int a = 0; a < size; ++a)
    for (int b = a; b < size; ++b) {
      VectorXd pp = VectorXd::Zero(size), pm = pp, mp = pp, mm = pp;
      pp(a) += h, pp(b) += h;
      pm(a) += h, pm(b) -= h;
      mp(a) -= h, mp(b) += h;
      mm(a) -= h, mm(b) -= h;
      const double numeric = (f(pp) - f(pm) - f(mp) + f(mm)) / (4 * h * h);
      EXPECT_NEAR(dense(a, b), numeric, 1e-5 * scale) << a << ", " << b;
      EXPECT_NEAR(dense(a, b), dense(b, a), 1e-12 * scale);
    }
}

TEST(LiftedObjective, DerivativesMatchCentralDifferences3D) {
  const ChordalProblem problem = ChordalProblemOf(SmallGrid(3));
  ASSERT_EQ(problem.terms[0].i + problem.terms[0].j, 1);  // an edge 0–1
  for (const int r : {3, 4, 5}) {
    ExpectDerivativesLikeCentralDifferences(problem, r, {});
    // Held vertices, a term with both ends held among them.
    ExpectDerivativesLikeCentralDifferences(problem, r, {0, 1});
  }
}

TEST(LiftedObjective, DerivativesMatchCentralDifferencesPlanar) {
  const ChordalProblem problem = ChordalProblemOf(PlanarWindingCycle());
  for (const int r : {2, 3, 4}) {
    ExpectDerivativesLikeCentralDifferences(problem, r, {});
    ExpectDerivativesLikeCentralDifferences(problem, r, {5});
  }
}

// The planar winding cycle at its local minimum (LM from the winding).
std::vector<SE2d> PlanarLocalMinimum(const PoseGraph2D& graph) {
  SolveOptions options;
  options.objective = Objective::kChordal;
  options.init = Initialization::kFile;
  options.function_tolerance = 1e-16;
  options.gradient_tolerance = 0;
  options.parameter_tolerance = 0;
  options.max_iterations = 500;
  PlanarSolveReport report;
  EXPECT_TRUE(SolvePlanar(graph, options, &report).ok());
  return report.poses;
}

TEST(Lift, DescendsWithTheCurvatureOfTheCertificate) {
  const PoseGraph2D graph = PlanarWindingCycle();
  const std::vector<SE2d> poses = PlanarLocalMinimum(graph);
  Certificate certificate;
  ASSERT_TRUE(
      CertifyChordal(graph, poses, CertifyOptions(), &certificate).ok());
  ASSERT_FALSE(certificate.certified);
  ASSERT_TRUE(certificate.min_eigenvalue_exact);
  ASSERT_LT(certificate.min_eigenvalue, -1e-2);
  const ChordalProblem problem = ChordalProblemOf(graph);
  const MatrixXd X = StackPoses(poses);
  const double f = internal::ObjectiveOfStack(problem, X);
  // Translations complete the direction: some are not 0 here.
  double largest = 0;
  for (const double t : certificate.negative_curvature_translations)
    largest = std::max(largest, std::abs(t));
  EXPECT_GT(largest, 1e-3);
  // f(α) = f + α² λ_min + O(α³) along the unit direction.
  for (const double alpha : {1e-2, 1e-3}) {
    const MatrixXd lifted = internal::LiftStack(X, certificate, 2, alpha);
    ASSERT_EQ(lifted.rows(), 3);
    const double curvature =
        (internal::ObjectiveOfStack(problem, lifted) - f) / (alpha * alpha);
    EXPECT_NEAR(curvature, certificate.min_eigenvalue,
                20 * alpha * std::abs(certificate.min_eigenvalue));
  }
  // Without the translations the same rotations curve less steeply.
  Certificate rotations_only = certificate;
  std::fill(rotations_only.negative_curvature_translations.begin(),
            rotations_only.negative_curvature_translations.end(), 0.0);
  const double alpha = 1e-3;
  const double curvature =
      (internal::ObjectiveOfStack(
           problem, internal::LiftStack(X, rotations_only, 2, alpha)) -
       f) /
      (alpha * alpha);
  EXPECT_GT(curvature, certificate.min_eigenvalue + 1e-3);
}

// A random orthogonal r × r matrix with determinant `sign`.
MatrixXd RandomOrthogonal(int r, double sign, std::mt19937* rng) {
  std::normal_distribution<double> normal;
  MatrixXd A(r, r);
  for (int k = 0; k < A.size(); ++k) A.data()[k] = normal(*rng);
  MatrixXd Q = stiefel::Project(A);
  if (Q.determinant() * sign < 0) Q.col(0) *= -1;
  return Q;
}

void ExpectProperRotations(const MatrixXd& rounded, int n) {
  ASSERT_EQ(rounded.rows(), 3);
  for (int v = 0; v < n; ++v) {
    const MatrixXd R = rounded.middleCols(n + 3 * v, 3);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    EXPECT_LT((R.transpose() * R - MatrixXd::Identity(3, 3)).norm(), 1e-12);
  }
}

// The certified optimum of a small grid's SE-Sync objective, stacked.
MatrixXd SolvedStack(const PoseGraph& graph) {
  SolveOptions options;
  options.objective = Objective::kChordal;
  SolveReport report;
  EXPECT_TRUE(Solve(graph, options, &report).ok());
  return StackPoses(report.poses);
}

TEST(Round, RecoversARotatedReflectedEmbedding) {
  const PoseGraph graph = SmallGrid(5);
  const ChordalProblem problem = ChordalProblemOf(graph);
  const MatrixXd X = SolvedStack(graph);
  const int r = 5;
  std::mt19937 rng(2);
  MatrixXd embedded = MatrixXd::Zero(r, X.cols());
  embedded.topRows(3) = X;
  embedded = RandomOrthogonal(r, -1, &rng) * embedded;
  const double f = internal::ObjectiveOfStack(problem, X);
  // X and −X have the same leading directions and, in 3-D, blocks of
  // opposite determinants: one of the two needs the reflection.
  for (const double sign : {1.0, -1.0}) {
    const MatrixXd rounded = internal::RoundStack(problem, sign * embedded);
    EXPECT_NEAR(internal::ObjectiveOfStack(problem, rounded), f, 1e-9 * f);
    ExpectProperRotations(rounded, problem.num_poses);
  }
}

// Two components, each in its own rotated (one reflected) rank-5 frame:
// one global subspace would mix them; per component nothing is lost.
TEST(Round, RoundsEachComponentInItsOwnFrame) {
  const PoseGraph graph = SmallGrid(5);
  const ChordalProblem one = ChordalProblemOf(graph);
  const MatrixXd X = SolvedStack(graph);
  const int n = one.num_poses;
  ChordalProblem two = one;
  two.num_poses = 2 * n;
  for (internal::ChordalTerm term : one.terms) {
    term.i += n;
    term.j += n;
    two.terms.push_back(term);
  }
  const int r = 5;
  std::mt19937 rng(4);
  const MatrixXd Qa = RandomOrthogonal(r, 1, &rng);
  const MatrixXd Qb = RandomOrthogonal(r, -1, &rng);
  MatrixXd lifted = MatrixXd::Zero(r, 2 * n * 4);
  for (int v = 0; v < n; ++v) {
    lifted.col(v) = Qa.leftCols(3) * X.col(v);
    lifted.col(n + v) = Qb.leftCols(3) * X.col(v);
    lifted.middleCols(2 * n + 3 * v, 3) =
        Qa.leftCols(3) * X.middleCols(n + 3 * v, 3);
    lifted.middleCols(2 * n + 3 * (n + v), 3) =
        Qb.leftCols(3) * X.middleCols(n + 3 * v, 3);
  }
  const double f = 2 * internal::ObjectiveOfStack(one, X);
  ASSERT_NEAR(internal::ObjectiveOfStack(two, lifted), f, 1e-9 * f);
  const MatrixXd rounded = internal::RoundStack(two, lifted);
  EXPECT_NEAR(internal::ObjectiveOfStack(two, rounded), f, 1e-9 * f);
  ExpectProperRotations(rounded, 2 * n);
}

StaircaseOptions DefaultStaircase() { return StaircaseOptions(); }

// Certifies *poses (expecting a refusal), climbs the staircase from them
// into *poses and checks the climb ended at a certified rank; the refused
// certificate.
template <typename Graph, typename Group>
Certificate RefuseThenEscape(const Graph& graph, std::vector<Group>* poses,
                             StaircaseSummary* summary) {
  Certificate refused;
  EXPECT_TRUE(CertifyChordal(graph, *poses, CertifyOptions(), &refused).ok());
  EXPECT_FALSE(refused.certified);
  EXPECT_TRUE(
      EscapeByStaircase(graph, {0}, refused, DefaultStaircase(), poses, summary)
          .ok());
  EXPECT_GT(summary->certified_rank, 0) << summary->message;
  EXPECT_FALSE(summary->steps.empty());
  if (!summary->steps.empty()) {
    EXPECT_TRUE(summary->steps.back().certified);
    EXPECT_EQ(summary->steps.back().rank, summary->certified_rank);
  }
  return refused;
}

TEST(EscapeByStaircase, TakesAWindingCriticalPointToTheOptimum) {
  const PoseGraph graph = WindingCycle(8);
  std::vector<SE3d> poses = graph.poses();
  StaircaseSummary summary;
  RefuseThenEscape(graph, &poses, &summary);
  EXPECT_GE(summary.certified_rank, 4);
  EXPECT_LT(summary.final_objective, 1e-12);
  Certificate certificate;
  ASSERT_TRUE(
      CertifyChordal(graph, poses, CertifyOptions(), &certificate).ok());
  EXPECT_TRUE(certificate.certified);
  EXPECT_LT(certificate.objective, 1e-12);
  // The gauge vertex kept its pose.
  EXPECT_LT(
      (poses[0].RotationMatrix() - graph.poses()[0].RotationMatrix()).norm(),
      1e-12);
  EXPECT_LT((poses[0].translation() - graph.poses()[0].translation()).norm(),
            1e-12);
}

TEST(EscapeByStaircase, TakesAPlanarLocalMinimumToTheCertifiedOptimum) {
  const PoseGraph2D graph = PlanarWindingCycle();
  std::vector<SE2d> poses = PlanarLocalMinimum(graph);
  StaircaseSummary summary;
  const Certificate refused = RefuseThenEscape(graph, &poses, &summary);
  EXPECT_GE(summary.certified_rank, 3);
  EXPECT_LT(summary.final_objective, refused.objective);
  // The optimum: the certified solve from the chordal initialisation.
  SolveOptions options;
  options.objective = Objective::kChordal;
  options.certify = true;
  PlanarSolveReport optimum;
  ASSERT_TRUE(SolvePlanar(graph, options, &optimum).ok());
  ASSERT_TRUE(optimum.certificate && optimum.certificate->certified);
  EXPECT_FALSE(optimum.staircase.has_value());
  EXPECT_NEAR(summary.final_objective, optimum.chordal_final,
              1e-9 * optimum.chordal_final);
  // The relaxation is exact here: its value is the optimum too.
  EXPECT_NEAR(summary.relaxation_objective, optimum.chordal_final,
              1e-8 * optimum.chordal_final);
  // Its certificate's bound is below the optimum, within the tolerance.
  EXPECT_LE(summary.relaxation_lower_bound, optimum.chordal_final);
  EXPECT_GE(summary.relaxation_lower_bound, (1 - 1e-6) * optimum.chordal_final);
  Certificate certificate;
  ASSERT_TRUE(
      CertifyChordal(graph, poses, CertifyOptions(), &certificate).ok());
  EXPECT_TRUE(certificate.certified);
}

TEST(EscapeByStaircase, RunsFromSolveWhenTheCertificateRefuses) {
  const PoseGraph graph = WindingCycle(8);
  SolveOptions options;
  options.objective = Objective::kChordal;
  options.init = Initialization::kFile;
  options.certify = true;
  SolveReport report;
  ASSERT_TRUE(Solve(graph, options, &report).ok());
  ASSERT_TRUE(report.staircase.has_value());
  ASSERT_TRUE(report.certificate.has_value());
  EXPECT_TRUE(report.certificate->certified);
  EXPECT_LT(report.chordal_final, 1e-12);
  // Off, the refusal stands.
  options.staircase = false;
  ASSERT_TRUE(Solve(graph, options, &report).ok());
  EXPECT_FALSE(report.staircase.has_value());
  ASSERT_TRUE(report.certificate.has_value());
  EXPECT_FALSE(report.certificate->certified);
  // A rank no higher than d climbs nothing; out of range is refused.
  options.staircase = true;
  options.staircase_max_rank = 3;
  ASSERT_TRUE(Solve(graph, options, &report).ok());
  EXPECT_FALSE(report.staircase.has_value());
  options.staircase_max_rank = 51;
  EXPECT_EQ(Solve(graph, options, &report).code(),
            StatusCode::kInvalidArgument);
}

// A 200-pose torus with 1 rad of rotation noise, whose relaxation is not
// exact: Newton crawls at the first lifted rank. A lifted solve that does not
// converge within max_lifted_iterations ends the climb there, and the poses
// stay those it started from (rounding a point that is not critical
// certifies nothing).
TEST(EscapeByStaircase, StopsWhereTheLiftedSolveDoesNotConverge) {
  GenerateOptions generate;
  generate.shape = GeneratorShape::kTorus;
  generate.poses = 200;
  generate.rotation_sigma = 1;
  GeneratedGraph generated;
  ASSERT_TRUE(Generate(generate, &generated).ok());
  const PoseGraph& graph = generated.graph;
  SolveOptions options;
  options.objective = Objective::kChordal;
  options.certify = true;
  options.staircase = false;
  SolveReport report;
  ASSERT_TRUE(Solve(graph, options, &report).ok());
  ASSERT_TRUE(report.certificate.has_value());
  ASSERT_EQ(report.certificate->verdict,
            CertificateVerdict::kNegativeCurvature);
  StaircaseOptions staircase;
  staircase.max_lifted_iterations = 10;
  std::vector<SE3d> poses = report.poses;
  StaircaseSummary summary;
  ASSERT_TRUE(EscapeByStaircase(graph, {0}, *report.certificate, staircase,
                                &poses, &summary)
                  .ok());
  ASSERT_EQ(summary.steps.size(), 1u);
  EXPECT_EQ(summary.steps[0].rank, 4);
  EXPECT_EQ(summary.steps[0].newton_iterations, 10);
  EXPECT_EQ(summary.steps[0].newton_termination, "NO_CONVERGENCE");
  EXPECT_FALSE(summary.steps[0].certified);
  EXPECT_LT(summary.steps[0].objective, summary.start_objective);
  EXPECT_EQ(summary.certified_rank, 0);
  EXPECT_FALSE(summary.rounded);
  EXPECT_FALSE(summary.moved);
  EXPECT_EQ(summary.final_objective, summary.start_objective);
  EXPECT_NE(summary.message.find("did not converge at rank 4"),
            std::string::npos)
      << summary.message;
  for (size_t v = 0; v < poses.size(); ++v)
    EXPECT_EQ(poses[v].translation(), report.poses[v].translation()) << v;
  staircase.max_lifted_iterations = 0;
  EXPECT_EQ(EscapeByStaircase(graph, {0}, *report.certificate, staircase,
                              &poses, &summary)
                .message(),
            "staircase: max_lifted_iterations must be >= 1");
}

TEST(EscapeByStaircase, ClimbsNothingWithTwoVerticesHeldInAComponent) {
  const PoseGraph graph = WindingCycle(8);
  std::vector<SE3d> poses = graph.poses();
  Certificate refused;
  ASSERT_TRUE(CertifyChordal(graph, poses, CertifyOptions(), &refused).ok());
  StaircaseSummary summary;
  ASSERT_TRUE(EscapeByStaircase(graph, {0, 4}, refused, DefaultStaircase(),
                                &poses, &summary)
                  .ok());
  EXPECT_TRUE(summary.steps.empty());
  EXPECT_EQ(summary.certified_rank, 0);
  EXPECT_NE(summary.message.find("more than one vertex"), std::string::npos);
  EXPECT_EQ(poses[2].RotationMatrix(), graph.poses()[2].RotationMatrix());
}

TEST(EscapeByStaircase, RefusesBadArgumentsAndStopsWhenCancelled) {
  const PoseGraph graph = WindingCycle(8);
  std::vector<SE3d> poses = graph.poses();
  Certificate refused;
  ASSERT_TRUE(CertifyChordal(graph, poses, CertifyOptions(), &refused).ok());
  StaircaseSummary summary;
  StaircaseOptions options;
  options.max_rank = 3;
  EXPECT_EQ(
      EscapeByStaircase(graph, {0}, refused, options, &poses, &summary).code(),
      StatusCode::kInvalidArgument);
  EXPECT_EQ(EscapeByStaircase(graph, {0}, Certificate(), DefaultStaircase(),
                              &poses, &summary)
                .code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(EscapeByStaircase(graph, {8}, refused, DefaultStaircase(), &poses,
                              &summary)
                .code(),
            StatusCode::kInvalidArgument);
  options = DefaultStaircase();
  options.certify.relative_tolerance = 0;
  EXPECT_EQ(
      EscapeByStaircase(graph, {0}, refused, options, &poses, &summary).code(),
      StatusCode::kInvalidArgument);
  CancelFlag cancel{true};
  options = DefaultStaircase();
  options.certify.cancel = &cancel;
  EXPECT_EQ(
      EscapeByStaircase(graph, {0}, refused, options, &poses, &summary).code(),
      StatusCode::kCancelled);
  EXPECT_EQ(poses[3].RotationMatrix(), graph.poses()[3].RotationMatrix());
}

}  // namespace
}  // namespace liegraph
