// Initial poses for the solver (see initialize.h): gauge choice, odometry
// along a breadth-first spanning tree, chordal initialisation by sparse linear
// least squares with Eigen's solvers (SimplicialLDLT or ConjugateGradient).
#include "liegraph/solver/initialize.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SVD>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include "liegraph/solver/linear_solver_choice.h"
#include "liegraph/solver/metrics.h"

namespace liegraph {
namespace {

// kAutomatic uses conjugate gradients when the sparse Cholesky of the 3N×3N
// rotation system would be expensive: when its AMD-ordered factor needs more
// than kCgAboveCholeskyFlops, or more than kCgAboveCholeskyFlopsIfDense on a
// well-connected graph (average degree ≥ kMinCgAverageDegree: lattices, on
// which Jacobi-CG converges in 100–250 iterations). Measured 2026-12-12,
// best of 3, Cholesky / CG seconds at the factor's flops:
//   parking-garage (degree 7.6)  3e6   0.011 / 0.126   (chain-like: CG slow)
//   sphere2500                   7e7   0.047 / 0.084
//   torus3D                      1.6e8 0.126 / 0.133
//   generated sphere, 10k poses  7.7e8 0.32  / 0.54
//   generated corridor, 20k      1.2e9 0.67  / 1.57
//   generated torus, 10k         1.1e9 0.52  / 0.42
//   generated grids 1k/2k/5k/10k 6.9e7 / 3.2e8 / 2.8e9 / 1.5e10 flops:
//                                0.030 / 0.16 / 1.37 / 9.8 against
//                                0.015 / 0.040 / 0.145 / 0.32
// Flops alone do not separate the two: CG also needs a well-conditioned
// system, which lattices have and chains and surfaces do not.
constexpr double kCgAboveCholeskyFlops = 2e9;
constexpr double kCgAboveCholeskyFlopsIfDense = 1e8;
constexpr double kMinCgAverageDegree = 5.0;

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
// One row per scalar unknown, one column per right-hand side.
using Unknowns = Eigen::Matrix<double, Eigen::Dynamic, 3>;

// Vertex indices of the ends of every edge.
struct EdgeEnds {
  std::vector<int> from;
  std::vector<int> to;
};

Status ResolveEdges(const PoseGraph& graph, EdgeEnds* ends) {
  const internal::VertexLookup lookup(graph);
  const int m = static_cast<int>(graph.edges.size());
  ends->from.resize(m);
  ends->to.resize(m);
  for (int e = 0; e < m; ++e) {
    const Edge& edge = graph.edges[e];
    ends->from[e] = lookup.IndexOf(edge.from);
    ends->to[e] = lookup.IndexOf(edge.to);
    if (ends->from[e] < 0 || ends->to[e] < 0) {
      std::string where = "edge " + std::to_string(edge.from) + " -> " +
                          std::to_string(edge.to);
      if (edge.line > 0) where += " (line " + std::to_string(edge.line) + ")";
      return Status::Error(where + " names an unknown vertex");
    }
  }
  return Status::Ok();
}

// Checks the anchors and returns them sorted, without repeats.
Status NormalizeAnchors(const PoseGraph& graph, const std::vector<int>& anchors,
                        std::vector<int>* sorted) {
  const int n = static_cast<int>(graph.vertices.size());
  for (int a : anchors) {
    if (a < 0 || a >= n) {
      return Status::Error("anchor index " + std::to_string(a) +
                           " is not a vertex index (graph has " +
                           std::to_string(n) + " vertices)");
    }
  }
  *sorted = anchors;
  std::sort(sorted->begin(), sorted->end());
  sorted->erase(std::unique(sorted->begin(), sorted->end()), sorted->end());
  if (sorted->empty() && n > 0) return Status::Error("no anchor vertex given");
  return Status::Ok();
}

// A breadth-first spanning forest over the edges with use[e], grown from all
// anchors at once: `order` lists the reached non-anchor vertices parents
// first, parent_edge[v] is the edge that reached v (-1 for anchors and
// unreached vertices).
struct SpanningTree {
  std::vector<int> order;
  std::vector<int> parent_edge;
  int unreached = 0;
  int first_unreached = -1;
};

SpanningTree BreadthFirstTree(int n, const EdgeEnds& ends,
                              const std::vector<char>& use,
                              const std::vector<int>& anchors) {
  // Undirected adjacency in compressed rows (edge indices).
  std::vector<int> offset(n + 1, 0);
  const int m = static_cast<int>(ends.from.size());
  for (int e = 0; e < m; ++e) {
    if (!use[e]) continue;
    ++offset[ends.from[e] + 1];
    ++offset[ends.to[e] + 1];
  }
  for (int v = 0; v < n; ++v) offset[v + 1] += offset[v];
  std::vector<int> incident(offset[n]);
  std::vector<int> fill(offset.begin(), offset.end() - 1);
  for (int e = 0; e < m; ++e) {
    if (!use[e]) continue;
    incident[fill[ends.from[e]]++] = e;
    incident[fill[ends.to[e]]++] = e;
  }

  SpanningTree tree;
  tree.parent_edge.assign(n, -1);
  std::vector<char> reached(n, 0);
  std::vector<int> queue;
  queue.reserve(n);
  for (int a : anchors) {
    reached[a] = 1;
    queue.push_back(a);
  }
  tree.order.reserve(n);
  for (size_t head = 0; head < queue.size(); ++head) {
    const int v = queue[head];
    for (int k = offset[v]; k < offset[v + 1]; ++k) {
      const int e = incident[k];
      const int w = ends.from[e] == v ? ends.to[e] : ends.from[e];
      if (reached[w]) continue;
      reached[w] = 1;
      tree.parent_edge[w] = e;
      tree.order.push_back(w);
      queue.push_back(w);
    }
  }
  for (int v = 0; v < n; ++v) {
    if (reached[v]) continue;
    if (tree.unreached++ == 0) tree.first_unreached = v;
  }
  return tree;
}

Status UnreachedError(const PoseGraph& graph, const SpanningTree& tree,
                      const char* through) {
  return Status::Error(std::to_string(tree.unreached) + " vertices (e.g. id " +
                       std::to_string(graph.vertices[tree.first_unreached].id) +
                       ") are not connected to an anchor" + through +
                       "; fix one vertex per connected component");
}

bool AllFinite(const std::vector<SE3d>& poses) {
  for (const SE3d& pose : poses) {
    if (!pose.rotation().coeffs().allFinite() ||
        !pose.translation().allFinite()) {
      return false;
    }
  }
  return true;
}

// The nearest rotation (Frobenius) to M: U diag(1, 1, det(UVᵀ)) Vᵀ.
Eigen::Matrix3d ProjectToRotation(const Eigen::Matrix3d& M) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(
      M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d sign = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0)
    sign(2, 2) = -1;
  return svd.matrixU() * sign * svd.matrixV().transpose();
}

// ---------------------------------------------------------------------------
// The normal equations H X = B of min Σ_e w_e ‖X_j − C_eᵀ X_i − D_e‖²_F over
// the free vertices: X_v is the kDof×3 unknown of vertex v (kDof scalar
// unknowns, one column per right-hand side), C_e an orthogonal kDof×kDof block
// (so the diagonal blocks of H are multiples of I), D_e kDof×3. Anchors' X are
// given.
template <int kDof>
class NormalEquations {
 public:
  using Coupling = Eigen::Matrix<double, kDof, kDof>;
  using Offset = Eigen::Matrix<double, kDof, 3>;

  // free_index[v]: the place of vertex v among the free ones, -1 for anchors.
  NormalEquations(const std::vector<int>& free_index, int free_vertices,
                  int terms)
      : free_index_(free_index),
        diagonal_(free_vertices, 0.0),
        rhs_(Unknowns::Zero(kDof * free_vertices, 3)) {
    triplets_.reserve(2 * kDof * kDof * static_cast<size_t>(terms) +
                      kDof * free_vertices);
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

  const std::vector<int>& free_index_;
  std::vector<double> diagonal_;
  std::vector<Eigen::Triplet<double, int>> triplets_;
  Unknowns rhs_;
};

// Solves H X = B column by column. X holds the warm start, which only
// conjugate gradients use; *cg_iterations is the most any column took.
Status SolveNormalEquations(const SparseMatrix& H, const Unknowns& B,
                            bool use_cg, const ChordalOptions& options,
                            Unknowns* X, int* cg_iterations) {
  if (H.rows() == 0) return Status::Ok();
  if (!use_cg) {
    const Eigen::SimplicialLDLT<SparseMatrix> ldlt(H);  // AMD order
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0)) {
      return Status::Error("the chordal system is singular or indefinite");
    }
    *X = ldlt.solve(B);
    return Status::Ok();
  }
  // Jacobi-preconditioned (Eigen's default DiagonalPreconditioner).
  Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper> cg(H);
  if (options.cg_max_iterations > 0)
    cg.setMaxIterations(options.cg_max_iterations);
  const Unknowns initial_residual = B - H * *X;
  for (int c = 0; c < 3; ++c) {
    // Eigen stops at ‖b − H x‖ ≤ tolerance · ‖b‖; we want
    // tolerance · max(‖b‖, ‖b − H x₀‖).
    const double b_norm = B.col(c).norm();
    const double scale =
        b_norm > 0 ? std::max(1.0, initial_residual.col(c).norm() / b_norm)
                   : 1.0;
    cg.setTolerance(options.cg_relative_tolerance * scale);
    Eigen::VectorXd x = X->col(c);
    x = cg.solveWithGuess(B.col(c), x);
    X->col(c) = x;
    *cg_iterations =
        std::max(*cg_iterations, static_cast<int>(cg.iterations()));
    if (cg.info() != Eigen::Success) {
      return Status::Error("conjugate gradients did not converge in " +
                           std::to_string(cg.iterations()) +
                           " iterations (relative residual " +
                           std::to_string(cg.error() / scale) + ")");
    }
  }
  return Status::Ok();
}

}  // namespace

std::vector<int> GaugeVertices(const PoseGraph& graph,
                               bool fix_each_component) {
  const int n = static_cast<int>(graph.vertices.size());
  std::vector<int> gauge;
  if (n == 0) return gauge;
  const internal::VertexLookup lookup(graph);
  for (int64_t id : graph.fixed) {
    const int v = lookup.IndexOf(id);
    if (v >= 0) gauge.push_back(v);
  }
  if (gauge.empty()) {
    int lowest = 0;
    for (int v = 1; v < n; ++v) {
      if (graph.vertices[v].id < graph.vertices[lowest].id) lowest = v;
    }
    gauge.push_back(lowest);
  }
  if (fix_each_component) {
    // Components by union–find over the edges whose ends are vertices.
    std::vector<int> root(n);
    for (int v = 0; v < n; ++v) root[v] = v;
    auto find = [&root](int v) {
      while (root[v] != v) v = root[v] = root[root[v]];
      return v;
    };
    for (const Edge& edge : graph.edges) {
      const int i = lookup.IndexOf(edge.from);
      const int j = lookup.IndexOf(edge.to);
      if (i < 0 || j < 0) continue;
      root[find(i)] = find(j);
    }
    std::vector<int> lowest(n, -1);  // per root: its lowest-id vertex
    std::vector<char> anchored(n, 0);
    for (int v : gauge) anchored[find(v)] = 1;
    for (int v = 0; v < n; ++v) {
      const int r = find(v);
      if (lowest[r] < 0 || graph.vertices[v].id < graph.vertices[lowest[r]].id)
        lowest[r] = v;
    }
    for (int v = 0; v < n; ++v) {
      if (root[v] == v && !anchored[v]) gauge.push_back(lowest[v]);
    }
  }
  std::sort(gauge.begin(), gauge.end());
  gauge.erase(std::unique(gauge.begin(), gauge.end()), gauge.end());
  return gauge;
}

Status InitializeOdometry(const PoseGraph& graph,
                          const std::vector<int>& anchors,
                          std::vector<SE3d>* poses) {
  if (poses == nullptr) return Status::Error("poses must not be null");
  const int n = static_cast<int>(graph.vertices.size());
  std::vector<int> sorted_anchors;
  Status status = NormalizeAnchors(graph, anchors, &sorted_anchors);
  if (!status.ok()) return status;
  EdgeEnds ends;
  status = ResolveEdges(graph, &ends);
  if (!status.ok()) return status;
  std::vector<char> use(graph.edges.size());
  for (size_t e = 0; e < use.size(); ++e) use[e] = ends.from[e] != ends.to[e];
  const SpanningTree tree = BreadthFirstTree(n, ends, use, sorted_anchors);
  if (tree.unreached > 0) return UnreachedError(graph, tree, "");

  std::vector<SE3d> result(n);
  for (int a : sorted_anchors) result[a] = graph.vertices[a].pose;
  for (int v : tree.order) {
    const int e = tree.parent_edge[v];
    const Edge& edge = graph.edges[e];
    result[v] = ends.to[e] == v
                    ? result[ends.from[e]] * edge.measurement
                    : result[ends.to[e]] * edge.measurement.Inverse();
  }
  if (!AllFinite(result)) {
    return Status::Error("odometry initialisation produced a non-finite pose");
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
  if (poses == nullptr) return Status::Error("poses must not be null");
  ChordalReport local_report;
  if (report == nullptr) report = &local_report;
  *report = ChordalReport();
  const int n = static_cast<int>(graph.vertices.size());
  const int m = static_cast<int>(graph.edges.size());
  std::vector<int> sorted_anchors;
  Status status = NormalizeAnchors(graph, anchors, &sorted_anchors);
  if (!status.ok()) return status;
  EdgeEnds ends;
  status = ResolveEdges(graph, &ends);
  if (!status.ok()) return status;

  std::vector<ChordalWeights> weights(m);
  std::vector<char> usable(m, 0);
  int usable_edges = 0;
  for (int e = 0; e < m; ++e) {
    weights[e] = ChordalWeightsOf(graph.edges[e].information);
    usable[e] = weights[e].kappa > 0 && weights[e].tau > 0 &&
                std::isfinite(weights[e].kappa) &&
                std::isfinite(weights[e].tau) && ends.from[e] != ends.to[e];
    usable_edges += usable[e];
  }
  const SpanningTree tree = BreadthFirstTree(n, ends, usable, sorted_anchors);
  if (tree.unreached > 0) {
    return UnreachedError(graph, tree,
                          " through edges with positive-definite information");
  }

  // Free vertices in graph order.
  std::vector<int> free_index(n, -1);
  std::vector<int> free_vertices;
  {
    std::vector<char> is_anchor(n, 0);
    for (int a : sorted_anchors) is_anchor[a] = 1;
    for (int v = 0; v < n; ++v) {
      if (is_anchor[v]) continue;
      free_index[v] = static_cast<int>(free_vertices.size());
      free_vertices.push_back(v);
    }
  }
  const int f = static_cast<int>(free_vertices.size());
  bool use_cg = false;
  switch (options.linear_solver) {
    case ChordalOptions::LinearSolver::kAutomatic: {
      std::vector<std::pair<int, int>> couplings;
      couplings.reserve(usable_edges);
      for (int e = 0; e < m; ++e) {
        const int i = free_index[ends.from[e]], j = free_index[ends.to[e]];
        if (usable[e] && i >= 0 && j >= 0) couplings.emplace_back(i, j);
      }
      const double flops = EstimateCholesky(f, couplings, 3).flops;
      const bool dense = 2.0 * usable_edges >= kMinCgAverageDegree * n;
      use_cg = flops > kCgAboveCholeskyFlops ||
               (dense && flops > kCgAboveCholeskyFlopsIfDense);
      break;
    }
    case ChordalOptions::LinearSolver::kSparseCholesky:
      break;
    case ChordalOptions::LinearSolver::kConjugateGradient:
      use_cg = true;
      break;
  }
  report->rotation_used_cg = report->translation_used_cg = use_cg && f > 0;

  // Rotations. The unknown of vertex v is X_v = R_vᵀ (its 3 columns are the 3
  // right-hand sides): κ‖R_j − R_i A‖²_F = κ‖X_j − Aᵀ X_i‖²_F. Warm start: the
  // rotations composed along the tree.
  std::vector<Eigen::Matrix3d> rotation(n);
  for (int v = 0; v < n; ++v)
    rotation[v] = graph.vertices[v].pose.RotationMatrix();
  Unknowns x(3 * f, 3);
  {
    NormalEquations<3> equations(free_index, f, usable_edges);
    auto fixed = [&rotation](int v) { return rotation[v].transpose(); };
    for (int e = 0; e < m; ++e) {
      if (!usable[e]) continue;
      equations.Add(ends.from[e], ends.to[e], weights[e].kappa,
                    graph.edges[e].measurement.RotationMatrix(),
                    Eigen::Matrix3d::Zero(), fixed);
    }
    for (int v : tree.order) {
      const int e = tree.parent_edge[v];
      const Eigen::Matrix3d A = graph.edges[e].measurement.RotationMatrix();
      rotation[v] = ends.to[e] == v
                        ? Eigen::Matrix3d(rotation[ends.from[e]] * A)
                        : Eigen::Matrix3d(rotation[ends.to[e]] * A.transpose());
    }
    for (int a = 0; a < f; ++a)
      x.middleRows<3>(3 * a) = rotation[free_vertices[a]].transpose();
    status = SolveNormalEquations(equations.Matrix(), equations.rhs(), use_cg,
                                  options, &x, &report->rotation_cg_iterations);
  }
  if (!status.ok())
    return Status::Error("chordal rotations: " + status.message());
  for (int a = 0; a < f; ++a) {
    const Eigen::Matrix3d relaxed = x.middleRows<3>(3 * a).transpose();
    if (!relaxed.allFinite()) {
      return Status::Error("chordal rotations: non-finite solution");
    }
    rotation[free_vertices[a]] = ProjectToRotation(relaxed);
  }

  // Translations: τ‖t_j − t_i − R_i t̃_ij‖², a weighted graph Laplacian (the
  // unknown of vertex v is the row t_vᵀ). Warm start: composed along the tree.
  std::vector<Eigen::Vector3d> translation(n);
  for (int v = 0; v < n; ++v)
    translation[v] = graph.vertices[v].pose.translation();
  Unknowns y(f, 3);
  {
    NormalEquations<1> equations(free_index, f, usable_edges);
    auto fixed = [&translation](int v) { return translation[v].transpose(); };
    for (int e = 0; e < m; ++e) {
      if (!usable[e]) continue;
      const int i = ends.from[e];
      equations.Add(
          i, ends.to[e], weights[e].tau, Eigen::Matrix<double, 1, 1>(1.0),
          (rotation[i] * graph.edges[e].measurement.translation()).transpose(),
          fixed);
    }
    for (int v : tree.order) {
      const int e = tree.parent_edge[v];
      const Eigen::Vector3d& z = graph.edges[e].measurement.translation();
      translation[v] =
          ends.to[e] == v
              ? Eigen::Vector3d(translation[ends.from[e]] +
                                rotation[ends.from[e]] * z)
              : Eigen::Vector3d(translation[ends.to[e]] - rotation[v] * z);
    }
    for (int a = 0; a < f; ++a)
      y.row(a) = translation[free_vertices[a]].transpose();
    status =
        SolveNormalEquations(equations.Matrix(), equations.rhs(), use_cg,
                             options, &y, &report->translation_cg_iterations);
  }
  if (!status.ok()) {
    return Status::Error("chordal translations: " + status.message());
  }

  std::vector<SE3d> result(n);
  for (int a : sorted_anchors) result[a] = graph.vertices[a].pose;
  for (int a = 0; a < f; ++a) {
    const int v = free_vertices[a];
    result[v] = SE3d(rotation[v], Eigen::Vector3d(y.row(a).transpose()));
  }
  if (!AllFinite(result)) {
    return Status::Error("chordal initialisation produced a non-finite pose");
  }
  *poses = std::move(result);
  return Status::Ok();
}

}  // namespace liegraph
