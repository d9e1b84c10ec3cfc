// The planar initialisations and SolvePlanar() (planar.h): Solve()'s chain
// of stages on 3-double [x y θ] blocks.
#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <complex>
#include <functional>
#include <memory>
#include <optional>
#include <utility>

#include "liegraph/core/graph_algorithms.h"
#include "liegraph/core/information.h"
#include "liegraph/solver/initialize.h"
#include "liegraph/solver/internal/anchors.h"
#include "liegraph/solver/internal/certified_solve.h"
#include "liegraph/solver/internal/consistent_groups.h"
#include "liegraph/solver/internal/gnc.h"
#include "liegraph/solver/internal/openmp_thread_cap.h"
#include "liegraph/solver/internal/solve_stages.h"
#include "liegraph/solver/internal/tree_innovations.h"
#include "liegraph/solver/linear_solver_choice.h"
#include "liegraph/solver/parametrization.h"
#include "liegraph/solver/planar.h"

namespace liegraph {
namespace {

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

// One linear least-squares problem Σ_e w_e ‖x_j − m_e x_i − c_e‖² over the
// free vertices' values x_v (rows of Rhs numbers; m_e one number of the
// same kind), the anchors' held. Rotations are complex numbers and
// translations rows of two reals: n × n normal equations H X = B either
// way, H Hermitian, its lower triangle assembled directly in a
// fill-reducing order of the vertices (a row of H, B and X per vertex).
template <typename Scalar, int Rhs>
class VertexSystem {
 public:
  using Row = Eigen::Matrix<Scalar, 1, Rhs>;
  using Rows = Eigen::Matrix<Scalar, Eigen::Dynamic, Rhs>;

  // order[p]: the row of free vertex number p.
  VertexSystem(const FreeVertices& free, const std::vector<int>& order,
               int edges)
      : free_(free),
        order_(order),
        diagonal_(Eigen::VectorXd::Zero(free.count())),
        b_(Rows::Zero(free.count(), Rhs)) {
    lower_.reserve(edges + free.count());
  }

  void Add(int i, int j, double w, Scalar m, const Row& c,
           const std::vector<Row>& held) {
    using Eigen::numext::conj;
    const int a = Of(i), k = Of(j);
    // Row i of the normal equations: w (|m|² x_i − m̄ x_j + m̄ c) = 0;
    // row j: w (x_j − m x_i − c) = 0.
    if (a >= 0) {
      diagonal_(a) += w * Eigen::numext::abs2(m);
      b_.row(a) -= w * conj(m) * c;
    }
    if (k >= 0) {
      diagonal_(k) += w;
      b_.row(k) += w * c;
    }
    if (a >= 0 && k >= 0) {
      if (a > k) {
        lower_.emplace_back(a, k, -w * conj(m));  // H(i, j)
      } else if (k > a) {
        lower_.emplace_back(k, a, -w * m);  // H(j, i)
      } else {  // a loop: both terms on the diagonal
        diagonal_(a) -= 2 * w * Eigen::numext::real(m);
      }
    } else if (a >= 0) {
      b_.row(a) += w * conj(m) * held[j];
    } else if (k >= 0) {
      b_.row(k) += w * m * held[i];
    }
  }

  // X, vertex v's value in row Of(v); or the error, naming `what`.
  Status Solve(const char* what, Rows* X) {
    const int n = free_.count();
    for (int r = 0; r < n; ++r) lower_.emplace_back(r, r, diagonal_(r));
    Eigen::SparseMatrix<Scalar> H(n, n);
    H.setFromTriplets(lower_.begin(), lower_.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<Scalar>, Eigen::Lower,
                          Eigen::NaturalOrdering<int>>
        factor(H);
    if (factor.info() != Eigen::Success)
      return NumericalFailureError(std::string("chordal ") + what +
                                   ": the system is singular");
    *X = factor.solve(b_);
    if (factor.info() != Eigen::Success || !X->allFinite())
      return NumericalFailureError(std::string("chordal ") + what +
                                   ": non-finite solution");
    return Status::Ok();
  }

  // The row of vertex v in H, B and X; -1 if v is held.
  int Of(int v) const {
    const int p = free_.position[v];
    return p < 0 ? -1 : order_[p];
  }

 private:
  const FreeVertices& free_;
  const std::vector<int>& order_;
  std::vector<Eigen::Triplet<Scalar>> lower_;
  Eigen::VectorXd diagonal_;
  Rows b_;
};

using RotationSystem = VertexSystem<std::complex<double>, 1>;
using TranslationSystem = VertexSystem<double, 2>;

}  // namespace

Status InitializePlanarOdometry(const PoseGraph2D& graph,
                                const std::vector<int>& anchors,
                                std::vector<SE2d>* poses,
                                const EdgeMask& through) {
  if (poses == nullptr) return InvalidArgumentError("poses must not be null");
  std::vector<int> sorted_anchors;
  Status status = internal::CheckEdgeMask(graph, through);
  if (status.ok())
    status = internal::NormalizeAnchors(graph, anchors, &sorted_anchors);
  if (!status.ok()) return status;
  const SpanningForest forest =
      BreadthFirstForest(graph.topology(), sorted_anchors, through);
  if (forest.unreached > 0)
    return internal::UnreachedError(
        graph, forest, through.empty() ? "" : " through the trusted edges");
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

namespace {

// The two linear stages of the planar chordal initialisation, each
// weighted per edge (GNC's weights; 1 without).
class PlanarChordalStages {
 public:
  // `anchors` must be valid (internal::NormalizeAnchors). After each
  // linear solve, `on_stage` hears of it and `cancel` may stop the stages.
  PlanarChordalStages(
      const PoseGraph2D& graph, const std::vector<int>& anchors,
      std::function<void(const ChordalStageProgress&)> on_stage = nullptr,
      const CancelFlag* cancel = nullptr)
      : graph_(graph),
        free_(NumberFreeVertices(graph.num_vertices(), anchors)),
        weights_(UsableWeights(graph, &usable_)),
        order_(FillReducingOrder(
            free_.count(), FreeCouplings(graph.topology(), free_, usable_))),
        held_(usable_),
        anchors_(anchors),
        on_stage_(std::move(on_stage)),
        cancel_(cancel) {}
  const EdgeMask& usable() const { return usable_; }

  // z_j = R̃ z_i (z = (cos θ, sin θ): z_i z̃ as complex numbers), each z
  // projected to the circle.
  Status Rotations(const std::vector<double>& scale) {
    const auto start = std::chrono::steady_clock::now();
    std::vector<RotationSystem::Row> held(graph_.num_vertices(),
                                          RotationSystem::Row::Zero());
    for (const int a : anchors_)
      held[a](0) = std::polar(1.0, graph_.vertices()[a].pose.angle());
    const EdgeMask& active = Hold(scale);
    RotationSystem system(free_, order_, graph_.num_edges());
    const RotationSystem::Row zero = RotationSystem::Row::Zero();
    for (int e = 0; e < graph_.num_edges(); ++e) {
      if (!active[e]) continue;
      const EdgeEnds& ends = graph_.ends(e);
      system.Add(ends.from, ends.to, weights_[e].kappa * Scale(scale, e),
                 std::polar(1.0, graph_.edges()[e].measurement.angle()), zero,
                 held);
    }
    RotationSystem::Rows z;
    const Status status = system.Solve("rotations", &z);
    if (!status.ok()) return status;
    const Status reported = Solved("rotations", start, &rotation_solves_);
    if (!reported.ok()) return reported;
    angle_.resize(graph_.num_vertices());
    for (int v = 0; v < graph_.num_vertices(); ++v) {
      const int row = system.Of(v);
      angle_[v] =
          row < 0 ? graph_.vertices()[v].pose.angle() : std::arg(z(row, 0));
    }
    return Status::Ok();
  }

  // t_j = t_i + R_i t̃ at the rotations found.
  Status Translations(const std::vector<double>& scale) {
    const auto start = std::chrono::steady_clock::now();
    std::vector<TranslationSystem::Row> held(graph_.num_vertices(),
                                             TranslationSystem::Row::Zero());
    for (const int a : anchors_)
      held[a] = graph_.vertices()[a].pose.translation().transpose();
    const EdgeMask& active = Hold(scale);
    TranslationSystem system(free_, order_, graph_.num_edges());
    for (int e = 0; e < graph_.num_edges(); ++e) {
      if (!active[e]) continue;
      const EdgeEnds& ends = graph_.ends(e);
      const Eigen::Vector2d c = so2::Exp(angle_[ends.from]) *
                                graph_.edges()[e].measurement.translation();
      system.Add(ends.from, ends.to, weights_[e].tau * Scale(scale, e), 1.0,
                 c.transpose(), held);
    }
    TranslationSystem::Rows t;
    const Status status = system.Solve("translations", &t);
    if (!status.ok()) return status;
    const Status reported = Solved("translations", start, &translation_solves_);
    if (!reported.ok()) return reported;
    poses_ = graph_.poses();
    for (int v = 0; v < graph_.num_vertices(); ++v) {
      const int row = system.Of(v);
      if (row >= 0)
        poses_[v] = SE2d(angle_[v], Eigen::Vector2d(t.row(row).transpose()));
    }
    return Status::Ok();
  }

  // κ‖R_j − R_i R̃‖²_F and τ‖t_j − t_i − R_i t̃‖² per edge (0 if unusable).
  std::vector<double> RotationResiduals() const {
    std::vector<double> squared(graph_.num_edges(), 0.0);
    for (int e = 0; e < graph_.num_edges(); ++e) {
      if (!usable_[e]) continue;
      const EdgeEnds& ends = graph_.ends(e);
      squared[e] = weights_[e].kappa *
                   (so2::Exp(angle_[ends.to]) -
                    so2::Exp(angle_[ends.from]) *
                        graph_.edges()[e].measurement.RotationMatrix())
                       .squaredNorm();
    }
    return squared;
  }
  std::vector<double> TranslationResiduals() const {
    std::vector<double> squared(graph_.num_edges(), 0.0);
    for (int e = 0; e < graph_.num_edges(); ++e) {
      if (!usable_[e]) continue;
      const EdgeEnds& ends = graph_.ends(e);
      squared[e] =
          weights_[e].tau *
          (poses_[ends.to].translation() - poses_[ends.from].translation() -
           so2::Exp(angle_[ends.from]) *
               graph_.edges()[e].measurement.translation())
              .squaredNorm();
    }
    return squared;
  }
  const std::vector<SE2d>& poses() const { return poses_; }

 private:
  // The edges a stage's system holds at GNC's weights `scale`, as the 3-D
  // solves (ActiveEdges): every usable edge without weights; with them,
  // those weighted above kInactiveWeight and as few others as keep the
  // usable edges' components (KeepConnected). The rows' fill-reducing
  // order follows the set: wrong closures between far-apart poses, once
  // weighted out, no longer fill the factor in (city10000 with 4580 random
  // ones: 5.6 s a solve with all of them).
  const EdgeMask& Hold(const std::vector<double>& scale) {
    EdgeMask active = usable_;
    if (!scale.empty()) {
      for (int e = 0; e < graph_.num_edges(); ++e)
        active[e] = usable_[e] && scale[e] > internal::kInactiveWeight;
      active = KeepConnected(graph_.topology(), std::move(active), usable_);
    }
    if (active != held_) {
      order_ = FillReducingOrder(
          free_.count(), FreeCouplings(graph_.topology(), free_, active));
      held_ = std::move(active);
    }
    return held_;
  }

  // A GNC weight, floored so that the systems stay positive definite when
  // an edge that ties a vertex to the rest is weighted out.
  static double Scale(const std::vector<double>& scale, int e) {
    constexpr double kFloor = 1e-9;
    return scale.empty() ? 1.0 : std::max(scale[e], kFloor);
  }

  // After a stage's linear solve (the `solves`-th of that stage): the
  // progress report, then the caller's request to stop, as the 3-D
  // chordal stages do.
  Status Solved(const char* stage, std::chrono::steady_clock::time_point start,
                int* solves) const {
    if (on_stage_) {
      ChordalStageProgress progress;
      progress.stage = stage;
      progress.solve = *solves;
      progress.seconds = std::chrono::duration<double>(
                             std::chrono::steady_clock::now() - start)
                             .count();
      on_stage_(progress);
    }
    ++*solves;
    if (IsCancelled(cancel_))
      return CancelledError("interrupted during the chordal initialisation");
    return Status::Ok();
  }

  const PoseGraph2D& graph_;
  const FreeVertices free_;
  EdgeMask usable_;
  const std::vector<ChordalWeights> weights_;
  // The systems' rows (VertexSystem), for the edges held_ (Hold()).
  std::vector<int> order_;
  EdgeMask held_;
  const std::vector<int> anchors_;
  const std::function<void(const ChordalStageProgress&)> on_stage_;
  const CancelFlag* const cancel_;
  int rotation_solves_ = 0;
  int translation_solves_ = 0;
  std::vector<double> angle_;
  std::vector<SE2d> poses_;
};

// The chordal stages from the anchors, checked and sorted, or the error;
// and that every vertex is reached through the edges the stages can use.
Status MakePlanarChordalStages(const PoseGraph2D& graph,
                               const std::vector<int>& anchors,
                               const ChordalOptions& options,
                               std::unique_ptr<PlanarChordalStages>* stages) {
  std::vector<int> sorted;
  const Status status = internal::NormalizeAnchors(graph, anchors, &sorted);
  if (!status.ok()) return status;
  *stages = std::make_unique<PlanarChordalStages>(
      graph, sorted, options.on_stage, options.cancel);
  const SpanningForest forest =
      BreadthFirstForest(graph.topology(), sorted, (*stages)->usable());
  if (forest.unreached == 0) return Status::Ok();
  return internal::UnreachedError(graph, forest,
                                  " through edges with usable information");
}

}  // namespace

Status InitializePlanarChordal(const PoseGraph2D& graph,
                               const std::vector<int>& anchors,
                               std::vector<SE2d>* poses,
                               const ChordalOptions& options) {
  std::unique_ptr<PlanarChordalStages> stages;
  Status status = MakePlanarChordalStages(graph, anchors, options, &stages);
  if (status.ok()) status = stages->Rotations({});
  if (status.ok()) status = stages->Translations({});
  if (!status.ok()) return status;
  *poses = stages->poses();
  return Status::Ok();
}

double PlanarChordalRotationThreshold(double inlier_probability) {
  return 2 * ChiSquareQuantile(inlier_probability, 1);
}

double PlanarChordalTranslationThreshold(double inlier_probability) {
  return ChiSquareQuantile(inlier_probability, 2);
}

Status InitializeRobustPlanarChordal(const PoseGraph2D& graph,
                                     const std::vector<int>& anchors,
                                     const SolveOptions& options,
                                     std::vector<SE2d>* poses,
                                     PlanarRobustStart* start) {
  std::unique_ptr<PlanarChordalStages> stages_owner;
  Status status = MakePlanarChordalStages(
      graph, anchors, internal::ChordalProgressOf(options), &stages_owner);
  if (status.ok()) status = stages_owner->Rotations({});
  if (!status.ok()) return status;
  PlanarChordalStages& stages = *stages_owner;
  const std::vector<char> trusted = internal::TrustedEdgeMask(graph, options);
  internal::GncSchedule schedule;
  schedule.kind = options.robust;
  schedule.mu_step = options.gnc_mu_step;
  schedule.max_iterations = options.gnc_max_iterations;
  schedule.threshold =
      PlanarChordalRotationThreshold(options.inlier_threshold) *
      start->rotation_scale;
  internal::GncOutcome rotations;
  status = internal::RunGncSchedule(
      schedule, trusted, stages.RotationResiduals(),
      [&](const std::vector<double>& weights) {
        return stages.Rotations(weights);
      },
      [&] { return stages.RotationResiduals(); }, {}, &rotations);
  if (!status.ok()) return status;
  const int m = graph.num_edges();
  start->outliers.assign(m, 0);
  std::vector<double> kept(m, 1.0);
  for (int e = 0; e < m; ++e) {
    start->outliers[e] =
        internal::IsGncOutlier(options.robust, rotations.weights[e],
                               rotations.squared[e], schedule.threshold);
    if (start->outliers[e]) kept[e] = 0;
  }
  // Translations: the rotation outliers left out (their residual counts as
  // infinite, so their weight is 0, floored to 1e-9 in the system).
  status = stages.Translations(kept);
  if (!status.ok()) return status;
  const auto residuals = [&] {
    std::vector<double> squared = stages.TranslationResiduals();
    for (int e = 0; e < m; ++e)
      if (start->outliers[e]) squared[e] = HUGE_VAL;
    return squared;
  };
  schedule.threshold =
      PlanarChordalTranslationThreshold(options.inlier_threshold) *
      start->translation_scale;
  internal::GncOutcome translations;
  status = internal::RunGncSchedule(
      schedule, trusted, residuals(),
      [&](const std::vector<double>& weights) {
        return stages.Translations(weights);
      },
      residuals, {}, &translations);
  if (!status.ok()) return status;
  for (int e = 0; e < m; ++e)
    start->outliers[e] =
        start->outliers[e] ||
        internal::IsGncOutlier(options.robust, translations.weights[e],
                               translations.squared[e], schedule.threshold);
  start->mu = translations.mu;
  start->iterations = rotations.iterations + translations.iterations;
  *poses = stages.poses();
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
  if (planar.gnc_start == GncStart::kJointChordal)
    planar.gnc_start = GncStart::kChordal;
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
  for (const int e : options.trusted_edge_indices)
    if (e < 0 || e >= graph.num_edges())
      return InvalidArgumentError("trusted edge index " + std::to_string(e) +
                                  " is not an edge index (graph has " +
                                  std::to_string(graph.num_edges()) +
                                  " edges)");
  report->components = ConnectedComponents(graph.topology());
  if (report->components > 1 && !options.fix_each_component)
    return InvalidInputError(graph.source() + ": the graph has " +
                             std::to_string(report->components) +
                             " connected components")
        .WithSuggestedOption("fix_each_component=true");
  information->clear();
  information->reserve(graph.num_edges());
  const bool full = options.objective != Objective::kChordal;
  const Edge2D* first = nullptr;
  int bad = 0;
  for (const Edge2D& edge : graph.edges()) {
    information->push_back(edge.information);
    if (!full || edge.information_positive_definite) continue;
    if (first == nullptr) first = &edge;
    ++bad;
    information->back() = NearestPositiveDefinite(edge.information);
  }
  if (bad > 0 && options.information_fix == InformationFix::kRefuse)
    return InvalidInputError(
               internal::EdgeLocation(graph, *first) +
               "information matrix is not positive definite (" +
               std::to_string(bad) + " edge" + (bad == 1 ? "" : "s") +
               " like this); the chordal objective reads only its diagonal "
               "blocks")
        .WithSuggestedOption("information_fix=clamp");
  report->information_clamped = bad;
  return Status::Ok();
}

Status PlanarInitialPoses(const PoseGraph2D& graph,
                          const std::vector<int>& anchors,
                          const SolveOptions& options, std::vector<SE2d>* poses,
                          PlanarRobustStart* start) {
  Status status;
  if (options.robust != Robust::kNone &&
      options.gnc_start == GncStart::kChordal &&
      options.init == Initialization::kChordal) {
    status =
        InitializeRobustPlanarChordal(graph, anchors, options, poses, start);
    return status.ok() ? status
                       : status.WithPrefix("robust chordal initialisation: ");
  }
  if (internal::UsesTrustedTreeStart(options)) {
    status = InitializePlanarOdometry(
        graph, anchors, poses, internal::TrustedEdgeMask(graph, options));
    return status.ok() ? status : status.WithPrefix("trusted tree: ");
  }
  switch (options.init) {
    case Initialization::kFile:
      *poses = graph.poses();
      break;
    case Initialization::kOdometry:
      status = InitializePlanarOdometry(graph, anchors, poses);
      break;
    case Initialization::kChordal:
      status = InitializePlanarChordal(graph, anchors, poses,
                                       internal::ChordalProgressOf(options));
      break;
  }
  return status.ok() ? status
                     : status.WithPrefix(std::string(NameOf(options.init)) +
                                         " initialisation: ");
}

// The ceres::Problem of a planar solve: one [x y θ] block per vertex, one
// cost per edge (scaled by a weight of its own in a robust solve), the
// anchors held constant.
class PlanarProblem {
 public:
  Status Build(const PoseGraph2D& graph,
               const std::vector<Eigen::Matrix3d>& information,
               const std::vector<SE2d>& poses, const std::vector<int>& anchors,
               const SolveOptions& options) {
    blocks_.resize(poses.size());
    for (size_t k = 0; k < poses.size(); ++k)
      poses[k].ToArray(blocks_[k].data());
    ends_ = graph.topology().all_ends();
    ceres::Problem::Options problem_options;
    problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_ = std::make_unique<ceres::Problem>(problem_options);
    manifold_ = MakePoseManifold(options.parametrization);
    loss_ = internal::MakeLoss(options.loss, options.loss_scale);
    for (auto& block : blocks_)
      problem_->AddParameterBlock(block.data(), 3, manifold_.get());
    const bool weighted = options.robust != Robust::kNone;
    weights_.assign(weighted ? graph.num_edges() : 0, 1.0);
    costs_.reserve(graph.num_edges());
    for (int e = 0; e < graph.num_edges(); ++e) {
      const Edge2D& edge = graph.edges()[e];
      costs_.push_back(MakePlanarEdgeCost(options.objective, options.jacobians,
                                          edge.measurement, information[e]));
      if (costs_.back() == nullptr)
        return InvalidInputError(internal::EdgeLocation(graph, edge) +
                                 "information cannot weight the " +
                                 std::string(NameOf(options.objective)) +
                                 " objective");
      ceres::LossFunction* loss = loss_.get();
      if (weighted) {
        weight_losses_.push_back(
            std::make_unique<internal::EdgeWeightLoss>(&weights_[e]));
        loss = weight_losses_.back().get();
      }
      residual_blocks_.push_back(problem_->AddResidualBlock(
          costs_.back().get(), loss, blocks_[ends_[e].from].data(),
          blocks_[ends_[e].to].data()));
    }
    for (const int k : anchors)
      problem_->SetParameterBlockConstant(blocks_[k].data());
    return Status::Ok();
  }
  ceres::Problem& problem() { return *problem_; }
  std::vector<ceres::ResidualBlockId> ResidualBlocksOf(
      const std::vector<int>& edges) const {
    return internal::ResidualBlocksAmong(residual_blocks_, edges);
  }
  std::vector<double>& weights() { return weights_; }
  // The blocks' values as they are, and putting such values back.
  using Blocks = std::vector<std::array<double, 3>>;
  const Blocks& blocks() const { return blocks_; }
  void RestoreBlocks(const Blocks& saved) {
    std::copy(saved.begin(), saved.end(), blocks_.begin());
  }
  std::vector<SE2d> Poses() const {
    std::vector<SE2d> poses(blocks_.size());
    for (size_t k = 0; k < blocks_.size(); ++k)
      poses[k] = SE2d::FromArray(blocks_[k].data());
    return poses;
  }
  // ‖r_e‖² of every edge, without weights or loss.
  std::vector<double> SquaredResiduals() const {
    std::vector<double> squared(costs_.size());
    double residual[6];
    for (size_t e = 0; e < costs_.size(); ++e) {
      const double* parameters[2] = {blocks_[ends_[e].from].data(),
                                     blocks_[ends_[e].to].data()};
      costs_[e]->Evaluate(parameters, residual, nullptr);
      squared[e] = 0;
      for (int k = 0; k < costs_[e]->num_residuals(); ++k)
        squared[e] += residual[k] * residual[k];
    }
    return squared;
  }

 private:
  std::vector<std::array<double, 3>> blocks_;
  std::vector<EdgeEnds> ends_;
  std::unique_ptr<ceres::Manifold> manifold_;
  std::unique_ptr<ceres::LossFunction> loss_;
  std::vector<std::unique_ptr<ceres::CostFunction>> costs_;
  std::vector<double> weights_;
  std::vector<std::unique_ptr<ceres::LossFunction>> weight_losses_;
  std::vector<ceres::ResidualBlockId> residual_blocks_;  // per edge
  std::unique_ptr<ceres::Problem> problem_;
};

// Graduated non-convexity on the planar problem (Solve()'s RunGnc, with
// every edge kept in the problem: planar factorisations are cheap).
Status RunPlanarGnc(const PoseGraph2D& graph, const SolveOptions& options,
                    const internal::GncPass& pass,
                    internal::LinearSolverSetup* setup, PlanarProblem* problem,
                    internal::SolveTotals* totals, PlanarSolveReport* report) {
  const Robust kind = pass.kind;
  const std::vector<char> trusted = internal::TrustedEdgeMask(graph, options);
  internal::GncSchedule schedule = internal::GncScheduleOf(
      pass, options, SE2d::kDof, report->inlier_scale_factor);
  if (schedule.readmit)
    schedule.consistent_groups =
        [&graph, &trusted, problem,
         bound = internal::kReadmissionBound *
                 schedule.threshold](const std::vector<double>& weights) {
          return internal::ConsistentHeldOutGroups(graph, problem->Poses(),
                                                   weights, trusted, bound);
        };
  // The problem as it is (poses, weights) and the last solve's summary,
  // which the report shows.
  if (schedule.readmit)
    schedule.checkpoint = [problem, report] {
      return [problem, report, blocks = problem->blocks(),
              weights = problem->weights(), summary = report->summary] {
        problem->RestoreBlocks(blocks);
        std::copy(weights.begin(), weights.end(), problem->weights().begin());
        report->summary = summary;
      };
    };
  const auto solve = [&](const std::vector<double>& weights) {
    // Copied into the weights' own buffer, which the weight losses point at.
    std::copy(weights.begin(), weights.end(), problem->weights().begin());
    const Status status = internal::RunCeresOn(
        options, setup, problem, &report->summary, pass.min_function_tolerance);
    if (!status.ok()) return status;
    totals->Add(report->summary);
    if (IsCancelled(options.cancel))
      return CancelledError("interrupted during graduated non-convexity");
    return Status::Ok();
  };
  const auto residuals = [problem] { return problem->SquaredResiduals(); };
  const auto on_step = [&](int iteration, double mu,
                           const std::vector<double>& weights,
                           const std::vector<double>& squared) {
    if (options.on_gnc_step)
      options.on_gnc_step(internal::MakeGncStep(iteration, mu, weights, squared,
                                                totals->solves));
  };
  internal::GncOutcome outcome;
  Status status =
      internal::RunGncSchedule(schedule, trusted, problem->SquaredResiduals(),
                               solve, residuals, on_step, &outcome);
  if (status.ok() && pass.test_groups) {
    int rejected = 0;
    status = internal::RejectInconsistentGroups(
        internal::GroupTestOf(
            options, SE2d::kDof, report->inlier_noise_scale,
            report->inlier_tail_dof, schedule.threshold, schedule.checkpoint,
            [&graph, &trusted, problem,
             bound = internal::kReadmissionBound *
                     schedule.threshold](const std::vector<double>& weights) {
              return internal::ConsistentKeptGroups(graph, problem->Poses(),
                                                    weights, trusted, bound);
            }),
        trusted, solve, residuals, &outcome.weights, &outcome.squared,
        &rejected);
    report->group_rejected_edges += rejected;
  }
  if (status.code() == StatusCode::kCancelled) {
    report->interrupted = true;
  } else if (!status.ok()) {
    return status;
  }
  report->inlier_threshold_squared = schedule.threshold;
  report->edge_weights = outcome.weights;
  report->outlier_edges.clear();
  for (int e = 0; e < graph.num_edges(); ++e)
    if (internal::IsGncOutlier(kind, outcome.weights[e], outcome.squared[e],
                               schedule.threshold))
      report->outlier_edges.push_back(e);
  report->gnc_iterations += outcome.iterations;
  report->gnc_solves = totals->solves;
  return Status::Ok();
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since)
      .count();
}

Status SolvePlanarUncertified(const PoseGraph2D& graph,
                              const SolveOptions& given,
                              PlanarSolveReport* report) {
  Status status = ValidateSolveOptions(given);
  if (!status.ok()) return status;
  const SolveOptions options =
      internal::ResolveGncStart(graph, PlanarOptions(given), true);
  auto phase = [&options](const char* name, bool finished, double seconds) {
    if (options.on_phase) options.on_phase({name, finished, seconds});
  };
  PlanarSolveReport result;
  result.gnc_start = options.gnc_start;
  auto start = std::chrono::steady_clock::now();
  phase("check", false, 0);
  std::vector<Eigen::Matrix3d> information;
  status = CheckPlanarGraph(graph, options, &information, &result);
  if (!status.ok()) return status;
  result.check_seconds = Seconds(start);
  phase("check", true, result.check_seconds);
  if (IsCancelled(options.cancel))
    return CancelledError("interrupted during the check");
  const internal::OpenMpThreadCap cap(options.openmp_threads);
  const std::vector<int> anchors =
      GaugeVertices(graph, options.fix_each_component);
  result.fixed_vertices = static_cast<int>(anchors.size());

  start = std::chrono::steady_clock::now();
  phase("init", false, 0);
  std::vector<SE2d> poses;
  // With the start's noise the robust solve classifies on the information
  // corrected by its scales, and the kept edges are solved once more with
  // the file's at the end.
  const internal::StartNoise noise =
      internal::EstimateStartNoise(graph, options, anchors);
  PlanarRobustStart robust_start;
  robust_start.translation_scale = noise.translation_scale;
  robust_start.rotation_scale = noise.rotation_scale;
  status = PlanarInitialPoses(graph, anchors, options, &poses, &robust_start);
  if (!status.ok()) return status;
  result.init_seconds = Seconds(start);
  phase("init", true, result.init_seconds);
  if (IsCancelled(options.cancel))
    return CancelledError("interrupted during the init");

  start = std::chrono::steady_clock::now();
  phase("build", false, 0);
  std::vector<Eigen::Matrix3d> classifying;
  if (noise.valid)
    for (const Eigen::Matrix3d& omega : information)
      classifying.push_back(internal::ScaleInformationBlocks<SE2d>(
          omega, noise.translation_scale, noise.rotation_scale));
  PlanarProblem problem;
  status = problem.Build(graph, noise.valid ? classifying : information, poses,
                         anchors, options);
  if (!status.ok()) return status;
  std::vector<SE2d> initial_poses = problem.Poses();
  // The trusted tree's start classifies: an untrusted edge above the
  // threshold there starts as an outlier; so do the robust chordal start's.
  if (internal::UsesTrustedTreeStart(options)) {
    robust_start.outliers = internal::ClassifyAtTreeStart(
        internal::TrustedEdgeMask(graph, options), problem.SquaredResiduals(),
        ChiSquareQuantile(options.inlier_threshold, SE2d::kDof), noise);
    robust_start.mu = 1;
  }
  for (size_t e = 0; e < robust_start.outliers.size(); ++e)
    if (robust_start.outliers[e]) problem.weights()[e] = 0;
  result.start_gnc_iterations = robust_start.iterations;
  internal::LinearSolverSetup setup = internal::ChooseLinearSolverSetup(
      graph.topology(), anchors, options, {}, SE2d::kDof);
  result.build_seconds = Seconds(start);
  phase("build", true, result.build_seconds);
  if (IsCancelled(options.cancel))
    return CancelledError("interrupted during the build");

  start = std::chrono::steady_clock::now();
  phase("solve", false, 0);
  status = internal::RunCeresOn(options, &setup, &problem, &result.summary);
  if (!status.ok()) return status;
  internal::SolveTotals totals;
  totals.Add(result.summary);
  result.interrupted = IsCancelled(options.cancel);
  if (options.robust != Robust::kNone && !result.interrupted) {
    const auto run = [&](const internal::GncPass& pass) {
      return RunPlanarGnc(graph, options, pass, &setup, &problem, &totals,
                          &result);
    };
    status = internal::RunRobustStagesWithScale(
        options, SE2d::kDof,
        graph.num_vertices() - static_cast<int>(anchors.size()),
        internal::TrustedEdgeMask(graph, options), robust_start.outliers,
        robust_start.mu, noise.valid ? internal::kStartThresholdMargin : 1.0,
        [&] { return problem.SquaredResiduals(); }, run, &result);
    if (!status.ok()) return status;
    result.inlier_translation_scale = noise.translation_scale;
    result.inlier_rotation_scale = noise.rotation_scale;
  }
  // The kept edges with the file's own information (as Solve()'s refit).
  std::optional<PlanarProblem> refit;
  if (noise.valid && options.robust != Robust::kNone && !result.interrupted) {
    refit.emplace();
    status =
        refit->Build(graph, information, problem.Poses(), anchors, options);
    if (!status.ok()) return status;
    std::copy(problem.weights().begin(), problem.weights().end(),
              refit->weights().begin());
    status = internal::RunCeresOn(options, &setup, &*refit, &result.summary);
    if (!status.ok()) return status;
    totals.Add(result.summary);
  }
  phase("solve", true, Seconds(start));
  internal::CopyTotals(totals, &result);
  internal::FillReport(graph, setup, std::move(initial_poses),
                       refit ? refit->Poses() : problem.Poses(), &result);
  *report = std::move(result);
  return Status::Ok();
}

}  // namespace

Status SolvePlanar(const PoseGraph2D& graph, const SolveOptions& options,
                   PlanarSolveReport* report) {
  return internal::SolveAndCertify(graph, PlanarOptions(options), report,
                                   &SolvePlanarUncertified);
}

}  // namespace liegraph
