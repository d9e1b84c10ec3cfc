// Solve(): pose-graph optimisation with Ceres, the one place a
// ceres::Problem is built: one 7-double block per vertex moved by the chosen
// manifold, one cost per edge for the chosen objective, the gauge held
// constant, and the objective's metrics before and after. It runs as a
// chain of stages (internal/solve_stages.h): check the graph → choose the
// gauge → initialise → build the problem → choose the linear solver → run
// Ceres → report.
#ifndef LIEGRAPH_SOLVER_SOLVE_H_
#define LIEGRAPH_SOLVER_SOLVE_H_

#include <ceres/iteration_callback.h>
#include <ceres/solver.h>
#include <ceres/types.h>

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "liegraph/core/enum_names.h"
#include "liegraph/core/pose_graph.h"
#include "liegraph/core/status.h"
#include "liegraph/solver/certificate.h"
#include "liegraph/solver/initialize.h"
#include "liegraph/solver/linear_solver_choice.h"
#include "liegraph/solver/objectives.h"
#include "liegraph/solver/parametrization.h"
#include "liegraph/solver/robust.h"
#include "liegraph/solver/staircase.h"

namespace liegraph {

enum class Initialization { kFile, kOdometry, kChordal };
enum class Loss { kNone, kHuber, kCauchy };
// What to do with edges whose full 6×6 information is not positive definite
// (only the objectives that use all of it care): refuse the graph, or
// replace each by its nearest positive-definite matrix
// (NearestPositiveDefinite, core/information.h).
enum class InformationFix { kRefuse, kClamp };
// How objective chordal is minimised on 3-D graphs: Ceres (LM on the
// chordal residuals, with the chosen parametrization and Jacobians), or
// Newton's method with the exact Riemannian Hessian (chordal_newton.h),
// which converges in a handful of iterations where LM crawls. auto: newton
// for objective chordal with loss none on 3-D graphs, ceres otherwise.
enum class ChordalSolver { kAuto, kCeres, kNewton };

// The preconditioner of CGNR's conjugate gradients (the iterative linear
// solver of large lattice-like graphs). jacobi: Ceres' block Jacobi (one
// 6×6 block per pose). subgraph: Ceres' SUBSET preconditioner on the
// residuals of a breadth-first spanning tree of the graph (the subgraph
// preconditioner of Dellaert et al., IROS 2010), factored by sparse Cholesky
// without fill. auto: jacobi — on generated 3-D grids the tree needs at
// least 12–70× more conjugate-gradient iterations per LM step than Jacobi
// (it hits the cap of 500), on spheres up to 18×, and 4–40× the time
// (bench/analysis.md, "Subgraph preconditioner").
enum class Preconditioner { kAuto, kJacobi, kSubgraph };

template <>
struct EnumNames<Initialization> {
  static constexpr std::array<EnumName<Initialization>, 3> kTable{{
      {Initialization::kFile, "file"},
      {Initialization::kOdometry, "odometry"},
      {Initialization::kChordal, "chordal"},
  }};
};
template <>
struct EnumNames<Loss> {
  static constexpr std::array<EnumName<Loss>, 3> kTable{
      {{Loss::kNone, "none"},
       {Loss::kHuber, "huber"},
       {Loss::kCauchy, "cauchy"}}};
};
template <>
struct EnumNames<ChordalSolver> {
  static constexpr std::array<EnumName<ChordalSolver>, 3> kTable{
      {{ChordalSolver::kAuto, "auto"},
       {ChordalSolver::kCeres, "ceres"},
       {ChordalSolver::kNewton, "newton"}}};
};
template <>
struct EnumNames<Preconditioner> {
  static constexpr std::array<EnumName<Preconditioner>, 3> kTable{
      {{Preconditioner::kAuto, "auto"},
       {Preconditioner::kJacobi, "jacobi"},
       {Preconditioner::kSubgraph, "subgraph"}}};
};
template <>
struct EnumNames<InformationFix> {
  static constexpr std::array<EnumName<InformationFix>, 2> kTable{
      {{InformationFix::kRefuse, "refuse"}, {InformationFix::kClamp, "clamp"}}};
};
// The Ceres choices SolveOptions exposes, by the names Ceres' own string
// conversions accept (lower case).
template <>
struct EnumNames<ceres::TrustRegionStrategyType> {
  static constexpr std::array<EnumName<ceres::TrustRegionStrategyType>, 2>
      kTable{{{ceres::LEVENBERG_MARQUARDT, "levenberg_marquardt"},
              {ceres::DOGLEG, "dogleg"}}};
};
template <>
struct EnumNames<ceres::LinearSolverType> {
  static constexpr std::array<EnumName<ceres::LinearSolverType>, 7> kTable{{
      {ceres::SPARSE_NORMAL_CHOLESKY, "sparse_normal_cholesky"},
      {ceres::CGNR, "cgnr"},
      {ceres::DENSE_QR, "dense_qr"},
      {ceres::DENSE_NORMAL_CHOLESKY, "dense_normal_cholesky"},
      {ceres::DENSE_SCHUR, "dense_schur"},
      {ceres::SPARSE_SCHUR, "sparse_schur"},
      {ceres::ITERATIVE_SCHUR, "iterative_schur"},
  }};
};
template <>
struct EnumNames<ceres::SparseLinearAlgebraLibraryType> {
  static constexpr std::array<EnumName<ceres::SparseLinearAlgebraLibraryType>,
                              3>
      kTable{{{ceres::SUITE_SPARSE, "suite_sparse"},
              {ceres::EIGEN_SPARSE, "eigen_sparse"},
              {ceres::CX_SPARSE, "cx_sparse"}}};
};

inline constexpr double kDirectFunctionTolerance = 1e-10;
inline constexpr double kIterativeFunctionTolerance = 1e-7;

// One step of graduated non-convexity, for progress reports.
struct GncStep {
  int iteration = 0;  // 0: the least-squares start
  double mu = 0;
  int inliers = 0;  // edges of weight ≥ ½
  int outliers = 0;
  int solves = 0;   // Ceres solves so far
  double cost = 0;  // Σ w ‖r‖² at the step's start
};

// A phase of Solve() begins (finished false) or ends (finished true, with
// its seconds), for progress reports. Phases, in order: "check" (the
// graph's rules and information), "init" (the initial poses), "build" (the
// Ceres problem), "solve" (the optimiser, GNC's solves included), and with
// SolveOptions::certify "certify" (after the chordal solve's "solve"; with
// another objective the phases of the final solve follow), and, when the
// certificate refuses and SolveOptions::staircase asks, "staircase", the
// polish's phases and "certify" again.
struct PhaseProgress {
  std::string phase;
  bool finished = false;
  double seconds = 0;
};

// Each field's name is also the tools' flag for it. The defaults were chosen
// by measurement: bench/report.md ("levers") has the numbers.
struct SolveOptions {
  Objective objective = Objective::kSe3Log;
  PoseParametrization parametrization = PoseParametrization::kSe3;
  Jacobians jacobians = Jacobians::kAnalytic;
  Initialization init = Initialization::kChordal;
  Loss loss = Loss::kNone;
  double loss_scale = 1.0;  // > 0, in units of the whitened residual
  InformationFix information_fix = InformationFix::kRefuse;
  // Hold one vertex of every connected component constant instead of
  // refusing a disconnected graph.
  bool fix_each_component = false;

  ceres::TrustRegionStrategyType trust_region = ceres::LEVENBERG_MARQUARDT;
  // Unset: chosen per graph by ChooseLinearSolver() (sparse Cholesky unless
  // its factorisation would be too expensive, then CGNR, which gives way to
  // the sparse Cholesky when a step's CG costs more than a factorisation:
  // CgIterationsWorthFactorising()). A given solver is never replaced.
  std::optional<ceres::LinearSolverType> linear_solver;
  // Unset: chosen per graph by ChooseSparseLibrary() (Eigen's simplicial
  // Cholesky for small factorisations, CHOLMOD's supernodal one otherwise).
  std::optional<ceres::SparseLinearAlgebraLibraryType> sparse_library;
  // Iterative linear solvers (cgnr): each step's conjugate gradients stop
  // when the residual of the normal equations has dropped by this factor
  // (Ceres' `eta`), or after max_cg_iterations. Ceres' default is 0.1;
  // 0.3 takes more but much cheaper LM steps to the same χ² (within 1e-6 of
  // the sparse Cholesky's) on generated grids of 10k–300k poses, 1.3–2.3×
  // faster (bench/analysis.md, "CGNR's forcing tolerance").
  double cg_tolerance = 0.3;    // in (0, 1)
  int max_cg_iterations = 500;  // ≥ 1
  // cgnr's preconditioner (see Preconditioner); subgraph needs cgnr (given,
  // or chosen by the automatic linear solver choice; with a factorisation
  // chosen it is not used, and linear_solver_reason says so).
  Preconditioner preconditioner = Preconditioner::kAuto;
  // Ceres' threads; 0: one per whole 2·10⁵ scalar residuals, at least one, at
  // most the hardware threads (internal::CeresThreads).
  int num_threads = 0;
  // Threads that SuiteSparse's OpenMP regions may use during the solve.
  // CHOLMOD's supernodal factorisation asks for 4 threads per supernode
  // whatever the machine; where that fork/join costs more than it gains,
  // 1 makes every region inactive (max-active-levels 0); more is applied
  // through the runtime's dynamic adjustment. Set on the calling thread and
  // restored afterwards; 0 leaves the runtime alone.
  int openmp_threads = 1;
  int max_iterations = 100;  // ≥ 0; 0 evaluates the start and stops
  // Stop when an LM step lowers the cost by less than this fraction of it.
  // Unset: kDirectFunctionTolerance with a direct linear solver,
  // kIterativeFunctionTolerance with an iterative one, whose inexact steps
  // approach the minimum only linearly. With robust = gnc_tls the solves
  // of the Geman–McClure warm-up stop at 1e-4 when this is tighter
  // (internal/solve_stages.h); the final ones use this.
  std::optional<double> function_tolerance;
  // Stop when ‖x − Plus(x, −g)‖∞, the projected gradient in the stored
  // numbers, is below this.
  double gradient_tolerance = 1e-12;
  double parameter_tolerance = 1e-10;
  // Levenberg–Marquardt / dogleg trust region: the radius of the first step
  // and its upper bound. 1e8 (Ceres' default is 1e4) starts next to
  // Gauss–Newton, which from the chordal start saves about half the
  // iterations.
  double initial_trust_region_radius = 1e8;
  double max_trust_region_radius = 1e16;

  // Outlier-robust solving (robust.h): none, or graduated non-convexity
  // with truncated least squares or Geman–McClure. It replaces `loss`, which
  // must then be none: GNC's surrogate is the robust loss, and a Huber or
  // Cauchy loss under it would move the inlier threshold.
  Robust robust = Robust::kNone;
  // The probability of the χ² distribution (of the edge's whitened squared
  // residual, 6 degrees of freedom; 3 for planar graphs) below which an edge
  // counts as an inlier, in (0, 1): c̄² = ChiSquareQuantile(inlier_threshold,
  // 6).
  double inlier_threshold = 0.9999;
  // Whether that threshold trusts the information's scale or estimates it
  // from the data (robust.h), and a factor (≥ 1) on the estimated threshold.
  InlierScale inlier_scale = InlierScale::kEstimated;
  double inlier_scale_margin = 1;
  // Edges GNC holds as known inliers: the odometry (consecutive ids), or
  // none; plus those listed here (edge indices).
  TrustedEdges trusted_edges = TrustedEdges::kOdometry;
  std::vector<int> trusted_edge_indices;
  // GNC's schedule: μ is multiplied (TLS) or divided (GM) by gnc_mu_step
  // (> 1) after each reweighting, for at most gnc_max_iterations steps.
  double gnc_mu_step = 1.4;
  int gnc_max_iterations = 100;
  // Where GNC starts (robust.h). kChordal needs init chordal; with another
  // init GNC starts from a least-squares solve from it. kAuto: the trusted
  // tree where it can run.
  GncStart gnc_start = GncStart::kAuto;

  // Objective chordal: Ceres or Newton (ChordalSolver). Newton uses
  // max_iterations, function_tolerance (default 1e-15), gradient_tolerance,
  // cancel, on_iteration (cost ½f, as Ceres') and the gauge; the Ceres
  // options do not apply to it, and auto keeps Ceres when linear_solver or
  // sparse_library is given.
  ChordalSolver chordal_solver = ChordalSolver::kAuto;

  // Certify global optimality (certificate.h) for the SE-Sync objective.
  // With objective chordal the solution is certified. With another
  // objective Solve() first solves the chordal objective from the
  // initialisation, certifies that optimum and starts the final solve from
  // it (the certificate is for the SE-Sync objective, not the final one).
  // Needs robust none: the certificate is for the least-squares objective
  // over every edge.
  bool certify = false;
  // The suboptimality to prove, relative to the objective, in (0, 1)
  // (CertifyOptions::relative_tolerance).
  double certify_tolerance = 1e-6;
  // When the certificate refuses the chordal optimum (a local minimum or a
  // saddle; not when it only stopped short, which the polish mends), climb
  // SE-Sync's Riemannian staircase (staircase.h) from it, up to rank
  // staircase_max_rank (in [3, 50]; a rank no higher than the graph's
  // dimension climbs nothing), and certify the rounded, refined poses. Not with
  // vertices held beyond the gauge (the certificate is for the free problem).
  bool staircase = true;
  int staircase_max_rank = 10;

  // Called after every iteration (e.g. to print progress).
  std::function<void(const ceres::IterationSummary&)> on_iteration;
  // Called after every GNC step (robust != none).
  std::function<void(const GncStep&)> on_gnc_step;
  // Called as each phase begins and ends.
  std::function<void(const PhaseProgress&)> on_phase;
  // Called after each linear solve of the chordal initialisation
  // (ChordalOptions::on_stage).
  std::function<void(const ChordalStageProgress&)> on_init_stage;
  // Stops the solve once it reads true (a signal handler or another thread
  // sets it): checked after every iteration of the optimiser and every
  // linear solve of the initialisation. Set during the optimiser, Solve()
  // returns the current iterate, with report->interrupted and termination
  // "INTERRUPTED"; set before it, Solve() returns a cancelled error and no
  // report. The flag must outlive the call.
  const CancelFlag* cancel = nullptr;
};

// Invalid argument, naming the field and its value, if an option is out of
// its range (e.g. "loss_scale must be > 0 (got -1)").
Status ValidateSolveOptions(const SolveOptions& options);

// What a solve found, for 3-D graphs (SolveReport) and planar ones
// (PlanarSolveReport, planar.h): the same fields, the poses of the
// graph's group.
template <typename Group>
struct BasicSolveReport {
  std::vector<Group> poses;          // indexed like graph.vertices()
  std::vector<Group> initial_poses;  // where the optimiser started
  bool usable = false;               // Ceres' IsSolutionUsable()
  std::string termination;  // CONVERGENCE, NO_CONVERGENCE, FAILURE, …,
                            // INTERRUPTED (SolveOptions::cancel)
  bool interrupted = false;
  std::string message;  // Ceres' message
  int iterations = 0;
  double init_seconds = 0;
  double solve_seconds = 0;       // Ceres' total time
  double evaluation_seconds = 0;  // residuals and Jacobians
  double linear_solver_seconds = 0;
  double initial_cost = 0;  // ½Σ‖r‖² of the chosen objective
  double final_cost = 0;
  double g2o_chi2_initial = 0;  // Σ eᵀΩe, g2o's EdgeSE3 (EdgeSE2) error
  double g2o_chi2_final = 0;
  double chordal_initial = 0;  // the SE-Sync objective (no ½)
  double chordal_final = 0;
  double check_seconds = 0;  // phase "check"
  double build_seconds = 0;  // phase "build"
  int components = 1;
  int fixed_vertices = 0;
  int information_clamped = 0;  // edges changed by InformationFix::kClamp
  // The linear solver and sparse library that ran, why, and the estimate
  // they were chosen from (see linear_solver_choice.h).
  ceres::LinearSolverType linear_solver = ceres::SPARSE_NORMAL_CHOLESKY;
  ceres::SparseLinearAlgebraLibraryType sparse_library = ceres::SUITE_SPARSE;
  CholeskyEstimate cholesky_estimate;
  std::string linear_solver_reason;
  // The iterative solver's preconditioner that ran (jacobi or subgraph;
  // jacobi also when a factorisation ran, which has none).
  Preconditioner preconditioner = Preconditioner::kJacobi;
  double function_tolerance = 0;  // the one used
  // The last Ceres solve's summary (with robust != none, GNC's final solve;
  // `iterations` and the seconds above add up all of GNC's solves).
  ceres::Solver::Summary summary;

  // Robust solves (robust != none): the inlier threshold c̄², each edge's
  // final weight (indexed like graph.edges()), the edges judged outliers
  // (ascending indices), and GNC's steps and Ceres solves.
  double inlier_threshold_squared = 0;
  // The start GNC ran from (SolveOptions::gnc_start, kAuto resolved).
  GncStart gnc_start = GncStart::kAuto;
  // The factor on the information's threshold (1 with
  // InlierScale::kInformation; the estimated noise's threshold over c̄²
  // with kEstimated), and how many estimates set it (at the start's first
  // solve and after each GNC run; at most 1 + 3). The last estimate's noise
  // scale s² (the information's scale is off by this factor) and tail ν
  // (internal/noise_scale.h; 0 for the Gaussian).
  double inlier_scale_factor = 1;
  int inlier_scale_rounds = 0;
  double inlier_noise_scale = 1;
  double inlier_tail_dof = 0;
  // The start's scales of the information's translation and rotation blocks
  // (EstimateStartNoise, internal/tree_innovations.h; 1 without them): the
  // robust solve classifies on the information divided by them.
  double inlier_translation_scale = 1;
  double inlier_rotation_scale = 1;
  // Edges the group test held out (internal/gnc.h, GroupTest), over the
  // whole solve.
  int group_rejected_edges = 0;
  std::vector<double> edge_weights;
  std::vector<int> outlier_edges;
  int gnc_iterations = 0;
  int gnc_solves = 0;
  // GNC steps on the robust chordal start's rotation and translation
  // stages (each one linear solve), 0 without it.
  int start_gnc_iterations = 0;

  // With SolveOptions::certify: the certificate (of the chordal solve
  // polished with every tolerance at its floor when the first certificate
  // failed), and what it is of: the
  // solution ("solution", objective chordal), or the chordal stage's
  // optimum the final solve started from ("chordal_stage"), whose solve's
  // iterations and seconds (check to solve) are given here and counted in
  // none of the fields above.
  std::optional<Certificate> certificate;
  std::string certificate_of;
  // Objective chordal ran on Newton's method (chordal_solver), not Ceres.
  bool chordal_newton = false;
  int chordal_stage_iterations = 0;
  double chordal_stage_seconds = 0;
  // Iterations of the chordal solve's polishes: when its first certificate
  // failed near the tolerance, and after the staircase (counted in
  // `iterations` or chordal_stage_iterations).
  int certificate_polish_iterations = 0;
  // The staircase, when it ran (SolveOptions::staircase): its ranks, and the
  // certificate above is then of the poses it ended at (after their polish,
  // whose iterations are counted in `iterations` or
  // chordal_stage_iterations).
  std::optional<StaircaseSummary> staircase;
};
using SolveReport = BasicSolveReport<SE3d>;

// Optimises the poses of `graph`. Errors (and no report): invalid argument
// for options out of range; invalid input for a graph it cannot solve (no
// vertices or edges, several connected components without
// fix_each_component, information the objective cannot use, with
// "file:line" of the first such edge); the initialisation's error. The
// error's suggested_option() names the option that lets it proceed, where
// there is one. A solver failure is not an error: see report->usable.
Status Solve(const PoseGraph& graph, const SolveOptions& options,
             SolveReport* report);

}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_SOLVE_H_
