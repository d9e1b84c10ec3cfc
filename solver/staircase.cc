// EscapeByStaircase(): SE-Sync's Riemannian staircase (staircase.h,
// docs/math.md §15).
#include "liegraph/solver/staircase.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "liegraph/manifold/stiefel.h"
#include "liegraph/solver/internal/certificate_matrices.h"
#include "liegraph/solver/internal/damped_newton.h"

namespace liegraph {
namespace {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;
using Sparse = Eigen::SparseMatrix<double>;
using internal::ChordalProblem;

// (m ⊗ I_r) B for m acting on columns of X (k × k) and B with r k rows
// (vec of r × k matrices, column-major): row block a is Σ_b m_ab B_b.
Matrix KroneckerTimes(const Matrix& m, const Matrix& B, int r) {
  Matrix out = Matrix::Zero(B.rows(), B.cols());
  for (int b = 0; b < m.cols(); ++b)
    for (int a = 0; a < m.rows(); ++a)
      if (m(a, b) != 0)
        out.middleRows(a * r, r) += m(a, b) * B.middleRows(b * r, r);
  return out;
}

// The SE-Sync objective on stacks X = [t_1 … t_n | Y_1 … Y_n] of rank r =
// X.rows(), Y_i ∈ St(d, r), as f, ∇ and Hessian of f ∘ Retract in the
// coordinates [δt_v (r); δ_v (stiefel::TangentSize)] of every free vertex.
// Vertex v's columns of X are t_v and Y_v's d columns, in that order; a
// term's are vertex i's then vertex j's, the order of TermMatrix.
class LiftedObjective {
 public:
  LiftedObjective(const ChordalProblem& problem, const std::vector<int>& held)
      : problem_(problem), M_(internal::DataMatrix(problem)) {
    offset_.assign(problem.num_poses, 0);
    for (const int v : held) offset_[v] = -1;
    terms_.reserve(problem.terms.size());
    for (const internal::ChordalTerm& term : problem.terms)
      terms_.push_back(internal::TermMatrix(term, problem.dimension));
  }

  // Numbers the unknowns for rank r and lays out the Hessian's pattern;
  // false if that pattern would pass 2^31 entries.
  bool SetRank(int r) {
    rank_ = r;
    per_vertex_ = r + stiefel::TangentSize(problem_.dimension, r);
    unknowns_ = 0;
    for (int& offset : offset_)
      if (offset >= 0) offset = per_vertex_ * unknowns_++;
    unknowns_ *= per_vertex_;
    return BuildPattern();
  }

  double Objective(const Matrix& X) const {
    return internal::ObjectiveOfStack(problem_, X);
  }

  void Assemble(const Matrix& X, Vector* gradient, Sparse* hessian) const {
    const int n = problem_.num_poses;
    const int d = problem_.dimension;
    const int r = rank_;
    const Matrix XM = X * M_;
    std::vector<Matrix> basis(n);
    for (int v = 0; v < n; ++v)
      if (offset_[v] >= 0) basis[v] = VertexBasis(X, v);
    gradient->setZero(unknowns_);
    *hessian = pattern_;  // zero values, the fixed pattern
    double* values = hessian->valuePtr();
    const int* outer = hessian->outerIndexPtr();
    // Adds `block` (per_vertex² ) at rows of vertex p, columns of vertex q,
    // p being the slot-th of q's neighbours.
    auto add = [&](int q, int slot, const Matrix& block) {
      for (int c = 0; c < per_vertex_; ++c) {
        double* column = values + outer[offset_[q] + c] + slot * per_vertex_;
        for (int a = 0; a < per_vertex_; ++a) column[a] += block(a, c);
      }
    };
    const int skew = per_vertex_ - r;  // the Stiefel coordinates
    for (int v = 0; v < n; ++v) {
      const int k = offset_[v];
      if (k < 0) continue;
      Matrix columns(r, 1 + d);
      columns.col(0) = XM.col(v);
      columns.rightCols(d) = XM.middleCols(n + d * v, d);
      gradient->segment(k, per_vertex_) =
          2 * basis[v].transpose() *
          Eigen::Map<const Vector>(columns.data(), columns.size());
      // The retraction's curvature: −2 tr(ξ_v Λ_v ξ_vᵀ), Λ_v = sym(Y_vᵀ
      // (X M)_v), on the Stiefel coordinates.
      const Matrix G =
          X.middleCols(n + d * v, d).transpose() * XM.middleCols(n + d * v, d);
      const Matrix lambda = 0.5 * (G + G.transpose());
      const auto T = basis[v].bottomRightCorner(r * d, skew);
      Matrix block = Matrix::Zero(per_vertex_, per_vertex_);
      block.bottomRightCorner(skew, skew) =
          -2 * T.transpose() * KroneckerTimes(lambda, T, r);
      add(v, self_slot_[v], block);
    }
    const int columns_per_vertex = 1 + d;
    for (size_t e = 0; e < problem_.terms.size(); ++e) {
      const internal::ChordalTerm& term = problem_.terms[e];
      const int vertex[2] = {term.i, term.j};
      for (int b = 0; b < 2; ++b) {
        if (offset_[vertex[b]] < 0) continue;
        for (int a = 0; a < 2; ++a) {
          if (offset_[vertex[a]] < 0) continue;
          // 2 B_aᵀ (m_ab ⊗ I_r) B_b, m_ab the term's share on vertex a's
          // and vertex b's columns.
          const Matrix m =
              terms_[e].block(a * columns_per_vertex, b * columns_per_vertex,
                              columns_per_vertex, columns_per_vertex);
          add(vertex[b], term_slots_[e][2 * b + a],
              2 * basis[vertex[a]].transpose() *
                  KroneckerTimes(m, basis[vertex[b]], r));
        }
      }
    }
  }

  Matrix Retract(const Matrix& X, const Vector& step) const {
    const int n = problem_.num_poses;
    const int d = problem_.dimension;
    Matrix moved = X;
    for (int v = 0; v < n; ++v) {
      const int k = offset_[v];
      if (k < 0) continue;
      moved.col(v) += step.segment(k, rank_);
      moved.middleCols(n + d * v, d) =
          stiefel::Retract(X.middleCols(n + d * v, d),
                           step.segment(k + rank_, per_vertex_ - rank_));
    }
    return moved;
  }

 private:
  // ∂ vec(vertex v's columns) / ∂ its coordinates: I_r for t_v, the
  // Stiefel tangent basis for Y_v.
  Matrix VertexBasis(const Matrix& X, int v) const {
    const int n = problem_.num_poses;
    const int d = problem_.dimension;
    const int r = rank_;
    Matrix basis = Matrix::Zero(r * (1 + d), per_vertex_);
    basis.topLeftCorner(r, r).setIdentity();
    basis.bottomRightCorner(r * d, per_vertex_ - r) =
        stiefel::TangentBasis(X.middleCols(n + d * v, d));
    return basis;
  }

  // Dense per_vertex² blocks for the free vertices that share a term and
  // for each free vertex itself; vertex q's columns list its neighbours'
  // rows in ascending order (the free vertices' offsets ascend with their
  // indices), so block (p, q) is a run of per_vertex entries in each of q's
  // columns, at p's slot among q's neighbours.
  bool BuildPattern() {
    const int n = problem_.num_poses;
    std::vector<std::vector<int>> neighbours(n);
    for (int v = 0; v < n; ++v)
      if (offset_[v] >= 0) neighbours[v].push_back(v);
    for (const internal::ChordalTerm& term : problem_.terms)
      if (offset_[term.i] >= 0 && offset_[term.j] >= 0) {
        neighbours[term.i].push_back(term.j);
        neighbours[term.j].push_back(term.i);
      }
    size_t nonzeros = 0;
    for (std::vector<int>& list : neighbours) {
      std::sort(list.begin(), list.end());
      list.erase(std::unique(list.begin(), list.end()), list.end());
      nonzeros += list.size() * per_vertex_ * per_vertex_;
    }
    auto slot = [&neighbours](int p, int q) {
      const std::vector<int>& list = neighbours[q];
      return static_cast<int>(std::lower_bound(list.begin(), list.end(), p) -
                              list.begin());
    };
    if (nonzeros > static_cast<size_t>(std::numeric_limits<int>::max()))
      return false;  // beyond the sparse matrix's int indices
    pattern_.resize(unknowns_, unknowns_);
    pattern_.resizeNonZeros(static_cast<Eigen::Index>(nonzeros));
    int* outer = pattern_.outerIndexPtr();
    int* inner = pattern_.innerIndexPtr();
    int next = 0;
    for (int q = 0; q < n; ++q) {
      if (offset_[q] < 0) continue;
      for (int c = 0; c < per_vertex_; ++c) {
        outer[offset_[q] + c] = next;
        for (const int p : neighbours[q])
          for (int a = 0; a < per_vertex_; ++a) inner[next++] = offset_[p] + a;
      }
    }
    outer[unknowns_] = next;
    std::fill(pattern_.valuePtr(), pattern_.valuePtr() + next, 0.0);
    self_slot_.assign(n, 0);
    for (int v = 0; v < n; ++v)
      if (offset_[v] >= 0) self_slot_[v] = slot(v, v);
    term_slots_.assign(problem_.terms.size(), {0, 0, 0, 0});
    for (size_t e = 0; e < problem_.terms.size(); ++e) {
      const internal::ChordalTerm& term = problem_.terms[e];
      if (offset_[term.i] < 0 || offset_[term.j] < 0) {
        // Only the free vertex's own block: its self slot.
        const int v = offset_[term.i] >= 0 ? term.i : term.j;
        term_slots_[e] = {self_slot_[v], self_slot_[v], self_slot_[v],
                          self_slot_[v]};
        continue;
      }
      // [2 b + a]: vertex a's slot among vertex b's neighbours.
      term_slots_[e] = {slot(term.i, term.i), slot(term.j, term.i),
                        slot(term.i, term.j), slot(term.j, term.j)};
    }
    return true;
  }

  const ChordalProblem& problem_;
  internal::CertificateMatrix M_;
  std::vector<Matrix> terms_;
  std::vector<int> offset_;  // -1 for held vertices
  int rank_ = 0;
  int per_vertex_ = 0;
  int unknowns_ = 0;
  Sparse pattern_;
  std::vector<int> self_slot_;
  std::vector<std::array<int, 4>> term_slots_;
};

// [X; 0] + α e_{r+1} wᵀ, w = [translations, rotations] of the certificate's
// direction, each rotation block then projected back onto St(d, r + 1)
// (the polar retraction of that tangent step: w's rows are orthogonal to
// [Y_i; 0]).
Matrix Lift(const Matrix& X, const Certificate& direction, int d,
            double alpha) {
  const int r = static_cast<int>(X.rows());
  const int n =
      static_cast<int>(direction.negative_curvature_translations.size());
  Matrix lifted = Matrix::Zero(r + 1, X.cols());
  lifted.topRows(r) = X;
  for (int v = 0; v < n; ++v)
    lifted(r, v) = alpha * direction.negative_curvature_translations[v];
  for (int k = 0; k < d * n; ++k)
    lifted(r, n + k) = alpha * direction.negative_curvature_direction[k];
  for (int v = 0; v < n; ++v)
    lifted.middleCols(n + d * v, d) =
        stiefel::Project(lifted.middleCols(n + d * v, d));
  return lifted;
}

// The nearest rotation to A (d × d): U diag(1, …, det(U Vᵀ)) Vᵀ.
Matrix NearestRotation(const Matrix& A) {
  const Eigen::JacobiSVD<Matrix> svd(A,
                                     Eigen::ComputeFullU | Eigen::ComputeFullV);
  Matrix U = svd.matrixU();
  if ((U * svd.matrixV().transpose()).determinant() < 0)
    U.col(A.cols() - 1) *= -1;
  return U * svd.matrixV().transpose();
}

// A rank-r stack to rank d, per connected component (each has its own
// O(r) gauge): the d leading left singular directions of the component's
// rotation columns, reflected if most of its blocks would otherwise have
// det < 0, and each block to its nearest rotation (SE-Sync's rounding).
Matrix Round(const ChordalProblem& problem, const Matrix& X) {
  const int n = problem.num_poses;
  const int d = problem.dimension;
  const std::vector<int> root =
      internal::ComponentRoots(problem, /*translations_only=*/false);
  std::vector<std::vector<int>> members(n);
  for (int v = 0; v < n; ++v) members[root[v]].push_back(v);
  Matrix rounded(d, X.cols());
  for (const std::vector<int>& component : members) {
    if (component.empty()) continue;
    Matrix gram = Matrix::Zero(X.rows(), X.rows());
    for (const int v : component) {
      const auto Y = X.middleCols(n + d * v, d);
      gram += Y * Y.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Matrix> eig(gram);
    // Ascending eigenvalues: the leading d directions are the last columns.
    Matrix leading =
        eig.eigenvectors().rightCols(d).rowwise().reverse().transpose();
    int positive = 0;
    for (const int v : component)
      positive += (leading * X.middleCols(n + d * v, d)).determinant() > 0;
    if (2 * positive < static_cast<int>(component.size()))
      leading.row(d - 1) *= -1;
    for (const int v : component) {
      rounded.col(v) = leading * X.col(v);
      rounded.middleCols(n + d * v, d) =
          NearestRotation(leading * X.middleCols(n + d * v, d));
    }
  }
  return rounded;
}

// Newton on the lifted objective at X's rank; how it ended.
ChordalNewtonSummary Minimise(LiftedObjective* objective,
                              const ChordalNewtonOptions& options, Matrix* X) {
  ChordalNewtonSummary summary;
  if (!objective->SetRank(static_cast<int>(X->rows()))) {
    summary.termination = "FAILURE";
    summary.message = "the Hessian at rank " + std::to_string(X->rows()) +
                      " would have more than 2^31 entries";
    return summary;
  }
  internal::RunDampedNewton(
      options, [&](const Matrix& at) { return objective->Objective(at); },
      [&](const Matrix& at, Vector* g, Sparse* H) {
        objective->Assemble(at, g, H);
      },
      [&](const Matrix& at, const Vector& step) {
        return objective->Retract(at, step);
      },
      std::chrono::steady_clock::now(), X, &summary);
  return summary;
}

int IterationsOf(const ChordalNewtonSummary& summary) {
  return static_cast<int>(summary.iterations.size()) - 1;
}

// The climb from X (rank d, refused by `refused`) up to the certified
// rank, then the rounding and its refinement; *X is the refined rank-d
// stack, or unchanged if that is not lower than where it started.
Status Climb(const ChordalProblem& problem, const std::vector<int>& held,
             const Certificate& refused, const StaircaseOptions& options,
             Matrix* X, StaircaseSummary* summary) {
  const int n = problem.num_poses;
  const int d = problem.dimension;
  const auto start = std::chrono::steady_clock::now();
  LiftedObjective objective(problem, held);
  ChordalNewtonOptions newton = options.newton;
  newton.cancel = options.certify.cancel;
  const double start_objective = objective.Objective(*X);
  summary->start_objective = start_objective;
  summary->start_min_eigenvalue = refused.min_eigenvalue;
  Certificate certificate = refused;
  Matrix lifted = *X;
  ChordalNewtonOptions lifted_newton = newton;
  lifted_newton.max_iterations =
      std::min(newton.max_iterations, options.max_lifted_iterations);
  bool unconverged = false;
  for (int r = d + 1; r <= options.max_rank; ++r) {
    const auto rank_start = std::chrono::steady_clock::now();
    // Along the new row f falls as α² λ_min: the largest α of a halving
    // sequence from √n (rotation entries of order one) that lowers it.
    const double f = objective.Objective(lifted);
    double alpha = std::sqrt(static_cast<double>(n));
    Matrix trial;
    bool descended = false;
    for (int k = 0; k < 60 && !descended; ++k, alpha /= 2) {
      trial = Lift(lifted, certificate, d, alpha);
      descended = objective.Objective(trial) < f;
    }
    if (!descended) {
      summary->message =
          "no descent along the direction of negative "
          "curvature at rank " +
          std::to_string(r - 1);
      break;
    }
    StaircaseStep step;
    step.rank = r;
    step.line_search_step = 2 * alpha;  // the loop halved it once more
    lifted = std::move(trial);
    const ChordalNewtonSummary solve =
        Minimise(&objective, lifted_newton, &lifted);
    step.newton_iterations = IterationsOf(solve);
    step.newton_termination = solve.termination;
    if (IsCancelled(options.certify.cancel))
      return CancelledError("interrupted during the staircase");
    certificate = Certificate();
    const Status status =
        internal::CertifyStack(problem, lifted, options.certify, &certificate);
    if (!status.ok()) return status;
    step.objective = certificate.objective;
    step.min_eigenvalue = certificate.min_eigenvalue;
    step.certified = certificate.certified;
    step.seconds = internal::SecondsSince(rank_start);
    summary->newton_iterations += step.newton_iterations;
    summary->steps.push_back(step);
    if (certificate.certified) {
      summary->certified_rank = r;
      summary->relaxation_objective = certificate.objective;
      summary->relaxation_lower_bound = certificate.lower_bound;
      break;
    }
    // A lifted solve that runs out of iterations is what a relaxation that
    // is not exact looks like (StaircaseOptions::max_lifted_iterations):
    // climbing on from a point that is not critical would repeat it at every
    // rank, and rounding it gives no certified poses.
    if (solve.termination == "NO_CONVERGENCE") {
      summary->message = "Newton did not converge at rank " +
                         std::to_string(r) + " in " +
                         std::to_string(step.newton_iterations) +
                         " iterations (the relaxation is likely not exact "
                         "here): kept the start";
      unconverged = true;
      break;
    }
    if (solve.termination == "FAILURE") {
      summary->message =
          "Newton failed at rank " + std::to_string(r) + ": " + solve.message;
      break;
    }
    if (certificate.negative_curvature_direction.empty()) {
      summary->message = "the certificate at rank " + std::to_string(r) +
                         " found no direction of negative curvature";
      break;
    }
  }
  if (summary->certified_rank == 0 && summary->message.empty())
    summary->message =
        "not certified up to rank " + std::to_string(options.max_rank);
  if (summary->steps.empty() || unconverged) {
    summary->final_objective = start_objective;
    summary->seconds = internal::SecondsSince(start);
    return Status::Ok();
  }
  summary->rounded = true;
  Matrix rounded = Round(problem, lifted);
  summary->rounded_objective = objective.Objective(rounded);
  summary->refinement_iterations =
      IterationsOf(Minimise(&objective, newton, &rounded));
  if (IsCancelled(options.certify.cancel))
    return CancelledError("interrupted during the staircase");
  const double refined = objective.Objective(rounded);
  if (refined < start_objective) {
    *X = std::move(rounded);
    summary->moved = true;
    summary->final_objective = refined;
  } else {
    summary->final_objective = start_objective;
    summary->message += summary->message.empty() ? "" : "; ";
    summary->message += "the rounded poses were not lower: kept the start";
  }
  if (summary->certified_rank > 0 && summary->message.empty())
    summary->message =
        "certified at rank " + std::to_string(summary->certified_rank);
  summary->seconds = internal::SecondsSince(start);
  return Status::Ok();
}

// The rigid motion per connected component that brings its first held
// vertex back to where it started: the objective does not see it, the
// user's gauge (the fixed vertex) does.
template <typename Group>
void RestoreGauge(const ChordalProblem& problem, const std::vector<int>& held,
                  const std::vector<Group>& before, std::vector<Group>* after) {
  const std::vector<int> root =
      internal::ComponentRoots(problem, /*translations_only=*/false);
  std::vector<int> anchor(problem.num_poses, -1);
  for (const int v : held)
    if (anchor[root[v]] < 0) anchor[root[v]] = v;
  std::vector<Group> motion(problem.num_poses);
  for (int v = 0; v < problem.num_poses; ++v)
    if (anchor[v] >= 0)
      motion[v] = before[anchor[v]] * (*after)[anchor[v]].Inverse();
  for (int v = 0; v < problem.num_poses; ++v) {
    if (anchor[root[v]] >= 0) (*after)[v] = motion[root[v]] * (*after)[v];
  }
}

SE3d PoseOf(const Matrix& X, int n, int v, const SE3d&) {
  return SE3d(Eigen::Matrix3d(X.middleCols<3>(n + 3 * v)),
              Eigen::Vector3d(X.col(v)));
}
SE2d PoseOf(const Matrix& X, int n, int v, const SE2d&) {
  return SE2d(Eigen::Matrix2d(X.middleCols<2>(n + 2 * v)),
              Eigen::Vector2d(X.col(v)));
}

template <typename Graph, typename Group>
Status EscapeGraph(const Graph& graph, const std::vector<int>& held,
                   const Certificate& refused, const StaircaseOptions& options,
                   std::vector<Group>* poses, StaircaseSummary* summary) {
  if (poses == nullptr || summary == nullptr)
    return InvalidArgumentError("poses and summary must not be null");
  const int n = graph.num_vertices();
  const ChordalProblem problem = internal::ChordalProblemOf(graph);
  const int d = problem.dimension;
  if (static_cast<int>(poses->size()) != n)
    return InvalidArgumentError("staircase: a pose per vertex is needed");
  if (!(options.certify.relative_tolerance > 0 &&
        options.certify.relative_tolerance < 1) ||
      options.certify.max_lanczos_iterations < 1)
    return InvalidArgumentError(
        "staircase: certify options out of range (relative_tolerance in "
        "(0, 1), max_lanczos_iterations >= 1)");
  if (options.max_lifted_iterations < 1)
    return InvalidArgumentError(
        "staircase: max_lifted_iterations must be >= 1");
  if (options.max_rank <= d)
    return InvalidArgumentError("staircase: max_rank must exceed " +
                                std::to_string(d));
  if (static_cast<int>(refused.negative_curvature_direction.size()) != d * n ||
      static_cast<int>(refused.negative_curvature_translations.size()) != n)
    return InvalidArgumentError(
        "staircase: the certificate carries no direction of negative "
        "curvature for this graph");
  for (const int v : held)
    if (v < 0 || v >= n)
      return InvalidArgumentError("staircase: held vertex out of range");
  *summary = StaircaseSummary();
  const std::vector<int> root =
      internal::ComponentRoots(problem, /*translations_only=*/false);
  std::vector<char> holds(n, 0);
  for (const int v : held) {
    if (holds[root[v]]) {
      summary->message =
          "not climbed: a connected component holds more than one vertex";
      summary->start_objective = refused.objective;
      summary->final_objective = refused.objective;
      summary->start_min_eigenvalue = refused.min_eigenvalue;
      return Status::Ok();
    }
    holds[root[v]] = 1;
  }
  Matrix X = internal::StackPoses(*poses);
  const Status status = Climb(problem, held, refused, options, &X, summary);
  if (!status.ok()) return status;
  const std::vector<Group> before = *poses;
  for (int v = 0; v < n; ++v) (*poses)[v] = PoseOf(X, n, v, before[v]);
  RestoreGauge(problem, held, before, poses);
  return Status::Ok();
}

}  // namespace

namespace internal {
void LiftedGradientAndHessian(const ChordalProblem& problem,
                              const std::vector<int>& held, const Matrix& X,
                              Vector* gradient, Sparse* hessian) {
  LiftedObjective objective(problem, held);
  objective.SetRank(static_cast<int>(X.rows()));
  objective.Assemble(X, gradient, hessian);
}
Matrix LiftedRetract(const ChordalProblem& problem,
                     const std::vector<int>& held, const Matrix& X,
                     const Vector& step) {
  LiftedObjective objective(problem, held);
  objective.SetRank(static_cast<int>(X.rows()));
  return objective.Retract(X, step);
}
Matrix LiftStack(const Matrix& X, const Certificate& direction, int dimension,
                 double alpha) {
  return Lift(X, direction, dimension, alpha);
}
Matrix RoundStack(const ChordalProblem& problem, const Matrix& X) {
  return Round(problem, X);
}
}  // namespace internal

Status EscapeByStaircase(const PoseGraph& graph, const std::vector<int>& held,
                         const Certificate& refused,
                         const StaircaseOptions& options,
                         std::vector<SE3d>* poses, StaircaseSummary* summary) {
  return EscapeGraph(graph, held, refused, options, poses, summary);
}

Status EscapeByStaircase(const PoseGraph2D& graph, const std::vector<int>& held,
                         const Certificate& refused,
                         const StaircaseOptions& options,
                         std::vector<SE2d>* poses, StaircaseSummary* summary) {
  return EscapeGraph(graph, held, refused, options, poses, summary);
}

}  // namespace liegraph
