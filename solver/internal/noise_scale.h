// The noise the residuals of a solved graph really have, estimated from the
// residuals themselves, for GNC's inlier threshold (InlierScale::kEstimated,
// robust.h; docs/math.md §12).
//
// A file's information can be off by any factor (a front-end that claims
// 10× its real σ), and real data have heavier tails than a Gaussian
// (parking-garage's largest right closure has 379× the squared residual its
// own variance factor predicts on average). Both are read off the kept
// untrusted edges' squared whitened residuals r² at a solution by
// quantiles, so that the wrong closures still among them (up to one in ten)
// do not move the estimate: the model is r² ~ s² · d · F(d, ν), the squared
// norm of a d-variate Student-t of scale s and ν degrees of freedom (ν = ∞:
// s² χ²_d, the information's Gaussian model, scaled). The ratio of the 90 %
// quantile to the median fixes ν (the Gaussian's own ratio, or below, gives
// ν = ∞), the median fixes s², and the inlier threshold is the model's
// quantile at the asked probability. Every piece is a quantile of r², so the
// threshold scales exactly with the information: multiplying every
// information matrix by k multiplies r² and the threshold by k and changes
// no classification.
//
// The residuals at a solution are smaller than the noise where the poses
// absorb it (leverage); the fit takes them as they are, which is what the
// threshold is compared with. Where leverage varies much (sparse planar
// graphs: chains of odometry with few loops) that mixture looks like a heavy
// tail, and the threshold is then more lenient than the noise alone would
// need.
#ifndef LIEGRAPH_SOLVER_INTERNAL_NOISE_SCALE_H_
#define LIEGRAPH_SOLVER_INTERNAL_NOISE_SCALE_H_

#include <vector>

namespace liegraph {
namespace internal {

// I_x(a, b), the regularized incomplete beta function, for a, b > 0 and x
// in [0, 1]; accurate to about 1e-14.
double RegularizedBeta(double a, double b, double x);
// The x with P(X ≤ x) = probability for X ~ F(d1, d2) (probability in
// (0, 1), d1, d2 > 0).
double FQuantile(double probability, double d1, double d2);

// The q-quantile (the order statistic ⌊q (n − 1)⌋) of the finite values
// in `values`, q in [0, 1]; NaN when there are none.
double FiniteQuantile(std::vector<double> values, double q);

struct NoiseFit {
  bool valid = false;  // enough finite residuals to fit
  double scale = 1;    // s²: the information's scale is off by this factor
  // ν; 0 for the Gaussian (ν = ∞).
  double tail_dof = 0;
  // The model's quantile of r² at the probability asked: the threshold.
  double threshold = 0;
  int edges = 0;  // the residuals fitted
};

// Fewer finite residuals than this give no fit (valid false).
inline constexpr int kMinimumNoiseFitEdges = 10;
// ν is looked for in [kMinimumTailDof, kMaximumTailDof]; a ratio heavier
// than kMinimumTailDof's is fitted by it (its quantiles are finite for every
// probability), one lighter than kMaximumTailDof's is the Gaussian.
inline constexpr double kMinimumTailDof = 1.5;
inline constexpr double kMaximumTailDof = 1e4;

// The fit of `squared` (r² of the edges to fit; non-finite ones are left
// out) with d = `dof`, and its threshold at `probability`.
NoiseFit FitResidualNoise(const std::vector<double>& squared, int dof,
                          double probability);

}  // namespace internal
}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_INTERNAL_NOISE_SCALE_H_
