// The stages Solve() chains (solve.h), each a function of its own so that it
// can be tested on its own:
//   CheckGraph → GaugeVertices (initialize.h) → InitialPoses →
//   PoseGraphProblem::Build → ChooseLinearSolverSetup → RunCeres →
//   FillReport.
#ifndef LIEGRAPH_SOLVER_INTERNAL_SOLVE_STAGES_H_
#define LIEGRAPH_SOLVER_INTERNAL_SOLVE_STAGES_H_

#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include <algorithm>
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "liegraph/core/graph_algorithms.h"
#include "liegraph/core/pose_graph.h"
#include "liegraph/core/status.h"
#include "liegraph/solver/internal/gnc.h"
#include "liegraph/solver/internal/noise_scale.h"
#include "liegraph/solver/internal/tree_innovations.h"
#include "liegraph/solver/solve.h"

namespace liegraph {
namespace internal {

// What CheckGraph found: the information each edge is solved with (the
// graph's own, or its clamped replacement), how many were clamped and how
// many connected components there are.
class CheckedGraph {
 public:
  const Matrix6d& information(const PoseGraph& graph, int edge) const {
    return clamped_.empty() ? graph.edges()[edge].information : clamped_[edge];
  }
  int clamped_edges() const { return clamped_edges_; }
  int components() const { return components_; }
  // The same with every information's translation, rotation and cross
  // blocks divided by α, β and √(αβ) (ScaleInformationBlocks,
  // internal/tree_innovations.h).
  CheckedGraph WithScaledBlocks(const PoseGraph& graph, double alpha,
                                double beta) const;

 private:
  friend Status CheckGraph(const PoseGraph&, const SolveOptions&,
                           CheckedGraph*);
  std::vector<Matrix6d> clamped_;  // empty: nothing clamped
  int clamped_edges_ = 0;
  int components_ = 1;
};

// "file:line: " for an edge read from a file, else "source: edge i -> j: ".
template <typename Graph>
std::string EdgeLocation(const Graph& graph, const typename Graph::Edge& edge) {
  std::string where = graph.source();
  if (edge.line > 0) return where + ":" + std::to_string(edge.line) + ": ";
  return where + ": edge " + std::to_string(edge.from) + " -> " +
         std::to_string(edge.to) + ": ";
}

// ρ(s) = w s, with w read at every evaluation: the weight GNC gives an edge.
class EdgeWeightLoss final : public ceres::LossFunction {
 public:
  explicit EdgeWeightLoss(const double* weight) : weight_(weight) {}
  void Evaluate(double s, double rho[3]) const override {
    rho[0] = *weight_ * s;
    rho[1] = *weight_;
    rho[2] = 0;
  }

 private:
  const double* weight_;
};

// The loss of SolveOptions::loss at its scale (nullptr for none).
std::unique_ptr<ceres::LossFunction> MakeLoss(Loss loss, double scale);

// Invalid argument if the objective or the parametrization is for graphs
// of the other dimension ("objective se2log is for planar graphs; 3-D
// graphs take se3log, so3r3log, g2o or chordal").
Status CheckDimensionOfOptions(int dimension, const SolveOptions& options);

// Invalid input for init file on a graph whose vertices were implied by
// its edges (an edge-only file has no poses to start from).
template <typename Graph>
Status RequireInitialGuess(const Graph& graph, const SolveOptions& options) {
  if (options.init != Initialization::kFile || graph.implied_vertices() == 0)
    return Status::Ok();
  return InvalidInputError(graph.source() + ": no vertex lines (" +
                           std::to_string(graph.implied_vertices()) +
                           " vertices implied by the edges): init file has "
                           "no poses to start from")
      .WithSuggestedOption("init=chordal");
}

// Stage 1: refuses a graph the options cannot solve (invalid input: no
// vertices or edges; several components without fix_each_component;
// information the objective cannot use, unless information_fix clamps it).
Status CheckGraph(const PoseGraph& graph, const SolveOptions& options,
                  CheckedGraph* checked);

// Stage 3: the poses the optimiser starts from. With a robust solve that
// starts from the robust chordal initialisation, *outliers (one entry per
// edge) marks the edges it judged outliers, and mu is where its schedule
// ended (RobustStart); otherwise start->outliers is left empty.
// Whether objective chordal may run on Newton's method (ChordalSolver) for
// a 3-D graph: newton, or auto with loss none and no linear solver or
// sparse library asked for (Solve() also keeps Ceres where the linear
// solver choice rules a factorisation out).
inline bool MayUseChordalNewton(const SolveOptions& options) {
  if (options.objective != Objective::kChordal) return false;
  if (options.chordal_solver == ChordalSolver::kAuto)
    return options.loss == Loss::kNone && options.robust == Robust::kNone &&
           !options.linear_solver && !options.sparse_library;
  return options.chordal_solver == ChordalSolver::kNewton;
}

// The chordal initialisation's progress and stop request, from the solve's.
inline ChordalOptions ChordalProgressOf(const SolveOptions& options) {
  ChordalOptions chordal;
  chordal.cg_threads = options.num_threads;
  chordal.on_stage = options.on_init_stage;
  chordal.cancel = options.cancel;
  return chordal;
}

// A robust solve from the trusted edges' spanning tree (GncStart).
inline bool UsesTrustedTreeStart(const SolveOptions& options) {
  return options.robust != Robust::kNone &&
         options.gnc_start == GncStart::kTrustedTree;
}

// `options` with GncStart::kAuto resolved for this graph (robust.h); a
// planar graph (`planar`) keeps the chordal start.
template <typename Graph>
SolveOptions ResolveGncStart(const Graph& graph, const SolveOptions& options,
                             bool planar);

struct RobustStart {
  std::vector<char> outliers;  // empty: no robust start
  double mu = 0;
  int iterations = 0;
  // The start's noise (EstimateStartNoise, internal/tree_innovations.h):
  // where valid, the robust solve classifies with the information's blocks
  // divided by its scales.
  StartNoise noise;
};
Status InitialPoses(const PoseGraph& graph, const std::vector<int>& anchors,
                    const SolveOptions& options, std::vector<SE3d>* poses,
                    RobustStart* start);

// The residual blocks `edges` have among `blocks` (one per edge, nullptr
// for edges the problem does not hold).
std::vector<ceres::ResidualBlockId> ResidualBlocksAmong(
    const std::vector<ceres::ResidualBlockId>& blocks,
    const std::vector<int>& edges);

// Stage 4: the ceres::Problem — one 7-double block per vertex, one cost per
// edge, the anchors held constant. With a robust solve each edge's cost is
// scaled by a weight of its own (1 to begin with), which GNC changes
// between solves, and the problem may hold only some of the edges (the
// active ones): an edge GNC has given weight 0 adds nothing to the cost but
// would keep its fill in every factorisation (a wrong loop closure between
// far-apart poses can make the factor of a sparse graph nearly dense).
class PoseGraphProblem {
 public:
  Status Build(const PoseGraph& graph, const CheckedGraph& checked,
               const std::vector<SE3d>& poses, const std::vector<int>& anchors,
               const SolveOptions& options);
  ceres::Problem& problem() { return *problem_; }
  // The poses the blocks hold now (canonical quaternions).
  std::vector<SE3d> Poses() const;
  // The blocks' values as they are, and putting such values back.
  using Blocks = std::vector<std::array<double, 7>>;
  const Blocks& blocks() const { return blocks_; }
  void RestoreBlocks(const Blocks& saved) {
    std::copy(saved.begin(), saved.end(), blocks_.begin());
  }
  // ‖r_e‖² of every edge, active or not, at the blocks' poses, without
  // weights or loss.
  std::vector<double> SquaredResiduals() const;
  // The edges' weights (robust solves only; all 1 after Build).
  std::vector<double>& weights() { return weights_; }
  const std::vector<double>& weights() const { return weights_; }
  // Rebuilds the ceres::Problem from the edges `active` marks unless those
  // are the edges it holds; true if it did. After Build all are active.
  bool SetActiveEdges(const std::vector<char>& active);
  const std::vector<char>& active_edges() const { return active_; }
  std::vector<ceres::ResidualBlockId> ResidualBlocksOf(
      const std::vector<int>& edges) const {
    return ResidualBlocksAmong(residual_blocks_, edges);
  }

 private:
  void BuildProblem();

  std::vector<std::array<double, 7>> blocks_;
  std::vector<EdgeEnds> ends_;
  std::vector<int> anchors_;
  std::vector<std::unique_ptr<ceres::CostFunction>> costs_;
  std::unique_ptr<ceres::Manifold> manifold_;
  std::unique_ptr<ceres::LossFunction> loss_;
  std::vector<double> weights_;
  std::vector<std::unique_ptr<ceres::LossFunction>> weight_losses_;
  std::vector<char> active_;
  std::vector<ceres::ResidualBlockId> residual_blocks_;  // per edge
  std::unique_ptr<ceres::Problem> problem_;
};

// Stage 5: the linear solver, the sparse library and the function tolerance
// that go with the graph, and why.
struct LinearSolverSetup {
  ceres::LinearSolverType type = ceres::SPARSE_NORMAL_CHOLESKY;
  ceres::SparseLinearAlgebraLibraryType library = ceres::SUITE_SPARSE;
  CholeskyEstimate estimate;  // only when a choice needed it
  std::string reason;
  double function_tolerance = kDirectFunctionTolerance;
  // cgnr with Preconditioner::kSubgraph: the edges of the spanning forest
  // whose residuals make the preconditioner (empty: Jacobi).
  std::vector<int> subgraph_edges;
  // An automatic cgnr whose factorisation is affordable: an LM step whose
  // CG runs this many iterations hands the rest of the solve to sparse
  // Cholesky (CgIterationsWorthFactorising). 0: never.
  int cg_iterations_worth_factorising = 0;
  // A sparse Cholesky by CHOLMOD of a large factor: each vertex's place in
  // the elimination (NestedDissectionOrder over the free vertices; -1 for
  // held ones, eliminated last). Empty: Ceres' own AMD order.
  std::vector<int> elimination_order;
};
// The sparse Cholesky setup an automatic cgnr gives way to, once a step's
// CG ran `cg_iterations` (reason says so).
LinearSolverSetup FactorisingInstead(const LinearSolverSetup& cgnr,
                                     const SolveOptions& options,
                                     int cg_iterations);
// `active` (empty: all) marks the edges the problem holds; `block_size` is
// the tangent size of a pose (6, or 3 for planar graphs).
LinearSolverSetup ChooseLinearSolverSetup(const GraphTopology& topology,
                                          const std::vector<int>& anchors,
                                          const SolveOptions& options,
                                          const EdgeMask& active = {},
                                          int block_size = 6);
inline LinearSolverSetup ChooseLinearSolverSetup(
    const PoseGraph& graph, const std::vector<int>& anchors,
    const SolveOptions& options, const EdgeMask& active = {}) {
  return ChooseLinearSolverSetup(graph.topology(), anchors, options, active);
}

// The threads Ceres gets: `requested` when it is positive; otherwise one
// per whole kResidualsPerCeresThread scalar residuals (a second from
// 4·10⁵), at least one, at most `hardware`. On 2 cores a second thread
// costs more than it saves on the public graphs: the 3-D ones (4·10⁴–
// 6·10⁴ residuals) are 2–5 % faster on one, the planar ones (2·10³–
// 6·10⁴) 5–25 %; a generated 20k-pose grid (3.5·10⁵) is even; a 50k-pose
// sphere (6·10⁵) is 7 % faster on two.
constexpr int kResidualsPerCeresThread = 200000;
int CeresThreads(int requested, int residuals, int hardware);

// Stage 6: runs Ceres with `options` and `setup` on the problem;
// `subgraph` holds the residual blocks of setup.subgraph_edges.
// When an automatic cgnr gives way to the factorisation (setup->
// cg_iterations_worth_factorising), *setup becomes FactorisingInstead()'s
// and *summary covers both runs: their iterations in turn, times added, the
// first run's initial cost.
// Each solve stops at the setup's function tolerance or
// `min_function_tolerance`, whichever is looser.
Status RunCeres(const SolveOptions& options, LinearSolverSetup* setup,
                const std::vector<ceres::ResidualBlockId>& subgraph,
                ceres::Problem* problem, ceres::Solver::Summary* summary,
                double min_function_tolerance = 0);
// The same on a problem class (PoseGraphProblem, the planar one) that maps
// edges to its residual blocks.
template <typename Problem>
Status RunCeresOn(const SolveOptions& options, LinearSolverSetup* setup,
                  Problem* problem, ceres::Solver::Summary* summary,
                  double min_function_tolerance = 0) {
  return RunCeres(options, setup,
                  problem->ResidualBlocksOf(setup->subgraph_edges),
                  &problem->problem(), summary, min_function_tolerance);
}

// Stage 6b (robust != none): graduated non-convexity from the solution
// RunCeres found, Ceres solves warm-started from each other with the
// weights updated in between (robust.h); fills the report's robust fields
// and leaves the last solve's summary in *summary, the totals of all solves
// in *totals.
struct SolveTotals {
  int solves = 0;
  double initial_cost = 0;  // of the first solve
  int iterations = 0;
  double solve_seconds = 0;
  double evaluation_seconds = 0;
  double linear_solver_seconds = 0;
  void Add(const ceres::Solver::Summary& summary);
};
// One GNC run: `kind` is the surrogate (TLS or GM) and `initial_mu` where
// μ starts (unset: the published start from the largest residual); GM
// stops at μ = 1 once the weighted cost moves by less than
// `cost_tolerance`. Each Ceres solve stops at the setup's function
// tolerance or `min_function_tolerance`, whichever is looser.
struct GncPass {
  Robust kind = Robust::kGncTls;
  std::optional<double> initial_mu;
  double cost_tolerance = 1e-5;
  double min_function_tolerance = 0;
  // TLS: the group test after the schedule (internal/gnc.h, GroupTest), with
  // the report's noise estimate.
  bool test_groups = false;
};
// The group test (internal/gnc.h) of a TLS pass with the estimated noise
// scale s² (SolveReport::inlier_noise_scale).
// scale s² and tail ν (SolveReport::inlier_noise_scale, inlier_tail_dof),
// the single edge's `threshold` its floor.
GroupTest GroupTestOf(
    const SolveOptions& options, int dof, double noise_scale, double tail_dof,
    double threshold, std::function<std::function<void()>()> checkpoint,
    std::function<std::vector<std::vector<int>>(const std::vector<double>&)>
        kept_groups);
// The schedule of one pass on a problem whose edges have `dof` degrees of
// freedom: the options' threshold (times `inlier_scale_factor`), μ step and
// iteration limit, the pass's surrogate, start and tolerance, and TLS's
// readmission step.
GncSchedule GncScheduleOf(const GncPass& pass, const SolveOptions& options,
                          int dof, double inlier_scale_factor);
// Each solve holds only the ActiveEdges of its weights; *setup is re-chosen
// for them whenever they change.
Status RunGnc(const PoseGraph& graph, const SolveOptions& options,
              const GncPass& pass, const std::vector<int>& anchors,
              PoseGraphProblem* problem, LinearSolverSetup* setup,
              ceres::Solver::Summary* summary, SolveTotals* totals,
              SolveReport* report);

// The progress report of one GNC step (SolveOptions::on_gnc_step): the
// schedule's iteration and μ, the inlier count of its weights, Σ w r² with
// r² at the step's solution, and the Ceres solves so far.
GncStep MakeGncStep(int iteration, double mu,
                    const std::vector<double>& weights,
                    const std::vector<double>& squared, int solves);

// What all of the optimiser's solves took together, into the report.
template <typename Report>
void CopyTotals(const SolveTotals& totals, Report* report) {
  report->initial_cost = totals.initial_cost;
  report->iterations = totals.iterations;
  report->solve_seconds = totals.solve_seconds;
  report->evaluation_seconds = totals.evaluation_seconds;
  report->linear_solver_seconds = totals.linear_solver_seconds;
}

// After the first solve of a robust solve (3-D or planar), GNC on the
// nonlinear problem; `run(pass)` runs one GncPass (RunGnc's). From a start
// whose schedule has classified the edges (robust chordal, trusted tree):
// TLS goes on at the μ that schedule ended at (`start_mu`), after a
// Geman–McClure pass at μ = 1 (soft weights, which let wrongly rejected
// inliers pull the solution back before the binary TLS weights settle: on
// a generated torus with 70 % wrong closures this takes the ATE from up to
// 8× that of the outlier-free solve back to 1×; bench/robust.md); GM goes
// on at μ = 1. From a least-squares start: the published schedule.
//
// The warm-up pass only has to bring the weights near where TLS settles,
// so its solves stop at kWarmUpFunctionTolerance: the TLS pass after it
// solves to the setup's tolerance. On torus3D with 50 % wrong closures
// this takes the warm-up from 90 LM iterations to about 35 (the whole
// robust solve from 106 to 50) and from 19.7 s to 10.1 s, with the same
// classification and answer; with 90 %, from 98 s to 29 s. For the same
// reason the pass stops once its weighted cost moves by less than
// kWarmUpCostTolerance, relatively. Those last solves matter little but
// not nothing: 10⁻² instead saves 3–7 % of the robust solve on torus3D
// with 50 % wrong closures (seeds 1–3, back to back: 8.2 s against
// 8.45 s, medians) with the same classification and answer, and moves
// which seeds keep a wrong closure on torus3D at 70–90 % (10⁻²: 80 % and
// 90 % on seeds 8 and 10; 10⁻³: 70 % on seed 6, 80 % on seeds 8 and 10),
// while the generated torus at 80 % and 90 % ends at 1.39× and 3.7× the
// outlier-free ATE on its worst seed, against 1.0× and 3.3× with 10⁻³.
constexpr double kWarmUpFunctionTolerance = 1e-4;
constexpr double kWarmUpCostTolerance = 1e-3;
template <typename Report, typename RunSchedule>
Status RunRobustStages(const SolveOptions& options, bool classified,
                       double start_mu, const Report* report,
                       const RunSchedule& run) {
  constexpr double kFinalCostTolerance = 1e-5;
  GncPass final_pass;
  final_pass.kind = options.robust;
  final_pass.cost_tolerance = kFinalCostTolerance;
  if (!classified) return run(final_pass);
  if (options.robust == Robust::kGncTls) {
    GncPass warm_up;
    warm_up.kind = Robust::kGncGm;
    warm_up.initial_mu = 1.0;
    warm_up.cost_tolerance = kWarmUpCostTolerance;
    warm_up.min_function_tolerance = kWarmUpFunctionTolerance;
    const Status status = run(warm_up);
    if (!status.ok() || report->interrupted) return status;
  }
  final_pass.initial_mu =
      options.robust == Robust::kGncGm ? 1.0 : std::max(start_mu, 1.0);
  return run(final_pass);
}

// InlierScale::kEstimated (robust.h): the noise of the untrusted edges'
// residuals `squared` at a solution (FitResidualNoise,
// internal/noise_scale.h) and its threshold at the probability
// options.inlier_threshold, times the margin. The fit takes the edges that
// are not `excluded` (held out) and the held-out ones whose r² is within
// kHeldOutFitBound of the `threshold` GNC ran with: a threshold too tight
// holds out the right closures of the noise's upper tail, and a fit of the
// kept ones alone would find that truncated tail and confirm the threshold.
// TLS judges an edge by its innovation, what letting it in adds to the
// least-squares cost, which is its residual in the solution over 1 − h, h
// its leverage (the share of its noise the poses absorb): the fit's scale
// and threshold are divided by the average 1 − h̄ = 1 − n_free / m of the
// m edges in the solution (n_free the free vertices; about ½ on the
// spheres and tori, a few % on planar graphs of few loops). Unset when too
// few residuals are left to fit, or 1 − h̄ is below kMinimumRedundancy.
constexpr double kHeldOutFitBound = 4;
constexpr double kMinimumRedundancy = 1e-3;
std::optional<NoiseFit> EstimatedNoise(const std::vector<double>& squared,
                                       const std::vector<char>& excluded,
                                       const std::vector<char>& trusted,
                                       int dof, double threshold,
                                       int free_vertices,
                                       const SolveOptions& options);
// The mask of `edges` (indices) among `size` edges.
std::vector<char> EdgeMaskOf(const std::vector<int>& edges, size_t size);

// With InlierScale::kEstimated and the start's noise, the first GNC
// threshold is c̄² times this (the information corrected by the start's
// scales, whose residuals are then about χ², before their tail is known).
constexpr double kStartThresholdMargin = 4;

// The robust stages (RunRobustStages) with SolveOptions::inlier_scale.
// With kEstimated, GNC first runs at the start's threshold (start_factor
// times c̄²); then, at most kMaxScaleRounds times, the noise is estimated at
// its solution (EstimatedNoise; report->inlier_noise_scale and
// inlier_tail_dof follow every estimate), the threshold follows it where it
// moved by more than kScaleRoundChange either way, and one TLS pass from
// μ = kRoundInitialMu runs with the group test (GncPass::test_groups), until a
// pass changes neither the threshold nor a weight. (An estimate at the start's
// own first solve would see the drift of the closures held out there as a
// tail, and is not taken.) Every GNC run's threshold is c̄² times
// report->inlier_scale_factor; report->inlier_scale_rounds counts the
// estimates. `residuals()` gives ‖r_e‖² at the current solution.
constexpr double kScaleRoundChange = 1.25;
constexpr int kMaxScaleRounds = 3;
// Where a round's TLS pass starts: μ large enough that its weights are
// binary at once (the band (μ/(μ+1), (μ+1)/μ) c̄² is ±0.1 % wide), so that
// a round that moves nothing solves nothing; what the threshold's move lets
// back in, the readmission step takes (internal/gnc.h).
constexpr double kRoundInitialMu = 1e3;
template <typename Report, typename Residuals, typename RunSchedule>
Status RunRobustStagesWithScale(const SolveOptions& options, int dof,
                                int free_vertices,
                                const std::vector<char>& trusted,
                                const std::vector<char>& start_outliers,
                                double start_mu, double start_factor,
                                const Residuals& residuals,
                                const RunSchedule& run, Report* report) {
  const bool classified = !start_outliers.empty();
  Status status;
  if (options.inlier_scale != InlierScale::kEstimated)
    return RunRobustStages(options, classified, start_mu, report, run);
  const double information_threshold =
      ChiSquareQuantile(options.inlier_threshold, dof);
  report->inlier_scale_factor = start_factor;
  status = RunRobustStages(options, classified, start_mu, report, run);
  for (int round = 0;
       status.ok() && !report->interrupted && round < kMaxScaleRounds;
       ++round) {
    const std::vector<double> squared = residuals();
    const std::optional<NoiseFit> fit = EstimatedNoise(
        squared, EdgeMaskOf(report->outlier_edges, squared.size()), trusted,
        dof, information_threshold * report->inlier_scale_factor, free_vertices,
        options);
    if (!fit) break;
    ++report->inlier_scale_rounds;
    report->inlier_noise_scale = fit->scale;
    report->inlier_tail_dof = fit->tail_dof;
    const double factor = fit->threshold / information_threshold;
    const double change = factor / report->inlier_scale_factor;
    const bool moved =
        change > kScaleRoundChange || change < 1 / kScaleRoundChange;
    if (moved) report->inlier_scale_factor = factor;
    if (!moved && round > 0) break;
    const std::vector<int> before = report->outlier_edges;
    GncPass pass;
    pass.kind = options.robust;
    pass.initial_mu = options.robust == Robust::kGncTls ? kRoundInitialMu : 1.0;
    pass.test_groups = options.robust == Robust::kGncTls;
    status = run(pass);
    if (!moved && report->outlier_edges == before) break;
  }
  return status;
}

// Which edges GNC holds at weight 1: the trusted ones of the options.
template <typename Graph>
std::vector<char> TrustedEdgeMask(const Graph& graph,
                                  const SolveOptions& options) {
  std::vector<char> trusted(graph.num_edges(), 0);
  if (options.trusted_edges == TrustedEdges::kOdometry) {
    for (int e = 0; e < graph.num_edges(); ++e) {
      const auto& edge = graph.edges()[e];
      trusted[e] = edge.to - edge.from == 1 || edge.from - edge.to == 1;
    }
  }
  for (const int e : options.trusted_edge_indices) trusted[e] = 1;
  return trusted;
}

template <typename Graph>
SolveOptions ResolveGncStart(const Graph& graph, const SolveOptions& options,
                             bool planar) {
  SolveOptions resolved = options;
  if (options.gnc_start != GncStart::kAuto) return resolved;
  resolved.gnc_start = options.init == Initialization::kChordal
                           ? GncStart::kChordal
                           : GncStart::kLeastSquares;
  if (planar || options.robust == Robust::kNone ||
      options.init == Initialization::kFile)
    return resolved;
  // Indices CheckGraph will refuse leave the start as it is.
  for (const int e : options.trusted_edge_indices)
    if (e < 0 || e >= graph.num_edges()) return resolved;
  // The trusted edges reach every vertex when no other edge is needed to
  // connect them as the whole graph is connected.
  const std::vector<char> trusted = TrustedEdgeMask(graph, options);
  if (KeepConnected(graph.topology(), trusted) == trusted)
    resolved.gnc_start = GncStart::kTrustedTree;
  return resolved;
}

// The edges a weighted solve needs: the trusted ones, those weighted above
// kInactiveWeight (internal/gnc.h), and as few others as keep every vertex
// tied to an anchor (KeepConnected).
EdgeMask ActiveEdges(const PoseGraph& graph, const std::vector<double>& weights,
                     const std::vector<char>& trusted);

// Stage 7: the report from Ceres' summary and the poses before and after.
// For 3-D graphs (PoseGraph, SE3d) and planar ones (PoseGraph2D, SE2d).
template <typename Group>
void FillReport(const BasicPoseGraph<Group>& graph,
                const LinearSolverSetup& setup,
                std::vector<Group> initial_poses, std::vector<Group> poses,
                BasicSolveReport<Group>* report);

}  // namespace internal
}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_INTERNAL_SOLVE_STAGES_H_
