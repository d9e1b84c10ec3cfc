// Which linear solver each Levenberg–Marquardt step uses, when the caller
// leaves it to liegraph. A sparse Cholesky factorisation of JᵀJ is exact and
// fastest on graphs whose elimination stays sparse (trajectories with loop
// closures: sphere2500, torus3D, parking-garage). On graphs with large
// vertex separators (3-D lattices) its fill grows like n² and its work like
// n³ᐟ²·…; there conjugate gradients on the normal equations win by orders
// of magnitude. The choice is made from a symbolic analysis of the graph:
// the work the factorisation would do, counted before any of it is done.
#ifndef LIEGRAPH_SOLVER_LINEAR_SOLVER_CHOICE_H_
#define LIEGRAPH_SOLVER_LINEAR_SOLVER_CHOICE_H_

#include <ceres/types.h>

#include <string>
#include <utility>
#include <vector>

namespace liegraph {

// The sparse Cholesky factor L of a block matrix with one b×b block per
// vertex and a non-zero block per edge, under the AMD fill-reducing order
// (as CHOLMOD orders JᵀJ).
struct CholeskyEstimate {
  int vertices = 0;
  int block_size = 6;        // b
  double factor_blocks = 0;  // non-zero b×b blocks of L, diagonal included
  double flops = 0;          // of the scalar factorisation, Σ_j (b·c_j)²·b
  // False when the count stopped at stop_above_flops: factor_blocks and
  // flops are then lower bounds.
  bool complete = true;
};

// Counting L's entries takes as long as L has entries (10⁹ blocks on a
// 10⁶-pose lattice: seconds): no choice needs the count of a factor this
// expensive, so the estimates stop there.
inline constexpr double kStopCountingAboveFlops = 1e12;

// AMD's fill-reducing order of the symmetric pattern with one entry per
// vertex and one per edge (`edges` as for EstimateCholesky): order[v] is
// vertex v's row and column in the reordered matrix.
std::vector<int> FillReducingOrder(
    int vertices, const std::vector<std::pair<int, int>>& edges);

// METIS's nested-dissection order of the same pattern (through CHOLMOD,
// which Ceres' SuiteSparse is), order[v] as for FillReducingOrder. On
// surfaces and lattices its factor needs half AMD's flops or less
// (generated 100k spheres and tori 2.2x, corridors 1.9x, a 10k grid 1.8x:
// bench/cgnr-gives-way.md). Empty when CHOLMOD has no METIS.
std::vector<int> NestedDissectionOrder(
    int vertices, const std::vector<std::pair<int, int>>& edges);
// From this many flops (AMD's count) the choice counts the factor under
// NestedDissectionOrder() too, and takes it where it costs less (the
// sparse Cholesky then factors in that order): METIS's own time is a few
// percent of one such factorisation (bench/cgnr-gives-way.md).
inline constexpr double kNestedDissectionAboveFlops = 1e10;

// `edges` index vertices 0 … vertices−1 (edges to held-constant vertices
// left out: they add no fill). Self-loops and repeated edges are ignored.
// The count stops (complete = false) once the flops exceed
// stop_above_flops.
CholeskyEstimate EstimateCholesky(
    int vertices, const std::vector<std::pair<int, int>>& edges,
    int block_size = 6, double stop_above_flops = kStopCountingAboveFlops);
// The same count under a given elimination order (order[v]: v's place).
CholeskyEstimate EstimateCholeskyUnder(
    const std::vector<int>& order,
    const std::vector<std::pair<int, int>>& edges, int block_size = 6,
    double stop_above_flops = kStopCountingAboveFlops);

// Factorisations above this many flops go to conjugate gradients: about a
// second per LM step at CHOLMOD's rate on OpenBLAS, where CGNR was already
// faster on every measured lattice (bench/report.md, "Scale").
inline constexpr double kMaxSparseCholeskyFlops = 2e10;

// SPARSE_NORMAL_CHOLESKY, or CGNR when the estimate exceeds
// kMaxSparseCholeskyFlops; `reason` (if not null) says why in one line.
ceres::LinearSolverType ChooseLinearSolver(const CholeskyEstimate& estimate,
                                           std::string* reason);

// An automatic CGNR on a graph whose factorisation is still affordable (the
// count is complete and the factor fits in kMaxFallbackFactorBytes) is
// watched: conjugate gradients converge in few iterations on lattices and
// in many on long, thin graphs of the same size (tori, spheres, corridors:
// the same topology can differ by 5x), which no count of the pattern shows.
// Once an LM step's solve runs CgIterationsWorthFactorising() iterations the
// rest of the solve goes to the sparse Cholesky factorisation.
//
// The work of one CG iteration per edge of the graph, in flops of the
// factorisation (CG is memory bound, CHOLMOD's supernodes are not):
// measured in bench/scale.md ("When CGNR gives way").
inline constexpr double kCgIterationFlopsPerEdge = 2000;
// CGNR's inexact steps take this many times the LM iterations of the exact
// ones (7-11 against 2-4 on the generated shapes).
inline constexpr double kCgnrIterationsPerDirectIteration = 2.5;
inline constexpr double kMaxFallbackFactorBytes = 4.0 * (1 << 30);
// The CG iterations of one LM step above which the factorisation costs
// less: kCgIterationFlopsPerEdge·edges·k·kCgnrIterationsPerDirectIteration
// = flops, at most max_cg_iterations (CG that stops at its cap has not met
// its tolerance). 0 when the factorisation is out of reach (incomplete
// count, or a factor above kMaxFallbackFactorBytes): never give way.
int CgIterationsWorthFactorising(const CholeskyEstimate& estimate, int edges,
                                 int max_cg_iterations);
// CGNR can only win where its steps stay below that budget, and no graph
// measured here needed fewer CG iterations per LM step than 3-D lattices
// (65-120, bench/cgnr-gives-way.md): below this budget the factorisation
// runs from the start instead of after CGNR's first steps.
inline constexpr int kFewestCgIterationsPerStep = 150;

// Below this many flops the factorisation is so small that CHOLMOD's
// supernodal machinery (an OpenMP region and BLAS calls per supernode)
// costs more than it saves, and Eigen's simplicial Cholesky is faster
// (bench/analysis.md, "sparse library"). That is with 6×6 blocks. With
// 3×3 blocks (planar graphs) CHOLMOD's supernodes are narrower and gain
// less: Eigen's factorisation was faster at every size measured (generated
// planar worlds on 2 cores, linear solver time: 1e8 flops 1.5–2.5×
// faster, 1.2e9 1.2×, 4.9e9 1.09× with 15 % more memory).
inline constexpr double kMaxSimplicialFlops = 5e7;
inline constexpr double kMaxSimplicialFlopsPlanar = 5e9;
// kMaxSimplicialFlopsPlanar for blocks of size 3 or less, else
// kMaxSimplicialFlops.
double MaxSimplicialFlops(int block_size);

// EIGEN_SPARSE up to MaxSimplicialFlops(estimate.block_size), SUITE_SPARSE
// above; `reason` (if not null) says why in a few words.
ceres::SparseLinearAlgebraLibraryType ChooseSparseLibrary(
    const CholeskyEstimate& estimate, std::string* reason);

}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_LINEAR_SOLVER_CHOICE_H_
