// How far each loop closure is from a start composed along a spanning tree
// of the trusted edges, in its own noise and the tree's, and what that says
// about the information's scale (InlierScale::kEstimated, robust.h;
// docs/math.md §12).
//
// The innovation of an edge i → j against the tree's poses,
// ε = Log(Z⁻¹ X_i⁻¹ X_j), whitened by its covariance to first order:
//
//   m = εᵀ (Σ_Z + A Σ_ij Aᵀ)⁻¹ ε,   A = Ad(X_j⁻¹),
//
// Σ_Z the edge's own covariance over [v; ω], Σ_ij the world-frame
// covariance the tree's edges on the path from i to j add up (each tree
// edge e's noise perturbs the poses below it by Ad(X_to(e)) Σ_e
// Ad(X_to(e))ᵀ; with C_v the sum from the root to v, Σ_ij = C_i + C_j −
// 2 C_lca). A right closure's m is a χ² sample of the edge's degrees of
// freedom whatever the drift its path carries, when the information is
// right; a wrong one's is large.
//
// When the information is not right, and it is often off by different
// factors for translations and rotations (parking-garage's by 80×, the
// high-noise sphere's by 100× the other way), the covariances are α Σ_t +
// β Σ_R + √(αβ) Σ_tR with its translation, rotation and cross blocks. Since
// a loop's rotation error depends on the rotation noise alone, β is read
// off the rotation parts of the innovations, then α off the whole, each by
// a low quantile (kStartInnovationQuantile: the right closures are among the
// smallest even where most closures are wrong) matched to χ²'s. Both scale
// with the information, so a start that divides the information's blocks by
// them sees the same graph whatever the file's absolute scale.
#ifndef LIEGRAPH_SOLVER_INTERNAL_TREE_INNOVATIONS_H_
#define LIEGRAPH_SOLVER_INTERNAL_TREE_INNOVATIONS_H_

#include <vector>

#include "liegraph/core/graph_algorithms.h"
#include "liegraph/core/pose_graph.h"
#include "liegraph/solver/solve.h"

namespace liegraph {
namespace internal {

constexpr double kStartInnovationQuantile = 0.1;
// β is re-estimated over the closures plausible at the one before at most
// this many times.
constexpr int kStartScaleRounds = 10;
// α is looked for within this factor of β (and is β where the innovations
// do not place it there).
constexpr double kMaximumBlockRatio = 1e4;

// The information with its translation block divided by α, its rotation
// block by β and the blocks between by √(αβ): the covariance α Σ_t + β Σ_R
// + √(αβ) Σ_tR. SE3d (g2o's [t; vec(q)]) and SE2d ([x y; θ]).
template <typename Group>
InformationOf<Group> ScaleInformationBlocks(
    const InformationOf<Group>& information, double alpha, double beta);

// The start's noise (InlierScale::kEstimated): α and β, and every edge's m
// at them (0 for the tree's edges, NaN for one whose ends the tree does not
// join). `valid` false (α = β = 1, no innovations) without robust solving,
// with InlierScale::kInformation, or when the trusted edges do not reach
// every vertex or leave fewer than kMinimumStartEdges untrusted edges.
struct StartNoise {
  bool valid = false;
  double translation_scale = 1;  // α
  double rotation_scale = 1;     // β
  std::vector<double> innovations;
};
constexpr int kMinimumStartEdges = 10;
template <typename Group>
StartNoise EstimateStartNoise(const BasicPoseGraph<Group>& graph,
                              const SolveOptions& options,
                              const std::vector<int>& anchors);

// The trusted-tree start's classification (GncStart::kTrustedTree), per
// edge: 1 for an untrusted edge that starts out of the problem. With the
// start's noise: an outlier when its m is above c̄² ·
// kStartInnovationMargin (far even for the drift its path carries: a right
// closure's m is within 3 c̄² on every public graph), and put off to the
// schedule's warm-up when its whitened residual at the tree (`squared`, of
// the information divided by the start's scales) is above the
// kStartFirstQuantile quantile of the others'. A closure of a long loop is
// plausible by its m whatever it measures, since the drift its path
// carries could explain it: only the other closures can tell a right one
// from a wrong one. A first solve from the tree with all of them in at once
// lands in a local minimum (torus3D does) or is pulled by the wrong ones
// (sphere2500 with 70 % random closures: 1030 of them pass the m test);
// with the closures that fit the tree best first (a random closure's
// residual is some 40× a right one's drift there) and the others let back
// in by the warm-up as the solution fits them, neither happens. Without the
// start's noise, as InlierScale::kInformation has it: when its whitened
// residual at the tree is above c̄².
constexpr double kStartInnovationMargin = 4;
constexpr double kStartFirstQuantile = 0.25;
std::vector<char> ClassifyAtTreeStart(const std::vector<char>& trusted,
                                      const std::vector<double>& squared,
                                      double threshold,
                                      const StartNoise& noise);

}  // namespace internal
}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_INTERNAL_TREE_INNOVATIONS_H_
