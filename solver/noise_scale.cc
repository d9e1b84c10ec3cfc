// The residuals' noise model (internal/noise_scale.h).
#include "liegraph/solver/internal/noise_scale.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "liegraph/solver/robust.h"

namespace liegraph {
namespace internal {
namespace {

// The continued fraction of I_x(a, b) (modified Lentz), which converges
// fast for x < (a + 1) / (a + b + 2).
double BetaContinuedFraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300;
  constexpr double kEpsilon = 1e-15;
  double c = 1;
  double d = 1 - (a + b) * x / (a + 1);
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1 / d;
  double h = d;
  for (int m = 1; m <= 500; ++m) {
    const double even = m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m));
    d = 1 + even * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1 + even / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1 / d;
    h *= d * c;
    const double odd =
        -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1));
    d = 1 + odd * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1 + odd / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1) < kEpsilon) break;
  }
  return h;
}

// x^a (1 − x)^b / (a B(a, b)), the fraction's prefactor, in logarithms.
double BetaPrefactor(double a, double b, double x) {
  return std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                  a * std::log(x) + b * std::log1p(-x)) /
         a;
}

// P(X ≤ f) and P(X > f) for X ~ F(d1, d2), each computed where it does not
// cancel.
struct FTail {
  double lower, upper;
};
FTail FDistribution(double f, double d1, double d2) {
  const double a = 0.5 * d1, b = 0.5 * d2;
  const double y = d1 * f / (d1 * f + d2);  // X's beta variable
  const double z = d2 / (d1 * f + d2);      // 1 − y, without cancelling
  if (y < (a + 1) / (a + b + 2)) {
    const double lower =
        BetaPrefactor(a, b, y) * BetaContinuedFraction(a, b, y);
    return {lower, 1 - lower};
  }
  const double upper = BetaPrefactor(b, a, z) * BetaContinuedFraction(b, a, z);
  return {1 - upper, upper};
}

// F's 90 % over its median, which falls with ν to the Gaussian's.
double TailRatio(int dof, double nu) {
  return FQuantile(0.9, dof, nu) / FQuantile(0.5, dof, nu);
}

}  // namespace

double FiniteQuantile(std::vector<double> values, double q) {
  values.erase(std::remove_if(values.begin(), values.end(),
                              [](double v) { return !std::isfinite(v); }),
               values.end());
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto at =
      values.begin() +
      static_cast<std::ptrdiff_t>(q * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), at, values.end());
  return *at;
}

double RegularizedBeta(double a, double b, double x) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  if (x < (a + 1) / (a + b + 2))
    return BetaPrefactor(a, b, x) * BetaContinuedFraction(a, b, x);
  return 1 - BetaPrefactor(b, a, 1 - x) * BetaContinuedFraction(b, a, 1 - x);
}

double FQuantile(double probability, double d1, double d2) {
  // Bisection on log f, each side's probability computed without
  // cancelling, so that tails of 1e-4 and beyond keep full accuracy.
  double low = -60, high = 60;
  for (int k = 0; k < 200 && high - low > 1e-13; ++k) {
    const double middle = 0.5 * (low + high);
    const FTail tail = FDistribution(std::exp(middle), d1, d2);
    const bool below = probability < 0.5 ? tail.lower < probability
                                         : tail.upper > 1 - probability;
    (below ? low : high) = middle;
  }
  return std::exp(0.5 * (low + high));
}

NoiseFit FitResidualNoise(const std::vector<double>& squared, int dof,
                          double probability) {
  NoiseFit fit;
  std::vector<double> values;
  values.reserve(squared.size());
  for (const double r2 : squared)
    if (std::isfinite(r2) && r2 >= 0) values.push_back(r2);
  fit.edges = static_cast<int>(values.size());
  if (fit.edges < kMinimumNoiseFitEdges) return fit;
  const double median = FiniteQuantile(values, 0.5);
  const double upper = FiniteQuantile(values, 0.9);
  if (!(median > 0)) return fit;
  const double ratio = upper / median;
  const double gaussian =
      ChiSquareQuantile(0.9, dof) / ChiSquareQuantile(0.5, dof);
  fit.valid = true;
  if (ratio <= std::max(gaussian, TailRatio(dof, kMaximumTailDof))) {
    fit.scale = median / ChiSquareQuantile(0.5, dof);
    fit.threshold = fit.scale * ChiSquareQuantile(probability, dof);
    return fit;
  }
  double nu = kMinimumTailDof;
  if (ratio < TailRatio(dof, kMinimumTailDof)) {
    double low = std::log(kMinimumTailDof), high = std::log(kMaximumTailDof);
    for (int k = 0; k < 60; ++k) {
      const double middle = 0.5 * (low + high);
      (TailRatio(dof, std::exp(middle)) > ratio ? low : high) = middle;
    }
    nu = std::exp(0.5 * (low + high));
  }
  fit.tail_dof = nu;
  fit.scale = median / (dof * FQuantile(0.5, dof, nu));
  fit.threshold = fit.scale * dof * FQuantile(probability, dof, nu);
  return fit;
}

}  // namespace internal
}  // namespace liegraph
