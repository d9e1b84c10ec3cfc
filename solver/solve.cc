// Solve(): the chain of stages (internal/solve_stages.h), and the checks of
// SolveOptions.
#include "liegraph/solver/solve.h"

#include <chrono>
#include <cmath>
#include <sstream>
#include <utility>

#include "liegraph/solver/initialize.h"
#include "liegraph/solver/internal/solve_stages.h"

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
  };
  for (const Status& status : checks)
    if (!status.ok()) return status;
  return Status::Ok();
}

Status Solve(const PoseGraph& graph, const SolveOptions& options,
             SolveReport* report) {
  Status status = ValidateSolveOptions(options);
  internal::CheckedGraph checked;
  if (status.ok()) status = internal::CheckGraph(graph, options, &checked);
  if (!status.ok()) return status;

  SolveReport result;
  result.components = checked.components();
  result.information_clamped = checked.clamped_edges();
  const std::vector<int> anchors =
      GaugeVertices(graph, options.fix_each_component);
  result.fixed_vertices = static_cast<int>(anchors.size());

  const auto init_start = std::chrono::steady_clock::now();
  std::vector<SE3d> poses;
  status = internal::InitialPoses(graph, anchors, options.init, &poses);
  if (!status.ok()) return status;
  result.init_seconds = std::chrono::duration<double>(
                            std::chrono::steady_clock::now() - init_start)
                            .count();

  internal::PoseGraphProblem problem;
  status = problem.Build(graph, checked, poses, anchors, options);
  if (!status.ok()) return status;
  // Read back from the blocks: exactly where the optimiser starts.
  std::vector<SE3d> initial_poses = problem.Poses();
  const internal::LinearSolverSetup setup =
      internal::ChooseLinearSolverSetup(graph, anchors, options);
  status =
      internal::RunCeres(options, setup, &problem.problem(), &result.summary);
  if (!status.ok()) return status;
  internal::FillReport(graph, setup, std::move(initial_poses), problem.Poses(),
                       &result);
  *report = std::move(result);
  return Status::Ok();
}

}  // namespace liegraph
