// The closed forms of graduated non-convexity (see robust.h): each edge's
// weight from its squared whitened residual r² and the control parameter μ,
// where μ starts and how it moves, and when the weights have converged.
// With c̄² the inlier threshold:
//
//   TLS: w = 1                          for r² ≤ μ/(μ+1) c̄²
//        w = c̄ √(μ(μ+1)) / |r| − μ      in between
//        w = 0                          for r² ≥ (μ+1)/μ c̄²
//        μ₀ = c̄² / (2 r²_max − c̄²), μ ← μ·step (step > 1); the surrogate
//        tends to the truncated quadratic as μ → ∞.
//   GM:  w = (μ c̄² / (r² + μ c̄²))²
//        μ₀ = 2 r²_max / c̄², μ ← μ/step down to 1, where the surrogate is
//        the Geman–McClure cost itself.
//
// r²_max is the largest squared residual of the edges that are not trusted,
// at the start.
#ifndef LIEGRAPH_SOLVER_INTERNAL_GNC_H_
#define LIEGRAPH_SOLVER_INTERNAL_GNC_H_

#include <functional>
#include <optional>
#include <vector>

#include "liegraph/core/status.h"
#include "liegraph/solver/robust.h"

namespace liegraph {
namespace internal {

double GncWeight(Robust kind, double squared_residual, double mu,
                 double threshold);
double GncInitialMu(Robust kind, double max_squared_residual, double threshold);
// μ after one step; *last is set when this was the last value of the
// schedule (GM: μ reached 1).
double GncNextMu(Robust kind, double mu, double step, bool* last);

// TLS: every weight within `tolerance` of 0 or 1.
bool WeightsAreBinary(const std::vector<double>& weights, double tolerance);

// The schedule itself, for any weighted least-squares problem (the chordal
// stages' linear ones, the nonlinear one on Ceres):
//   repeat: w_e ← weight(r²_e, μ) (1 for trusted edges); if w changed,
//           solve the problem weighted by w and take its residuals r²;
//           μ ← next(μ)
//   until TLS: w binary and unchanged (with GncSchedule::readmit, after
//   one readmission step that changed a weight, until that again); GM:
//   μ = 1 and w unchanged; or max_iterations steps.
// A weighted solve leaves out an edge weighted below this (unless it is
// trusted or needed to keep the graph connected): its weight is 0 (TLS), or
// it belongs to a residual beyond about 10 c̄ √μ (GM), whose loss is within
// 1 % of its ceiling μ c̄² and whose slope is below 1 % of an inlier's. With
// outliers all held, their random pairs fill in the factorization: 1225
// added to sphere2500 took each GM iteration from 0.03 s to 0.65 s.
constexpr double kInactiveWeight = 1e-4;

struct GncSchedule {
  Robust kind = Robust::kGncTls;
  double threshold = 0;  // c̄², on the problem's own squared residuals
  double mu_step = 1.4;
  int max_iterations = 100;
  // Where μ starts; unset: GncInitialMu of the largest untrusted r².
  std::optional<double> initial_mu;
  // GM at μ = 1 stops when Σ w r² moves by less than this, relatively.
  double cost_tolerance = 1e-5;
  // TLS: once the weights are binary and unchanged, one readmission step
  // (ReadmissionCandidates, the groups below, RemovalCandidates); the
  // schedule goes on from it if it changed a weight.
  bool readmit = false;
  // With readmit: groups of held-out edges to try together, from the
  // weights at the current solution (ConsistentHeldOutGroups,
  // internal/consistent_groups.h); empty: single edges only.
  std::function<std::vector<std::vector<int>>(const std::vector<double>&)>
      consistent_groups;
  // With readmit: saves the problem's state now (its solution and what
  // the last solve left) and returns what puts it back, so that a trial
  // the truncated cost turns down costs no solve back; unset: solved back
  // from the trial's solution with the old weights.
  std::function<std::function<void()>()> checkpoint;
};

// TLS's binary weights are a fixed point of the schedule, and so can hold
// out an inlier whose residual only falls below c̄² when the solution fits
// it: at the solution without edge e its whitened residual is the
// prediction r_p, with it r_i = S⁻¹ r_p (S = I + J P Jᵀ its innovation
// covariance, to first order), so the schedule never lets it back in. The
// truncated least-squares cost Σ min(r², c̄²) is lower with it when
// including it costs the others and it less than c̄²; that cost is
// r_pᵀ S⁻¹ r_p = r_pᵀ r_i ≤ |r_p| |r_i| (Cauchy–Schwarz; equal in one
// dimension). Readmission therefore solves once with every candidate in
// and keeps those whose bound √(r_p² r_i²) is at most c̄² (sufficient, not
// necessary), solves again with only them unless that is all of them, and
// puts the old weights back if Σ min(r², c̄²) (trusted edges at r²) did not
// fall after all: the bound is per edge and first-order. On generated
// spheres and grids without wrong closures the edges concerned are right
// closures whose noise draw sits at the threshold (r_p² ≈ 55, r_i² ≈ 13
// for c̄² = 27.86).
//
// The candidates: untrusted edges of TLS weight 0 (below ½) whose finite r²
// is at most kReadmissionBound · c̄². A larger prediction residual could
// only be kept by a residual below c̄²/kReadmissionBound once it is in, an
// innovation covariance above kReadmissionBound in its direction.
constexpr double kReadmissionBound = 4;
//
// Group readmission: a group of held-out edges that agree with each other
// (GncSchedule::consistent_groups) may each predict far beyond that bound
// and still lower the truncated cost together (the right closures of a
// loop the start's drift left open). Each of the kMaxReadmittedGroups
// largest groups in turn is solved in; its edges whose r² is then at most
// c̄² stay in (solved again without the others, if some did not fit), and
// the result is kept if Σ min(r², c̄²) fell, else the weights before it
// come back. The groups are found with a consistency bound of
// kReadmissionBound · c̄².
constexpr int kMaxReadmittedGroups = 4;
std::vector<int> ReadmissionCandidates(const std::vector<double>& weights,
                                       const std::vector<double>& squared,
                                       const std::vector<char>& trusted,
                                       double threshold);

// Removal, the mirror image: a wrong closure the solution bent itself to
// fit (r_i² below c̄², r_p² far above). Holding a kept edge out changes the
// truncated cost by c̄² − r_iᵀ r_p to first order (taking a measurement out
// lowers the least-squares cost by r_iᵀ r_p), which can only be negative
// when √(r_i² r_p²) > c̄²: that screens, the truncated cost decides. The
// candidates, the kMaxRemovalCandidates kept untrusted edges of largest
// r_i², at least kRemovalFloor · c̄² (the mirror of kReadmissionBound) and
// not changed earlier in the same step, are held out together once; those
// past the screen stay out (solved again with the others back in, unless
// none are), and the result is kept if Σ min(r², c̄²) fell. On torus3D with
// 70 % wrong closures (seed 1) one such closure, 3.5 m and 30° off the
// outlier-free solution, was fitted at r² = 8.7 for c̄² = 27.86, the third
// largest r² of the kept closures.
constexpr double kRemovalFloor = 0.25;
constexpr int kMaxRemovalCandidates = 32;
// `exclude` (empty: none) marks edges that are no candidates.
std::vector<int> RemovalCandidates(const std::vector<double>& weights,
                                   const std::vector<double>& squared,
                                   const std::vector<char>& trusted,
                                   double threshold,
                                   const std::vector<char>& exclude = {});

struct GncOutcome {
  std::vector<double> weights;
  std::vector<double> squared;  // r² at the last solve
  int iterations = 0;
  double mu = 0;  // the last μ used
};

// Groups of kept closures judged together (InlierScale::kEstimated, after a
// TLS schedule): wrong closures that agree with each other and with the
// odometry (perceptual aliasing: one stretch of the trajectory closed onto
// another with one wrong offset) bend a loosely tied graph until each of
// them fits, and each then passes the per-edge test, which charges a group
// of k at most k c̄² for the bending it causes. Judged as one measurement,
// a right group's innovation (what letting it in adds to the others'
// least-squares cost, which a solve without it measures) is s² χ²_{d k}, and
// its quantile at the inlier probability is far below k c̄² (for k = 10, d =
// 6: 104 against 279). The limit is at least one edge's threshold, and
// allows for a heavy tail (GroupTest::tail_dof). The candidates: groups of kept
// untrusted closures that agree at the solution (GroupTest::kept_groups), of 2
// to kMaxTestedGroupSize edges, whose mean r² is at least the median of the
// kept untrusted edges' (the bending keeps a wrong group's residuals up),
// most suspicious first; each is held out and solved without, and stays out
// if its innovation is above the quantile. The tests stop once
// kMaxGroupTests groups have passed.
constexpr int kMaxTestedGroupSize = 50;
constexpr int kMaxGroupTests = 8;
struct GroupTest {
  double probability = 0.9999;  // of χ²_{d k}
  int dof = 6;                  // d
  double scale = 1;             // s²: the quantile's scale
  // ν of the noise's tail (internal/noise_scale.h; 0: Gaussian). A sum of
  // k heavy-tailed innovations exceeds a high quantile mostly through its
  // largest term: the limit is then also s² (d F_{1−(1−p)/k}(d, ν) + (k −
  // 1) d ν/(ν − 2)), the k-fold rarer quantile of one plus the mean of the
  // others (no test where ν ≤ 2, whose mean is infinite), and the
  // Gaussian's is scaled by the variance's ν/(ν − 2).
  double tail_dof = 0;
  double floor = 0;  // the limit is at least this (one edge's threshold)
  std::function<std::vector<std::vector<int>>(const std::vector<double>&)>
      kept_groups;
  std::function<std::function<void()>()> checkpoint;
};
// From binary *weights with *squared (r²) at their solution; `solve` and
// `residuals` as for RunGncSchedule. On return both describe the solution
// the problem is left at; *rejected counts the edges held out.
Status RejectInconsistentGroups(
    const GroupTest& test, const std::vector<char>& trusted,
    const std::function<Status(const std::vector<double>&)>& solve,
    const std::function<std::vector<double>()>& residuals,
    std::vector<double>* weights, std::vector<double>* squared, int* rejected);

// Whether an edge counts as an outlier at the schedule's end: a TLS weight
// below ½; a GM residual above the threshold (its weight never reaches 0).
inline bool IsGncOutlier(Robust kind, double weight, double squared,
                         double threshold) {
  return kind == Robust::kGncTls ? weight < 0.5 : squared > threshold;
}
// `solve(weights)` solves the weighted problem; `residuals()` gives r² at
// its solution; `on_step(iteration, mu, weights, squared)`, with r² at the
// step's solution, may be empty (a readmission step is one iteration).
// `squared` is r² at the start. A cancelled error from `solve` (the caller
// asked to stop) ends the schedule with that error and *outcome filled in
// at the weights of that solve, except during readmission, where they are
// the weights from before the attempt under way (while the poses and r²
// are those of its trial).
Status RunGncSchedule(
    const GncSchedule& schedule, const std::vector<char>& trusted,
    std::vector<double> squared,
    const std::function<Status(const std::vector<double>&)>& solve,
    const std::function<std::vector<double>()>& residuals,
    const std::function<void(int, double, const std::vector<double>&,
                             const std::vector<double>&)>& on_step,
    GncOutcome* outcome);

}  // namespace internal
}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_INTERNAL_GNC_H_
