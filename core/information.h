// Information matrices (inverse covariances): the positive-definiteness test
// every layer uses, and the projection of a symmetric matrix to the nearest
// one whose eigenvalues are bounded away from zero.
#ifndef LIEGRAPH_CORE_INFORMATION_H_
#define LIEGRAPH_CORE_INFORMATION_H_

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>

namespace liegraph {

// True when the symmetric matrix (lower triangle read) has a Cholesky
// factorisation with positive pivots. Computed after dividing by the largest
// entry, so that huge or tiny finite entries do not overflow or underflow.
template <typename Derived>
bool IsPositiveDefinite(const Eigen::MatrixBase<Derived>& symmetric) {
  using Matrix = Eigen::Matrix<double, Derived::RowsAtCompileTime,
                               Derived::ColsAtCompileTime>;
  const Matrix m = symmetric;
  if (!m.allFinite()) return false;
  const double largest = m.cwiseAbs().maxCoeff();
  if (!(largest > 0.0)) return false;
  const Eigen::LLT<Matrix> llt(m / largest);
  if (llt.info() != Eigen::Success) return false;
  const Matrix factor = llt.matrixL();
  return factor.allFinite() && (factor.diagonal().array() > 0.0).all();
}

// The eigenvalue floor of NearestPositiveDefinite, relative to the largest
// eigenvalue of the matrix being projected.
inline constexpr double kInformationClampRelativeFloor = 1e-6;

// The nearest (Frobenius) symmetric matrix to the symmetric part of
// `information` whose eigenvalues are at least
// kInformationClampRelativeFloor × its largest one.
template <typename Derived>
Eigen::Matrix<double, Derived::RowsAtCompileTime, Derived::ColsAtCompileTime>
NearestPositiveDefinite(const Eigen::MatrixBase<Derived>& information) {
  using Matrix = Eigen::Matrix<double, Derived::RowsAtCompileTime,
                               Derived::ColsAtCompileTime>;
  const Matrix symmetric = 0.5 * (information + information.transpose());
  const Eigen::SelfAdjointEigenSolver<Matrix> eigen(symmetric);
  const double floor = kInformationClampRelativeFloor *
                       std::max(eigen.eigenvalues().maxCoeff(), 1e-300);
  const Matrix clamped = eigen.eigenvectors() *
                         eigen.eigenvalues().cwiseMax(floor).asDiagonal() *
                         eigen.eigenvectors().transpose();
  return 0.5 * (clamped + clamped.transpose());
}

}  // namespace liegraph

#endif  // LIEGRAPH_CORE_INFORMATION_H_
