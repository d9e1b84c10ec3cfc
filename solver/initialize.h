// Initial poses for the solver: the gauge (which vertices are held
// constant), odometry initialisation along a breadth-first spanning tree, and
// chordal initialisation (Carlone, Tron, Daniilidis, Dellaert, ICRA 2015)
// with sparse linear least squares.
#ifndef LIEGRAPH_SOLVER_INITIALIZE_H_
#define LIEGRAPH_SOLVER_INITIALIZE_H_

#include <functional>
#include <vector>

#include "liegraph/core/graph_algorithms.h"
#include "liegraph/core/pose_graph.h"
#include "liegraph/core/status.h"
#include "liegraph/manifold/se3.h"
#include "liegraph/solver/robust.h"

namespace liegraph {

// Indices (into graph.vertices(), ascending, without repeats) of the vertices
// held constant: the FIX ids that are vertices if there is any, else the
// vertex with the lowest id. With fix_each_component, additionally the
// lowest-id vertex of every connected component (edges undirected) that has
// none. Empty for an empty graph.
std::vector<int> GaugeVertices(const PoseGraph& graph, bool fix_each_component);
std::vector<int> GaugeVertices(const PoseGraph2D& graph,
                               bool fix_each_component);

// Poses by composing edge measurements along a breadth-first spanning tree
// grown from all anchors at once (an edge i→j gives g_j = g_i Z_ij forwards and
// g_i = g_j Z_ij⁻¹ backwards); anchors keep their graph pose exactly.
// `poses` is indexed like graph.vertices(). Invalid input (and `poses` left
// unchanged) if an anchor index is out of range or some vertex is
// unreachable from every anchor.
Status InitializeOdometry(const PoseGraph& graph,
                          const std::vector<int>& anchors,
                          std::vector<SE3d>* poses);
// The same along the edges `through` marks only (one entry per edge).
Status InitializeOdometry(const PoseGraph& graph,
                          const std::vector<int>& anchors,
                          const EdgeMask& through, std::vector<SE3d>* poses);

// How InitializeChordal solves its two linear systems.
// One linear solve of the chordal initialisation done, for progress reports.
struct ChordalStageProgress {
  const char* stage = "";  // "rotations" or "translations"
  int solve = 0;           // 0: the least-squares solve, then GNC's
  bool used_cg = false;
  int cg_iterations = 0;  // the most a right-hand side took, with CG
  double seconds = 0;     // of this solve (assembly included)
};

struct ChordalOptions {
  enum class LinearSolver {
    // Conjugate gradients when the sparse Cholesky would be expensive (its
    // factor needs > 2e9 flops, or > 1e8 on a graph of average degree ≥ 5
    // such as a 3-D lattice, on which CG converges fast), the sparse
    // Cholesky otherwise (see initialize.cc for the measurements).
    kAutomatic,
    // Eigen::SimplicialLDLT (AMD order): exact.
    kSparseCholesky,
    // Conjugate gradients with the diagonal (Jacobi) preconditioner,
    // warm-started from the rotations and translations composed along a
    // breadth-first tree, on the Schur complement of an independent set of
    // unknowns (eliminated exactly: in the rotation and translation systems
    // of a lattice half of them, and half the iterations; in the joint
    // system, whose four unknowns per vertex are coupled, at most one per
    // vertex); the three right-hand sides iterate together, each product
    // shared by them and split over the hardware threads.
    kConjugateGradient,
  };
  LinearSolver linear_solver = LinearSolver::kAutomatic;
  // Conjugate gradients stop when a right-hand side has
  // ‖b − H x‖ ≤ tolerance · max(‖b‖, ‖b − H x₀‖), x₀ the warm start.
  double cg_relative_tolerance = 1e-7;
  // 0: Eigen's default (twice the number of unknowns). Reaching the limit is
  // an error.
  int cg_max_iterations = 0;
  // Threads the conjugate gradients' products may use (0: all hardware
  // threads; Solve() passes SolveOptions::num_threads).
  int cg_threads = 0;

  // Robust chordal initialisation (robust != none): graduated non-convexity
  // (robust.h) on each of the two linear stages, so that wrong edges do not
  // pull the start. The rotation stage reweights by κ‖R_j − R_i R̃‖²_F
  // against rotation_threshold; the translation stage (without the edges
  // the rotations rejected) by τ‖t_j − t_i − R_i t̃‖² against
  // translation_threshold. `trusted` (one entry per edge, or empty) holds
  // edges at weight 1.
  //
  // With `joint`, GNC runs instead on one linear system for rotations and
  // translations together, the relaxation of [R_v | t_v] to free 3×4
  // matrices (P_j = P_i T̃_ij is linear in P), reweighting by the edge's
  // joint residual (≈ χ²₆ for an inlier) against joint_threshold; the
  // rotations it ends with are projected to SO(3) and the translations
  // solved again for them over the edges it kept.
  Robust robust = Robust::kNone;
  double rotation_threshold = 0;
  double translation_threshold = 0;
  bool joint = false;
  double joint_threshold = 0;
  std::vector<char> trusted;
  double gnc_mu_step = 1.4;
  int gnc_max_iterations = 100;

  // Called after each linear solve; may be empty.
  std::function<void(const ChordalStageProgress&)> on_stage;
  // Checked after each linear solve: once it reads true, the
  // initialisation stops with a cancelled error.
  const CancelFlag* cancel = nullptr;
};

// The chordal stages' thresholds for an inlier probability: for isotropic
// information an inlier's rotation residual κ‖ΔR‖²_F is ≈ 4·χ²₃ (‖ΔR‖²_F ≈
// 2θ², κ = 2/σ²) and its translation residual τ‖Δt‖² ≈ χ²₃.
double ChordalRotationThreshold(double inlier_probability);
double ChordalTranslationThreshold(double inlier_probability);
// The joint system's: its residual ≈ ‖δθ‖²/σ_R² + ‖δt‖²/σ_t² ≈ χ²₆.
double ChordalJointThreshold(double inlier_probability);

// What InitializeChordal did (for logs and tests).
struct ChordalReport {
  bool rotation_used_cg = false;
  bool translation_used_cg = false;
  // The most iterations any of the 3 right-hand sides took (0 without CG).
  int rotation_cg_iterations = 0;
  int translation_cg_iterations = 0;
  // Robust initialisation: the edges either stage judged outliers (one
  // entry per edge), each stage's GNC steps, and where μ ended.
  std::vector<char> outliers;
  int rotation_gnc_iterations = 0;
  int translation_gnc_iterations = 0;
  int joint_gnc_iterations = 0;
  double final_mu = 0;
};

// Chordal initialisation (Carlone, Tron, Daniilidis, Dellaert, ICRA 2015):
// 1. rotations by linear least squares on the relaxed rotation matrices,
//    min Σ κ_ij ‖R_j − R_i R̃_ij‖²_F with the anchors' rotations fixed (the 3
//    rows of the R's decouple: one 3N×3N system with 3 right-hand sides),
//    each result projected to SO(3) (SVD, det +1);
// 2. translations by linear least squares,
//    min Σ τ_ij ‖t_j − t_i − R_i t̃_ij‖² with the anchors' translations fixed
//    (a weighted graph Laplacian with 3 right-hand sides).
// κ, τ are ChordalWeightsOf(edge.information); edges with a zero weight are
// not used. Anchors keep their graph pose exactly. `poses` is indexed like
// graph.vertices(). Errors (`poses` unchanged): invalid input if an anchor
// index is out of range or some vertex is not reached from an anchor through
// usable edges; a numerical failure if a linear solve fails or a result is
// not finite.
Status InitializeChordal(const PoseGraph& graph,
                         const std::vector<int>& anchors,
                         std::vector<SE3d>* poses);
Status InitializeChordal(const PoseGraph& graph,
                         const std::vector<int>& anchors,
                         const ChordalOptions& options,
                         std::vector<SE3d>* poses,
                         ChordalReport* report = nullptr);

}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_INITIALIZE_H_
