// Planar pose graphs (PoseGraph2D: SE(2) poses [x y θ], EDGE_SE2
// information over [x, y, θ]): the objectives, the metrics, the
// initialisations and SolvePlanar(), the planar twin of Solve().
//
// Objectives, with E = Z⁻¹ g_i⁻¹ g_j and Ω = LᵀL (L upper triangular):
// clang-format off
//   se2log   r = L Log_SE2(E)
//   g2o      r = L [t(E); θ(E)], θ(E) in (−π, π]   (g2o's EdgeSE2: ‖r‖² is its χ²)
//   chordal  r = [√τ (t_j − t_i − R_i t̃); √κ vec(R_j − R_i R̃)]  (SE-Sync's, 2-D)
// clang-format on
// with τ = 2/tr(Ω_t⁻¹) and κ = Ω_θθ, the weights SE-Sync reads from a
// planar edge. Derivations: docs/math.md, "Planar poses".
//
// SolvePlanar takes the same SolveOptions as Solve(); the 3-D defaults stand
// for the planar ones (PlanarOptions: objective se3log for g2o,
// parametrization se3 / se3_left for se2 / se2_left), and 3-D-only choices
// (so3r3log, so3xr3, quaternion) are invalid arguments. The planar default
// objective is g2o, not se2log, by measurement: on MIT the se2log minimum
// has a g2o χ² of 108.5 and the g2o one 41.16 (from it, the g2o objective
// goes on to 41.16), while the times are alike (bench/planar.md).
// Robust solves (GNC) work as in 3-D with the planar threshold
// c̄² = ChiSquareQuantile(inlier_threshold, 3) and the same starts: the
// robust chordal initialisation (gnc_start chordal, the default:
// InitializeRobustPlanarChordal), the trusted edges' tree (trusted_tree) or
// a least-squares solve (least_squares: the published schedule). The joint
// chordal start is 3-D only: joint_chordal stands for chordal here. Not planar
// yet: the chordal initialisation's iterative solver (its systems are factored,
// well under a second on planar graphs of 10⁵ poses).
#ifndef LIEGRAPH_SOLVER_PLANAR_H_
#define LIEGRAPH_SOLVER_PLANAR_H_

#include <ceres/cost_function.h>

#include <memory>
#include <vector>

#include "liegraph/core/graph_algorithms.h"
#include "liegraph/core/pose_graph.h"
#include "liegraph/core/status.h"
#include "liegraph/manifold/se2.h"
#include "liegraph/solver/metrics.h"
#include "liegraph/solver/objectives.h"
#include "liegraph/solver/solve.h"

namespace liegraph {

using PlanarSolveReport = BasicSolveReport<SE2d>;

// What SolveOptions' default objective (se3log) means for a planar graph.
inline constexpr Objective kDefaultPlanarObjective = Objective::kG2o;

// κ = Ω_θθ, τ = 2/tr(Ω_t⁻¹) (τ = 0 if Ω_t is singular).
ChordalWeights PlanarChordalWeightsOf(const Eigen::Matrix3d& information);

// 3 (se2log, g2o) or 6 (chordal).
int PlanarResidualSize(Objective objective);

// The cost of one planar edge on the two 3-double pose blocks [x y θ], with
// true ambient Jacobians (so every planar manifold can be attached).
// nullptr for a 3-D objective or information the objective cannot use.
std::unique_ptr<ceres::CostFunction> MakePlanarEdgeCost(
    Objective objective, Jacobians jacobians, const SE2d& measurement,
    const Eigen::Matrix3d& information);

// Σ eᵀΩe with g2o's EdgeSE2 error e = [t(E); θ(E)].
double G2oChi2(const PoseGraph2D& graph, const std::vector<SE2d>& poses);
// SE-Sync's objective (no ½) with the planar weights.
double ChordalObjective(const PoseGraph2D& graph,
                        const std::vector<SE2d>& poses);

// The planar pose as a 3-D one (z = 0, rotation about z), and the graph the
// same way (each edge's information over [x y θ] placed on [x, y, vec(q)_z]
// as 4Ω_θθ…, with unit weight on z and the other two rotation axes): for
// the 3-D metrics and tools.
SE3d EmbedInSpace(const SE2d& pose);
PoseGraph EmbedInSpace(const PoseGraph2D& graph);

// ATE/RPE of `estimate` against `truth` (matched by id), as the 3-D
// CompareToGroundTruth computes them on the embedded graphs.
Status CompareToGroundTruth(const PoseGraph2D& estimate,
                            const PoseGraph2D& truth, TrajectoryErrors* errors);

// ClassifyOutliers (metrics.h) on the embedded graphs.
OutlierClassification ClassifyOutliers(const PoseGraph2D& graph,
                                       const std::vector<int>& outlier_edges,
                                       const PoseGraph2D& truth);

// Odometry: the measurements composed along a breadth-first spanning forest
// from the anchors, which keep their poses (InitializeOdometry's rules).
// With `through` (one entry per edge; empty: all), only along the edges it
// marks.
Status InitializePlanarOdometry(const PoseGraph2D& graph,
                                const std::vector<int>& anchors,
                                std::vector<SE2d>* poses,
                                const EdgeMask& through = {});

// Chordal initialisation in 2-D: the rotations as unit complex numbers
// z = (cos θ, sin θ) from the linear least squares Σ κ ‖z_j − z_i z̃_ij‖²
// (½ of the chordal rotation term) with the anchors' rotations held, each
// z then projected to the circle; then the translations from the linear
// least squares Σ τ ‖t_j − t_i − R_i t̃_ij‖² with the anchors' held. Both are
// factored with Eigen's sparse Cholesky. Of `options`, on_stage (after each
// of the two linear solves) and cancel (checked after each) apply.
Status InitializePlanarChordal(const PoseGraph2D& graph,
                               const std::vector<int>& anchors,
                               std::vector<SE2d>* poses,
                               const ChordalOptions& options = {});

// The robust chordal start for planar graphs (SolveOptions::robust with
// gnc_start chordal), as InitializeChordal's in 3-D: GNC's schedule on the
// rotation stage (threshold PlanarChordalRotationThreshold), then on the
// translation stage with the rotation outliers left out
// (PlanarChordalTranslationThreshold); the trusted edges keep weight 1.
// For isotropic information an inlier's κ‖ΔR‖²_F is ≈ 2·χ²₁ (‖ΔR‖²_F =
// 4 sin²(θ/2)·2 ≈ 2θ², κ = 1/σ²) and its τ‖Δt‖² ≈ χ²₂.
struct PlanarRobustStart {
  std::vector<char> outliers;  // per edge; empty: no robust start
  double mu = 0;               // where the schedule ended
  int iterations = 0;          // GNC steps of both stages
  // The start's scales of the information's translation and rotation
  // blocks (internal::EstimateStartNoise; 1 without them): the translation
  // and rotation stages' thresholds take them. Set before the call.
  double translation_scale = 1;
  double rotation_scale = 1;
};
double PlanarChordalRotationThreshold(double inlier_probability);
double PlanarChordalTranslationThreshold(double inlier_probability);
Status InitializeRobustPlanarChordal(const PoseGraph2D& graph,
                                     const std::vector<int>& anchors,
                                     const SolveOptions& options,
                                     std::vector<SE2d>* poses,
                                     PlanarRobustStart* start);

// The planar options of `options`: se3log → kDefaultPlanarObjective,
// se3 → se2, se3_left → se2_left, gnc_start joint_chordal → chordal;
// everything else as given.
SolveOptions PlanarOptions(const SolveOptions& options);

// Optimises the poses of a planar graph (Solve()'s stages and errors, on
// 3-double blocks).
Status SolvePlanar(const PoseGraph2D& graph, const SolveOptions& options,
                   PlanarSolveReport* report);

}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_PLANAR_H_
