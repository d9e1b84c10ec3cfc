// SolveOptions::certify for the 3-D and planar solves: the chordal stage
// (when the objective is not chordal), the certificate, and the final
// solve from the certified poses.
#ifndef LIEGRAPH_SOLVER_INTERNAL_CERTIFIED_SOLVE_H_
#define LIEGRAPH_SOLVER_INTERNAL_CERTIFIED_SOLVE_H_

#include <ceres/iteration_callback.h>

#include <algorithm>
#include <chrono>
#include <type_traits>
#include <utility>
#include <vector>

#include "liegraph/core/pose_graph.h"
#include "liegraph/core/status.h"
#include "liegraph/solver/certificate.h"
#include "liegraph/solver/initialize.h"
#include "liegraph/solver/internal/openmp_thread_cap.h"
#include "liegraph/solver/solve.h"
#include "liegraph/solver/staircase.h"

namespace liegraph {
namespace internal {

// Solve() without SolveOptions::certify's chordal stage and certificate.
Status SolveUncertified(const PoseGraph& graph, const SolveOptions& options,
                        SolveReport* report);

// Certifies report->poses (phase "certify"); an unusable solve gets no
// certificate. Interrupted during it, the report is marked interrupted and
// keeps its poses, without a certificate.
template <typename Graph, typename Report>
Status CertifyReport(const Graph& graph, const SolveOptions& options,
                     Report* report) {
  report->certificate.reset();
  if (!report->usable) return Status::Ok();
  if (options.on_phase) options.on_phase({"certify", false, 0});
  const OpenMpThreadCap cap(options.openmp_threads);
  CertifyOptions certify;
  certify.relative_tolerance = options.certify_tolerance;
  certify.cancel = options.cancel;
  Certificate certificate;
  const Status status =
      CertifyChordal(graph, report->poses, certify, &certificate);
  if (options.on_phase)
    options.on_phase({"certify", true, certificate.seconds});
  if (status.code() == StatusCode::kCancelled) {
    report->interrupted = true;
    report->termination = "INTERRUPTED";
    return Status::Ok();
  }
  if (!status.ok()) return status;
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
  std::vector<ceres::IterationSummary> trace =
      std::move(into->summary.iterations);
  trace.insert(trace.end(), more.summary.iterations.begin(),
               more.summary.iterations.end());
  into->summary = std::move(more.summary);
  into->summary.iterations = std::move(trace);  // both solves' iterations
}

// Within this factor of −η a failed certificate is taken for a solve that
// stopped a little early rather than for a local minimum (kitti_00 stops
// at λ_min ≈ −10 η; the saddles and local minima of the tests and torus3D
// from its file's start are 10⁶ η and more below).
inline constexpr double kPolishWithin = 1e3;

// The chordal objective from report->poses with every tolerance at its
// floor, appended to the report (AppendContinuation): the polish of poses
// that are nearly critical, and the report's costs for the staircase's.
template <typename Graph, typename Report, typename SolveOnce>
Status PolishChordal(const Graph& graph, const SolveOptions& options,
                     SolveOnce solve_once, Report* report) {
  SolveOptions polish = options;
  polish.objective = Objective::kChordal;
  polish.init = Initialization::kFile;
  polish.function_tolerance = 1e-16;
  polish.gradient_tolerance = 0;
  polish.parameter_tolerance = 0;
  Report polished;
  const Status status =
      solve_once(graph.WithPoses(report->poses), polish, &polished);
  if (status.code() == StatusCode::kCancelled) {
    // Stopped before its first iteration: the poses stand as they are.
    report->interrupted = true;
    report->termination = "INTERRUPTED";
    return Status::Ok();
  }
  if (!status.ok()) return status;
  report->certificate_polish_iterations += polished.iterations;
  AppendContinuation(std::move(polished), report);
  return Status::Ok();
}

// Climbs the staircase from report->poses, refused by report->certificate
// (options.staircase), polishes where it ended and certifies that.
template <typename Graph, typename Report, typename SolveOnce>
Status ClimbStaircase(const Graph& graph, const SolveOptions& options,
                      SolveOnce solve_once, Report* report) {
  if (options.on_phase) options.on_phase({"staircase", false, 0});
  const OpenMpThreadCap cap(options.openmp_threads);
  StaircaseOptions staircase;
  staircase.max_rank = options.staircase_max_rank;
  staircase.certify.relative_tolerance = options.certify_tolerance;
  staircase.certify.cancel = options.cancel;
  staircase.newton.max_iterations = std::max(100, options.max_iterations);
  StaircaseSummary summary;
  auto poses = report->poses;
  Status status =
      EscapeByStaircase(graph, GaugeVertices(graph, options.fix_each_component),
                        *report->certificate, staircase, &poses, &summary);
  if (options.on_phase) options.on_phase({"staircase", true, summary.seconds});
  if (status.code() == StatusCode::kCancelled) {
    report->interrupted = true;
    report->termination = "INTERRUPTED";
    return Status::Ok();  // the refused poses and their certificate
  }
  if (!status.ok()) return status;
  const bool moved = summary.moved;
  report->staircase = std::move(summary);
  // The poses did not move: they and their refused certificate stand.
  if (!moved) return Status::Ok();
  if (IsCancelled(options.cancel)) {
    // The report's costs are of the refused poses: they and their
    // certificate stand.
    report->interrupted = true;
    report->termination = "INTERRUPTED";
    return Status::Ok();
  }
  const double first_seconds = report->certificate->seconds;
  report->certificate.reset();  // of poses the staircase moved
  report->poses = std::move(poses);
  status = PolishChordal(graph, options, solve_once, report);
  if (!status.ok() || report->interrupted) return status;
  status = CertifyReport(graph, options, report);
  if (status.ok() && report->certificate)
    report->certificate->seconds += first_seconds;
  return status;
}

// Certifies a chordal solve's report. If that fails close to the
// tolerance, polishes it first: a solve of the chordal objective may stop
// (function_tolerance) where the poses are not critical enough for the
// certificate (λ_min a little below −η), so it goes on with every
// tolerance at its floor until the cost stops falling, and certifies
// again. A local minimum or a saddle (refused far from the tolerance, or
// still after the polish) climbs the staircase when options.staircase asks
// for it, and stays not certified otherwise.
template <typename Graph, typename Report, typename SolveOnce>
Status CertifyChordalReport(const Graph& graph, const SolveOptions& options,
                            SolveOnce solve_once, Report* report) {
  if (report->interrupted) return Status::Ok();  // no certificate
  Status status = CertifyReport(graph, options, report);
  if (!status.ok() || !report->certificate || report->certificate->certified)
    return status;
  // Vertices held beyond the gauge are constraints the certificate does not
  // know: no polish or staircase makes such poses critical for the free
  // problem.
  if (report->fixed_vertices > report->components) return status;
  // A cancel before more work keeps the refused certificate.
  auto interrupted = [&] {
    if (!IsCancelled(options.cancel)) return false;
    report->interrupted = true;
    report->termination = "INTERRUPTED";
    return true;
  };
  if (report->certificate->min_eigenvalue >
      -kPolishWithin * report->certificate->eta) {
    if (interrupted()) return status;
    const double first_seconds = report->certificate->seconds;
    report->certificate.reset();  // of poses the polish moves
    status = PolishChordal(graph, options, solve_once, report);
    if (!status.ok() || report->interrupted) return status;
    status = CertifyReport(graph, options, report);
    if (!status.ok() || !report->certificate) return status;
    report->certificate->seconds += first_seconds;
    if (report->certificate->certified) return status;
  }
  const int dimension = std::is_same_v<Graph, PoseGraph> ? 3 : 2;
  if (!options.staircase || options.staircase_max_rank <= dimension ||
      report->certificate->verdict != CertificateVerdict::kNegativeCurvature ||
      report->certificate->negative_curvature_direction.empty())
    return status;
  if (interrupted()) return status;
  return ClimbStaircase(graph, options, solve_once, report);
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
  // The certificate is for least squares: the stage runs without the loss
  // the final solve may use.
  SolveOptions stage_options = options;
  stage_options.objective = Objective::kChordal;
  stage_options.loss = Loss::kNone;
  const auto start = std::chrono::steady_clock::now();
  Report stage;
  status = solve_once(graph, stage_options, &stage);
  if (status.ok())
    status = CertifyChordalReport(graph, stage_options, solve_once, &stage);
  if (!status.ok()) return status;
  const double stage_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  if (stage.interrupted || IsCancelled(options.cancel)) {
    // The chordal stage's iterate, reported as what it is.
    if (!stage.interrupted) stage.termination = "INTERRUPTED";
    stage.interrupted = true;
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
  result.staircase = std::move(stage.staircase);
  result.chordal_stage_seconds = stage_seconds;
  *report = std::move(result);
  return Status::Ok();
}

}  // namespace internal
}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_INTERNAL_CERTIFIED_SOLVE_H_
