// ceres::Manifold adapters for Lie groups in exponential coordinates, with
// analytic Jacobians: one template, LieGroupManifold<Group, side>, over what
// LieGroupStorage<Group> says about how an element is stored.
//
//   kRight:  Plus(x, δ) = x · Exp(δ),   Minus(y, x) = Log(x⁻¹ y)
//   kLeft:   Plus(x, δ) = Exp(δ) · x,   Minus(y, x) = Log(y x⁻¹)
//
// Groups:
//   SE3d                [tx ty tz qx qy qz qw] (7), tangent ξ = [v; ω] (6)
//   Eigen::Quaterniond  [qx qy qz qw] (4), tangent ω (3): SO(3)
//   SE2d                [x y θ] (3), tangent ξ = [v; ω] (3): planar poses
// Tangent rotations are full angles (ω, not ω/2). Plus keeps the sign of the
// stored quaternion: of the two quaternions ±q of the result it writes the
// one nearer to x's, so that a small step is a small change of the stored
// numbers. Ceres measures the gradient (‖x − Plus(x, −g)‖∞) and the step in
// those numbers; a Plus that canonicalised to w ≥ 0 would make both jump by
// ~2 at every rotation near a half-turn. Poses leave the library canonical
// (w ≥ 0): SE3d's constructors see to that.
//
// A stored angle θ is not wrapped by Plus either: of the angles θ + 2πk of
// the result it writes the one nearest to x's, for the same reason.
//
// The pose parametrizations built from these (SE(3) right and left, SO(3)×R³
// with ceres::ProductManifold, Ceres' quaternion baseline) are chosen in
// solver/parametrization.h.
#ifndef LIEGRAPH_MANIFOLD_CERES_MANIFOLDS_H_
#define LIEGRAPH_MANIFOLD_CERES_MANIFOLDS_H_

#include <ceres/manifold.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "liegraph/manifold/se2.h"
#include "liegraph/manifold/se3.h"

namespace liegraph {

enum class Perturbation { kRight, kLeft };

// What LieGroupManifold needs of a group, specialised per group:
//   kAmbientSize, kTangentSize, Tangent
//   Load(x)              the element stored at x (any sign, any norm)
//   Exp(δ), Log(g), Inverse(g), and g * h
//   StoreLike(g, x, out) writes g, its quaternion signed like x's
//   PlusJacobian(side, x, J), MinusJacobian(side, x, J)
//                        ∂(stored numbers of x ⊕ δ)/∂δ at δ = 0 (row-major
//                        ambient × tangent) and ∂(y ⊖ x)/∂y at y = x
//                        (tangent × ambient), at the stored numbers of x
template <typename Group>
struct LieGroupStorage;

template <>
struct LieGroupStorage<SE3d> {
  static constexpr int kAmbientSize = 7;
  static constexpr int kTangentSize = 6;
  using Tangent = Vector6<double>;
  static SE3d Load(const double* x) { return SE3d::FromArray(x); }
  static SE3d Exp(const Tangent& delta) { return se3::Exp(delta); }
  static Tangent Log(const SE3d& g) { return se3::Log(g); }
  static SE3d Inverse(const SE3d& g) { return g.Inverse(); }
  static void StoreLike(const SE3d& g, const double* like, double* out);
  static void PlusJacobian(Perturbation side, const double* x, double* J);
  static void MinusJacobian(Perturbation side, const double* x, double* J);
};

template <>
struct LieGroupStorage<Eigen::Quaterniond> {
  static constexpr int kAmbientSize = 4;
  static constexpr int kTangentSize = 3;
  using Tangent = Eigen::Vector3d;
  static Eigen::Quaterniond Load(const double* x);
  static Eigen::Quaterniond Exp(const Tangent& delta) {
    return so3::ExpQuaternion(delta);
  }
  static Tangent Log(const Eigen::Quaterniond& q) {
    return so3::LogQuaternion(q);
  }
  static Eigen::Quaterniond Inverse(const Eigen::Quaterniond& q) {
    return q.conjugate();
  }
  static void StoreLike(const Eigen::Quaterniond& q, const double* like,
                        double* out);
  static void PlusJacobian(Perturbation side, const double* x, double* J);
  static void MinusJacobian(Perturbation side, const double* x, double* J);
};

template <>
struct LieGroupStorage<SE2d> {
  static constexpr int kAmbientSize = 3;
  static constexpr int kTangentSize = 3;
  using Tangent = Eigen::Vector3d;
  static SE2d Load(const double* x) { return SE2d::FromArray(x); }
  static SE2d Exp(const Tangent& delta) { return se2::Exp(delta); }
  static Tangent Log(const SE2d& g) { return se2::Log(g); }
  static SE2d Inverse(const SE2d& g) { return g.Inverse(); }
  static void StoreLike(const SE2d& g, const double* like, double* out);
  static void PlusJacobian(Perturbation side, const double* x, double* J);
  static void MinusJacobian(Perturbation side, const double* x, double* J);
};

template <typename Group, Perturbation kSide = Perturbation::kRight>
class LieGroupManifold final : public ceres::Manifold {
 public:
  using Storage = LieGroupStorage<Group>;
  using Tangent = typename Storage::Tangent;

  int AmbientSize() const override { return Storage::kAmbientSize; }
  int TangentSize() const override { return Storage::kTangentSize; }

  bool Plus(const double* x, const double* delta,
            double* x_plus_delta) const override {
    const Group g = Storage::Load(x);
    const Group step = Storage::Exp(Eigen::Map<const Tangent>(delta));
    Storage::StoreLike(kSide == Perturbation::kRight ? g * step : step * g, x,
                       x_plus_delta);
    return true;
  }
  bool PlusJacobian(const double* x, double* jacobian) const override {
    Storage::PlusJacobian(kSide, x, jacobian);
    return true;
  }
  bool Minus(const double* y, const double* x,
             double* y_minus_x) const override {
    const Group base = Storage::Load(x), other = Storage::Load(y);
    Eigen::Map<Tangent> out(y_minus_x);
    out = Storage::Log(kSide == Perturbation::kRight
                           ? Group(Storage::Inverse(base) * other)
                           : Group(other * Storage::Inverse(base)));
    return true;
  }
  bool MinusJacobian(const double* x, double* jacobian) const override {
    Storage::MinusJacobian(kSide, x, jacobian);
    return true;
  }
};

// The planar baseline a Ceres user writes (Ceres' pose_graph_2d example):
// [x y θ] moved as R² × an angle, Plus(x, δ) = [x + δx, y + δy,
// θ + δθ wrapped to (−π, π]], Minus the difference with its angle wrapped;
// both Jacobians are the identity. Unlike SE2Manifold it moves the
// translation in the world frame, not the pose's own.
class PlanarAngleManifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 3; }
  int TangentSize() const override { return 3; }
  bool Plus(const double* x, const double* delta,
            double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x,
             double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

using SE3Manifold = LieGroupManifold<SE3d, Perturbation::kRight>;
using SE3LeftManifold = LieGroupManifold<SE3d, Perturbation::kLeft>;
using SE2Manifold = LieGroupManifold<SE2d, Perturbation::kRight>;
using SE2LeftManifold = LieGroupManifold<SE2d, Perturbation::kLeft>;
using SO3Manifold = LieGroupManifold<Eigen::Quaterniond, Perturbation::kRight>;

}  // namespace liegraph

#endif  // LIEGRAPH_MANIFOLD_CERES_MANIFOLDS_H_
