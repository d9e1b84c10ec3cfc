// liegraph_solve's reports and outputs (liegraph_solve_output.h).
#include "liegraph/solver/internal/liegraph_solve_output.h"

#include <sys/resource.h>

#include <vector>

#include "liegraph/core/pose_graph_builder.h"
#include "liegraph/datasets/atomic_file.h"
#include "liegraph/datasets/g2o.h"
#include "liegraph/solver/internal/blas.h"
#include "liegraph/solver/planar.h"
#include "liegraph/tools/json_object.h"

namespace liegraph {
namespace {

double PeakResidentMegabytes() {
  struct rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // Linux reports kilobytes
}

template <typename Group>
void AddRobust(const BasicSolveToolRun<Group>& run, SummaryFields* json) {
  const auto& report = run.report;
  json->Add("inlier_threshold", run.options.inlier_threshold);
  json->Add("inlier_threshold_squared", report.inlier_threshold_squared);
  json->Add("inlier_scale", NameOf(run.options.inlier_scale));
  json->Add("inlier_scale_margin", run.options.inlier_scale_margin);
  json->Add("inlier_scale_factor", report.inlier_scale_factor);
  json->Add("inlier_scale_rounds", report.inlier_scale_rounds);
  json->Add("inlier_noise_scale", report.inlier_noise_scale);
  json->Add("inlier_tail_dof", report.inlier_tail_dof);
  json->Add("inlier_translation_scale", report.inlier_translation_scale);
  json->Add("inlier_rotation_scale", report.inlier_rotation_scale);
  json->Add("group_rejected_edges", report.group_rejected_edges);
  json->Add("trusted_edges", NameOf(run.options.trusted_edges));
  json->Add("gnc_start", NameOf(report.gnc_start));
  json->Add("gnc_iterations", report.gnc_iterations);
  json->Add("gnc_solves", report.gnc_solves);
  json->Add("start_gnc_iterations", report.start_gnc_iterations);
  json->Add("outliers", static_cast<int>(report.outlier_edges.size()));
  // One row per edge judged an outlier: from id, to id, file line (0 for
  // an edge made in code), final weight.
  std::vector<std::vector<double>> rows;
  for (const int e : report.outlier_edges) {
    const auto& edge = run.graph->edges()[e];
    rows.push_back({static_cast<double>(edge.from),
                    static_cast<double>(edge.to),
                    static_cast<double>(edge.line), report.edge_weights[e]});
  }
  json->AddRows("outlier_edges", rows, 4);
  if (run.classification) {
    json->Add("true_outliers", run.classification->true_outliers);
    json->Add("outlier_precision", run.classification->precision);
    json->Add("outlier_recall", run.classification->recall);
  }
}

// Each phase's time: reading, check, initialisation, building the problem,
// the optimiser (and its split).
template <typename Group>
void AddPhaseSeconds(const BasicSolveToolRun<Group>& run, SummaryFields* json) {
  const auto& report = run.report;
  json->Add("read_seconds", run.read_seconds);
  json->Add("check_seconds", report.check_seconds);
  json->Add("init_seconds", report.init_seconds);
  json->Add("build_seconds", report.build_seconds);
  json->Add("solve_seconds", report.solve_seconds);
  json->Add("evaluation_seconds", report.evaluation_seconds);
  json->Add("linear_solver_seconds", report.linear_solver_seconds);
}

// SolveOptions::certify: the certificate (certificate.h) and what it is of.
template <typename Group>
void AddCertificate(const BasicSolveToolRun<Group>& run, SummaryFields* json) {
  const auto& report = run.report;
  json->Add("certify_tolerance", run.options.certify_tolerance);
  json->Add("certificate_of", report.certificate_of);
  json->Add("chordal_stage_iterations", report.chordal_stage_iterations);
  json->Add("chordal_stage_seconds", report.chordal_stage_seconds);
  json->Add("certificate_polish_iterations",
            report.certificate_polish_iterations);
  json->Add("staircase", run.options.staircase);
  json->Add("staircase_max_rank", run.options.staircase_max_rank);
  json->Add("staircase_ran", report.staircase.has_value());
  if (report.staircase) {
    const StaircaseSummary& st = *report.staircase;
    json->Add("staircase_start_objective", st.start_objective);
    json->Add("staircase_start_min_eigenvalue", st.start_min_eigenvalue);
    json->Add("staircase_certified_rank", st.certified_rank);
    json->Add("staircase_relaxation_objective", st.relaxation_objective);
    json->Add("staircase_relaxation_lower_bound", st.relaxation_lower_bound);
    json->Add("staircase_rounded", st.rounded);
    json->Add("staircase_moved", st.moved);
    json->Add("staircase_rounded_objective", st.rounded_objective);
    json->Add("staircase_final_objective", st.final_objective);
    json->Add("staircase_newton_iterations", st.newton_iterations);
    json->Add("staircase_refinement_iterations", st.refinement_iterations);
    json->Add("staircase_seconds", st.seconds);
    json->Add("staircase_message", st.message);
    // One row per rank climbed: rank, f at its critical point, λ_min,
    // certified (0/1), Newton iterations, Newton converged (0/1),
    // line-search step, seconds.
    std::vector<std::vector<double>> rows;
    for (const StaircaseStep& step : st.steps)
      rows.push_back({static_cast<double>(step.rank), step.objective,
                      step.min_eigenvalue, step.certified ? 1.0 : 0.0,
                      static_cast<double>(step.newton_iterations),
                      step.newton_termination == "CONVERGENCE" ? 1.0 : 0.0,
                      step.line_search_step, step.seconds});
    json->AddRows("staircase_ranks", rows, 8);
  }
  json->Add("certified", report.certificate && report.certificate->certified);
  if (!report.certificate) return;  // interrupted before it
  const Certificate& c = *report.certificate;
  json->Add("certificate_verdict", NameOf(c.verdict));
  json->Add("certificate_objective", c.objective);
  json->Add("certificate_objective_resolution", c.objective_resolution);
  json->Add("certificate_eigenvalue_resolution", c.eigenvalue_resolution);
  json->Add("certificate_dual_value", c.dual_value);
  json->Add("certificate_lower_bound", c.lower_bound);
  json->Add("suboptimality_bound", c.suboptimality_bound);
  json->Add("relative_suboptimality_bound", c.relative_suboptimality_bound);
  json->Add("certificate_eta", c.eta);
  json->Add("min_eigenvalue", c.min_eigenvalue);
  json->Add("min_eigenvalue_exact", c.min_eigenvalue_exact);
  json->Add("certificate_factorizations", c.factorizations);
  json->Add("lanczos_iterations", c.lanczos_iterations);
  json->Add("certify_seconds", c.seconds);
}

// The certificate's line of the text summary.
template <typename Group>
void PrintCertificate(const BasicSolveToolRun<Group>& run, std::FILE* out) {
  const auto& report = run.report;
  const char* of = report.certificate_of == "solution"
                       ? "the solution"
                       : "the chordal stage's optimum (the final solve "
                         "started from it)";
  if (report.staircase) {
    const StaircaseSummary& st = *report.staircase;
    char rounding[96] = "";
    if (st.rounded)
      std::snprintf(rounding, sizeof rounding,
                    "; rounded f = %.9e, refined f = %.9e",
                    st.rounded_objective, st.final_objective);
    std::fprintf(
        out,
        "staircase        from f = %.9e (lambda_min %.3e): %d rank%s "
        "climbed (up to %d), %s%s; %d + %d Newton iterations, "
        "%.3f s\n",
        st.start_objective, st.start_min_eigenvalue,
        static_cast<int>(st.steps.size()), st.steps.size() == 1 ? "" : "s",
        st.steps.empty() ? 0 : st.steps.back().rank, st.message.c_str(),
        rounding, st.newton_iterations, st.refinement_iterations, st.seconds);
  }
  if (!report.certificate) {
    std::fprintf(out, "certificate      none (%s)\n",
                 report.interrupted ? "interrupted" : "no usable solution");
    return;
  }
  const Certificate& c = *report.certificate;
  switch (c.verdict) {
    case CertificateVerdict::kCertified:
      std::fprintf(
          out,
          "certificate      %s is the global optimum of the SE-Sync "
          "objective within %.2e (%.2e relative%s; lambda_min %s "
          "%.2e), %.3f s\n",
          of, c.suboptimality_bound, c.relative_suboptimality_bound,
          c.objective * run.options.certify_tolerance < c.objective_resolution
              ? ", within the objective's resolution"
              : "",
          c.min_eigenvalue_exact ? "=" : ">=", c.min_eigenvalue, c.seconds);
      return;
    case CertificateVerdict::kNotCritical:
      std::fprintf(
          out,
          "certificate      NOT certified: %s is not critical enough "
          "for the bound asked (lambda_min >= %.3e, but f - tr(Lambda) "
          "= %.3e; f* >= %.9e, at most %.2e relative below), %.3f s\n",
          of, c.min_eigenvalue, c.objective - c.dual_value, c.lower_bound,
          c.relative_suboptimality_bound, c.seconds);
      return;
    case CertificateVerdict::kBelowResolution:
      std::fprintf(out,
                   "certificate      NOT certified: the tolerance asks for a "
                   "finer bound than this graph's certificate matrix resolves "
                   "(lambda_min %s %.3e is within its rounding, %.3e; f* >= "
                   "%.9e, at most %.2e relative below), %.3f s\n",
                   c.min_eigenvalue_exact ? "=" : ">=", c.min_eigenvalue,
                   c.eigenvalue_resolution, c.lower_bound,
                   c.relative_suboptimality_bound, c.seconds);
      return;
    case CertificateVerdict::kNotFinite:
      std::fprintf(out,
                   "certificate      NOT certified: the objective at %s is not "
                   "finite\n",
                   of);
      return;
    case CertificateVerdict::kNegativeCurvature:
      break;
  }
  std::fprintf(out,
               "certificate      NOT certified: %s may be a local minimum of "
               "the SE-Sync objective (lambda_min %s %.3e; f* >= %.9e, "
               "at most %.2e relative below), %.3f s\n",
               of, c.min_eigenvalue_exact ? "=" : ">=", c.min_eigenvalue,
               c.lower_bound, c.relative_suboptimality_bound, c.seconds);
}

// SummaryFields as JSON text.
class JsonFields : public SummaryFields {
 public:
  std::string str() const { return json_.str(); }

 private:
  void AddString(std::string_view key, std::string_view value) override {
    json_.Add(key, value);
  }
  void AddNumber(std::string_view key, double value) override {
    json_.Add(key, value);
  }
  void AddInteger(std::string_view key, int value) override {
    json_.Add(key, value);
  }
  void AddBool(std::string_view key, bool value) override {
    json_.Add(key, value);
  }
  void AddTable(std::string_view key,
                const std::vector<std::vector<double>>& rows, int) override {
    json_.AddRows(key, rows);
  }
  JsonObject json_;
};

}  // namespace

template <typename Group>
std::string SummaryJson(const BasicSolveToolRun<Group>& run) {
  JsonFields json;
  AddSummaryFields(run, &json);
  return json.str();
}

template <typename Group>
void AddSummaryFields(const BasicSolveToolRun<Group>& run,
                      SummaryFields* fields) {
  const SolveOptions& options = run.options;
  const auto& report = run.report;
  SummaryFields& json = *fields;
  json.Add("dataset", run.dataset);
  json.Add("dimension", Group::kDimension);
  json.Add("implied_vertices", run.graph->implied_vertices());
  json.Add("poses", run.graph->num_vertices());
  json.Add("edges", run.graph->num_edges());
  json.Add("objective", NameOf(options.objective));
  json.Add("parametrization", NameOf(options.parametrization));
  json.Add("jacobians", NameOf(options.jacobians));
  json.Add("init", NameOf(options.init));
  json.Add("loss", NameOf(options.loss));
  json.Add("loss_scale", options.loss_scale);
  json.Add("robust", NameOf(options.robust));
  json.Add("trust_region", NameOf(options.trust_region));
  // The one that ran with objective chordal, else the option.
  json.Add("chordal_solver",
           options.objective != Objective::kChordal
               ? NameOf(options.chordal_solver)
               : std::string_view(report.chordal_newton ? "newton" : "ceres"));
  json.Add("linear_solver", NameOf(report.linear_solver));
  json.Add("linear_solver_reason", report.linear_solver_reason);
  json.Add("cholesky_flops_estimate", report.cholesky_estimate.flops);
  // false: the count stopped early and the estimate is a lower bound.
  json.Add("cholesky_flops_estimate_complete",
           report.cholesky_estimate.complete);
  json.Add("sparse_library", NameOf(report.sparse_library));
  json.Add("blas", BlasLibraryInUse());
  json.Add("num_threads", report.summary.num_threads_used);
  json.Add("openmp_threads", options.openmp_threads);
  json.Add("function_tolerance", report.function_tolerance);
  json.Add("initial_trust_region_radius", options.initial_trust_region_radius);
  json.Add("cg_tolerance", options.cg_tolerance);
  json.Add("max_cg_iterations", options.max_cg_iterations);
  json.Add("preconditioner", NameOf(report.preconditioner));
  json.Add("heap", run.heap);
  json.Add("glibc_tunables", run.glibc_tunables);
  json.Add("started_again_for_huge_pages", run.started_again);
  json.Add("iterations", report.iterations);
  AddPhaseSeconds(run, &json);
  json.Add("termination", report.termination);
  json.Add("usable", report.usable);
  json.Add("interrupted", report.interrupted);
  json.Add("initial_cost", report.initial_cost);
  json.Add("final_cost", report.final_cost);
  json.Add("g2o_chi2_initial", report.g2o_chi2_initial);
  json.Add("g2o_chi2_final", report.g2o_chi2_final);
  json.Add("chordal_initial", report.chordal_initial);
  json.Add("chordal_final", report.chordal_final);
  json.Add("components", report.components);
  json.Add("fixed_vertices", report.fixed_vertices);
  json.Add("information_clamped", report.information_clamped);
  if (options.robust != Robust::kNone) AddRobust(run, &json);
  json.Add("certify", options.certify);
  if (options.certify) AddCertificate(run, &json);
  json.Add("peak_rss_mb", PeakResidentMegabytes());
  // One row per Ceres iteration (of the last solve): iteration, cost,
  // |gradient|_max, |step|, cumulative seconds, step accepted.
  std::vector<std::vector<double>> trace;
  for (const ceres::IterationSummary& it : report.summary.iterations) {
    trace.push_back({static_cast<double>(it.iteration), it.cost,
                     it.gradient_max_norm, it.step_norm,
                     it.cumulative_time_in_seconds,
                     it.step_is_successful ? 1.0 : 0.0});
  }
  json.AddRows("trace", trace, 6);
  if (run.errors) {
    json.Add("ate_rmse_m", run.errors->ate_rmse_m);
    json.Add("rotation_rmse_deg", run.errors->rotation_rmse_deg);
    json.Add("rpe_rmse_m", run.errors->rpe_rmse_m);
  }
}

template <typename Group>
Status WriteOutputs(const BasicSolveToolRun<Group>& run,
                    const OutputPaths& paths) {
  const BasicPoseGraph<Group> solution = run.graph->WithPoses(run.report.poses);
  Status status;
  if (!paths.output.empty()) status = WriteG2o(solution, paths.output);
  if (status.ok() && !paths.output_tum.empty())
    status = WriteTum(solution, paths.output_tum);
  if (status.ok() && !paths.output_inliers.empty()) {
    std::vector<char> keep(solution.num_edges(), 1);
    for (const int e : run.report.outlier_edges) keep[e] = 0;
    status = WriteG2o(KeepEdges(solution, keep), paths.output_inliers);
  }
  if (status.ok() && !paths.summary_json.empty())
    status = WriteFileAtomically(paths.summary_json, SummaryJson(run));
  return status;
}

template <typename Group>
void PrintSummary(const BasicSolveToolRun<Group>& run, std::FILE* out) {
  const SolveOptions& options = run.options;
  const auto& report = run.report;
  std::fprintf(out, "dataset          %s\n", run.dataset.c_str());
  std::fprintf(
      out, "graph            %s%d poses, %d edges, %d fixed%s\n",
      Group::kDimension == 2 ? "planar, " : "", run.graph->num_vertices(),
      run.graph->num_edges(), report.fixed_vertices,
      run.graph->implied_vertices() > 0 ? " (vertices implied by the edges)"
                                        : "");
  std::fprintf(out,
               "configuration    objective=%s parametrization=%s "
               "jacobians=%s init=%s loss=%s robust=%s\n",
               NameOf(options.objective).data(),
               NameOf(options.parametrization).data(),
               NameOf(options.jacobians).data(), NameOf(options.init).data(),
               NameOf(options.loss).data(), NameOf(options.robust).data());
  std::fprintf(out, "linear solver    %s (%s)\n",
               NameOf(report.linear_solver).data(),
               report.linear_solver_reason.c_str());
  if (report.information_clamped > 0)
    std::fprintf(out,
                 "information      %d edges clamped to positive definite\n",
                 report.information_clamped);
  std::fprintf(out, "termination      %s after %d iterations (%s)\n",
               report.termination.c_str(), report.iterations,
               report.message.c_str());
  if (options.robust != Robust::kNone) {
    std::fprintf(out,
                 "robust           %zu outliers of %d edges (threshold %.4g) "
                 "after %d GNC steps, %d solves, from the %s start\n",
                 report.outlier_edges.size(), run.graph->num_edges(),
                 report.inlier_threshold_squared, report.gnc_iterations,
                 report.gnc_solves,
                 std::string(NameOf(report.gnc_start)).c_str());
    if (run.options.inlier_scale == InlierScale::kEstimated) {
      char tail[32] = "Gaussian";
      if (report.inlier_tail_dof > 0)
        std::snprintf(tail, sizeof tail, "nu = %.3g", report.inlier_tail_dof);
      std::fprintf(out,
                   "inlier scale     estimated: the noise's variance is %.3g x "
                   "the information's in translation, %.3g x in rotation; "
                   "threshold %.3g x c2 of those (tail %s, %d estimate%s)\n",
                   report.inlier_translation_scale,
                   report.inlier_rotation_scale, report.inlier_scale_factor,
                   tail, report.inlier_scale_rounds,
                   report.inlier_scale_rounds == 1 ? "" : "s");
    }
    if (run.classification)
      std::fprintf(out,
                   "vs ground truth  %d true outliers: precision %.4f, recall "
                   "%.4f\n",
                   run.classification->true_outliers,
                   run.classification->precision, run.classification->recall);
  }
  std::fprintf(out,
               "time             read %.3f s, check %.3f s, init %.3f s, build "
               "%.3f s, solve %.3f s (evaluation %.3f s, linear solver %.3f "
               "s)\n",
               run.read_seconds, report.check_seconds, report.init_seconds,
               report.build_seconds, report.solve_seconds,
               report.evaluation_seconds, report.linear_solver_seconds);
  std::fprintf(out, "cost (objective) %.9e -> %.9e\n", report.initial_cost,
               report.final_cost);
  std::fprintf(out, "g2o chi2         %.9e -> %.9e\n", report.g2o_chi2_initial,
               report.g2o_chi2_final);
  std::fprintf(out, "chordal (SE-Sync) %.9e -> %.9e\n", report.chordal_initial,
               report.chordal_final);
  if (options.certify) PrintCertificate(run, out);
  if (run.errors) {
    std::fprintf(out,
                 "vs ground truth  ATE %.6f m, rotation %.6f deg, RPE %.6f m "
                 "(%d poses)\n",
                 run.errors->ate_rmse_m, run.errors->rotation_rmse_deg,
                 run.errors->rpe_rmse_m, run.errors->matched);
  }
}

template void AddSummaryFields(const SolveToolRun&, SummaryFields*);
template void AddSummaryFields(const PlanarSolveToolRun&, SummaryFields*);
template std::string SummaryJson(const SolveToolRun&);
template std::string SummaryJson(const PlanarSolveToolRun&);
template Status WriteOutputs(const SolveToolRun&, const OutputPaths&);
template Status WriteOutputs(const PlanarSolveToolRun&, const OutputPaths&);
template void PrintSummary(const SolveToolRun&, std::FILE*);
template void PrintSummary(const PlanarSolveToolRun&, std::FILE*);

}  // namespace liegraph
