// The matrices of SE-Sync's certificate, in the translation-explicit form
// (docs/math.md §13): the data matrix M with f(X) = tr(X M Xᵀ) for
// X = [t_1 … t_n | R_1 … R_n], the Lagrange multipliers Λ_i of the
// orthogonality constraints at X, and S = M − blkdiag(0, Λ_1, …, Λ_n). In d
// = 2 or 3 dimensions; certificate.cc decides from them.
#ifndef LIEGRAPH_SOLVER_INTERNAL_CERTIFICATE_MATRICES_H_
#define LIEGRAPH_SOLVER_INTERNAL_CERTIFICATE_MATRICES_H_

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "liegraph/core/pose_graph.h"

namespace liegraph {
namespace internal {

using CertificateMatrix = Eigen::SparseMatrix<double>;

// One edge of the SE-Sync objective κ‖R_j − R_i R̃‖²_F + τ‖t_j − t_i − R_i t̃‖²
// (i, j vertex indices). In 2-D only the top-left 2×2 of `rotation` and the
// first two entries of `translation` are used.
struct ChordalTerm {
  int i = 0;
  int j = 0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double kappa = 0;
  double tau = 0;
};

struct ChordalProblem {
  int dimension = 3;
  int num_poses = 0;
  std::vector<ChordalTerm> terms;
  // Number of unknowns of X's columns: n translations, then d n rotation
  // columns.
  int size() const { return num_poses * (1 + dimension); }
};

// The terms of the graph's SE-Sync objective, with the weights of
// ChordalWeightsOf (3-D) or PlanarChordalWeightsOf (planar), the same ones
// ChordalObjective sums.
ChordalProblem ChordalProblemOf(const PoseGraph& graph);
ChordalProblem ChordalProblemOf(const PoseGraph2D& graph);

// The connected components of the terms with τ > 0 (translations_only) or
// of all terms: each vertex's component root, one vertex of it.
std::vector<int> ComponentRoots(const ChordalProblem& problem,
                                bool translations_only);

// X = [t_1 … t_n | R_1 … R_n], d × (n + d n).
Eigen::MatrixXd StackPoses(const std::vector<SE3d>& poses);
Eigen::MatrixXd StackPoses(const std::vector<SE2d>& poses);

// The SE-Sync objective at X, term by term (tr(X M Xᵀ) in exact
// arithmetic).
double ObjectiveOfStack(const ChordalProblem& problem,
                        const Eigen::MatrixXd& X);

// What rounding alone leaves of the objective at X when the poses are
// exact: each term's residuals computed from entries with relative errors
// of kObjectiveRoundingUnits · ε (a converged solve of exact measurements
// ends about that close to them): κ d² u² for the d² entries of R_j − R_i R̃,
// τ d (u (‖t_i‖ + ‖t_j‖ + ‖t̃‖))² for t_j − t_i − R_i t̃, summed. Objectives
// below it are indistinguishable from 0 (noise-free graphs). It is each
// term's own scale, so a graph whose τ and κ differ by orders of magnitude
// keeps the resolution of its smaller terms.
inline constexpr double kObjectiveRoundingUnits = 1e4;
double ObjectiveResolution(const ChordalProblem& problem,
                           const Eigen::MatrixXd& X);

// One term's share of M on the columns [t_i, R_i (d), t_j, R_j (d)] of X:
// the term is tr(X_e m X_eᵀ), X_e those columns. (2 + 2d) square.
Eigen::MatrixXd TermMatrix(const ChordalTerm& term, int dimension);

// M, symmetric with both triangles stored, such that the SE-Sync objective
// of X is tr(X M Xᵀ).
CertificateMatrix DataMatrix(const ChordalProblem& problem);

// Λ_i = sym(R_iᵀ (X M)_i), (X M)_i the d columns of X M that multiply R_i;
// the blocks side by side, d × (d n). For any such blocks f* ≥ tr(Λ) +
// n d λ_min(Q − Λ) (weak duality), with equality of tr(Λ) and f(X) at a
// critical point.
Eigen::MatrixXd LagrangeMultipliers(const CertificateMatrix& M,
                                    const Eigen::MatrixXd& X, int dimension);

// S = M − blkdiag(0_n, Λ_1, …, Λ_n).
CertificateMatrix CertificateMatrixOf(const CertificateMatrix& M,
                                      const Eigen::MatrixXd& lambda,
                                      int num_poses, int dimension);

}  // namespace internal
}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_INTERNAL_CERTIFICATE_MATRICES_H_
