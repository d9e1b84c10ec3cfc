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

// Rows [begin, end) of Q = H P. H is symmetric, so its column k is its row
// k and the product is a gather: row k of Q reads only column k of H.
void MultiplyRows(const Eigen::SparseMatrix<double>& H, const Columns& P,
                  Eigen::Index begin, Eigen::Index end, Columns* Q) {
  const int* outer = H.outerIndexPtr();
  const int* inner = H.innerIndexPtr();
  const double* value = H.valuePtr();
  for (Eigen::Index k = begin; k < end; ++k) {
    double q0 = 0, q1 = 0, q2 = 0;
    for (int p = outer[k]; p < outer[k + 1]; ++p) {
      const double* row = P.data() + 3 * static_cast<Eigen::Index>(inner[p]);
      q0 += value[p] * row[0];
      q1 += value[p] * row[1];
      q2 += value[p] * row[2];
    }
    double* out = Q->data() + 3 * k;
    out[0] = q0;
    out[1] = q1;
    out[2] = q2;
  }
}

// Q = H P on `bounds.size() − 1` threads, rows split at `bounds`.
void Multiply(const Eigen::SparseMatrix<double>& H, const Columns& P,
              const std::vector<Eigen::Index>& bounds, Columns* Q) {
  std::vector<std::thread> helpers;
  for (size_t t = 1; t + 1 < bounds.size(); ++t)
    helpers.emplace_back(MultiplyRows, std::cref(H), std::cref(P), bounds[t],
                         bounds[t + 1], Q);
  MultiplyRows(H, P, bounds[0], bounds[1], Q);
  for (std::thread& helper : helpers) helper.join();
}

// Row bounds that give each of the threads a similar share of H's entries:
// one thread below kMinEntriesPerThread entries each (a thread start costs
// about what 10⁵ multiply-adds do).
std::vector<Eigen::Index> SplitRows(const Eigen::SparseMatrix<double>& H,
                                    int most_threads) {
  constexpr Eigen::Index kMinEntriesPerThread = 500000;
  const Eigen::Index entries = H.nonZeros();
  const int available =
      most_threads > 0
          ? most_threads
          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = static_cast<int>(
      std::clamp<Eigen::Index>(entries / kMinEntriesPerThread, 1, available));
  std::vector<Eigen::Index> bounds = {0};
  const int* outer = H.outerIndexPtr();
  for (int t = 1; t < threads; ++t) {
    const Eigen::Index share = entries * t / threads;
    bounds.push_back(std::lower_bound(outer, outer + H.outerSize(), share) -
                     outer);
  }
  bounds.push_back(H.outerSize());
  return bounds;
}

}  // namespace

CgOutcome SolveByJacobiCg(const Eigen::SparseMatrix<double>& H,
                          const Eigen::Matrix<double, Eigen::Dynamic, 3>& B,
                          double tolerance, int max_iterations, int threads,
                          Eigen::Matrix<double, Eigen::Dynamic, 3>* X) {
  eigen_assert(H.isCompressed());
  CgOutcome outcome;
  const Eigen::Index n = H.rows();
  // The inverse diagonal; a zero diagonal entry is left alone (as Eigen's
  // DiagonalPreconditioner does).
  Eigen::VectorXd inverse_diagonal = Eigen::VectorXd::Ones(n);
  for (Eigen::Index k = 0; k < H.outerSize(); ++k) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(H, k); it; ++it) {
      if (it.row() == k && it.value() != 0)
        inverse_diagonal(k) = 1 / it.value();
    }
  }
  Columns x = *X;
  const std::vector<Eigen::Index> bounds = SplitRows(H, threads);
  Columns product(n, 3);
  Multiply(H, x, bounds, &product);
  Columns r = Columns(B) - product;
  Eigen::Array3d target, rz;
  Eigen::Array<bool, 3, 1> active;
  for (int c = 0; c < 3; ++c) {
    const double b_norm = B.col(c).norm();
    if (b_norm == 0) {
      x.col(c).setZero();
      r.col(c).setZero();
    }
    target(c) = tolerance * std::max(b_norm, r.col(c).norm());
    active(c) = b_norm > 0 && r.col(c).norm() > target(c);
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
    Multiply(H, p, bounds, &product);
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
  *X = x;
  return outcome;
}

}  // namespace internal
}  // namespace liegraph
