// The fixed-size Eigen types of the Lie core, templated on the scalar (a
// double or a ceres::Jet).
#ifndef LIEGRAPH_MANIFOLD_EIGEN_TYPES_H_
#define LIEGRAPH_MANIFOLD_EIGEN_TYPES_H_

#include <Eigen/Core>

namespace liegraph {

template <typename T>
using Vector2 = Eigen::Matrix<T, 2, 1>;
template <typename T>
using Matrix2 = Eigen::Matrix<T, 2, 2>;
template <typename T>
using Vector3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Matrix3 = Eigen::Matrix<T, 3, 3>;

}  // namespace liegraph

#endif  // LIEGRAPH_MANIFOLD_EIGEN_TYPES_H_
