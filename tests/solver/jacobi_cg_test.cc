// Tests of solver/internal/jacobi_cg.h against independent solvers (Eigen's
// sparse LDLᵀ and its ConjugateGradient): the solution, each column's own
// stopping rule, warm starts, zero right-hand sides, the iteration limit, and
// a system large enough for the product to be split over threads.
#include "liegraph/solver/internal/jacobi_cg.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <random>
#include <vector>

namespace liegraph {
namespace {

using Sparse = Eigen::SparseMatrix<double>;
using Columns = Eigen::Matrix<double, Eigen::Dynamic, 3>;

// A connection Laplacian on 3×3 blocks (a rotation and a weight on each
// edge) plus a small shift: symmetric positive definite, the shape of the
// chordal rotation system.
class ConnectionLaplacian {
 public:
  explicit ConnectionLaplacian(int vertices) : diagonal_(vertices, 1e-3) {}

  // R random, or the identity when `consistent` (the rotations of a
  // noise-free graph whose poses are all equal: H is then the weighted
  // Laplacian ⊗ I₃ plus the shift, as ill-conditioned as a real graph's).
  void AddEdge(int i, int j, std::mt19937* rng, bool consistent = false) {
    std::uniform_real_distribution<double> weight(0.5, 20.0);
    std::normal_distribution<double> normal;
    const double w = weight(*rng);
    Eigen::Matrix3d R = Eigen::Quaterniond(normal(*rng), normal(*rng),
                                           normal(*rng), normal(*rng))
                            .normalized()
                            .toRotationMatrix();
    if (consistent) R.setIdentity();
    diagonal_[i] += w;
    diagonal_[j] += w;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        entries_.emplace_back(3 * i + r, 3 * j + c, -w * R(r, c));
        entries_.emplace_back(3 * j + c, 3 * i + r, -w * R(r, c));
      }
    }
  }

  Sparse Matrix() const {
    std::vector<Eigen::Triplet<double>> entries = entries_;
    const int vertices = static_cast<int>(diagonal_.size());
    for (int v = 0; v < vertices; ++v)
      for (int r = 0; r < 3; ++r)
        entries.emplace_back(3 * v + r, 3 * v + r, diagonal_[v]);
    Sparse H(3 * vertices, 3 * vertices);
    H.setFromTriplets(entries.begin(), entries.end());
    return H;
  }

 private:
  std::vector<double> diagonal_;
  std::vector<Eigen::Triplet<double>> entries_;
};

// The connection Laplacian of a side³ lattice (edges to the lattice
// neighbours): a bipartite graph, like the generated grids.
Sparse LatticeConnectionLaplacian(int side, std::mt19937* rng,
                                  bool consistent = false) {
  ConnectionLaplacian laplacian(side * side * side);
  auto index = [side](int x, int y, int z) {
    return (z * side + y) * side + x;
  };
  for (int z = 0; z < side; ++z)
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) {
        if (x + 1 < side)
          laplacian.AddEdge(index(x, y, z), index(x + 1, y, z), rng,
                            consistent);
        if (y + 1 < side)
          laplacian.AddEdge(index(x, y, z), index(x, y + 1, z), rng,
                            consistent);
        if (z + 1 < side)
          laplacian.AddEdge(index(x, y, z), index(x, y, z + 1), rng,
                            consistent);
      }
  return laplacian.Matrix();
}

// Random rotations and weights on a path plus random edges.
Sparse RandomConnectionLaplacian(int vertices, int edges_per_vertex,
                                 std::mt19937* rng) {
  std::uniform_int_distribution<int> vertex(0, vertices - 1);
  ConnectionLaplacian laplacian(vertices);
  for (int v = 1; v < vertices; ++v) laplacian.AddEdge(v - 1, v, rng);
  for (int k = 0; k < (edges_per_vertex - 1) * vertices; ++k) {
    const int i = vertex(*rng), j = vertex(*rng);
    if (i != j) laplacian.AddEdge(i, j, rng);
  }
  return laplacian.Matrix();
}

Columns RandomColumns(Eigen::Index rows, std::mt19937* rng) {
  std::normal_distribution<double> normal;
  Columns B(rows, 3);
  for (Eigen::Index k = 0; k < B.size(); ++k) B.data()[k] = normal(*rng);
  return B;
}

TEST(JacobiCgTest, SolvesAsTheSparseCholeskyDoes) {
  std::mt19937 rng(1);
  const Sparse H = RandomConnectionLaplacian(300, 3, &rng);
  const Columns B = RandomColumns(H.rows(), &rng);
  const Columns exact = Eigen::SimplicialLDLT<Sparse>(H).solve(B);
  Columns X = Columns::Zero(H.rows(), 3);
  const internal::CgOutcome outcome =
      internal::SolveByJacobiCg(H, B, 1e-12, 10000, 0, &X);
  ASSERT_TRUE(outcome.converged);
  EXPECT_GT(outcome.iterations, 10);
  EXPECT_LE(outcome.relative_residual, 1e-12);
  for (int c = 0; c < 3; ++c) {
    // The stop is on the recursively updated residual; the true one drifts
    // from it by rounding.
    EXPECT_LE((B.col(c) - H * X.col(c)).norm(), 1e-10 * B.col(c).norm());
    EXPECT_LE((X.col(c) - exact.col(c)).norm(), 1e-6 * exact.col(c).norm());
  }
}

TEST(JacobiCgTest, EachColumnStopsOnItsOwnTarget) {
  std::mt19937 rng(2);
  const Sparse H = RandomConnectionLaplacian(200, 3, &rng);
  Columns B = RandomColumns(H.rows(), &rng);
  B.col(1).setZero();  // gives x = 0 whatever the warm start
  const Columns exact = Eigen::SimplicialLDLT<Sparse>(H).solve(B);
  Columns X = RandomColumns(H.rows(), &rng);
  X.col(2) = exact.col(2);  // already solved: no iteration should move it
  const Columns warm = X;
  const double tolerance = 1e-6;
  const internal::CgOutcome outcome =
      internal::SolveByJacobiCg(H, B, tolerance, 10000, 0, &X);
  ASSERT_TRUE(outcome.converged);
  EXPECT_EQ(X.col(1).norm(), 0.0);
  EXPECT_EQ(X.col(2), warm.col(2));
  // Column 0 meets tolerance · max(‖b‖, ‖b − H x⁰‖).
  const double start = (B.col(0) - H * warm.col(0)).norm();
  EXPECT_LE((B.col(0) - H * X.col(0)).norm(),
            tolerance * std::max(B.col(0).norm(), start));
  EXPECT_GT((B.col(0) - H * X.col(0)).norm(), 0.0);
}

TEST(JacobiCgTest, IterationLimitIsNotConvergence) {
  std::mt19937 rng(3);
  const Sparse H = RandomConnectionLaplacian(500, 2, &rng);
  const Columns B = RandomColumns(H.rows(), &rng);
  Columns X = Columns::Zero(H.rows(), 3);
  const internal::CgOutcome outcome =
      internal::SolveByJacobiCg(H, B, 1e-10, 3, 0, &X);
  EXPECT_FALSE(outcome.converged);
  EXPECT_EQ(outcome.iterations, 3);
  EXPECT_GT(outcome.relative_residual, 1e-10);
  EXPECT_TRUE(X.allFinite());
  EXPECT_GT(X.norm(), 0.0);  // the last iterate, not the zero start
}

// Each column runs on its own: in the joint run a column's iterates are
// those of a run in which the other columns are zero (and so finish at
// once), bit for bit, although the columns finish at different iterations
// (column 2 starts close to its solution).
TEST(JacobiCgTest, ColumnsFinishingEarlyDoNotChangeTheOthers) {
  std::mt19937 rng(5);
  const Sparse H = RandomConnectionLaplacian(400, 3, &rng);
  const Columns B = RandomColumns(H.rows(), &rng);
  Columns start = Columns::Zero(H.rows(), 3);
  start.col(2) = Eigen::SimplicialLDLT<Sparse>(H).solve(B.col(2)) +
                 1e-4 * RandomColumns(H.rows(), &rng).col(0);
  Columns joint = start;
  const internal::CgOutcome outcome =
      internal::SolveByJacobiCg(H, B, 1e-9, 10000, 0, &joint);
  ASSERT_TRUE(outcome.converged);
  std::vector<int> iterations;
  for (int c = 0; c < 3; ++c) {
    Columns alone_b = Columns::Zero(H.rows(), 3);
    alone_b.col(c) = B.col(c);
    Columns alone = Columns::Zero(H.rows(), 3);
    alone.col(c) = start.col(c);
    const internal::CgOutcome single =
        internal::SolveByJacobiCg(H, alone_b, 1e-9, 10000, 0, &alone);
    ASSERT_TRUE(single.converged);
    iterations.push_back(single.iterations);
    EXPECT_EQ(joint.col(c), alone.col(c)) << "column " << c;
  }
  EXPECT_LT(iterations[2], iterations[0]);
  EXPECT_EQ(outcome.iterations,
            *std::max_element(iterations.begin(), iterations.end()));
}

// Both solvers, on H and on its Schur complement (negative definite too).
TEST(JacobiCgTest, NoPositiveCurvatureIsNotConvergence) {
  std::mt19937 rng(6);
  const Sparse H = -RandomConnectionLaplacian(50, 3, &rng);  // negative
  const Columns B = RandomColumns(H.rows(), &rng);
  for (const bool reduced : {false, true}) {
    Columns X = Columns::Zero(H.rows(), 3);
    const internal::CgOutcome outcome =
        reduced ? internal::SolveByReducedJacobiCg(H, B, 1e-10, 1000, 0, &X)
                : internal::SolveByJacobiCg(H, B, 1e-10, 1000, 0, &X);
    EXPECT_FALSE(outcome.converged) << reduced;
    EXPECT_TRUE(X.allFinite()) << reduced;
  }
}

// Over 10⁶ entries the product is split over the hardware threads; each row
// is still summed in the same order, so the iterates are those of Eigen's
// Jacobi-preconditioned CG run column by column, up to rounding.
TEST(JacobiCgTest, LargeSystemAgreesWithEigensConjugateGradient) {
  std::mt19937 rng(4);
  const Sparse H = RandomConnectionLaplacian(12000, 5, &rng);
  ASSERT_GT(H.nonZeros(), 1000000);
  const Columns B = RandomColumns(H.rows(), &rng);
  Columns X = Columns::Zero(H.rows(), 3);
  const internal::CgOutcome outcome =
      internal::SolveByJacobiCg(H, B, 1e-10, 5000, 4, &X);
  ASSERT_TRUE(outcome.converged);
  Eigen::ConjugateGradient<Sparse, Eigen::Lower | Eigen::Upper> eigen_cg(H);
  eigen_cg.setTolerance(1e-10);
  int eigen_iterations = 0;
  for (int c = 0; c < 3; ++c) {
    const Eigen::VectorXd x = eigen_cg.solve(B.col(c));
    ASSERT_EQ(eigen_cg.info(), Eigen::Success);
    eigen_iterations = std::max<int>(eigen_iterations, eigen_cg.iterations());
    EXPECT_LE((X.col(c) - x).norm(), 1e-7 * x.norm());
  }
  EXPECT_NEAR(outcome.iterations, eigen_iterations, 2);
}

// No two eliminated unknowns are coupled, and every kept one is coupled to
// an eliminated one (the set is maximal).
void ExpectMaximalIndependentSet(const Sparse& H,
                                 const std::vector<char>& eliminate) {
  for (int k = 0; k < H.outerSize(); ++k) {
    bool coupled_to_eliminated = false;
    for (Sparse::InnerIterator it(H, k); it; ++it) {
      if (it.row() == k) continue;
      if (eliminate[it.row()]) coupled_to_eliminated = true;
    }
    if (eliminate[k])
      EXPECT_FALSE(coupled_to_eliminated) << "unknown " << k;
    else
      EXPECT_TRUE(coupled_to_eliminated) << "unknown " << k;
  }
}

TEST(ReducedJacobiCgTest, EliminatesAMaximalIndependentSet) {
  std::mt19937 rng(7);
  const Sparse H = RandomConnectionLaplacian(300, 3, &rng);
  const std::vector<char> eliminate = internal::EliminableUnknowns(H);
  ExpectMaximalIndependentSet(H, eliminate);
}

// On a lattice the breadth-first greedy set is a colour class: the three
// unknowns of every vertex whose x + y + z has the parity of the first's.
TEST(ReducedJacobiCgTest, EliminatesAColourClassOfALattice) {
  std::mt19937 rng(8);
  const int side = 8;
  const Sparse H = LatticeConnectionLaplacian(side, &rng);
  const std::vector<char> eliminate = internal::EliminableUnknowns(H);
  for (int k = 0; k < H.rows(); ++k) {
    const int v = k / 3;
    const int parity = (v % side + v / side % side + v / (side * side)) % 2;
    EXPECT_EQ(eliminate[k], parity == 0) << "unknown " << k;
  }
}

// An unknown whose diagonal is not positive is kept (H_rr⁻¹ would not
// exist): on this indefinite H CG then meets negative curvature instead of
// reporting a wrong solution as converged.
TEST(ReducedJacobiCgTest, KeepsUnknownsWithoutAPositiveDiagonal) {
  Sparse H(2, 2);
  H.insert(0, 0) = 0;  // stored, zero
  H.insert(0, 1) = 1;
  H.insert(1, 0) = 1;
  H.insert(1, 1) = 3;
  H.makeCompressed();
  const std::vector<char> eliminate = internal::EliminableUnknowns(H);
  EXPECT_EQ(eliminate, (std::vector<char>{0, 1}));
  Columns B(2, 3);
  B << 1, 2, 3, 4, 5, 6;
  Columns X = Columns::Zero(2, 3);
  const internal::CgOutcome outcome =
      internal::SolveByReducedJacobiCg(H, B, 1e-12, 100, 0, &X);
  EXPECT_FALSE(outcome.converged);
  EXPECT_TRUE(X.allFinite());
}

TEST(ReducedJacobiCgTest, SolvesAsTheSparseCholeskyDoes) {
  std::mt19937 rng(9);
  for (const bool lattice : {false, true}) {
    const Sparse H = lattice ? LatticeConnectionLaplacian(7, &rng)
                             : RandomConnectionLaplacian(300, 3, &rng);
    const Columns B = RandomColumns(H.rows(), &rng);
    const Columns exact = Eigen::SimplicialLDLT<Sparse>(H).solve(B);
    Columns X = RandomColumns(H.rows(), &rng);  // a warm start far off
    int eliminated = 0;
    const internal::CgOutcome outcome = internal::SolveByReducedJacobiCg(
        H, B, 1e-12, 10000, 0, &X, &eliminated);
    ASSERT_TRUE(outcome.converged) << lattice;
    EXPECT_GT(eliminated, H.rows() / 5) << lattice;
    EXPECT_LE(outcome.relative_residual, 1e-12);
    for (int c = 0; c < 3; ++c) {
      EXPECT_LE((B.col(c) - H * X.col(c)).norm(), 1e-10 * B.col(c).norm())
          << lattice;
      EXPECT_LE((X.col(c) - exact.col(c)).norm(), 1e-6 * exact.col(c).norm())
          << lattice;
    }
  }
}

// The red-black reduction: on a bipartite graph CG on the Schur complement
// takes about half the iterations of CG on H, to the same true residual.
TEST(ReducedJacobiCgTest, HalvesTheIterationsOnALattice) {
  std::mt19937 rng(10);
  const Sparse H = LatticeConnectionLaplacian(12, &rng, true);
  const Columns B = RandomColumns(H.rows(), &rng);
  Columns full = Columns::Zero(H.rows(), 3), reduced = full;
  const internal::CgOutcome plain =
      internal::SolveByJacobiCg(H, B, 1e-8, 10000, 0, &full);
  const internal::CgOutcome schur =
      internal::SolveByReducedJacobiCg(H, B, 1e-8, 10000, 0, &reduced);
  ASSERT_TRUE(plain.converged);
  ASSERT_TRUE(schur.converged);
  EXPECT_GT(plain.iterations, 40);
  EXPECT_LE(schur.iterations, 0.6 * plain.iterations);
  for (int c = 0; c < 3; ++c)
    EXPECT_LE((B.col(c) - H * reduced.col(c)).norm(), 1.1e-8 * B.col(c).norm());
}

TEST(ReducedJacobiCgTest, ZeroColumnsAndTheIterationLimit) {
  std::mt19937 rng(11);
  const Sparse H = RandomConnectionLaplacian(400, 3, &rng);
  Columns B = RandomColumns(H.rows(), &rng);
  B.col(1).setZero();
  Columns X = RandomColumns(H.rows(), &rng);
  internal::CgOutcome outcome =
      internal::SolveByReducedJacobiCg(H, B, 1e-10, 2, 0, &X);
  EXPECT_FALSE(outcome.converged);
  EXPECT_EQ(outcome.iterations, 2);
  EXPECT_TRUE(X.allFinite());
  EXPECT_EQ(X.col(1).norm(), 0.0);
  outcome = internal::SolveByReducedJacobiCg(H, B, 1e-10, 10000, 0, &X);
  EXPECT_TRUE(outcome.converged);
  EXPECT_EQ(X.col(1).norm(), 0.0);
  EXPECT_LE((B.col(0) - H * X.col(0)).norm(), 1e-9 * B.col(0).norm());
}

// Each row of a product is summed in the same order whatever the split, so
// the run on 4 threads is the run on one, bit for bit.
TEST(ReducedJacobiCgTest, ThreadsDoNotChangeTheIterates) {
  std::mt19937 rng(13);
  // Large enough for both products of S to be split in two: H_rb and
  // [H_bb H_br] have over 10⁶ entries each (half of the 34³ vertices are
  // eliminated).
  const Sparse H = LatticeConnectionLaplacian(34, &rng);
  ASSERT_GT(H.nonZeros(), 2000000);
  const Columns B = RandomColumns(H.rows(), &rng);
  Columns one = Columns::Zero(H.rows(), 3), four = one;
  const internal::CgOutcome a =
      internal::SolveByReducedJacobiCg(H, B, 1e-8, 5000, 1, &one);
  const internal::CgOutcome b =
      internal::SolveByReducedJacobiCg(H, B, 1e-8, 5000, 4, &four);
  ASSERT_TRUE(a.converged);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(one, four);
}

}  // namespace
}  // namespace liegraph
