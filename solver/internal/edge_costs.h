// The concrete cost functions behind MakeEdgeCost (objectives.h), for callers
// that want one directly (tests, benchmarks): analytic ceres::SizedCostFunction
// classes, and the autodiff twin of each objective's residual (residuals.h).
#ifndef LIEGRAPH_SOLVER_INTERNAL_EDGE_COSTS_H_
#define LIEGRAPH_SOLVER_INTERNAL_EDGE_COSTS_H_

#include <ceres/sized_cost_function.h>

#include <memory>

#include "liegraph/manifold/se3.h"
#include "liegraph/solver/objectives.h"

namespace liegraph {

// What weights one edge's residual: L (upper triangular, already over the
// objective's error coordinates) for the log and g2o objectives; √κ, √τ for
// chordal.
struct EdgeWeights {
  Matrix6d sqrt_information = Matrix6d::Identity();
  double sqrt_kappa = 1.0;
  double sqrt_tau = 1.0;
};

// r = L Log_SE3(Z⁻¹ g_i⁻¹ g_j); ∂r/∂ξ_j = L Jr⁻¹(e), ∂r/∂ξ_i = −L Jr⁻¹(e)
// Ad(g_j⁻¹ g_i).
class Se3LogEdgeCost final : public ceres::SizedCostFunction<6, 7, 7> {
 public:
  Se3LogEdgeCost(const SE3d& measurement, const Matrix6d& sqrt_information);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  SE3d measurement_inverse_;
  Matrix6d sqrt_information_;
};

// r = L [t(E); Log_SO3(R(E))].
class So3R3LogEdgeCost final : public ceres::SizedCostFunction<6, 7, 7> {
 public:
  So3R3LogEdgeCost(const SE3d& measurement, const Matrix6d& sqrt_information);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  SE3d measurement_inverse_;
  Matrix6d sqrt_information_;
};

// r = L [t(E); vec(q(E))], w(q(E)) ≥ 0 (g2o's EdgeSE3).
class G2oEdgeCost final : public ceres::SizedCostFunction<6, 7, 7> {
 public:
  G2oEdgeCost(const SE3d& measurement, const Matrix6d& sqrt_information);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  SE3d measurement_inverse_;
  Matrix6d sqrt_information_;
};

// r = [√τ (t_j − t_i − R_i t̃); √κ vec(R_j − R_i R̃)].
class ChordalEdgeCost final : public ceres::SizedCostFunction<12, 7, 7> {
 public:
  ChordalEdgeCost(const SE3d& measurement, double sqrt_kappa, double sqrt_tau);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  SE3d measurement_;
  Matrix3<double> measurement_rotation_;
  double sqrt_kappa_;
  double sqrt_tau_;
};

std::unique_ptr<ceres::CostFunction> MakeAnalyticEdgeCost(
    Objective objective, const SE3d& measurement, const EdgeWeights& weights);
std::unique_ptr<ceres::CostFunction> MakeAutodiffEdgeCost(
    Objective objective, const SE3d& measurement, const EdgeWeights& weights);

}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_INTERNAL_EDGE_COSTS_H_
