// The storage of SE3d, SE2d and unit quaternions for LieGroupManifold: loading,
// sign-keeping stores, and the Plus/Minus Jacobians at the stored numbers.
// The quaternion blocks are so3::Quaternion{Right,Left}{Plus,Minus}Jacobian
// of the stored quaternion (normalised, sign kept).
#include "liegraph/manifold/ceres_manifolds.h"

namespace liegraph {
namespace {

constexpr int RowMajor = Eigen::RowMajor;

// The stored quaternion [qx qy qz qw], normalised, its sign kept.
Eigen::Quaterniond StoredQuaternion(const double* q) {
  return so3::UnitQuaternion(Eigen::Quaterniond(q[3], q[0], q[1], q[2]));
}

// Writes q as [qx qy qz qw], negated if that brings it nearer to `like`.
void StoreQuaternionLike(const Eigen::Quaterniond& q, const double* like,
                         double* out) {
  const Eigen::Map<const Eigen::Vector4d> reference(like);
  const double sign = q.coeffs().dot(reference) < 0 ? -1.0 : 1.0;
  Eigen::Map<Eigen::Vector4d> stored(out);
  stored = sign * q.coeffs();
}

// Writes a fixed-size block into a row-major Jacobian with the given stride.
template <int Rows, int Cols>
void WriteBlock(const Eigen::Matrix<double, Rows, Cols>& block, double* out,
                int stride) {
  Eigen::Map<Eigen::Matrix<double, Rows, Cols, RowMajor>, 0,
             Eigen::OuterStride<>>(out, Eigen::OuterStride<>(stride)) = block;
}

}  // namespace

void LieGroupStorage<SE3d>::StoreLike(const SE3d& g, const double* like,
                                      double* out) {
  for (int k = 0; k < 3; ++k) out[k] = g.translation()(k);
  StoreQuaternionLike(g.rotation(), like + 3, out + 3);
}

void LieGroupStorage<SE3d>::PlusJacobian(Perturbation side, const double* x,
                                         double* jacobian) {
  const Eigen::Quaterniond q = StoredQuaternion(x + 3);
  Eigen::Map<Eigen::Matrix<double, 7, 6, RowMajor>> J(jacobian);
  J.setZero();
  if (side == Perturbation::kRight) {
    // x Exp(ξ) has translation t + R v.
    J.topLeftCorner<3, 3>() = q.toRotationMatrix();
    WriteBlock(so3::QuaternionRightPlusJacobian(q), jacobian + 3 * 6 + 3, 6);
  } else {
    // Exp(ξ) x has translation Exp(ω) t + Jl(ω) v: ∂/∂v = I, ∂/∂ω = −t̂.
    J.topLeftCorner<3, 3>().setIdentity();
    J.block<3, 3>(0, 3) = -so3::Hat(Eigen::Map<const Eigen::Vector3d>(x));
    WriteBlock(so3::QuaternionLeftPlusJacobian(q), jacobian + 3 * 6 + 3, 6);
  }
}

void LieGroupStorage<SE3d>::MinusJacobian(Perturbation side, const double* x,
                                          double* jacobian) {
  const Eigen::Quaterniond q = StoredQuaternion(x + 3);
  Eigen::Map<Eigen::Matrix<double, 6, 7, RowMajor>> J(jacobian);
  J.setZero();
  if (side == Perturbation::kRight) {
    J.topLeftCorner<3, 3>() = q.toRotationMatrix().transpose();
    WriteBlock(so3::QuaternionRightMinusJacobian(q), jacobian + 3 * 7 + 3, 7);
  } else {
    // v ≈ t_y − t_x + t̂_x ω at y = x.
    J.topLeftCorner<3, 3>().setIdentity();
    WriteBlock(so3::QuaternionLeftMinusJacobian(q), jacobian + 3 * 7 + 3, 7);
    J.block<3, 4>(0, 3) =
        so3::Hat(Eigen::Map<const Eigen::Vector3d>(x)) * J.block<3, 4>(3, 3);
  }
}

Eigen::Quaterniond LieGroupStorage<Eigen::Quaterniond>::Load(const double* x) {
  return StoredQuaternion(x);
}

void LieGroupStorage<Eigen::Quaterniond>::StoreLike(const Eigen::Quaterniond& q,
                                                    const double* like,
                                                    double* out) {
  StoreQuaternionLike(q, like, out);
}

void LieGroupStorage<Eigen::Quaterniond>::PlusJacobian(Perturbation side,
                                                       const double* x,
                                                       double* jacobian) {
  const Eigen::Quaterniond q = StoredQuaternion(x);
  WriteBlock(side == Perturbation::kRight ? so3::QuaternionRightPlusJacobian(q)
                                          : so3::QuaternionLeftPlusJacobian(q),
             jacobian, 3);
}

void LieGroupStorage<Eigen::Quaterniond>::MinusJacobian(Perturbation side,
                                                        const double* x,
                                                        double* jacobian) {
  const Eigen::Quaterniond q = StoredQuaternion(x);
  WriteBlock(side == Perturbation::kRight ? so3::QuaternionRightMinusJacobian(q)
                                          : so3::QuaternionLeftMinusJacobian(q),
             jacobian, 4);
}

void LieGroupStorage<SE2d>::StoreLike(const SE2d& g, const double* like,
                                      double* out) {
  out[0] = g.translation()(0);
  out[1] = g.translation()(1);
  out[2] = like[2] + so2::NormalizeAngle(g.angle() - like[2]);
}

void LieGroupStorage<SE2d>::PlusJacobian(Perturbation side, const double* x,
                                         double* jacobian) {
  Eigen::Map<Eigen::Matrix<double, 3, 3, RowMajor>> J(jacobian);
  J.setIdentity();
  if (side == Perturbation::kRight) {
    // x Exp(ξ) has translation t + R V(ω) v: ∂/∂v = R at ξ = 0.
    J.topLeftCorner<2, 2>() = so2::Exp(x[2]);
  } else {
    // Exp(ξ) x has translation R(ω) t + V(ω) v: ∂/∂ω = Ĵt at ξ = 0.
    J(0, 2) = -x[1];
    J(1, 2) = x[0];
  }
}

void LieGroupStorage<SE2d>::MinusJacobian(Perturbation side, const double* x,
                                          double* jacobian) {
  Eigen::Map<Eigen::Matrix<double, 3, 3, RowMajor>> J(jacobian);
  J.setIdentity();
  if (side == Perturbation::kRight) {
    J.topLeftCorner<2, 2>() = so2::Exp(x[2]).transpose();
  } else {
    J(0, 2) = x[1];
    J(1, 2) = -x[0];
  }
}

bool PlanarAngleManifold::Plus(const double* x, const double* delta,
                               double* x_plus_delta) const {
  x_plus_delta[0] = x[0] + delta[0];
  x_plus_delta[1] = x[1] + delta[1];
  x_plus_delta[2] = so2::NormalizeAngle(x[2] + delta[2]);
  return true;
}

bool PlanarAngleManifold::PlusJacobian(const double*, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, 3, 3, RowMajor>>(jacobian).setIdentity();
  return true;
}

bool PlanarAngleManifold::Minus(const double* y, const double* x,
                                double* y_minus_x) const {
  y_minus_x[0] = y[0] - x[0];
  y_minus_x[1] = y[1] - x[1];
  y_minus_x[2] = so2::NormalizeAngle(y[2] - x[2]);
  return true;
}

bool PlanarAngleManifold::MinusJacobian(const double*, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, 3, 3, RowMajor>>(jacobian).setIdentity();
  return true;
}

}  // namespace liegraph
