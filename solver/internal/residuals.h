// The residual of each objective (see objectives.h) as a templated functor on
// two 7-double pose blocks: the definition that the analytic cost functions
// are validated against, and what ceres::AutoDiffCostFunction differentiates.
#ifndef LIEGRAPH_SOLVER_INTERNAL_RESIDUALS_H_
#define LIEGRAPH_SOLVER_INTERNAL_RESIDUALS_H_

#include <Eigen/Core>
#include <cmath>

#include "liegraph/manifold/se3.h"

namespace liegraph {

// The error motion E = Z⁻¹ g_i⁻¹ g_j of an edge, from the two pose blocks.
template <typename T>
SE3<T> EdgeError(const SE3d& measurement_inverse, const T* pose_i,
                 const T* pose_j) {
  return measurement_inverse.cast<T>() *
         (SE3<T>::FromArray(pose_i).Inverse() * SE3<T>::FromArray(pose_j));
}

// r = L Log_SE3(E).
struct Se3LogResidual {
  SE3d measurement_inverse;
  Matrix6<double> sqrt_information;  // L, upper triangular, over [v; ω]
  template <typename T>
  bool operator()(const T* pose_i, const T* pose_j, T* residual) const {
    const Vector6<T> e =
        se3::Log(EdgeError(measurement_inverse, pose_i, pose_j));
    Eigen::Map<Vector6<T>> r(residual);
    r = sqrt_information.cast<T>() * e;
    return true;
  }
};

// r = L [t(E); Log_SO3(R(E))].
struct So3R3LogResidual {
  SE3d measurement_inverse;
  Matrix6<double> sqrt_information;  // over [t; ω]
  template <typename T>
  bool operator()(const T* pose_i, const T* pose_j, T* residual) const {
    const SE3<T> E = EdgeError(measurement_inverse, pose_i, pose_j);
    Vector6<T> e;
    e << E.translation(), so3::LogQuaternion(E.rotation());
    Eigen::Map<Vector6<T>> r(residual);
    r = sqrt_information.cast<T>() * e;
    return true;
  }
};

// r = L [t(E); vec(q(E))] with w(q(E)) ≥ 0: g2o's EdgeSE3 error.
struct G2oResidual {
  SE3d measurement_inverse;
  Matrix6<double> sqrt_information;  // over [t; vec(q)]
  template <typename T>
  bool operator()(const T* pose_i, const T* pose_j, T* residual) const {
    const SE3<T> E = EdgeError(measurement_inverse, pose_i, pose_j);  // w ≥ 0
    Vector6<T> e;
    e << E.translation(), E.rotation().vec();
    Eigen::Map<Vector6<T>> r(residual);
    r = sqrt_information.cast<T>() * e;
    return true;
  }
};

// r = [√τ (t_j − t_i − R_i t̃); √κ vec(R_j − R_i R̃)] (vec column by column).
struct ChordalResidual {
  SE3d measurement;
  double sqrt_kappa = 1.0;
  double sqrt_tau = 1.0;
  template <typename T>
  bool operator()(const T* pose_i, const T* pose_j, T* residual) const {
    const SE3<T> gi = SE3<T>::FromArray(pose_i), gj = SE3<T>::FromArray(pose_j);
    const Matrix3<T> Ri = gi.RotationMatrix();
    Eigen::Map<Vector3<T>> rt(residual);
    rt = T(sqrt_tau) * (gj.translation() - gi.translation() -
                        Ri * measurement.translation().cast<T>());
    Eigen::Map<Matrix3<T>> rR(residual + 3);  // column-major
    rR = T(sqrt_kappa) *
         (gj.RotationMatrix() - Ri * measurement.RotationMatrix().cast<T>());
    return true;
  }
};

}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_INTERNAL_RESIDUALS_H_
