// The residuals of the planar objectives (planar.h) as templated functors
// on two 3-double pose blocks [x y θ]: the definitions the analytic planar
// costs are tested against, and what ceres::AutoDiffCostFunction
// differentiates.
#ifndef LIEGRAPH_SOLVER_INTERNAL_PLANAR_RESIDUALS_H_
#define LIEGRAPH_SOLVER_INTERNAL_PLANAR_RESIDUALS_H_

#include <Eigen/Core>

#include "liegraph/manifold/se2.h"

namespace liegraph {

// E = Z⁻¹ g_i⁻¹ g_j.
template <typename T>
SE2<T> PlanarEdgeError(const SE2d& measurement_inverse, const T* pose_i,
                       const T* pose_j) {
  return measurement_inverse.cast<T>() *
         (SE2<T>::FromArray(pose_i).Inverse() * SE2<T>::FromArray(pose_j));
}

// r = L Log_SE2(E).
struct Se2LogResidual {
  SE2d measurement_inverse;
  Eigen::Matrix3d sqrt_information;
  template <typename T>
  bool operator()(const T* pose_i, const T* pose_j, T* residual) const {
    const Vector3<T> e =
        se2::Log(PlanarEdgeError(measurement_inverse, pose_i, pose_j));
    Eigen::Map<Vector3<T>> r(residual);
    r = sqrt_information.cast<T>() * e;
    return true;
  }
};

// r = L [t(E); θ(E)]: g2o's EdgeSE2 error.
struct PlanarG2oResidual {
  SE2d measurement_inverse;
  Eigen::Matrix3d sqrt_information;
  template <typename T>
  bool operator()(const T* pose_i, const T* pose_j, T* residual) const {
    const SE2<T> E = PlanarEdgeError(measurement_inverse, pose_i, pose_j);
    const Vector3<T> e(E.translation()(0), E.translation()(1), E.angle());
    Eigen::Map<Vector3<T>> r(residual);
    r = sqrt_information.cast<T>() * e;
    return true;
  }
};

// r = [√τ (t_j − t_i − R_i t̃); √κ vec(R_j − R_i R̃)] (vec column by column).
struct PlanarChordalResidual {
  SE2d measurement;
  double sqrt_kappa = 1.0;
  double sqrt_tau = 1.0;
  template <typename T>
  bool operator()(const T* pose_i, const T* pose_j, T* residual) const {
    const SE2<T> gi = SE2<T>::FromArray(pose_i), gj = SE2<T>::FromArray(pose_j);
    const Matrix2<T> Ri = gi.RotationMatrix();
    Eigen::Map<Vector2<T>> rt(residual);
    rt = T(sqrt_tau) * (gj.translation() - gi.translation() -
                        Ri * measurement.translation().cast<T>());
    Eigen::Map<Matrix2<T>> rR(residual + 2);  // column-major
    rR = T(sqrt_kappa) *
         (gj.RotationMatrix() - Ri * measurement.RotationMatrix().cast<T>());
    return true;
  }
};

}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_INTERNAL_PLANAR_RESIDUALS_H_
