// Conjugate gradients with the diagonal (Jacobi) preconditioner on a
// symmetric positive definite sparse system with three right-hand sides at
// once (the chordal initialisation's H X = B, X with one column per
// coordinate). The three runs are independent (each column has its own step
// lengths and stops on its own), but each iteration multiplies H by all three
// search directions in one pass over H, which is what the iteration costs on
// large graphs: Eigen's ConjugateGradient takes one right-hand side at a time
// and so reads H three times as often.
#ifndef LIEGRAPH_SOLVER_INTERNAL_JACOBI_CG_H_
#define LIEGRAPH_SOLVER_INTERNAL_JACOBI_CG_H_

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace liegraph {
namespace internal {

struct CgOutcome {
  bool converged = true;
  int iterations = 0;            // the most any column took
  double relative_residual = 0;  // the worst column's, against its target
};

// Solves H X = B (H symmetric, both triangles stored) from the warm start in
// *X. Column c stops once ‖b_c − H x_c‖ ≤ tolerance · max(‖b_c‖, ‖b_c − H
// x⁰_c‖) (x⁰ the warm start); a zero b_c gives x_c = 0. Not converged if a
// column reaches max_iterations first (X then holds the last iterate), or
// when a search direction has no positive curvature (H not positive
// definite, or not finite). relative_residual is ‖b_c − H x_c‖ /
// max(‖b_c‖, ‖b_c − H x⁰_c‖), worst c. The product H p runs on up to
// `threads` threads (0: all hardware threads), one per 5·10⁵ entries of H.
// H must be compressed.
CgOutcome SolveByJacobiCg(const Eigen::SparseMatrix<double>& H,
                          const Eigen::Matrix<double, Eigen::Dynamic, 3>& B,
                          double tolerance, int max_iterations, int threads,
                          Eigen::Matrix<double, Eigen::Dynamic, 3>* X);

}  // namespace internal
}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_INTERNAL_JACOBI_CG_H_
