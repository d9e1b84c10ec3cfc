// SE-Sync's Riemannian staircase (Rosen, Carlone, Bandeira, Leonard, IJRR
// 2019; Boumal's staircase): when the certificate refuses a critical point
// of the SE-Sync objective at rank d (a local minimum or a saddle), lift the
// rotations to Stiefel blocks Y_i ∈ St(d, r + 1) and the translations to
// R^{r+1}, step along the certificate's direction of negative curvature
// (it descends: the new row is a direction of curvature λ_min < 0), minimise
// again at rank r + 1 by Newton's method on (R^r × St(d, r))ⁿ with the exact
// Riemannian Hessian (internal/damped_newton.h), and verify there with the
// same certificate. A certified lifted point is a global optimum of the
// semidefinite relaxation, whose value bounds f* from below; it is rounded to
// SO(d)ⁿ (the d leading singular directions, the reflection that most blocks
// need, the nearest rotation per block) and refined by Newton at rank d.
// When the relaxation is exact (every graph of the benchmarks) the refined
// poses certify as the global optimum. The derivation is in docs/math.md
// §15.
#ifndef LIEGRAPH_SOLVER_STAIRCASE_H_
#define LIEGRAPH_SOLVER_STAIRCASE_H_

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <string>
#include <vector>

#include "liegraph/core/pose_graph.h"
#include "liegraph/core/status.h"
#include "liegraph/solver/certificate.h"
#include "liegraph/solver/chordal_newton.h"

namespace liegraph {

struct StaircaseOptions {
  // The highest rank tried (SE-Sync's default r_max is 10); > d.
  int max_rank = 10;
  // The certificate at each rank (its cancel flag is the staircase's too).
  CertifyOptions certify;
  // Newton at each rank and for the refinement after rounding.
  ChordalNewtonOptions newton;
  // Newton's iterations at each lifted rank, at most (and at most
  // newton.max_iterations). A lifted solve that does not converge within
  // them ends the climb (where the relaxation is not exact, on very noisy
  // graphs, Newton crawls at every rank); where it is exact the public
  // graphs' lifted solves converge in at most 38 from any start tried
  // (bench/certify.md).
  int max_lifted_iterations = 100;
};

struct StaircaseStep {
  int rank = 0;
  double objective = 0;       // f at the rank's critical point
  double min_eigenvalue = 0;  // its certificate's λ_min (or −η certified)
  bool certified = false;
  int newton_iterations = 0;
  double line_search_step = 0;  // α of the lift into this rank
  // How Newton's solve at this rank ended (ChordalNewtonSummary's
  // termination). The certificate is tried whatever it says; a FAILURE
  // ends the climb.
  std::string newton_termination;
  double seconds = 0;
};

struct StaircaseSummary {
  // Where it started: the refused critical point's f and λ_min.
  double start_objective = 0;
  double start_min_eigenvalue = 0;
  std::vector<StaircaseStep> steps;  // each rank above d, in order
  // The rank whose critical point was certified; 0 if none up to max_rank.
  int certified_rank = 0;
  // f there, within the certificate's tolerance of the relaxation's optimum
  // (which is ≤ f*), and that certificate's proved lower bound tr Λ − n d η
  // on the relaxation's optimum, hence on f*.
  double relaxation_objective = 0;
  double relaxation_lower_bound = 0;
  // Whether the last lifted point was rounded and refined at rank d, and
  // whether that moved the poses (they were lower than the start's).
  bool rounded = false;
  bool moved = false;
  double rounded_objective = 0;  // f after rounding, before the refinement
  double final_objective = 0;    // f where it ended (the start's if not moved)
  // Newton's iterations at the lifted ranks, and in the refinement at rank d.
  int newton_iterations = 0;
  int refinement_iterations = 0;
  double seconds = 0;
  std::string message;
};

// From *poses, a critical point that `refused` (its certificate, with
// negative_curvature_direction and _translations) did not certify, climbs
// the staircase and writes the refined rounded poses into *poses. `held`
// (vertex indices, at most one per connected component) are held fixed in
// every Newton solve, the gauge, and keep their poses. With a component
// holding more than one vertex (constraints the certificate does not
// know) it climbs nothing and says so in summary->message.
// Without a direction in `refused`, or one whose length is not the graph's,
// invalid argument. Cancelled when options.certify.cancel is set during it
// (the poses are then those it started from).
Status EscapeByStaircase(const PoseGraph& graph, const std::vector<int>& held,
                         const Certificate& refused,
                         const StaircaseOptions& options,
                         std::vector<SE3d>* poses, StaircaseSummary* summary);
Status EscapeByStaircase(const PoseGraph2D& graph, const std::vector<int>& held,
                         const Certificate& refused,
                         const StaircaseOptions& options,
                         std::vector<SE2d>* poses, StaircaseSummary* summary);

namespace internal {
struct ChordalProblem;
// For tests, on stacks X = [t_1 … t_n | Y_1 … Y_n] of rank r = X.rows()
// with the vertices `held` fixed: the gradient and the exact Hessian of f ∘
// Retract at 0 in the coordinates [δt_v (r); δ_v (stiefel::TangentSize)] per
// free vertex; the retraction; the lift along a certificate's direction with
// step α; and the rounding to rank d.
void LiftedGradientAndHessian(const ChordalProblem& problem,
                              const std::vector<int>& held,
                              const Eigen::MatrixXd& X,
                              Eigen::VectorXd* gradient,
                              Eigen::SparseMatrix<double>* hessian);
Eigen::MatrixXd LiftedRetract(const ChordalProblem& problem,
                              const std::vector<int>& held,
                              const Eigen::MatrixXd& X,
                              const Eigen::VectorXd& step);
Eigen::MatrixXd LiftStack(const Eigen::MatrixXd& X,
                          const Certificate& direction, int dimension,
                          double alpha);
Eigen::MatrixXd RoundStack(const ChordalProblem& problem,
                           const Eigen::MatrixXd& X);
}  // namespace internal

}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_STAIRCASE_H_
