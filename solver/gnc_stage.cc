// Stage 6b of Solve(): graduated non-convexity (robust.h, internal/gnc.h).
#include <algorithm>
#include <cmath>
#include <limits>

#include "liegraph/core/graph_algorithms.h"
#include "liegraph/solver/internal/consistent_groups.h"
#include "liegraph/solver/internal/gnc.h"
#include "liegraph/solver/internal/solve_stages.h"

namespace liegraph {
namespace internal {
namespace {

// Σ w ‖r‖².
double WeightedCost(const std::vector<double>& weights,
                    const std::vector<double>& squared) {
  double cost = 0;
  for (size_t e = 0; e < weights.size(); ++e) cost += weights[e] * squared[e];
  return cost;
}

}  // namespace

GncStep MakeGncStep(int iteration, double mu,
                    const std::vector<double>& weights,
                    const std::vector<double>& squared, int solves) {
  GncStep step;
  step.iteration = iteration;
  step.mu = mu;
  for (const double w : weights) (w >= 0.5 ? step.inliers : step.outliers)++;
  step.solves = solves;
  step.cost = WeightedCost(weights, squared);
  return step;
}

void SolveTotals::Add(const ceres::Solver::Summary& s) {
  if (solves++ == 0) initial_cost = s.initial_cost;
  iterations += std::max(0, static_cast<int>(s.iterations.size()) - 1);
  solve_seconds += s.total_time_in_seconds;
  evaluation_seconds += s.residual_evaluation_time_in_seconds +
                        s.jacobian_evaluation_time_in_seconds;
  linear_solver_seconds += s.linear_solver_time_in_seconds;
}

std::vector<char> EdgeMaskOf(const std::vector<int>& edges, size_t size) {
  std::vector<char> mask(size, 0);
  for (const int e : edges) mask[e] = 1;
  return mask;
}

std::optional<NoiseFit> EstimatedNoise(const std::vector<double>& squared,
                                       const std::vector<char>& excluded,
                                       const std::vector<char>& trusted,
                                       int dof, double threshold,
                                       int free_vertices,
                                       const SolveOptions& options) {
  // 1 − h̄: from the residuals in the solution to the innovations TLS
  // compares with the threshold, and from a held-out edge's prediction
  // residual, (1 − h)⁻¹ of its innovation, to what it would leave in.
  const auto in_solution =
      static_cast<double>(std::count(excluded.begin(), excluded.end(), 0));
  const double redundancy =
      1 - static_cast<double>(free_vertices) / std::max(in_solution, 1.0);
  if (!(redundancy > kMinimumRedundancy)) return std::nullopt;
  std::vector<double> fitted;
  fitted.reserve(squared.size());
  for (size_t e = 0; e < squared.size(); ++e) {
    if (trusted[e]) continue;
    if (!excluded[e]) {
      fitted.push_back(squared[e]);
    } else if (redundancy * squared[e] <= kHeldOutFitBound * threshold) {
      fitted.push_back(redundancy * redundancy * squared[e]);
    }
  }
  NoiseFit fit = FitResidualNoise(fitted, dof, options.inlier_threshold);
  if (!fit.valid) return std::nullopt;
  fit.scale /= redundancy;
  fit.threshold *= options.inlier_scale_margin / redundancy;
  return fit;
}

EdgeMask ActiveEdges(const PoseGraph& graph, const std::vector<double>& weights,
                     const std::vector<char>& trusted) {
  EdgeMask wanted(graph.num_edges(), 1);
  for (int e = 0; e < graph.num_edges(); ++e)
    wanted[e] = trusted[e] || weights[e] > kInactiveWeight;
  return KeepConnected(graph.topology(), std::move(wanted));
}

GroupTest GroupTestOf(
    const SolveOptions& options, int dof, double noise_scale, double tail_dof,
    double threshold, std::function<std::function<void()>()> checkpoint,
    std::function<std::vector<std::vector<int>>(const std::vector<double>&)>
        kept_groups) {
  GroupTest test;
  test.probability = options.inlier_threshold;
  test.dof = dof;
  test.scale = noise_scale;
  test.tail_dof = tail_dof;
  test.floor = threshold;
  test.checkpoint = std::move(checkpoint);
  test.kept_groups = std::move(kept_groups);
  return test;
}

GncSchedule GncScheduleOf(const GncPass& pass, const SolveOptions& options,
                          int dof, double inlier_scale_factor) {
  GncSchedule schedule;
  schedule.kind = pass.kind;
  schedule.threshold =
      ChiSquareQuantile(options.inlier_threshold, dof) * inlier_scale_factor;
  schedule.mu_step = options.gnc_mu_step;
  schedule.max_iterations = options.gnc_max_iterations;
  schedule.initial_mu = pass.initial_mu;
  schedule.cost_tolerance = pass.cost_tolerance;
  schedule.readmit = pass.kind == Robust::kGncTls;
  return schedule;
}

Status RunGnc(const PoseGraph& graph, const SolveOptions& options,
              const GncPass& pass, const std::vector<int>& anchors,
              PoseGraphProblem* problem, LinearSolverSetup* setup,
              ceres::Solver::Summary* summary, SolveTotals* totals,
              SolveReport* report) {
  const Robust kind = pass.kind;
  const std::vector<char> trusted = TrustedEdgeMask(graph, options);
  GncSchedule schedule =
      GncScheduleOf(pass, options, 6, report->inlier_scale_factor);
  if (schedule.readmit)
    schedule.consistent_groups = [&graph, &trusted, problem,
                                  bound =
                                      kReadmissionBound * schedule.threshold](
                                     const std::vector<double>& weights) {
      return ConsistentHeldOutGroups(graph, problem->Poses(), weights, trusted,
                                     bound);
    };
  // The problem as it is (poses, weights, the edges it holds), the setup
  // chosen for those and the last solve's summary, which the report shows.
  if (schedule.readmit)
    schedule.checkpoint = [problem, setup, summary] {
      return [problem, setup, summary, blocks = problem->blocks(),
              weights = problem->weights(), active = problem->active_edges(),
              saved_setup = *setup, saved_summary = *summary] {
        problem->RestoreBlocks(blocks);
        std::copy(weights.begin(), weights.end(), problem->weights().begin());
        problem->SetActiveEdges(active);
        *setup = saved_setup;
        *summary = saved_summary;
      };
    };
  std::vector<double> squared = problem->SquaredResiduals();
  const auto solve = [&](const std::vector<double>& weights) {
    // Copied into the weights' own buffer, which the weight losses point at.
    std::copy(weights.begin(), weights.end(), problem->weights().begin());
    if (problem->SetActiveEdges(ActiveEdges(graph, weights, trusted)))
      *setup = ChooseLinearSolverSetup(graph, anchors, options,
                                       problem->active_edges());
    const Status status = RunCeresOn(options, setup, problem, summary,
                                     pass.min_function_tolerance);
    if (!status.ok()) return status;
    totals->Add(*summary);
    if (IsCancelled(options.cancel))
      return CancelledError("interrupted during graduated non-convexity");
    return Status::Ok();
  };
  const auto residuals = [problem] { return problem->SquaredResiduals(); };
  const auto on_step = [&](int iteration, double mu,
                           const std::vector<double>& weights,
                           const std::vector<double>& step_squared) {
    if (options.on_gnc_step)
      options.on_gnc_step(
          MakeGncStep(iteration, mu, weights, step_squared, totals->solves));
  };
  GncOutcome outcome;
  Status status = RunGncSchedule(schedule, trusted, std::move(squared), solve,
                                 residuals, on_step, &outcome);
  if (status.ok() && pass.test_groups) {
    int rejected = 0;
    status = RejectInconsistentGroups(
        GroupTestOf(options, 6, report->inlier_noise_scale,
                    report->inlier_tail_dof, schedule.threshold,
                    schedule.checkpoint,
                    [&graph, &trusted, problem,
                     bound = kReadmissionBound * schedule.threshold](
                        const std::vector<double>& weights) {
                      return ConsistentKeptGroups(graph, problem->Poses(),
                                                  weights, trusted, bound);
                    }),
        trusted, solve, residuals, &outcome.weights, &outcome.squared,
        &rejected);
    report->group_rejected_edges += rejected;
  }
  if (status.code() == StatusCode::kCancelled) {
    report->interrupted = true;
  } else if (!status.ok()) {
    return status;
  }
  report->inlier_threshold_squared = schedule.threshold;
  report->edge_weights = outcome.weights;
  report->outlier_edges.clear();
  for (int e = 0; e < graph.num_edges(); ++e)
    if (IsGncOutlier(kind, outcome.weights[e], outcome.squared[e],
                     schedule.threshold))
      report->outlier_edges.push_back(e);
  report->gnc_iterations += outcome.iterations;
  report->gnc_solves = totals->solves;
  return Status::Ok();
}

}  // namespace internal
}  // namespace liegraph
