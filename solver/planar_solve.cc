// The planar initialisations and SolvePlanar() (planar.h): Solve()'s chain
// of stages on 3-double [x y θ] blocks.
#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <array>
#include <chrono>
#include <cmath>
#include <utility>

#include "liegraph/core/graph_algorithms.h"
#include "liegraph/core/information.h"
#include "liegraph/solver/initialize.h"
#include "liegraph/solver/internal/openmp_thread_cap.h"
#include "liegraph/solver/internal/solve_stages.h"
#include "liegraph/solver/parametrization.h"
#include "liegraph/solver/planar.h"

namespace liegraph {
namespace {

using Triplets = std::vector<Eigen::Triplet<double>>;

void AddBlock(int row, int col, const Eigen::Matrix2d& block,
              Triplets* triplets) {
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c)
      if (block(r, c) != 0)
        triplets->emplace_back(2 * row + r, 2 * col + c, block(r, c));
}

// Solves H x = b (H from `triplets`, 2n × 2n, symmetric positive definite)
// by a sparse Cholesky factorisation.
Status SolveSystem(int n, const Triplets& triplets, const Eigen::VectorXd& b,
                   const char* what, Eigen::VectorXd* x) {
  Eigen::SparseMatrix<double> H(2 * n, 2 * n);
  H.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> factor(H);
  if (factor.info() != Eigen::Success)
    return NumericalFailureError(std::string("chordal ") + what +
                                 ": the system is singular");
  *x = factor.solve(b);
  if (factor.info() != Eigen::Success || !x->allFinite())
    return NumericalFailureError(std::string("chordal ") + what +
                                 ": non-finite solution");
  return Status::Ok();
}

// The weights of the edges the chordal problem can use (κ > 0, τ > 0).
std::vector<ChordalWeights> UsableWeights(const PoseGraph2D& graph,
                                          EdgeMask* usable) {
  std::vector<ChordalWeights> weights;
  weights.reserve(graph.num_edges());
  usable->assign(graph.num_edges(), 0);
  for (int e = 0; e < graph.num_edges(); ++e) {
    weights.push_back(PlanarChordalWeightsOf(graph.edges()[e].information));
    (*usable)[e] = weights.back().kappa > 0 && weights.back().tau > 0 &&
                   std::isfinite(weights.back().kappa) &&
                   std::isfinite(weights.back().tau);
  }
  return weights;
}

// One linear least-squares problem Σ w_e ‖x_j − M_e x_i − c_e‖² over 2-vectors
// x (per vertex), the anchors' held at `held`.
struct PairwiseSystem {
  PairwiseSystem(const FreeVertices& free, int edges) : free(free) {
    b = Eigen::VectorXd::Zero(2 * free.count());
    triplets.reserve(12 * edges + 2 * free.count());
  }
  void Add(int i, int j, double w, const Eigen::Matrix2d& M,
           const Eigen::Vector2d& c, const std::vector<Eigen::Vector2d>& held) {
    const int a = free.position[i], k = free.position[j];
    // Residual x_j − M x_i − c: the blocks of H = Aᵀ A and of b = Aᵀ c with
    // A = [−M  I].
    if (a >= 0) {
      AddBlock(a, a, w * M.transpose() * M, &triplets);
      b.segment<2>(2 * a) -= w * M.transpose() * c;
    }
    if (k >= 0) {
      AddBlock(k, k, w * Eigen::Matrix2d::Identity(), &triplets);
      b.segment<2>(2 * k) += w * c;
    }
    if (a >= 0 && k >= 0) {
      AddBlock(a, k, -w * M.transpose(), &triplets);
      AddBlock(k, a, -w * M, &triplets);
    } else if (a >= 0) {
      b.segment<2>(2 * a) += w * M.transpose() * held[j];
    } else if (k >= 0) {
      b.segment<2>(2 * k) += w * M * held[i];
    }
  }
  const FreeVertices& free;
  Triplets triplets;
  Eigen::VectorXd b;
};

}  // namespace

Status InitializePlanarOdometry(const PoseGraph2D& graph,
                                const std::vector<int>& anchors,
                                std::vector<SE2d>* poses) {
  for (const int a : anchors)
    if (a < 0 || a >= graph.num_vertices())
      return InvalidInputError("odometry: anchor index " + std::to_string(a) +
                               " is not a vertex index");
  const SpanningForest forest = BreadthFirstForest(graph.topology(), anchors);
  if (forest.unreached > 0)
    return InvalidInputError(
        graph.source() + ": vertex " +
        std::to_string(graph.vertices()[forest.first_unreached].id) +
        " is not connected to a held vertex (" +
        std::to_string(forest.unreached) + " such vertices)");
  std::vector<SE2d> result = graph.poses();
  for (const int v : forest.order) {
    const int e = forest.parent_edge[v];
    const EdgeEnds& ends = graph.ends(e);
    const SE2d& Z = graph.edges()[e].measurement;
    result[v] =
        ends.to == v ? result[ends.from] * Z : result[ends.to] * Z.Inverse();
  }
  *poses = std::move(result);
  return Status::Ok();
}

Status InitializePlanarChordal(const PoseGraph2D& graph,
                               const std::vector<int>& anchors,
                               std::vector<SE2d>* poses) {
  EdgeMask usable;
  const std::vector<ChordalWeights> weights = UsableWeights(graph, &usable);
  const SpanningForest forest =
      BreadthFirstForest(graph.topology(), anchors, usable);
  if (forest.unreached > 0)
    return InvalidInputError(
        graph.source() + ": vertex " +
        std::to_string(graph.vertices()[forest.first_unreached].id) +
        " is not connected to a held vertex through edges with usable "
        "information (" +
        std::to_string(forest.unreached) + " such vertices)");
  const int n = graph.num_vertices();
  const FreeVertices free = NumberFreeVertices(n, anchors);
  std::vector<Eigen::Vector2d> held(n, Eigen::Vector2d::Zero());
  for (const int a : anchors) {
    const double angle = graph.vertices()[a].pose.angle();
    held[a] = Eigen::Vector2d(std::cos(angle), std::sin(angle));
  }
  // Rotations: z_j = R̃ z_i (z = (cos θ, sin θ): z_i z̃ as complex numbers).
  PairwiseSystem rotations(free, graph.num_edges());
  for (int e = 0; e < graph.num_edges(); ++e) {
    if (!usable[e]) continue;
    const EdgeEnds& ends = graph.ends(e);
    rotations.Add(ends.from, ends.to, weights[e].kappa,
                  graph.edges()[e].measurement.RotationMatrix(),
                  Eigen::Vector2d::Zero(), held);
  }
  Eigen::VectorXd z;
  Status status = SolveSystem(free.count(), rotations.triplets, rotations.b,
                              "rotations", &z);
  if (!status.ok()) return status;
  std::vector<double> angle(n);
  for (int v = 0; v < n; ++v) {
    const int a = free.position[v];
    angle[v] = a < 0 ? graph.vertices()[v].pose.angle()
                     : std::atan2(z(2 * a + 1), z(2 * a));
  }
  // Translations: t_j = t_i + R_i t̃.
  for (const int a : anchors) held[a] = graph.vertices()[a].pose.translation();
  PairwiseSystem translations(free, graph.num_edges());
  for (int e = 0; e < graph.num_edges(); ++e) {
    if (!usable[e]) continue;
    const EdgeEnds& ends = graph.ends(e);
    translations.Add(
        ends.from, ends.to, weights[e].tau, Eigen::Matrix2d::Identity(),
        so2::Exp(angle[ends.from]) * graph.edges()[e].measurement.translation(),
        held);
  }
  Eigen::VectorXd t;
  status = SolveSystem(free.count(), translations.triplets, translations.b,
                       "translations", &t);
  if (!status.ok()) return status;
  std::vector<SE2d> result = graph.poses();
  for (int v = 0; v < n; ++v) {
    const int a = free.position[v];
    if (a >= 0)
      result[v] = SE2d(angle[v], Eigen::Vector2d(t.segment<2>(2 * a)));
  }
  *poses = std::move(result);
  return Status::Ok();
}

SolveOptions PlanarOptions(const SolveOptions& options) {
  SolveOptions planar = options;
  if (planar.objective == Objective::kSe3Log)
    planar.objective = kDefaultPlanarObjective;
  if (planar.parametrization == PoseParametrization::kSe3)
    planar.parametrization = PoseParametrization::kSe2;
  if (planar.parametrization == PoseParametrization::kSe3Left)
    planar.parametrization = PoseParametrization::kSe2Left;
  return planar;
}

namespace {

// The information each edge is solved with: the graph's, or its clamped
// replacement (InformationFix::kClamp).
Status CheckPlanarGraph(const PoseGraph2D& graph, const SolveOptions& options,
                        std::vector<Eigen::Matrix3d>* information,
                        PlanarSolveReport* report) {
  if (graph.num_vertices() == 0)
    return InvalidInputError(graph.source() + ": the graph has no vertices");
  if (graph.num_edges() == 0)
    return InvalidInputError(graph.source() + ": the graph has no edges");
  Status status = internal::CheckDimensionOfOptions(2, options);
  if (status.ok()) status = internal::RequireInitialGuess(graph, options);
  if (!status.ok()) return status;
  report->components = ConnectedComponents(graph.topology());
  if (report->components > 1 && !options.fix_each_component)
    return InvalidInputError(graph.source() + ": the graph has " +
                             std::to_string(report->components) +
                             " connected components")
        .WithSuggestedOption("fix_each_component=true");
  information->clear();
  information->reserve(graph.num_edges());
  const bool full = options.objective != Objective::kChordal;
  for (const Edge2D& edge : graph.edges()) {
    information->push_back(edge.information);
    if (!full || edge.information_positive_definite) continue;
    if (options.information_fix == InformationFix::kRefuse)
      return InvalidInputError(
                 internal::EdgeLocation(graph, edge) +
                 "information matrix is not positive definite; the chordal "
                 "objective reads only its diagonal blocks")
          .WithSuggestedOption("information_fix=clamp");
    information->back() = NearestPositiveDefinite(edge.information);
    ++report->information_clamped;
  }
  return Status::Ok();
}

Status PlanarInitialPoses(const PoseGraph2D& graph,
                          const std::vector<int>& anchors,
                          const SolveOptions& options,
                          std::vector<SE2d>* poses) {
  Status status;
  switch (options.init) {
    case Initialization::kFile:
      *poses = graph.poses();
      break;
    case Initialization::kOdometry:
      status = InitializePlanarOdometry(graph, anchors, poses);
      break;
    case Initialization::kChordal:
      status = InitializePlanarChordal(graph, anchors, poses);
      break;
  }
  return status.ok() ? status
                     : status.WithPrefix(std::string(NameOf(options.init)) +
                                         " initialisation: ");
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since)
      .count();
}

}  // namespace

Status SolvePlanar(const PoseGraph2D& graph, const SolveOptions& given,
                   PlanarSolveReport* report) {
  Status status = ValidateSolveOptions(given);
  if (!status.ok()) return status;
  const SolveOptions options = PlanarOptions(given);
  if (options.robust != Robust::kNone)
    return InvalidArgumentError(
        "robust " + std::string(NameOf(options.robust)) +
        " is not available for planar graphs yet (robust none; a loss "
        "such as cauchy works)");
  auto phase = [&options](const char* name, bool finished, double seconds) {
    if (options.on_phase) options.on_phase({name, finished, seconds});
  };
  PlanarSolveReport result;
  auto start = std::chrono::steady_clock::now();
  phase("check", false, 0);
  std::vector<Eigen::Matrix3d> information;
  status = CheckPlanarGraph(graph, options, &information, &result);
  if (!status.ok()) return status;
  result.check_seconds = Seconds(start);
  phase("check", true, result.check_seconds);
  const internal::OpenMpThreadCap cap(options.openmp_threads);
  const std::vector<int> anchors =
      GaugeVertices(graph, options.fix_each_component);
  result.fixed_vertices = static_cast<int>(anchors.size());

  start = std::chrono::steady_clock::now();
  phase("init", false, 0);
  std::vector<SE2d> poses;
  status = PlanarInitialPoses(graph, anchors, options, &poses);
  if (!status.ok()) return status;
  result.init_seconds = Seconds(start);
  phase("init", true, result.init_seconds);
  if (IsCancelled(options.cancel))
    return CancelledError("interrupted during the init");

  start = std::chrono::steady_clock::now();
  phase("build", false, 0);
  std::vector<std::array<double, 3>> blocks(poses.size());
  for (size_t k = 0; k < poses.size(); ++k) poses[k].ToArray(blocks[k].data());
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  const std::unique_ptr<ceres::Manifold> manifold =
      MakePoseManifold(options.parametrization);
  const std::unique_ptr<ceres::LossFunction> loss =
      internal::MakeLoss(options.loss, options.loss_scale);
  for (auto& block : blocks)
    problem.AddParameterBlock(block.data(), 3, manifold.get());
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  costs.reserve(graph.num_edges());
  for (int e = 0; e < graph.num_edges(); ++e) {
    const Edge2D& edge = graph.edges()[e];
    costs.push_back(MakePlanarEdgeCost(options.objective, options.jacobians,
                                       edge.measurement, information[e]));
    if (costs.back() == nullptr)
      return InvalidInputError(internal::EdgeLocation(graph, edge) +
                               "information cannot weight the " +
                               std::string(NameOf(options.objective)) +
                               " objective");
    problem.AddResidualBlock(costs.back().get(), loss.get(),
                             blocks[graph.ends(e).from].data(),
                             blocks[graph.ends(e).to].data());
  }
  for (const int k : anchors)
    problem.SetParameterBlockConstant(blocks[k].data());
  const internal::LinearSolverSetup setup = internal::ChooseLinearSolverSetup(
      graph.topology(), anchors, options, {}, SE2d::kDof);
  result.build_seconds = Seconds(start);
  phase("build", true, result.build_seconds);
  if (IsCancelled(options.cancel))
    return CancelledError("interrupted during the build");

  start = std::chrono::steady_clock::now();
  phase("solve", false, 0);
  status = internal::RunCeres(options, setup, &problem, &result.summary);
  if (!status.ok()) return status;
  result.interrupted = IsCancelled(options.cancel);
  phase("solve", true, Seconds(start));
  std::vector<SE2d> solved(blocks.size());
  for (size_t k = 0; k < blocks.size(); ++k)
    solved[k] = SE2d::FromArray(blocks[k].data());
  internal::SolveTotals totals;
  totals.Add(result.summary);
  result.initial_cost = totals.initial_cost;
  result.iterations = totals.iterations;
  result.solve_seconds = totals.solve_seconds;
  result.evaluation_seconds = totals.evaluation_seconds;
  result.linear_solver_seconds = totals.linear_solver_seconds;
  internal::FillReport(graph, setup, std::move(poses), std::move(solved),
                       &result);
  *report = std::move(result);
  return Status::Ok();
}

}  // namespace liegraph
