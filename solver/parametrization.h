// How the solver parametrizes a pose block, [tx ty tz qx qy qz qw] (7) or a
// planar [x y θ] (3): which ceres::Manifold moves it
// (manifold/ceres_manifolds.h).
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
  kSe2,         // planar: SE(2), right: x · Exp([v; ω])
  kSe2Left,     // planar: SE(2), left: Exp([v; ω]) · x
  kAngleR2,     // planar: t + δt, θ + δθ wrapped (Ceres' pose_graph_2d)
};

template <>
struct EnumNames<PoseParametrization> {
  static constexpr std::array<EnumName<PoseParametrization>, 7> kTable{{
      {PoseParametrization::kSe3, "se3"},
      {PoseParametrization::kSe3Left, "se3_left"},
      {PoseParametrization::kSo3xR3, "so3xr3"},
      {PoseParametrization::kQuaternion, "quaternion"},
      {PoseParametrization::kSe2, "se2"},
      {PoseParametrization::kSe2Left, "se2_left"},
      {PoseParametrization::kAngleR2, "angle_r2"},
  }};
};

// The dimension of the poses it moves: 3 or 2.
int PoseDimension(PoseParametrization parametrization);

// A new manifold for one pose block (7 doubles, or 3 for a planar one).
std::unique_ptr<ceres::Manifold> MakePoseManifold(
    PoseParametrization parametrization);

}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_PARAMETRIZATION_H_
