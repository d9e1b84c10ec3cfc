// Tests of solver/chordal_newton.h: the gradient and exact Hessian against
// central differences of f along the retraction, at random poses and at the
// optimum; Newton reaching the optimum Ceres' LM reaches, in a handful of
// iterations, and the certificate at its answer.
#include "liegraph/solver/chordal_newton.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <vector>

#include "liegraph/core/pose_graph_builder.h"
#include "liegraph/datasets/generate.h"
#include "liegraph/manifold/so3.h"
#include "liegraph/solver/certificate.h"
#include "liegraph/solver/metrics.h"
#include "liegraph/solver/planar.h"
#include "liegraph/solver/solve.h"
#include "liegraph/tests/support/lie_test_support.h"

namespace liegraph {
namespace {

PoseGraph SmallSphere(uint64_t seed, double translation_sigma,
                      double rotation_sigma) {
  GenerateOptions options;
  options.shape = GeneratorShape::kSphere;
  options.rings = 6;
  options.per_ring = 8;
  options.seed = seed;
  options.translation_sigma = translation_sigma;
  options.rotation_sigma = rotation_sigma;
  GeneratedGraph generated;
  EXPECT_TRUE(Generate(options, &generated).ok());
  return generated.graph;
}

// f at the poses moved by s·u: t + s u_t, R Exp(s u_ω).
double ObjectiveAlong(const PoseGraph& graph, const std::vector<SE3d>& poses,
                      const Eigen::VectorXd& u, double s) {
  std::vector<SE3d> moved = poses;
  for (size_t v = 0; v < poses.size(); ++v) {
    const Eigen::Vector3d dt = s * u.segment<3>(6 * v);
    const Eigen::Vector3d w = s * u.segment<3>(6 * v + 3);
    moved[v] = SE3d(poses[v].rotation() * so3::ExpQuaternion(w),
                    poses[v].translation() + dt);
  }
  return ChordalObjective(graph, moved);
}

void ExpectDerivativesMatchCentralDifferences(const PoseGraph& graph,
                                              const std::vector<SE3d>& poses) {
  Eigen::VectorXd g;
  Eigen::SparseMatrix<double> H;
  internal::ChordalGradientAndHessian(graph, poses, &g, &H);
  ASSERT_EQ(g.size(), 6 * graph.num_vertices());
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd u(g.size());
    for (int k = 0; k < u.size(); ++k) u(k) = normal(rng);
    u.normalize();
    const double h = 1e-4;
    const double f0 = ObjectiveAlong(graph, poses, u, 0);
    const double fp = ObjectiveAlong(graph, poses, u, h);
    const double fm = ObjectiveAlong(graph, poses, u, -h);
    const double first = (fp - fm) / (2 * h);
    const double second = (fp - 2 * f0 + fm) / (h * h);
    const double scale = std::abs(f0) + 1;
    EXPECT_NEAR(g.dot(u), first, 1e-6 * scale) << "trial " << trial;
    EXPECT_NEAR(u.dot(H * u), second, 1e-4 * scale) << "trial " << trial;
  }
  // H is symmetric.
  EXPECT_LT((Eigen::MatrixXd(H) - Eigen::MatrixXd(H).transpose()).norm(),
            1e-12 * (1 + Eigen::MatrixXd(H).norm()));
}

TEST(ChordalNewton, GradientAndHessianMatchCentralDifferencesAtRandomPoses) {
  std::mt19937 rng(1);
  const PoseGraph graph = SmallSphere(2, 0.5, 0.05);
  std::vector<SE3d> poses;
  for (int v = 0; v < graph.num_vertices(); ++v)
    poses.push_back(testing::RandomPose(&rng, 1.0, 3.0));
  ExpectDerivativesMatchCentralDifferences(graph, poses);
}

SolveReport SolveWith(const PoseGraph& graph, ChordalSolver solver) {
  SolveOptions options;
  options.objective = Objective::kChordal;
  options.chordal_solver = solver;
  options.max_iterations = 500;
  options.function_tolerance = 1e-14;
  SolveReport report;
  EXPECT_TRUE(Solve(graph, options, &report).ok());
  return report;
}

TEST(ChordalNewton, GradientAndHessianMatchCentralDifferencesAtTheOptimum) {
  const PoseGraph graph = SmallSphere(3, 1.0, 0.05);
  ExpectDerivativesMatchCentralDifferences(
      graph, SolveWith(graph, ChordalSolver::kCeres).poses);
}

TEST(ChordalNewton, ReachesCeresOptimumInAHandfulOfIterations) {
  // High noise, where Gauss–Newton is slow.
  const PoseGraph graph = SmallSphere(4, 2.0, 0.1);
  const SolveReport ceres = SolveWith(graph, ChordalSolver::kCeres);
  const SolveReport newton = SolveWith(graph, ChordalSolver::kNewton);
  EXPECT_EQ(newton.termination, "CONVERGENCE") << newton.message;
  EXPECT_TRUE(newton.usable);
  EXPECT_LE(newton.iterations, 10);
  EXPECT_LT(newton.iterations, ceres.iterations);
  EXPECT_NEAR(newton.chordal_final, ceres.chordal_final,
              1e-9 * ceres.chordal_final);
  EXPECT_LE(newton.chordal_final, ceres.chordal_final * (1 + 1e-12));
  EXPECT_NEAR(newton.final_cost, newton.chordal_final / 2,
              1e-12 * newton.chordal_final);
  Certificate certificate;
  ASSERT_TRUE(
      CertifyChordal(graph, newton.poses, CertifyOptions(), &certificate).ok());
  EXPECT_TRUE(certificate.certified);
  // The trace has one row per iteration and the start.
  EXPECT_EQ(static_cast<int>(newton.summary.iterations.size()),
            newton.iterations + 1);
}

TEST(ChordalNewton, HoldsTheGaugeVertex) {
  const PoseGraph graph = SmallSphere(5, 0.5, 0.05);
  const SolveReport newton = SolveWith(graph, ChordalSolver::kNewton);
  EXPECT_EQ(newton.poses[0].translation(),
            graph.vertices()[0].pose.translation());
  EXPECT_EQ(newton.poses[0].rotation().coeffs(),
            graph.vertices()[0].pose.rotation().coeffs());
}

TEST(ChordalNewton, IsRefusedWhereItDoesNotApply) {
  const PoseGraph graph = SmallSphere(6, 0.5, 0.05);
  SolveOptions options;
  options.chordal_solver = ChordalSolver::kNewton;
  SolveReport report;
  EXPECT_EQ(Solve(graph, options, &report).message(),
            "chordal_solver newton needs objective chordal (got se3log)");
  options.objective = Objective::kChordal;
  options.loss = Loss::kHuber;
  EXPECT_EQ(Solve(graph, options, &report).message(),
            "chordal_solver newton needs loss none (it minimises the "
            "least-squares objective)");
  // An edge that cannot weight the objective is refused as Ceres' path
  // refuses it: a rotation block the builder takes (positive definite) but
  // whose inverse's trace overflows, so that κ = 3 / (2·∞) = 0.
  Matrix6d degenerate = Matrix6d::Identity();
  degenerate.bottomRightCorner<3, 3>() *= 1e-310;
  PoseGraphBuilder builder("degenerate");
  builder.AddVertex(0, SE3d());
  builder.AddVertex(1, SE3d());
  builder.AddEdge(0, 1, SE3d(), degenerate, 7);
  PoseGraph bad;
  ASSERT_TRUE(builder.Build(&bad).ok());
  ASSERT_FALSE(CanWeightChordal(ChordalWeightsOf(degenerate)));
  options.loss = Loss::kNone;
  options.init = Initialization::kFile;  // the chordal start refuses it first
  for (ChordalSolver solver : {ChordalSolver::kNewton, ChordalSolver::kCeres}) {
    options.chordal_solver = solver;
    EXPECT_EQ(Solve(bad, options, &report).message(),
              "degenerate:7: information cannot weight the chordal objective");
  }
  options.chordal_solver = ChordalSolver::kNewton;
  options.init = SolveOptions().init;
  // Planar graphs have no Newton solver; auto gives them Ceres.
  GenerateOptions planar_options;
  planar_options.shape = GeneratorShape::kManhattan;
  planar_options.poses = 100;
  GeneratedGraph2D planar;
  ASSERT_TRUE(GeneratePlanar(planar_options, &planar).ok());
  options.loss = Loss::kNone;
  PlanarSolveReport planar_report;
  EXPECT_EQ(SolvePlanar(planar.graph, options, &planar_report).message(),
            "chordal_solver newton is for 3-D graphs; planar graphs take ceres "
            "(or auto)");
  options.chordal_solver = ChordalSolver::kAuto;
  EXPECT_TRUE(SolvePlanar(planar.graph, options, &planar_report).ok());
}

}  // namespace
}  // namespace liegraph
