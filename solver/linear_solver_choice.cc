#include "liegraph/solver/linear_solver_choice.h"

#include <suitesparse/cholmod.h>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace liegraph {

namespace {

using Pattern = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

// The symmetric pattern with one entry per vertex and one per coupling
// (self-loops, repeats and out-of-range ends ignored), each vertex v at
// row and column order[v] (v itself when `order` is empty).
Pattern SymmetricPattern(int vertices,
                         const std::vector<std::pair<int, int>>& edges,
                         const std::vector<int>& order = {}) {
  const auto at = [&](int v) { return order.empty() ? v : order[v]; };
  std::vector<Eigen::Triplet<double, int>> entries;
  entries.reserve(2 * edges.size() + vertices);
  for (int v = 0; v < vertices; ++v) entries.emplace_back(v, v, 1.0);
  for (const auto& [a, b] : edges) {
    if (a == b || a < 0 || b < 0 || a >= vertices || b >= vertices) continue;
    entries.emplace_back(at(a), at(b), 1.0);
    entries.emplace_back(at(b), at(a), 1.0);
  }
  Pattern pattern(vertices, vertices);
  pattern.setFromTriplets(entries.begin(), entries.end());
  return pattern;
}

}  // namespace

std::vector<int> FillReducingOrder(
    int vertices, const std::vector<std::pair<int, int>>& edges) {
  // AMDOrdering gives the inverse of the permutation P that reorders the
  // matrix as P·A·Pᵀ (the convention of Eigen's SimplicialCholesky): the
  // vertex at each new position.
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> inverse_order;
  Eigen::AMDOrdering<int>()(SymmetricPattern(vertices, edges), inverse_order);
  std::vector<int> order(vertices);
  for (int k = 0; k < vertices; ++k) order[inverse_order.indices()[k]] = k;
  return order;
}

std::vector<int> NestedDissectionOrder(
    int vertices, const std::vector<std::pair<int, int>>& edges) {
  if (vertices <= 0) return {};
  const Pattern pattern = SymmetricPattern(vertices, edges);
  cholmod_common common;
  cholmod_start(&common);
  common.print = 0;
  // The upper triangle is what CHOLMOD reads of a symmetric matrix
  // (stype 1); the full pattern's columns hold it, sorted.
  cholmod_sparse* upper =
      cholmod_allocate_sparse(vertices, vertices, pattern.nonZeros(), 1, 1, 1,
                              CHOLMOD_PATTERN, &common);
  std::vector<int> order;
  if (upper != nullptr) {
    int* columns = static_cast<int*>(upper->p);
    int* rows = static_cast<int*>(upper->i);
    int count = 0;
    for (int k = 0; k < vertices; ++k) {
      columns[k] = count;
      for (Pattern::InnerIterator it(pattern, k); it; ++it)
        if (it.index() <= k) rows[count++] = it.index();
    }
    columns[vertices] = count;
    std::vector<int> permutation(vertices);  // the vertex at each position
    if (cholmod_metis(upper, nullptr, 0, 1, permutation.data(), &common)) {
      order.assign(vertices, 0);
      for (int k = 0; k < vertices; ++k) order[permutation[k]] = k;
    }
    cholmod_free_sparse(&upper, &common);
  }
  cholmod_finish(&common);
  return order;
}

CholeskyEstimate EstimateCholesky(int vertices,
                                  const std::vector<std::pair<int, int>>& edges,
                                  int block_size, double stop_above_flops) {
  const std::vector<int> order =
      vertices > 0 ? FillReducingOrder(vertices, edges) : std::vector<int>();
  return EstimateCholeskyUnder(order, edges, block_size, stop_above_flops);
}

CholeskyEstimate EstimateCholeskyUnder(
    const std::vector<int>& order,
    const std::vector<std::pair<int, int>>& edges, int block_size,
    double stop_above_flops) {
  const int vertices = static_cast<int>(order.size());
  CholeskyEstimate estimate;
  estimate.vertices = vertices;
  estimate.block_size = block_size;
  if (vertices <= 0) return estimate;

  // The symmetric block pattern in that order.
  const Pattern reordered = SymmetricPattern(vertices, edges, order);

  // Column counts of L from the elimination tree: row k of L is the set of
  // vertices reachable in the tree from the non-zeros of A(0:k−1, k).
  // The flops, kept as the count goes: b³ Σ_j (c_j + 1)², c_j the entries
  // of column j found below the diagonal (an entry more in column j adds
  // b³ (2 c_j + 3)); exact, since every term is an integer below 2⁵³. The
  // blocks are Σ_j (c_j + 1).
  const double b = block_size;
  const double b3 = b * b * b;
  estimate.flops = b3 * vertices;
  estimate.factor_blocks = vertices;
  std::vector<int> parent(vertices, -1), mark(vertices, -1);
  std::vector<double> below_diagonal(vertices, 0.0);
  for (int k = 0; k < vertices && estimate.complete; ++k) {
    mark[k] = k;
    for (Pattern::InnerIterator it(reordered, k); it; ++it) {
      for (int i = it.index(); i < k && mark[i] != k; i = parent[i]) {
        if (parent[i] == -1) parent[i] = k;
        estimate.flops += b3 * (2 * below_diagonal[i] + 3);
        estimate.factor_blocks += 1;
        below_diagonal[i] += 1;
        mark[i] = k;
      }
    }
    if (estimate.flops > stop_above_flops) estimate.complete = false;
  }
  return estimate;
}

ceres::LinearSolverType ChooseLinearSolver(const CholeskyEstimate& estimate,
                                           std::string* reason) {
  const bool direct = estimate.flops <= kMaxSparseCholeskyFlops;
  if (reason != nullptr) {
    char line[200];
    std::snprintf(line, sizeof(line),
                  "sparse Cholesky would need %s%.2g flops per step (%s%.3g "
                  "blocks in L); %s %.0e",
                  estimate.complete ? "" : "over ", estimate.flops,
                  estimate.complete ? "" : "over ", estimate.factor_blocks,
                  direct ? "at most" : "above", kMaxSparseCholeskyFlops);
    *reason = line;
  }
  return direct ? ceres::SPARSE_NORMAL_CHOLESKY : ceres::CGNR;
}

int CgIterationsWorthFactorising(const CholeskyEstimate& estimate, int edges,
                                 int max_cg_iterations) {
  const double b = estimate.block_size;
  const double factor_bytes = estimate.factor_blocks * b * b * sizeof(double);
  if (!estimate.complete || factor_bytes > kMaxFallbackFactorBytes ||
      edges <= 0 || max_cg_iterations <= 0)
    return 0;
  const double worth = estimate.flops / (kCgIterationFlopsPerEdge * edges *
                                         kCgnrIterationsPerDirectIteration);
  return static_cast<int>(std::clamp(std::ceil(worth), 1.0,
                                     static_cast<double>(max_cg_iterations)));
}

double MaxSimplicialFlops(int block_size) {
  return block_size <= 3 ? kMaxSimplicialFlopsPlanar : kMaxSimplicialFlops;
}

ceres::SparseLinearAlgebraLibraryType ChooseSparseLibrary(
    const CholeskyEstimate& estimate, std::string* reason) {
  const double most = MaxSimplicialFlops(estimate.block_size);
  const bool small = estimate.flops <= most;
  if (reason != nullptr) {
    char line[120];
    std::snprintf(
        line, sizeof(line), "%s: %s %.0e flops",
        small ? "Eigen's simplicial Cholesky" : "CHOLMOD (supernodal)",
        small ? "at most" : "above", most);
    *reason = line;
  }
  return small ? ceres::EIGEN_SPARSE : ceres::SUITE_SPARSE;
}

}  // namespace liegraph
