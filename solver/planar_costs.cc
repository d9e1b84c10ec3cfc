// The planar objectives (planar.h): analytic cost functions, their autodiff
// twins over internal/planar_residuals.h, the chordal weights, and the
// planar metrics. Each analytic cost writes ∂r/∂[x y θ] of both blocks
// directly: for the right-perturbation Jacobians J_ξ of se2log that is
// J_ξ · [Rᵀ 0; 0 1], since [δx δy δθ] moves the pose by ξ = [Rᵀδt; δθ].
#include <ceres/autodiff_cost_function.h>
#include <ceres/sized_cost_function.h>

#include <Eigen/Cholesky>
#include <cmath>

#include "liegraph/core/information.h"
#include "liegraph/core/pose_graph_builder.h"
#include "liegraph/solver/internal/edge_sums.h"
#include "liegraph/solver/internal/planar_residuals.h"
#include "liegraph/solver/planar.h"

namespace liegraph {
namespace {

using Matrix3d = Eigen::Matrix3d;
using RowMajor3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

// ∂[Rᵀδt; δθ]/∂[δt; δθ] at a pose: the right tangent of an ambient step.
Matrix3d AmbientToRightTangent(double angle) {
  Matrix3d M = Matrix3d::Identity();
  M.topLeftCorner<2, 2>() = so2::Exp(angle).transpose();
  return M;
}

class Se2LogCost final : public ceres::SizedCostFunction<3, 3, 3> {
 public:
  Se2LogCost(const SE2d& measurement, const Matrix3d& sqrt_information)
      : measurement_inverse_(measurement.Inverse()),
        sqrt_information_(sqrt_information) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const SE2d gi = SE2d::FromArray(parameters[0]),
               gj = SE2d::FromArray(parameters[1]);
    const SE2d relative = gi.Inverse() * gj;
    Matrix3d jr_inverse;
    const Eigen::Vector3d e =
        se2::Log(SE2d(measurement_inverse_ * relative), &jr_inverse);
    Eigen::Map<Eigen::Vector3d>{residuals} = sqrt_information_ * e;
    if (jacobians == nullptr) return true;
    const Matrix3d d_error = sqrt_information_ * jr_inverse;
    if (jacobians[0] != nullptr)
      Eigen::Map<RowMajor3>{jacobians[0]} = -d_error *
                                            se2::Adjoint(relative.Inverse()) *
                                            AmbientToRightTangent(gi.angle());
    if (jacobians[1] != nullptr)
      Eigen::Map<RowMajor3>{jacobians[1]} =
          d_error * AmbientToRightTangent(gj.angle());
    return true;
  }

 private:
  SE2d measurement_inverse_;
  Matrix3d sqrt_information_;
};

// e = [t(E); θ(E)], t(E) = A (t_j − t_i) − R_Zᵀ t_Z with A = (R_i R_Z)ᵀ:
// ∂t/∂t_j = A = −∂t/∂t_i, ∂t/∂θ_i = −Ĵ A (t_j − t_i); ∂θ/∂θ_j = 1 = −∂θ/∂θ_i.
class PlanarG2oCost final : public ceres::SizedCostFunction<3, 3, 3> {
 public:
  PlanarG2oCost(const SE2d& measurement, const Matrix3d& sqrt_information)
      : measurement_inverse_(measurement.Inverse()),
        sqrt_information_(sqrt_information) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    // E = Z⁻¹ g_i⁻¹ g_j = (θ_j − θ_i − θ_Z, A (t_j − t_i) − R_Zᵀ t_Z) with
    // A = R(θ_i + θ_Z)ᵀ: one sine and cosine per evaluation.
    const double* pi = parameters[0];
    const double* pj = parameters[1];
    // measurement_inverse_.angle() is −θ_Z.
    const Eigen::Matrix2d A =
        so2::Exp(pi[2] - measurement_inverse_.angle()).transpose();
    const Eigen::Vector2d dt(pj[0] - pi[0], pj[1] - pi[1]);
    const Eigen::Vector2d A_dt = A * dt;
    Eigen::Vector3d e;
    e.head<2>() = A_dt + measurement_inverse_.translation();
    e(2) = so2::NormalizeAngle(pj[2] - pi[2] + measurement_inverse_.angle());
    Eigen::Map<Eigen::Vector3d>{residuals} = sqrt_information_ * e;
    if (jacobians == nullptr) return true;
    if (jacobians[0] != nullptr) {
      Matrix3d J = Matrix3d::Zero();
      J.topLeftCorner<2, 2>() = -A;
      J(0, 2) = A_dt(1);  // −Ĵ A Δt = (A_dt_y, −A_dt_x)
      J(1, 2) = -A_dt(0);
      J(2, 2) = -1;
      Eigen::Map<RowMajor3>{jacobians[0]} = sqrt_information_ * J;
    }
    if (jacobians[1] != nullptr) {
      Matrix3d J = Matrix3d::Zero();
      J.topLeftCorner<2, 2>() = A;
      J(2, 2) = 1;
      Eigen::Map<RowMajor3>{jacobians[1]} = sqrt_information_ * J;
    }
    return true;
  }

 private:
  SE2d measurement_inverse_;
  Matrix3d sqrt_information_;
};

// ∂r_t/∂t_j = √τ I = −∂r_t/∂t_i, ∂r_t/∂θ_i = −√τ R_i Ĵ t̃;
// ∂r_R/∂θ_j = √κ vec(R_j Ĵ), ∂r_R/∂θ_i = −√κ vec(R_i Ĵ R̃).
class PlanarChordalCost final : public ceres::SizedCostFunction<6, 3, 3> {
 public:
  PlanarChordalCost(const SE2d& measurement, double sqrt_kappa, double sqrt_tau)
      : measurement_(measurement),
        sqrt_kappa_(sqrt_kappa),
        sqrt_tau_(sqrt_tau) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const SE2d gi = SE2d::FromArray(parameters[0]),
               gj = SE2d::FromArray(parameters[1]);
    const Eigen::Matrix2d Ri = gi.RotationMatrix(), Rj = gj.RotationMatrix();
    const Eigen::Matrix2d Rz = measurement_.RotationMatrix();
    const Eigen::Vector2d tz = measurement_.translation();
    Eigen::Map<Eigen::Vector2d>{residuals} =
        sqrt_tau_ * (gj.translation() - gi.translation() - Ri * tz);
    Eigen::Map<Eigen::Matrix2d>{residuals + 2} = sqrt_kappa_ * (Rj - Ri * Rz);
    if (jacobians == nullptr) return true;
    const Eigen::Matrix2d J = so2::Generator<double>();
    using RowMajor63 = Eigen::Matrix<double, 6, 3, Eigen::RowMajor>;
    if (jacobians[0] != nullptr) {
      Eigen::Map<RowMajor63> D(jacobians[0]);
      D.setZero();
      D.topLeftCorner<2, 2>() = -sqrt_tau_ * Eigen::Matrix2d::Identity();
      D.block<2, 1>(0, 2) = -sqrt_tau_ * (Ri * J * tz);
      const Eigen::Matrix2d d = -sqrt_kappa_ * (Ri * J * Rz);
      D.block<4, 1>(2, 2) = Eigen::Map<const Eigen::Vector4d>(d.data());
    }
    if (jacobians[1] != nullptr) {
      Eigen::Map<RowMajor63> D(jacobians[1]);
      D.setZero();
      D.topLeftCorner<2, 2>() = sqrt_tau_ * Eigen::Matrix2d::Identity();
      const Eigen::Matrix2d d = sqrt_kappa_ * (Rj * J);
      D.block<4, 1>(2, 2) = Eigen::Map<const Eigen::Vector4d>(d.data());
    }
    return true;
  }

 private:
  SE2d measurement_;
  double sqrt_kappa_, sqrt_tau_;
};

// The upper-triangular L with LᵀL = Ω; false if Ω is not positive definite.
bool UpperSquareRoot3(const Matrix3d& information, Matrix3d* upper) {
  if (!IsPositiveDefinite(information)) return false;
  const Eigen::LLT<Matrix3d> llt(information);
  *upper = llt.matrixU();
  return upper->allFinite();
}

// tr(Ω_t⁻¹) of the 2×2 translation block, +∞ if it is not positive
// definite.
double TranslationTraceOfInverse(const Eigen::Matrix2d& block) {
  const double det = block(0, 0) * block(1, 1) - block(0, 1) * block(1, 0);
  if (!(block(0, 0) > 0 && det > 0) || !std::isfinite(det)) return HUGE_VAL;
  const double trace = (block(0, 0) + block(1, 1)) / det;
  return std::isfinite(trace) && trace > 0 ? trace : HUGE_VAL;
}

using internal::SumOverEdges;

}  // namespace

ChordalWeights PlanarChordalWeightsOf(const Matrix3d& information) {
  const double kappa = information(2, 2);
  return ChordalWeights{
      std::isfinite(kappa) && kappa > 0 ? kappa : 0.0,
      2.0 / TranslationTraceOfInverse(information.topLeftCorner<2, 2>())};
}

int PlanarResidualSize(Objective objective) {
  return objective == Objective::kChordal ? 6 : 3;
}

std::unique_ptr<ceres::CostFunction> MakePlanarEdgeCost(
    Objective objective, Jacobians jacobians, const SE2d& measurement,
    const Matrix3d& information) {
  const bool analytic = jacobians == Jacobians::kAnalytic;
  if (objective == Objective::kChordal) {
    const ChordalWeights w = PlanarChordalWeightsOf(information);
    if (!(w.kappa > 0 && w.tau > 0)) return nullptr;
    const double sk = std::sqrt(w.kappa), st = std::sqrt(w.tau);
    if (analytic)
      return std::make_unique<PlanarChordalCost>(measurement, sk, st);
    return std::make_unique<
        ceres::AutoDiffCostFunction<PlanarChordalResidual, 6, 3, 3>>(
        new PlanarChordalResidual{measurement, sk, st});
  }
  Matrix3d L;
  if (!UpperSquareRoot3(information, &L)) return nullptr;
  const SE2d inverse = measurement.Inverse();
  switch (objective) {
    case Objective::kSe2Log:
      if (analytic) return std::make_unique<Se2LogCost>(measurement, L);
      return std::make_unique<
          ceres::AutoDiffCostFunction<Se2LogResidual, 3, 3, 3>>(
          new Se2LogResidual{inverse, L});
    case Objective::kG2o:
      if (analytic) return std::make_unique<PlanarG2oCost>(measurement, L);
      return std::make_unique<
          ceres::AutoDiffCostFunction<PlanarG2oResidual, 3, 3, 3>>(
          new PlanarG2oResidual{inverse, L});
    default:
      return nullptr;
  }
}

double G2oChi2(const PoseGraph2D& graph, const std::vector<SE2d>& poses) {
  return SumOverEdges(
      graph, poses, [](const Edge2D& edge, const SE2d& gi, const SE2d& gj) {
        const SE2d E = edge.measurement.Inverse() * (gi.Inverse() * gj);
        const Eigen::Vector3d e(E.translation()(0), E.translation()(1),
                                E.angle());
        return e.dot(edge.information * e);
      });
}

double ChordalObjective(const PoseGraph2D& graph,
                        const std::vector<SE2d>& poses) {
  return SumOverEdges(
      graph, poses, [](const Edge2D& edge, const SE2d& gi, const SE2d& gj) {
        const ChordalWeights w = PlanarChordalWeightsOf(edge.information);
        const Eigen::Matrix2d Ri = gi.RotationMatrix();
        const Eigen::Matrix2d rotation_residual =
            gj.RotationMatrix() - Ri * edge.measurement.RotationMatrix();
        const Eigen::Vector2d translation_residual =
            gj.translation() - gi.translation() -
            Ri * edge.measurement.translation();
        return w.kappa * rotation_residual.squaredNorm() +
               w.tau * translation_residual.squaredNorm();
      });
}

SE3d EmbedInSpace(const SE2d& pose) {
  const double half = pose.angle() / 2;
  return SE3d(Eigen::Quaterniond(std::cos(half), 0, 0, std::sin(half)),
              Eigen::Vector3d(pose.translation()(0), pose.translation()(1), 0));
}

PoseGraph EmbedInSpace(const PoseGraph2D& graph) {
  PoseGraphBuilder builder(graph.source());
  builder.Reserve(graph.num_vertices(), graph.num_edges());
  for (const Vertex2D& vertex : graph.vertices())
    builder.AddVertex(vertex.id, EmbedInSpace(vertex.pose));
  // [x y θ] → [x y z qx qy qz] with qz ≈ θ/2: Ω_qz = 4 Ω_θθ and the
  // couplings of θ doubled; unit information on z, qx, qy.
  const int place[3] = {0, 1, 5};
  const double scale[3] = {1, 1, 2};
  for (const Edge2D& edge : graph.edges()) {
    Matrix6d information = Matrix6d::Identity();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        information(place[r], place[c]) =
            scale[r] * scale[c] * edge.information(r, c);
    builder.AddEdge(edge.from, edge.to, EmbedInSpace(edge.measurement),
                    information, edge.line);
  }
  for (const int v : graph.fixed()) builder.Fix(graph.vertices()[v].id);
  builder.KeepImpliedCount(graph.implied_vertices());
  PoseGraph result;
  builder.Build(&result);  // valid: the image of a valid graph
  return result;
}

Status CompareToGroundTruth(const PoseGraph2D& estimate,
                            const PoseGraph2D& truth,
                            TrajectoryErrors* errors) {
  return CompareToGroundTruth(EmbedInSpace(estimate), EmbedInSpace(truth),
                              errors);
}

OutlierClassification ClassifyOutliers(const PoseGraph2D& graph,
                                       const std::vector<int>& outlier_edges,
                                       const PoseGraph2D& truth) {
  return ClassifyOutliers(EmbedInSpace(graph), outlier_edges,
                          EmbedInSpace(truth));
}

}  // namespace liegraph
