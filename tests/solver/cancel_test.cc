// SolveOptions' progress callbacks and cancel flag: the phases come in order,
// a flag set during the optimiser stops it at the current iterate (which is
// no worse than the start), a flag set before it makes Solve() an error
// without a report, and GNC stops between its solves.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "liegraph/datasets/generate.h"
#include "liegraph/solver/solve.h"

namespace liegraph {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

PoseGraph Sphere(double outlier_ratio = 0) {
  GenerateOptions options;
  options.shape = GeneratorShape::kSphere;
  options.poses = 400;
  options.seed = 7;
  options.outlier_ratio = outlier_ratio;
  GeneratedGraph generated;
  EXPECT_TRUE(Generate(options, &generated).ok());
  return std::move(generated.graph);
}

// Tolerances that never stop the solve: only max_iterations or the flag do.
SolveOptions Endless() {
  SolveOptions options;
  options.init = Initialization::kOdometry;
  options.max_iterations = 1000;
  options.function_tolerance = 0;
  options.gradient_tolerance = 0;
  options.parameter_tolerance = 0;
  options.num_threads = 1;
  return options;
}

TEST(SolveProgress, ReportsEachPhaseBeginningAndEndingInOrder) {
  SolveOptions options;
  std::vector<std::string> events;
  std::vector<std::string> stages;
  options.on_phase = [&](const PhaseProgress& p) {
    events.push_back(p.phase + (p.finished ? " end" : " begin"));
    EXPECT_GE(p.seconds, 0);
  };
  options.on_init_stage = [&](const ChordalStageProgress& s) {
    stages.push_back(std::string(s.stage) + " " + std::to_string(s.solve));
  };
  SolveReport report;
  ASSERT_TRUE(Solve(Sphere(), options, &report).ok());
  EXPECT_THAT(events, ElementsAre("check begin", "check end", "init begin",
                                  "init end", "build begin", "build end",
                                  "solve begin", "solve end"));
  EXPECT_THAT(stages, ElementsAre("rotations 0", "translations 0"));
  EXPECT_FALSE(report.interrupted);
  EXPECT_EQ(report.termination, "CONVERGENCE");
}

TEST(SolveCancel, AFlagSetDuringTheOptimiserKeepsTheCurrentIterate) {
  CancelFlag cancel{false};
  SolveOptions options = Endless();
  options.cancel = &cancel;
  std::vector<double> costs;
  options.on_iteration = [&](const ceres::IterationSummary& it) {
    costs.push_back(it.cost);
    if (it.iteration == 3) cancel = true;
  };
  SolveReport report;
  ASSERT_TRUE(Solve(Sphere(), options, &report).ok());
  EXPECT_TRUE(report.interrupted);
  EXPECT_TRUE(report.usable);
  EXPECT_EQ(report.termination, "INTERRUPTED");
  EXPECT_EQ(report.iterations, 3);
  ASSERT_EQ(costs.size(), 4u);
  EXPECT_LT(report.final_cost, report.initial_cost);
  EXPECT_DOUBLE_EQ(report.final_cost, costs.back());
}

TEST(SolveCancel, AFlagSetBeforeTheSolveIsAnErrorWithoutAReport) {
  CancelFlag cancel{true};
  SolveOptions options;
  options.cancel = &cancel;
  SolveReport report;
  report.termination = "untouched";
  const Status status = Solve(Sphere(), options, &report);
  EXPECT_EQ(status.code(), StatusCode::kCancelled);
  EXPECT_THAT(status.message(), HasSubstr("interrupted during the check"));
  EXPECT_EQ(report.termination, "untouched");
}

TEST(SolveCancel, AFlagSetDuringTheInitialisationIsAnError) {
  CancelFlag cancel{false};
  SolveOptions options;
  options.cancel = &cancel;
  int stages = 0;
  options.on_init_stage = [&](const ChordalStageProgress&) {
    ++stages;
    cancel = true;  // after the rotations
  };
  SolveReport report;
  const Status status = Solve(Sphere(), options, &report);
  EXPECT_EQ(status.code(), StatusCode::kCancelled);
  EXPECT_THAT(status.message(), HasSubstr("chordal initialisation"));
  EXPECT_EQ(stages, 1);  // the translations never ran
}

TEST(SolveCancel, GncStopsBetweenItsSolvesWithWeightsForEveryEdge) {
  const PoseGraph graph = Sphere(0.3);
  CancelFlag cancel{false};
  SolveOptions options;
  options.robust = Robust::kGncTls;
  options.gnc_start = GncStart::kLeastSquares;
  options.cancel = &cancel;
  int steps = 0;
  options.on_gnc_step = [&](const GncStep&) {
    if (++steps == 2) cancel = true;
  };
  SolveReport report;
  ASSERT_TRUE(Solve(graph, options, &report).ok());
  EXPECT_TRUE(report.interrupted);
  EXPECT_EQ(report.termination, "INTERRUPTED");
  // The solve after step 2 stopped at its first iteration, and no step
  // came after it.
  EXPECT_EQ(steps, 2);
  EXPECT_EQ(report.edge_weights.size(), static_cast<size_t>(graph.num_edges()));

  // Uninterrupted, the same schedule takes more steps.
  SolveOptions whole = options;
  whole.cancel = nullptr;
  int whole_steps = 0;
  whole.on_gnc_step = [&](const GncStep&) { ++whole_steps; };
  SolveReport finished;
  ASSERT_TRUE(Solve(graph, whole, &finished).ok());
  EXPECT_FALSE(finished.interrupted);
  EXPECT_GT(whole_steps, 2);
}

}  // namespace
}  // namespace liegraph
