// How the solver parametrizes a 7-double pose block [tx ty tz qx qy qz qw]:
// which ceres::Manifold moves it (manifold/ceres_manifolds.h).
#ifndef LIEGRAPH_SOLVER_PARAMETRIZATION_H_
#define LIEGRAPH_SOLVER_PARAMETRIZATION_H_

#include <ceres/manifold.h>

#include <array>
#include <memory>

#include "liegraph/core/enum_names.h"

namespace liegraph {

enum class PoseParametrization {
  kSe3,         // SE(3), right: x · Exp([v; ω])
  kSe3Left,     // SE(3), left: Exp([v; ω]) · x
  kSo3xR3,      // t + δt (world frame), R · Exp(ω): ProductManifold
  kQuaternion,  // t + δt, Ceres' EigenQuaternionManifold (left, half angles)
};

template <>
struct EnumNames<PoseParametrization> {
  static constexpr std::array<EnumName<PoseParametrization>, 4> kTable{{
      {PoseParametrization::kSe3, "se3"},
      {PoseParametrization::kSe3Left, "se3_left"},
      {PoseParametrization::kSo3xR3, "so3xr3"},
      {PoseParametrization::kQuaternion, "quaternion"},
  }};
};

// A new manifold for one 7-double pose block.
std::unique_ptr<ceres::Manifold> MakePoseManifold(
    PoseParametrization parametrization);

}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_PARAMETRIZATION_H_
