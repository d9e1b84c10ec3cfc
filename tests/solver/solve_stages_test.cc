// The stages Solve() chains, each on its own (internal/solve_stages.h).
#include "liegraph/solver/internal/solve_stages.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "liegraph/core/information.h"
#include "liegraph/datasets/generate.h"
#include "liegraph/solver/initialize.h"
#include "liegraph/tests/support/graph_test_support.h"

namespace liegraph {
namespace internal {
namespace {

using ::testing::HasSubstr;

PoseGraph Generated(GeneratorShape shape, int poses,
                    uint64_t seed = GenerateOptions().seed) {
  GenerateOptions options;
  options.shape = shape;
  options.poses = poses;
  options.seed = seed;
  GeneratedGraph generated;
  EXPECT_TRUE(Generate(options, &generated).ok());
  return generated.graph;
}

TEST(CheckGraphTest, ClampsOnlyTheEdgesThatNeedItWhenAsked) {
  testing::GraphDraft draft =
      testing::DraftOf(Generated(GeneratorShape::kSphere, 50));
  Matrix6d indefinite = Matrix6d::Identity();
  indefinite(1, 4) = indefinite(4, 1) = 3.0;
  draft.edges[7].information = indefinite;
  const PoseGraph graph = draft.Build();
  CheckedGraph checked;
  SolveOptions options;
  const Status refused = CheckGraph(graph, options, &checked);
  EXPECT_EQ(refused.code(), StatusCode::kInvalidInput);
  EXPECT_EQ(refused.suggested_option(), "information_fix=clamp");
  options.information_fix = InformationFix::kClamp;
  ASSERT_TRUE(CheckGraph(graph, options, &checked).ok());
  EXPECT_EQ(checked.clamped_edges(), 1);
  EXPECT_EQ(checked.information(graph, 7), NearestPositiveDefinite(indefinite));
  EXPECT_EQ(checked.information(graph, 8), graph.edges()[8].information);
  options.objective = Objective::kChordal;  // reads only the blocks
  ASSERT_TRUE(CheckGraph(graph, options, &checked).ok());
  EXPECT_EQ(checked.clamped_edges(), 0);
}

TEST(InitialPosesTest, FileKeepsTheVerticesAndErrorsNameTheStage) {
  const PoseGraph graph = Generated(GeneratorShape::kTorus, 60);
  std::vector<SE3d> poses;
  RobustStart start;
  SolveOptions options;
  options.init = Initialization::kFile;
  ASSERT_TRUE(InitialPoses(graph, {0}, options, &poses, &start).ok());
  for (int k = 0; k < graph.num_vertices(); ++k)
    EXPECT_EQ(poses[k].Matrix(), graph.vertices()[k].pose.Matrix());
  EXPECT_TRUE(start.outliers.empty());
  options.init = Initialization::kOdometry;
  const Status status = InitialPoses(graph, {}, options, &poses, &start);
  EXPECT_THAT(status.message(), HasSubstr("odometry initialisation: "));
}

TEST(PoseGraphProblemTest, HoldsTheAnchorsAndReadsBackTheStart) {
  const PoseGraph graph = Generated(GeneratorShape::kGrid, 27);
  CheckedGraph checked;
  ASSERT_TRUE(CheckGraph(graph, SolveOptions(), &checked).ok());
  PoseGraphProblem problem;
  ASSERT_TRUE(
      problem.Build(graph, checked, graph.poses(), {0, 5}, SolveOptions())
          .ok());
  EXPECT_EQ(problem.problem().NumParameterBlocks(), graph.num_vertices());
  EXPECT_EQ(problem.problem().NumResidualBlocks(), graph.num_edges());
  const std::vector<SE3d> start = problem.Poses();
  for (int k = 0; k < graph.num_vertices(); ++k)
    EXPECT_EQ(start[k].Matrix(), graph.vertices()[k].pose.Matrix());
  // The anchors are constant: Ceres gives them no gradient; the others
  // (the graph is noisy) have one.
  ceres::Problem::EvaluateOptions evaluate;
  std::vector<double> gradient;
  problem.problem().Evaluate(evaluate, nullptr, nullptr, &gradient, nullptr);
  ASSERT_EQ(gradient.size(), 6u * graph.num_vertices());
  const Eigen::Map<const Eigen::MatrixXd> per_vertex(gradient.data(), 6,
                                                     graph.num_vertices());
  for (int k = 0; k < graph.num_vertices(); ++k) {
    if (k == 0 || k == 5) {
      EXPECT_EQ(per_vertex.col(k).norm(), 0.0) << k;
    } else {
      EXPECT_GT(per_vertex.col(k).norm(), 0.0) << k;
    }
  }
}

TEST(ChooseLinearSolverSetupTest, GivenOrChosenWithTheToleranceThatGoes) {
  const PoseGraph graph = Generated(GeneratorShape::kSphere, 100);
  SolveOptions options;
  LinearSolverSetup setup = ChooseLinearSolverSetup(graph, {0}, options);
  EXPECT_EQ(setup.type, ceres::SPARSE_NORMAL_CHOLESKY);
  EXPECT_GT(setup.estimate.flops, 0);
  EXPECT_EQ(setup.function_tolerance, kDirectFunctionTolerance);
  options.linear_solver = ceres::CGNR;
  options.sparse_library = ceres::EIGEN_SPARSE;
  setup = ChooseLinearSolverSetup(graph, {0}, options);
  EXPECT_EQ(setup.type, ceres::CGNR);
  EXPECT_EQ(setup.reason, "given");
  EXPECT_EQ(setup.estimate.flops, 0);  // nothing was chosen from it
  EXPECT_EQ(setup.function_tolerance, kIterativeFunctionTolerance);
  options.function_tolerance = 1e-3;
  EXPECT_EQ(ChooseLinearSolverSetup(graph, {0}, options).function_tolerance,
            1e-3);
}

// Only a cgnr liegraph chose, on a graph it could factorise, is watched.
TEST(ChooseLinearSolverSetupTest, AnAutomaticCgnrIsWatched) {
  const PoseGraph grid = Generated(GeneratorShape::kGrid, 6000);
  SolveOptions options;
  LinearSolverSetup setup = ChooseLinearSolverSetup(grid, {0}, options);
  ASSERT_EQ(setup.type, ceres::CGNR) << setup.reason;
  ASSERT_TRUE(setup.estimate.complete);
  EXPECT_EQ(setup.cg_iterations_worth_factorising,
            CgIterationsWorthFactorising(setup.estimate, grid.num_edges(),
                                         options.max_cg_iterations));
  EXPECT_GT(setup.cg_iterations_worth_factorising, 0);
  options.linear_solver = ceres::CGNR;
  EXPECT_EQ(ChooseLinearSolverSetup(grid, {0}, options)
                .cg_iterations_worth_factorising,
            0);
  options.linear_solver.reset();
  EXPECT_EQ(ChooseLinearSolverSetup(Generated(GeneratorShape::kSphere, 100),
                                    {0}, options)
                .cg_iterations_worth_factorising,
            0);
  // A budget below what CG needs even on lattices (here: CG capped below
  // it) leaves nothing for CGNR to win: the factorisation from the start.
  options.max_cg_iterations = kFewestCgIterationsPerStep - 1;
  setup = ChooseLinearSolverSetup(grid, {0}, options);
  EXPECT_EQ(setup.type, ceres::SPARSE_NORMAL_CHOLESKY);
  EXPECT_EQ(setup.cg_iterations_worth_factorising, 0);
  EXPECT_THAT(setup.reason, HasSubstr("would have to converge in 149"));
  options.max_cg_iterations = SolveOptions().max_cg_iterations;
  // A sphere of 30k poses: counted, and factorised, in METIS's order, which
  // costs less than AMD's; every free vertex has its place.
  const PoseGraph sphere = Generated(GeneratorShape::kSphere, 30000);
  setup = ChooseLinearSolverSetup(sphere, {0}, options);
  EXPECT_EQ(setup.type, ceres::SPARSE_NORMAL_CHOLESKY);
  EXPECT_THAT(setup.reason, HasSubstr("METIS's nested-dissection order"));
  const FreeVertices free = NumberFreeVertices(sphere.num_vertices(), {0});
  const std::vector<std::pair<int, int>> couplings =
      FreeCouplings(sphere.topology(), free);
  const CholeskyEstimate amd = EstimateCholesky(free.count(), couplings);
  EXPECT_LT(setup.estimate.flops, 0.8 * amd.flops);
  ASSERT_EQ(setup.elimination_order.size(), sphere.num_vertices());
  EXPECT_EQ(setup.elimination_order[0], -1);  // the anchor
  std::vector<int> places(setup.elimination_order.begin() + 1,
                          setup.elimination_order.end());
  EXPECT_EQ(EstimateCholeskyUnder(places, couplings).flops,
            setup.estimate.flops);
  // Eigen's factorisation keeps its own order: none is given to it.
  options.sparse_library = ceres::EIGEN_SPARSE;
  EXPECT_TRUE(
      ChooseLinearSolverSetup(sphere, {0}, options).elimination_order.empty());
}

// The subgraph preconditioner's edges form a spanning tree of the graph:
// one edge per vertex but the anchor, and joining every vertex to it.
TEST(ChooseLinearSolverSetupTest, SubgraphPreconditionerIsASpanningTree) {
  const PoseGraph graph = Generated(GeneratorShape::kGrid, 125);
  SolveOptions options;
  options.preconditioner = Preconditioner::kSubgraph;
  options.linear_solver = ceres::CGNR;
  const LinearSolverSetup setup = ChooseLinearSolverSetup(graph, {0}, options);
  ASSERT_EQ(setup.subgraph_edges.size(), graph.num_vertices() - 1u);
  EXPECT_THAT(setup.reason, HasSubstr("subgraph preconditioner: a "
                                      "breadth-first spanning tree of 124"));
  std::vector<int> root(graph.num_vertices());
  for (int v = 0; v < graph.num_vertices(); ++v) root[v] = v;
  const auto find = [&root](int v) {
    while (root[v] != v) v = root[v];
    return v;
  };
  for (const int e : setup.subgraph_edges) {
    const int a = find(graph.ends(e).from), b = find(graph.ends(e).to);
    EXPECT_NE(a, b) << "edge " << e << " closes a cycle";
    root[a] = b;
  }
  for (int v = 1; v < graph.num_vertices(); ++v)
    EXPECT_EQ(find(v), find(0)) << v;

  // A factorisation has no preconditioner: the choice says so.
  options.linear_solver.reset();
  const LinearSolverSetup direct = ChooseLinearSolverSetup(graph, {0}, options);
  EXPECT_EQ(direct.type, ceres::SPARSE_NORMAL_CHOLESKY);
  EXPECT_TRUE(direct.subgraph_edges.empty());
  EXPECT_THAT(direct.reason, HasSubstr("subgraph is for cgnr"));
  // jacobi and auto leave it empty.
  options.linear_solver = ceres::CGNR;
  options.preconditioner = Preconditioner::kAuto;
  EXPECT_TRUE(
      ChooseLinearSolverSetup(graph, {0}, options).subgraph_edges.empty());
}

TEST(RunCeresTest, OptionsCeresRefusesAreAnInvalidArgument) {
  const PoseGraph graph = Generated(GeneratorShape::kSphere, 30);
  CheckedGraph checked;
  ASSERT_TRUE(CheckGraph(graph, SolveOptions(), &checked).ok());
  PoseGraphProblem problem;
  ASSERT_TRUE(
      problem.Build(graph, checked, graph.poses(), {0}, SolveOptions()).ok());
  SolveOptions options;
  options.linear_solver = ceres::DENSE_SCHUR;  // needs an ordering; none here
  LinearSolverSetup setup = ChooseLinearSolverSetup(graph, {0}, options);
  setup.library = ceres::SUITE_SPARSE;
  options.max_iterations = -1;  // and Ceres refuses this
  ceres::Solver::Summary summary;
  const Status status = RunCeresOn(options, &setup, &problem, &summary);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("solver options: "));
}

// An automatic cgnr whose first step's CG runs the budget gives way: the
// rest is factorised, the summary covers both runs, and the answer is the
// one a factorisation from the start reaches.
TEST(RunCeresTest, AWatchedCgnrGivesWayToTheFactorisation) {
  const PoseGraph graph = Generated(GeneratorShape::kTorus, 400, 3);
  CheckedGraph checked;
  ASSERT_TRUE(CheckGraph(graph, SolveOptions(), &checked).ok());
  SolveOptions options;
  const auto solve = [&](LinearSolverSetup* setup,
                         ceres::Solver::Summary* summary) {
    PoseGraphProblem problem;
    EXPECT_TRUE(
        problem.Build(graph, checked, graph.poses(), {0}, options).ok());
    EXPECT_TRUE(RunCeresOn(options, setup, &problem, summary).ok());
  };
  LinearSolverSetup direct = ChooseLinearSolverSetup(graph, {0}, options);
  ASSERT_EQ(direct.type, ceres::SPARSE_NORMAL_CHOLESKY);
  ceres::Solver::Summary factorised;
  solve(&direct, &factorised);

  LinearSolverSetup watched = direct;
  watched.type = ceres::CGNR;
  watched.function_tolerance = kIterativeFunctionTolerance;
  watched.cg_iterations_worth_factorising = 2;
  ceres::Solver::Summary summary;
  // Both runs as Ceres reported them: the factorisation's iteration 0 is
  // where cgnr's last accepted step left the poses.
  std::vector<ceres::IterationSummary> seen;
  options.on_iteration = [&seen](const ceres::IterationSummary& it) {
    seen.push_back(it);
  };
  solve(&watched, &summary);
  options.on_iteration = nullptr;
  std::vector<size_t> starts;
  for (size_t k = 0; k < seen.size(); ++k)
    if (seen[k].iteration == 0) starts.push_back(k);
  ASSERT_EQ(starts.size(), 2u);
  double accepted = seen[0].cost;
  for (size_t k = 1; k < starts[1]; ++k)
    if (seen[k].step_is_successful) accepted = seen[k].cost;
  EXPECT_LT(accepted, seen[0].cost);
  EXPECT_NEAR(seen[starts[1]].cost, accepted, 1e-12 * accepted);
  EXPECT_EQ(watched.type, ceres::SPARSE_NORMAL_CHOLESKY);
  EXPECT_EQ(watched.function_tolerance, kDirectFunctionTolerance);
  EXPECT_EQ(watched.cg_iterations_worth_factorising, 0);
  EXPECT_THAT(watched.reason, HasSubstr("sparse Cholesky from there on"));
  EXPECT_EQ(summary.linear_solver_type_used, ceres::SPARSE_NORMAL_CHOLESKY);
  EXPECT_TRUE(summary.IsSolutionUsable());
  EXPECT_EQ(summary.initial_cost, factorised.initial_cost);
  for (size_t k = 0; k < summary.iterations.size(); ++k) {
    EXPECT_EQ(summary.iterations[k].iteration, static_cast<int>(k));
    if (k > 0) {
      EXPECT_GE(summary.iterations[k].cumulative_time_in_seconds,
                summary.iterations[k - 1].cumulative_time_in_seconds);
    }
  }
  // Iteration 1 was cgnr's (more than one CG iteration), the last the
  // factorisation's (one solve).
  ASSERT_GE(summary.iterations.size(), 3u);
  EXPECT_GE(summary.iterations[1].linear_solver_iterations, 2);
  EXPECT_EQ(summary.iterations.back().linear_solver_iterations, 1);
  EXPECT_NEAR(summary.final_cost, factorised.final_cost,
              1e-9 * factorised.final_cost);
  // A budget no step reaches leaves cgnr alone.
  LinearSolverSetup unreached = direct;
  unreached.type = ceres::CGNR;
  unreached.cg_iterations_worth_factorising = options.max_cg_iterations + 1;
  solve(&unreached, &summary);
  EXPECT_EQ(unreached.type, ceres::CGNR);
  EXPECT_EQ(summary.linear_solver_type_used, ceres::CGNR);
}

// An elimination order changes what the factorisation costs, not what it
// solves: METIS's order and its reverse reach the default's minimum.
TEST(RunCeresTest, AnEliminationOrderReachesTheSameMinimum) {
  const PoseGraph graph = Generated(GeneratorShape::kTorus, 600);
  CheckedGraph checked;
  ASSERT_TRUE(CheckGraph(graph, SolveOptions(), &checked).ok());
  const SolveOptions options;
  const auto solve = [&](const std::vector<int>& order) {
    PoseGraphProblem problem;
    EXPECT_TRUE(
        problem.Build(graph, checked, graph.poses(), {0}, options).ok());
    LinearSolverSetup setup = ChooseLinearSolverSetup(graph, {0}, options);
    setup.library = ceres::SUITE_SPARSE;
    setup.elimination_order = order;
    ceres::Solver::Summary summary;
    EXPECT_TRUE(RunCeresOn(options, &setup, &problem, &summary).ok());
    EXPECT_TRUE(summary.IsSolutionUsable()) << summary.message;
    return summary.final_cost;
  };
  const FreeVertices free = NumberFreeVertices(graph.num_vertices(), {0});
  const std::vector<int> nested = NestedDissectionOrder(
      free.count(), FreeCouplings(graph.topology(), free));
  ASSERT_EQ(static_cast<int>(nested.size()), free.count());
  std::vector<int> order(graph.num_vertices(), -1), reversed = order;
  for (int v = 1; v < graph.num_vertices(); ++v) {
    order[v] = nested[free.position[v]];
    reversed[v] = free.count() - 1 - order[v];
  }
  const double plain = solve({});
  EXPECT_NEAR(solve(order), plain, 1e-9 * plain);
  EXPECT_NEAR(solve(reversed), plain, 1e-9 * plain);
}

TEST(CeresThreadsTest, OnePerShareOfResidualsWithinTheHardware) {
  EXPECT_EQ(CeresThreads(3, 10, 2), 3);  // given: kept, even above hardware
  EXPECT_EQ(CeresThreads(0, 0, 8), 1);
  EXPECT_EQ(CeresThreads(0, kResidualsPerCeresThread - 1, 8), 1);
  EXPECT_EQ(CeresThreads(0, 2 * kResidualsPerCeresThread, 8), 2);
  EXPECT_EQ(CeresThreads(0, 5 * kResidualsPerCeresThread + 7, 8), 5);
  EXPECT_EQ(CeresThreads(0, 100 * kResidualsPerCeresThread, 8), 8);
  EXPECT_EQ(CeresThreads(0, 100 * kResidualsPerCeresThread, 0), 1);
}

TEST(RunCeresTest, ASmallProblemRunsOnOneThreadUnlessTold) {
  const PoseGraph graph = Generated(GeneratorShape::kSphere, 30);
  CheckedGraph checked;
  ASSERT_TRUE(CheckGraph(graph, SolveOptions(), &checked).ok());
  for (const int requested : {0, 2}) {
    PoseGraphProblem problem;
    ASSERT_TRUE(
        problem.Build(graph, checked, graph.poses(), {0}, SolveOptions()).ok());
    SolveOptions options;
    options.num_threads = requested;
    options.max_iterations = 1;
    LinearSolverSetup setup = ChooseLinearSolverSetup(graph, {0}, options);
    ceres::Solver::Summary summary;
    ASSERT_TRUE(RunCeresOn(options, &setup, &problem, &summary).ok());
    EXPECT_EQ(summary.num_threads_given, requested == 0 ? 1 : requested);
  }
}

}  // namespace
}  // namespace internal
}  // namespace liegraph
