// Solve(): pose-graph optimisation with Ceres. This is the one place a
// ceres::Problem is built: one 7-double block per vertex with the chosen
// manifold, one cost per edge for the chosen objective, the gauge held
// constant, and the objective's metrics before and after.
#ifndef LIEGRAPH_SOLVER_SOLVE_H_
#define LIEGRAPH_SOLVER_SOLVE_H_

#include <ceres/iteration_callback.h>
#include <ceres/solver.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "liegraph/datasets/pose_graph.h"
#include "liegraph/datasets/status.h"
#include "liegraph/manifold/ceres_manifolds.h"
#include "liegraph/solver/linear_solver_choice.h"
#include "liegraph/solver/objectives.h"

namespace liegraph {

enum class Initialization { kFile, kOdometry, kChordal };
enum class Loss { kNone, kHuber, kCauchy };
// What to do with edges whose full 6×6 information is not positive definite
// (only the objectives that use all of it care): refuse the graph, or
// replace each by its nearest positive-definite matrix.
enum class InformationFix { kRefuse, kClamp };

// "file", "odometry", "chordal"; "none", "huber", "cauchy"; "refuse", "clamp".
std::string ToString(Initialization init);
bool ParseInitialization(const std::string& name, Initialization* out);
std::string ToString(Loss loss);
bool ParseLoss(const std::string& name, Loss* out);
std::string ToString(InformationFix fix);
bool ParseInformationFix(const std::string& name, InformationFix* out);

// The eigenvalue floor of InformationFix::kClamp, relative to the largest
// eigenvalue of the matrix being fixed.
inline constexpr double kInformationClampRelativeFloor = 1e-6;

// The nearest (Frobenius) symmetric matrix to `information` whose
// eigenvalues are at least kInformationClampRelativeFloor × the largest one.
Matrix6d ClampInformation(const Matrix6d& information);

inline constexpr double kDirectFunctionTolerance = 1e-10;
inline constexpr double kIterativeFunctionTolerance = 1e-7;

struct SolveOptions {
  Objective objective = Objective::kSe3Log;
  PoseParametrization parametrization = PoseParametrization::kSe3;
  Jacobians jacobians = Jacobians::kAnalytic;
  Initialization init = Initialization::kChordal;
  Loss loss = Loss::kNone;
  double loss_scale = 1.0;
  InformationFix information_fix = InformationFix::kRefuse;
  // Hold one vertex of every connected component constant instead of
  // refusing a disconnected graph.
  bool fix_each_component = false;

  // Ceres: Levenberg–Marquardt with a sparse Cholesky.
  ceres::TrustRegionStrategyType trust_region = ceres::LEVENBERG_MARQUARDT;
  // Unset: chosen per graph by ChooseLinearSolver() (sparse Cholesky unless
  // its factorisation would be too expensive, then CGNR).
  std::optional<ceres::LinearSolverType> linear_solver;
  // Unset: chosen per graph by ChooseSparseLibrary() (Eigen's simplicial
  // Cholesky for small factorisations, CHOLMOD's supernodal one otherwise).
  std::optional<ceres::SparseLinearAlgebraLibraryType> sparse_library;
  // Iterative linear solvers (cgnr): each LM step's conjugate gradients stop
  // when the residual of the normal equations has dropped by this factor
  // (Ceres' `eta`), or after max_cg_iterations.
  // Ceres' default. 1e-2 saves LM steps on a 10k-pose grid (2.0 instead of
  // 6.7 s at function tolerance 1e-10) but on the 100k grid CG then runs
  // into max_cg_iterations and LM needs 45 steps (650 s instead of 170 s);
  // measured 2026-12-12 while choosing the defaults, not in the report.
  double cg_tolerance = 1e-1;
  int max_cg_iterations = 500;
  int num_threads = 0;  // 0: all hardware threads
  // Threads that SuiteSparse's OpenMP regions may use during the solve.
  // CHOLMOD's supernodal factorisation asks for 4 threads per supernode
  // whatever the machine; on 2 cores that fork/join costs more than it
  // gains (bench/report.md, "CHOLMOD's own OpenMP threads" levers: 4
  // threads cost sphere2500 0.30 -> 0.46 s, torus3D 0.76 -> 0.95 s). 1 makes
  // every region inactive (max-active-levels 0); more is applied through the
  // runtime's dynamic adjustment. Set on the calling thread and restored
  // afterwards; 0 leaves the runtime alone.
  int openmp_threads = 1;
  int max_iterations = 100;  // 0 evaluates the start and stops
  // Stop when an LM step lowers the cost by less than this fraction of it.
  // Unset: kDirectFunctionTolerance with a direct linear solver,
  // kIterativeFunctionTolerance with an iterative one, whose inexact steps
  // approach the minimum only linearly (100k-pose grid, CGNR: 1e-10 takes
  // 20 steps and 161 s, 1e-7 takes 4 steps and 37.5 s, and the chi2 differs
  // by 1e-7 relative; bench/report.md, scale).
  std::optional<double> function_tolerance;
  double gradient_tolerance = 1e-12;
  double parameter_tolerance = 1e-10;
  // Levenberg–Marquardt / dogleg trust region: the radius of the first
  // step and its upper bound. 1e8 (Ceres' default is 1e4) starts next to
  // Gauss–Newton: from the chordal start LM then needs 4 instead of 10
  // iterations on sphere2500, 5 instead of 8 on torus3D and 7 instead of 16
  // on parking-garage, to the same g2o chi2 (bench/report.md).
  double initial_trust_region_radius = 1e8;
  double max_trust_region_radius = 1e16;

  // Called after every iteration (e.g. to print progress).
  std::function<void(const ceres::IterationSummary&)> on_iteration;
};

struct SolveReport {
  std::vector<SE3d> poses;          // indexed like graph.vertices
  std::vector<SE3d> initial_poses;  // where the optimiser started
  bool usable = false;              // Ceres' IsSolutionUsable()
  std::string termination;          // CONVERGENCE, NO_CONVERGENCE, FAILURE, …
  std::string message;              // Ceres' message
  int iterations = 0;
  double init_seconds = 0;
  double solve_seconds = 0;       // Ceres' total time
  double evaluation_seconds = 0;  // residuals and Jacobians
  double linear_solver_seconds = 0;
  double initial_cost = 0;  // ½Σ‖r‖² of the chosen objective
  double final_cost = 0;
  double g2o_chi2_initial = 0,
         g2o_chi2_final = 0;  // Σ eᵀΩe, g2o's EdgeSE3 error
  double chordal_initial = 0,
         chordal_final = 0;  // the SE-Sync objective (no ½)
  int components = 1;
  int fixed_vertices = 0;
  int information_clamped = 0;  // edges changed by InformationFix::kClamp
  // When the linear solver was left to liegraph: the estimate it was chosen
  // from, and why (see linear_solver_choice.h); summary says which ran.
  CholeskyEstimate cholesky_estimate;
  std::string linear_solver_reason;
  double function_tolerance = 0;  // the one used
  ceres::Solver::Summary summary;
};

// Optimises the poses of `graph`. Returns an error (and no report) for
// inputs it cannot solve: an empty graph, a disconnected graph without
// fix_each_component, an information matrix the objective cannot use (with
// "file:line" of the first such edge and how many there are), a failed
// initialisation. A solver failure is not an error: see report->usable.
Status Solve(const PoseGraph& graph, const SolveOptions& options,
             SolveReport* report);

// `graph` with its vertices moved to `poses`.
PoseGraph WithPoses(const PoseGraph& graph, const std::vector<SE3d>& poses);

}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_SOLVE_H_
