// SO(2) in exponential coordinates: a planar rotation by the angle θ, its
// matrix R(θ) = [cos θ  −sin θ; sin θ  cos θ], and in namespace so2 the
// maps Hat/Vee (θ ↔ θ Ĵ with Ĵ = [0 −1; 1 0]), Exp/Log and the angle
// normalisation to (−π, π]. SO(2) is commutative, so its left and right
// Jacobians are both 1 and its adjoint is 1; the SE(2) maps (se2.h) are
// where the planar Jacobians live. Every function is templated on the
// scalar and safe for ceres::Jet.
#ifndef LIEGRAPH_MANIFOLD_SO2_H_
#define LIEGRAPH_MANIFOLD_SO2_H_

#include <Eigen/Core>
#include <cmath>

#include "liegraph/manifold/eigen_types.h"

namespace liegraph {

namespace so2 {

inline constexpr double kPi = 3.14159265358979323846;

// θ + 2πk in (−π, π]. A Jet keeps its derivative (the shift is constant).
template <typename T>
T NormalizeAngle(const T& theta) {
  using std::ceil;
  // k = ceil((θ − π) / 2π) puts θ − 2πk in (−π, π], but 2πk is rounded: the
  // result can miss the range by a few ulps of θ (an ulp above −5π gives
  // π + 2e-15), or by more than a turn once those ulps exceed 2π (|θ| ≳ 3e16).
  // Each pass shrinks |r| to at most that rounding error (a factor ≤ 2⁻⁵⁰),
  // so repeating until in range ends within 21 passes from DBL_MAX (in
  // practice at most 3). NaN and ±∞ give NaN.
  T r = theta;
  for (int pass = 0; pass < 32 && !(r <= T(kPi) && r > T(-kPi)); ++pass) {
    const T turns = ceil((r - T(kPi)) / T(2 * kPi));
    r = r - T(2 * kPi) * turns;
  }
  return r;
}

// Ĵ = [0 −1; 1 0], the generator: Hat(θ) = θ Ĵ, and Ĵ v is v turned by a
// quarter turn.
template <typename T>
Matrix2<T> Generator() {
  Matrix2<T> J;
  J << T(0), T(-1), T(1), T(0);
  return J;
}

// θ̂ = [0 −θ; θ 0].
template <typename T>
Matrix2<T> Hat(const T& theta) {
  return theta * Generator<T>();
}

// θ from a matrix of the form [0 −θ; θ 0] (the skew part is read).
template <typename Derived>
typename Derived::Scalar Vee(const Eigen::MatrixBase<Derived>& W) {
  using T = typename Derived::Scalar;
  return (W(1, 0) - W(0, 1)) / T(2);
}

// R(θ).
template <typename T>
Matrix2<T> Exp(const T& theta) {
  using std::cos;
  using std::sin;
  const T c = cos(theta), s = sin(theta);
  Matrix2<T> R;
  R << c, -s, s, c;
  return R;
}

// The angle of R in (−π, π], from its first column (atan2, exact at 0 and
// at π; the matrix need not be exactly orthogonal).
template <typename Derived>
typename Derived::Scalar Log(const Eigen::MatrixBase<Derived>& R) {
  using std::atan2;
  return NormalizeAngle(atan2(R(1, 0), R(0, 0)));
}

}  // namespace so2
}  // namespace liegraph

#endif  // LIEGRAPH_MANIFOLD_SO2_H_
