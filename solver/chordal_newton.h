// Newton's method with the exact Riemannian Hessian on the 3-D SE-Sync
// objective f = Σ κ‖R_j − R_i R̃_ij‖²_F + τ‖t_j − t_i − R_i t̃_ij‖² on
// (R³ × SO(3))ⁿ. Gauss–Newton (Ceres' LM on the chordal residuals)
// drops the curvature of the rotation constraint, which at the optimum of a
// noisy graph is large (−(tr Λ_i I − Λ_i) per rotation); with it the steps
// are Newton's, and the solve converges quadratically where LM crawls
// (torus3D: 100 LM iterations against a handful). Each step is one
// CHOLMOD factorisation of the 6n × 6n Hessian, damped Levenberg–Marquardt
// style (Nielsen's rule) as far as its quadratic model is trusted. The
// derivation is in docs/math.md §14.
#ifndef LIEGRAPH_SOLVER_CHORDAL_NEWTON_H_
#define LIEGRAPH_SOLVER_CHORDAL_NEWTON_H_

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <functional>
#include <string>
#include <vector>

#include "liegraph/core/pose_graph.h"
#include "liegraph/core/status.h"

namespace liegraph {

struct ChordalNewtonIteration {
  int iteration = 0;
  double objective = 0;  // f after the step (before it for iteration 0)
  double gradient_max_norm = 0;
  double step_norm = 0;
  double damping = 0;  // μ of H + μ·s·I after the step
  bool accepted = true;
  double cumulative_seconds = 0;
};

struct ChordalNewtonOptions {
  int max_iterations = 100;
  // Stop once an accepted step lowers f by less than this fraction of it,
  // or the gradient's largest entry is below gradient_tolerance.
  double function_tolerance = 1e-15;
  double gradient_tolerance = 1e-12;
  std::function<void(const ChordalNewtonIteration&)> on_iteration;
  const CancelFlag* cancel = nullptr;  // checked after every iteration
};

struct ChordalNewtonSummary {
  std::vector<ChordalNewtonIteration> iterations;  // iteration 0: the start
  double initial_objective = 0;
  double final_objective = 0;
  // CONVERGENCE, NO_CONVERGENCE (max_iterations), FAILURE (no step could be
  // made) or INTERRUPTED.
  std::string termination;
  std::string message;
  double seconds = 0;
  double linear_solver_seconds = 0;
};

// Minimises the SE-Sync objective of `graph` from *poses (indexed like
// graph.vertices()), holding the vertices `held` (vertex indices) fixed:
// the gauge. Poses move by t ← t + δt, R ← R Exp(ω).
Status SolveChordalNewton(const PoseGraph& graph, const std::vector<int>& held,
                          const ChordalNewtonOptions& options,
                          std::vector<SE3d>* poses,
                          ChordalNewtonSummary* summary);

namespace internal {
// The gradient and the exact Hessian of f at the poses in the coordinates
// [δt_i; ω_i] of every vertex (6n, vertex order), for tests.
void ChordalGradientAndHessian(const PoseGraph& graph,
                               const std::vector<SE3d>& poses,
                               Eigen::VectorXd* gradient,
                               Eigen::SparseMatrix<double>* hessian);
}  // namespace internal

}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_CHORDAL_NEWTON_H_
