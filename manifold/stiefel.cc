// St(d, r) with the polar retraction (stiefel.h, docs/math.md §15).
#include "liegraph/manifold/stiefel.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <stdexcept>
#include <string>

namespace liegraph {
namespace stiefel {
namespace {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

int SkewSize(int d) { return d * (d - 1) / 2; }

// Ω of the coordinates ω: [ω]× in 3-D, [[0, −ω], [ω, 0]] in 2-D.
Matrix Skew(int d, const double* omega) {
  Matrix S = Matrix::Zero(d, d);
  if (d == 2) {
    S(1, 0) = omega[0];
    S(0, 1) = -omega[0];
  } else {
    S(2, 1) = omega[0];
    S(1, 2) = -omega[0];
    S(0, 2) = omega[1];
    S(2, 0) = -omega[1];
    S(1, 0) = omega[2];
    S(0, 1) = -omega[2];
  }
  return S;
}

// The coordinates of the skew part of B (d×d): the inverse of Skew.
void VeeOfSkewPart(const Matrix& B, double* omega) {
  const Matrix S = 0.5 * (B - B.transpose());
  if (B.rows() == 2) {
    omega[0] = S(1, 0);
  } else {
    omega[0] = S(2, 1);
    omega[1] = S(0, 2);
    omega[2] = S(1, 0);
  }
}

// The complement Y⊥ (r × (r − d)) of a Householder QR of Y.
Matrix Complement(const Matrix& Y) {
  const Eigen::HouseholderQR<Matrix> qr(Y);
  const Matrix Q = qr.householderQ();
  return Q.rightCols(Y.rows() - Y.cols());
}

// [vee(skew(Yᵀ ξ)); vec(Y⊥ᵀ ξ)]: ξ's coordinates when it is tangent at Y.
Vector CoordinatesOf(const Matrix& Y, const Matrix& complement,
                     const Matrix& xi) {
  const int d = static_cast<int>(Y.cols());
  Vector delta(TangentSize(d, static_cast<int>(Y.rows())));
  VeeOfSkewPart(Y.transpose() * xi, delta.data());
  const Matrix K = complement.transpose() * xi;
  delta.tail(K.size()) = Eigen::Map<const Vector>(K.data(), K.size());
  return delta;
}

// S^{-1/2} of a symmetric positive definite d×d S.
Matrix InverseSquareRoot(const Matrix& S) {
  const Eigen::SelfAdjointEigenSolver<Matrix> eig(S);
  return eig.eigenvectors() *
         eig.eigenvalues().cwiseSqrt().cwiseInverse().asDiagonal() *
         eig.eigenvectors().transpose();
}

Matrix TangentVectorWith(const Matrix& Y, const Matrix& complement,
                         const double* delta) {
  const int d = static_cast<int>(Y.cols());
  const int r = static_cast<int>(Y.rows());
  Matrix xi = Y * Skew(d, delta);
  if (r > d)
    xi += complement * Eigen::Map<const Matrix>(delta + SkewSize(d), r - d, d);
  return xi;
}

}  // namespace

int TangentSize(int d, int r) { return SkewSize(d) + (r - d) * d; }

Matrix TangentBasis(const Matrix& Y) {
  const int d = static_cast<int>(Y.cols());
  const int r = static_cast<int>(Y.rows());
  const Matrix complement = Complement(Y);
  const int size = TangentSize(d, r);
  Matrix basis(r * d, size);
  Vector unit = Vector::Zero(size);
  for (int k = 0; k < size; ++k) {
    unit(k) = 1;
    const Matrix xi = TangentVectorWith(Y, complement, unit.data());
    basis.col(k) = Eigen::Map<const Vector>(xi.data(), xi.size());
    unit(k) = 0;
  }
  return basis;
}

Matrix TangentVector(const Matrix& Y, const Vector& delta) {
  return TangentVectorWith(Y, Complement(Y), delta.data());
}

Matrix Retract(const Matrix& Y, const Vector& delta) {
  const Matrix xi = TangentVector(Y, delta);
  const int d = static_cast<int>(Y.cols());
  return (Y + xi) *
         InverseSquareRoot(Matrix::Identity(d, d) + xi.transpose() * xi);
}

bool InverseRetract(const Matrix& Y, const Matrix& Z, Vector* delta) {
  const int d = static_cast<int>(Y.cols());
  const Matrix A = Y.transpose() * Z;
  // vec(A P + P Aᵀ) = (I ⊗ A + A ⊗ I) vec(P).
  Matrix lyapunov = Matrix::Zero(d * d, d * d);
  for (int c = 0; c < d; ++c)
    for (int r = 0; r < d; ++r)
      for (int k = 0; k < d; ++k) {
        lyapunov(c * d + r, c * d + k) += A(r, k);  // (A P)(r, c)
        lyapunov(c * d + r, k * d + r) += A(c, k);  // (P Aᵀ)(r, c)
      }
  const Eigen::FullPivLU<Matrix> lu(lyapunov);
  if (!lu.isInvertible()) return false;
  const Matrix identity = Matrix::Identity(d, d);
  const Vector p =
      lu.solve(2 * Eigen::Map<const Vector>(identity.data(), d * d));
  Matrix P = Eigen::Map<const Matrix>(p.data(), d, d);
  P = 0.5 * (P + P.transpose());
  // P = (I + ξᵀξ)^{1/2} must be positive definite; otherwise Z is not a
  // retraction of any tangent vector at Y (Z = −Y gives P = −I).
  if (Eigen::LLT<Matrix>(P).info() != Eigen::Success) return false;
  *delta = CoordinatesOf(Y, Complement(Y), Z * P - Y);
  return delta->allFinite();
}

Matrix Project(const Matrix& A) {
  return A * InverseSquareRoot(A.transpose() * A);
}

}  // namespace stiefel

StiefelManifold::StiefelManifold(int d, int r) : d_(d), r_(r) {
  if ((d != 2 && d != 3) || r < d)
    throw std::invalid_argument(
        "StiefelManifold: need d in {2, 3} and r >= d (d = " +
        std::to_string(d) + ", r = " + std::to_string(r) + ")");
}

bool StiefelManifold::Plus(const double* x, const double* delta,
                           double* x_plus_delta) const {
  const Eigen::Map<const Eigen::MatrixXd> Y(x, r_, d_);
  const Eigen::MatrixXd Z = stiefel::Retract(
      Y, Eigen::Map<const Eigen::VectorXd>(delta, TangentSize()));
  Eigen::Map<Eigen::MatrixXd>{x_plus_delta, r_, d_} = Z;
  return Z.allFinite();
}

bool StiefelManifold::PlusJacobian(const double* x, double* jacobian) const {
  const Eigen::MatrixXd basis =
      stiefel::TangentBasis(Eigen::Map<const Eigen::MatrixXd>(x, r_, d_));
  using RowMajor =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::Map<RowMajor>{jacobian, basis.rows(), basis.cols()} = basis;
  return true;
}

bool StiefelManifold::Minus(const double* y, const double* x,
                            double* y_minus_x) const {
  Eigen::VectorXd delta;
  if (!stiefel::InverseRetract(Eigen::Map<const Eigen::MatrixXd>(x, r_, d_),
                               Eigen::Map<const Eigen::MatrixXd>(y, r_, d_),
                               &delta))
    return false;
  Eigen::Map<Eigen::VectorXd>{y_minus_x, TangentSize()} = delta;
  return true;
}

// ∂Minus(Z, Y)/∂Z at Z = Y: with P = I − sym(Yᵀ dZ) to first order,
// dξ = dZ − Y sym(Yᵀ dZ), whose coordinates are those of dZ's: the map
// dZ ↦ [vee(skew(Yᵀ dZ)); vec(Y⊥ᵀ dZ)], applied to each unit dZ.
bool StiefelManifold::MinusJacobian(const double* x, double* jacobian) const {
  const Eigen::MatrixXd Y = Eigen::Map<const Eigen::MatrixXd>(x, r_, d_);
  const Eigen::MatrixXd complement = stiefel::Complement(Y);
  const int ambient = AmbientSize();
  Eigen::MatrixXd unit = Eigen::MatrixXd::Zero(r_, d_);
  for (int a = 0; a < ambient; ++a) {
    unit.data()[a] = 1;
    const Eigen::VectorXd column = stiefel::CoordinatesOf(Y, complement, unit);
    for (int k = 0; k < column.size(); ++k)
      jacobian[k * ambient + a] = column(k);
    unit.data()[a] = 0;
  }
  return true;
}

}  // namespace liegraph
