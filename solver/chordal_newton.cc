// SolveChordalNewton(): Newton's method with the exact Riemannian Hessian on
// the 3-D SE-Sync objective (chordal_newton.h, docs/math.md §14).
#include "liegraph/solver/chordal_newton.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "liegraph/manifold/so3.h"
#include "liegraph/solver/internal/certificate_matrices.h"
#include "liegraph/solver/internal/damped_newton.h"

namespace liegraph {
namespace {

using Sparse = Eigen::SparseMatrix<double>;
using Matrix12d = Eigen::Matrix<double, 12, 12>;
using internal::ChordalProblem;

// E_k = [e_k]×, the generators of so(3).
Eigen::Matrix3d Generator(int k) { return so3::Hat(Eigen::Vector3d::Unit(k)); }

// Six unknowns [δt; ω] per free vertex, in vertex order; -1 for held ones.
struct Unknowns {
  std::vector<int> index;
  int count = 0;
};

Unknowns NumberUnknowns(int num_vertices, const std::vector<int>& held) {
  Unknowns u;
  u.index.assign(num_vertices, 0);
  for (const int v : held) u.index[v] = -1;
  for (int v = 0; v < num_vertices; ++v)
    if (u.index[v] >= 0) u.index[v] = 6 * u.count++;
  u.count *= 6;
  return u;
}

// The gradient and the exact Hessian of f ∘ Retract at 0, Retract(δ) moving
// vertex v by t_v + δt_v, R_v Exp(ω_v):
//   g = [2 (X M)_t; −2 tr(G_v E_k)],  G_v = R_vᵀ (X M)_v,
//   H = 2 Σ_edges Jᵀ K J + 2 blkdiag(Λ_v − tr(Λ_v) I) on the ω blocks,
// with J the edge residuals' derivative in the unknowns, K = diag(κ I₉, τ I₃)
// and Λ_v = sym(G_v).
void Assemble(const ChordalProblem& problem,
              const internal::CertificateMatrix& M,
              const std::vector<SE3d>& poses, const Unknowns& unknowns,
              Eigen::VectorXd* gradient, Sparse* hessian) {
  const int n = problem.num_poses;
  const Eigen::MatrixXd X = internal::StackPoses(poses);
  const Eigen::MatrixXd XM = X * M;
  std::vector<Eigen::Matrix3d> R(n);
  for (int v = 0; v < n; ++v) R[v] = X.middleCols<3>(n + 3 * v);
  gradient->setZero(unknowns.count);
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(problem.terms.size() * 144 + n * 9);
  for (int v = 0; v < n; ++v) {
    const int k = unknowns.index[v];
    if (k < 0) continue;
    gradient->segment<3>(k) = 2 * XM.col(v);
    const Eigen::Matrix3d G = R[v].transpose() * XM.middleCols<3>(n + 3 * v);
    for (int c = 0; c < 3; ++c)
      (*gradient)(k + 3 + c) = -2 * (G * Generator(c)).trace();
    const Eigen::Matrix3d lambda = 0.5 * (G + G.transpose());
    const Eigen::Matrix3d correction =
        2 * (lambda - lambda.trace() * Eigen::Matrix3d::Identity());
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r)
        triplets.emplace_back(k + 3 + r, k + 3 + c, correction(r, c));
  }
  for (const internal::ChordalTerm& term : problem.terms) {
    // Unknowns [δt_i, ω_i, δt_j, ω_j]; rows vec(dE) (9) then de (3), with
    // dE = R_j E ω_j − R_i E ω_i R̃ and de = δt_j − δt_i + R_i [t̃]× ω_i.
    const double sk = std::sqrt(term.kappa);
    const double st = std::sqrt(term.tau);
    const Eigen::Matrix3d& Ri = R[term.i];
    const Eigen::Matrix3d& Rj = R[term.j];
    Eigen::Matrix<double, 12, 12> J = Eigen::Matrix<double, 12, 12>::Zero();
    for (int c = 0; c < 3; ++c) {
      const Eigen::Matrix3d Ec = Generator(c);
      const Eigen::Matrix3d di = -sk * Ri * Ec * term.rotation;
      const Eigen::Matrix3d dj = sk * Rj * Ec;
      J.block<9, 1>(0, 3 + c) =
          Eigen::Map<const Eigen::Matrix<double, 9, 1>>(di.data());
      J.block<9, 1>(0, 9 + c) =
          Eigen::Map<const Eigen::Matrix<double, 9, 1>>(dj.data());
    }
    J.block<3, 3>(9, 0) = -st * Eigen::Matrix3d::Identity();
    J.block<3, 3>(9, 3) = st * Ri * so3::Hat(term.translation);
    J.block<3, 3>(9, 6) = st * Eigen::Matrix3d::Identity();
    const Matrix12d JtJ = 2 * J.transpose() * J;
    const int at[2] = {unknowns.index[term.i], unknowns.index[term.j]};
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) {
        if (at[a] < 0 || at[b] < 0) continue;
        for (int c = 0; c < 6; ++c)
          for (int r = 0; r < 6; ++r)
            triplets.emplace_back(at[a] + r, at[b] + c,
                                  JtJ(6 * a + r, 6 * b + c));
      }
  }
  hessian->resize(unknowns.count, unknowns.count);
  hessian->setFromTriplets(triplets.begin(), triplets.end());
}

std::vector<SE3d> Retract(const std::vector<SE3d>& poses,
                          const Unknowns& unknowns,
                          const Eigen::VectorXd& step) {
  std::vector<SE3d> moved = poses;
  for (size_t v = 0; v < poses.size(); ++v) {
    const int k = unknowns.index[v];
    if (k < 0) continue;
    Eigen::Quaterniond q =
        poses[v].rotation() * so3::ExpQuaternion(step.segment<3>(k + 3));
    q.normalize();
    moved[v] = SE3d(q, poses[v].translation() + step.segment<3>(k));
  }
  return moved;
}

}  // namespace

namespace internal {
void ChordalGradientAndHessian(const PoseGraph& graph,
                               const std::vector<SE3d>& poses,
                               Eigen::VectorXd* gradient, Sparse* hessian) {
  const ChordalProblem problem = ChordalProblemOf(graph);
  Assemble(problem, DataMatrix(problem), poses,
           NumberUnknowns(graph.num_vertices(), {}), gradient, hessian);
}
}  // namespace internal

Status SolveChordalNewton(const PoseGraph& graph, const std::vector<int>& held,
                          const ChordalNewtonOptions& options,
                          std::vector<SE3d>* poses,
                          ChordalNewtonSummary* summary) {
  if (poses == nullptr || summary == nullptr)
    return InvalidArgumentError("poses and summary must not be null");
  if (static_cast<int>(poses->size()) != graph.num_vertices())
    return InvalidArgumentError("chordal newton: a pose per vertex is needed");
  const auto start = std::chrono::steady_clock::now();
  *summary = ChordalNewtonSummary();
  const ChordalProblem problem = internal::ChordalProblemOf(graph);
  const internal::CertificateMatrix M = internal::DataMatrix(problem);
  const Unknowns unknowns = NumberUnknowns(graph.num_vertices(), held);
  auto objective = [&problem](const std::vector<SE3d>& at) {
    return internal::ObjectiveOfStack(problem, internal::StackPoses(at));
  };
  internal::RunDampedNewton(
      options, objective,
      [&](const std::vector<SE3d>& at, Eigen::VectorXd* g, Sparse* H) {
        Assemble(problem, M, at, unknowns, g, H);
      },
      [&unknowns](const std::vector<SE3d>& at, const Eigen::VectorXd& step) {
        return Retract(at, unknowns, step);
      },
      start, poses, summary);
  return Status::Ok();
}

}  // namespace liegraph
