// Velocities of a moving frame as twists (docs/math.md, "Velocities", which
// restates eqs. 72–81 of the seminar note the project started from): body
// and spatial twists of a trajectory g(t), and the change of observer
// ξ' = Ad_g ξ.
//
// For a trajectory g(t) with derivative ġ (4×4):
//   spatial twist  V̂ˢ = ġ g⁻¹   (in the coordinates of the frame g maps
//                                into: the world's when g = T_world_body),
//   body twist     V̂ᵇ = g⁻¹ ġ   (in the moving frame's coordinates),
// and Vˢ = Ad_g Vᵇ. Twists are [v; ω].
#ifndef LIEGRAPH_MANIFOLD_TWIST_H_
#define LIEGRAPH_MANIFOLD_TWIST_H_

#include "liegraph/manifold/se3.h"

namespace liegraph {

// Vee(ġ g⁻¹).
template <typename T>
Vector6<T> SpatialVelocity(const SE3<T>& g, const Matrix4<T>& g_dot) {
  return se3::Vee(Matrix4<T>(g_dot * g.Inverse().Matrix()));
}

// Vee(g⁻¹ ġ).
template <typename T>
Vector6<T> BodyVelocity(const SE3<T>& g, const Matrix4<T>& g_dot) {
  return se3::Vee(Matrix4<T>(g.Inverse().Matrix() * g_dot));
}

// The same twist seen by an observer displaced by g: Vee(g ξ̂ g⁻¹) = Ad_g ξ
// (docs/math.md, "Velocities").
template <typename T>
Vector6<T> ChangeObserver(const SE3<T>& g, const Vector6<T>& xi) {
  return se3::Adjoint(g) * xi;
}

// The constant body twist that moves g0 to g1 in time dt:
// g1 = g0 Exp(dt · ξ), ξ = Log(g0⁻¹ g1) / dt.
template <typename T>
Vector6<T> BodyVelocityBetween(const SE3<T>& g0, const SE3<T>& g1,
                               const T& dt) {
  return se3::Log(g0.Inverse() * g1) / dt;
}

}  // namespace liegraph

#endif  // LIEGRAPH_MANIFOLD_TWIST_H_
