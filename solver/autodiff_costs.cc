// The automatic-differentiation twins of the objectives:
// ceres::AutoDiffCostFunction over the templated residuals of residuals.h. Kept
// in one translation unit because the Jet instantiations dominate compile time.
#include <ceres/autodiff_cost_function.h>

#include "liegraph/solver/internal/edge_costs.h"
#include "liegraph/solver/internal/residuals.h"

namespace liegraph {

std::unique_ptr<ceres::CostFunction> MakeAutodiffEdgeCost(
    Objective objective, const SE3d& measurement, const EdgeWeights& weights) {
  const SE3d inverse = measurement.Inverse();
  const Matrix6d& L = weights.sqrt_information;
  switch (objective) {
    case Objective::kSe3Log:
      return std::make_unique<
          ceres::AutoDiffCostFunction<Se3LogResidual, 6, 7, 7>>(
          new Se3LogResidual{inverse, L});
    case Objective::kSo3R3Log:
      return std::make_unique<
          ceres::AutoDiffCostFunction<So3R3LogResidual, 6, 7, 7>>(
          new So3R3LogResidual{inverse, L});
    case Objective::kG2o:
      return std::make_unique<
          ceres::AutoDiffCostFunction<G2oResidual, 6, 7, 7>>(
          new G2oResidual{inverse, L});
    case Objective::kChordal:
      return std::make_unique<
          ceres::AutoDiffCostFunction<ChordalResidual, 12, 7, 7>>(
          new ChordalResidual{measurement, weights.sqrt_kappa,
                              weights.sqrt_tau});
    case Objective::kSe2Log:
      break;
  }
  return nullptr;
}

}  // namespace liegraph
