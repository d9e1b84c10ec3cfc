// Solve(): the chain of stages (internal/solve_stages.h), and the checks of
// SolveOptions.
#include "liegraph/solver/solve.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>
#include <utility>

#include "liegraph/solver/chordal_newton.h"
#include "liegraph/solver/initialize.h"
#include "liegraph/solver/internal/certified_solve.h"
#include "liegraph/solver/internal/openmp_thread_cap.h"
#include "liegraph/solver/internal/solve_stages.h"
#include "liegraph/solver/internal/tree_innovations.h"
#include "liegraph/solver/metrics.h"

namespace liegraph {
namespace {

std::string Number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// "name must be <what> (got value)" unless ok.
Status Require(bool ok, const char* name, const char* what, double value) {
  if (ok) return Status::Ok();
  return InvalidArgumentError(std::string(name) + " must be " + what +
                              " (got " + Number(value) + ")");
}

bool NonNegativeFinite(double x) { return std::isfinite(x) && x >= 0; }

}  // namespace

Status ValidateSolveOptions(const SolveOptions& o) {
  const Status checks[] = {
      Require(std::isfinite(o.loss_scale) && o.loss_scale > 0, "loss_scale",
              "> 0", o.loss_scale),
      Require(o.max_iterations >= 0, "max_iterations", ">= 0",
              o.max_iterations),
      Require(o.num_threads >= 0, "num_threads", ">= 0", o.num_threads),
      Require(o.openmp_threads >= 0, "openmp_threads", ">= 0",
              o.openmp_threads),
      Require(o.cg_tolerance > 0 && o.cg_tolerance < 1, "cg_tolerance",
              "in (0, 1)", o.cg_tolerance),
      Require(o.max_cg_iterations >= 1, "max_cg_iterations", ">= 1",
              o.max_cg_iterations),
      Require(NonNegativeFinite(o.function_tolerance.value_or(0)),
              "function_tolerance", "finite and >= 0",
              o.function_tolerance.value_or(0)),
      Require(NonNegativeFinite(o.gradient_tolerance), "gradient_tolerance",
              "finite and >= 0", o.gradient_tolerance),
      Require(NonNegativeFinite(o.parameter_tolerance), "parameter_tolerance",
              "finite and >= 0", o.parameter_tolerance),
      Require(std::isfinite(o.initial_trust_region_radius) &&
                  o.initial_trust_region_radius > 0,
              "initial_trust_region_radius", "finite and > 0",
              o.initial_trust_region_radius),
      Require(o.max_trust_region_radius >= o.initial_trust_region_radius,
              "max_trust_region_radius", ">= initial_trust_region_radius",
              o.max_trust_region_radius),
      Require(o.inlier_threshold > 0 && o.inlier_threshold < 1,
              "inlier_threshold", "in (0, 1)", o.inlier_threshold),
      Require(
          o.inlier_scale_margin >= 1 && std::isfinite(o.inlier_scale_margin),
          "inlier_scale_margin", ">= 1", o.inlier_scale_margin),
      Require(std::isfinite(o.gnc_mu_step) && o.gnc_mu_step > 1, "gnc_mu_step",
              "finite and > 1", o.gnc_mu_step),
      Require(o.gnc_max_iterations >= 1, "gnc_max_iterations", ">= 1",
              o.gnc_max_iterations),
      Require(o.certify_tolerance > 0 && o.certify_tolerance < 1,
              "certify_tolerance", "in (0, 1)", o.certify_tolerance),
      Require(o.staircase_max_rank >= 3 && o.staircase_max_rank <= 50,
              "staircase_max_rank", "in [3, 50]", o.staircase_max_rank),
  };
  for (const Status& status : checks)
    if (!status.ok()) return status;
  if (o.robust != Robust::kNone && o.loss != Loss::kNone)
    return InvalidArgumentError("loss must be none with robust " +
                                std::string(NameOf(o.robust)) +
                                " (GNC's surrogate is the robust loss)");
  if (o.robust != Robust::kNone && o.objective == Objective::kChordal)
    return InvalidArgumentError(
        "robust " + std::string(NameOf(o.robust)) +
        " needs whitened residuals: objective se3log, so3r3log, se2log or "
        "g2o, not chordal");
  if (o.preconditioner == Preconditioner::kSubgraph && o.linear_solver &&
      *o.linear_solver != ceres::CGNR)
    return InvalidArgumentError(
        "preconditioner subgraph is for linear_solver cgnr (got " +
        std::string(NameOf(*o.linear_solver)) + ")");
  if (o.chordal_solver == ChordalSolver::kNewton) {
    if (o.objective != Objective::kChordal)
      return InvalidArgumentError(
          "chordal_solver newton needs objective chordal (got " +
          std::string(NameOf(o.objective)) + ")");
    if (o.loss != Loss::kNone)
      return InvalidArgumentError(
          "chordal_solver newton needs loss none (it minimises the "
          "least-squares objective)");
  }
  if (o.certify && o.objective == Objective::kChordal && o.loss != Loss::kNone)
    return InvalidArgumentError(
        "certify needs loss none with objective chordal: the certificate is "
        "for the least-squares SE-Sync objective");
  if (o.certify && o.robust != Robust::kNone)
    return InvalidArgumentError(
        "certify needs robust none: the certificate is for the least-squares "
        "SE-Sync objective over every edge");
  if (internal::UsesTrustedTreeStart(o) && o.init == Initialization::kFile)
    return InvalidArgumentError(
        "gnc_start trusted_tree makes its own start from the trusted edges: "
        "init must not be file");
  return Status::Ok();
}

namespace {

// Reports the phases of Solve() as they begin and end (PhaseProgress).
class PhaseClock {
 public:
  explicit PhaseClock(const SolveOptions& options) : options_(options) {}
  void Begin(const char* phase) {
    phase_ = phase;
    start_ = std::chrono::steady_clock::now();
    if (options_.on_phase) options_.on_phase({phase_, false, 0});
  }
  // The phase's seconds.
  double End() {
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_)
            .count();
    if (options_.on_phase) options_.on_phase({phase_, true, seconds});
    return seconds;
  }

 private:
  const SolveOptions& options_;
  const char* phase_ = "";
  std::chrono::steady_clock::time_point start_;
};

// The trusted-tree start's classification (ClassifyAtTreeStart); GNC goes
// on from μ = 1 (RunRobustStages).
void ClassifyAtTrustedTreeStart(const PoseGraph& graph,
                                const SolveOptions& options,
                                const internal::PoseGraphProblem& problem,
                                internal::RobustStart* start) {
  if (!internal::UsesTrustedTreeStart(options)) return;
  start->outliers = internal::ClassifyAtTreeStart(
      internal::TrustedEdgeMask(graph, options), problem.SquaredResiduals(),
      ChiSquareQuantile(options.inlier_threshold, SE3d::kDof), start->noise);
  start->mu = 1;
}

// A robust start's outliers begin at weight 0, out of the problem
// (RunRobustStages goes on from there).
void LeaveOutStartOutliers(const PoseGraph& graph, const SolveOptions& options,
                           const internal::RobustStart& start,
                           internal::PoseGraphProblem* problem) {
  if (start.outliers.empty()) return;
  for (size_t e = 0; e < start.outliers.size(); ++e)
    if (start.outliers[e]) problem->weights()[e] = 0;
  problem->SetActiveEdges(internal::ActiveEdges(
      graph, problem->weights(), internal::TrustedEdgeMask(graph, options)));
}

// Newton needs a factorisation of the 6n × 6n Hessian: with auto, only
// where the linear solver choice would factor (not CGNR's large graphs).
bool UsesChordalNewton(const PoseGraph& graph, const std::vector<int>& anchors,
                       const SolveOptions& options) {
  if (!internal::MayUseChordalNewton(options)) return false;
  if (options.chordal_solver == ChordalSolver::kNewton) return true;
  return internal::ChooseLinearSolverSetup(graph, anchors, options).type ==
         ceres::SPARSE_NORMAL_CHOLESKY;
}

// The chordal objective's weights of every edge, refused as
// PoseGraphProblem::Build refuses them for Ceres.
Status CheckChordalWeights(const PoseGraph& graph) {
  for (const Edge& edge : graph.edges()) {
    if (!CanWeightChordal(ChordalWeightsOf(edge.information)))
      return InvalidInputError(internal::EdgeLocation(graph, edge) +
                               "information cannot weight the chordal "
                               "objective");
  }
  return Status::Ok();
}

// Objective chordal by Newton's method (chordal_newton.h) instead of the
// Ceres problem: the report's solve fields from its summary, its
// iterations as Ceres-style iteration summaries (cost ½f) for the trace and
// the progress callback.
Status SolveByChordalNewton(const PoseGraph& graph, const SolveOptions& options,
                            const std::vector<int>& anchors,
                            std::vector<SE3d> poses, SolveReport* result) {
  Status status = CheckChordalWeights(graph);
  if (!status.ok()) return status;
  ChordalNewtonOptions newton;
  newton.max_iterations = options.max_iterations;
  newton.function_tolerance =
      options.function_tolerance.value_or(newton.function_tolerance);
  // Newton measures ∇f, Ceres the gradient of its cost ½f.
  newton.gradient_tolerance = 2 * options.gradient_tolerance;
  newton.cancel = options.cancel;
  std::vector<ceres::IterationSummary>& trace = result->summary.iterations;
  newton.on_iteration = [&](const ChordalNewtonIteration& it) {
    ceres::IterationSummary summary;
    summary.iteration = it.iteration;
    summary.cost = 0.5 * it.objective;
    summary.gradient_max_norm = 0.5 * it.gradient_max_norm;
    summary.step_norm = it.step_norm;
    summary.cumulative_time_in_seconds = it.cumulative_seconds;
    summary.step_is_successful = it.accepted;
    trace.push_back(summary);
    if (options.on_iteration) options.on_iteration(summary);
  };
  std::vector<SE3d> initial_poses = poses;
  ChordalNewtonSummary summary;
  status = SolveChordalNewton(graph, anchors, newton, &poses, &summary);
  if (!status.ok()) return status;
  result->chordal_newton = true;
  result->summary.num_threads_used = 1;
  result->summary.termination_type =
      summary.termination == "FAILURE" ? ceres::FAILURE : ceres::CONVERGENCE;
  result->summary.message = "chordal_solver newton: " + summary.message;
  result->iterations = static_cast<int>(summary.iterations.size()) - 1;
  result->termination = summary.termination;
  result->message = summary.message;
  result->interrupted = summary.termination == "INTERRUPTED";
  result->usable = summary.termination != "FAILURE";
  result->solve_seconds = summary.seconds;
  result->linear_solver_seconds = summary.linear_solver_seconds;
  result->evaluation_seconds = summary.seconds - summary.linear_solver_seconds;
  result->initial_cost = 0.5 * summary.initial_objective;
  result->final_cost = 0.5 * summary.final_objective;
  result->linear_solver = ceres::SPARSE_NORMAL_CHOLESKY;
  result->sparse_library = ceres::SUITE_SPARSE;
  result->linear_solver_reason =
      "chordal_solver newton: CHOLMOD on the exact Hessian";
  result->function_tolerance = newton.function_tolerance;
  result->g2o_chi2_initial = G2oChi2(graph, initial_poses);
  result->g2o_chi2_final = G2oChi2(graph, poses);
  result->chordal_initial = summary.initial_objective;
  result->chordal_final = summary.final_objective;
  result->initial_poses = std::move(initial_poses);
  result->poses = std::move(poses);
  return Status::Ok();
}

// The kept edges (the robust solve's weights, held edges and all) solved
// once more from its solution with the file's own information, so that the
// answer is their least-squares solution and its costs are the file's.
Status RefitWithFileInformation(
    const PoseGraph& graph, const internal::CheckedGraph& checked,
    const std::vector<int>& anchors, const SolveOptions& options,
    const internal::PoseGraphProblem& classified,
    internal::PoseGraphProblem* refit, internal::LinearSolverSetup* setup,
    ceres::Solver::Summary* summary, internal::SolveTotals* totals) {
  Status status =
      refit->Build(graph, checked, classified.Poses(), anchors, options);
  if (!status.ok()) return status;
  std::copy(classified.weights().begin(), classified.weights().end(),
            refit->weights().begin());
  refit->SetActiveEdges(classified.active_edges());
  *setup = internal::ChooseLinearSolverSetup(graph, anchors, options,
                                             refit->active_edges());
  status = internal::RunCeresOn(options, setup, refit, summary);
  if (!status.ok()) return status;
  totals->Add(*summary);
  return Status::Ok();
}

Status Cancelled(const char* phase) {
  return CancelledError(std::string("interrupted during the ") + phase);
}

}  // namespace

Status Solve(const PoseGraph& graph, const SolveOptions& options,
             SolveReport* report) {
  return internal::SolveAndCertify(graph, options, report,
                                   &internal::SolveUncertified);
}

namespace internal {

Status SolveUncertified(const PoseGraph& graph, const SolveOptions& given,
                        SolveReport* report) {
  Status status = ValidateSolveOptions(given);
  if (!status.ok()) return status;
  const SolveOptions options = internal::ResolveGncStart(graph, given, false);
  PhaseClock clock(options);
  SolveReport result;
  result.gnc_start = options.gnc_start;
  clock.Begin("check");
  internal::CheckedGraph checked;
  status = internal::CheckGraph(graph, options, &checked);
  if (!status.ok()) return status;
  result.check_seconds = clock.End();
  if (IsCancelled(options.cancel)) return Cancelled("check");

  // SuiteSparse's OpenMP threads, for the whole solve: the chordal
  // initialisation factors with CHOLMOD too.
  const internal::OpenMpThreadCap cap(options.openmp_threads);
  result.components = checked.components();
  result.information_clamped = checked.clamped_edges();
  const std::vector<int> anchors =
      GaugeVertices(graph, options.fix_each_component);
  result.fixed_vertices = static_cast<int>(anchors.size());

  clock.Begin("init");
  std::vector<SE3d> poses;
  internal::RobustStart start;
  status = internal::InitialPoses(graph, anchors, options, &poses, &start);
  if (!status.ok()) return status;
  result.init_seconds = clock.End();
  if (UsesChordalNewton(graph, anchors, options)) {
    if (IsCancelled(options.cancel)) return Cancelled("init");
    clock.Begin("solve");
    status = SolveByChordalNewton(graph, options, anchors, std::move(poses),
                                  &result);
    if (!status.ok()) return status;
    clock.End();
    *report = std::move(result);
    return Status::Ok();
  }

  clock.Begin("build");
  // With the start's noise the robust solve classifies on the information
  // corrected by its scales (RobustStart::noise), and the kept edges are
  // solved once more with the file's at the end (RefitWithFileInformation).
  const bool corrected = start.noise.valid;
  const internal::CheckedGraph classifying =
      corrected ? checked.WithScaledBlocks(graph, start.noise.translation_scale,
                                           start.noise.rotation_scale)
                : internal::CheckedGraph();
  internal::PoseGraphProblem problem;
  status = problem.Build(graph, corrected ? classifying : checked, poses,
                         anchors, options);
  if (!status.ok()) return status;
  // Read back from the blocks: exactly where the optimiser starts.
  std::vector<SE3d> initial_poses = problem.Poses();
  ClassifyAtTrustedTreeStart(graph, options, problem, &start);
  LeaveOutStartOutliers(graph, options, start, &problem);
  result.start_gnc_iterations = start.iterations;
  internal::LinearSolverSetup setup = internal::ChooseLinearSolverSetup(
      graph, anchors, options, problem.active_edges());
  result.build_seconds = clock.End();
  if (IsCancelled(options.cancel)) return Cancelled("build");

  clock.Begin("solve");
  status = internal::RunCeresOn(options, &setup, &problem, &result.summary);
  if (!status.ok()) return status;
  internal::SolveTotals totals;
  totals.Add(result.summary);
  result.interrupted = IsCancelled(options.cancel);
  if (options.robust != Robust::kNone && !result.interrupted) {
    const auto run = [&](const internal::GncPass& pass) {
      return internal::RunGnc(graph, options, pass, anchors, &problem, &setup,
                              &result.summary, &totals, &result);
    };
    result.inlier_translation_scale = start.noise.translation_scale;
    result.inlier_rotation_scale = start.noise.rotation_scale;
    status = internal::RunRobustStagesWithScale(
        options, SE3d::kDof,
        graph.num_vertices() - static_cast<int>(anchors.size()),
        internal::TrustedEdgeMask(graph, options), start.outliers, start.mu,
        corrected ? internal::kStartThresholdMargin : 1.0,
        [&] { return problem.SquaredResiduals(); }, run, &result);
    if (!status.ok()) return status;
  }
  std::optional<internal::PoseGraphProblem> refit;
  if (corrected && !result.interrupted) {
    refit.emplace();
    status =
        RefitWithFileInformation(graph, checked, anchors, options, problem,
                                 &*refit, &setup, &result.summary, &totals);
    if (!status.ok()) return status;
  }
  clock.End();
  internal::FillReport(graph, setup, std::move(initial_poses),
                       refit ? refit->Poses() : problem.Poses(), &result);
  internal::CopyTotals(totals, &result);
  *report = std::move(result);
  return Status::Ok();
}

}  // namespace internal
}  // namespace liegraph
