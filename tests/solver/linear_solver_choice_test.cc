// EstimateCholesky() against exact fill counts (chains, trees, cliques) and
// against Eigen's own symbolic-plus-numeric factorisation of random graphs
// under the same AMD order; ChooseLinearSolver() on generated graphs; and
// Solve() reporting the choice and the function tolerance it implies.
#include "liegraph/solver/linear_solver_choice.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <random>

#include "liegraph/datasets/generate.h"
#include "liegraph/solver/solve.h"

namespace liegraph {
namespace {

using Edges = std::vector<std::pair<int, int>>;

// Σ_j b·(b·c_j)² for column counts c_j (in blocks, diagonal included).
double Flops(const std::vector<int>& column_counts, int b = 6) {
  double flops = 0;
  for (int c : column_counts) flops += b * double(b * c) * double(b * c);
  return flops;
}

TEST(EstimateCholesky, AChainHasNoFill) {
  const int n = 50;
  Edges chain;
  for (int k = 0; k + 1 < n; ++k) chain.emplace_back(k, k + 1);
  const CholeskyEstimate estimate = EstimateCholesky(n, chain);
  EXPECT_EQ(estimate.vertices, n);
  EXPECT_EQ(estimate.factor_blocks, 2 * n - 1);
  std::vector<int> counts(n - 1, 2);
  counts.push_back(1);
  EXPECT_DOUBLE_EQ(estimate.flops, Flops(counts));
}

TEST(EstimateCholesky, AStarHasNoFillAndRepeatedEdgesCountOnce) {
  const int n = 30;
  Edges star;
  for (int k = 1; k < n; ++k) {
    star.emplace_back(0, k);
    star.emplace_back(k, 0);  // the same coupling again
    star.emplace_back(k, k);  // a self-loop adds nothing
  }
  EXPECT_EQ(EstimateCholesky(n, star).factor_blocks, 2 * n - 1);
}

TEST(FillReducingOrder, APermutationThatLeavesAStarsHubToTheEnd) {
  const int n = 30;
  Edges star;
  for (int k = 1; k < n; ++k) star.emplace_back(0, k);
  const std::vector<int> order = FillReducingOrder(n, star);
  ASSERT_EQ(order.size(), static_cast<size_t>(n));
  std::vector<int> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (int k = 0; k < n; ++k) EXPECT_EQ(sorted[k], k);
  // Eliminating the hub first would fill the whole triangle; only the last
  // leaf can tie with it.
  EXPECT_GE(order[0], n - 2);
}

TEST(EstimateCholesky, ACliqueFillsTheWholeTriangle) {
  const int m = 12;
  Edges clique;
  for (int a = 0; a < m; ++a)
    for (int b = a + 1; b < m; ++b) clique.emplace_back(a, b);
  const CholeskyEstimate estimate = EstimateCholesky(m, clique, 3);
  EXPECT_EQ(estimate.factor_blocks, m * (m + 1) / 2);
  std::vector<int> counts;
  for (int c = m; c >= 1; --c) counts.push_back(c);
  EXPECT_DOUBLE_EQ(estimate.flops, Flops(counts, 3));
}

// A diagonally dominant matrix with the pattern of `edges`, each vertex v
// at row and column order[v] (v itself when `order` is empty): its numeric
// Cholesky factor has exactly the symbolic pattern.
Eigen::SparseMatrix<double> DiagonallyDominant(
    int n, const Edges& edges, const std::vector<int>& order = {}) {
  const auto at = [&order](int v) { return order.empty() ? v : order[v]; };
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::VectorXd degree = Eigen::VectorXd::Ones(n);
  for (const auto& [a, b] : edges) {
    if (a == b) continue;
    entries.emplace_back(at(a), at(b), -0.5);
    entries.emplace_back(at(b), at(a), -0.5);
    degree[at(a)] += 1;
    degree[at(b)] += 1;
  }
  for (int v = 0; v < n; ++v) entries.emplace_back(v, v, degree[v]);
  Eigen::SparseMatrix<double> matrix(n, n);
  matrix.setFromTriplets(entries.begin(), entries.end());
  return matrix;
}

TEST(EstimateCholesky, MatchesEigensFactorUnderTheSameOrder) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    const int n = 200;
    Edges edges;
    for (int k = 0; k + 1 < n; ++k) edges.emplace_back(k, k + 1);
    std::uniform_int_distribution<int> vertex(0, n - 1);
    for (int k = 0; k < 40 + 40 * trial; ++k)
      edges.emplace_back(vertex(rng), vertex(rng));
    const Eigen::SparseMatrix<double> matrix = DiagonallyDominant(n, edges);
    Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower,
                         Eigen::AMDOrdering<int>>
        cholesky(matrix);
    ASSERT_EQ(cholesky.info(), Eigen::Success);
    const Eigen::SparseMatrix<double> factor = cholesky.matrixL();
    EXPECT_EQ(EstimateCholesky(n, edges, 1).factor_blocks, factor.nonZeros())
        << "trial " << trial;
  }
}

GeneratedGraph Grid(const std::string& shape, int poses) {
  GenerateOptions options;
  EXPECT_TRUE(ParseName(shape, &options.shape)) << shape;
  options.poses = poses;
  GeneratedGraph generated;
  EXPECT_TRUE(Generate(options, &generated).ok());
  return generated;
}

Edges Couplings(const PoseGraph& graph) {
  Edges edges;
  for (const Edge& edge : graph.edges())
    edges.emplace_back(graph.IndexOf(edge.from), graph.IndexOf(edge.to));
  return edges;
}

// Σ_j c_j² over the columns of the scalar Cholesky factor of a diagonally
// dominant matrix with the pattern of `edges`, each vertex v at row and
// column order[v]: the factorisation's flops (up to a constant), counted by
// Eigen's numeric factor, independently of EstimateCholesky.
double FactorFlopsUnder(int n, const Edges& edges,
                        const std::vector<int>& order) {
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower,
                       Eigen::NaturalOrdering<int>>
      cholesky(DiagonallyDominant(n, edges, order));
  EXPECT_EQ(cholesky.info(), Eigen::Success);
  const Eigen::SparseMatrix<double> factor = cholesky.matrixL();
  double flops = 0;
  for (int j = 0; j < n; ++j) {
    const double c = factor.outerIndexPtr()[j + 1] - factor.outerIndexPtr()[j];
    flops += c * c;
  }
  return flops;
}

// METIS's order is a permutation, and on a surface (a generated sphere) its
// factor costs less than AMD's.
TEST(NestedDissectionOrder, APermutationWithLessWorkThanAmdOnASurface) {
  const PoseGraph graph = Grid("sphere", 6400).graph;
  const Edges edges = Couplings(graph);
  const int n = graph.num_vertices();
  const std::vector<int> nested = NestedDissectionOrder(n, edges);
  ASSERT_EQ(static_cast<int>(nested.size()), n) << "CHOLMOD without METIS?";
  std::vector<int> sorted = nested;
  std::sort(sorted.begin(), sorted.end());
  for (int k = 0; k < n; ++k) ASSERT_EQ(sorted[k], k);
  const double amd = FactorFlopsUnder(n, edges, FillReducingOrder(n, edges));
  const double metis = FactorFlopsUnder(n, edges, nested);
  std::printf("sphere of %d poses: factor flops AMD %.3g, METIS %.3g\n", n, amd,
              metis);
  EXPECT_LT(metis, 0.8 * amd);
  EXPECT_TRUE(NestedDissectionOrder(0, {}).empty());
}

TEST(ChooseLinearSolver, CholeskyForTrajectoriesConjugateGradientsForLattices) {
  const GeneratedGraph sphere = Grid("sphere", 2500);
  std::string reason;
  EXPECT_EQ(ChooseLinearSolver(EstimateCholesky(2500, Couplings(sphere.graph)),
                               &reason),
            ceres::SPARSE_NORMAL_CHOLESKY);
  EXPECT_THAT(reason, ::testing::HasSubstr("at most"));

  const GeneratedGraph grid = Grid("grid", 10000);
  const CholeskyEstimate estimate =
      EstimateCholesky(10000, Couplings(grid.graph));
  EXPECT_GT(estimate.flops, kMaxSparseCholeskyFlops);
  EXPECT_EQ(ChooseLinearSolver(estimate, &reason), ceres::CGNR);
  EXPECT_THAT(reason, ::testing::HasSubstr("above"));
  EXPECT_TRUE(estimate.complete);

  // Stopped early: lower bounds above the stop, the same choice, and said.
  const CholeskyEstimate stopped = EstimateCholesky(
      10000, Couplings(grid.graph), 6, kMaxSparseCholeskyFlops);
  EXPECT_FALSE(stopped.complete);
  EXPECT_GT(stopped.flops, kMaxSparseCholeskyFlops);
  EXPECT_LT(stopped.flops, estimate.flops);
  EXPECT_LT(stopped.factor_blocks, estimate.factor_blocks);
  EXPECT_EQ(ChooseLinearSolver(stopped, &reason), ceres::CGNR);
  EXPECT_THAT(reason, ::testing::HasSubstr("would need over "));
  // A stop above the total changes nothing.
  const CholeskyEstimate unstopped =
      EstimateCholesky(10000, Couplings(grid.graph), 6, 1.01 * estimate.flops);
  EXPECT_TRUE(unstopped.complete);
  EXPECT_EQ(unstopped.flops, estimate.flops);
  // The running count is exact (integers below 2⁵³): a stop at the total
  // is not passed, one just below it is.
  EXPECT_TRUE(EstimateCholesky(10000, Couplings(grid.graph), 6, estimate.flops)
                  .complete);
  EXPECT_FALSE(EstimateCholesky(10000, Couplings(grid.graph), 6,
                                std::nextafter(estimate.flops, 0.0))
                   .complete);
}

// The budget is one factorisation's flops in CG iterations over the
// iteration ratio: it grows with the flops, shrinks with the edges, stays
// within [1, max_cg_iterations], and is 0 where nothing can be factorised.
TEST(CgIterationsWorthFactorising, TheFactorisationsCostInCgIterations) {
  CholeskyEstimate estimate;
  estimate.vertices = 10000;
  estimate.factor_blocks = 1e6;
  estimate.flops = 1e10;
  const int edges = 20000;
  // 1e10 / (2000 · 2e4 · 2.5), worked by hand: 100.
  EXPECT_EQ(CgIterationsWorthFactorising(estimate, edges, 500), 100);
  EXPECT_EQ(CgIterationsWorthFactorising(estimate, 2 * edges, 500), 50);
  EXPECT_EQ(CgIterationsWorthFactorising(estimate, edges, 80), 80);
  estimate.flops = 1e11;  // 1000: CG's cap
  EXPECT_EQ(CgIterationsWorthFactorising(estimate, edges, 500), 500);
  estimate.flops = 1;
  EXPECT_EQ(CgIterationsWorthFactorising(estimate, edges, 500), 1);
  estimate.flops = 1e10;
  estimate.complete = false;  // a lower bound: out of reach
  EXPECT_EQ(CgIterationsWorthFactorising(estimate, edges, 500), 0);
  estimate.complete = true;
  estimate.factor_blocks = kMaxFallbackFactorBytes / (36 * 8) * 1.01;
  EXPECT_EQ(CgIterationsWorthFactorising(estimate, edges, 500), 0);
  estimate.factor_blocks = 1e6;
  EXPECT_EQ(CgIterationsWorthFactorising(estimate, 0, 500), 0);
}

TEST(ChooseSparseLibrary, SimplicialForSmallFactorisationsSupernodalAbove) {
  CholeskyEstimate estimate;
  std::string reason;
  estimate.flops = kMaxSimplicialFlops;
  EXPECT_EQ(ChooseSparseLibrary(estimate, &reason), ceres::EIGEN_SPARSE);
  EXPECT_THAT(reason, ::testing::HasSubstr("Eigen"));
  estimate.flops = 1.01 * kMaxSimplicialFlops;
  EXPECT_EQ(ChooseSparseLibrary(estimate, &reason), ceres::SUITE_SPARSE);
  EXPECT_THAT(reason, ::testing::HasSubstr("CHOLMOD"));
  // Planar blocks (3×3) stay with Eigen's up to their own bound.
  estimate.block_size = 3;
  EXPECT_EQ(ChooseSparseLibrary(estimate, &reason), ceres::EIGEN_SPARSE);
  estimate.flops = kMaxSimplicialFlopsPlanar;
  EXPECT_EQ(ChooseSparseLibrary(estimate, &reason), ceres::EIGEN_SPARSE);
  estimate.flops = 1.01 * kMaxSimplicialFlopsPlanar;
  EXPECT_EQ(ChooseSparseLibrary(estimate, &reason), ceres::SUITE_SPARSE);
  EXPECT_THAT(reason, ::testing::HasSubstr("5e+09"));
}

TEST(SolveChoosesTheSparseLibrary, UnlessOneIsGiven) {
  const GeneratedGraph small = Grid("sphere", 400);
  SolveOptions options;
  options.num_threads = 1;
  SolveReport report;
  ASSERT_TRUE(Solve(small.graph, options, &report).ok());
  ASSERT_LE(report.cholesky_estimate.flops, kMaxSimplicialFlops);
  EXPECT_EQ(report.summary.sparse_linear_algebra_library_type,
            ceres::EIGEN_SPARSE);
  EXPECT_THAT(report.linear_solver_reason, ::testing::HasSubstr("Eigen"));
  const double chi2 = report.g2o_chi2_final;

  options.sparse_library = ceres::SUITE_SPARSE;
  ASSERT_TRUE(Solve(small.graph, options, &report).ok());
  EXPECT_EQ(report.summary.sparse_linear_algebra_library_type,
            ceres::SUITE_SPARSE);
  EXPECT_NEAR(report.g2o_chi2_final, chi2, 1e-8 * chi2);
}

TEST(SolveChoosesTheLinearSolver, AndTheFunctionToleranceThatGoesWithIt) {
  const GeneratedGraph sphere = Grid("sphere", 400);
  SolveOptions options;
  options.num_threads = 1;
  SolveReport report;
  ASSERT_TRUE(Solve(sphere.graph, options, &report).ok());
  EXPECT_EQ(report.summary.linear_solver_type_used,
            ceres::SPARSE_NORMAL_CHOLESKY);
  EXPECT_GT(report.cholesky_estimate.flops, 0);
  EXPECT_THAT(report.linear_solver_reason, ::testing::HasSubstr("flops"));
  EXPECT_EQ(report.function_tolerance, kDirectFunctionTolerance);

  options.linear_solver = ceres::CGNR;
  ASSERT_TRUE(Solve(sphere.graph, options, &report).ok());
  EXPECT_EQ(report.summary.linear_solver_type_used, ceres::CGNR);
  EXPECT_EQ(report.linear_solver_reason, "given");
  EXPECT_EQ(report.function_tolerance, kIterativeFunctionTolerance);

  options.function_tolerance = 1e-9;
  ASSERT_TRUE(Solve(sphere.graph, options, &report).ok());
  EXPECT_EQ(report.function_tolerance, 1e-9);
  EXPECT_EQ(report.summary.linear_solver_type_used, ceres::CGNR);
}

}  // namespace
}  // namespace liegraph
