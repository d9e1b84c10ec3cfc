// SE(3): the pose type (unit quaternion + translation) and, in namespace se3,
// the twist maps: Hat/Vee, Exp/Log, Adjoint, the small adjoint ad, the left
// and right Jacobians with their inverses, and geodesic interpolation.
//
// Conventions (see README "Conventions"):
// - A twist is ξ = [v; ω] (linear part first; docs/math.md), with
//   ξ̂ = [ω̂ v; 0 0].
// - A pose g = (R, t) acts on points as g·X = R X + t and on free vectors as
//   R v. Stored as [tx ty tz qx qy qz qw] (g2o's order).
// - Right Jacobian: Exp(ξ + δ) ≈ Exp(ξ) Exp(Jr(ξ) δ); left:
//   Exp(ξ + δ) ≈ Exp(Jl(ξ) δ) Exp(ξ).
// - Ad_g = [R  t̂R; 0  R] on [v; ω], so that g Exp(ξ) g⁻¹ = Exp(Ad_g ξ).
#ifndef LIEGRAPH_MANIFOLD_SE3_H_
#define LIEGRAPH_MANIFOLD_SE3_H_

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "liegraph/manifold/so3.h"

namespace liegraph {

template <typename T>
using Vector6 = Eigen::Matrix<T, 6, 1>;
template <typename T>
using Matrix4 = Eigen::Matrix<T, 4, 4>;
template <typename T>
using Matrix6 = Eigen::Matrix<T, 6, 6>;

// A rigid motion g = (R, t), R kept as a unit quaternion.
template <typename T>
class SE3 {
 public:
  using Scalar = T;
  using Quaternion = Eigen::Quaternion<T>;
  static constexpr int kDimension = 3;        // of the space it moves
  static constexpr int kDof = 6;              // tangent [v; ω]
  static constexpr int kTranslationSize = 3;  // the first kDof coordinates
  static constexpr int kRotationDof = 3;      // the last ones

  // The identity.
  SE3() : rotation_(Quaternion::Identity()), translation_(Vector3<T>::Zero()) {}

  // Normalises q (this is the boundary where non-unit quaternions become
  // unit; the zero quaternion is read as the identity) and makes w ≥ 0.
  SE3(const Quaternion& q, const Vector3<T>& t)
      : rotation_(so3::CanonicalQuaternion(q)), translation_(t) {}

  // From a rotation matrix (projected to SO(3) through its quaternion).
  SE3(const Matrix3<T>& R, const Vector3<T>& t)
      : rotation_(so3::QuaternionFromMatrix(R)), translation_(t) {}

  // From [tx ty tz qx qy qz qw].
  static SE3 FromArray(const T* txyz_qxyzw) {
    return SE3(
        Quaternion(txyz_qxyzw[6], txyz_qxyzw[3], txyz_qxyzw[4], txyz_qxyzw[5]),
        Vector3<T>(txyz_qxyzw[0], txyz_qxyzw[1], txyz_qxyzw[2]));
  }

  // From the 4×4 homogeneous matrix [R t; 0 1] (the last row is ignored).
  static SE3 FromMatrix(const Matrix4<T>& m) {
    return SE3(Matrix3<T>(m.template topLeftCorner<3, 3>()),
               Vector3<T>(m.template topRightCorner<3, 1>()));
  }

  // Writes [tx ty tz qx qy qz qw].
  void ToArray(T* txyz_qxyzw) const {
    for (int k = 0; k < 3; ++k) txyz_qxyzw[k] = translation_(k);
    txyz_qxyzw[3] = rotation_.x();
    txyz_qxyzw[4] = rotation_.y();
    txyz_qxyzw[5] = rotation_.z();
    txyz_qxyzw[6] = rotation_.w();
  }

  const Quaternion& rotation() const { return rotation_; }
  const Vector3<T>& translation() const { return translation_; }
  Matrix3<T> RotationMatrix() const { return rotation_.toRotationMatrix(); }

  // Every coordinate finite.
  bool IsFinite() const {
    return rotation_.coeffs().allFinite() && translation_.allFinite();
  }

  Matrix4<T> Matrix() const {
    Matrix4<T> m = Matrix4<T>::Identity();
    m.template topLeftCorner<3, 3>() = RotationMatrix();
    m.template topRightCorner<3, 1>() = translation_;
    return m;
  }

  // g₁g₂ = (R₁R₂, R₁t₂ + t₁). The product of unit quaternions is not
  // renormalised; it stays unit to rounding.
  SE3 operator*(const SE3& other) const {
    SE3 result;
    result.rotation_ = rotation_ * other.rotation_;
    if (result.rotation_.w() < T(0)) result.rotation_.coeffs() *= T(-1);
    result.translation_ = rotation_ * other.translation_ + translation_;
    return result;
  }

  // g⁻¹ = (Rᵀ, −Rᵀt).
  SE3 Inverse() const {
    SE3 result;
    result.rotation_ = rotation_.conjugate();
    result.translation_ = -(result.rotation_ * translation_);
    return result;
  }

  // The action on a point: R X + t.
  Vector3<T> TransformPoint(const Vector3<T>& point) const {
    return rotation_ * point + translation_;
  }

  // The action on a free vector: R v.
  Vector3<T> RotateVector(const Vector3<T>& vector) const {
    return rotation_ * vector;
  }

  // The same pose with its quaternion renormalised (canonical, w ≥ 0): what a
  // long chain of compositions should be passed through before it is stored.
  // Idempotent bit for bit, so a normalised pose written with %.17g and read
  // back is the same pose.
  SE3 Normalized() const { return SE3(rotation_, translation_); }

  template <typename U>
  SE3<U> cast() const {
    return SE3<U>(rotation_.template cast<U>(),
                  translation_.template cast<U>());
  }

 private:
  Quaternion rotation_;
  Vector3<T> translation_;
};

using SE3d = SE3<double>;

namespace se3 {

// ξ̂ = [ω̂ v; 0 0] for ξ = [v; ω].
template <typename Derived>
Matrix4<typename Derived::Scalar> Hat(const Eigen::MatrixBase<Derived>& xi) {
  EIGEN_STATIC_ASSERT_VECTOR_SPECIFIC_SIZE(Derived, 6);
  using T = typename Derived::Scalar;
  Matrix4<T> X = Matrix4<T>::Zero();
  X.template topLeftCorner<3, 3>() = so3::Hat(xi.template tail<3>());
  X.template topRightCorner<3, 1>() = xi.template head<3>();
  return X;
}

// The inverse of Hat: [v; ω] from [ω̂ v; · ·] (skew part of the rotation block).
template <typename Derived>
Vector6<typename Derived::Scalar> Vee(const Eigen::MatrixBase<Derived>& X) {
  EIGEN_STATIC_ASSERT_MATRIX_SPECIFIC_SIZE(Derived, 4, 4);
  using T = typename Derived::Scalar;
  Vector6<T> xi;
  xi.template head<3>() = X.template topRightCorner<3, 1>();
  xi.template tail<3>() = so3::Vee(X.template topLeftCorner<3, 3>());
  return xi;
}

// Exp(ξ) = (Exp(ω), Jl(ω) v), with the seminar note's misprinted eq. (59)
// corrected (docs/math.md, "misprints"):
// Jl(ω) v = ((I − Exp(ω̂)) ω̂ v + ω ωᵀ v)/θ² for θ ≠ 0.
template <typename Derived>
SE3<typename Derived::Scalar> Exp(const Eigen::MatrixBase<Derived>& xi) {
  EIGEN_STATIC_ASSERT_VECTOR_SPECIFIC_SIZE(Derived, 6);
  using T = typename Derived::Scalar;
  const Vector3<T> v = xi.template head<3>();
  const Vector3<T> w = xi.template tail<3>();
  return SE3<T>(so3::ExpQuaternion(w), so3::LeftJacobian(w) * v);
}

// Log(g) = [Jl(ω)⁻¹ t; ω], ω = so3::LogQuaternion(R), θ ∈ [0, π].
template <typename T>
Vector6<T> Log(const SE3<T>& g) {
  const Vector3<T> w = so3::LogQuaternion(g.rotation());
  Vector6<T> xi;
  xi.template head<3>() = so3::LeftJacobianInverse(w) * g.translation();
  xi.template tail<3>() = w;
  return xi;
}

// Ad_g = [R  t̂R; 0  R].
template <typename T>
Matrix6<T> Adjoint(const SE3<T>& g) {
  const Matrix3<T> R = g.RotationMatrix();
  Matrix6<T> A;
  A.template topLeftCorner<3, 3>() = R;
  A.template topRightCorner<3, 3>() = so3::Hat(g.translation()) * R;
  A.template bottomLeftCorner<3, 3>().setZero();
  A.template bottomRightCorner<3, 3>() = R;
  return A;
}

// The small adjoint ad(ξ) = [ω̂ v̂; 0 ω̂]: ad(ξ) η = Vee([ξ̂, η̂]).
template <typename Derived>
Matrix6<typename Derived::Scalar> SmallAdjoint(
    const Eigen::MatrixBase<Derived>& xi) {
  EIGEN_STATIC_ASSERT_VECTOR_SPECIFIC_SIZE(Derived, 6);
  using T = typename Derived::Scalar;
  const Matrix3<T> W = so3::Hat(xi.template tail<3>());
  Matrix6<T> a;
  a.template topLeftCorner<3, 3>() = W;
  a.template topRightCorner<3, 3>() = so3::Hat(xi.template head<3>());
  a.template bottomLeftCorner<3, 3>().setZero();
  a.template bottomRightCorner<3, 3>() = W;
  return a;
}

namespace internal {

// The coupling block Q(v, ω) of the SE(3) left Jacobian (Barfoot's Q_l):
//   ½ v̂ + c1 (ω̂v̂ + v̂ω̂ + ω̂v̂ω̂) + c2 (ω̂²v̂ + v̂ω̂² − 3ω̂v̂ω̂)
//       + c3 (ω̂v̂ω̂² + ω̂²v̂ω̂),
// c1 = (θ − sin θ)/θ³, c2 = (θ²/2 + cos θ − 1)/θ⁴,
// c3 = (2θ − 3 sin θ + θ cos θ)/(2θ⁵).
template <typename T>
Matrix3<T> LeftJacobianCoupling(const Vector3<T>& v, const Vector3<T>& w) {
  const T theta2 = w.squaredNorm();
  if (!(theta2 < T(liegraph::internal::kLargeAngleThetaSquared))) {
    // The same terms with ω̂ = θ â and the powers of θ folded into the
    // coefficients, so that nothing overflows.
    T theta;
    Vector3<T> axis;
    liegraph::internal::LargeAngleAxis(w, &theta, &axis);
    using std::cos;
    using std::sin;
    const Matrix3<T> V = so3::Hat(v);
    const Matrix3<T> A = so3::Hat(axis);
    const Matrix3<T> AV = A * V;
    const Matrix3<T> VA = V * A;
    const Matrix3<T> AVA = AV * A;
    const Matrix3<T> AA = A * A;
    const T s = sin(theta);
    const T c = cos(theta);
    const T a1 = (theta - s) / (theta * theta);                   // c1 θ
    const T a2 = (theta - s) / theta;                             // c1 θ²
    const T a3 = T(0.5) + (c - T(1)) / (theta * theta);           // c2 θ²
    const T a4 = (T(2) - T(3) * s / theta + c) / (T(2) * theta);  // c3 θ³
    return T(0.5) * V + a1 * (AV + VA) + a2 * AVA +
           a3 * (AA * V + V * AA - T(3) * AVA) + a4 * (AVA * A + A * AVA);
  }
  // With V, W skew: VW = (WV)ᵀ, VW² = −(W²V)ᵀ, W²VW = (WVW²)ᵀ, so four
  // products give every term.
  const Matrix3<T> V = so3::Hat(v);
  const Matrix3<T> W = so3::Hat(w);
  const Matrix3<T> WV = W * V;
  const Matrix3<T> WVW = WV * W;
  const Matrix3<T> WWV = W * WV;
  const Matrix3<T> WVWW = WVW * W;
  const T c1 = liegraph::internal::ThetaMinusSinOverTheta3(theta2);
  const T c2 = liegraph::internal::CosMinusOnePlusHalfTheta2OverTheta4(theta2);
  const T c3 = liegraph::internal::SeQuarticCoefficient(theta2);
  return T(0.5) * V + c1 * (WV + WV.transpose() + WVW) +
         c2 * (WWV - WWV.transpose() - T(3) * WVW) +
         c3 * (WVWW + WVWW.transpose());
}

}  // namespace internal

// Jl(ξ) = [Jl(ω) Q(v, ω); 0 Jl(ω)].
template <typename Derived>
Matrix6<typename Derived::Scalar> LeftJacobian(
    const Eigen::MatrixBase<Derived>& xi) {
  EIGEN_STATIC_ASSERT_VECTOR_SPECIFIC_SIZE(Derived, 6);
  using T = typename Derived::Scalar;
  const Vector3<T> v = xi.template head<3>();
  const Vector3<T> w = xi.template tail<3>();
  const Matrix3<T> J = so3::LeftJacobian(w);
  Matrix6<T> result;
  result.template topLeftCorner<3, 3>() = J;
  result.template topRightCorner<3, 3>() = internal::LeftJacobianCoupling(v, w);
  result.template bottomLeftCorner<3, 3>().setZero();
  result.template bottomRightCorner<3, 3>() = J;
  return result;
}

// Jr(ξ) = Jl(−ξ).
template <typename Derived>
Matrix6<typename Derived::Scalar> RightJacobian(
    const Eigen::MatrixBase<Derived>& xi) {
  using T = typename Derived::Scalar;
  return LeftJacobian(Vector6<T>(-xi));
}

// Jl(ξ)⁻¹ = [Jl⁻¹  −Jl⁻¹ Q Jl⁻¹; 0  Jl⁻¹] (ω's Jl⁻¹), the inverse of Jl(ξ)
// for θ < 2π; like so3::LeftJacobianInverse, ω is replaced by its principal
// value for θ ≥ 2π − 1e-3 so that the result stays finite.
template <typename Derived>
Matrix6<typename Derived::Scalar> LeftJacobianInverse(
    const Eigen::MatrixBase<Derived>& xi) {
  EIGEN_STATIC_ASSERT_VECTOR_SPECIFIC_SIZE(Derived, 6);
  using T = typename Derived::Scalar;
  const Vector3<T> v = xi.template head<3>();
  Vector3<T> w = xi.template tail<3>();
  if (!(w.squaredNorm() <
        T(liegraph::internal::kInverseJacobianWrapThetaSquared)))
    w = liegraph::internal::PrincipalRotationVector(w);
  const Matrix3<T> Jinv = so3::LeftJacobianInverse(w);
  Matrix6<T> result;
  result.template topLeftCorner<3, 3>() = Jinv;
  result.template topRightCorner<3, 3>() =
      -Jinv * internal::LeftJacobianCoupling(v, w) * Jinv;
  result.template bottomLeftCorner<3, 3>().setZero();
  result.template bottomRightCorner<3, 3>() = Jinv;
  return result;
}

// Jr(ξ)⁻¹ = Jl(−ξ)⁻¹.
template <typename Derived>
Matrix6<typename Derived::Scalar> RightJacobianInverse(
    const Eigen::MatrixBase<Derived>& xi) {
  using T = typename Derived::Scalar;
  return LeftJacobianInverse(Vector6<T>(-xi));
}

// Log(g) and, when `right_jacobian_inverse` is not null, Jr(Log g)⁻¹ as well,
// sharing the work: Jr⁻¹(ω) = Jl⁻¹(ω)ᵀ for the rotation part.
template <typename T>
Vector6<T> Log(const SE3<T>& g, Matrix6<T>* right_jacobian_inverse) {
  const Vector3<T> w = so3::LogQuaternion(g.rotation());
  const Matrix3<T> Jl_inverse = so3::LeftJacobianInverse(w);
  Vector6<T> xi;
  xi.template head<3>() = Jl_inverse * g.translation();
  xi.template tail<3>() = w;
  if (right_jacobian_inverse != nullptr) {
    const Matrix3<T> Jr_inverse = Jl_inverse.transpose();
    const Vector3<T> v = xi.template head<3>();
    Matrix6<T>& J = *right_jacobian_inverse;
    J.template topLeftCorner<3, 3>() = Jr_inverse;
    J.template topRightCorner<3, 3>() =
        -Jr_inverse *
        internal::LeftJacobianCoupling(Vector3<T>(-v), Vector3<T>(-w)) *
        Jr_inverse;
    J.template bottomLeftCorner<3, 3>().setZero();
    J.template bottomRightCorner<3, 3>() = Jr_inverse;
  }
  return xi;
}

// The geodesic g₀ Exp(s Log(g₀⁻¹ g₁)): g₀ at s = 0, g₁ at s = 1.
template <typename T>
SE3<T> Interpolate(const SE3<T>& g0, const SE3<T>& g1, const T& s) {
  return g0 * Exp(Vector6<T>(s * Log(g0.Inverse() * g1)));
}

}  // namespace se3
}  // namespace liegraph

#endif  // LIEGRAPH_MANIFOLD_SE3_H_
