// SE(2): the planar pose type (angle + translation) and, in namespace se2,
// the twist maps: Hat/Vee, Exp/Log, Adjoint, the small adjoint ad, the left
// and right Jacobians with their inverses, and geodesic interpolation. The
// planar twin of se3.h, with the same conventions (docs/math.md, "Planar
// poses"):
// - A twist is ξ = [v; ω] with v ∈ R² (linear part first), and
//   ξ̂ = [ωĴ v; 0 0], Ĵ = [0 −1; 1 0].
// - A pose g = (R(θ), t) acts on points as R X + t. Stored as [x y θ]
//   (g2o's VERTEX_SE2 order), θ in (−π, π].
// - Right Jacobian: Exp(ξ + δ) ≈ Exp(ξ) Exp(Jr(ξ) δ); left:
//   Exp(ξ + δ) ≈ Exp(Jl(ξ) δ) Exp(ξ).
// - Ad_g = [R  −Ĵt; 0  1] on [v; ω], so that g Exp(ξ) g⁻¹ = Exp(Ad_g ξ).
// The coefficients come from series.h, so every map is accurate and
// Jet-safe at θ = 0 and near it; Log and the inverse Jacobians are finite
// up to and at |θ| = π (their singularity is at 2π).
#ifndef LIEGRAPH_MANIFOLD_SE2_H_
#define LIEGRAPH_MANIFOLD_SE2_H_

#include <Eigen/Core>

#include "liegraph/manifold/series.h"
#include "liegraph/manifold/so2.h"

namespace liegraph {

// A planar rigid motion g = (R(θ), t), θ kept in (−π, π].
template <typename T>
class SE2 {
 public:
  using Scalar = T;
  static constexpr int kDimension = 2;        // of the space it moves
  static constexpr int kDof = 3;              // tangent [v; ω]
  static constexpr int kTranslationSize = 2;  // the first 2 of the kDof
  static constexpr int kRotationDof = 1;      // the last one

  // The identity.
  SE2() : angle_(T(0)), translation_(Vector2<T>::Zero()) {}
  // The angle is normalised to (−π, π].
  SE2(const T& angle, const Vector2<T>& t)
      : angle_(so2::NormalizeAngle(angle)), translation_(t) {}
  // From a rotation matrix (its angle read by so2::Log).
  SE2(const Matrix2<T>& R, const Vector2<T>& t)
      : angle_(so2::NormalizeAngle(so2::Log(R))), translation_(t) {}

  // From [x y θ].
  static SE2 FromArray(const T* xytheta) {
    return SE2(xytheta[2], Vector2<T>(xytheta[0], xytheta[1]));
  }
  // From the 3×3 homogeneous matrix [R t; 0 1] (the last row is ignored).
  static SE2 FromMatrix(const Matrix3<T>& m) {
    return SE2(Matrix2<T>(m.template topLeftCorner<2, 2>()),
               Vector2<T>(m.template topRightCorner<2, 1>()));
  }
  // Writes [x y θ].
  void ToArray(T* xytheta) const {
    xytheta[0] = translation_(0);
    xytheta[1] = translation_(1);
    xytheta[2] = angle_;
  }

  const T& angle() const { return angle_; }
  const Vector2<T>& translation() const { return translation_; }
  Matrix2<T> RotationMatrix() const { return so2::Exp(angle_); }

  bool IsFinite() const {
    using std::isfinite;
    return isfinite(angle_) && translation_.allFinite();
  }

  Matrix3<T> Matrix() const {
    Matrix3<T> m = Matrix3<T>::Identity();
    m.template topLeftCorner<2, 2>() = RotationMatrix();
    m.template topRightCorner<2, 1>() = translation_;
    return m;
  }

  // g₁g₂ = (θ₁ + θ₂, R₁t₂ + t₁).
  SE2 operator*(const SE2& other) const {
    return SE2(
        angle_ + other.angle_,
        Vector2<T>(RotationMatrix() * other.translation_ + translation_));
  }
  // g⁻¹ = (−θ, −Rᵀt).
  SE2 Inverse() const {
    return SE2(-angle_,
               Vector2<T>(-(RotationMatrix().transpose() * translation_)));
  }
  Vector2<T> TransformPoint(const Vector2<T>& point) const {
    return RotationMatrix() * point + translation_;
  }
  Vector2<T> RotateVector(const Vector2<T>& vector) const {
    return RotationMatrix() * vector;
  }
  // The same pose (its angle is always normalised): for symmetry with SE3.
  SE2 Normalized() const { return *this; }

  template <typename U>
  SE2<U> cast() const {
    return SE2<U>(U(angle_), translation_.template cast<U>());
  }

 private:
  T angle_;
  Vector2<T> translation_;
};

using SE2d = SE2<double>;

namespace se2 {

// ξ̂ = [ωĴ v; 0 0] for ξ = [v; ω].
template <typename Derived>
Matrix3<typename Derived::Scalar> Hat(const Eigen::MatrixBase<Derived>& xi) {
  using T = typename Derived::Scalar;
  Matrix3<T> X = Matrix3<T>::Zero();
  X.template topLeftCorner<2, 2>() = so2::Hat(T(xi(2)));
  X(0, 2) = xi(0);
  X(1, 2) = xi(1);
  return X;
}

// [v; ω] from a matrix of the form ξ̂.
template <typename Derived>
Vector3<typename Derived::Scalar> Vee(const Eigen::MatrixBase<Derived>& X) {
  using T = typename Derived::Scalar;
  return Vector3<T>(X(0, 2), X(1, 2),
                    so2::Vee(Matrix2<T>(X.template topLeftCorner<2, 2>())));
}

// V(ω) = (sin ω/ω) I + ((1 − cos ω)/ω) Ĵ: t = V(ω) v in Exp.
template <typename T>
Matrix2<T> TranslationCoupling(const T& omega) {
  const T theta2 = omega * omega;
  const T a = internal::SinOverTheta(theta2);
  const T b = omega * internal::OneMinusCosOverTheta2(theta2);
  Matrix2<T> V;
  V << a, -b, b, a;
  return V;
}

// V(ω)⁻¹ = (ω/2) cot(ω/2) I − (ω/2) Ĵ, finite for |ω| < 2π (at ω = π:
// −(π/2) Ĵ).
template <typename T>
Matrix2<T> TranslationCouplingInverse(const T& omega) {
  const T theta2 = omega * omega;
  // (ω/2) cot(ω/2) = 1 − ω² · (1 − (ω/2)cot(ω/2))/ω².
  const T a = T(1) - theta2 * internal::InverseJacobianCoefficient(theta2);
  const T b = omega / T(2);
  Matrix2<T> V;
  V << a, b, -b, a;
  return V;
}

// Exp([v; ω]) = (R(ω), V(ω) v).
template <typename Derived>
SE2<typename Derived::Scalar> Exp(const Eigen::MatrixBase<Derived>& xi) {
  using T = typename Derived::Scalar;
  const T omega = xi(2);
  return SE2<T>(
      omega, Vector2<T>(TranslationCoupling(omega) * Vector2<T>(xi(0), xi(1))));
}

// Log(g) = [V(θ)⁻¹ t; θ], θ in (−π, π].
template <typename T>
Vector3<T> Log(const SE2<T>& g) {
  const Vector2<T> v = TranslationCouplingInverse(g.angle()) * g.translation();
  return Vector3<T>(v(0), v(1), g.angle());
}

// Ad_g = [R  −Ĵt; 0  1], i.e. [R  (t_y, −t_x)ᵀ; 0  1].
template <typename T>
Matrix3<T> Adjoint(const SE2<T>& g) {
  Matrix3<T> A = Matrix3<T>::Identity();
  A.template topLeftCorner<2, 2>() = g.RotationMatrix();
  A(0, 2) = g.translation()(1);
  A(1, 2) = -g.translation()(0);
  return A;
}

// ad_ξ = [ωĴ  −Ĵv; 0  0]: ad_ξ η is the twist of the commutator [ξ̂, η̂].
template <typename Derived>
Matrix3<typename Derived::Scalar> SmallAdjoint(
    const Eigen::MatrixBase<Derived>& xi) {
  using T = typename Derived::Scalar;
  Matrix3<T> A = Matrix3<T>::Zero();
  A.template topLeftCorner<2, 2>() = so2::Hat(T(xi(2)));
  A(0, 2) = xi(1);
  A(1, 2) = -xi(0);
  return A;
}

namespace internal {
// The translation column of Jl([v; ω]): p v − q Ĵ v with
// p = (ω − sin ω)/ω², q = (1 − cos ω)/ω². Jr([v; ω]) = Jl([−v; −ω]) has
// p v + q Ĵ v (p is odd in ω, q even).
template <typename T>
Vector2<T> JacobianColumn(const T& p, const T& q, const Vector2<T>& v) {
  return Vector2<T>(p * v(0) + q * v(1), p * v(1) - q * v(0));
}
template <typename T>
void JacobianCoefficients(const T& omega, T* p, T* q) {
  const T theta2 = omega * omega;
  *p = omega * liegraph::internal::ThetaMinusSinOverTheta3(theta2);
  *q = liegraph::internal::OneMinusCosOverTheta2(theta2);
}
}  // namespace internal

// Jl(ξ) = Σ ad_ξᵏ/(k+1)! = [V(ω)  p v − q Ĵv; 0  1].
template <typename Derived>
Matrix3<typename Derived::Scalar> LeftJacobian(
    const Eigen::MatrixBase<Derived>& xi) {
  using T = typename Derived::Scalar;
  const T omega = xi(2);
  T p, q;
  internal::JacobianCoefficients(omega, &p, &q);
  Matrix3<T> J = Matrix3<T>::Identity();
  J.template topLeftCorner<2, 2>() = TranslationCoupling(omega);
  J.template topRightCorner<2, 1>() =
      internal::JacobianColumn(p, q, Vector2<T>(xi(0), xi(1)));
  return J;
}

// Jr(ξ) = Jl(−ξ) = [V(ω)ᵀ  p v + q Ĵv; 0  1].
template <typename Derived>
Matrix3<typename Derived::Scalar> RightJacobian(
    const Eigen::MatrixBase<Derived>& xi) {
  using T = typename Derived::Scalar;
  return LeftJacobian(Vector3<T>(-xi));
}

// Jl(ξ)⁻¹ = [V⁻¹  −V⁻¹ c; 0  1] with c Jl's translation column.
template <typename Derived>
Matrix3<typename Derived::Scalar> LeftJacobianInverse(
    const Eigen::MatrixBase<Derived>& xi) {
  using T = typename Derived::Scalar;
  const T omega = xi(2);
  T p, q;
  internal::JacobianCoefficients(omega, &p, &q);
  const Matrix2<T> V_inverse = TranslationCouplingInverse(omega);
  Matrix3<T> J = Matrix3<T>::Identity();
  J.template topLeftCorner<2, 2>() = V_inverse;
  J.template topRightCorner<2, 1>() =
      -(V_inverse * internal::JacobianColumn(p, q, Vector2<T>(xi(0), xi(1))));
  return J;
}

// Jr(ξ)⁻¹ = Jl(−ξ)⁻¹.
template <typename Derived>
Matrix3<typename Derived::Scalar> RightJacobianInverse(
    const Eigen::MatrixBase<Derived>& xi) {
  using T = typename Derived::Scalar;
  return LeftJacobianInverse(Vector3<T>(-xi));
}

// Log(g), and Jr(Log g)⁻¹ in *right_jacobian_inverse: the derivative of
// Log(g Exp(δ)) at δ = 0.
template <typename T>
Vector3<T> Log(const SE2<T>& g, Matrix3<T>* right_jacobian_inverse) {
  const Vector3<T> xi = Log(g);
  *right_jacobian_inverse = RightJacobianInverse(xi);
  return xi;
}

// g0 Exp(s Log(g0⁻¹ g1)): s = 0 gives g0, s = 1 gives g1.
template <typename T>
SE2<T> Interpolate(const SE2<T>& g0, const SE2<T>& g1, const T& s) {
  return g0 * Exp(Vector3<T>(s * Log(SE2<T>(g0.Inverse() * g1))));
}

}  // namespace se2
}  // namespace liegraph

#endif  // LIEGRAPH_MANIFOLD_SE2_H_
