// The Stiefel manifold St(d, r) (manifold/stiefel.h): Ceres' manifold
// invariants (Plus/Minus inverse of each other, both Jacobians against
// Ridders' numeric differences) at random points for d = 2, 3 and r from d
// to d + 3; the retraction stays on the manifold, is second order
// (Y + ξ − ½ Y ξᵀξ up to O(t³)), keeps det at r = d; the tangent basis is
// tangent and orthogonal; Project is the nearest point (against the SVD's
// U Vᵀ); bad sizes are refused.
#include "liegraph/manifold/stiefel.h"

#include <ceres/manifold_test_utils.h>
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <Eigen/SVD>
#include <random>
#include <stdexcept>
#include <tuple>

namespace liegraph {
namespace {

using ceres::Vector;
using Eigen::MatrixXd;
using Eigen::VectorXd;

MatrixXd RandomStiefel(int d, int r, std::mt19937* rng) {
  std::normal_distribution<double> normal;
  MatrixXd A(r, d);
  for (int k = 0; k < A.size(); ++k) A.data()[k] = normal(*rng);
  return stiefel::Project(A);
}

VectorXd RandomVector(int size, double scale, std::mt19937* rng) {
  std::normal_distribution<double> normal(0, scale);
  VectorXd v(size);
  for (int k = 0; k < size; ++k) v(k) = normal(*rng);
  return v;
}

class StiefelTest : public ::testing::TestWithParam<std::tuple<int, int>> {
 protected:
  int d() const { return std::get<0>(GetParam()); }
  int r() const { return d() + std::get<1>(GetParam()); }
};

TEST_P(StiefelTest, SatisfiesCeresManifoldInvariants) {
  const StiefelManifold manifold(d(), r());
  std::mt19937 rng(17 * d() + r());
  for (int trial = 0; trial < 10; ++trial) {
    const MatrixXd Y = RandomStiefel(d(), r(), &rng);
    const Vector x = Eigen::Map<const Vector>(Y.data(), Y.size());
    const Vector delta = RandomVector(manifold.TangentSize(), 0.3, &rng);
    const MatrixXd Z =
        stiefel::Retract(Y, RandomVector(manifold.TangentSize(), 0.3, &rng));
    const Vector y = Eigen::Map<const Vector>(Z.data(), Z.size());
    using namespace ceres;  // NOLINT(build/namespaces): required by the 2.1
                            // macro
    EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(manifold, x, delta, y, 1e-8);
  }
}

TEST_P(StiefelTest, RetractionStaysOnTheManifoldAndIsSecondOrder) {
  std::mt19937 rng(5 * d() + r());
  for (int trial = 0; trial < 10; ++trial) {
    const MatrixXd Y = RandomStiefel(d(), r(), &rng);
    const VectorXd delta =
        RandomVector(stiefel::TangentSize(d(), r()), 1.0, &rng);
    const MatrixXd big = stiefel::Retract(Y, 3 * delta);
    EXPECT_LT((big.transpose() * big - MatrixXd::Identity(d(), d())).norm(),
              1e-12);
    const MatrixXd xi = stiefel::TangentVector(Y, delta);
    // Second order: the error of Y + tξ − ½ t² Y ξᵀξ falls as t³.
    double previous = 0;
    for (const double t : {1e-1, 1e-2}) {
      const MatrixXd model = Y + t * xi - 0.5 * t * t * Y * xi.transpose() * xi;
      const double error = (stiefel::Retract(Y, t * delta) - model).norm();
      if (previous > 0) {
        EXPECT_LT(error, previous * 2e-3);
      }
      previous = error;
    }
    if (r() == d()) {
      EXPECT_NEAR(big.determinant(), Y.determinant(), 1e-12);
    }
  }
}

TEST_P(StiefelTest, TangentBasisIsTangentAndOrthogonal) {
  std::mt19937 rng(11 * d() + r());
  const MatrixXd Y = RandomStiefel(d(), r(), &rng);
  const MatrixXd basis = stiefel::TangentBasis(Y);
  ASSERT_EQ(basis.cols(), stiefel::TangentSize(d(), r()));
  for (int k = 0; k < basis.cols(); ++k) {
    const MatrixXd xi =
        Eigen::Map<const MatrixXd>(basis.col(k).data(), r(), d());
    EXPECT_LT((Y.transpose() * xi + xi.transpose() * Y).norm(), 1e-12);
  }
  // Ω's columns have norm √2 (Y[e]× has two ±1 entries), K's norm 1.
  const MatrixXd gram = basis.transpose() * basis;
  const int skew = d() * (d() - 1) / 2;
  for (int a = 0; a < gram.rows(); ++a)
    for (int b = 0; b < gram.cols(); ++b)
      EXPECT_NEAR(gram(a, b), a != b ? 0.0 : (a < skew ? 2.0 : 1.0), 1e-12);
}

TEST_P(StiefelTest, ProjectIsTheNearestPoint) {
  std::mt19937 rng(3 * d() + r());
  const MatrixXd A = RandomVector(r() * d(), 1.0, &rng).reshaped(r(), d());
  const Eigen::JacobiSVD<MatrixXd> svd(
      A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  EXPECT_LT(
      (stiefel::Project(A) - svd.matrixU() * svd.matrixV().transpose()).norm(),
      1e-12);
}

INSTANTIATE_TEST_SUITE_P(DimensionsAndRanks, StiefelTest,
                         ::testing::Combine(::testing::Values(2, 3),
                                            ::testing::Values(0, 1, 3)));

TEST(StiefelManifold, RefusesBadSizes) {
  EXPECT_THROW(StiefelManifold(4, 5), std::invalid_argument);
  EXPECT_THROW(StiefelManifold(3, 2), std::invalid_argument);
}

TEST(StiefelManifold, InverseRetractFailsWhereNoTangentVectorReaches) {
  MatrixXd Y = MatrixXd::Zero(6, 3), Z = MatrixXd::Zero(6, 3);
  Y.topRows(3).setIdentity();
  Z.bottomRows(3).setIdentity();
  VectorXd delta;
  EXPECT_FALSE(stiefel::InverseRetract(Y, Z, &delta));
  // −Y solves the equation with P = −I, which no tangent vector gives.
  EXPECT_FALSE(stiefel::InverseRetract(Y, -Y, &delta));
}

}  // namespace
}  // namespace liegraph
