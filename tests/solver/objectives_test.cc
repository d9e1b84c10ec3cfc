// Validation of the edge cost functions: analytic against autodiff, against
// central differences of the closed-form exp/log through every manifold,
// ceres::GradientChecker with each manifold attached, the information
// weighting (upper Cholesky factor, fully non-diagonal Ω), and first-order
// agreement of the objectives.
#include "liegraph/solver/objectives.h"

#include <ceres/gradient_checker.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "liegraph/manifold/ceres_manifolds.h"
#include "liegraph/solver/internal/edge_costs.h"
#include "liegraph/solver/metrics.h"
#include "liegraph/solver/parametrization.h"
#include "liegraph/tests/support/lie_test_support.h"

namespace liegraph {
namespace {

using testing::kPi;
using testing::RandomPose;
using testing::RandomTwist;
using testing::RandomUnitVector;

using Pose = Eigen::Matrix<double, 7, 1>;
using Vec6 = Vector6<double>;

constexpr Objective kObjectives[] = {Objective::kSe3Log, Objective::kSo3R3Log,
                                     Objective::kG2o, Objective::kChordal};
constexpr PoseParametrization kParametrizations[] = {
    PoseParametrization::kSe3, PoseParametrization::kSe3Left,
    PoseParametrization::kSo3xR3, PoseParametrization::kQuaternion};

Pose ToPose(const SE3d& g) {
  Pose x;
  g.ToArray(x.data());
  return x;
}

// A fully non-diagonal, positive-definite information matrix.
Matrix6d NonDiagonalInformation(std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Matrix6d A;
  for (int i = 0; i < 36; ++i) A(i) = u(*rng);
  Matrix6d omega = A * A.transpose() + 0.5 * Matrix6d::Identity();
  omega.topLeftCorner<3, 3>() *=
      20.0;  // translation information larger, as in real files
  omega.bottomRightCorner<3, 3>() *= 100.0;
  return 0.5 * (omega + omega.transpose());
}

struct EdgeCase {
  std::string name;
  SE3d gi, gj, measurement;
  Matrix6d information;
};

// Random poses with measurements whose error E = Z⁻¹ g_i⁻¹ g_j is generic,
// near the identity (θ = 0, 1e-8), or of rotation angle near π.
std::vector<EdgeCase> EdgeCases() {
  std::mt19937_64 rng(2024);
  std::vector<EdgeCase> cases;
  auto add = [&](const std::string& name, double error_angle,
                 double error_translation) {
    for (int k = 0; k < 4; ++k) {
      EdgeCase c;
      c.name = name;
      c.gi = RandomPose(&rng);
      c.gj = RandomPose(&rng);
      Vec6 error;
      error << error_translation * RandomUnitVector(&rng),
          error_angle * RandomUnitVector(&rng);
      // Z = g_i⁻¹ g_j Exp(error)⁻¹, so that E = Exp(error).
      c.measurement = c.gi.Inverse() * c.gj * se3::Exp(error).Inverse();
      c.information = NonDiagonalInformation(&rng);
      cases.push_back(c);
    }
  };
  add("generic", 1.3, 0.7);
  add("zero error", 0.0, 0.0);
  add("tiny error", 1e-8, 1e-8);
  add("error angle pi-1e-4", kPi - 1e-4, 0.5);
  return cases;
}

struct Evaluation {
  Eigen::VectorXd residual;
  Eigen::Matrix<double, Eigen::Dynamic, 7, Eigen::RowMajor> d_i, d_j;
};

Evaluation Evaluate(const ceres::CostFunction& cost, const Pose& xi,
                    const Pose& xj) {
  const int m = cost.num_residuals();
  Evaluation e{Eigen::VectorXd(m), decltype(Evaluation::d_i)(m, 7),
               decltype(Evaluation::d_j)(m, 7)};
  const double* parameters[2] = {xi.data(), xj.data()};
  double* jacobians[2] = {e.d_i.data(), e.d_j.data()};
  EXPECT_TRUE(cost.Evaluate(parameters, e.residual.data(), jacobians));
  return e;
}

double Relative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / std::max(1.0, b.norm());
}

TEST(EdgeCosts,
     AnalyticEqualsAutodiffForBlocksWithNegativeOrNonUnitQuaternions) {
  // Ceres' quaternion manifold keeps whatever sign Plus produces: the
  // ambient Jacobian must be the derivative w.r.t. the stored numbers.
  for (Objective objective : kObjectives) {
    for (const EdgeCase& c : EdgeCases()) {
      SCOPED_TRACE(std::string(NameOf(objective)) + ", " + c.name);
      Pose xi = ToPose(c.gi), xj = ToPose(c.gj);
      xi.tail<4>() *= -1.0;        // the same rotation, w < 0
      xj.tail<4>() *= 1.0 + 1e-9;  // the same rotation, not exactly unit
      const auto analytic = MakeEdgeCost(objective, Jacobians::kAnalytic,
                                         c.measurement, c.information);
      const auto autodiff = MakeEdgeCost(objective, Jacobians::kAutodiff,
                                         c.measurement, c.information);
      const Evaluation a = Evaluate(*analytic, xi, xj),
                       d = Evaluate(*autodiff, xi, xj);
      EXPECT_LT(Relative(a.residual, d.residual), 1e-12);
      EXPECT_LT(Relative(a.d_i, d.d_i), 1e-9);
      EXPECT_LT(Relative(a.d_j, d.d_j), 1e-9);
    }
  }
}

TEST(EdgeCosts, AnalyticEqualsAutodiff) {
  for (Objective objective : kObjectives) {
    for (const EdgeCase& c : EdgeCases()) {
      const auto analytic = MakeEdgeCost(objective, Jacobians::kAnalytic,
                                         c.measurement, c.information);
      const auto autodiff = MakeEdgeCost(objective, Jacobians::kAutodiff,
                                         c.measurement, c.information);
      ASSERT_NE(analytic, nullptr);
      ASSERT_NE(autodiff, nullptr);
      const Pose xi = ToPose(c.gi), xj = ToPose(c.gj);
      const Evaluation a = Evaluate(*analytic, xi, xj),
                       d = Evaluate(*autodiff, xi, xj);
      SCOPED_TRACE(std::string(NameOf(objective)) + ", " + c.name);
      EXPECT_LT(Relative(a.residual, d.residual), 1e-12);
      EXPECT_LT(Relative(a.d_i, d.d_i), 1e-9);
      EXPECT_LT(Relative(a.d_j, d.d_j), 1e-9);
    }
  }
}

// The residual as a function of a tangent step of pose i or j through a
// manifold: δ ↦ r(Plus(x, δ)).
Eigen::MatrixXd NumericTangentJacobian(const ceres::CostFunction& cost,
                                       const ceres::Manifold& manifold,
                                       const Pose& xi, const Pose& xj,
                                       int block) {
  const int m = cost.num_residuals();
  Eigen::MatrixXd J(m, 6);
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    Eigen::VectorXd r_plus(m), r_minus(m);
    for (double sign : {1.0, -1.0}) {
      Vec6 delta = Vec6::Zero();
      delta(k) = sign * h;
      Pose moved;
      manifold.Plus((block == 0 ? xi : xj).data(), delta.data(), moved.data());
      const double* parameters[2] = {block == 0 ? moved.data() : xi.data(),
                                     block == 1 ? moved.data() : xj.data()};
      cost.Evaluate(parameters, (sign > 0 ? r_plus : r_minus).data(), nullptr);
    }
    J.col(k) = (r_plus - r_minus) / (2 * h);
  }
  return J;
}

TEST(EdgeCosts, TangentJacobiansMatchCentralDifferencesForEveryManifold) {
  for (Objective objective : kObjectives) {
    for (PoseParametrization parametrization : kParametrizations) {
      const auto manifold = MakePoseManifold(parametrization);
      for (const EdgeCase& c : EdgeCases()) {
        SCOPED_TRACE(std::string(NameOf(objective)) + " × " +
                     std::string(NameOf(parametrization)) + ", " + c.name);
        const auto cost = MakeEdgeCost(objective, Jacobians::kAnalytic,
                                       c.measurement, c.information);
        const Pose xi = ToPose(c.gi), xj = ToPose(c.gj);
        const Evaluation e = Evaluate(*cost, xi, xj);
        for (int block = 0; block < 2; ++block) {
          Eigen::Matrix<double, 7, 6, Eigen::RowMajor> plus;
          manifold->PlusJacobian((block == 0 ? xi : xj).data(), plus.data());
          const Eigen::MatrixXd analytic = (block == 0 ? e.d_i : e.d_j) * plus;
          const Eigen::MatrixXd numeric =
              NumericTangentJacobian(*cost, *manifold, xi, xj, block);
          EXPECT_LT(Relative(analytic, numeric), 1e-6) << "block " << block;
        }
      }
    }
  }
}

// ceres::GradientChecker compares each entry of the tangent-space Jacobians
// on its own, so structural zeros (chordal: R ê_x has a zero first column)
// and entries ~1e-9 (tiny errors) fail its element-wise test on
// finite-difference noise alone. Its own verdict is required where no such
// entries exist (the 6-residual objectives at generic errors); everywhere its
// Jacobians must agree block by block in norm.
TEST(EdgeCosts, GradientCheckerPassesWithEachManifold) {
  for (Objective objective : kObjectives) {
    for (PoseParametrization parametrization : kParametrizations) {
      for (const EdgeCase& c : EdgeCases()) {
        if (c.name == "error angle pi-1e-4") continue;  // its steps cross π
        SCOPED_TRACE(std::string(NameOf(objective)) + " × " +
                     std::string(NameOf(parametrization)) + ", " + c.name);
        const auto cost = MakeEdgeCost(objective, Jacobians::kAnalytic,
                                       c.measurement, c.information);
        const auto manifold_i = MakePoseManifold(parametrization);
        const auto manifold_j = MakePoseManifold(parametrization);
        const std::vector<const ceres::Manifold*> manifolds = {
            manifold_i.get(), manifold_j.get()};
        ceres::NumericDiffOptions options;
        const ceres::GradientChecker checker(cost.get(), &manifolds, options);
        const Pose xi = ToPose(c.gi), xj = ToPose(c.gj);
        const double* parameters[2] = {xi.data(), xj.data()};
        ceres::GradientChecker::ProbeResults results;
        const bool element_wise = checker.Probe(parameters, 1e-6, &results);
        if (objective != Objective::kChordal && c.name == "generic") {
          EXPECT_TRUE(element_wise) << results.error_log;
        }
        ASSERT_EQ(results.local_jacobians.size(), 2u);
        for (int block = 0; block < 2; ++block) {
          EXPECT_LT(Relative(results.local_jacobians[block],
                             results.local_numeric_jacobians[block]),
                    1e-6)
              << "block " << block;
        }
      }
    }
  }
}

TEST(EdgeCosts, WeightingUsesTheUpperCholeskyFactor) {
  // r = U e with UᵀU = Ω' (U upper triangular, Eigen's llt().matrixU()),
  // Ω' = SΩS for the log objectives (S = diag(1, 1, 1, ½, ½, ½), written out
  // here) and Ω for g2o, so ‖r‖² = eᵀΩ'e for a fully non-diagonal Ω. The
  // lower factor applied on the left (Ceres' pose_graph_3d example) would
  // give a different value.
  std::mt19937_64 rng(5);
  Matrix6d S = Matrix6d::Identity();
  S.diagonal().tail<3>().setConstant(0.5);
  for (int k = 0; k < 10; ++k) {
    const SE3d gi = RandomPose(&rng), gj = RandomPose(&rng);
    const SE3d measurement =
        gi.Inverse() * gj * se3::Exp(RandomTwist(&rng, 0.5, 0.3));
    const Matrix6d omega = NonDiagonalInformation(&rng);
    const SE3d error = measurement.Inverse() * gi.Inverse() * gj;
    Vec6 e_se3 = se3::Log(error), e_so3r3, e_g2o;
    e_so3r3 << error.translation(), so3::LogQuaternion(error.rotation());
    e_g2o << error.translation(), error.rotation().vec();
    const Matrix6d omega_log = S * omega * S;
    struct {
      Objective objective;
      Vec6 e;
      Matrix6d information;
    } checks[] = {{Objective::kSe3Log, e_se3, omega_log},
                  {Objective::kSo3R3Log, e_so3r3, omega_log},
                  {Objective::kG2o, e_g2o, omega}};
    for (const auto& check : checks) {
      SCOPED_TRACE(std::string(NameOf(check.objective)));
      const auto cost = MakeEdgeCost(check.objective, Jacobians::kAnalytic,
                                     measurement, omega);
      const Pose xi = ToPose(gi), xj = ToPose(gj);
      const double* parameters[2] = {xi.data(), xj.data()};
      Vec6 r;
      cost->Evaluate(parameters, r.data(), nullptr);
      const Eigen::LLT<Matrix6d> llt(check.information);
      const Matrix6d upper = llt.matrixU(), lower = llt.matrixL();
      EXPECT_LT((r - upper * check.e).norm(), 1e-9 * r.norm());
      const double expected = check.e.dot(check.information * check.e);
      EXPECT_NEAR(r.squaredNorm(), expected, 1e-10 * expected);
      EXPECT_GT(std::abs(r.squaredNorm() - (lower * check.e).squaredNorm()),
                1e-6 * expected);
    }
  }
}

TEST(EdgeCosts, ObjectivesAgreeToFirstOrder) {
  // At small errors the log and g2o objectives agree (‖r‖² ratios → 1); the
  // chordal translation term equals theirs for isotropic information, and its
  // rotation term is 4× g2o's (SE-Sync's κ read from g2o's vec(q) block).
  std::mt19937_64 rng(6);
  Matrix6d isotropic = Matrix6d::Zero();
  isotropic.diagonal() << 10, 10, 10, 400, 400, 400;
  for (int k = 0; k < 10; ++k) {
    const SE3d gi = RandomPose(&rng), gj = RandomPose(&rng);
    Vec6 small;
    small << 1e-4 * RandomUnitVector(&rng), 1e-4 * RandomUnitVector(&rng);
    const SE3d measurement = gi.Inverse() * gj * se3::Exp(small);
    const Pose xi = ToPose(gi), xj = ToPose(gj);
    const double* parameters[2] = {xi.data(), xj.data()};
    auto cost_of = [&](Objective o, const Matrix6d& information) {
      Eigen::VectorXd r(ResidualSize(o));
      MakeEdgeCost(o, Jacobians::kAnalytic, measurement, information)
          ->Evaluate(parameters, r.data(), nullptr);
      return r;
    };
    const Matrix6d omega = NonDiagonalInformation(&rng);
    const double g2o = cost_of(Objective::kG2o, omega).squaredNorm();
    EXPECT_NEAR(cost_of(Objective::kSe3Log, omega).squaredNorm() / g2o, 1.0,
                1e-3);
    EXPECT_NEAR(cost_of(Objective::kSo3R3Log, omega).squaredNorm() / g2o, 1.0,
                1e-3);
    const Eigen::VectorXd chordal = cost_of(Objective::kChordal, isotropic);
    const Vec6 g2o_iso = cost_of(Objective::kG2o, isotropic);
    EXPECT_NEAR(
        chordal.head<3>().squaredNorm() / g2o_iso.head<3>().squaredNorm(), 1.0,
        1e-3);
    EXPECT_NEAR(
        chordal.tail<9>().squaredNorm() / g2o_iso.tail<3>().squaredNorm(), 4.0,
        4e-3);
  }
}

TEST(EdgeCosts, RejectsInformationThatIsNotPositiveDefinite) {
  Matrix6d indefinite = Matrix6d::Identity();
  indefinite(0, 3) = indefinite(3, 0) = 2.0;  // blocks PD, full matrix not
  EXPECT_EQ(MakeEdgeCost(Objective::kSe3Log, Jacobians::kAnalytic, SE3d(),
                         indefinite),
            nullptr);
  EXPECT_EQ(
      MakeEdgeCost(Objective::kG2o, Jacobians::kAutodiff, SE3d(), indefinite),
      nullptr);
  // chordal reads only the blocks.
  EXPECT_NE(MakeEdgeCost(Objective::kChordal, Jacobians::kAnalytic, SE3d(),
                         indefinite),
            nullptr);
}

TEST(ObjectiveNames, RoundTrip) {
  for (Objective o : kObjectives) {
    Objective parsed;
    ASSERT_TRUE(ParseName(std::string(NameOf(o)), &parsed));
    EXPECT_EQ(parsed, o);
  }
  Jacobians j = Jacobians::kAnalytic;
  EXPECT_TRUE(ParseName("autodiff", &j));
  EXPECT_EQ(j, Jacobians::kAutodiff);
  EXPECT_FALSE(ParseName("numeric", &j));
  Objective o = Objective::kSe3Log;
  EXPECT_FALSE(ParseName("se3", &o));
}

}  // namespace
}  // namespace liegraph
