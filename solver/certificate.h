// Certified global optimality for the SE-Sync objective
// Σ κ‖R_j − R_i R̃_ij‖²_F + τ‖t_j − t_i − R_i t̃_ij‖² (ChordalObjective):
// SE-Sync's verification (Rosen, Carlone, Bandeira, Leonard, IJRR 2019) on
// the translation-explicit certificate matrix S = M − Λ. If S (one
// translation per component held, so that its translation block is
// definite) plus η on its rotation diagonal has a Cholesky factor, then
// λ_min(Q − Λ) ≥ −η for the translation-reduced Q, and weak duality gives
// f* ≥ tr(Λ) − η n d: the poses are within objective − that of the global
// optimum. The derivation is in docs/math.md §13.
#ifndef LIEGRAPH_SOLVER_CERTIFICATE_H_
#define LIEGRAPH_SOLVER_CERTIFICATE_H_

#include <Eigen/Core>
#include <array>
#include <vector>

#include "liegraph/core/enum_names.h"
#include "liegraph/core/pose_graph.h"
#include "liegraph/core/status.h"

namespace liegraph {

struct CertifyOptions {
  // The suboptimality to prove, relative to the objective, in (0, 1); where
  // the objective's resolution (Certificate::objective_resolution) is larger
  // than this times f, the resolution is the bound asked. Half of it is
  // spent on η = max(relative_tolerance · f, resolution) / (2 n d), the rest
  // is left for the poses being not exactly critical (f − tr Λ).
  double relative_tolerance = 1e-6;
  // When the Cholesky factorisation fails: the shift-and-invert Lanczos
  // iterations (Spectra) that find λ_min(Q − Λ) and its eigenvector.
  int max_lanczos_iterations = 300;
  // Checked between factorisations and Lanczos solves: once it reads true,
  // CertifyChordal returns a cancelled error.
  const CancelFlag* cancel = nullptr;
};

// Why a certificate is what it is.
enum class CertificateVerdict {
  kCertified,  // the proved bound is within the tolerance
  // S + η D did not factor and λ_min(Q − Λ) is negative beyond the rounding
  // of the matrices: a local minimum or a saddle (the staircase's case).
  kNegativeCurvature,
  // S + η D factored (λ_min ≥ −η) but f − tr Λ is too large for the bound:
  // the poses are not critical enough (a solve that stopped short).
  kNotCritical,
  // S + η D did not factor, but λ_min(Q − Λ) is within the rounding of the
  // certificate matrix (eigenvalue_resolution): the tolerance asks for a
  // bound finer than the matrices of this graph resolve.
  kBelowResolution,
  kNotFinite,  // the objective or the poses are not finite
};

template <>
struct EnumNames<CertificateVerdict> {
  static constexpr std::array<EnumName<CertificateVerdict>, 5> kTable{{
      {CertificateVerdict::kCertified, "certified"},
      {CertificateVerdict::kNegativeCurvature, "negative_curvature"},
      {CertificateVerdict::kNotCritical, "not_critical"},
      {CertificateVerdict::kBelowResolution, "below_resolution"},
      {CertificateVerdict::kNotFinite, "not_finite"},
  }};
};

struct Certificate {
  // The proved suboptimality bound is at most relative_tolerance ·
  // objective, or at most objective_resolution: nothing else certifies.
  bool certified = false;
  CertificateVerdict verdict = CertificateVerdict::kNotFinite;
  double objective = 0;   // f at the poses, the SE-Sync objective (no ½)
  double dual_value = 0;  // tr(Λ)
  // f* ≥ lower_bound = tr(Λ) − μ n d, μ the smallest shift S + μ D was
  // factored at (η when it factored at once, 4ᵏ η otherwise); within [0,
  // objective]; 0 when no shift could be factored. Not certified, it is a
  // proved bound no lower than the one the Lanczos λ_min suggests by more
  // than the bracket (−μ, −μ/4].
  double lower_bound = 0;
  double suboptimality_bound = 0;  // objective − lower_bound
  // suboptimality_bound / max(objective, objective_resolution /
  // relative_tolerance): at most relative_tolerance exactly when certified.
  double relative_suboptimality_bound = 0;
  // What rounding alone leaves of f at exact poses, from each term's own
  // scale (internal::ObjectiveResolution): objectives below it are 0 up to
  // rounding (noise-free graphs), and so are bounds below it.
  double objective_resolution = 0;
  // The rounding of Q − Λ's eigenvalues: kEigenvalueRoundingUnits · ε ·
  // M's largest diagonal entry.
  double eigenvalue_resolution = 0;
  // The shift the factorisation was tried with: max(relative_tolerance · f,
  // objective_resolution) / (2 n d).
  double eta = 0;
  // λ_min(Q − Λ): certified, −eta, a lower bound of it
  // (min_eigenvalue_exact false); not certified, the Lanczos estimate
  // (exact true), or −μ of the bracket when Lanczos did not converge.
  double min_eigenvalue = 0;
  bool min_eigenvalue_exact = false;
  // With verdict kNegativeCurvature: the unit eigenvector of λ_min over the
  // d n rotation unknowns (R_1's d columns first), a direction of negative
  // curvature.
  std::vector<double> negative_curvature_direction;
  // With it, the translation entries (one per vertex; 0 at the component
  // anchors) that complete it into a row w = [translations, rotations] of
  // X's shape with wᵀ S w = λ_min: −S_tt⁻¹ S_tR v. The staircase lifts
  // along that row.
  std::vector<double> negative_curvature_translations;
  int factorizations = 0;  // Cholesky factorisations tried
  int lanczos_iterations = 0;
  double seconds = 0;
};

// The eigenvalue resolution's factor on ε (see Certificate).
inline constexpr double kEigenvalueRoundingUnits = 100;

// Certifies `poses` (indexed like graph.vertices()) for the SE-Sync objective
// of `graph`. The bound is for the objective with the poses free (the gauge
// aside): fixed vertices beyond one per component are not constraints it
// knows. Poses whose objective is not finite are not certified. Invalid
// argument for options out of range or a pose count other than the
// graph's; cancelled when options.cancel is set during it.
Status CertifyChordal(const PoseGraph& graph, const std::vector<SE3d>& poses,
                      const CertifyOptions& options, Certificate* certificate);
Status CertifyChordal(const PoseGraph2D& graph, const std::vector<SE2d>& poses,
                      const CertifyOptions& options, Certificate* certificate);

namespace internal {
struct ChordalProblem;
// The same for a stack X = [t_1 … t_n | Y_1 … Y_n] of any rank r ≥ d (r
// rows; Y_i r × d with orthonormal columns): the staircase's lifted points.
// Certified there, f(X) bounds the optimum from below (the SDP's value).
Status CertifyStack(const ChordalProblem& problem, const Eigen::MatrixXd& X,
                    const CertifyOptions& options, Certificate* certificate);
}  // namespace internal

}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_CERTIFICATE_H_
