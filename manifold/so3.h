// SO(3) in exponential coordinates: hat/vee, Exp (Rodrigues), Log (principal
// value, θ ∈ [0, π]), quaternion and matrix conversions, and the left/right
// Jacobians with their inverses.
//
// Conventions (see README "Conventions"):
// - A rotation vector ω ∈ R³ has angle θ = ‖ω‖ and axis ω/θ.
// - Right Jacobian: Exp(ω + δ) ≈ Exp(ω) Exp(Jr(ω) δ);
//   left Jacobian:  Exp(ω + δ) ≈ Exp(Jl(ω) δ) Exp(ω);  Jl(ω) = Jr(−ω).
// - Quaternions are Eigen's (storage x, y, z, w). Functions that take a
//   quaternion normalise it; the zero quaternion is read as the identity.
// - Everything is templated on the scalar and works with ceres::Jet.
//   All functions accept any Eigen expression of the right size.
#ifndef LIEGRAPH_MANIFOLD_SO3_H_
#define LIEGRAPH_MANIFOLD_SO3_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <type_traits>

#include "liegraph/manifold/eigen_types.h"
#include "liegraph/manifold/series.h"

namespace liegraph {

namespace internal {

// Above this θ² the functions switch to an angle–axis form that cannot
// overflow (θ² itself overflows for θ > 1e154): θ and the unit axis are
// computed after scaling ω by its largest coordinate.
inline constexpr double kLargeAngleThetaSquared = 1e12;
// Beyond this θ² the inverse Jacobians use the principal rotation vector.
inline constexpr double kInverseJacobianWrapThetaSquared =
    (2 * 3.14159265358979323846 - 1e-3) * (2 * 3.14159265358979323846 - 1e-3);

template <typename T>
void LargeAngleAxis(const Vector3<T>& w, T* theta, Vector3<T>* axis) {
  using std::abs;
  T m = abs(w(0));
  if (abs(w(1)) > m) m = abs(w(1));
  if (abs(w(2)) > m) m = abs(w(2));
  const Vector3<T> u = w / m;
  const T n = u.norm();
  *axis = u / n;
  *theta = m * n;
  using std::isfinite;
  if (!isfinite(*theta)) *theta = T(std::numeric_limits<double>::max());
}

// I + a ω̂ + b ω̂² (Exp, the left Jacobian and its inverse), written out with
// ω̂² = ωωᵀ − ‖ω‖² I: Exp takes 21 ns instead of the 36 ns of forming ω̂ and
// its square as matrices (bench/lie_benchmark.cc, BM_So3Exp).
template <typename T>
Matrix3<T> IdentityPlusHatSeries(const Vector3<T>& w, const T& a, const T& b) {
  const T x = w(0), y = w(1), z = w(2);
  const T bxy = b * x * y, bxz = b * x * z, byz = b * y * z;
  const T ax = a * x, ay = a * y, az = a * z;
  Matrix3<T> R;
  R << T(1) - b * (y * y + z * z), bxy - az, bxz + ay,  //
      bxy + az, T(1) - b * (x * x + z * z), byz - ax,   //
      bxz - ay, byz + ax, T(1) - b * (x * x + y * y);
  return R;
}

// The principal rotation vector (θ ≤ π) of the rotation Exp(w).
template <typename T>
Vector3<T> PrincipalRotationVector(const Vector3<T>& w);

}  // namespace internal

namespace so3 {

// ω̂: the skew matrix with ω̂ v = ω × v.
template <typename Derived>
Matrix3<typename Derived::Scalar> Hat(const Eigen::MatrixBase<Derived>& w) {
  EIGEN_STATIC_ASSERT_VECTOR_SPECIFIC_SIZE(Derived, 3);
  using T = typename Derived::Scalar;
  Matrix3<T> W;
  W << T(0), -w(2), w(1),  //
      w(2), T(0), -w(0),   //
      -w(1), w(0), T(0);
  return W;
}

// The inverse of Hat, applied to the skew-symmetric part of W.
template <typename Derived>
Vector3<typename Derived::Scalar> Vee(const Eigen::MatrixBase<Derived>& W) {
  EIGEN_STATIC_ASSERT_MATRIX_SPECIFIC_SIZE(Derived, 3, 3);
  using T = typename Derived::Scalar;
  return Vector3<T>(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1)) *
         T(0.5);
}

// q/‖q‖ with its sign kept; the zero quaternion maps to the identity. A
// double quaternion that is unit to rounding is returned bit for bit, so
// normalising is idempotent and files round-trip exactly. Jets are always
// divided by their norm, which keeps the derivative of q/‖q‖ (zero along q).
template <typename T>
Eigen::Quaternion<T> UnitQuaternion(const Eigen::Quaternion<T>& q) {
  // Divide by the largest coordinate first so that the norm cannot overflow.
  using std::abs;
  T m = T(0);
  for (int k = 0; k < 4; ++k)
    if (abs(q.coeffs()(k)) > m) m = abs(q.coeffs()(k));
  if (!(m > T(0))) return Eigen::Quaternion<T>::Identity();
  if constexpr (std::is_floating_point_v<T>) {
    if (abs(q.coeffs().squaredNorm() - T(1)) <= T(1e-15)) return q;
  }
  using std::sqrt;
  const Eigen::Matrix<T, 4, 1> c = q.coeffs() / m;
  return Eigen::Quaternion<T>(c * (T(1) / sqrt(c.squaredNorm())));
}

// The unit quaternion q with the same rotation as q/‖q‖ and w ≥ 0; when
// w = 0 the first non-zero vector coordinate is made positive. The zero
// quaternion maps to the identity. Bit-exact like UnitQuaternion (only the
// sign may change).
template <typename T>
Eigen::Quaternion<T> CanonicalQuaternion(const Eigen::Quaternion<T>& q) {
  const Eigen::Quaternion<T> u = UnitQuaternion(q);
  bool negate = u.w() < T(0);
  if (u.w() == T(0)) {
    negate =
        u.x() < T(0) ||
        (u.x() == T(0) && (u.y() < T(0) || (u.y() == T(0) && u.z() < T(0))));
  }
  return negate ? Eigen::Quaternion<T>(-u.coeffs()) : u;
}

// The rotation matrix of q/‖q‖ (identity for the zero quaternion).
template <typename T>
Matrix3<T> MatrixFromQuaternion(const Eigen::Quaternion<T>& q) {
  return CanonicalQuaternion(q).toRotationMatrix();
}

// The canonical unit quaternion of a rotation matrix (largest-pivot method,
// accurate at every angle). A matrix that is not exactly orthogonal is
// projected to a nearby rotation by the normalisation.
template <typename Derived>
Eigen::Quaternion<typename Derived::Scalar> QuaternionFromMatrix(
    const Eigen::MatrixBase<Derived>& R) {
  EIGEN_STATIC_ASSERT_MATRIX_SPECIFIC_SIZE(Derived, 3, 3);
  using T = typename Derived::Scalar;
  const Matrix3<T> M = R;
  return CanonicalQuaternion(Eigen::Quaternion<T>(M));
}

// The rotation nearest to M in the Frobenius norm, U diag(1, 1, det(UVᵀ)) Vᵀ
// for the SVD M = U Σ Vᵀ (the projection of a relaxed rotation to SO(3)).
inline Matrix3<double> NearestRotation(const Matrix3<double>& M) {
  const Eigen::JacobiSVD<Matrix3<double>> svd(
      M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Matrix3<double> sign = Matrix3<double>::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0)
    sign(2, 2) = -1;
  return svd.matrixU() * sign * svd.matrixV().transpose();
}

// Exp(ω) = I + (sin θ/θ) ω̂ + ((1 − cos θ)/θ²) ω̂² (Rodrigues).
template <typename Derived>
Matrix3<typename Derived::Scalar> Exp(const Eigen::MatrixBase<Derived>& w) {
  EIGEN_STATIC_ASSERT_VECTOR_SPECIFIC_SIZE(Derived, 3);
  using T = typename Derived::Scalar;
  const Vector3<T> omega = w;
  const T theta2 = omega.squaredNorm();
  if (!(theta2 < T(internal::kLargeAngleThetaSquared))) {
    T theta;
    Vector3<T> axis;
    internal::LargeAngleAxis(omega, &theta, &axis);
    using std::cos;
    using std::sin;
    return internal::IdentityPlusHatSeries(axis, T(sin(theta)),
                                           T(T(1) - cos(theta)));
  }
  return internal::IdentityPlusHatSeries(
      omega, internal::SinOverTheta(theta2),
      internal::OneMinusCosOverTheta2(theta2));
}

// The unit quaternion [sin(θ/2) ω/θ, cos(θ/2)] of Exp(ω) (w ≥ 0 for θ ≤ π).
template <typename Derived>
Eigen::Quaternion<typename Derived::Scalar> ExpQuaternion(
    const Eigen::MatrixBase<Derived>& w) {
  EIGEN_STATIC_ASSERT_VECTOR_SPECIFIC_SIZE(Derived, 3);
  using T = typename Derived::Scalar;
  const Vector3<T> omega = w;
  const T theta2 = omega.squaredNorm();
  if (!(theta2 < T(internal::kLargeAngleThetaSquared))) {
    T theta;
    Vector3<T> axis;
    internal::LargeAngleAxis(omega, &theta, &axis);
    using std::cos;
    using std::sin;
    const T s = sin(theta / T(2));
    return Eigen::Quaternion<T>(cos(theta / T(2)), s * axis(0), s * axis(1),
                                s * axis(2));
  }
  const T s = internal::HalfSinOverTheta(theta2);
  return Eigen::Quaternion<T>(internal::CosHalfTheta(theta2), s * omega(0),
                              s * omega(1), s * omega(2));
}

// The principal rotation vector of q (normalised internally): θ ∈ [0, π],
// θ = 2 atan2(‖vec q‖, |w|). At θ = π exactly both ±ω are logarithms; the
// sign returned is that of vec(q) after making w ≥ 0 (for w = 0, of vec(q) as
// given).
template <typename T>
Vector3<T> LogQuaternion(const Eigen::Quaternion<T>& quaternion) {
  // Scale to a unit-size largest coordinate so that squares cannot overflow
  // or underflow; the logarithm does not depend on the norm of q.
  using std::abs;
  T m = abs(quaternion.w());
  for (int k = 0; k < 3; ++k)
    if (abs(quaternion.vec()(k)) > m) m = abs(quaternion.vec()(k));
  if (!(m > T(0))) return Vector3<T>::Zero();
  Vector3<T> v = quaternion.vec() / m;
  T w = quaternion.w() / m;
  if (w < T(0)) {
    v = -v;
    w = -w;
  }
  const T n2 = v.squaredNorm();
  const T w2 = w * w;
  if (n2 < T(1e-6) * w2) {
    // 2 atan(x)/x / w with x = n/w, x² < 1e-6: four terms reach 1e-24.
    const T x2 = n2 / w2;
    const T k = T(2) / w *
                (T(1) + x2 * (T(-1.0 / 3.0) +
                              x2 * (T(1.0 / 5.0) + x2 * T(-1.0 / 7.0))));
    return k * v;
  }
  using std::atan2;
  using std::sqrt;
  const T n = sqrt(n2);
  return (T(2) * atan2(n, w) / n) * v;
}

// The principal rotation vector of R, θ ∈ [0, π]. Computed through the
// quaternion (never arccos of the trace), so it keeps full accuracy near 0
// and π.
template <typename Derived>
Vector3<typename Derived::Scalar> Log(const Eigen::MatrixBase<Derived>& R) {
  EIGEN_STATIC_ASSERT_MATRIX_SPECIFIC_SIZE(Derived, 3, 3);
  using T = typename Derived::Scalar;
  const Matrix3<T> M = R;
  return LogQuaternion(Eigen::Quaternion<T>(M));
}

// Jl(ω) = I + ((1 − cos θ)/θ²) ω̂ + ((θ − sin θ)/θ³) ω̂².
// It is also the V of the SE(3) exponential: Exp([v; ω]) has translation Jl(ω)
// v.
template <typename Derived>
Matrix3<typename Derived::Scalar> LeftJacobian(
    const Eigen::MatrixBase<Derived>& w) {
  EIGEN_STATIC_ASSERT_VECTOR_SPECIFIC_SIZE(Derived, 3);
  using T = typename Derived::Scalar;
  const Vector3<T> omega = w;
  const T theta2 = omega.squaredNorm();
  if (!(theta2 < T(internal::kLargeAngleThetaSquared))) {
    T theta;
    Vector3<T> axis;
    internal::LargeAngleAxis(omega, &theta, &axis);
    using std::cos;
    using std::sin;
    return internal::IdentityPlusHatSeries(
        axis, T((T(1) - cos(theta)) / theta), T(T(1) - sin(theta) / theta));
  }
  return internal::IdentityPlusHatSeries(
      omega, internal::OneMinusCosOverTheta2(theta2),
      internal::ThetaMinusSinOverTheta3(theta2));
}

// Jr(ω) = Jl(−ω) = I − ((1 − cos θ)/θ²) ω̂ + ((θ − sin θ)/θ³) ω̂².
template <typename Derived>
Matrix3<typename Derived::Scalar> RightJacobian(
    const Eigen::MatrixBase<Derived>& w) {
  EIGEN_STATIC_ASSERT_VECTOR_SPECIFIC_SIZE(Derived, 3);
  using T = typename Derived::Scalar;
  const Vector3<T> omega = w;
  return LeftJacobian(Vector3<T>(-omega));
}

// Jl(ω)⁻¹ = I − ½ ω̂ + ((1 − (θ/2)cot(θ/2))/θ²) ω̂², the inverse of Jl(ω)
// for θ < 2π (Jl is singular at θ = 2π). For θ ≥ 2π − 1e-3 it is evaluated at
// the principal rotation vector of the same rotation instead, so that it stays
// finite; the inverse Jacobian of a Log output (θ ≤ π) is always exact.
template <typename Derived>
Matrix3<typename Derived::Scalar> LeftJacobianInverse(
    const Eigen::MatrixBase<Derived>& w) {
  EIGEN_STATIC_ASSERT_VECTOR_SPECIFIC_SIZE(Derived, 3);
  using T = typename Derived::Scalar;
  const Vector3<T> omega = w;
  const T theta2 = omega.squaredNorm();
  if (!(theta2 < T(internal::kInverseJacobianWrapThetaSquared))) {
    return LeftJacobianInverse(internal::PrincipalRotationVector(omega));
  }
  return internal::IdentityPlusHatSeries(
      omega, T(-0.5), internal::InverseJacobianCoefficient(theta2));
}

// Jr(ω)⁻¹ = Jl(−ω)⁻¹ = I + ½ ω̂ + ((1 − (θ/2)cot(θ/2))/θ²) ω̂² (same range
// as LeftJacobianInverse).
template <typename Derived>
Matrix3<typename Derived::Scalar> RightJacobianInverse(
    const Eigen::MatrixBase<Derived>& w) {
  EIGEN_STATIC_ASSERT_VECTOR_SPECIFIC_SIZE(Derived, 3);
  using T = typename Derived::Scalar;
  const Vector3<T> omega = w;
  return LeftJacobianInverse(Vector3<T>(-omega));
}

// Derivatives of a unit quaternion q (storage x, y, z, w) under rotation
// perturbations, at ω = 0, and their left inverses, which map a change dq
// to the perturbation ω (exact for dq tangent to the unit sphere, zero
// along q itself):
// clang-format off
//   QuaternionRightPlusJacobian(q)  = ∂(q ⊗ Exp(ω))/∂ω = ½ [q_w I + q̂_v; −q_vᵀ]   (4×3)
//   QuaternionLeftPlusJacobian(q)   = ∂(Exp(ω) ⊗ q)/∂ω = ½ [q_w I − q̂_v; −q_vᵀ]   (4×3)
//   QuaternionRightMinusJacobian(q) = 2 [q_w I − q̂_v, −q_v],  ω = 2 vec(q⁻¹ ⊗ dq)  (3×4)
//   QuaternionLeftMinusJacobian(q)  = 2 [q_w I + q̂_v, −q_v],  ω = 2 vec(dq ⊗ q⁻¹)  (3×4)
// clang-format on
template <typename T>
Eigen::Matrix<T, 4, 3> QuaternionRightPlusJacobian(
    const Eigen::Quaternion<T>& q) {
  Eigen::Matrix<T, 4, 3> J;
  J.template topRows<3>() =
      T(0.5) * (q.w() * Matrix3<T>::Identity() + Hat(q.vec()));
  J.row(3) = T(-0.5) * q.vec().transpose();
  return J;
}
template <typename T>
Eigen::Matrix<T, 4, 3> QuaternionLeftPlusJacobian(
    const Eigen::Quaternion<T>& q) {
  Eigen::Matrix<T, 4, 3> J;
  J.template topRows<3>() =
      T(0.5) * (q.w() * Matrix3<T>::Identity() - Hat(q.vec()));
  J.row(3) = T(-0.5) * q.vec().transpose();
  return J;
}
template <typename T>
Eigen::Matrix<T, 3, 4> QuaternionRightMinusJacobian(
    const Eigen::Quaternion<T>& q) {
  Eigen::Matrix<T, 3, 4> J;
  J.template leftCols<3>() =
      T(2) * (q.w() * Matrix3<T>::Identity() - Hat(q.vec()));
  J.col(3) = T(-2) * q.vec();
  return J;
}
template <typename T>
Eigen::Matrix<T, 3, 4> QuaternionLeftMinusJacobian(
    const Eigen::Quaternion<T>& q) {
  Eigen::Matrix<T, 3, 4> J;
  J.template leftCols<3>() =
      T(2) * (q.w() * Matrix3<T>::Identity() + Hat(q.vec()));
  J.col(3) = T(-2) * q.vec();
  return J;
}

}  // namespace so3

namespace internal {
template <typename T>
Vector3<T> PrincipalRotationVector(const Vector3<T>& w) {
  return so3::LogQuaternion(so3::ExpQuaternion(w));
}
}  // namespace internal
}  // namespace liegraph

#endif  // LIEGRAPH_MANIFOLD_SO3_H_
