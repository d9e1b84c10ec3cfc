// Objective names, the information re-expressions and the MakeEdgeCost factory.
#include "liegraph/solver/objectives.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "liegraph/solver/internal/edge_costs.h"
#include "liegraph/solver/metrics.h"

namespace liegraph {

int ObjectiveDimension(Objective objective) {
  switch (objective) {
    case Objective::kSe3Log:
    case Objective::kSo3R3Log:
      return 3;
    case Objective::kSe2Log:
      return 2;
    case Objective::kG2o:
    case Objective::kChordal:
      return 0;
  }
  return 0;
}

int ResidualSize(Objective objective) {
  return objective == Objective::kChordal ? 12 : 6;
}

bool UsesFullInformation(Objective objective) {
  return objective != Objective::kChordal;
}

Matrix6d InformationOverRotationVector(const Matrix6d& g2o_information) {
  Eigen::Matrix<double, 6, 1> s;
  s << 1, 1, 1, 0.5, 0.5, 0.5;
  return s.asDiagonal() * g2o_information * s.asDiagonal();
}

bool UpperSquareRoot(const Matrix6d& information, Matrix6d* upper) {
  const Eigen::LLT<Matrix6d> llt(information);
  if (llt.info() != Eigen::Success) return false;
  *upper = llt.matrixU();
  return upper->allFinite();
}

std::unique_ptr<ceres::CostFunction> MakeEdgeCost(Objective objective,
                                                  Jacobians jacobians,
                                                  const SE3d& measurement,
                                                  const Matrix6d& information) {
  EdgeWeights weights;
  if (objective == Objective::kChordal) {
    const ChordalWeights w = ChordalWeightsOf(information);
    if (!CanWeightChordal(w)) return nullptr;
    weights.sqrt_kappa = std::sqrt(w.kappa);
    weights.sqrt_tau = std::sqrt(w.tau);
  } else {
    const Matrix6d omega = objective == Objective::kG2o
                               ? information
                               : InformationOverRotationVector(information);
    if (!UpperSquareRoot(omega, &weights.sqrt_information)) return nullptr;
  }
  return jacobians == Jacobians::kAnalytic
             ? MakeAnalyticEdgeCost(objective, measurement, weights)
             : MakeAutodiffEdgeCost(objective, measurement, weights);
}

}  // namespace liegraph
