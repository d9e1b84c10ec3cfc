// Initial poses for the solver (see initialize.h): gauge choice, odometry
// along a breadth-first spanning tree, chordal initialisation by sparse linear
// least squares with Eigen's sparse Cholesky (SimplicialLDLT, or CHOLMOD
// through Eigen) or Jacobi-preconditioned conjugate gradients on the Schur
// complement of an independent set (internal/jacobi_cg.h).
#include "liegraph/solver/initialize.h"

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include "liegraph/core/graph_algorithms.h"
#include "liegraph/solver/internal/anchors.h"
#include "liegraph/solver/internal/gnc.h"
#include "liegraph/solver/internal/jacobi_cg.h"
#include "liegraph/solver/linear_solver_choice.h"
#include "liegraph/solver/metrics.h"

namespace liegraph {
namespace {

using internal::GncOutcome;
using internal::GncSchedule;
using internal::RunGncSchedule;

// kAutomatic uses conjugate gradients when the sparse Cholesky of the 3N×3N
// rotation system would be expensive: when its AMD-ordered factor needs more
// than kCgAboveCholeskyFlops, or more than kCgAboveCholeskyFlopsIfDense on a
// well-connected graph (average degree ≥ kMinCgAverageDegree: lattices, on
// which Jacobi-CG converges in 100–250 iterations). Flops alone do not
// separate the two: CG also needs a well-conditioned system, which lattices
// have and chains and surfaces do not. The measurements behind the
// thresholds: bench/analysis.md, "Chordal initialisation".
constexpr double kCgAboveCholeskyFlops = 2e9;
constexpr double kCgAboveCholeskyFlopsIfDense = 1e8;
constexpr double kMinCgAverageDegree = 5.0;

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
// One row per scalar unknown, one column per right-hand side.
using Unknowns = Eigen::Matrix<double, Eigen::Dynamic, 3>;

// ---------------------------------------------------------------------------
// The normal equations H X = B of min Σ_e w_e ‖X_j − C_eᵀ X_i − D_e‖²_F over
// the free vertices: X_v is the kDof×3 unknown of vertex v (kDof scalar
// unknowns, one column per right-hand side), C_e an orthogonal kDof×kDof block
// (so the diagonal blocks of H are multiples of I), D_e kDof×3; or, by
// AddWeighted, any C_e and a diagonal weight matrix. Anchors' X are given.
template <int kDof>
class NormalEquations {
 public:
  using Coupling = Eigen::Matrix<double, kDof, kDof>;
  using Offset = Eigen::Matrix<double, kDof, 3>;

  NormalEquations(const FreeVertices& free, int terms)
      : free_index_(free.position),
        diagonal_(free.count(), 0.0),
        rhs_(Unknowns::Zero(kDof * free.count(), 3)) {
    triplets_.reserve(2 * kDof * kDof * static_cast<size_t>(terms) +
                      kDof * free.count());
  }

  // Adds w ‖X_j − Cᵀ X_i − D‖²; fixed(v) is X_v of an anchor v.
  template <typename Fixed>
  void Add(int i, int j, double w, const Coupling& C, const Offset& D,
           const Fixed& fixed) {
    const int a = free_index_[i];
    const int b = free_index_[j];
    if (a >= 0) diagonal_[a] += w;
    if (b >= 0) diagonal_[b] += w;
    if (a >= 0 && b >= 0) {
      for (int r = 0; r < kDof; ++r) {
        for (int c = 0; c < kDof; ++c) {
          triplets_.emplace_back(kDof * a + r, kDof * b + c, -w * C(r, c));
          triplets_.emplace_back(kDof * b + c, kDof * a + r, -w * C(r, c));
        }
      }
      Rows(b) += w * D;
      Rows(a) -= w * C * D;
    } else if (b >= 0) {
      Rows(b) += w * (C.transpose() * fixed(i) + D);
    } else if (a >= 0) {
      Rows(a) += w * C * (fixed(j) - D);
    }
  }

  // Adds ‖W^½ (X_j − Cᵀ X_i − D)‖²_F for a diagonal W = diag(w) and any C
  // (the joint [R | t] system, whose C is a homogeneous transform).
  template <typename Fixed>
  void AddWeighted(int i, int j, const Eigen::Matrix<double, kDof, 1>& w,
                   const Coupling& C, const Offset& D, const Fixed& fixed) {
    const int a = free_index_[i];
    const int b = free_index_[j];
    const Coupling CW = C * w.asDiagonal();
    if (a >= 0) AddBlock(a, a, CW * C.transpose());
    if (b >= 0) AddBlock(b, b, Coupling(w.asDiagonal()));
    if (a >= 0 && b >= 0) {
      AddBlock(a, b, -CW);
      AddBlock(b, a, -CW.transpose());
      Rows(b) += w.asDiagonal() * D;
      Rows(a) -= CW * D;
    } else if (b >= 0) {
      Rows(b) += w.asDiagonal() * (C.transpose() * fixed(i) + D);
    } else if (a >= 0) {
      Rows(a) += CW * (fixed(j) - D);
    }
  }

  // H (full, both triangles). Call once.
  SparseMatrix Matrix() {
    for (int a = 0; a < static_cast<int>(diagonal_.size()); ++a) {
      for (int r = 0; r < kDof; ++r)
        triplets_.emplace_back(kDof * a + r, kDof * a + r, diagonal_[a]);
    }
    SparseMatrix H(rhs_.rows(), rhs_.rows());
    H.setFromTriplets(triplets_.begin(), triplets_.end());
    triplets_ = {};
    return H;
  }
  const Unknowns& rhs() const { return rhs_; }

 private:
  Eigen::Block<Unknowns, kDof, 3> Rows(int a) {
    return rhs_.template middleRows<kDof>(kDof * a);
  }
  void AddBlock(int a, int b, const Coupling& block) {
    for (int r = 0; r < kDof; ++r)
      for (int c = 0; c < kDof; ++c)
        triplets_.emplace_back(kDof * a + r, kDof * b + c, block(r, c));
  }

  const std::vector<int>& free_index_;
  std::vector<double> diagonal_;
  std::vector<Eigen::Triplet<double, int>> triplets_;
  Unknowns rhs_;
};

// Solves H X = B column by column. X holds the warm start, which only
// conjugate gradients use; *cg_iterations is the most any column took.
// A sparse Cholesky whose symbolic analysis (the fill-reducing order, the
// elimination tree) is done once for a pattern and kept, since the robust
// stages solve the same pattern with new weights many times: Eigen's
// simplicial LDLᵀ for small factors, CHOLMOD's supernodal LLᵀ (on the BLAS
// the solver links) for large ones, at the solver's 3-D bound
// (kMaxSimplicialFlops, linear_solver_choice.h). These systems have 3×3
// blocks too, but the planar solve's higher bound was not measured on
// them.
struct FactorCache {
  bool supernodal = false;
  bool analysed = false;
  Eigen::SimplicialLDLT<SparseMatrix> simplicial;
  Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> cholmod;
};

// Factors H (analysing its pattern the first time) and solves H X = B;
// false if H is not positive definite.
bool FactorAndSolve(const SparseMatrix& H, const Unknowns& B,
                    FactorCache* cache, Unknowns* X) {
  if (cache->supernodal) {
    if (!cache->analysed) cache->cholmod.analyzePattern(H);
    cache->analysed = true;
    cache->cholmod.factorize(H);
    if (cache->cholmod.info() != Eigen::Success) return false;
    *X = cache->cholmod.solve(B);
    return cache->cholmod.info() == Eigen::Success;
  }
  if (!cache->analysed) cache->simplicial.analyzePattern(H);  // AMD order
  cache->analysed = true;
  cache->simplicial.factorize(H);
  if (cache->simplicial.info() != Eigen::Success ||
      !(cache->simplicial.vectorD().minCoeff() > 0))
    return false;
  *X = cache->simplicial.solve(B);
  return true;
}

Status SolveNormalEquations(const SparseMatrix& H, const Unknowns& B,
                            bool use_cg, const ChordalOptions& options,
                            Unknowns* X, int* cg_iterations,
                            FactorCache* cache) {
  if (H.rows() == 0) return Status::Ok();
  if (!use_cg) {
    if (!FactorAndSolve(H, B, cache, X))
      return NumericalFailureError(
          "the chordal system is singular or indefinite");
    return Status::Ok();
  }
  const int max_iterations = options.cg_max_iterations > 0
                                 ? options.cg_max_iterations
                                 : 2 * static_cast<int>(H.rows());
  const internal::CgOutcome outcome =
      internal::SolveByReducedJacobiCg(H, B, options.cg_relative_tolerance,
                                       max_iterations, options.cg_threads, X);
  *cg_iterations = std::max(*cg_iterations, outcome.iterations);
  if (!outcome.converged) {
    return NumericalFailureError(
        "conjugate gradients did not converge in " +
        std::to_string(outcome.iterations) + " iterations (relative residual " +
        std::to_string(outcome.relative_residual) + ")");
  }
  return Status::Ok();
}

bool AllFinite(const std::vector<SE3d>& poses) {
  return std::all_of(poses.begin(), poses.end(),
                     [](const SE3d& pose) { return pose.IsFinite(); });
}

// Composes `values` (anchors already set) along the forest: for the edge
// e = a→b that reached v, compose(value of the other end, e, v is b).
template <typename T, typename Compose>
void ComposeAlongForest(const PoseGraph& graph, const SpanningForest& forest,
                        const Compose& compose, std::vector<T>* values) {
  for (const int v : forest.order) {
    const int e = forest.parent_edge[v];
    const EdgeEnds& ends = graph.ends(e);
    const bool forwards = ends.to == v;
    (*values)[v] = compose((*values)[forwards ? ends.from : ends.to],
                           graph.edges()[e], forwards);
  }
}

// Poses (anchors already set) composed along the forest: g_j = g_i Z_ij
// forwards, g_i = g_j Z_ij⁻¹ backwards.
void ComposePosesAlongForest(const PoseGraph& graph,
                             const SpanningForest& forest,
                             std::vector<SE3d>* poses) {
  ComposeAlongForest(
      graph, forest,
      [](const SE3d& other, const Edge& edge, bool forwards) {
        return forwards ? other * edge.measurement
                        : other * edge.measurement.Inverse();
      },
      poses);
}

// The chordal problem's usable edges and their weights.
struct ChordalEdges {
  std::vector<ChordalWeights> weights;
  EdgeMask usable;
  int count = 0;
};

ChordalEdges UsableChordalEdges(const PoseGraph& graph) {
  ChordalEdges edges;
  edges.weights.reserve(graph.num_edges());
  edges.usable.reserve(graph.num_edges());
  for (const Edge& edge : graph.edges()) {
    const ChordalWeights w = ChordalWeightsOf(edge.information);
    const bool usable = w.kappa > 0 && w.tau > 0 && std::isfinite(w.kappa) &&
                        std::isfinite(w.tau);
    edges.weights.push_back(w);
    edges.usable.push_back(usable);
    edges.count += usable;
  }
  return edges;
}

// How one stage solves its system: over which edges, by conjugate gradients
// or by a sparse Cholesky (simplicial or supernodal by its factor's flops),
// and what it took. The robust stages leave out the edges GNC has given
// (nearly) no weight, so the edges change between solves; the choice and the
// factor's analysis are made again when they do.
struct StageSolver {
  EdgeMask edges;  // usable edges the system holds; empty: not chosen yet
  bool cg = false;
  FactorCache factor;
  double flops = 0;  // the rotation system's Cholesky over `edges`
  bool used_cg = false;
  int cg_iterations = 0;  // the most any right-hand side took
  int solves = 0;
};

// After a stage's linear solve: the progress report, then the caller's
// request to stop.
Status StageSolved(const ChordalOptions& options, const char* stage,
                   std::chrono::steady_clock::time_point start,
                   StageSolver* solver) {
  if (options.on_stage) {
    ChordalStageProgress progress;
    progress.stage = stage;
    progress.solve = solver->solves;
    progress.used_cg = solver->cg;
    progress.cg_iterations = solver->cg ? solver->cg_iterations : 0;
    progress.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    options.on_stage(progress);
  }
  ++solver->solves;
  if (IsCancelled(options.cancel))
    return CancelledError("interrupted during the chordal initialisation");
  return Status::Ok();
}

// dof: 3 for the rotation system, 1 for the translation system (whose
// factor has a ninth of the rotation factor's entries, 1/27 of its flops),
// 4 for the joint [R | t] system ((4/3)³ of the rotation factor's flops).
// CG or Cholesky is decided on the rotation system's flops for both stages;
// `like`, when it holds the same edges, has estimated them already.
void HoldEdges(const PoseGraph& graph, const FreeVertices& free,
               const ChordalOptions& options, int dof, EdgeMask edges,
               StageSolver* solver, const StageSolver* like = nullptr) {
  if (!solver->edges.empty() && edges == solver->edges) return;
  int count = 0;
  for (const char held : edges) count += held != 0;
  const double flops =
      like != nullptr && like->edges == edges
          ? like->flops
          : EstimateCholesky(free.count(),
                             FreeCouplings(graph.topology(), free, edges), 3)
                .flops;
  solver->flops = flops;
  switch (options.linear_solver) {
    case ChordalOptions::LinearSolver::kAutomatic: {
      const bool dense =
          2.0 * count >= kMinCgAverageDegree * graph.num_vertices();
      solver->cg = flops > kCgAboveCholeskyFlops ||
                   (dense && flops > kCgAboveCholeskyFlopsIfDense);
      break;
    }
    case ChordalOptions::LinearSolver::kSparseCholesky:
      solver->cg = false;
      break;
    case ChordalOptions::LinearSolver::kConjugateGradient:
      solver->cg = true;
      break;
  }
  const double stage_flops = flops * std::pow(dof / 3.0, 3);
  solver->factor.analysed = false;
  solver->factor.supernodal = stage_flops > kMaxSimplicialFlops;
  solver->edges = std::move(edges);
  solver->used_cg = solver->used_cg || (solver->cg && free.count() > 0);
}

// The factor of edge e's weight in a robust stage (1 when `scale` is empty),
// floored so that a vertex whose edges all lose their weight keeps a
// solvable system.
double Scale(const std::vector<double>& scale, int e) {
  return scale.empty() ? 1.0 : std::max(scale[e], 1e-9);
}

// Step 1 over the edges solver->edges holds.
Status ChordalRotations(const PoseGraph& graph, const ChordalEdges& edges,
                        const SpanningForest& forest, const FreeVertices& free,
                        const ChordalOptions& options,
                        const std::vector<double>& scale, bool warm_start,
                        std::vector<Eigen::Matrix3d>* rotation,
                        StageSolver* solver) {
  const auto start = std::chrono::steady_clock::now();
  NormalEquations<3> equations(free, edges.count);
  auto fixed = [rotation](int v) { return (*rotation)[v].transpose(); };
  for (int e = 0; e < graph.num_edges(); ++e) {
    if (!solver->edges[e]) continue;
    equations.Add(graph.ends(e).from, graph.ends(e).to,
                  Scale(scale, e) * edges.weights[e].kappa,
                  graph.edges()[e].measurement.RotationMatrix(),
                  Eigen::Matrix3d::Zero(), fixed);
  }
  if (warm_start)
    ComposeAlongForest(
        graph, forest,
        [](const Eigen::Matrix3d& other, const Edge& edge, bool forwards) {
          const Eigen::Matrix3d A = edge.measurement.RotationMatrix();
          return forwards ? Eigen::Matrix3d(other * A)
                          : Eigen::Matrix3d(other * A.transpose());
        },
        rotation);
  Unknowns x(3 * free.count(), 3);
  for (int a = 0; a < free.count(); ++a)
    x.middleRows<3>(3 * a) = (*rotation)[free.vertices[a]].transpose();
  const Status status = SolveNormalEquations(
      equations.Matrix(), equations.rhs(), solver->cg, options, &x,
      &solver->cg_iterations, &solver->factor);
  if (!status.ok()) return status.WithPrefix("chordal rotations: ");
  for (int a = 0; a < free.count(); ++a) {
    const Eigen::Matrix3d relaxed = x.middleRows<3>(3 * a).transpose();
    if (!relaxed.allFinite())
      return NumericalFailureError("chordal rotations: non-finite solution");
    (*rotation)[free.vertices[a]] = so3::NearestRotation(relaxed);
  }
  return StageSolved(options, "rotations", start, solver);
}

// Step 2: τ‖t_j − t_i − R_i t̃_ij‖², a weighted graph Laplacian (the unknown
// of vertex v is the row t_vᵀ). Warm start: composed along the forest.
// `translation` holds the anchors' translations on entry.
Status ChordalTranslations(const PoseGraph& graph, const ChordalEdges& edges,
                           const SpanningForest& forest,
                           const FreeVertices& free,
                           const ChordalOptions& options,
                           const std::vector<Eigen::Matrix3d>& rotation,
                           const std::vector<double>& scale, bool warm_start,
                           std::vector<Eigen::Vector3d>* translation,
                           StageSolver* solver) {
  const auto start = std::chrono::steady_clock::now();
  NormalEquations<1> equations(free, edges.count);
  auto fixed = [translation](int v) { return (*translation)[v].transpose(); };
  for (int e = 0; e < graph.num_edges(); ++e) {
    if (!solver->edges[e]) continue;
    const int i = graph.ends(e).from;
    equations.Add(
        i, graph.ends(e).to, Scale(scale, e) * edges.weights[e].tau,
        Eigen::Matrix<double, 1, 1>(1.0),
        (rotation[i] * graph.edges()[e].measurement.translation()).transpose(),
        fixed);
  }
  const std::vector<int> no_warm_start;  // both lvalues: no copy
  for (const int v : warm_start ? forest.order : no_warm_start) {
    const int e = forest.parent_edge[v];
    const EdgeEnds& ends = graph.ends(e);
    const Eigen::Vector3d& z = graph.edges()[e].measurement.translation();
    (*translation)[v] =
        ends.to == v
            ? Eigen::Vector3d((*translation)[ends.from] +
                              rotation[ends.from] * z)
            : Eigen::Vector3d((*translation)[ends.to] - rotation[v] * z);
  }
  Unknowns y(free.count(), 3);
  for (int a = 0; a < free.count(); ++a)
    y.row(a) = (*translation)[free.vertices[a]].transpose();
  const Status status = SolveNormalEquations(
      equations.Matrix(), equations.rhs(), solver->cg, options, &y,
      &solver->cg_iterations, &solver->factor);
  if (!status.ok()) return status.WithPrefix("chordal translations: ");
  for (int a = 0; a < free.count(); ++a)
    (*translation)[free.vertices[a]] = y.row(a).transpose();
  return StageSolved(options, "translations", start, solver);
}

// κ‖R_j − R_i R̃‖²_F and τ‖t_j − t_i − R_i t̃‖² of every edge (0 for unusable
// ones).
std::vector<double> RotationResiduals(
    const PoseGraph& graph, const ChordalEdges& edges,
    const std::vector<Eigen::Matrix3d>& rotation) {
  std::vector<double> squared(graph.num_edges(), 0.0);
  for (int e = 0; e < graph.num_edges(); ++e) {
    if (!edges.usable[e]) continue;
    const EdgeEnds& ends = graph.ends(e);
    squared[e] =
        edges.weights[e].kappa *
        (rotation[ends.to] -
         rotation[ends.from] * graph.edges()[e].measurement.RotationMatrix())
            .squaredNorm();
  }
  return squared;
}

std::vector<double> TranslationResiduals(
    const PoseGraph& graph, const ChordalEdges& edges,
    const std::vector<Eigen::Matrix3d>& rotation,
    const std::vector<Eigen::Vector3d>& translation) {
  std::vector<double> squared(graph.num_edges(), 0.0);
  for (int e = 0; e < graph.num_edges(); ++e) {
    if (!edges.usable[e]) continue;
    const EdgeEnds& ends = graph.ends(e);
    squared[e] =
        edges.weights[e].tau *
        (translation[ends.to] - translation[ends.from] -
         rotation[ends.from] * graph.edges()[e].measurement.translation())
            .squaredNorm();
  }
  return squared;
}

// The edges a stage's weighted solve holds: the usable ones that are
// trusted or weighted above kInactiveWeight, and as few others as keep every
// vertex tied to an anchor (as the nonlinear stage does, solve_stages.h).
EdgeMask HeldEdges(const PoseGraph& graph, const ChordalEdges& edges,
                   const std::vector<char>& trusted,
                   const std::vector<double>& weights) {
  EdgeMask wanted(graph.num_edges(), 0);
  for (int e = 0; e < graph.num_edges(); ++e)
    wanted[e] = edges.usable[e] &&
                (trusted[e] || weights[e] > internal::kInactiveWeight);
  return KeepConnected(graph.topology(), std::move(wanted), edges.usable);
}

// Rotations with graduated non-convexity: the least-squares start over
// every usable edge, then the schedule; the edges it judges outliers go
// into report->outliers.
Status RobustChordalRotations(const PoseGraph& graph, const ChordalEdges& edges,
                              const SpanningForest& forest,
                              const FreeVertices& free,
                              const ChordalOptions& options,
                              const std::vector<char>& trusted,
                              GncSchedule schedule,
                              std::vector<Eigen::Matrix3d>* rotation,
                              ChordalReport* report) {
  StageSolver solver;
  HoldEdges(graph, free, options, 3, edges.usable, &solver);
  Status status = ChordalRotations(graph, edges, forest, free, options, {},
                                   true, rotation, &solver);
  if (!status.ok()) return status;
  schedule.threshold = options.rotation_threshold;
  GncOutcome rotations;
  status = RunGncSchedule(
      schedule, trusted, RotationResiduals(graph, edges, *rotation),
      [&](const std::vector<double>& weights) {
        HoldEdges(graph, free, options, 3,
                  HeldEdges(graph, edges, trusted, weights), &solver);
        return ChordalRotations(graph, edges, forest, free, options, weights,
                                false, rotation, &solver);
      },
      [&] { return RotationResiduals(graph, edges, *rotation); }, {},
      &rotations);
  if (!status.ok()) return status;
  report->rotation_gnc_iterations = rotations.iterations;
  report->rotation_used_cg = solver.used_cg;
  report->rotation_cg_iterations = solver.cg_iterations;
  report->final_mu = rotations.mu;
  const int m = graph.num_edges();
  report->outliers.assign(m, 0);
  for (int e = 0; e < m; ++e)
    report->outliers[e] = internal::IsGncOutlier(
        options.robust, rotations.weights[e], rotations.squared[e],
        options.rotation_threshold);
  return Status::Ok();
}

// Translations with graduated non-convexity, the rotation outliers left out
// (their residual counts as infinite, so their weight is 0); adds the
// edges it judges outliers to report->outliers.
Status RobustChordalTranslations(
    const PoseGraph& graph, const ChordalEdges& edges,
    const SpanningForest& forest, const FreeVertices& free,
    const ChordalOptions& options, const std::vector<char>& trusted,
    GncSchedule schedule, const std::vector<Eigen::Matrix3d>& rotation,
    std::vector<Eigen::Vector3d>* translation, ChordalReport* report) {
  const int m = graph.num_edges();
  std::vector<double> scale(m, 1.0);
  for (int e = 0; e < m; ++e)
    if (report->outliers[e]) scale[e] = 0;
  StageSolver solver;
  HoldEdges(graph, free, options, 1, HeldEdges(graph, edges, trusted, scale),
            &solver);
  Status status =
      ChordalTranslations(graph, edges, forest, free, options, rotation, scale,
                          true, translation, &solver);
  if (!status.ok()) return status;
  const auto residuals = [&] {
    std::vector<double> squared =
        TranslationResiduals(graph, edges, rotation, *translation);
    for (int e = 0; e < m; ++e)
      if (report->outliers[e]) squared[e] = HUGE_VAL;
    return squared;
  };
  schedule.threshold = options.translation_threshold;
  GncOutcome translations;
  status = RunGncSchedule(
      schedule, trusted, residuals(),
      [&](const std::vector<double>& weights) {
        HoldEdges(graph, free, options, 1,
                  HeldEdges(graph, edges, trusted, weights), &solver);
        return ChordalTranslations(graph, edges, forest, free, options,
                                   rotation, weights, false, translation,
                                   &solver);
      },
      residuals, {}, &translations);
  if (!status.ok()) return status;
  report->translation_gnc_iterations = translations.iterations;
  report->translation_used_cg = solver.used_cg;
  report->translation_cg_iterations = solver.cg_iterations;
  for (int e = 0; e < m; ++e)
    report->outliers[e] =
        report->outliers[e] ||
        internal::IsGncOutlier(options.robust, translations.weights[e],
                               translations.squared[e],
                               options.translation_threshold);
  return Status::Ok();
}

// The joint relaxation (ChordalOptions::joint): the unknown of vertex v is
// X_v = [R_v | t_v]ᵀ, a free 4×3 matrix, and an edge's term is
// ‖W^½ (X_j − T̃ᵀ X_i)‖²_F with T̃ the measurement as a 4×4 homogeneous
// matrix (P_j = P_i T̃ for P = [R | t] is linear in P) and
// W = diag(κ/4, κ/4, κ/4, τ): for isotropic information an inlier's term is
// then ≈ ‖δθ‖²/σ_R² + ‖δt‖²/σ_t², a χ²₆ variable (ChordalJointThreshold).
using JointUnknown = Eigen::Matrix<double, 4, 3>;

JointUnknown JointOf(const Eigen::Matrix3d& rotation,
                     const Eigen::Vector3d& translation) {
  JointUnknown x;
  x.topRows<3>() = rotation.transpose();
  x.row(3) = translation.transpose();
  return x;
}

Eigen::Vector4d JointWeights(const ChordalWeights& w) {
  return {w.kappa / 4, w.kappa / 4, w.kappa / 4, w.tau};
}

Eigen::Matrix4d Homogeneous(const SE3d& pose) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = pose.RotationMatrix();
  T.topRightCorner<3, 1>() = pose.translation();
  return T;
}

// One weighted solve of the joint system over the edges solver->edges
// holds; warm start (for CG): the poses composed along the forest.
Status ChordalJoint(const PoseGraph& graph, const ChordalEdges& edges,
                    const SpanningForest& forest, const FreeVertices& free,
                    const ChordalOptions& options,
                    const std::vector<double>& scale, bool warm_start,
                    std::vector<JointUnknown>* joint, StageSolver* solver) {
  const auto start = std::chrono::steady_clock::now();
  NormalEquations<4> equations(free, edges.count);
  auto fixed = [joint](int v) { return (*joint)[v]; };
  for (int e = 0; e < graph.num_edges(); ++e) {
    if (!solver->edges[e]) continue;
    equations.AddWeighted(graph.ends(e).from, graph.ends(e).to,
                          Scale(scale, e) * JointWeights(edges.weights[e]),
                          Homogeneous(graph.edges()[e].measurement),
                          JointUnknown::Zero(), fixed);
  }
  if (warm_start) {
    std::vector<SE3d> composed = graph.poses();  // the anchors' are kept
    ComposePosesAlongForest(graph, forest, &composed);
    for (const int v : free.vertices)
      (*joint)[v] =
          JointOf(composed[v].RotationMatrix(), composed[v].translation());
  }
  Unknowns x(4 * free.count(), 3);
  for (int a = 0; a < free.count(); ++a)
    x.middleRows<4>(4 * a) = (*joint)[free.vertices[a]];
  const Status status = SolveNormalEquations(
      equations.Matrix(), equations.rhs(), solver->cg, options, &x,
      &solver->cg_iterations, &solver->factor);
  if (!status.ok()) return status.WithPrefix("chordal [R | t]: ");
  for (int a = 0; a < free.count(); ++a) {
    if (!x.middleRows<4>(4 * a).allFinite())
      return NumericalFailureError("chordal [R | t]: non-finite solution");
    (*joint)[free.vertices[a]] = x.middleRows<4>(4 * a);
  }
  return StageSolved(options, "rotations and translations", start, solver);
}

std::vector<double> JointResiduals(const PoseGraph& graph,
                                   const ChordalEdges& edges,
                                   const std::vector<JointUnknown>& joint) {
  std::vector<double> squared(graph.num_edges(), 0.0);
  for (int e = 0; e < graph.num_edges(); ++e) {
    if (!edges.usable[e]) continue;
    const EdgeEnds& ends = graph.ends(e);
    const JointUnknown difference =
        joint[ends.to] - Homogeneous(graph.edges()[e].measurement).transpose() *
                             joint[ends.from];
    squared[e] =
        (JointWeights(edges.weights[e]).cwiseSqrt().asDiagonal() * difference)
            .squaredNorm();
  }
  return squared;
}

// GNC on the joint system classifies the edges; then the rotations are
// projected to SO(3) and the translations solved again for them over the
// edges kept (the two-stage chordal initialisation's second step).
Status RobustChordalJoint(
    const PoseGraph& graph, const ChordalEdges& edges,
    const SpanningForest& forest, const FreeVertices& free,
    const ChordalOptions& options, const std::vector<char>& trusted,
    GncSchedule schedule, std::vector<Eigen::Matrix3d>* rotation,
    std::vector<Eigen::Vector3d>* translation, ChordalReport* report) {
  const int n = graph.num_vertices(), m = graph.num_edges();
  std::vector<JointUnknown> joint(n);
  for (int v = 0; v < n; ++v)
    joint[v] = JointOf((*rotation)[v], (*translation)[v]);
  StageSolver solver;
  HoldEdges(graph, free, options, 4, edges.usable, &solver);
  Status status = ChordalJoint(graph, edges, forest, free, options, {}, true,
                               &joint, &solver);
  if (!status.ok()) return status;
  schedule.threshold = options.joint_threshold;
  GncOutcome outcome;
  status = RunGncSchedule(
      schedule, trusted, JointResiduals(graph, edges, joint),
      [&](const std::vector<double>& weights) {
        HoldEdges(graph, free, options, 4,
                  HeldEdges(graph, edges, trusted, weights), &solver);
        return ChordalJoint(graph, edges, forest, free, options, weights, false,
                            &joint, &solver);
      },
      [&] { return JointResiduals(graph, edges, joint); }, {}, &outcome);
  if (!status.ok()) return status;
  report->joint_gnc_iterations = outcome.iterations;
  report->rotation_used_cg = solver.used_cg;
  report->rotation_cg_iterations = solver.cg_iterations;
  report->final_mu = outcome.mu;
  report->outliers.assign(m, 0);
  std::vector<double> kept(m, 1.0);
  for (int e = 0; e < m; ++e) {
    report->outliers[e] =
        internal::IsGncOutlier(options.robust, outcome.weights[e],
                               outcome.squared[e], options.joint_threshold);
    if (report->outliers[e]) kept[e] = 0;
  }
  for (const int v : free.vertices) {
    (*rotation)[v] =
        so3::NearestRotation(joint[v].topRows<3>().transpose().eval());
    (*translation)[v] = joint[v].row(3).transpose();  // CG's warm start
  }
  StageSolver translations;
  HoldEdges(graph, free, options, 1, HeldEdges(graph, edges, trusted, kept),
            &translations);
  status = ChordalTranslations(graph, edges, forest, free, options, *rotation,
                               kept, false, translation, &translations);
  report->translation_used_cg = translations.used_cg;
  report->translation_cg_iterations = translations.cg_iterations;
  return status;
}

// The two stages with graduated non-convexity on each (ChordalOptions).
Status RobustChordalStages(const PoseGraph& graph, const ChordalEdges& edges,
                           const SpanningForest& forest,
                           const FreeVertices& free,
                           const ChordalOptions& options,
                           std::vector<Eigen::Matrix3d>* rotation,
                           std::vector<Eigen::Vector3d>* translation,
                           ChordalReport* report) {
  const int m = graph.num_edges();
  std::vector<char> trusted = options.trusted;
  trusted.resize(m, 0);
  for (int e = 0; e < m; ++e)
    if (!edges.usable[e]) trusted[e] = 1;  // no weight to change
  GncSchedule schedule;
  schedule.kind = options.robust;
  schedule.mu_step = options.gnc_mu_step;
  schedule.max_iterations = options.gnc_max_iterations;
  if (options.joint) {
    return RobustChordalJoint(graph, edges, forest, free, options, trusted,
                              schedule, rotation, translation, report);
  }
  const Status status = RobustChordalRotations(
      graph, edges, forest, free, options, trusted, schedule, rotation, report);
  if (!status.ok()) return status;
  return RobustChordalTranslations(graph, edges, forest, free, options, trusted,
                                   schedule, *rotation, translation, report);
}

}  // namespace

double ChordalRotationThreshold(double inlier_probability) {
  return 4 * ChiSquareQuantile(inlier_probability, 3);
}

double ChordalTranslationThreshold(double inlier_probability) {
  return ChiSquareQuantile(inlier_probability, 3);
}

double ChordalJointThreshold(double inlier_probability) {
  return ChiSquareQuantile(inlier_probability, 6);
}

namespace {
template <typename Graph>
std::vector<int> GaugeVerticesOf(const Graph& graph, bool fix_each_component) {
  const int n = graph.num_vertices();
  std::vector<int> gauge = graph.fixed();
  if (n == 0) return gauge;
  auto lower_id = [&graph](int a, int b) {
    return graph.vertices()[a].id < graph.vertices()[b].id;
  };
  if (gauge.empty()) {
    int lowest = 0;
    for (int v = 1; v < n; ++v)
      if (lower_id(v, lowest)) lowest = v;
    gauge.push_back(lowest);
  }
  if (fix_each_component) {
    std::vector<int> component;
    const int components = ConnectedComponents(graph.topology(), &component);
    std::vector<int> lowest(components, -1);  // per component
    std::vector<char> anchored(components, 0);
    for (const int v : gauge) anchored[component[v]] = 1;
    for (int v = 0; v < n; ++v) {
      int& low = lowest[component[v]];
      if (low < 0 || lower_id(v, low)) low = v;
    }
    for (int c = 0; c < components; ++c)
      if (!anchored[c]) gauge.push_back(lowest[c]);
  }
  std::sort(gauge.begin(), gauge.end());
  gauge.erase(std::unique(gauge.begin(), gauge.end()), gauge.end());
  return gauge;
}
}  // namespace

std::vector<int> GaugeVertices(const PoseGraph& graph,
                               bool fix_each_component) {
  return GaugeVerticesOf(graph, fix_each_component);
}
std::vector<int> GaugeVertices(const PoseGraph2D& graph,
                               bool fix_each_component) {
  return GaugeVerticesOf(graph, fix_each_component);
}

Status InitializeOdometry(const PoseGraph& graph,
                          const std::vector<int>& anchors,
                          std::vector<SE3d>* poses) {
  return InitializeOdometry(graph, anchors, EdgeMask(), poses);
}

Status InitializeOdometry(const PoseGraph& graph,
                          const std::vector<int>& anchors,
                          const EdgeMask& through, std::vector<SE3d>* poses) {
  if (poses == nullptr) return InvalidArgumentError("poses must not be null");
  std::vector<int> sorted_anchors;
  Status status = internal::CheckEdgeMask(graph, through);
  if (status.ok())
    status = internal::NormalizeAnchors(graph, anchors, &sorted_anchors);
  if (!status.ok()) return status;
  const SpanningForest forest =
      through.empty()
          ? BreadthFirstForest(graph.topology(), sorted_anchors)
          : BreadthFirstForest(graph.topology(), sorted_anchors, through);
  if (forest.unreached > 0)
    return internal::UnreachedError(
        graph, forest, through.empty() ? "" : " through the trusted edges");

  std::vector<SE3d> result(graph.num_vertices());
  for (const int a : sorted_anchors) result[a] = graph.vertices()[a].pose;
  ComposePosesAlongForest(graph, forest, &result);
  if (!AllFinite(result)) {
    return NumericalFailureError(
        "odometry initialisation produced a non-finite pose");
  }
  *poses = std::move(result);
  return Status::Ok();
}

Status InitializeChordal(const PoseGraph& graph,
                         const std::vector<int>& anchors,
                         std::vector<SE3d>* poses) {
  return InitializeChordal(graph, anchors, ChordalOptions(), poses);
}

Status InitializeChordal(const PoseGraph& graph,
                         const std::vector<int>& anchors,
                         const ChordalOptions& options,
                         std::vector<SE3d>* poses, ChordalReport* report) {
  if (poses == nullptr) return InvalidArgumentError("poses must not be null");
  ChordalReport local_report;
  if (report == nullptr) report = &local_report;
  *report = ChordalReport();
  const int n = graph.num_vertices();
  std::vector<int> sorted_anchors;
  Status status = internal::NormalizeAnchors(graph, anchors, &sorted_anchors);
  if (!status.ok()) return status;

  const ChordalEdges edges = UsableChordalEdges(graph);
  const SpanningForest forest =
      BreadthFirstForest(graph.topology(), sorted_anchors, edges.usable);
  if (forest.unreached > 0) {
    return internal::UnreachedError(
        graph, forest, " through edges with positive-definite information");
  }
  const FreeVertices free = NumberFreeVertices(n, sorted_anchors);
  std::vector<Eigen::Matrix3d> rotation(n);
  std::vector<Eigen::Vector3d> translation(n);
  for (int v = 0; v < n; ++v) {
    rotation[v] = graph.vertices()[v].pose.RotationMatrix();
    translation[v] = graph.vertices()[v].pose.translation();
  }
  if (options.robust != Robust::kNone) {
    status = RobustChordalStages(graph, edges, forest, free, options, &rotation,
                                 &translation, report);
  } else {
    StageSolver rotations_solver, translations_solver;
    HoldEdges(graph, free, options, 3, edges.usable, &rotations_solver);
    HoldEdges(graph, free, options, 1, edges.usable, &translations_solver,
              &rotations_solver);
    status = ChordalRotations(graph, edges, forest, free, options, {}, true,
                              &rotation, &rotations_solver);
    if (status.ok())
      status =
          ChordalTranslations(graph, edges, forest, free, options, rotation, {},
                              true, &translation, &translations_solver);
    report->rotation_used_cg = rotations_solver.used_cg;
    report->rotation_cg_iterations = rotations_solver.cg_iterations;
    report->translation_used_cg = translations_solver.used_cg;
    report->translation_cg_iterations = translations_solver.cg_iterations;
  }
  if (!status.ok()) return status;

  std::vector<SE3d> result(n);
  for (const int a : sorted_anchors) result[a] = graph.vertices()[a].pose;
  for (const int v : free.vertices)
    result[v] = SE3d(rotation[v], translation[v]);
  if (!AllFinite(result)) {
    return NumericalFailureError(
        "chordal initialisation produced a non-finite pose");
  }
  *poses = std::move(result);
  return Status::Ok();
}

}  // namespace liegraph
