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
#include <vector>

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

// The unknowns SolveByReducedJacobiCg eliminates: an independent set of H's
// graph (no two of them coupled by a nonzero entry of H) among the unknowns
// with a finite positive diagonal, chosen greedily in breadth-first order,
// which on a bipartite graph (a lattice) is one of its two colour classes.
std::vector<char> EliminableUnknowns(const Eigen::SparseMatrix<double>& H);

// SolveByJacobiCg on the Schur complement: the unknowns r of
// EliminableUnknowns(H) are eliminated exactly (their block H_rr is
// diagonal), CG with S's diagonal as preconditioner solves
// S x_b = B_b − H_br H_rr⁻¹ B_r for the rest, S = H_bb − H_br H_rr⁻¹ H_rb, and
// x_r = H_rr⁻¹ (B_r − H_rb x_b). The residual of H X = B is then S's
// residual in the b rows and 0 in the r rows, so the stopping rule and
// relative_residual are SolveByJacobiCg's with the warm start's residual
// taken after the elimination. An iteration costs about one product with H,
// and on a bipartite graph CG on S needs half the iterations (the classical
// red-black reduction). *eliminated, when given, receives the number of r.
CgOutcome SolveByReducedJacobiCg(
    const Eigen::SparseMatrix<double>& H,
    const Eigen::Matrix<double, Eigen::Dynamic, 3>& B, double tolerance,
    int max_iterations, int threads,
    Eigen::Matrix<double, Eigen::Dynamic, 3>* X, int* eliminated = nullptr);

}  // namespace internal
}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_INTERNAL_JACOBI_CG_H_
