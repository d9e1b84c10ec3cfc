// liegraph_solve: optimise a 3D pose graph (g2o file, or with no input the
// embedded default: a generated sphere with its ground truth) and report.
//
// Exit status (tools/command_line.h): 0 solved; 1 the solver failed (the
// result is still reported and written); 2 bad input or flags (one line on
// stderr, no file written); 3 an output could not be written.
#include <ceres/types.h>
#include <gflags/gflags.h>
#include <glog/logging.h>
#include <malloc.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "liegraph/datasets/atomic_file.h"
#include "liegraph/datasets/g2o.h"
#include "liegraph/datasets/generate.h"
#include "liegraph/solver/internal/blas.h"
#include "liegraph/solver/metrics.h"
#include "liegraph/solver/solve.h"
#include "liegraph/tools/command_line.h"
#include "liegraph/tools/json_object.h"

namespace liegraph {
namespace {

// How the process's heap is set up before solving (--heap).
enum class HeapMode { kHugePages, kKeep, kGlibc };

}  // namespace

template <>
struct EnumNames<HeapMode> {
  static constexpr std::array<EnumName<HeapMode>, 3> kTable{{
      {HeapMode::kHugePages, "huge_pages"},
      {HeapMode::kKeep, "keep"},
      {HeapMode::kGlibc, "glibc"},
  }};
};

}  // namespace liegraph

namespace lg = liegraph;

DEFINE_string(
    input, "",
    "g2o file to solve (VERTEX_SE3:QUAT / EDGE_SE3:QUAT / FIX), - for "
    "standard input; empty: the embedded default, a generated sphere with "
    "ground truth");
DEFINE_string(output, "",
              "write the optimised graph here (g2o, atomically; - for "
              "standard output)");
DEFINE_string(output_tum, "",
              "write the optimised trajectory here (TUM: id tx ty tz qx qy qz "
              "qw; - for standard output)");
DEFINE_string(ground_truth, "",
              "g2o file with the true poses (matched by id): report ATE/RPE");
DEFINE_string(summary_json, "",
              "write a JSON summary of the run here (- for standard output)");
DEFINE_string(objective, "se3log", lg::ChoicesHelp<lg::Objective>("objective"));
DEFINE_validator(objective, &lg::IsNameOf<lg::Objective>);
DEFINE_string(parametrization, "se3",
              lg::ChoicesHelp<lg::PoseParametrization>("pose manifold"));
DEFINE_validator(parametrization, &lg::IsNameOf<lg::PoseParametrization>);
DEFINE_string(jacobians, "analytic",
              lg::ChoicesHelp<lg::Jacobians>("derivatives"));
DEFINE_validator(jacobians, &lg::IsNameOf<lg::Jacobians>);
DEFINE_string(init, "chordal",
              lg::ChoicesHelp<lg::Initialization>("initial poses"));
DEFINE_validator(init, &lg::IsNameOf<lg::Initialization>);
DEFINE_string(loss, "none", lg::ChoicesHelp<lg::Loss>("robust loss"));
DEFINE_validator(loss, &lg::IsNameOf<lg::Loss>);
DEFINE_double(loss_scale, lg::SolveOptions().loss_scale,
              "scale of the robust loss (in units of the whitened residual)");
DEFINE_string(information_fix, "refuse",
              lg::ChoicesHelp<lg::InformationFix>(
                  "edges whose 6x6 information is not positive definite"));
DEFINE_validator(information_fix, &lg::IsNameOf<lg::InformationFix>);
DEFINE_bool(fix_each_component, false,
            "hold one vertex of every connected component constant");
DEFINE_int32(max_iterations, lg::SolveOptions().max_iterations,
             "Levenberg-Marquardt iterations (0 evaluates the start only)");
DEFINE_int32(num_threads, 0, "threads for Ceres (0: all hardware threads)");
DEFINE_int32(openmp_threads, lg::SolveOptions().openmp_threads,
             "threads SuiteSparse's OpenMP regions may use (0: leave the "
             "OpenMP runtime alone)");
DEFINE_string(trust_region, "levenberg_marquardt",
              lg::ChoicesHelp<ceres::TrustRegionStrategyType>("trust region"));
DEFINE_validator(trust_region, &lg::IsNameOf<ceres::TrustRegionStrategyType>);
DEFINE_string(linear_solver, "auto",
              lg::ChoicesHelp<ceres::LinearSolverType>(
                  "auto (sparse_normal_cholesky, or cgnr when the "
                  "factorisation would cost more than 2e10 flops) or"));
DEFINE_validator(linear_solver, &lg::IsAutoOrNameOf<ceres::LinearSolverType>);
DEFINE_string(sparse_library, "auto",
              lg::ChoicesHelp<ceres::SparseLinearAlgebraLibraryType>(
                  "auto (eigen_sparse up to 5e7 flops per factorisation, "
                  "else suite_sparse) or"));
DEFINE_validator(sparse_library,
                 &lg::IsAutoOrNameOf<ceres::SparseLinearAlgebraLibraryType>);
DEFINE_double(cg_tolerance, lg::SolveOptions().cg_tolerance,
              "cgnr: relative residual at which each step's conjugate "
              "gradients stop (Ceres' eta)");
DEFINE_int32(max_cg_iterations, lg::SolveOptions().max_cg_iterations,
             "cgnr: conjugate-gradient iterations per step, at most");
DEFINE_double(function_tolerance, lg::kDirectFunctionTolerance,
              "stop when the relative decrease of the cost in an iteration is "
              "below this (not given: 1e-10, or 1e-7 with cgnr)");
DEFINE_double(gradient_tolerance, lg::SolveOptions().gradient_tolerance,
              "stop when the max-norm of the projected gradient is below this");
DEFINE_double(parameter_tolerance, lg::SolveOptions().parameter_tolerance,
              "stop when the relative size of the step is below this");
DEFINE_double(
    initial_trust_region_radius, lg::SolveOptions().initial_trust_region_radius,
    "radius of the first trust-region step (larger: closer to Gauss-Newton)");
DEFINE_double(max_trust_region_radius,
              lg::SolveOptions().max_trust_region_radius,
              "upper bound of the trust-region radius");
DEFINE_bool(ceres_report, false,
            "print Ceres' full solver report (time per phase) to stderr");
DEFINE_bool(quiet, false, "no progress line per iteration on stderr");
DEFINE_string(heap, "huge_pages",
              lg::ChoicesHelp<lg::HeapMode>(
                  "huge_pages keeps freed memory and asks for transparent "
                  "huge pages on the heap, keep only keeps it, glibc is "
                  "malloc's defaults"));
DEFINE_validator(heap, &lg::IsNameOf<lg::HeapMode>);

namespace liegraph {
namespace {

// "auto" leaves `out` unset (liegraph chooses); otherwise the named value.
template <typename Enum>
void ParseAutoOr(const std::string& value, std::optional<Enum>* out) {
  Enum parsed;
  if (value != "auto" && ParseName(value, &parsed)) *out = parsed;
}

// The flags as SolveOptions. The names were checked by the flags'
// validators; the ranges are checked by ValidateSolveOptions.
Status SolveOptionsFromFlags(SolveOptions* options) {
  ParseName(FLAGS_objective, &options->objective);
  ParseName(FLAGS_parametrization, &options->parametrization);
  ParseName(FLAGS_jacobians, &options->jacobians);
  ParseName(FLAGS_init, &options->init);
  ParseName(FLAGS_loss, &options->loss);
  ParseName(FLAGS_information_fix, &options->information_fix);
  ParseName(FLAGS_trust_region, &options->trust_region);
  ParseAutoOr(FLAGS_linear_solver, &options->linear_solver);
  ParseAutoOr(FLAGS_sparse_library, &options->sparse_library);
  if (!gflags::GetCommandLineFlagInfoOrDie("function_tolerance").is_default)
    options->function_tolerance = FLAGS_function_tolerance;
  options->gradient_tolerance = FLAGS_gradient_tolerance;
  options->parameter_tolerance = FLAGS_parameter_tolerance;
  options->initial_trust_region_radius = FLAGS_initial_trust_region_radius;
  options->max_trust_region_radius = FLAGS_max_trust_region_radius;
  options->loss_scale = FLAGS_loss_scale;
  options->fix_each_component = FLAGS_fix_each_component;
  options->max_iterations = FLAGS_max_iterations;
  options->num_threads = FLAGS_num_threads;
  options->openmp_threads = FLAGS_openmp_threads;
  options->cg_tolerance = FLAGS_cg_tolerance;
  options->max_cg_iterations = FLAGS_max_cg_iterations;
  return ValidateSolveOptions(*options);
}

bool IsStandardStream(const std::string& path) {
  return path == kStandardStream;
}

// Whether some output goes to standard output (then the summary does not).
bool WritesToStandardOutput() {
  return IsStandardStream(FLAGS_output) || IsStandardStream(FLAGS_output_tum) ||
         IsStandardStream(FLAGS_summary_json);
}

// Inputs and outputs that cannot go together.
Status CheckPaths() {
  const std::string* outputs[] = {&FLAGS_output, &FLAGS_output_tum,
                                  &FLAGS_summary_json};
  int to_stdout = 0;
  for (const std::string* path : outputs) {
    if (IsStandardStream(*path)) {
      ++to_stdout;
    } else if (!path->empty() &&
               (*path == FLAGS_input || *path == FLAGS_ground_truth)) {
      return InvalidArgumentError(
          "refusing to overwrite an input file with an output: " + *path);
    }
  }
  if (to_stdout > 1)
    return InvalidArgumentError(
        "only one of --output, --output_tum and --summary_json can be - "
        "(standard output)");
  if (IsStandardStream(FLAGS_input) && IsStandardStream(FLAGS_ground_truth))
    return InvalidArgumentError(
        "--input and --ground_truth cannot both be - (standard input)");
  return Status::Ok();
}

// The graph to solve, and the ground truth when there is one.
struct Inputs {
  PoseGraph graph;
  PoseGraph truth;
  bool have_truth = false;
  std::string dataset;
};

Status ReadInputs(Inputs* inputs) {
  if (FLAGS_input.empty()) {
    GeneratedGraph generated;
    const Status status = Generate(GenerateOptions(), &generated);
    if (!status.ok()) return status;
    inputs->graph = std::move(generated.graph);
    inputs->truth = std::move(generated.ground_truth);
    inputs->have_truth = true;
    inputs->dataset = "generated:sphere";
    std::cerr << "liegraph_solve: no --input: solving the embedded default, a "
                 "generated sphere ("
              << inputs->graph.num_vertices() << " poses, "
              << inputs->graph.num_edges()
              << " edges, seed 1) and comparing it with its ground truth\n";
  } else {
    G2oReadReport read_report;
    const Status status = ReadG2o(FLAGS_input, &inputs->graph, &read_report);
    if (!status.ok()) return status;
    for (const std::string& warning : read_report.warnings)
      std::cerr << "warning: " << warning << "\n";
    inputs->dataset = FLAGS_input == kStandardStream ? "<stdin>" : FLAGS_input;
  }
  if (FLAGS_ground_truth.empty()) return Status::Ok();
  inputs->have_truth = true;
  return ReadG2o(FLAGS_ground_truth, &inputs->truth, nullptr);
}

double PeakResidentMegabytes() {
  struct rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // Linux reports kilobytes
}

void PrintProgress(const ceres::IterationSummary& it) {
  char line[160];
  std::snprintf(line, sizeof(line),
                "iter %4d  cost %.9e  |grad| %.3e  |step| %.3e  %s  %.3f s\n",
                it.iteration, it.cost, it.gradient_max_norm, it.step_norm,
                it.step_is_successful ? "ok " : "rej",
                it.cumulative_time_in_seconds);
  std::cerr << line;
}

std::string SummaryJson(const Inputs& inputs, const SolveOptions& options,
                        const SolveReport& report,
                        const TrajectoryErrors* errors) {
  JsonObject json;
  json.Add("dataset", inputs.dataset);
  json.Add("poses", inputs.graph.num_vertices());
  json.Add("edges", inputs.graph.num_edges());
  json.Add("objective", NameOf(options.objective));
  json.Add("parametrization", NameOf(options.parametrization));
  json.Add("jacobians", NameOf(options.jacobians));
  json.Add("init", NameOf(options.init));
  json.Add("loss", NameOf(options.loss));
  json.Add("loss_scale", options.loss_scale);
  json.Add("trust_region", NameOf(options.trust_region));
  json.Add("linear_solver", NameOf(report.linear_solver));
  json.Add("linear_solver_reason", report.linear_solver_reason);
  json.Add("cholesky_flops_estimate", report.cholesky_estimate.flops);
  json.Add("sparse_library", NameOf(report.sparse_library));
  json.Add("blas", BlasLibraryInUse());
  json.Add("num_threads", report.summary.num_threads_used);
  json.Add("openmp_threads", options.openmp_threads);
  json.Add("function_tolerance", report.function_tolerance);
  json.Add("initial_trust_region_radius", options.initial_trust_region_radius);
  json.Add("cg_tolerance", options.cg_tolerance);
  json.Add("max_cg_iterations", options.max_cg_iterations);
  json.Add("heap", FLAGS_heap);
  json.Add("iterations", report.iterations);
  json.Add("init_seconds", report.init_seconds);
  json.Add("solve_seconds", report.solve_seconds);
  json.Add("evaluation_seconds", report.evaluation_seconds);
  json.Add("linear_solver_seconds", report.linear_solver_seconds);
  json.Add("termination", report.termination);
  json.Add("usable", report.usable);
  json.Add("initial_cost", report.initial_cost);
  json.Add("final_cost", report.final_cost);
  json.Add("g2o_chi2_initial", report.g2o_chi2_initial);
  json.Add("g2o_chi2_final", report.g2o_chi2_final);
  json.Add("chordal_initial", report.chordal_initial);
  json.Add("chordal_final", report.chordal_final);
  json.Add("components", report.components);
  json.Add("fixed_vertices", report.fixed_vertices);
  json.Add("information_clamped", report.information_clamped);
  json.Add("peak_rss_mb", PeakResidentMegabytes());
  // One row per Ceres iteration: iteration, cost, |gradient|_max, |step|,
  // cumulative seconds (from the start of the solve), step accepted.
  std::vector<std::vector<double>> trace;
  for (const ceres::IterationSummary& it : report.summary.iterations) {
    trace.push_back({static_cast<double>(it.iteration), it.cost,
                     it.gradient_max_norm, it.step_norm,
                     it.cumulative_time_in_seconds,
                     it.step_is_successful ? 1.0 : 0.0});
  }
  json.AddRows("trace", trace);
  if (errors != nullptr) {
    json.Add("ate_rmse_m", errors->ate_rmse_m);
    json.Add("rotation_rmse_deg", errors->rotation_rmse_deg);
    json.Add("rpe_rmse_m", errors->rpe_rmse_m);
  }
  return json.str();
}

// The outputs that were asked for, each written atomically.
Status WriteOutputs(const Inputs& inputs, const SolveOptions& options,
                    const SolveReport& report, const TrajectoryErrors* errors) {
  const PoseGraph solution = inputs.graph.WithPoses(report.poses);
  Status status;
  if (!FLAGS_output.empty()) status = WriteG2o(solution, FLAGS_output);
  if (status.ok() && !FLAGS_output_tum.empty())
    status = WriteTum(solution, FLAGS_output_tum);
  if (status.ok() && !FLAGS_summary_json.empty())
    status = WriteFileAtomically(FLAGS_summary_json,
                                 SummaryJson(inputs, options, report, errors));
  return status;
}

// On standard output, or on standard error when an output goes there.
void PrintSummary(const Inputs& inputs, const SolveOptions& options,
                  const SolveReport& report, const TrajectoryErrors* errors) {
  std::FILE* out = WritesToStandardOutput() ? stderr : stdout;
  std::fprintf(out, "dataset          %s\n", inputs.dataset.c_str());
  std::fprintf(out, "graph            %d poses, %d edges, %d fixed\n",
               inputs.graph.num_vertices(), inputs.graph.num_edges(),
               report.fixed_vertices);
  std::fprintf(
      out,
      "configuration    objective=%s parametrization=%s jacobians=%s init=%s "
      "loss=%s\n",
      NameOf(options.objective).data(), NameOf(options.parametrization).data(),
      NameOf(options.jacobians).data(), NameOf(options.init).data(),
      NameOf(options.loss).data());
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
  std::fprintf(
      out,
      "time             init %.3f s, solve %.3f s (evaluation %.3f s, linear "
      "solver %.3f s)\n",
      report.init_seconds, report.solve_seconds, report.evaluation_seconds,
      report.linear_solver_seconds);
  std::fprintf(out, "cost (objective) %.9e -> %.9e\n", report.initial_cost,
               report.final_cost);
  std::fprintf(out, "g2o chi2         %.9e -> %.9e\n", report.g2o_chi2_initial,
               report.g2o_chi2_final);
  std::fprintf(out, "chordal (SE-Sync) %.9e -> %.9e\n", report.chordal_initial,
               report.chordal_final);
  if (errors != nullptr) {
    std::fprintf(
        out,
        "vs ground truth  ATE %.6f m, rotation %.6f deg, RPE %.6f m (%d "
        "poses)\n",
        errors->ate_rmse_m, errors->rotation_rmse_deg, errors->rpe_rmse_m,
        errors->matched);
  }
}

int Run() {
  SolveOptions options;
  Inputs inputs;
  Status status = SolveOptionsFromFlags(&options);
  if (status.ok()) status = CheckPaths();
  if (status.ok()) status = ReadInputs(&inputs);
  if (!status.ok()) return ReportFailure(status);
  if (!FLAGS_quiet) options.on_iteration = PrintProgress;

  SolveReport report;
  status = Solve(inputs.graph, options, &report);
  if (!status.ok()) return ReportFailure(status);
  TrajectoryErrors errors;
  if (inputs.have_truth) {
    status = CompareToGroundTruth(inputs.graph.WithPoses(report.poses),
                                  inputs.truth, &errors);
    if (!status.ok()) return ReportFailure(status.WithPrefix("ground truth: "));
  }
  const TrajectoryErrors* compared = inputs.have_truth ? &errors : nullptr;
  status = WriteOutputs(inputs, options, report, compared);
  if (!status.ok()) return ReportFailure(status);
  if (FLAGS_ceres_report)
    std::fprintf(stderr, "%s\n", report.summary.FullReport().c_str());
  PrintSummary(inputs, options, report, compared);
  return report.usable ? kExitSuccess : kExitSolverFailed;
}

// A solve touches tens of megabytes of fresh heap (the graph, the chordal
// system, Ceres' Jacobian and normal equations), and on virtual machines
// each 4 KiB page fault costs several microseconds. So: keep freed memory in
// the heap instead of returning it to the kernel (LM allocates and frees the
// same large buffers every iteration), grow the heap once by 80 MiB and ask
// for transparent huge pages on it (bench/report.md, "heap" levers). Memory
// is still only committed when touched.
void TuneTheHeap(HeapMode mode) {
  if (mode == HeapMode::kGlibc) return;
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_TOP_PAD, 64 << 20);
  if (mode != HeapMode::kHugePages) return;
  const uintptr_t start = reinterpret_cast<uintptr_t>(sbrk(0));
  void* volatile grow = std::malloc(16 << 20);  // volatile: not elided
  const uintptr_t end = reinterpret_cast<uintptr_t>(sbrk(0));
  const uintptr_t huge_page = 2 << 20;
  const uintptr_t begin = (start + huge_page - 1) & ~(huge_page - 1);
  if (end > begin)
    madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  std::free(grow);
}

}  // namespace
}  // namespace liegraph

int main(int argc, char** argv) {
  liegraph::ParseCommandLine(
      "optimises a 3D pose graph\n"
      "  liegraph_solve                       solve the embedded default (a "
      "generated sphere)\n"
      "  liegraph_solve --input=graph.g2o --output=solved.g2o "
      "[--objective=g2o] ...",
      __FILE__, &argc, &argv);
  liegraph::HeapMode heap = liegraph::HeapMode::kHugePages;
  liegraph::ParseName(FLAGS_heap, &heap);
  liegraph::TuneTheHeap(heap);
  FLAGS_logtostderr = true;
  FLAGS_minloglevel = google::GLOG_WARNING;
  google::InitGoogleLogging(argv[0]);
  return liegraph::Run();
}
