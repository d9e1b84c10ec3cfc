// liegraph_solve: optimise a pose graph, 3-D or planar (g2o file, or with no
// input the embedded default: a generated sphere with its ground truth) and
// report.
//
// Exit status (tools/command_line.h): 0 solved; 1 the solver failed (the
// result is still reported and written); 2 bad input or flags (one line on
// stderr, no file written); 3 an output could not be written; 130
// interrupted (SIGINT or SIGTERM: during the solve, the current iterate is
// reported and written; before it, or at a second signal, nothing is).
#include <ceres/types.h>
#include <gflags/gflags.h>
#include <glog/logging.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>

#include "liegraph/datasets/atomic_file.h"
#include "liegraph/datasets/g2o.h"
#include "liegraph/datasets/generate.h"
#include "liegraph/solver/internal/liegraph_solve_output.h"
#include "liegraph/solver/internal/progress_printer.h"
#include "liegraph/solver/internal/solve_stages.h"
#include "liegraph/solver/metrics.h"
#include "liegraph/solver/planar.h"
#include "liegraph/solver/solve.h"
#include "liegraph/tools/command_line.h"
#include "liegraph/tools/heap.h"
#include "liegraph/tools/interrupts.h"

namespace lg = liegraph;

DEFINE_string(
    input, "",
    "g2o file to solve (VERTEX_SE3:QUAT / EDGE_SE3:QUAT / FIX, or planar "
    "VERTEX_SE2 / EDGE_SE2; edge-only files too), - for standard input; "
    "empty: the embedded default, a generated sphere with ground truth");
DEFINE_string(dimension, "auto",
              "auto (from the file's first vertex or edge line), 2 or 3: the "
              "dimension the input must have");
static bool IsDimension(const char* flag, const std::string& value) {
  if (value == "auto" || value == "2" || value == "3") return true;
  return lg::internal::RejectFlag(flag, "unknown value '" + value + "' for --" +
                                            flag + " (expected auto, 2 or 3)");
}
DEFINE_validator(dimension, &IsDimension);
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
DEFINE_string(output_inliers, "",
              "write the optimised graph without the edges a robust solve "
              "judged outliers here (g2o; - for standard output)");
DEFINE_string(objective, "se3log",
              lg::ChoicesHelp<lg::Objective>(
                  "objective (planar graphs: se2log, g2o, chordal; the "
                  "default se3log stands for g2o there)"));
DEFINE_validator(objective, &lg::IsNameOf<lg::Objective>);
DEFINE_string(parametrization, "se3",
              lg::ChoicesHelp<lg::PoseParametrization>(
                  "pose manifold (planar graphs: se2, se2_left, angle_r2; se3 "
                  "and se3_left stand for se2 and se2_left there)"));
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
DEFINE_string(robust, "none",
              lg::ChoicesHelp<lg::Robust>(
                  "outlier-robust solving by graduated non-convexity"));
DEFINE_validator(robust, &lg::IsNameOf<lg::Robust>);
DEFINE_double(inlier_threshold, lg::SolveOptions().inlier_threshold,
              "robust: probability of the chi-squared distribution (6 dof; 3 "
              "for planar graphs) of an edge's whitened squared residual "
              "below which it is an inlier (0.9999: 27.86; planar 21.11)");
DEFINE_string(inlier_scale, "estimated",
              lg::ChoicesHelp<lg::InlierScale>(
                  "robust: what the threshold is measured against "
                  "(information: the edges' information as given; "
                  "estimated: its scale estimated from the residuals of the "
                  "start's first solve and of each GNC run, never above the "
                  "information's)"));
DEFINE_validator(inlier_scale, &lg::IsNameOf<lg::InlierScale>);
DEFINE_double(inlier_scale_margin, lg::SolveOptions().inlier_scale_margin,
              "robust, inlier_scale estimated: the estimated scale is taken "
              "this many times (>= 1), for heavy-tailed residuals");
DEFINE_string(trusted_edges, "odometry",
              lg::ChoicesHelp<lg::TrustedEdges>(
                  "robust: edges held as known inliers (odometry: between "
                  "consecutive ids)"));
DEFINE_validator(trusted_edges, &lg::IsNameOf<lg::TrustedEdges>);
DEFINE_string(gnc_start, "auto",
              lg::ChoicesHelp<lg::GncStart>(
                  "robust: where GNC starts (auto: trusted_tree on 3-D graphs "
                  "whose trusted edges reach every vertex, init not file; "
                  "else chordal with init chordal, least_squares with "
                  "another; chordal: its schedule on "
                  "the "
                  "chordal initialisation's rotation, then translation "
                  "stage; joint_chordal: on one chordal system of rotations "
                  "and translations; trusted_tree: the trusted edges' "
                  "spanning tree, replacing --init; least_squares: a "
                  "least-squares solve of every edge)"));
DEFINE_validator(gnc_start, &lg::IsNameOf<lg::GncStart>);
DEFINE_double(gnc_mu_step, lg::SolveOptions().gnc_mu_step,
              "robust: factor by which GNC moves mu after each reweighting");
DEFINE_int32(gnc_max_iterations, lg::SolveOptions().gnc_max_iterations,
             "robust: GNC reweightings, at most");
DEFINE_string(chordal_solver, "auto",
              lg::ChoicesHelp<lg::ChordalSolver>(
                  "objective chordal: Ceres' LM or Newton's method with the "
                  "exact Hessian (auto: newton on 3-D graphs with loss none)"));
DEFINE_validator(chordal_solver, &lg::IsNameOf<lg::ChordalSolver>);
DEFINE_bool(certify, false,
            "certify global optimality for the SE-Sync objective (with "
            "another objective: of the chordal optimum the final solve starts "
            "from)");
DEFINE_double(certify_tolerance, lg::SolveOptions().certify_tolerance,
              "certify: the suboptimality to prove, relative to the objective");
DEFINE_bool(staircase, lg::SolveOptions().staircase,
            "certify: when the certificate refuses a local minimum or saddle, "
            "escape it by SE-Sync's Riemannian staircase and certify where it "
            "ends");
DEFINE_int32(staircase_max_rank, lg::SolveOptions().staircase_max_rank,
             "staircase: the highest rank of the lifted rotations, in [3, 50]");
DEFINE_string(information_fix, "refuse",
              lg::ChoicesHelp<lg::InformationFix>(
                  "edges whose 6x6 information is not positive definite"));
DEFINE_validator(information_fix, &lg::IsNameOf<lg::InformationFix>);
DEFINE_bool(fix_each_component, false,
            "hold one vertex of every connected component constant");
DEFINE_int32(max_iterations, lg::SolveOptions().max_iterations,
             "Levenberg-Marquardt iterations (0 evaluates the start only)");
DEFINE_int32(
    num_threads, 0,
    "threads for Ceres (0: one per whole 2e5 scalar residuals, at most the "
    "hardware threads)");
DEFINE_int32(openmp_threads, lg::SolveOptions().openmp_threads,
             "threads SuiteSparse's OpenMP regions may use (0: leave the "
             "OpenMP runtime alone)");
DEFINE_string(trust_region, "levenberg_marquardt",
              lg::ChoicesHelp<ceres::TrustRegionStrategyType>("trust region"));
DEFINE_validator(trust_region, &lg::IsNameOf<ceres::TrustRegionStrategyType>);
DEFINE_string(linear_solver, "auto",
              lg::ChoicesHelp<ceres::LinearSolverType>(
                  "auto (sparse_normal_cholesky, or cgnr when the "
                  "factorisation would cost more than 2e10 flops, back to "
                  "sparse_normal_cholesky when a step's CG costs more) or"));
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
DEFINE_string(preconditioner, "auto",
              lg::ChoicesHelp<lg::Preconditioner>(
                  "cgnr's preconditioner: auto (jacobi), jacobi (block "
                  "Jacobi) or subgraph (a spanning tree, factored)"));
DEFINE_validator(preconditioner, &lg::IsNameOf<lg::Preconditioner>);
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
DEFINE_bool(quiet, false,
            "no progress on stderr (reading, check, initialisation, each "
            "iteration)");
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
  ParseName(FLAGS_robust, &options->robust);
  ParseName(FLAGS_trusted_edges, &options->trusted_edges);
  ParseName(FLAGS_inlier_scale, &options->inlier_scale);
  options->inlier_scale_margin = FLAGS_inlier_scale_margin;
  ParseName(FLAGS_gnc_start, &options->gnc_start);
  options->inlier_threshold = FLAGS_inlier_threshold;
  options->gnc_mu_step = FLAGS_gnc_mu_step;
  options->gnc_max_iterations = FLAGS_gnc_max_iterations;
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
  ParseName(FLAGS_chordal_solver, &options->chordal_solver);
  options->certify = FLAGS_certify;
  options->certify_tolerance = FLAGS_certify_tolerance;
  options->staircase = FLAGS_staircase;
  options->staircase_max_rank = FLAGS_staircase_max_rank;
  options->max_cg_iterations = FLAGS_max_cg_iterations;
  ParseName(FLAGS_preconditioner, &options->preconditioner);
  return ValidateSolveOptions(*options);
}

bool IsStandardStream(const std::string& path) {
  return path == kStandardStream;
}

OutputPaths Outputs() {
  return {FLAGS_output, FLAGS_output_tum, FLAGS_output_inliers,
          FLAGS_summary_json};
}

// Whether some output goes to standard output (then the summary does not).
bool WritesToStandardOutput() {
  const OutputPaths paths = Outputs();
  return IsStandardStream(paths.output) || IsStandardStream(paths.output_tum) ||
         IsStandardStream(paths.output_inliers) ||
         IsStandardStream(paths.summary_json);
}

// Inputs and outputs that cannot go together.
Status CheckPaths() {
  const std::string* outputs[] = {&FLAGS_output, &FLAGS_output_tum,
                                  &FLAGS_output_inliers, &FLAGS_summary_json};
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
        "only one of --output, --output_tum, --output_inliers and "
        "--summary_json can be - (standard output)");
  if (IsStandardStream(FLAGS_input) && IsStandardStream(FLAGS_ground_truth))
    return InvalidArgumentError(
        "--input and --ground_truth cannot both be - (standard input)");
  return Status::Ok();
}

// The graph to solve, and the ground truth when there is one.
struct Inputs {
  AnyPoseGraph graph;
  AnyPoseGraph truth;
  bool have_truth = false;
  std::string dataset;
};

// The error for a graph of the wrong dimension, or ok.
Status CheckDimension(const std::string& name, const AnyPoseGraph& graph,
                      int wanted, const char* why) {
  if (graph.dimension == wanted) return Status::Ok();
  return InvalidInputError(
      name + ": a " + (graph.dimension == 2 ? "planar" : "3-D") +
      " graph, but " + why + " " + (wanted == 2 ? "planar" : "3-D"));
}

// `read_options` for the input; the ground truth's progress is named after
// its own file.
Status ReadInputs(const SolveOptions& options,
                  const G2oReadOptions& read_options, ProgressPrinter* printer,
                  Inputs* inputs) {
  if (FLAGS_input.empty()) {
    if (FLAGS_dimension != "auto")
      return InvalidArgumentError(
          "--dimension applies with --input (the embedded default is a 3-D "
          "sphere)");
    GeneratedGraph generated;
    const Status status = Generate(GenerateOptions(), &generated);
    if (!status.ok()) return status;
    inputs->graph.dimension = 3;
    inputs->graph.graph3d = std::move(generated.graph);
    inputs->truth.dimension = 3;
    inputs->truth.graph3d = std::move(generated.ground_truth);
    inputs->have_truth = true;
    inputs->dataset = "generated:sphere";
    std::cerr << "liegraph_solve: no --input: solving the embedded default, a "
                 "generated sphere ("
              << inputs->graph.graph3d.num_vertices() << " poses, "
              << inputs->graph.graph3d.num_edges()
              << " edges, seed 1) and comparing it with its ground truth\n";
  } else {
    G2oReadReport read_report;
    Status status =
        ReadAnyG2o(FLAGS_input, &inputs->graph, &read_report, read_options);
    if (!status.ok()) return status;
    inputs->dataset = FLAGS_input == kStandardStream ? "<stdin>" : FLAGS_input;
    if (FLAGS_dimension != "auto")
      status = CheckDimension(inputs->dataset, inputs->graph,
                              FLAGS_dimension == "2" ? 2 : 3,
                              "--dimension asks for");
    // Checked before the warnings are printed, so that these bad inputs
    // are one line (exit status 2) even for an edge-only file, whose
    // warning init file would only repeat.
    if (status.ok())
      status =
          inputs->graph.dimension == 2
              ? internal::RequireInitialGuess(inputs->graph.graph2d, options)
              : internal::RequireInitialGuess(inputs->graph.graph3d, options);
    if (!status.ok()) return status;
    for (const std::string& warning : read_report.warnings)
      std::cerr << "warning: " << warning << "\n";
  }
  if (FLAGS_ground_truth.empty()) return Status::Ok();
  inputs->have_truth = true;
  G2oReadOptions truth_options = read_options;
  if (truth_options.on_progress)
    truth_options.on_progress = [printer](uint64_t done, uint64_t total) {
      printer->Reading(FLAGS_ground_truth, done, total);
    };
  const Status status =
      ReadAnyG2o(FLAGS_ground_truth, &inputs->truth, nullptr, truth_options);
  if (!status.ok()) return status;
  return CheckDimension(FLAGS_ground_truth, inputs->truth,
                        inputs->graph.dimension, "the input is");
}

// Progress on stderr for every phase (unless --quiet).
void ShowProgress(ProgressPrinter* printer, G2oReadOptions* read_options,
                  SolveOptions* options) {
  if (FLAGS_quiet) return;
  read_options->on_progress = [printer](uint64_t done, uint64_t total) {
    printer->Reading(FLAGS_input, done, total);
  };
  options->on_phase = [printer](const PhaseProgress& phase) {
    printer->Phase(phase);
  };
  options->on_init_stage = [printer](const ChordalStageProgress& stage) {
    printer->InitStage(stage);
  };
  const int max_iterations = options->max_iterations;
  const std::optional<double> tolerance = options->function_tolerance;
  options->on_iteration = [printer, max_iterations,
                           tolerance](const ceres::IterationSummary& it) {
    // Without a tolerance given: the default of the linear solver that runs
    // (an iterative one takes more than one linear iteration per step).
    printer->Iteration(it,
                       tolerance.value_or(it.linear_solver_iterations > 1
                                              ? kIterativeFunctionTolerance
                                              : kDirectFunctionTolerance),
                       max_iterations);
  };
  options->on_gnc_step = [printer](const GncStep& step) { printer->Gnc(step); };
}

// Solves `graph` (compared with `truth` when the inputs have one), writes
// the outputs and prints the summary; the exit status.
template <typename Group>
int SolveAndReport(const BasicPoseGraph<Group>& graph,
                   const BasicPoseGraph<Group>& truth, const Inputs& inputs,
                   const SolveToolRun& run3d, ProgressPrinter* printer) {
  BasicSolveToolRun<Group> run;
  run.options = OptionsFor(graph, run3d.options);
  run.read_seconds = run3d.read_seconds;
  run.dataset = inputs.dataset;
  run.graph = &graph;
  run.heap = FLAGS_heap;
  run.glibc_tunables = GlibcTunables();
  run.started_again = StartedAgainWithHugePageTunable();
  Status status = SolveGraph(graph, run.options, &run.report);
  printer->Finish();
  if (!status.ok()) return ReportFailure(status);
  if (inputs.have_truth) {
    TrajectoryErrors errors;
    status =
        CompareToGroundTruth(graph.WithPoses(run.report.poses), truth, &errors);
    if (!status.ok()) return ReportFailure(status.WithPrefix("ground truth: "));
    run.errors = errors;
    if (run.options.robust != Robust::kNone)
      run.classification =
          ClassifyOutliers(graph, run.report.outlier_edges, truth);
  }
  status = WriteOutputs(run, Outputs());
  if (!status.ok()) return ReportFailure(status);
  if (FLAGS_ceres_report)
    std::fprintf(stderr, "%s\n", run.report.summary.FullReport().c_str());
  PrintSummary(run, WritesToStandardOutput() ? stderr : stdout);
  if (run.report.interrupted) return kExitInterrupted;
  return run.report.usable ? kExitSuccess : kExitSolverFailed;
}

int Run() {
  SolveToolRun run;
  Inputs inputs;
  const CancelFlag* cancel =
      InstallInterruptHandlers("liegraph_solve", RemovePendingTemporaryFile);
  ProgressPrinter printer(stderr, isatty(STDERR_FILENO) != 0);
  G2oReadOptions read_options;
  read_options.cancel = cancel;
  Status status = SolveOptionsFromFlags(&run.options);
  if (status.ok()) status = CheckPaths();
  ShowProgress(&printer, &read_options, &run.options);
  run.options.cancel = cancel;
  const auto read_start = std::chrono::steady_clock::now();
  if (status.ok())
    status = ReadInputs(run.options, read_options, &printer, &inputs);
  if (status.ok() && IsCancelled(cancel))
    status = CancelledError("interrupted while reading");
  printer.Finish();
  if (!status.ok()) return ReportFailure(status);
  run.read_seconds = std::chrono::duration<double>(
                         std::chrono::steady_clock::now() - read_start)
                         .count();
  return inputs.graph.dimension == 2
             ? SolveAndReport(inputs.graph.graph2d, inputs.truth.graph2d,
                              inputs, run, &printer)
             : SolveAndReport(inputs.graph.graph3d, inputs.truth.graph3d,
                              inputs, run, &printer);
}

}  // namespace
}  // namespace liegraph

int main(int argc, char** argv) {
  liegraph::ParseCommandLine(
      "optimises a pose graph (3-D or planar)\n"
      "  liegraph_solve                       solve the embedded default (a "
      "generated sphere)\n"
      "  liegraph_solve --input=graph.g2o --output=solved.g2o "
      "[--objective=g2o] ...",
      __FILE__, &argc, &argv);
  liegraph::HeapMode heap = liegraph::HeapMode::kHugePages;
  liegraph::ParseName(FLAGS_heap, &heap);
  if (liegraph::WantsHugePageTunable(heap, FLAGS_input))
    liegraph::RunAgainWithHugePageTunable(argv[0]);
  liegraph::TuneTheHeap(heap);
  FLAGS_logtostderr = true;
  FLAGS_minloglevel = google::GLOG_WARNING;
  google::InitGoogleLogging(argv[0]);
  return liegraph::Run();
}
