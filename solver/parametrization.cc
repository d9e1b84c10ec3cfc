// MakePoseManifold: the pose manifolds by parametrization.
#include "liegraph/solver/parametrization.h"

#include <ceres/product_manifold.h>

#include "liegraph/manifold/ceres_manifolds.h"

namespace liegraph {

std::unique_ptr<ceres::Manifold> MakePoseManifold(
    PoseParametrization parametrization) {
  switch (parametrization) {
    case PoseParametrization::kSe3:
      return std::make_unique<SE3Manifold>();
    case PoseParametrization::kSe3Left:
      return std::make_unique<SE3LeftManifold>();
    case PoseParametrization::kSo3xR3:
      return std::make_unique<
          ceres::ProductManifold<ceres::EuclideanManifold<3>, SO3Manifold>>();
    case PoseParametrization::kQuaternion:
      return std::make_unique<ceres::ProductManifold<
          ceres::EuclideanManifold<3>, ceres::EigenQuaternionManifold>>();
    case PoseParametrization::kSe2:
      return std::make_unique<SE2Manifold>();
    case PoseParametrization::kSe2Left:
      return std::make_unique<SE2LeftManifold>();
    case PoseParametrization::kAngleR2:
      return std::make_unique<PlanarAngleManifold>();
  }
  return nullptr;
}

int PoseDimension(PoseParametrization parametrization) {
  switch (parametrization) {
    case PoseParametrization::kSe2:
    case PoseParametrization::kSe2Left:
    case PoseParametrization::kAngleR2:
      return 2;
    default:
      return 3;
  }
}

}  // namespace liegraph
