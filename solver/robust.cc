// The χ² quantile and the closed forms of GNC (robust.h, internal/gnc.h).
#include "liegraph/solver/robust.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

#include "liegraph/solver/internal/gnc.h"
#include "liegraph/solver/internal/noise_scale.h"

namespace liegraph {
namespace {

// The regularised incomplete gamma functions P(a, x) and Q(a, x) = 1 − P:
// the series of P for x < a + 1, else the continued fraction of Q (Lentz),
// both to 1e-15. The one computed directly keeps its relative accuracy
// where the other is close to 1.
struct IncompleteGamma {
  double lower;  // P(a, x)
  double upper;  // Q(a, x)
};
IncompleteGamma RegularizedGamma(double a, double x) {
  if (x <= 0) return {0, 1};
  const double log_prefactor = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1) {
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 1000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::abs(term) < 1e-16 * std::abs(sum)) break;
    }
    const double lower = sum * std::exp(log_prefactor);
    return {lower, 1 - lower};
  }
  const double tiny = 1e-300;
  double b = x + 1 - a, c = 1 / tiny, d = 1 / b, h = d;
  for (int n = 1; n < 1000; ++n) {
    const double an = -n * (n - a);
    b += 2;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1) < 1e-16) break;
  }
  const double upper = std::exp(log_prefactor) * h;
  return {1 - upper, upper};
}

}  // namespace

double ChiSquareQuantile(double probability, int dof) {
  if (!(probability > 0 && probability < 1) || dof < 1)
    return std::numeric_limits<double>::quiet_NaN();
  const double k = dof;
  // below(x): x is below the quantile. Near p = 1 the test compares the tail
  // Q with 1 − p, which keeps the quantile's relative accuracy there.
  const bool tail = probability > 0.5;
  const double tail_probability = 1 - probability;
  auto below = [&](double x) {
    const IncompleteGamma g = RegularizedGamma(k / 2, x / 2);
    return tail ? g.upper > tail_probability : g.lower < probability;
  };
  // Bracket, then bisect: the CDF is increasing, so this cannot fail.
  double low = 0, high = std::max(1.0, k);
  while (below(high)) high *= 2;
  for (int iteration = 0; iteration < 200; ++iteration) {
    const double middle = 0.5 * (low + high);
    (below(middle) ? low : high) = middle;
    if (high - low <= 1e-14 * high) break;
  }
  return 0.5 * (low + high);
}

namespace internal {

double GncWeight(Robust kind, double r2, double mu, double c2) {
  if (kind == Robust::kGncGm) {
    const double ratio = mu * c2 / (r2 + mu * c2);
    return ratio * ratio;
  }
  if (kind != Robust::kGncTls) return 1.0;
  if (r2 * (mu + 1) <= mu * c2) return 1.0;
  if (r2 * mu >= (mu + 1) * c2) return 0.0;
  return std::sqrt(c2 * mu * (mu + 1) / r2) - mu;
}

double GncInitialMu(Robust kind, double max_r2, double c2) {
  if (kind == Robust::kGncGm) return std::max(1.0, 2 * max_r2 / c2);
  // TLS: for r²_max ≤ c̄² every residual is an inlier already; start where
  // the surrogate is convex otherwise.
  if (2 * max_r2 <= c2) return 1.0;
  return c2 / (2 * max_r2 - c2);
}

double GncNextMu(Robust kind, double mu, double step, bool* last) {
  *last = false;
  if (kind == Robust::kGncGm) {
    const double next = std::max(1.0, mu / step);
    *last = next == 1.0;
    return next;
  }
  return mu * step;
}

bool WeightsAreBinary(const std::vector<double>& weights, double tolerance) {
  return std::all_of(weights.begin(), weights.end(), [tolerance](double w) {
    return w <= tolerance || w >= 1 - tolerance;
  });
}

std::vector<int> ReadmissionCandidates(const std::vector<double>& weights,
                                       const std::vector<double>& squared,
                                       const std::vector<char>& trusted,
                                       double threshold) {
  std::vector<int> candidates;
  for (size_t e = 0; e < weights.size(); ++e)
    if (!trusted[e] && weights[e] < 0.5 && std::isfinite(squared[e]) &&
        squared[e] <= kReadmissionBound * threshold)
      candidates.push_back(static_cast<int>(e));
  return candidates;
}

std::vector<int> RemovalCandidates(const std::vector<double>& weights,
                                   const std::vector<double>& squared,
                                   const std::vector<char>& trusted,
                                   double threshold,
                                   const std::vector<char>& exclude) {
  std::vector<int> candidates;
  for (size_t e = 0; e < weights.size(); ++e)
    if (!trusted[e] && (exclude.empty() || !exclude[e]) && weights[e] >= 0.5 &&
        std::isfinite(squared[e]) && squared[e] >= kRemovalFloor * threshold)
      candidates.push_back(static_cast<int>(e));
  const auto larger = [&squared](int a, int b) {
    return squared[a] != squared[b] ? squared[a] > squared[b] : a < b;
  };
  if (candidates.size() > static_cast<size_t>(kMaxRemovalCandidates)) {
    std::nth_element(candidates.begin(),
                     candidates.begin() + kMaxRemovalCandidates,
                     candidates.end(), larger);
    candidates.resize(kMaxRemovalCandidates);
  }
  std::sort(candidates.begin(), candidates.end());
  return candidates;
}

namespace {

// The weights of the next step at μ (1 for trusted edges).
std::vector<double> StepWeights(const GncSchedule& schedule,
                                const std::vector<char>& trusted,
                                const std::vector<double>& squared, double mu) {
  std::vector<double> next(squared.size());
  for (size_t e = 0; e < squared.size(); ++e)
    next[e] = trusted[e] ? 1.0
                         : GncWeight(schedule.kind, squared[e], mu,
                                     schedule.threshold);
  return next;
}

// Σ w r² over the finite residuals.
double FiniteWeightedCost(const std::vector<double>& weights,
                          const std::vector<double>& squared) {
  double cost = 0;
  for (size_t e = 0; e < squared.size(); ++e)
    if (std::isfinite(squared[e])) cost += weights[e] * squared[e];
  return cost;
}

void SetOutcome(std::vector<double> weights, std::vector<double> squared,
                int iterations, double mu, GncOutcome* outcome) {
  outcome->weights = std::move(weights);
  outcome->squared = std::move(squared);
  outcome->iterations = iterations;
  outcome->mu = mu;
}

// Σ min(r², c̄²) over the untrusted edges plus Σ r² over the trusted ones:
// the truncated least-squares cost, of the poses alone.
double TruncatedCost(const std::vector<double>& squared,
                     const std::vector<char>& trusted, double threshold) {
  double cost = 0;
  for (size_t e = 0; e < squared.size(); ++e)
    cost += trusted[e] ? squared[e] : std::min(squared[e], threshold);
  return cost;
}

// Solves once with the `candidates`' weights set to `to` (0 or 1), keeps
// that weight for those where flips(r²_before, r²_after) holds (solving
// again with only them unless that is all of them), and keeps the result if
// Σ min(r², c̄²) fell; else back to the old weights and their solution
// (GncSchedule::checkpoint, or a warm solve of a few iterations). From
// binary *weights with *squared at their solution: on
// return both describe the solution the problem is left at, and *changed
// tells whether a weight changed. An error leaves *weights as they were.
template <typename Flips>
Status TryWeights(
    const GncSchedule& schedule, const std::vector<char>& trusted,
    const std::function<Status(const std::vector<double>&)>& solve,
    const std::function<std::vector<double>()>& residuals,
    const std::vector<int>& candidates, double to, const Flips& flips,
    std::vector<double>* weights, std::vector<double>* squared, bool* changed) {
  *changed = false;
  if (candidates.empty()) return Status::Ok();
  std::vector<double> trial = *weights;
  for (const int e : candidates) trial[e] = to;
  const std::function<void()> restore =
      schedule.checkpoint ? schedule.checkpoint() : nullptr;
  Status status = solve(trial);
  if (!status.ok()) return status;
  std::vector<double> after = residuals();
  std::vector<double> next = *weights;
  bool all = true;
  for (const int e : candidates) {
    const bool flip = flips((*squared)[e], after[e]);
    if (flip) next[e] = to;
    *changed = *changed || flip;
    all = all && flip;
  }
  if (*changed && !all) {
    status = solve(next);
    if (!status.ok()) return status;
    after = residuals();
  }
  if (*changed && TruncatedCost(after, trusted, schedule.threshold) <
                      TruncatedCost(*squared, trusted, schedule.threshold)) {
    *weights = std::move(next);
    *squared = std::move(after);
    return Status::Ok();
  }
  // Nothing changed, or the first-order screen misjudged.
  *changed = false;
  if (restore) {
    restore();  // *squared is still that solution's
    return Status::Ok();
  }
  status = solve(*weights);
  if (!status.ok()) return status;
  *squared = residuals();
  return Status::Ok();
}

// The readmission step (gnc.h): single edges (ReadmissionCandidates), the
// groups of GncSchedule::consistent_groups, then the kept edges that may
// cost more than they save (RemovalCandidates, not those let in just now);
// *changed tells whether any weight changed.
Status Readmit(const GncSchedule& schedule, const std::vector<char>& trusted,
               const std::function<Status(const std::vector<double>&)>& solve,
               const std::function<std::vector<double>()>& residuals,
               std::vector<double>* weights, std::vector<double>* squared,
               bool* changed) {
  const double c2 = schedule.threshold;
  const std::vector<double> before = *weights;
  // In when √(r_p² r_i²) ≤ c̄²; out when √(r_i² r_p²) > c̄² (the removal's
  // "before" is r_i).
  const auto pays_in = [c2](double predicted, double included) {
    return std::sqrt(predicted * included) <= c2;
  };
  const auto may_pay_out = [c2](double included, double predicted) {
    return std::sqrt(predicted * included) > c2;
  };
  Status status =
      TryWeights(schedule, trusted, solve, residuals,
                 ReadmissionCandidates(*weights, *squared, trusted, c2), 1.0,
                 pays_in, weights, squared, changed);
  if (!status.ok()) return status;
  if (schedule.consistent_groups) {
    const auto fits = [c2](double, double included) { return included <= c2; };
    // Disjoint, and all held out after the single edges' step.
    const std::vector<std::vector<int>> groups =
        schedule.consistent_groups(*weights);
    for (size_t g = 0;
         g < groups.size() && g < static_cast<size_t>(kMaxReadmittedGroups);
         ++g) {
      bool group_changed = false;
      status = TryWeights(schedule, trusted, solve, residuals, groups[g], 1.0,
                          fits, weights, squared, &group_changed);
      if (!status.ok()) return status;
      *changed = *changed || group_changed;
    }
  }
  std::vector<char> let_in(weights->size(), 0);
  for (size_t e = 0; e < let_in.size(); ++e)
    let_in[e] = (*weights)[e] != before[e];
  bool removed = false;
  status =
      TryWeights(schedule, trusted, solve, residuals,
                 RemovalCandidates(*weights, *squared, trusted, c2, let_in),
                 0.0, may_pay_out, weights, squared, &removed);
  *changed = *changed || removed;
  return status;
}

}  // namespace

Status RunGncSchedule(
    const GncSchedule& schedule, const std::vector<char>& trusted,
    std::vector<double> squared,
    const std::function<Status(const std::vector<double>&)>& solve,
    const std::function<std::vector<double>()>& residuals,
    const std::function<void(int, double, const std::vector<double>&,
                             const std::vector<double>&)>& on_step,
    GncOutcome* outcome) {
  constexpr double kBinaryTolerance = 1e-4;  // GTSAM's default
  // Weights that moved less than this are the same weights: no new solve.
  constexpr double kUnchanged = 1e-6;
  double previous_cost = HUGE_VAL;
  const size_t m = squared.size();
  double max_squared = 0;
  for (size_t e = 0; e < m; ++e)
    if (!trusted[e] && std::isfinite(squared[e]))
      max_squared = std::max(max_squared, squared[e]);
  double mu = schedule.initial_mu.value_or(
      GncInitialMu(schedule.kind, max_squared, schedule.threshold));
  std::vector<double> weights(m, -1.0);  // no solve with these yet
  int iteration = 0;
  bool readmission_done = false;
  while (iteration < schedule.max_iterations) {
    ++iteration;
    std::vector<double> next = StepWeights(schedule, trusted, squared, mu);
    double moved = 0;
    for (size_t e = 0; e < m; ++e)
      moved = std::max(moved, std::abs(next[e] - weights[e]));
    const bool unchanged = moved <= kUnchanged;
    if (!unchanged) {
      weights = std::move(next);
      const Status status = solve(weights);
      if (status.code() == StatusCode::kCancelled) {
        // Stopped by the caller: the outcome is where the solve stopped.
        SetOutcome(std::move(weights), residuals(), iteration, mu, outcome);
        return status;
      }
      if (!status.ok()) return status;
      squared = residuals();
    }
    if (on_step) on_step(iteration, mu, weights, squared);
    const bool binary = schedule.kind == Robust::kGncTls &&
                        WeightsAreBinary(weights, kBinaryTolerance);
    if (binary && unchanged) {
      if (!schedule.readmit || readmission_done ||
          iteration >= schedule.max_iterations)
        break;
      readmission_done = true;
      ++iteration;
      bool changed = false;
      const Status status = Readmit(schedule, trusted, solve, residuals,
                                    &weights, &squared, &changed);
      if (status.code() == StatusCode::kCancelled) {
        SetOutcome(std::move(weights), residuals(), iteration, mu, outcome);
        return status;
      }
      if (!status.ok()) return status;
      if (on_step) on_step(iteration, mu, weights, squared);
      if (!changed) break;
      continue;  // the schedule goes on from the changed solution
    }
    // GM at its last μ: converged when the weighted cost stops moving
    // (GTSAM's relative cost tolerance).
    const double cost = FiniteWeightedCost(weights, squared);
    if (schedule.kind == Robust::kGncGm && mu == 1.0 &&
        (unchanged ||
         std::abs(cost - previous_cost) <= schedule.cost_tolerance * cost))
      break;
    previous_cost = cost;
    bool last = false;
    mu = GncNextMu(schedule.kind, mu, schedule.mu_step, &last);
  }
  SetOutcome(std::move(weights), std::move(squared), iteration, mu, outcome);
  return Status::Ok();
}

// GroupTest's limit for a group of k edges.
double GroupLimit(const GroupTest& test, int k) {
  const double d = test.dof;
  const double gaussian =
      test.scale * ChiSquareQuantile(test.probability, test.dof * k);
  if (test.tail_dof == 0) return std::max(test.floor, gaussian);
  const double nu = test.tail_dof;
  const double variance = nu / (nu - 2);
  const double rarer = 1 - (1 - test.probability) / k;
  const double largest = d * FQuantile(rarer, d, nu) + (k - 1) * d * variance;
  return std::max({test.floor, gaussian * variance, test.scale * largest});
}

Status RejectInconsistentGroups(
    const GroupTest& test, const std::vector<char>& trusted,
    const std::function<Status(const std::vector<double>&)>& solve,
    const std::function<std::vector<double>()>& residuals,
    std::vector<double>* weights, std::vector<double>* squared, int* rejected) {
  *rejected = 0;
  if (test.tail_dof > 0 && test.tail_dof <= 2) return Status::Ok();
  std::vector<double> kept;
  for (size_t e = 0; e < squared->size(); ++e)
    if (!trusted[e] && (*weights)[e] >= 0.5 && std::isfinite((*squared)[e]))
      kept.push_back((*squared)[e]);
  if (kept.empty()) return Status::Ok();
  std::nth_element(kept.begin(), kept.begin() + kept.size() / 2, kept.end());
  const double median = kept[kept.size() / 2];
  // The suspects, most suspicious first.
  std::vector<std::pair<double, std::vector<int>>> suspects;
  for (std::vector<int>& group : test.kept_groups(*weights)) {
    if (group.size() < 2 || group.size() > size_t{kMaxTestedGroupSize})
      continue;
    double mean = 0;
    for (const int e : group) mean += (*squared)[e];
    mean /= static_cast<double>(group.size());
    if (mean >= median) suspects.emplace_back(mean, std::move(group));
  }
  std::sort(suspects.begin(), suspects.end(),
            [](const auto& a, const auto& b) { return a.first > b.first; });
  int passed = 0;  // groups tested and kept
  // Σ r² of the edges in the solution: the least-squares cost it minimises.
  const auto cost = [&](const std::vector<double>& w,
                        const std::vector<double>& r2) {
    double sum = 0;
    for (size_t e = 0; e < r2.size(); ++e)
      if (w[e] >= 0.5 && std::isfinite(r2[e])) sum += r2[e];
    return sum;
  };
  double with = cost(*weights, *squared);
  for (const auto& [mean, group] : suspects) {
    if (passed >= kMaxGroupTests) break;
    const std::function<void()> restore =
        test.checkpoint ? test.checkpoint() : std::function<void()>();
    std::vector<double> trial = *weights;
    for (const int e : group) trial[e] = 0;
    Status status = solve(trial);
    if (!status.ok()) return status;
    std::vector<double> after = residuals();
    const double without = cost(trial, after);
    const double limit = GroupLimit(test, static_cast<int>(group.size()));
    if (with - without > limit) {
      *weights = std::move(trial);
      *squared = std::move(after);
      with = without;
      *rejected += static_cast<int>(group.size());
      continue;
    }
    ++passed;
    if (restore) {
      restore();
    } else {
      status = solve(*weights);
      if (!status.ok()) return status;
      *squared = residuals();
      with = cost(*weights, *squared);
    }
  }
  return Status::Ok();
}

}  // namespace internal
}  // namespace liegraph
