// CertifyChordal(): SE-Sync's verification on the translation-explicit
// certificate matrix (certificate.h, docs/math.md §13).
#include "liegraph/solver/certificate.h"

#include <Spectra/SymEigsShiftSolver.h>

#include <Eigen/CholmodSupport>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "liegraph/solver/internal/certificate_matrices.h"

namespace liegraph {
namespace {

using internal::CertificateMatrix;
using internal::ChordalProblem;
using Factor = Eigen::CholmodSupernodalLLT<CertificateMatrix, Eigen::Lower>;

// The first vertex of every connected component of the terms with τ > 0:
// their translations are held, which makes the translation block of S
// definite without changing Q − Λ (S's form does not change when a
// component's translations move together).
std::vector<char> TranslationAnchors(const ChordalProblem& problem) {
  const std::vector<int> root =
      internal::ComponentRoots(problem, /*translations_only=*/true);
  std::vector<char> anchor(problem.num_poses, 0);
  std::vector<char> seen(problem.num_poses, 0);
  for (int v = 0; v < problem.num_poses; ++v) {
    if (!seen[root[v]]) anchor[v] = 1;
    seen[root[v]] = 1;
  }
  return anchor;
}

// S without the anchored translations' rows and columns: the free
// translations first, then the d n rotation unknowns. `rotation_diagonal`
// is the identity on the rotation unknowns (so that S + μ D keeps one
// pattern for every shift μ).
struct ReducedCertificate {
  CertificateMatrix S;
  CertificateMatrix rotation_diagonal;
  int translations = 0;                   // free translation unknowns
  std::vector<int> translation_vertices;  // the vertex of each, in order
  int num_poses = 0;
  int rotations = 0;  // d n
};

ReducedCertificate Reduce(const CertificateMatrix& S,
                          const std::vector<char>& anchor, int dimension) {
  const int n = static_cast<int>(anchor.size());
  ReducedCertificate reduced;
  std::vector<int> index(S.rows(), -1);
  int next = 0;
  for (int v = 0; v < n; ++v)
    if (!anchor[v]) {
      index[v] = next++;
      reduced.translation_vertices.push_back(v);
    }
  reduced.translations = next;
  reduced.num_poses = n;
  for (int k = n; k < S.rows(); ++k) index[k] = next++;
  reduced.rotations = dimension * n;
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(S.nonZeros());
  for (int col = 0; col < S.outerSize(); ++col)
    for (CertificateMatrix::InnerIterator it(S, col); it; ++it)
      if (index[it.row()] >= 0 && index[col] >= 0)
        triplets.emplace_back(index[it.row()], index[col], it.value());
  reduced.S.resize(next, next);
  reduced.S.setFromTriplets(triplets.begin(), triplets.end());
  triplets.clear();
  for (int k = reduced.translations; k < next; ++k)
    triplets.emplace_back(k, k, 1.0);
  reduced.rotation_diagonal.resize(next, next);
  reduced.rotation_diagonal.setFromTriplets(triplets.begin(), triplets.end());
  return reduced;
}

// (Q − Λ + μ I)⁻¹ on the rotation unknowns, through the factor of
// K = S + μ D: the bottom-right block of K⁻¹ is the inverse of K's Schur
// complement, Q − Λ + μ I. Spectra's shift-and-invert operator for the
// shift σ = −μ the factor was made with.
class ShiftedSchurInverse {
 public:
  using Scalar = double;
  ShiftedSchurInverse(const Factor& factor, const ReducedCertificate& reduced)
      : factor_(factor), reduced_(reduced) {}
  Eigen::Index rows() const { return reduced_.rotations; }
  Eigen::Index cols() const { return reduced_.rotations; }
  void set_shift(double) {}  // fixed by the factor
  void perform_op(const double* x, double* y) const {
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(reduced_.S.rows());
    rhs.tail(reduced_.rotations) =
        Eigen::Map<const Eigen::VectorXd>(x, reduced_.rotations);
    const Eigen::VectorXd z = factor_.solve(rhs);
    Eigen::Map<Eigen::VectorXd>{y, reduced_.rotations} =
        z.tail(reduced_.rotations);
  }

 private:
  const Factor& factor_;
  const ReducedCertificate& reduced_;
};

// Whether S + μ D has a Cholesky factor (CHOLMOD stops at the first
// non-positive pivot).
bool Factorize(const ReducedCertificate& reduced, double mu, Factor* factor) {
  const CertificateMatrix K = reduced.S + mu * reduced.rotation_diagonal;
  factor->factorize(K);
  return factor->info() == Eigen::Success;
}

// Without a factor at η: the shift μ = 4ᵏ η that first gives one brackets
// λ_min(Q − Λ) in (−μ, −μ/4]; shift-and-invert Lanczos at σ = −μ then
// converges to it (the eigenvalue nearest σ) and its eigenvector. *bracket
// is that μ, or +∞ if no shift up to 4⁶⁰ η could be factored (S + μ D is
// definite once μ > −λ_min(Q − Λ), which is finite: only non-finite data
// gets there).
Status FindNegativeCurvature(const ReducedCertificate& reduced, double eta,
                             const CertifyOptions& options, Factor* factor,
                             Certificate* out, double* bracket) {
  double mu = eta;
  bool factored = false;
  for (int k = 0; k < 60 && !factored; ++k) {
    if (IsCancelled(options.cancel))
      return CancelledError("interrupted during the certificate");
    mu *= 4;
    ++out->factorizations;
    factored = Factorize(reduced, mu, factor);
  }
  *bracket = factored ? mu : std::numeric_limits<double>::infinity();
  out->min_eigenvalue = -mu;  // until Lanczos improves it
  out->min_eigenvalue_exact = false;
  if (!factored || reduced.rotations < 3) return Status::Ok();
  ShiftedSchurInverse op(*factor, reduced);
  const Eigen::Index ncv = std::min<Eigen::Index>(reduced.rotations, 20);
  Spectra::SymEigsShiftSolver<ShiftedSchurInverse> eigs(op, 1, ncv, -mu);
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestMagn, options.max_lanczos_iterations,
               1e-10);
  out->lanczos_iterations = static_cast<int>(eigs.num_iterations());
  if (eigs.info() != Spectra::CompInfo::Successful) return Status::Ok();
  out->min_eigenvalue = eigs.eigenvalues()(0);
  out->min_eigenvalue_exact = true;
  const Eigen::VectorXd v = eigs.eigenvectors().col(0);
  out->negative_curvature_direction.assign(v.data(), v.data() + v.size());
  // K⁻¹ [0; v] = [−S_tt⁻¹ S_tR v; v] / (λ_min + μ): v is an eigenvector of
  // K's Schur complement Q − Λ + μ I.
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(reduced.S.rows());
  rhs.tail(reduced.rotations) = v;
  const Eigen::VectorXd z = factor->solve(rhs);
  const double scale = out->min_eigenvalue + mu;
  out->negative_curvature_translations.assign(reduced.num_poses, 0.0);
  for (size_t k = 0; k < reduced.translation_vertices.size(); ++k)
    out->negative_curvature_translations[reduced.translation_vertices[k]] =
        scale * z(static_cast<Eigen::Index>(k));
  return Status::Ok();
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace

namespace internal {

Status CertifyStack(const ChordalProblem& problem, const Eigen::MatrixXd& X,
                    const CertifyOptions& options, Certificate* out) {
  const auto start = std::chrono::steady_clock::now();
  const int n = problem.num_poses;
  const int d = problem.dimension;
  // Summed over the residuals, not as tr(X M Xᵀ), whose rounding is of the
  // size of the terms it cancels.
  out->objective = internal::ObjectiveOfStack(problem, X);
  const double f = out->objective;
  if (!std::isfinite(f) || !X.allFinite()) {
    out->verdict = CertificateVerdict::kNotFinite;
    out->seconds = SecondsSince(start);
    return Status::Ok();  // not certified: nothing to bound
  }
  const CertificateMatrix M = internal::DataMatrix(problem);
  const Eigen::MatrixXd lambda = internal::LagrangeMultipliers(M, X, d);
  out->dual_value = 0;
  for (int i = 0; i < n; ++i)
    out->dual_value += lambda.middleCols(d * i, d).trace();
  // The bound asked is tol · f, or the objective's resolution where that is
  // larger (a noise-free graph, whose f is rounding): the bound is measured
  // against max(f, resolution / tol). The resolution is each term's own
  // scale, so that κ ≪ τ keeps the resolution of the κ terms.
  out->objective_resolution = internal::ObjectiveResolution(problem, X);
  const double scale =
      std::max(f, out->objective_resolution / options.relative_tolerance);
  double largest_diagonal = 0;
  for (int k = 0; k < M.outerSize(); ++k)
    largest_diagonal = std::max(largest_diagonal, M.coeff(k, k));
  out->eigenvalue_resolution = kEigenvalueRoundingUnits *
                               std::numeric_limits<double>::epsilon() *
                               largest_diagonal;
  out->eta = options.relative_tolerance * scale / (2.0 * n * d);
  out->min_eigenvalue = -out->eta;
  bool factored = true;
  double bracket = out->eta;  // S + bracket·D has a factor
  if (f > 0) {
    const ReducedCertificate reduced =
        Reduce(internal::CertificateMatrixOf(M, lambda, n, d),
               TranslationAnchors(problem), d);
    Factor factor;
    // A failed factorisation is an answer here, not a warning to print.
    factor.cholmod().print = 0;
    factor.analyzePattern(reduced.S + reduced.rotation_diagonal);
    out->factorizations = 1;
    factored = Factorize(reduced, out->eta, &factor);
    if (!factored) {
      const Status status = FindNegativeCurvature(reduced, out->eta, options,
                                                  &factor, out, &bracket);
      if (!status.ok()) return status;
    }
  }
  // Weak duality with the smallest shift proved: f* ≥ tr(Λ) − bracket·n d;
  // and f* ≥ 0 (a sum of squares), f* ≤ f (the poses are feasible).
  out->lower_bound = std::isfinite(bracket)
                         ? std::clamp(out->dual_value - n * d * bracket, 0.0, f)
                         : 0.0;
  out->suboptimality_bound = f - out->lower_bound;
  out->relative_suboptimality_bound =
      scale > 0 ? out->suboptimality_bound / scale : 0;
  // Certified means the proved bound meets the tolerance, and nothing else.
  out->certified =
      out->relative_suboptimality_bound <= options.relative_tolerance;
  if (out->certified) {
    out->verdict = CertificateVerdict::kCertified;
  } else if (factored) {
    out->verdict = CertificateVerdict::kNotCritical;
  } else if (out->min_eigenvalue >= -out->eigenvalue_resolution) {
    // Curvature at the rounding of the matrices is no direction to leave
    // by: the staircase would climb on noise.
    out->verdict = CertificateVerdict::kBelowResolution;
    out->negative_curvature_direction.clear();
    out->negative_curvature_translations.clear();
  } else {
    out->verdict = CertificateVerdict::kNegativeCurvature;
  }
  out->seconds = SecondsSince(start);
  return Status::Ok();
}

}  // namespace internal

namespace {

template <typename Graph, typename Group>
Status CertifyGraph(const Graph& graph, const std::vector<Group>& poses,
                    const CertifyOptions& options, Certificate* certificate) {
  if (certificate == nullptr)
    return InvalidArgumentError("certificate must not be null");
  if (!(options.relative_tolerance > 0 && options.relative_tolerance < 1))
    return InvalidArgumentError("relative_tolerance must be in (0, 1) (got " +
                                std::to_string(options.relative_tolerance) +
                                ")");
  if (options.max_lanczos_iterations < 1)
    return InvalidArgumentError("max_lanczos_iterations must be >= 1");
  if (static_cast<int>(poses.size()) != graph.num_vertices())
    return InvalidArgumentError(
        "certify: " + std::to_string(poses.size()) + " poses for a graph of " +
        std::to_string(graph.num_vertices()) + " vertices");
  *certificate = Certificate();
  return internal::CertifyStack(internal::ChordalProblemOf(graph),
                                internal::StackPoses(poses), options,
                                certificate);
}

}  // namespace

Status CertifyChordal(const PoseGraph& graph, const std::vector<SE3d>& poses,
                      const CertifyOptions& options, Certificate* certificate) {
  return CertifyGraph(graph, poses, options, certificate);
}

Status CertifyChordal(const PoseGraph2D& graph, const std::vector<SE2d>& poses,
                      const CertifyOptions& options, Certificate* certificate) {
  return CertifyGraph(graph, poses, options, certificate);
}

}  // namespace liegraph
