// Solve() on generated graphs: every parametrization and both derivative
// modes reach the same minimum; chordal initialisation escapes the local
// minimum odometry leads into; robust losses recover from outliers; the
// gauge, disconnected graphs, non-positive-definite information and
// max_iterations = 0; and the reported metrics are consistent.
#include "liegraph/solver/solve.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <random>

#include "liegraph/datasets/generate.h"
#include "liegraph/solver/initialize.h"
#include "liegraph/solver/metrics.h"
#include "liegraph/tests/support/graph_test_support.h"
#include "liegraph/tests/support/independent_metrics.h"

// The OpenMP runtime CHOLMOD brings in (weak: absent without it).
extern "C" {
int omp_get_max_active_levels() __attribute__((weak));
void omp_set_max_active_levels(int levels) __attribute__((weak));
int omp_get_dynamic() __attribute__((weak));
int omp_get_max_threads() __attribute__((weak));
}

namespace liegraph {
namespace {

using ::testing::HasSubstr;

GeneratedGraph MakeGraph(const std::string& shape, int poses,
                         double rotation_sigma, double translation_sigma,
                         uint64_t seed, double outlier_ratio = 0.0) {
  GenerateOptions options;
  EXPECT_TRUE(ParseName(shape, &options.shape)) << shape;
  options.poses = poses;
  options.rotation_sigma = rotation_sigma;
  options.translation_sigma = translation_sigma;
  options.seed = seed;
  options.outlier_ratio = outlier_ratio;
  GeneratedGraph generated;
  const Status status = Generate(options, &generated);
  EXPECT_TRUE(status.ok()) << status.message();
  return generated;
}

SolveOptions Tight(SolveOptions options = SolveOptions()) {
  options.max_iterations = 200;
  options.function_tolerance = 1e-15;
  options.gradient_tolerance = 1e-15;
  options.parameter_tolerance = 1e-15;
  options.num_threads = 1;
  return options;
}

SolveReport SolveOrDie(const PoseGraph& graph, const SolveOptions& options) {
  SolveReport report;
  const Status status = Solve(graph, options, &report);
  EXPECT_TRUE(status.ok()) << status.message();
  return report;
}

double Ate(const PoseGraph& graph, const SolveReport& report,
           const PoseGraph& truth) {
  TrajectoryErrors errors;
  const Status status =
      CompareToGroundTruth(graph.WithPoses(report.poses), truth, &errors);
  EXPECT_TRUE(status.ok()) << status.message();
  return errors.ate_rmse_m;
}

TEST(Solve, EveryParametrizationAndDerivativeReachesTheSameMinimum) {
  const GeneratedGraph g = MakeGraph("sphere", 300, 0.05, 0.1, 11);
  for (Objective objective :
       {Objective::kSe3Log, Objective::kG2o, Objective::kChordal}) {
    SolveOptions reference_options = Tight();
    reference_options.objective = objective;
    const SolveReport reference = SolveOrDie(g.graph, reference_options);
    ASSERT_TRUE(reference.usable);
    for (PoseParametrization p :
         {PoseParametrization::kSe3, PoseParametrization::kSe3Left,
          PoseParametrization::kSo3xR3, PoseParametrization::kQuaternion}) {
      for (Jacobians j : {Jacobians::kAnalytic, Jacobians::kAutodiff}) {
        SolveOptions options = reference_options;
        options.parametrization = p;
        options.jacobians = j;
        // Ceres with each parametrization (the chordal reference is
        // Newton's, which uses none of them).
        options.chordal_solver = ChordalSolver::kCeres;
        const SolveReport report = SolveOrDie(g.graph, options);
        SCOPED_TRACE(std::string(NameOf(objective)) + " " +
                     std::string(NameOf(p)) + " " + std::string(NameOf(j)));
        EXPECT_NEAR(report.initial_cost, reference.initial_cost,
                    1e-12 * reference.initial_cost);  // same start
        EXPECT_NEAR(report.final_cost, reference.final_cost,
                    1e-6 * reference.final_cost);
        EXPECT_LT(report.final_cost, 0.999 * report.initial_cost);
      }
    }
  }
}

TEST(Solve, ReportedMetricsAreConsistentWithTheObjective) {
  const GeneratedGraph g = MakeGraph("torus", 200, 0.05, 0.1, 4);
  SolveOptions options = Tight();
  options.objective = Objective::kG2o;
  SolveReport report = SolveOrDie(g.graph, options);
  // Ceres' cost is ½Σ‖r‖²; g2o's χ² is Σ eᵀΩe of the same residuals.
  EXPECT_NEAR(report.g2o_chi2_initial, 2 * report.initial_cost,
              1e-9 * report.g2o_chi2_initial);
  EXPECT_NEAR(report.g2o_chi2_final, 2 * report.final_cost,
              1e-9 * report.g2o_chi2_final);
  options.objective = Objective::kChordal;
  report = SolveOrDie(g.graph, options);
  EXPECT_NEAR(report.chordal_initial, 2 * report.initial_cost,
              1e-9 * report.chordal_initial);
  EXPECT_NEAR(report.chordal_final, 2 * report.final_cost,
              1e-9 * report.chordal_final);
  // And each is the objective of the reported poses, computed another way.
  EXPECT_NEAR(
      report.chordal_initial,
      testing::IndependentChordalObjective(g.graph, report.initial_poses),
      1e-9 * report.chordal_initial);
  EXPECT_NEAR(report.chordal_final,
              testing::IndependentChordalObjective(g.graph, report.poses),
              1e-9 * report.chordal_final);
  EXPECT_NEAR(report.g2o_chi2_final,
              testing::IndependentG2oChi2(g.graph, report.poses),
              1e-9 * report.g2o_chi2_final);
}

TEST(Solve, ChordalInitialisationReachesTheGroundTruthBasin) {
  // Large rotation noise: composing odometry drifts so far that LM ends in
  // a local minimum; the chordal start reaches the minimum that the solve
  // started at the ground truth finds.
  const GeneratedGraph g = MakeGraph("torus", 400, 0.3, 0.1, 3);
  SolveOptions options = Tight();
  options.init = Initialization::kFile;
  const SolveReport from_truth =
      SolveOrDie(g.graph.WithPoses(g.ground_truth.poses()), options);
  options.init = Initialization::kOdometry;
  const SolveReport from_odometry = SolveOrDie(g.graph, options);
  options.init = Initialization::kChordal;
  const SolveReport from_chordal = SolveOrDie(g.graph, options);
  EXPECT_NEAR(from_chordal.final_cost, from_truth.final_cost,
              1e-6 * from_truth.final_cost);
  EXPECT_GT(from_odometry.final_cost,
            1.5 * from_truth.final_cost);  // a different, worse minimum
  EXPECT_LT(Ate(g.graph, from_chordal, g.ground_truth),
            0.5 * Ate(g.graph, from_odometry, g.ground_truth));
}

TEST(Solve, RobustLossRecoversFromOutlierLoopClosures) {
  for (const std::string shape : {"sphere", "torus"}) {
    SCOPED_TRACE(shape);
    const GeneratedGraph clean = MakeGraph(shape, 400, 0.01, 0.05, 5);
    const GeneratedGraph outliers = MakeGraph(shape, 400, 0.01, 0.05, 5, 0.1);
    ASSERT_GT(std::count(outliers.edge_is_outlier.begin(),
                         outliers.edge_is_outlier.end(), true),
              30);
    const double clean_ate =
        Ate(clean.graph, SolveOrDie(clean.graph, SolveOptions()),
            clean.ground_truth);
    SolveOptions options;
    const double plain_ate =
        Ate(outliers.graph, SolveOrDie(outliers.graph, options),
            outliers.ground_truth);
    options.loss = Loss::kCauchy;
    const double robust_ate =
        Ate(outliers.graph, SolveOrDie(outliers.graph, options),
            outliers.ground_truth);
    EXPECT_GT(plain_ate, 5 * clean_ate);  // the outliers do matter
    EXPECT_LT(robust_ate, 2 * clean_ate);
  }
}

TEST(Solve, MaxIterationsZeroEvaluatesTheStart) {
  const GeneratedGraph g = MakeGraph("sphere", 100, 0.05, 0.1, 2);
  SolveOptions options;
  options.max_iterations = 0;
  options.init = Initialization::kOdometry;
  const SolveReport report = SolveOrDie(g.graph, options);
  EXPECT_EQ(report.final_cost, report.initial_cost);
  EXPECT_EQ(report.iterations, 0);
  // The start is the odometry initialisation, exactly, and the reported χ²
  // is that of the start.
  std::vector<SE3d> odometry;
  ASSERT_TRUE(InitializeOdometry(g.graph, {0}, &odometry).ok());
  for (size_t k = 0; k < report.poses.size(); ++k) {
    EXPECT_EQ(report.poses[k].Matrix(), report.initial_poses[k].Matrix());
    // (read back from the blocks, which normalise the quaternion)
    EXPECT_LT((report.initial_poses[k].Matrix() - odometry[k].Matrix()).norm(),
              1e-13);
  }
  EXPECT_NEAR(report.g2o_chi2_initial,
              testing::IndependentG2oChi2(g.graph, odometry),
              1e-9 * report.g2o_chi2_initial);
}

TEST(Solve, HoldsTheGaugeConstant) {
  const GeneratedGraph g = MakeGraph("sphere", 100, 0.05, 0.1, 6);
  // FIX vertex 17: it keeps its pose exactly.
  testing::GraphDraft draft = testing::DraftOf(g.graph);
  draft.fixed = {17};
  PoseGraph graph = draft.Build();
  const SolveReport fixed = SolveOrDie(graph, SolveOptions());
  EXPECT_EQ(fixed.fixed_vertices, 1);
  EXPECT_EQ(fixed.poses[graph.IndexOf(17)].Matrix(),
            graph.vertices()[graph.IndexOf(17)].pose.Matrix());
  // No FIX: the lowest id.
  draft.fixed.clear();
  for (Vertex& v : draft.vertices) v.id += 1000;
  for (Edge& e : draft.edges) e.from += 1000, e.to += 1000;
  graph = draft.Build();
  const SolveReport lowest = SolveOrDie(graph, SolveOptions());
  EXPECT_EQ(lowest.poses[graph.IndexOf(1000)].Matrix(),
            graph.vertices()[graph.IndexOf(1000)].pose.Matrix());
}

PoseGraph TwoComponents() {
  const GeneratedGraph a = MakeGraph("corridor", 60, 0.01, 0.05, 1);
  const GeneratedGraph b = MakeGraph("corridor", 60, 0.01, 0.05, 2);
  testing::GraphDraft graph = testing::DraftOf(a.graph);
  for (Vertex v : b.graph.vertices()) {
    v.id += 10000;
    graph.vertices.push_back(v);
  }
  for (Edge e : b.graph.edges()) {
    e.from += 10000;
    e.to += 10000;
    graph.edges.push_back(e);
  }
  graph.fixed.clear();
  return graph.Build();
}

TEST(Solve, RefusesADisconnectedGraphUnlessEachComponentIsFixed) {
  const PoseGraph graph = TwoComponents();
  SolveReport report;
  Status status = Solve(graph, SolveOptions(), &report);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(status.message(), HasSubstr("2 connected components"));
  EXPECT_EQ(status.suggested_option(), "fix_each_component=true");
  SolveOptions options;
  options.fix_each_component = true;
  status = Solve(graph, options, &report);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(report.components, 2);
  EXPECT_EQ(report.fixed_vertices, 2);
  EXPECT_LT(report.final_cost, report.initial_cost);
}

TEST(Solve, InformationThatIsNotPositiveDefinite) {
  const GeneratedGraph generated = MakeGraph("sphere", 100, 0.05, 0.1, 8);
  testing::GraphDraft draft = testing::DraftOf(generated.graph);
  draft.source = "made.g2o";
  // Two edges whose blocks are positive definite but the full matrix is not.
  for (int k : {5, 40}) {
    Edge& e = draft.edges[k];
    e.information = Matrix6d::Identity();
    e.information(0, 3) = e.information(3, 0) = 2.0;
    e.line = 100 + k;
  }
  const PoseGraph graph = draft.Build();
  SolveReport report;
  Status status = Solve(graph, SolveOptions(), &report);
  ASSERT_FALSE(status.ok());
  EXPECT_THAT(status.message(), HasSubstr("made.g2o:105: "));
  EXPECT_THAT(status.message(), HasSubstr("2 edges"));
  EXPECT_EQ(status.suggested_option(), "information_fix=clamp");
  SolveOptions options;
  options.information_fix = InformationFix::kClamp;
  status = Solve(graph, options, &report);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(report.information_clamped, 2);
  EXPECT_TRUE(report.usable);
  // chordal reads only the blocks: no complaint, nothing clamped.
  options = SolveOptions();
  options.objective = Objective::kChordal;
  status = Solve(graph, options, &report);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(report.information_clamped, 0);
}

// Ceres measures the gradient as ‖x − Plus(x, −g)‖∞ in the stored numbers.
// At poses whose rotation is a half-turn (w = 0), a Plus that made w ≥ 0
// would flip the sign of about half of them for any small step and report
// |grad| ≈ 2 however small g is; the manifolds keep the sign, so the
// reported value is the size of the (small) gradient and the gradient
// tolerance can stop a solve.
TEST(Solve, TheReportedGradientIsSmallNearAMinimumAtHalfTurns) {
  std::mt19937_64 rng(21);
  std::normal_distribution<double> noise(0.0, 1e-3);
  testing::GraphDraft draft;
  for (int k = 0; k < 12; ++k) {
    const Eigen::Vector3d axis =
        Eigen::Vector3d(noise(rng), noise(rng), noise(rng)).normalized();
    const SE3d pose(Eigen::Quaterniond(0, axis.x(), axis.y(), axis.z()),
                    Eigen::Vector3d(k, 0, 0));
    ASSERT_EQ(pose.rotation().w(), 0.0);
    draft.vertices.push_back({k, pose});
  }
  for (int k = 1; k < 12; ++k) {
    for (int j : {k - 1, k - 3}) {
      if (j < 0) continue;
      Vector6<double> xi;
      for (int c = 0; c < 6; ++c) xi(c) = noise(rng);
      draft.edges.push_back(testing::MakeEdge(j, k,
                                              draft.vertices[j].pose.Inverse() *
                                                  draft.vertices[k].pose *
                                                  se3::Exp(xi)));
    }
  }
  const PoseGraph graph = draft.Build();
  for (PoseParametrization p :
       {PoseParametrization::kSe3, PoseParametrization::kSe3Left,
        PoseParametrization::kSo3xR3}) {
    SolveOptions options;
    options.init = Initialization::kFile;
    options.parametrization = p;
    options.max_iterations = 0;
    const SolveReport start = SolveOrDie(graph, options);
    ASSERT_EQ(start.summary.iterations.size(), 1u);
    EXPECT_LT(start.summary.iterations[0].gradient_max_norm, 0.5) << NameOf(p);
    options.max_iterations = 50;
    options.gradient_tolerance = 1e-6;
    options.function_tolerance = 0;
    options.parameter_tolerance = 0;
    const SolveReport solved = SolveOrDie(graph, options);
    EXPECT_THAT(solved.message, HasSubstr("Gradient tolerance reached"))
        << NameOf(p);
  }
}

// CGNR with either preconditioner reaches the sparse Cholesky's minimum on a
// small lattice, and says which preconditioner ran.
TEST(Solve, SubgraphPreconditionerReachesTheDirectSolversMinimum) {
  GenerateOptions generate;
  generate.shape = GeneratorShape::kGrid;
  generate.poses = 343;
  GeneratedGraph generated;
  ASSERT_TRUE(Generate(generate, &generated).ok());
  SolveOptions options;
  SolveReport direct;
  ASSERT_TRUE(Solve(generated.graph, options, &direct).ok());
  EXPECT_EQ(direct.linear_solver, ceres::SPARSE_NORMAL_CHOLESKY);
  options.linear_solver = ceres::CGNR;
  options.function_tolerance = 1e-12;
  options.cg_tolerance = 1e-6;
  for (const Preconditioner preconditioner :
       {Preconditioner::kJacobi, Preconditioner::kSubgraph}) {
    options.preconditioner = preconditioner;
    SolveReport report;
    ASSERT_TRUE(Solve(generated.graph, options, &report).ok());
    EXPECT_EQ(report.preconditioner, preconditioner);
    EXPECT_EQ(report.linear_solver, ceres::CGNR);
    EXPECT_NEAR(report.final_cost, direct.final_cost, 1e-8 * direct.final_cost)
        << NameOf(preconditioner);
  }
  // GNC rebuilds the problem as edges drop out; the tree follows.
  GenerateOptions noisy = generate;
  noisy.outlier_ratio = 0.2;
  GeneratedGraph with_outliers;
  ASSERT_TRUE(Generate(noisy, &with_outliers).ok());
  SolveOptions robust;
  robust.robust = Robust::kGncTls;
  robust.linear_solver = ceres::CGNR;
  robust.preconditioner = Preconditioner::kSubgraph;
  SolveReport gnc;
  ASSERT_TRUE(Solve(with_outliers.graph, robust, &gnc).ok());
  EXPECT_EQ(gnc.preconditioner, Preconditioner::kSubgraph);
  EXPECT_GT(gnc.outlier_edges.size(), 0u);

  options.linear_solver = ceres::SPARSE_NORMAL_CHOLESKY;
  SolveReport refused;
  const Status status = Solve(generated.graph, options, &refused);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(status.message(),
            "preconditioner subgraph is for linear_solver cgnr (got "
            "sparse_normal_cholesky)");
}

TEST(Solve, RejectsEmptyGraphs) {
  PoseGraph graph;
  PoseGraphBuilder("empty.g2o").Build(&graph);
  SolveReport report;
  EXPECT_THAT(Solve(graph, SolveOptions(), &report).message(),
              HasSubstr("empty.g2o: the graph has no vertices"));
}

TEST(SolveNames, RoundTrip) {
  Initialization init = Initialization::kFile;
  EXPECT_TRUE(ParseName("odometry", &init));
  EXPECT_EQ(init, Initialization::kOdometry);
  EXPECT_FALSE(ParseName("gps", &init));
  Loss loss = Loss::kNone;
  EXPECT_TRUE(ParseName("cauchy", &loss));
  EXPECT_EQ(std::string(NameOf(loss)), "cauchy");
  InformationFix fix = InformationFix::kRefuse;
  EXPECT_TRUE(ParseName("clamp", &fix));
  EXPECT_FALSE(ParseName("ignore", &fix));
  Preconditioner preconditioner = Preconditioner::kAuto;
  EXPECT_TRUE(ParseName("subgraph", &preconditioner));
  EXPECT_EQ(std::string(NameOf(preconditioner)), "subgraph");
  EXPECT_FALSE(ParseName("subset", &preconditioner));
}

// Solve() caps CHOLMOD's OpenMP regions for the solve only: the runtime's
// settings are the caller's again afterwards.
TEST(SolveOpenMp, RestoresTheRuntimeSettings) {
  if (omp_get_max_active_levels == nullptr)
    GTEST_SKIP() << "no OpenMP runtime loaded";
  const GeneratedGraph generated = MakeGraph("sphere", 100, 0.01, 0.05, 3);
  const int caller_levels = omp_get_max_active_levels();
  omp_set_max_active_levels(3);
  const int dynamic = omp_get_dynamic(), threads = omp_get_max_threads();
  for (int cap : {1, 2, 0}) {
    SolveOptions options;
    options.openmp_threads = cap;
    options.num_threads = 1;
    const SolveReport report = SolveOrDie(generated.graph, options);
    EXPECT_TRUE(report.usable);
    EXPECT_EQ(omp_get_max_active_levels(), 3) << "cap " << cap;
    EXPECT_EQ(omp_get_dynamic(), dynamic) << "cap " << cap;
    EXPECT_EQ(omp_get_max_threads(), threads) << "cap " << cap;
  }
  omp_set_max_active_levels(caller_levels);  // the next test's runtime
}

}  // namespace
}  // namespace liegraph
