// SolveOptions::certify for the 3-D and planar solves: the chordal stage
// (when the objective is not chordal), the certificate, and the final
// solve from the certified poses.
#ifndef LIEGRAPH_SOLVER_INTERNAL_CERTIFIED_SOLVE_H_
#define LIEGRAPH_SOLVER_INTERNAL_CERTIFIED_SOLVE_H_

#include <chrono>
#include <utility>

#include "liegraph/core/pose_graph.h"
#include "liegraph/core/status.h"
#include "liegraph/solver/certificate.h"
#include "liegraph/solver/solve.h"

namespace liegraph {
namespace internal {

// Certifies report->poses; phase "certify".
template <typename Graph, typename Report>
Status CertifyReport(const Graph& graph, const SolveOptions& options,
                     Report* report) {
  if (options.on_phase) options.on_phase({"certify", false, 0});
  CertifyOptions certify;
  certify.relative_tolerance = options.certify_tolerance;
  Certificate certificate;
  const Status status =
      CertifyChordal(graph, report->poses, certify, &certificate);
  if (!status.ok()) return status;
  if (options.on_phase)
    options.on_phase({"certify", true, certificate.seconds});
  report->certificate = std::move(certificate);
  return Status::Ok();
}

// `into` goes on as `more`, a solve started from its poses: where it ended
// and the sums of both.
template <typename Report>
void AppendContinuation(Report&& more, Report* into) {
  into->poses = std::move(more.poses);
  into->usable = more.usable;
  into->termination = std::move(more.termination);
  into->interrupted = more.interrupted;
  into->message = std::move(more.message);
  into->iterations += more.iterations;
  into->solve_seconds += more.solve_seconds;
  into->evaluation_seconds += more.evaluation_seconds;
  into->linear_solver_seconds += more.linear_solver_seconds;
  into->final_cost = more.final_cost;
  into->g2o_chi2_final = more.g2o_chi2_final;
  into->chordal_final = more.chordal_final;
  into->summary = std::move(more.summary);
}

// Within this factor of −η a failed certificate is taken for a solve that
// stopped a little early rather than for a local minimum (kitti_00 stops
// at λ_min ≈ −10 η; the saddles and local minima of the tests and torus3D
// from its file's start are 10⁶ η and more below).
inline constexpr double kPolishWithin = 1e3;

// Certifies a chordal solve's report; if that fails close to the
// tolerance, polishes it first: a solve of the chordal objective may stop
// (function_tolerance) where the poses are not critical enough for the
// certificate (λ_min a little below −η), so it goes on with every
// tolerance at its floor until the cost stops falling, and certifies again.
// A local minimum stays not certified.
template <typename Graph, typename Report, typename SolveOnce>
Status CertifyChordalReport(const Graph& graph, const SolveOptions& options,
                            SolveOnce solve_once, Report* report) {
  if (report->interrupted) return Status::Ok();  // no certificate
  Status status = CertifyReport(graph, options, report);
  if (!status.ok() || report->certificate->certified) return status;
  const Certificate& first = *report->certificate;
  if (!(first.min_eigenvalue > -kPolishWithin * first.eta)) return status;
  SolveOptions polish = options;
  polish.objective = Objective::kChordal;
  polish.init = Initialization::kFile;
  polish.function_tolerance = 1e-16;
  polish.gradient_tolerance = 0;
  polish.parameter_tolerance = 0;
  Report polished;
  status = solve_once(graph.WithPoses(report->poses), polish, &polished);
  if (!status.ok()) return status;
  report->certificate_polish_iterations = polished.iterations;
  AppendContinuation(std::move(polished), report);
  if (report->interrupted) return Status::Ok();
  const double first_seconds = report->certificate->seconds;
  status = CertifyReport(graph, options, report);
  if (status.ok()) report->certificate->seconds += first_seconds;
  return status;
}

// `options` are those the solve runs with (for planar graphs
// PlanarOptions'). solve_once(graph, options, report) is the solve without
// certification.
template <typename Graph, typename Report, typename SolveOnce>
Status SolveAndCertify(const Graph& graph, const SolveOptions& options,
                       Report* report, SolveOnce solve_once) {
  if (!options.certify) return solve_once(graph, options, report);
  Status status = ValidateSolveOptions(options);
  if (!status.ok()) return status;
  Report result;
  if (options.objective == Objective::kChordal) {
    status = solve_once(graph, options, &result);
    if (!status.ok()) return status;
    result.certificate_of = "solution";
    status = CertifyChordalReport(graph, options, solve_once, &result);
    if (!status.ok()) return status;
    *report = std::move(result);
    return Status::Ok();
  }
  SolveOptions stage_options = options;
  stage_options.objective = Objective::kChordal;
  const auto start = std::chrono::steady_clock::now();
  Report stage;
  status = solve_once(graph, stage_options, &stage);
  if (status.ok())
    status = CertifyChordalReport(graph, stage_options, solve_once, &stage);
  if (!status.ok()) return status;
  const double stage_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  if (stage.interrupted) {
    // The chordal stage's iterate, reported as what it is.
    stage.certificate_of = "chordal_stage";
    *report = std::move(stage);
    return Status::Ok();
  }
  SolveOptions final_options = options;
  final_options.init = Initialization::kFile;
  status = solve_once(graph.WithPoses(stage.poses), final_options, &result);
  if (!status.ok()) return status;
  result.certificate = std::move(stage.certificate);
  result.certificate_of = "chordal_stage";
  result.chordal_stage_iterations = stage.iterations;
  result.certificate_polish_iterations = stage.certificate_polish_iterations;
  result.chordal_stage_seconds = stage_seconds;
  *report = std::move(result);
  return Status::Ok();
}

}  // namespace internal
}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_INTERNAL_CERTIFIED_SOLVE_H_
