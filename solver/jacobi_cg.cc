#include "liegraph/solver/internal/jacobi_cg.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <thread>
#include <vector>

namespace liegraph {
namespace internal {
namespace {

// Rows are contiguous: one row of all three columns per unknown.
using Columns = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using RowMajorSparse = Eigen::SparseMatrix<double, Eigen::RowMajor>;

// Row k of A P added to `out` (three columns). A's outer index runs over
// the rows of the product: a row-major matrix, or a symmetric column-major
// one (whose column k is its row k).
template <typename Sparse>
void AddRowProduct(const Sparse& A, const Columns& P, Eigen::Index k,
                   double* out) {
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const double* value = A.valuePtr();
  double q0 = 0, q1 = 0, q2 = 0;
  for (int p = outer[k]; p < outer[k + 1]; ++p) {
    const double* row = P.data() + 3 * static_cast<Eigen::Index>(inner[p]);
    q0 += value[p] * row[0];
    q1 += value[p] * row[1];
    q2 += value[p] * row[2];
  }
  out[0] += q0;
  out[1] += q1;
  out[2] += q2;
}

// Rows [begin, end) of Q = A P (+ C T when C is given): a gather, row k of
// Q reads only row k of A and of C.
template <typename Sparse>
void MultiplyRows(const Sparse& A, const Columns& P, const RowMajorSparse* C,
                  const Columns* T, Eigen::Index begin, Eigen::Index end,
                  Columns* Q) {
  for (Eigen::Index k = begin; k < end; ++k) {
    double* out = Q->data() + 3 * k;
    out[0] = out[1] = out[2] = 0;
    AddRowProduct(A, P, k, out);
    if (C != nullptr) AddRowProduct(*C, *T, k, out);
  }
}

// Q = A P (+ C T) on `bounds.size() − 1` threads, rows split at `bounds`.
template <typename Sparse>
void Multiply(const Sparse& A, const Columns& P,
              const std::vector<Eigen::Index>& bounds, Columns* Q,
              const RowMajorSparse* C = nullptr, const Columns* T = nullptr) {
  std::vector<std::thread> helpers;
  for (size_t t = 1; t + 1 < bounds.size(); ++t)
    helpers.emplace_back(MultiplyRows<Sparse>, std::cref(A), std::cref(P), C, T,
                         bounds[t], bounds[t + 1], Q);
  MultiplyRows(A, P, C, T, bounds[0], bounds[1], Q);
  for (std::thread& helper : helpers) helper.join();
}

// Row bounds that give each of the threads a similar share of the entries
// (`outer`, of `rows` rows, as in a compressed matrix): one thread below
// kMinEntriesPerThread entries each (a thread start costs about what 10⁵
// multiply-adds do).
std::vector<Eigen::Index> SplitRows(const int* outer, Eigen::Index rows,
                                    int most_threads) {
  constexpr Eigen::Index kMinEntriesPerThread = 500000;
  const Eigen::Index entries = outer[rows];
  const int available =
      most_threads > 0
          ? most_threads
          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = static_cast<int>(
      std::clamp<Eigen::Index>(entries / kMinEntriesPerThread, 1, available));
  std::vector<Eigen::Index> bounds = {0};
  for (int t = 1; t < threads; ++t) {
    const Eigen::Index share = entries * t / threads;
    bounds.push_back(std::lower_bound(outer, outer + rows, share) - outer);
  }
  bounds.push_back(rows);
  return bounds;
}

// The iteration of SolveByJacobiCg on A X = B, A given by `multiply` (Q = A
// P) and the inverse of its diagonal; column c stops at target(c) (0 when
// b_c = 0: that column is x_c = 0).
template <typename MultiplyFn>
CgOutcome RunJacobiCg(const MultiplyFn& multiply,
                      const Eigen::VectorXd& inverse_diagonal, const Columns& B,
                      const Eigen::Array3d& b_norm, double tolerance,
                      int max_iterations, Columns* X) {
  CgOutcome outcome;
  const Eigen::Index n = B.rows();
  Columns& x = *X;
  Columns product(n, 3);
  multiply(x, &product);
  Columns r = B - product;
  Eigen::Array3d target, rz;
  Eigen::Array<bool, 3, 1> active;
  for (int c = 0; c < 3; ++c) {
    if (b_norm(c) == 0) {
      x.col(c).setZero();
      r.col(c).setZero();
    }
    target(c) = tolerance * std::max(b_norm(c), r.col(c).norm());
    active(c) = b_norm(c) > 0 && r.col(c).norm() > target(c);
  }
  // Every pass below runs over the rows, all three columns together.
  Columns z = (r.array().colwise() * inverse_diagonal.array()).matrix();
  Columns p = z;
  for (int c = 0; c < 3; ++c) rz(c) = r.col(c).dot(z.col(c));
  Eigen::Array3d r_norm2 = r.colwise().squaredNorm().transpose().array();
  int iteration = 0;
  bool breakdown = false;
  while (active.any() && iteration < max_iterations) {
    ++iteration;
    multiply(p, &product);
    Eigen::Array3d curvature = Eigen::Array3d::Zero();
    for (Eigen::Index k = 0; k < n; ++k)
      curvature +=
          p.row(k).transpose().array() * product.row(k).transpose().array();
    Eigen::Array3d alpha = Eigen::Array3d::Zero();
    for (int c = 0; c < 3; ++c) {
      if (!active(c)) continue;
      if (!(curvature(c) > 0 && std::isfinite(curvature(c)))) breakdown = true;
      alpha(c) = rz(c) / curvature(c);
    }
    if (breakdown) break;  // X keeps the last finite iterate
    Eigen::Array3d rz_next = Eigen::Array3d::Zero();
    r_norm2.setZero();
    for (Eigen::Index k = 0; k < n; ++k) {
      x.row(k).array() += alpha.transpose() * p.row(k).array();
      r.row(k).array() -= alpha.transpose() * product.row(k).array();
      z.row(k) = r.row(k) * inverse_diagonal(k);
      r_norm2 += r.row(k).transpose().array().square();
      rz_next += r.row(k).transpose().array() * z.row(k).transpose().array();
    }
    Eigen::Array3d beta = Eigen::Array3d::Zero();
    Eigen::Array3d keep = Eigen::Array3d::Zero();  // 0 freezes a column
    for (int c = 0; c < 3; ++c) {
      if (active(c) && std::sqrt(r_norm2(c)) <= target(c)) active(c) = false;
      if (!active(c)) continue;
      keep(c) = 1;
      beta(c) = rz_next(c) / rz(c);
      rz(c) = rz_next(c);
    }
    for (Eigen::Index k = 0; k < n; ++k)
      p.row(k).array() = keep.transpose() * z.row(k).array() +
                         beta.transpose() * p.row(k).array();
  }
  outcome.iterations = iteration;
  outcome.converged = !active.any() && !breakdown;
  for (int c = 0; c < 3; ++c) {
    if (target(c) > 0)
      outcome.relative_residual = std::max(
          outcome.relative_residual, r.col(c).norm() * tolerance / target(c));
  }
  return outcome;
}

Eigen::Array3d ColumnNorms(const Eigen::Matrix<double, Eigen::Dynamic, 3>& B) {
  return B.colwise().norm().transpose().array();
}

}  // namespace

CgOutcome SolveByJacobiCg(const Eigen::SparseMatrix<double>& H,
                          const Eigen::Matrix<double, Eigen::Dynamic, 3>& B,
                          double tolerance, int max_iterations, int threads,
                          Eigen::Matrix<double, Eigen::Dynamic, 3>* X) {
  eigen_assert(H.isCompressed());
  // The inverse diagonal; a zero diagonal entry is left alone (as Eigen's
  // DiagonalPreconditioner does).
  Eigen::VectorXd inverse_diagonal = Eigen::VectorXd::Ones(H.rows());
  for (Eigen::Index k = 0; k < H.outerSize(); ++k) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(H, k); it; ++it) {
      if (it.row() == k && it.value() != 0)
        inverse_diagonal(k) = 1 / it.value();
    }
  }
  const std::vector<Eigen::Index> bounds =
      SplitRows(H.outerIndexPtr(), H.outerSize(), threads);
  Columns x = *X;
  const CgOutcome outcome = RunJacobiCg(
      [&](const Columns& P, Columns* Q) { Multiply(H, P, bounds, Q); },
      inverse_diagonal, Columns(B), ColumnNorms(B), tolerance, max_iterations,
      &x);
  *X = x;
  return outcome;
}

std::vector<char> EliminableUnknowns(const Eigen::SparseMatrix<double>& H) {
  const Eigen::Index n = H.outerSize();
  const int* outer = H.outerIndexPtr();
  const int* inner = H.innerIndexPtr();
  // 0 unseen, 1 queued or visited; decision in `eliminate`.
  std::vector<char> seen(n, 0), eliminate(n, 0);
  std::vector<Eigen::Index> queue;
  queue.reserve(n);
  // Only an unknown with a finite positive diagonal can be eliminated
  // (H_rr⁻¹ must exist); an explicitly stored zero couples nothing.
  std::vector<char> eligible(n, 0);
  const double* value = H.valuePtr();
  for (Eigen::Index k = 0; k < n; ++k)
    for (int p = outer[k]; p < outer[k + 1]; ++p)
      if (inner[p] == k) eligible[k] = std::isfinite(value[p]) && value[p] > 0;
  for (Eigen::Index root = 0; root < n; ++root) {
    if (seen[root]) continue;
    seen[root] = 1;
    queue.assign(1, root);
    for (size_t head = 0; head < queue.size(); ++head) {
      const Eigen::Index k = queue[head];
      bool free = eligible[k];  // and no coupled unknown eliminated already
      for (int p = outer[k]; p < outer[k + 1]; ++p) {
        const int i = inner[p];
        if (i == k) continue;
        if (value[p] == 0) continue;
        if (eliminate[i]) free = false;
        if (!seen[i]) {
          seen[i] = 1;
          queue.push_back(i);
        }
      }
      eliminate[k] = free;
    }
  }
  return eliminate;
}

namespace {

// H split at the eliminated unknowns, each part in its own numbering
// (`position`): rows b as H_bb and H_br, rows r as H_rb, all row-major, and
// d_r⁻¹ = diag(H_rr)⁻¹.
struct SplitSystem {
  RowMajorSparse H_bb, H_br, H_rb;
  Eigen::VectorXd inverse_d_r;
};

SplitSystem SplitAtEliminated(const Eigen::SparseMatrix<double>& H,
                              const std::vector<char>& eliminate,
                              const std::vector<int>& position,
                              Eigen::Index kept, Eigen::Index dropped) {
  const Eigen::Index n = H.outerSize();
  SplitSystem split{RowMajorSparse(kept, kept), RowMajorSparse(kept, dropped),
                    RowMajorSparse(dropped, kept),
                    Eigen::VectorXd::Ones(dropped)};
  RowMajorSparse& H_bb = split.H_bb;
  RowMajorSparse& H_br = split.H_br;
  RowMajorSparse& H_rb = split.H_rb;
  Eigen::VectorXi bb = Eigen::VectorXi::Zero(kept),
                  br = Eigen::VectorXi::Zero(kept),
                  rb = Eigen::VectorXi::Zero(dropped);
  for (Eigen::Index k = 0; k < n; ++k) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(H, k); it; ++it) {
      const Eigen::Index i = it.row();  // row k of H is its column k
      if (eliminate[k]) {
        if (!eliminate[i]) ++rb(position[k]);
      } else {
        ++(eliminate[i] ? br : bb)(position[k]);
      }
    }
  }
  // (Eigen's reserve on an empty matrix would allocate 0 bytes.)
  if (kept > 0) {
    H_bb.reserve(bb);
    H_br.reserve(br);
  }
  if (dropped > 0) H_rb.reserve(rb);
  for (Eigen::Index k = 0; k < n; ++k) {
    const int pk = position[k];
    for (Eigen::SparseMatrix<double>::InnerIterator it(H, k); it; ++it) {
      const Eigen::Index i = it.row();
      const int pi = position[i];
      if (eliminate[k]) {
        // Another eliminated unknown i ≠ k holds an explicit zero here.
        if (!eliminate[i]) {
          H_rb.insert(pk, pi) = it.value();
        } else if (i == k) {
          split.inverse_d_r(pk) = 1 / it.value();  // > 0: EliminableUnknowns
        }
      } else {
        (eliminate[i] ? H_br : H_bb).insert(pk, pi) = it.value();
      }
    }
  }
  H_bb.makeCompressed();
  H_br.makeCompressed();
  H_rb.makeCompressed();
  return split;
}

}  // namespace

CgOutcome SolveByReducedJacobiCg(
    const Eigen::SparseMatrix<double>& H,
    const Eigen::Matrix<double, Eigen::Dynamic, 3>& B, double tolerance,
    int max_iterations, int threads,
    Eigen::Matrix<double, Eigen::Dynamic, 3>* X, int* eliminated) {
  eigen_assert(H.isCompressed());
  const Eigen::Index n = H.outerSize();
  const std::vector<char> eliminate = EliminableUnknowns(H);
  // Positions in the kept (b) and eliminated (r) parts.
  std::vector<int> position(n);
  Eigen::Index kept = 0, dropped = 0;
  for (Eigen::Index k = 0; k < n; ++k)
    position[k] = static_cast<int>(eliminate[k] ? dropped++ : kept++);
  if (eliminated != nullptr) *eliminated = static_cast<int>(dropped);
  const SplitSystem split =
      SplitAtEliminated(H, eliminate, position, kept, dropped);
  const RowMajorSparse& H_bb = split.H_bb;
  const RowMajorSparse& H_br = split.H_br;
  const RowMajorSparse& H_rb = split.H_rb;
  const Eigen::VectorXd& inverse_d_r = split.inverse_d_r;
  // S = H_bb − H_br d_r⁻¹ H_rb; its diagonal for the preconditioner.
  Eigen::VectorXd inverse_diagonal = Eigen::VectorXd::Ones(kept);
  for (Eigen::Index k = 0; k < kept; ++k) {
    double diagonal = 0;
    for (RowMajorSparse::InnerIterator it(H_bb, k); it; ++it)
      if (it.col() == k) diagonal += it.value();
    for (RowMajorSparse::InnerIterator it(H_br, k); it; ++it)
      diagonal -= it.value() * it.value() * inverse_d_r(it.col());
    if (diagonal != 0) inverse_diagonal(k) = 1 / diagonal;
  }
  Columns B_b(kept, 3), B_r(dropped, 3), x_b(kept, 3);
  for (Eigen::Index k = 0; k < n; ++k) {
    if (eliminate[k]) {
      B_r.row(position[k]) = B.row(k);
    } else {
      B_b.row(position[k]) = B.row(k);
      x_b.row(position[k]) = X->row(k);
    }
  }
  const std::vector<Eigen::Index> r_bounds =
      SplitRows(H_rb.outerIndexPtr(), dropped, threads);
  // One share of the b rows' entries: both matrices' per row.
  std::vector<int> b_outer(kept + 1);
  for (Eigen::Index k = 0; k <= kept; ++k)
    b_outer[k] = H_bb.outerIndexPtr()[k] + H_br.outerIndexPtr()[k];
  const std::vector<Eigen::Index> b_bounds =
      SplitRows(b_outer.data(), kept, threads);
  // c = B_b − H_br d_r⁻¹ B_r.
  Columns scaled_r = (B_r.array().colwise() * -inverse_d_r.array()).matrix();
  Columns rhs(kept, 3);
  Multiply(H_br, scaled_r, b_bounds, &rhs);
  rhs += B_b;
  Columns t(dropped, 3);
  const CgOutcome outcome = RunJacobiCg(
      [&](const Columns& P, Columns* Q) {
        Multiply(H_rb, P, r_bounds, &t);
        t.array().colwise() *= -inverse_d_r.array();  // t = −d_r⁻¹ H_rb p
        Multiply(H_bb, P, b_bounds, Q, &H_br, &t);
      },
      inverse_diagonal, rhs, ColumnNorms(B), tolerance, max_iterations, &x_b);
  // x_r = d_r⁻¹ (B_r − H_rb x_b); a zero column of B stays zero.
  Multiply(H_rb, x_b, r_bounds, &t);
  const Columns x_r =
      ((B_r - t).array().colwise() * inverse_d_r.array()).matrix();
  for (Eigen::Index k = 0; k < n; ++k) {
    if (eliminate[k])
      X->row(k) = x_r.row(position[k]);
    else
      X->row(k) = x_b.row(position[k]);
  }
  return outcome;
}

}  // namespace internal
}  // namespace liegraph
