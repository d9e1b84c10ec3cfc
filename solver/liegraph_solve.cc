// liegraph_solve: optimise a 3D pose graph (g2o file, or with no input the
// embedded default: a generated sphere with its ground truth) and report.
//
// Exit status: 0 solved, 1 the solver failed (the result is still reported
// and written), 2 bad input or flags (one line on stderr, no file written).
#include <ceres/types.h>
#include <gflags/gflags.h>
#include <glog/logging.h>
#include <malloc.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "liegraph/datasets/atomic_file.h"
#include "liegraph/datasets/g2o.h"
#include "liegraph/datasets/generate.h"
#include "liegraph/solver/blas.h"
#include "liegraph/solver/metrics.h"
#include "liegraph/solver/solve.h"
#include "liegraph/tools/command_line.h"

DEFINE_string(
    input, "",
    "g2o file to solve (VERTEX_SE3:QUAT / EDGE_SE3:QUAT / FIX); "
    "empty: the embedded default, a generated sphere with ground truth");
DEFINE_string(output, "", "write the optimised graph here (g2o, atomically)");
DEFINE_string(
    output_tum, "",
    "write the optimised trajectory here (TUM: id tx ty tz qx qy qz qw)");
DEFINE_string(ground_truth, "",
              "g2o file with the true poses (matched by id): report ATE/RPE");
DEFINE_string(summary_json, "", "write a JSON summary of the run here");
DEFINE_string(objective, "se3log", "se3log | so3r3log | g2o | chordal");
DEFINE_string(parametrization, "se3", "se3 | se3_left | so3xr3 | quaternion");
DEFINE_string(jacobians, "analytic", "analytic | autodiff");
DEFINE_string(init, "chordal", "file | odometry | chordal");
DEFINE_string(loss, "none", "none | huber | cauchy");
DEFINE_double(loss_scale, 1.0,
              "scale of the robust loss (in units of the whitened residual)");
DEFINE_string(information_fix, "refuse",
              "refuse | clamp: what to do with edges whose 6x6 information is "
              "not positive definite");
DEFINE_bool(fix_each_component, false,
            "hold one vertex of every connected component constant");
DEFINE_int32(max_iterations, 100,
             "Levenberg-Marquardt iterations (0 evaluates the start only)");
DEFINE_int32(num_threads, 0, "threads for Ceres (0: all hardware threads)");
DEFINE_int32(openmp_threads, liegraph::SolveOptions().openmp_threads,
             "threads SuiteSparse's OpenMP regions may use (0: leave the "
             "OpenMP runtime alone)");
DEFINE_string(trust_region, "levenberg_marquardt",
              "levenberg_marquardt | dogleg");
DEFINE_string(linear_solver, "auto",
              "auto (sparse_normal_cholesky, or cgnr when the factorisation "
              "would cost more than 2e10 flops) or a Ceres linear solver: "
              "sparse_normal_cholesky | cgnr | dense_qr | ...");
DEFINE_string(sparse_library, "auto",
              "auto (eigen_sparse up to 5e7 flops per factorisation, else "
              "suite_sparse) | suite_sparse | eigen_sparse | cx_sparse");
DEFINE_double(cg_tolerance, liegraph::SolveOptions().cg_tolerance,
              "cgnr: relative residual at which each step's conjugate "
              "gradients stop (Ceres' eta)");
DEFINE_int32(max_cg_iterations, liegraph::SolveOptions().max_cg_iterations,
             "cgnr: conjugate-gradient iterations per step, at most");
DEFINE_double(function_tolerance, liegraph::kDirectFunctionTolerance,
              "stop when the relative decrease of the cost in an iteration is "
              "below this (not given: 1e-10, or 1e-7 with cgnr)");
DEFINE_double(gradient_tolerance, liegraph::SolveOptions().gradient_tolerance,
              "stop when the max-norm of the projected gradient, relative to "
              "the initial one, is below this");
DEFINE_double(parameter_tolerance, liegraph::SolveOptions().parameter_tolerance,
              "stop when the relative size of the step is below this");
DEFINE_double(
    initial_trust_region_radius,
    liegraph::SolveOptions().initial_trust_region_radius,
    "radius of the first trust-region step (larger: closer to Gauss-Newton)");
DEFINE_double(max_trust_region_radius,
              liegraph::SolveOptions().max_trust_region_radius,
              "upper bound of the trust-region radius");
DEFINE_bool(ceres_report, false,
            "print Ceres' full solver report (time per phase) to stderr");
DEFINE_bool(quiet, false, "no progress line per iteration on stderr");
DEFINE_string(heap, "huge_pages",
              "huge_pages: keep freed memory and ask for transparent huge "
              "pages on the heap | keep: only keep freed memory | glibc: "
              "malloc's defaults");

namespace liegraph {
namespace {

constexpr int kSolved = 0;
constexpr int kSolverFailed = 1;
constexpr int kBadInput = 2;

int BadInput(const std::string& message) {
  std::cerr << "liegraph_solve: " << message << "\n";
  return kBadInput;
}

template <typename Enum>
bool ParseFlag(const std::string& flag, const std::string& value,
               bool (*parse)(const std::string&, Enum*),
               const std::vector<std::string>& names, Enum* out,
               std::string* error) {
  if (parse(value, out)) return true;
  *error = UnknownValue(flag, value, names);
  return false;
}

// "auto" leaves `out` unset (liegraph chooses); otherwise a Ceres enum name.
template <typename Enum>
bool ParseAutoOr(const char* flag, const std::string& value,
                 bool (*parse)(std::string, Enum*),
                 const std::vector<std::string>& expected,
                 std::optional<Enum>* out, std::string* error) {
  Enum parsed;
  if (value == "auto") {
    out->reset();
  } else if (parse(value, &parsed)) {
    *out = parsed;
  } else {
    *error = UnknownValue(flag, value, expected);
    return false;
  }
  return true;
}

std::string SolveOptionsFromFlags(SolveOptions* options) {
  std::string error;
  if (!ParseFlag("objective", FLAGS_objective, ParseObjective,
                 {"se3log", "so3r3log", "g2o", "chordal"}, &options->objective,
                 &error) ||
      !ParseFlag("parametrization", FLAGS_parametrization,
                 ParsePoseParametrization,
                 {"se3", "se3_left", "so3xr3", "quaternion"},
                 &options->parametrization, &error) ||
      !ParseFlag("jacobians", FLAGS_jacobians, ParseJacobians,
                 {"analytic", "autodiff"}, &options->jacobians, &error) ||
      !ParseFlag("init", FLAGS_init, ParseInitialization,
                 {"file", "odometry", "chordal"}, &options->init, &error) ||
      !ParseFlag("loss", FLAGS_loss, ParseLoss, {"none", "huber", "cauchy"},
                 &options->loss, &error) ||
      !ParseFlag("information_fix", FLAGS_information_fix, ParseInformationFix,
                 {"refuse", "clamp"}, &options->information_fix, &error)) {
    return error;
  }
  if (!ceres::StringToTrustRegionStrategyType(FLAGS_trust_region,
                                              &options->trust_region))
    return UnknownValue("trust_region", FLAGS_trust_region,
                        {"levenberg_marquardt", "dogleg"});
  if (!ParseAutoOr(
          "linear_solver", FLAGS_linear_solver, ceres::StringToLinearSolverType,
          {"auto", "sparse_normal_cholesky", "sparse_schur", "iterative_schur",
           "cgnr", "dense_qr", "dense_normal_cholesky", "dense_schur"},
          &options->linear_solver, &error) ||
      !ParseAutoOr("sparse_library", FLAGS_sparse_library,
                   ceres::StringToSparseLinearAlgebraLibraryType,
                   {"auto", "suite_sparse", "eigen_sparse", "cx_sparse"},
                   &options->sparse_library, &error))
    return error;
  if (FLAGS_heap != "huge_pages" && FLAGS_heap != "keep" &&
      FLAGS_heap != "glibc")
    return UnknownValue("heap", FLAGS_heap, {"huge_pages", "keep", "glibc"});
  if (!(FLAGS_loss_scale > 0)) return "--loss_scale must be > 0";
  if (FLAGS_max_iterations < 0) return "--max_iterations must be >= 0";
  if (FLAGS_num_threads < 0) return "--num_threads must be >= 0";
  if (FLAGS_openmp_threads < 0) return "--openmp_threads must be >= 0";
  if (!(FLAGS_cg_tolerance > 0 && FLAGS_cg_tolerance < 1))
    return "--cg_tolerance must be in (0, 1)";
  if (FLAGS_max_cg_iterations < 1) return "--max_cg_iterations must be >= 1";
  for (const double* tolerance :
       {&FLAGS_function_tolerance, &FLAGS_gradient_tolerance,
        &FLAGS_parameter_tolerance}) {
    if (!(*tolerance >= 0))
      return "--function_tolerance, --gradient_tolerance and "
             "--parameter_tolerance must be >= 0";
  }
  if (!(FLAGS_initial_trust_region_radius > 0) ||
      !(FLAGS_max_trust_region_radius >= FLAGS_initial_trust_region_radius))
    return "--initial_trust_region_radius must be > 0 and <= "
           "--max_trust_region_radius";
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
  return "";
}

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buffer[8];
      std::snprintf(buffer, sizeof(buffer), "\\u%04x", c);
      out += buffer;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// A flat JSON object, keys in insertion order.
class JsonObject {
 public:
  void Add(const std::string& key, const std::string& value) {
    Raw(key, JsonString(value));
  }
  void Add(const std::string& key, double value) {
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%.17g", value);
    Raw(key, std::isfinite(value) ? buffer : "null");
  }
  void Add(const std::string& key, int value) {
    Raw(key, std::to_string(value));
  }
  void Add(const std::string& key, bool value) {
    Raw(key, value ? "true" : "false");
  }
  // An array of rows of numbers.
  void AddRows(const std::string& key,
               const std::vector<std::vector<double>>& rows) {
    std::string text = "[";
    for (size_t r = 0; r < rows.size(); ++r) {
      text += r ? ",\n    [" : "\n    [";
      for (size_t c = 0; c < rows[r].size(); ++c) {
        char buffer[32];
        std::snprintf(buffer, sizeof(buffer), "%.10g", rows[r][c]);
        text += (c ? ", " : "") + std::string(buffer);
      }
      text += "]";
    }
    Raw(key, text + "]");
  }
  std::string str() const { return "{\n" + body_ + "\n}\n"; }

 private:
  void Raw(const std::string& key, const std::string& value) {
    body_ += (body_.empty() ? "  " : ",\n  ") + JsonString(key) + ": " + value;
  }
  std::string body_;
};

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

int Run() {
  SolveOptions options;
  const std::string flag_error = SolveOptionsFromFlags(&options);
  if (!flag_error.empty()) return BadInput(flag_error);
  for (const std::string* path :
       {&FLAGS_output, &FLAGS_output_tum, &FLAGS_summary_json}) {
    if (!path->empty() && (*path == FLAGS_input || *path == FLAGS_ground_truth))
      return BadInput("refusing to overwrite an input file with an output: " +
                      *path);
  }

  // The graph, and the ground truth when there is one.
  PoseGraph graph, truth;
  bool have_truth = false;
  std::string dataset;
  if (FLAGS_input.empty()) {
    GeneratedGraph generated;
    const Status status = Generate(GenerateOptions(), &generated);
    if (!status.ok()) return BadInput(status.message());
    graph = std::move(generated.graph);
    truth = std::move(generated.ground_truth);
    have_truth = true;
    dataset = "generated:sphere";
    std::cerr << "liegraph_solve: no --input: solving the embedded default, a "
                 "generated sphere ("
              << graph.vertices.size() << " poses, " << graph.edges.size()
              << " edges, seed 1) and comparing it with its ground truth\n";
  } else {
    G2oReadReport read_report;
    const Status status = ReadG2o(FLAGS_input, &graph, &read_report);
    if (!status.ok()) return BadInput(status.message());
    for (const std::string& warning : read_report.warnings)
      std::cerr << "warning: " << warning << "\n";
    dataset = FLAGS_input;
  }
  if (!FLAGS_ground_truth.empty()) {
    const Status status = ReadG2o(FLAGS_ground_truth, &truth, nullptr);
    if (!status.ok()) return BadInput(status.message());
    have_truth = true;
  }

  if (!FLAGS_quiet) options.on_iteration = PrintProgress;
  SolveReport report;
  const Status solved = Solve(graph, options, &report);
  if (!solved.ok()) return BadInput(solved.message());

  TrajectoryErrors errors;
  bool have_errors = false;
  if (have_truth) {
    const Status compared =
        CompareToGroundTruth(WithPoses(graph, report.poses), truth, &errors);
    if (!compared.ok()) return BadInput("ground truth: " + compared.message());
    have_errors = true;
  }

  // Outputs, each written atomically.
  const PoseGraph solution = WithPoses(graph, report.poses);
  if (!FLAGS_output.empty()) {
    const Status s = WriteG2o(solution, FLAGS_output);
    if (!s.ok()) return BadInput(s.message());
  }
  if (!FLAGS_output_tum.empty()) {
    const Status s = WriteTum(solution, FLAGS_output_tum);
    if (!s.ok()) return BadInput(s.message());
  }
  if (!FLAGS_summary_json.empty()) {
    JsonObject json;
    json.Add("dataset", dataset);
    json.Add("poses", static_cast<int>(graph.vertices.size()));
    json.Add("edges", static_cast<int>(graph.edges.size()));
    json.Add("objective", ToString(options.objective));
    json.Add("parametrization", ToString(options.parametrization));
    json.Add("jacobians", ToString(options.jacobians));
    json.Add("init", ToString(options.init));
    json.Add("loss", ToString(options.loss));
    json.Add("loss_scale", options.loss_scale);
    json.Add("trust_region", std::string(ceres::TrustRegionStrategyTypeToString(
                                 options.trust_region)));
    json.Add("linear_solver", std::string(ceres::LinearSolverTypeToString(
                                  report.summary.linear_solver_type_used)));
    json.Add("linear_solver_reason", report.linear_solver_reason);
    json.Add("cholesky_flops_estimate", report.cholesky_estimate.flops);
    json.Add("sparse_library",
             std::string(ceres::SparseLinearAlgebraLibraryTypeToString(
                 report.summary.sparse_linear_algebra_library_type)));
    json.Add("blas", BlasLibraryInUse());
    json.Add("num_threads", report.summary.num_threads_used);
    json.Add("openmp_threads", options.openmp_threads);
    json.Add("function_tolerance", report.function_tolerance);
    json.Add("initial_trust_region_radius",
             options.initial_trust_region_radius);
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
    if (have_errors) {
      json.Add("ate_rmse_m", errors.ate_rmse_m);
      json.Add("rotation_rmse_deg", errors.rotation_rmse_deg);
      json.Add("rpe_rmse_m", errors.rpe_rmse_m);
    }
    const Status s = WriteFileAtomically(FLAGS_summary_json, json.str());
    if (!s.ok()) return BadInput(s.message());
  }

  if (FLAGS_ceres_report)
    std::fprintf(stderr, "%s\n", report.summary.FullReport().c_str());
  // The human summary.
  std::printf("dataset          %s\n", dataset.c_str());
  std::printf("graph            %zu poses, %zu edges, %d fixed\n",
              graph.vertices.size(), graph.edges.size(), report.fixed_vertices);
  std::printf(
      "configuration    objective=%s parametrization=%s jacobians=%s init=%s "
      "loss=%s\n",
      ToString(options.objective).c_str(),
      ToString(options.parametrization).c_str(),
      ToString(options.jacobians).c_str(), ToString(options.init).c_str(),
      ToString(options.loss).c_str());
  std::printf(
      "linear solver    %s (%s)\n",
      ceres::LinearSolverTypeToString(report.summary.linear_solver_type_used),
      report.linear_solver_reason.c_str());
  if (report.information_clamped > 0)
    std::printf("information      %d edges clamped to positive definite\n",
                report.information_clamped);
  std::printf("termination      %s after %d iterations (%s)\n",
              report.termination.c_str(), report.iterations,
              report.message.c_str());
  std::printf(
      "time             init %.3f s, solve %.3f s (evaluation %.3f s, linear "
      "solver %.3f s)\n",
      report.init_seconds, report.solve_seconds, report.evaluation_seconds,
      report.linear_solver_seconds);
  std::printf("cost (objective) %.9e -> %.9e\n", report.initial_cost,
              report.final_cost);
  std::printf("g2o chi2         %.9e -> %.9e\n", report.g2o_chi2_initial,
              report.g2o_chi2_final);
  std::printf("chordal (SE-Sync) %.9e -> %.9e\n", report.chordal_initial,
              report.chordal_final);
  if (have_errors) {
    std::printf(
        "vs ground truth  ATE %.6f m, rotation %.6f deg, RPE %.6f m (%d "
        "poses)\n",
        errors.ate_rmse_m, errors.rotation_rmse_deg, errors.rpe_rmse_m,
        errors.matched);
  }
  return report.usable ? kSolved : kSolverFailed;
}

// A solve touches tens of megabytes of fresh heap (the graph, the chordal
// system, Ceres' Jacobian and normal equations), and on this kind of
// virtual machine each 4 KiB page fault costs several microseconds:
// ~7000 faults were a fifth of a parking-garage solve. So: keep freed
// memory in the heap instead of returning it to the kernel (LM allocates
// and frees the same large buffers every iteration), grow the heap once by
// 80 MiB and ask for transparent huge pages on it (parking-garage faults
// 7270 -> 1170; bench/report.md, "heap" levers: malloc's defaults cost
// 0.17 -> 0.32 s there). Memory is still only committed when touched.
// --heap, read from argv directly: this runs before gflags parses it (which
// then checks the value).
std::string HeapMode(int argc, char** argv) {
  std::string mode = "huge_pages";
  for (int k = 1; k < argc; ++k) {
    std::string arg = argv[k];
    if (arg == "--") break;  // gflags stops there too
    arg.erase(0, arg.find_first_not_of('-'));
    if (arg.rfind("heap=", 0) == 0) {
      mode = arg.substr(5);
    } else if (arg == "heap" && k + 1 < argc) {
      mode = argv[++k];  // "--heap glibc"
    }
  }
  return mode;
}

void TuneTheHeap(int argc, char** argv) {
  const std::string mode = HeapMode(argc, argv);
  if (mode != "huge_pages" && mode != "keep") return;
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_TOP_PAD, 64 << 20);
  if (mode != "huge_pages") return;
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
  liegraph::TuneTheHeap(argc, argv);
  gflags::SetUsageMessage(
      "optimises a 3D pose graph\n"
      "  liegraph_solve                       solve the embedded default (a "
      "generated sphere)\n"
      "  liegraph_solve --input=graph.g2o --output=solved.g2o "
      "[--objective=g2o] ...");
  const std::string error = liegraph::CheckCommandLine(argc, argv);
  if (!error.empty()) return liegraph::BadInput(error);
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  FLAGS_logtostderr = true;
  FLAGS_minloglevel = google::GLOG_WARNING;
  google::InitGoogleLogging(argv[0]);
  return liegraph::Run();
}
