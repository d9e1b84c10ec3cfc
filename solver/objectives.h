// The pose-graph objectives: what one edge i→j with measurement Z_ij and g2o
// information Ω_ij contributes, each as a ceres::CostFunction on the two
// 7-double pose blocks [tx ty tz qx qy qz qw], with analytic Jacobians or
// automatic differentiation of the same templated residual
// (internal/residuals.h). With E = Z⁻¹ g_i⁻¹ g_j (the error motion) and
// Ω = LᵀL, L upper triangular:
//
// clang-format off
//   se3log    r = L′ Log_SE3(E)                          L′ᵀL′ = S Ω S
//   so3r3log  r = L′ [t(E); Log_SO3(R(E))]               L′ᵀL′ = S Ω S
//   g2o       r = L [t(E); vec(q(E))], w(q(E)) ≥ 0       LᵀL = Ω (g2o's EdgeSE3: ‖r‖² is its χ²)
//   chordal   r = [√τ (t_j − t_i − R_i t̃); √κ vec(R_j − R_i R̃)]   (SE-Sync's objective)
// clang-format on
//
// S = diag(1, 1, 1, ½, ½, ½) re-expresses g2o's information over [t; vec(q)]
// (vec(q) ≈ ω/2) for [t; ω] or [v; ω], so that all objectives agree to first
// order at small errors. τ = 3/tr(Ω_t⁻¹), κ = 3/(2 tr(Ω_R⁻¹)) from the
// diagonal blocks. Derivations: docs/math.md.
//
// The cost functions return true ambient Jacobians (w.r.t. the 7 stored
// numbers, treating q and q/‖q‖ alike), so any pose manifold can be attached.
#ifndef LIEGRAPH_SOLVER_OBJECTIVES_H_
#define LIEGRAPH_SOLVER_OBJECTIVES_H_

#include <ceres/cost_function.h>

#include <array>
#include <memory>

#include "liegraph/core/enum_names.h"
#include "liegraph/core/pose_graph.h"
#include "liegraph/manifold/se3.h"

namespace liegraph {

// g2o and chordal apply to both dimensions; se3log and so3r3log are 3-D,
// se2log planar (planar.h).
enum class Objective { kSe3Log, kSo3R3Log, kG2o, kChordal, kSe2Log };
enum class Jacobians { kAnalytic, kAutodiff };

template <>
struct EnumNames<Objective> {
  static constexpr std::array<EnumName<Objective>, 5> kTable{{
      {Objective::kSe3Log, "se3log"},
      {Objective::kSo3R3Log, "so3r3log"},
      {Objective::kG2o, "g2o"},
      {Objective::kChordal, "chordal"},
      {Objective::kSe2Log, "se2log"},
  }};
};

template <>
struct EnumNames<Jacobians> {
  static constexpr std::array<EnumName<Jacobians>, 2> kTable{{
      {Jacobians::kAnalytic, "analytic"},
      {Jacobians::kAutodiff, "autodiff"},
  }};
};

// The dimension of the graphs the objective is for: 3, 2, or 0 for both.
int ObjectiveDimension(Objective objective);
// 6, or 12 for chordal (3-D objectives).
int ResidualSize(Objective objective);

// Whether the objective weights with the full 6×6 information (all but
// chordal, which uses only the two diagonal blocks).
bool UsesFullInformation(Objective objective);

// S Ω S with S = diag(1, 1, 1, ½, ½, ½): g2o's information over [t; vec(q)]
// expressed over [t; ω].
Matrix6d InformationOverRotationVector(const Matrix6d& g2o_information);

// The upper-triangular L with LᵀL = Ω (Ω's llt().matrixU()); false if Ω is
// not positive definite.
bool UpperSquareRoot(const Matrix6d& information, Matrix6d* upper);

// The cost function of one edge for `objective`, differentiated as asked.
// The edge's information must be positive definite when the objective uses
// all of it (see UsesFullInformation), and its diagonal blocks otherwise;
// returns nullptr if not, or for a planar objective.
std::unique_ptr<ceres::CostFunction> MakeEdgeCost(Objective objective,
                                                  Jacobians jacobians,
                                                  const SE3d& measurement,
                                                  const Matrix6d& information);

}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_OBJECTIVES_H_
