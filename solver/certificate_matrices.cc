// The certificate's matrices (internal/certificate_matrices.h).
#include "liegraph/solver/internal/certificate_matrices.h"

#include <limits>
#include <numeric>

#include "liegraph/solver/metrics.h"
#include "liegraph/solver/planar.h"

namespace liegraph {
namespace internal {
namespace {

using Triplets = std::vector<Eigen::Triplet<double>>;

// Adds the d × d block B at (row, col).
void AddBlock(int row, int col, const Eigen::MatrixXd& B, Triplets* out) {
  for (int c = 0; c < B.cols(); ++c)
    for (int r = 0; r < B.rows(); ++r)
      if (B(r, c) != 0) out->emplace_back(row + r, col + c, B(r, c));
}

}  // namespace

ChordalProblem ChordalProblemOf(const PoseGraph& graph) {
  ChordalProblem problem;
  problem.dimension = 3;
  problem.num_poses = graph.num_vertices();
  problem.terms.reserve(graph.num_edges());
  for (int e = 0; e < graph.num_edges(); ++e) {
    const Edge& edge = graph.edges()[e];
    const ChordalWeights w = ChordalWeightsOf(edge.information);
    ChordalTerm term;
    term.i = graph.ends(e).from;
    term.j = graph.ends(e).to;
    term.rotation = edge.measurement.RotationMatrix();
    term.translation = edge.measurement.translation();
    term.kappa = w.kappa;
    term.tau = w.tau;
    problem.terms.push_back(term);
  }
  return problem;
}

ChordalProblem ChordalProblemOf(const PoseGraph2D& graph) {
  ChordalProblem problem;
  problem.dimension = 2;
  problem.num_poses = graph.num_vertices();
  problem.terms.reserve(graph.num_edges());
  for (int e = 0; e < graph.num_edges(); ++e) {
    const Edge2D& edge = graph.edges()[e];
    const ChordalWeights w = PlanarChordalWeightsOf(edge.information);
    ChordalTerm term;
    term.i = graph.ends(e).from;
    term.j = graph.ends(e).to;
    term.rotation.topLeftCorner<2, 2>() = edge.measurement.RotationMatrix();
    term.translation.head<2>() = edge.measurement.translation();
    term.kappa = w.kappa;
    term.tau = w.tau;
    problem.terms.push_back(term);
  }
  return problem;
}

std::vector<int> ComponentRoots(const ChordalProblem& problem,
                                bool translations_only) {
  std::vector<int> parent(problem.num_poses);
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&parent](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const ChordalTerm& term : problem.terms)
    if (!translations_only || term.tau > 0) parent[root(term.i)] = root(term.j);
  for (int v = 0; v < problem.num_poses; ++v) parent[v] = root(v);
  return parent;
}

Eigen::MatrixXd StackPoses(const std::vector<SE3d>& poses) {
  const int n = static_cast<int>(poses.size());
  Eigen::MatrixXd X(3, 4 * n);
  for (int i = 0; i < n; ++i) {
    X.col(i) = poses[i].translation();
    X.block<3, 3>(0, n + 3 * i) = poses[i].RotationMatrix();
  }
  return X;
}

Eigen::MatrixXd StackPoses(const std::vector<SE2d>& poses) {
  const int n = static_cast<int>(poses.size());
  Eigen::MatrixXd X(2, 3 * n);
  for (int i = 0; i < n; ++i) {
    X.col(i) = poses[i].translation();
    X.block<2, 2>(0, n + 2 * i) = poses[i].RotationMatrix();
  }
  return X;
}

double ObjectiveOfStack(const ChordalProblem& problem,
                        const Eigen::MatrixXd& X) {
  const int n = problem.num_poses;
  const int d = problem.dimension;
  double f = 0;
  for (const ChordalTerm& term : problem.terms) {
    const auto Ri = X.middleCols(n + d * term.i, d);
    const auto Rj = X.middleCols(n + d * term.j, d);
    const auto R = term.rotation.topLeftCorner(d, d);
    const auto t = term.translation.head(d);
    f += term.kappa * (Rj - Ri * R).squaredNorm() +
         term.tau * (X.col(term.j) - X.col(term.i) - Ri * t).squaredNorm();
  }
  return f;
}

double ObjectiveResolution(const ChordalProblem& problem,
                           const Eigen::MatrixXd& X) {
  const int d = problem.dimension;
  const double u =
      kObjectiveRoundingUnits * std::numeric_limits<double>::epsilon();
  double resolution = 0;
  for (const ChordalTerm& term : problem.terms) {
    const double length = X.col(term.i).norm() + X.col(term.j).norm() +
                          term.translation.head(d).norm();
    resolution +=
        term.kappa * d * d * u * u + term.tau * d * (u * length) * (u * length);
  }
  return resolution;
}

// Each term is κ‖X A‖²_F + τ‖X b‖², X A = R_j − R_i R̃ (A: I at R_j, −R̃ at
// R_i) and X b = t_j − t_i − R_i t̃ (b: 1 at t_j, −1 at t_i, −t̃ at R_i):
// m = κ A Aᵀ + τ b bᵀ.
Eigen::MatrixXd TermMatrix(const ChordalTerm& term, int dimension) {
  const int d = dimension;
  const int ti = 0, ri = 1, tj = 1 + d, rj = 2 + d;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 + 2 * d, d);
  A.middleRows(rj, d).setIdentity();
  A.middleRows(ri, d) = -term.rotation.topLeftCorner(d, d);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(2 + 2 * d);
  b(tj) = 1;
  b(ti) = -1;
  b.segment(ri, d) = -term.translation.head(d);
  return term.kappa * A * A.transpose() + term.tau * b * b.transpose();
}

CertificateMatrix DataMatrix(const ChordalProblem& problem) {
  const int n = problem.num_poses;
  const int d = problem.dimension;
  Triplets triplets;
  triplets.reserve(problem.terms.size() * (2 + 2 * d) * (2 + 2 * d));
  std::vector<int> column(2 + 2 * d);
  for (const ChordalTerm& term : problem.terms) {
    const Eigen::MatrixXd m = TermMatrix(term, d);
    column[0] = term.i;
    column[1 + d] = term.j;
    for (int c = 0; c < d; ++c) {
      column[1 + c] = n + d * term.i + c;
      column[2 + d + c] = n + d * term.j + c;
    }
    for (int b = 0; b < m.cols(); ++b)
      for (int a = 0; a < m.rows(); ++a)
        if (m(a, b) != 0) triplets.emplace_back(column[a], column[b], m(a, b));
  }
  CertificateMatrix M(problem.size(), problem.size());
  M.setFromTriplets(triplets.begin(), triplets.end());
  return M;
}

Eigen::MatrixXd LagrangeMultipliers(const CertificateMatrix& M,
                                    const Eigen::MatrixXd& X, int dimension) {
  const int d = dimension;
  const int n = static_cast<int>(X.cols()) / (1 + d);
  const Eigen::MatrixXd XM = X * M;
  Eigen::MatrixXd lambda(d, d * n);
  for (int i = 0; i < n; ++i) {
    const int column = n + d * i;
    const Eigen::MatrixXd block =
        X.middleCols(column, d).transpose() * XM.middleCols(column, d);
    lambda.middleCols(d * i, d) = 0.5 * (block + block.transpose());
  }
  return lambda;
}

CertificateMatrix CertificateMatrixOf(const CertificateMatrix& M,
                                      const Eigen::MatrixXd& lambda,
                                      int num_poses, int dimension) {
  const int d = dimension;
  Triplets triplets;
  triplets.reserve(static_cast<size_t>(num_poses) * d * d);
  for (int i = 0; i < num_poses; ++i) {
    const int column = num_poses + d * i;
    AddBlock(column, column, -lambda.middleCols(d * i, d), &triplets);
  }
  CertificateMatrix minus_lambda(M.rows(), M.cols());
  minus_lambda.setFromTriplets(triplets.begin(), triplets.end());
  return M + minus_lambda;
}

}  // namespace internal
}  // namespace liegraph
