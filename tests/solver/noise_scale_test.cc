// The residual-noise fit behind InlierScale::kEstimated
// (internal/noise_scale.h): the incomplete beta function and F quantiles
// against closed forms and independently computed values, and the fit's
// scale, tail and threshold on samples drawn from its own model.
#include "liegraph/solver/internal/noise_scale.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "liegraph/solver/robust.h"

namespace liegraph {
namespace internal {
namespace {

TEST(RegularizedBetaTest, ClosedForms) {
  for (const double x : {0.0, 1e-6, 0.1, 0.37, 0.5, 0.9, 1 - 1e-9, 1.0}) {
    EXPECT_NEAR(RegularizedBeta(1, 1, x), x, 1e-14) << x;
    // I_x(a, 1) = x^a and I_x(1, b) = 1 − (1 − x)^b.
    EXPECT_NEAR(RegularizedBeta(3.5, 1, x), std::pow(x, 3.5), 1e-14) << x;
    EXPECT_NEAR(RegularizedBeta(1, 7.25, x), 1 - std::pow(1 - x, 7.25), 1e-14)
        << x;
    // Symmetry: I_x(a, b) = 1 − I_{1−x}(b, a).
    EXPECT_NEAR(RegularizedBeta(2.5, 9, x), 1 - RegularizedBeta(9, 2.5, 1 - x),
                1e-14)
        << x;
  }
  // scipy.special.betainc(3, 13.25, 0.3).
  EXPECT_NEAR(RegularizedBeta(3, 13.25, 0.3), 0.8806102616253696, 1e-13);
}

// P(X ≤ x) for X ~ F(2, d2) in closed form: 1 − (1 + 2x/d2)^(−d2/2).
double FTwoCdf(double x, double d2) {
  return 1 - std::pow(1 + 2 * x / d2, -d2 / 2);
}

TEST(FQuantileTest, InvertsTheDistribution) {
  for (const double d2 : {1.5, 3.0, 26.5, 1e3})
    for (const double p : {1e-4, 0.1, 0.5, 0.9, 0.9999})
      EXPECT_NEAR(FTwoCdf(FQuantile(p, 2, d2), d2), p, 1e-12)
          << "d2 " << d2 << " p " << p;
  // scipy.stats.f.ppf.
  EXPECT_NEAR(FQuantile(0.9999, 6, 2), 9999.333325926658, 1e-8 * 9999);
  EXPECT_NEAR(FQuantile(0.5, 6, 26.5), 0.9144188482153902, 1e-12);
  EXPECT_NEAR(FQuantile(0.9, 6, 5), 3.4045065849849685, 1e-12);
  // d1 F(d1, ν) tends to χ²_d1 as ν grows.
  EXPECT_NEAR(6 * FQuantile(0.9999, 6, 1e7), ChiSquareQuantile(0.9999, 6),
              1e-4);
}

// n draws of s² · d · F(d, ν) (ν = 0: s² χ²_d).
std::vector<double> Draws(int n, int d, double s2, double nu, unsigned seed) {
  std::mt19937 random(seed);
  std::chi_squared_distribution<double> numerator(d);
  std::chi_squared_distribution<double> denominator(nu > 0 ? nu : 1);
  std::vector<double> out;
  for (int k = 0; k < n; ++k) {
    const double chi2 = numerator(random);
    out.push_back(s2 * (nu > 0 ? chi2 / (denominator(random) / nu) : chi2));
  }
  return out;
}

TEST(FitResidualNoiseTest, GaussianResidualsGiveTheScaleAndChiSquare) {
  const std::vector<double> squared = Draws(20000, 6, 0.01, 0, 1);
  const NoiseFit fit = FitResidualNoise(squared, 6, 0.9999);
  ASSERT_TRUE(fit.valid);
  EXPECT_EQ(fit.edges, 20000);
  EXPECT_NEAR(fit.scale, 0.01, 0.0005);
  // Light tail: the Gaussian, or a ν so large it is one.
  EXPECT_TRUE(fit.tail_dof == 0 || fit.tail_dof > 200) << fit.tail_dof;
  EXPECT_NEAR(fit.threshold, 0.01 * ChiSquareQuantile(0.9999, 6), 0.05 * 0.27);
}

TEST(FitResidualNoiseTest, HeavyTailsAreFittedByTheirDegreesOfFreedom) {
  const std::vector<double> squared = Draws(40000, 3, 2.0, 5, 2);
  const NoiseFit fit = FitResidualNoise(squared, 3, 0.999);
  ASSERT_TRUE(fit.valid);
  EXPECT_NEAR(fit.scale, 2.0, 0.1);
  EXPECT_NEAR(fit.tail_dof, 5, 1);
  // The model's own quantile, far above the Gaussian's.
  EXPECT_NEAR(fit.threshold / (3 * 2.0 * FQuantile(0.999, 3, 5)), 1, 0.15);
  EXPECT_GT(fit.threshold, 2 * 2.0 * ChiSquareQuantile(0.999, 3));
}

TEST(FitResidualNoiseTest, ScalesExactlyWithTheInformation) {
  std::vector<double> squared = Draws(500, 6, 1.0, 8, 3);
  // One in ten wrong, far out: they must not move the fit much.
  for (int k = 0; k < 50; ++k) squared.push_back(1e4 * (k + 1));
  const NoiseFit one = FitResidualNoise(squared, 6, 0.9999);
  ASSERT_TRUE(one.valid);
  for (const double factor : {1e-2, 1e-1, 10.0, 1e2}) {
    std::vector<double> scaled = squared;
    for (double& r2 : scaled) r2 *= factor;
    const NoiseFit fit = FitResidualNoise(scaled, 6, 0.9999);
    EXPECT_NEAR(fit.scale / (factor * one.scale), 1, 1e-12) << factor;
    EXPECT_NEAR(fit.threshold / (factor * one.threshold), 1, 1e-12) << factor;
    EXPECT_NEAR(fit.tail_dof, one.tail_dof, 1e-6 * (1 + one.tail_dof))
        << factor;
  }
  // Without the wrong ones, about the same fit.
  const NoiseFit clean = FitResidualNoise(
      std::vector<double>(squared.begin(), squared.begin() + 500), 6, 0.9999);
  EXPECT_NEAR(one.scale / clean.scale, 1, 0.25);
}

TEST(FitResidualNoiseTest, TooFewOrNonFiniteResidualsGiveNoFit) {
  std::vector<double> squared(kMinimumNoiseFitEdges - 1, 1.0);
  EXPECT_FALSE(FitResidualNoise(squared, 6, 0.99).valid);
  squared.push_back(std::nan(""));
  squared.push_back(INFINITY);
  EXPECT_FALSE(FitResidualNoise(squared, 6, 0.99).valid);
  squared.push_back(2.0);
  const NoiseFit fit = FitResidualNoise(squared, 6, 0.99);
  EXPECT_TRUE(fit.valid);
  EXPECT_EQ(fit.edges, kMinimumNoiseFitEdges);
  EXPECT_TRUE(std::isfinite(fit.threshold));
}

}  // namespace
}  // namespace internal
}  // namespace liegraph
