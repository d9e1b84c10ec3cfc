// Measures of a pose-graph estimate: the chordal (SE-Sync) edge weights, the
// g2o χ² and the SE-Sync objective of a set of poses, and the trajectory
// errors against a ground truth (ATE after rigid alignment, rotation RMSE,
// RPE).
#ifndef LIEGRAPH_SOLVER_METRICS_H_
#define LIEGRAPH_SOLVER_METRICS_H_

#include <cmath>
#include <vector>

#include "liegraph/core/pose_graph.h"
#include "liegraph/core/status.h"
#include "liegraph/manifold/se3.h"

namespace liegraph {

// The isotropic weights of an edge in the chordal (SE-Sync) objective.
struct ChordalWeights {
  double kappa;  // rotation weight
  double tau;    // translation weight
};

// SE-Sync's isotropic weights from an edge's information blocks:
// τ = 3 / tr(Ω_t⁻¹), κ = 3 / (2 tr(Ω_R⁻¹)), Ω_t the top-left and Ω_R the
// bottom-right 3×3 block of the g2o information (over [t; vec(q)]). Only the
// lower triangle of each block is read. A block that is not positive
// definite (or not finite) gives the weight 0: that part of the edge carries
// no information.
ChordalWeights ChordalWeightsOf(const Matrix6d& information);

// Whether both weights are positive and finite, so that the edge can weight
// the 3-D chordal objective.
inline bool CanWeightChordal(const ChordalWeights& w) {
  return w.kappa > 0 && w.tau > 0 && std::isfinite(w.kappa) &&
         std::isfinite(w.tau);
}

// g2o's EdgeSE3 χ²: Σ eᵀ Ω e with e = [t(E); vec(q(E))],
// E = Z_ij⁻¹ g_i⁻¹ g_j and q(E) taken with w ≥ 0 (no ½). `poses` is indexed
// like graph.vertices(); edges to vertices beyond poses.size() are skipped.
double G2oChi2(const PoseGraph& graph, const std::vector<SE3d>& poses);

// The SE-Sync objective Σ κ‖R_j − R_i R̃_ij‖²_F + τ‖t_j − t_i − R_i t̃_ij‖²
// (no ½), with κ, τ from ChordalWeightsOf. Same indexing and skipping rules
// as G2oChi2.
double ChordalObjective(const PoseGraph& graph, const std::vector<SE3d>& poses);

struct TrajectoryErrors {
  double ate_rmse_m = 0;         // absolute position error after alignment
  double rotation_rmse_deg = 0;  // angle of R_gt⁻¹ R_aligned
  double rpe_rmse_m = 0;         // relative (consecutive) translation error
  int matched = 0;               // vertices present in both graphs
};

// Compares `estimate` to `truth`, vertices matched by id. The estimate is
// first moved by the rigid motion (rotation and translation, no scale) that
// minimises the summed squared position error (Horn/Umeyama through an SVD,
// det +1). Then
//   ATE  = RMSE of ‖t_aligned − t_gt‖,
//   rotation RMSE = RMSE of the angle of R_gt⁻¹ R_aligned, in degrees,
//   RPE  = RMSE of ‖t(Δ_gt⁻¹ Δ_est)‖ over consecutive matched vertices in
//          increasing id order, Δ = g_k⁻¹ g_k+1 (alignment-free).
// Invalid input if fewer than 3 vertices match or a pose is not finite.
Status CompareToGroundTruth(const PoseGraph& estimate, const PoseGraph& truth,
                            TrajectoryErrors* errors);

// How well a robust solve told outliers from inliers, against a ground truth
// whose edges are the true ones: an edge of `graph` is truly an outlier when
// `truth` has no edge between the same two ids (counted with multiplicity).
struct OutlierClassification {
  int true_outliers = 0;
  int found = 0;  // edges judged outliers
  int true_positives = 0;
  double precision = 1;  // true positives / found (1 when none is found)
  double recall = 1;     // true positives / true outliers (1 when none)
};
OutlierClassification ClassifyOutliers(const PoseGraph& graph,
                                       const std::vector<int>& outlier_edges,
                                       const PoseGraph& truth);

}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_METRICS_H_
