// The analytic cost functions. Each computes the Jacobian of its residual
// with respect to right perturbations ξ = [v; ω] of the two poses
// (g ← g Exp(ξ): t ← t + R v, q ← q ⊗ Exp(ω)) and writes it as the ambient
// Jacobian over [t; q]:  ∂r/∂t = ∂r/∂v Rᵀ,  ∂r/∂q = ∂r/∂ω · 2[q_w I − q̂_v,
// −q_v], which is exact for every manifold's tangent directions.
#include <Eigen/Core>

#include "liegraph/solver/internal/edge_costs.h"

namespace liegraph {
namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

template <int R>
using TangentJacobian = Eigen::Matrix<double, R, 6>;

// `parameters` is the pose block itself: the quaternion map must use q as
// stored (any sign, any norm), not the canonical w ≥ 0 copy inside `pose`,
// or ∂r/∂q flips sign for blocks with w < 0 (Ceres' quaternion manifold
// keeps such blocks). r depends on q/‖q‖, hence the 1/‖q‖.
template <int R>
void WriteAmbientJacobian(const TangentJacobian<R>& tangent, const SE3d& pose,
                          const double* parameters, double* out) {
  const Eigen::Quaterniond stored(parameters[6], parameters[3], parameters[4],
                                  parameters[5]);
  const double norm = stored.norm();
  const Eigen::Quaterniond unit(stored.coeffs() / norm);
  Eigen::Map<Eigen::Matrix<double, R, 7, Eigen::RowMajor>> J(out);
  J.template leftCols<3>() =
      tangent.template leftCols<3>() * pose.RotationMatrix().transpose();
  J.template rightCols<4>() = tangent.template rightCols<3>() *
                              (so3::QuaternionRightMinusJacobian(unit) / norm);
}

// The Jacobians of t(E) for E = Z⁻¹ g_i⁻¹ g_j (shared by so3r3log and g2o):
// ∂t/∂v_j = R(E), ∂t/∂v_i = −R_Zᵀ, ∂t/∂ω_i = R_Zᵀ (R_iᵀ(t_j − t_i))^.
struct TranslationErrorJacobians {
  Mat3 d_vj, d_vi, d_wi;
};
TranslationErrorJacobians TranslationJacobians(const SE3d& measurement_inverse,
                                               const SE3d& relative,
                                               const SE3d& error) {
  const Mat3 RZt = measurement_inverse.RotationMatrix();
  return {error.RotationMatrix(), -RZt, RZt * so3::Hat(relative.translation())};
}

}  // namespace

Se3LogEdgeCost::Se3LogEdgeCost(const SE3d& measurement,
                               const Matrix6d& sqrt_information)
    : measurement_inverse_(measurement.Inverse()),
      sqrt_information_(sqrt_information) {}

bool Se3LogEdgeCost::Evaluate(double const* const* parameters,
                              double* residuals, double** jacobians) const {
  const SE3d gi = SE3d::FromArray(parameters[0]),
             gj = SE3d::FromArray(parameters[1]);
  const SE3d relative = gi.Inverse() * gj;
  Matrix6d Jr_inverse;
  const Vector6<double> e =
      se3::Log(measurement_inverse_ * relative,
               jacobians == nullptr ? nullptr : &Jr_inverse);
  Eigen::Map<Vector6<double>> r(residuals);
  r = sqrt_information_ * e;
  if (jacobians == nullptr) return true;
  const TangentJacobian<6> LJ = sqrt_information_ * Jr_inverse;
  if (jacobians[0] != nullptr) {
    const TangentJacobian<6> tangent = -LJ * se3::Adjoint(relative.Inverse());
    WriteAmbientJacobian<6>(tangent, gi, parameters[0], jacobians[0]);
  }
  if (jacobians[1] != nullptr)
    WriteAmbientJacobian<6>(LJ, gj, parameters[1], jacobians[1]);
  return true;
}

So3R3LogEdgeCost::So3R3LogEdgeCost(const SE3d& measurement,
                                   const Matrix6d& sqrt_information)
    : measurement_inverse_(measurement.Inverse()),
      sqrt_information_(sqrt_information) {}

bool So3R3LogEdgeCost::Evaluate(double const* const* parameters,
                                double* residuals, double** jacobians) const {
  const SE3d gi = SE3d::FromArray(parameters[0]),
             gj = SE3d::FromArray(parameters[1]);
  const SE3d relative = gi.Inverse() * gj;
  const SE3d error = measurement_inverse_ * relative;
  const Vec3 phi = so3::LogQuaternion(error.rotation());
  Vector6<double> e;
  e << error.translation(), phi;
  Eigen::Map<Vector6<double>> r(residuals);
  r = sqrt_information_ * e;
  if (jacobians == nullptr) return true;
  const TranslationErrorJacobians dt =
      TranslationJacobians(measurement_inverse_, relative, error);
  const Mat3 Jrinv = so3::RightJacobianInverse(phi);
  if (jacobians[0] != nullptr) {
    TangentJacobian<6> tangent = TangentJacobian<6>::Zero();
    tangent.topLeftCorner<3, 3>() = dt.d_vi;
    tangent.topRightCorner<3, 3>() = dt.d_wi;
    // ∂φ/∂ω_i = −Jr⁻¹(φ) R_jᵀ R_i = −Jr⁻¹(φ) R(relative)ᵀ.
    tangent.bottomRightCorner<3, 3>() =
        -Jrinv * relative.RotationMatrix().transpose();
    WriteAmbientJacobian<6>(sqrt_information_ * tangent, gi, parameters[0],
                            jacobians[0]);
  }
  if (jacobians[1] != nullptr) {
    TangentJacobian<6> tangent = TangentJacobian<6>::Zero();
    tangent.topLeftCorner<3, 3>() = dt.d_vj;
    tangent.bottomRightCorner<3, 3>() = Jrinv;
    WriteAmbientJacobian<6>(sqrt_information_ * tangent, gj, parameters[1],
                            jacobians[1]);
  }
  return true;
}

G2oEdgeCost::G2oEdgeCost(const SE3d& measurement,
                         const Matrix6d& sqrt_information)
    : measurement_inverse_(measurement.Inverse()),
      sqrt_information_(sqrt_information) {}

bool G2oEdgeCost::Evaluate(double const* const* parameters, double* residuals,
                           double** jacobians) const {
  const SE3d gi = SE3d::FromArray(parameters[0]),
             gj = SE3d::FromArray(parameters[1]);
  const SE3d relative = gi.Inverse() * gj;
  const SE3d error = measurement_inverse_ * relative;  // w ≥ 0
  Vector6<double> e;
  e << error.translation(), error.rotation().vec();
  Eigen::Map<Vector6<double>> r(residuals);
  r = sqrt_information_ * e;
  if (jacobians == nullptr) return true;
  const TranslationErrorJacobians dt =
      TranslationJacobians(measurement_inverse_, relative, error);
  // ∂vec(q(E) ⊗ [ω/2; 1])/∂ω = ½ (w I + v̂).
  const Mat3 dq =
      so3::QuaternionRightPlusJacobian(error.rotation()).topRows<3>();
  if (jacobians[0] != nullptr) {
    TangentJacobian<6> tangent = TangentJacobian<6>::Zero();
    tangent.topLeftCorner<3, 3>() = dt.d_vi;
    tangent.topRightCorner<3, 3>() = dt.d_wi;
    tangent.bottomRightCorner<3, 3>() =
        -dq * relative.RotationMatrix().transpose();
    WriteAmbientJacobian<6>(sqrt_information_ * tangent, gi, parameters[0],
                            jacobians[0]);
  }
  if (jacobians[1] != nullptr) {
    TangentJacobian<6> tangent = TangentJacobian<6>::Zero();
    tangent.topLeftCorner<3, 3>() = dt.d_vj;
    tangent.bottomRightCorner<3, 3>() = dq;
    WriteAmbientJacobian<6>(sqrt_information_ * tangent, gj, parameters[1],
                            jacobians[1]);
  }
  return true;
}

ChordalEdgeCost::ChordalEdgeCost(const SE3d& measurement, double sqrt_kappa,
                                 double sqrt_tau)
    : measurement_(measurement),
      measurement_rotation_(measurement.RotationMatrix()),
      sqrt_kappa_(sqrt_kappa),
      sqrt_tau_(sqrt_tau) {}

bool ChordalEdgeCost::Evaluate(double const* const* parameters,
                               double* residuals, double** jacobians) const {
  const SE3d gi = SE3d::FromArray(parameters[0]),
             gj = SE3d::FromArray(parameters[1]);
  const Mat3 Ri = gi.RotationMatrix(), Rj = gj.RotationMatrix();
  const Vec3& t_measured = measurement_.translation();
  Eigen::Map<Vec3> r_translation(residuals);
  r_translation =
      sqrt_tau_ * (gj.translation() - gi.translation() - Ri * t_measured);
  Eigen::Map<Mat3> r_rotation(residuals + 3);  // column-major vec
  r_rotation = sqrt_kappa_ * (Rj - Ri * measurement_rotation_);
  if (jacobians == nullptr) return true;
  if (jacobians[0] != nullptr) {
    TangentJacobian<12> tangent = TangentJacobian<12>::Zero();
    tangent.topLeftCorner<3, 3>() = -sqrt_tau_ * Ri;
    tangent.block<3, 3>(0, 3) = sqrt_tau_ * Ri * so3::Hat(t_measured);
    for (int k = 0; k < 3; ++k) {
      const Mat3 d =
          -sqrt_kappa_ * Ri * so3::Hat(Vec3::Unit(k)) * measurement_rotation_;
      tangent.block<9, 1>(3, 3 + k) =
          Eigen::Map<const Eigen::Matrix<double, 9, 1>>(d.data());
    }
    WriteAmbientJacobian<12>(tangent, gi, parameters[0], jacobians[0]);
  }
  if (jacobians[1] != nullptr) {
    TangentJacobian<12> tangent = TangentJacobian<12>::Zero();
    tangent.topLeftCorner<3, 3>() = sqrt_tau_ * Rj;
    for (int k = 0; k < 3; ++k) {
      const Mat3 d = sqrt_kappa_ * Rj * so3::Hat(Vec3::Unit(k));
      tangent.block<9, 1>(3, 3 + k) =
          Eigen::Map<const Eigen::Matrix<double, 9, 1>>(d.data());
    }
    WriteAmbientJacobian<12>(tangent, gj, parameters[1], jacobians[1]);
  }
  return true;
}

std::unique_ptr<ceres::CostFunction> MakeAnalyticEdgeCost(
    Objective objective, const SE3d& measurement, const EdgeWeights& weights) {
  switch (objective) {
    case Objective::kSe3Log:
      return std::make_unique<Se3LogEdgeCost>(measurement,
                                              weights.sqrt_information);
    case Objective::kSo3R3Log:
      return std::make_unique<So3R3LogEdgeCost>(measurement,
                                                weights.sqrt_information);
    case Objective::kG2o:
      return std::make_unique<G2oEdgeCost>(measurement,
                                           weights.sqrt_information);
    case Objective::kChordal:
      return std::make_unique<ChordalEdgeCost>(measurement, weights.sqrt_kappa,
                                               weights.sqrt_tau);
    case Objective::kSe2Log:
      break;
  }
  return nullptr;
}

}  // namespace liegraph
