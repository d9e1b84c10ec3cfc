// The storage of SE3d and unit quaternions for LieGroupManifold: loading,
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

}  // namespace liegraph
