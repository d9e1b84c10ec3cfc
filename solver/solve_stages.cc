// The stages of Solve() (internal/solve_stages.h).
#include "liegraph/solver/internal/solve_stages.h"

#include <ceres/types.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <thread>

#include "liegraph/core/graph_algorithms.h"
#include "liegraph/core/information.h"
#include "liegraph/solver/initialize.h"
#include "liegraph/solver/internal/tree_innovations.h"
#include "liegraph/solver/metrics.h"
#include "liegraph/solver/planar.h"

namespace liegraph {
namespace internal {

std::unique_ptr<ceres::LossFunction> MakeLoss(Loss loss, double scale) {
  switch (loss) {
    case Loss::kNone:
      return nullptr;
    case Loss::kHuber:
      return std::make_unique<ceres::HuberLoss>(scale);
    case Loss::kCauchy:
      return std::make_unique<ceres::CauchyLoss>(scale);
  }
  return nullptr;
}

namespace {

// SolveOptions::on_iteration after every iteration, and a stop, at the
// current iterate, once SolveOptions::cancel is set.
class CallbackAdapter final : public ceres::IterationCallback {
 public:
  explicit CallbackAdapter(const SolveOptions& options) : options_(options) {}
  ceres::CallbackReturnType operator()(
      const ceres::IterationSummary& summary) override {
    if (options_.on_iteration) options_.on_iteration(summary);
    return IsCancelled(options_.cancel) ? ceres::SOLVER_TERMINATE_SUCCESSFULLY
                                        : ceres::SOLVER_CONTINUE;
  }

 private:
  const SolveOptions& options_;
};

}  // namespace

Status CheckDimensionOfOptions(int dimension, const SolveOptions& options) {
  const char* choices = dimension == 3
                            ? "3-D graphs take se3log, so3r3log, g2o or chordal"
                            : "planar graphs take se2log, g2o or chordal";
  const int objective = ObjectiveDimension(options.objective);
  if (objective != 0 && objective != dimension)
    return InvalidArgumentError(
        "objective " + std::string(NameOf(options.objective)) + " is for " +
        (objective == 3 ? "3-D" : "planar") + " graphs; " + choices);
  if (PoseDimension(options.parametrization) != dimension)
    return InvalidArgumentError(
        "parametrization " + std::string(NameOf(options.parametrization)) +
        " is for " + (dimension == 3 ? "planar" : "3-D") + " graphs; " +
        (dimension == 3 ? "3-D graphs take se3, se3_left, so3xr3 or quaternion"
                        : "planar graphs take se2, se2_left or angle_r2"));
  if (dimension == 2 && options.chordal_solver == ChordalSolver::kNewton)
    return InvalidArgumentError(
        "chordal_solver newton is for 3-D graphs; planar graphs take ceres "
        "(or auto)");
  return Status::Ok();
}

Status CheckGraph(const PoseGraph& graph, const SolveOptions& options,
                  CheckedGraph* checked) {
  *checked = CheckedGraph();
  if (graph.vertices().empty())
    return InvalidInputError(graph.source() + ": the graph has no vertices");
  if (graph.edges().empty())
    return InvalidInputError(graph.source() + ": the graph has no edges");
  Status status = CheckDimensionOfOptions(3, options);
  if (status.ok()) status = RequireInitialGuess(graph, options);
  if (!status.ok()) return status;
  checked->components_ = ConnectedComponents(graph.topology());
  for (const int e : options.trusted_edge_indices) {
    if (e < 0 || e >= graph.num_edges())
      return InvalidArgumentError("trusted edge index " + std::to_string(e) +
                                  " is not an edge index (graph has " +
                                  std::to_string(graph.num_edges()) +
                                  " edges)");
  }
  if (checked->components_ > 1 && !options.fix_each_component) {
    return InvalidInputError(graph.source() + ": the graph has " +
                             std::to_string(checked->components_) +
                             " connected components")
        .WithSuggestedOption("fix_each_component=true");
  }
  if (!UsesFullInformation(options.objective)) return Status::Ok();
  const Edge* first = nullptr;
  int bad = 0;
  for (const Edge& edge : graph.edges()) {
    if (edge.information_positive_definite) continue;
    if (first == nullptr) first = &edge;
    ++bad;
  }
  if (bad == 0) return Status::Ok();
  if (options.information_fix == InformationFix::kRefuse) {
    return InvalidInputError(
               EdgeLocation(graph, *first) +
               "information matrix is not positive definite (" +
               std::to_string(bad) + " edge" + (bad == 1 ? "" : "s") +
               " like this); the chordal objective reads only its diagonal "
               "blocks")
        .WithSuggestedOption("information_fix=clamp");
  }
  checked->clamped_.reserve(graph.num_edges());
  for (const Edge& edge : graph.edges()) {
    checked->clamped_.push_back(
        edge.information_positive_definite
            ? edge.information
            : NearestPositiveDefinite(edge.information));
  }
  checked->clamped_edges_ = bad;
  return Status::Ok();
}

CheckedGraph CheckedGraph::WithScaledBlocks(const PoseGraph& graph,
                                            double alpha, double beta) const {
  CheckedGraph scaled = *this;
  scaled.clamped_.resize(graph.num_edges());
  for (int e = 0; e < graph.num_edges(); ++e)
    scaled.clamped_[e] =
        ScaleInformationBlocks<SE3d>(information(graph, e), alpha, beta);
  return scaled;
}

Status InitialPoses(const PoseGraph& graph, const std::vector<int>& anchors,
                    const SolveOptions& options, std::vector<SE3d>* poses,
                    RobustStart* start) {
  *poses = graph.poses();
  *start = RobustStart();
  start->noise = EstimateStartNoise(graph, options, anchors);
  Status status;
  if (UsesTrustedTreeStart(options)) {
    const std::vector<char> trusted = TrustedEdgeMask(graph, options);
    status = InitializeOdometry(graph, anchors, trusted, poses);
    if (!status.ok()) return status.WithPrefix("trusted-tree start: ");
  } else if (options.init == Initialization::kOdometry) {
    status = InitializeOdometry(graph, anchors, poses);
  } else if (options.init == Initialization::kChordal) {
    ChordalOptions chordal = ChordalProgressOf(options);
    if (options.robust != Robust::kNone &&
        options.gnc_start != GncStart::kLeastSquares) {
      chordal.joint = options.gnc_start == GncStart::kJointChordal;
      // The stages' residuals are of the file's information: their
      // thresholds take the start's scales (the joint one the larger).
      const double alpha = start->noise.translation_scale;
      const double beta = start->noise.rotation_scale;
      chordal.joint_threshold =
          ChordalJointThreshold(options.inlier_threshold) *
          std::max(alpha, beta);
      chordal.robust = options.robust;
      chordal.rotation_threshold =
          ChordalRotationThreshold(options.inlier_threshold) * beta;
      chordal.translation_threshold =
          ChordalTranslationThreshold(options.inlier_threshold) * alpha;
      chordal.trusted = TrustedEdgeMask(graph, options);
      chordal.gnc_mu_step = options.gnc_mu_step;
      chordal.gnc_max_iterations = options.gnc_max_iterations;
    }
    ChordalReport report;
    status = InitializeChordal(graph, anchors, chordal, poses, &report);
    start->outliers = std::move(report.outliers);
    start->mu = report.final_mu;
    start->iterations = report.rotation_gnc_iterations +
                        report.translation_gnc_iterations +
                        report.joint_gnc_iterations;
  }
  if (status.ok() && IsCancelled(options.cancel))
    status = CancelledError("interrupted during the initialisation");
  return status.ok() || status.code() == StatusCode::kCancelled
             ? status
             : status.WithPrefix(std::string(NameOf(options.init)) +
                                 " initialisation: ");
}

Status PoseGraphProblem::Build(const PoseGraph& graph,
                               const CheckedGraph& checked,
                               const std::vector<SE3d>& poses,
                               const std::vector<int>& anchors,
                               const SolveOptions& options) {
  blocks_.resize(poses.size());
  for (size_t k = 0; k < poses.size(); ++k) poses[k].ToArray(blocks_[k].data());
  ends_ = graph.topology().all_ends();
  anchors_ = anchors;
  manifold_ = MakePoseManifold(options.parametrization);
  loss_ = MakeLoss(options.loss, options.loss_scale);
  const bool weighted = options.robust != Robust::kNone;
  weights_.assign(weighted ? graph.num_edges() : 0, 1.0);
  weight_losses_.clear();
  costs_.clear();
  costs_.reserve(graph.num_edges());
  for (int e = 0; e < graph.num_edges(); ++e) {
    const Edge& edge = graph.edges()[e];
    costs_.push_back(MakeEdgeCost(options.objective, options.jacobians,
                                  edge.measurement,
                                  checked.information(graph, e)));
    if (costs_.back() == nullptr) {
      return InvalidInputError(
          EdgeLocation(graph, edge) + "information cannot weight the " +
          std::string(NameOf(options.objective)) + " objective");
    }
    if (weighted)
      weight_losses_.push_back(std::make_unique<EdgeWeightLoss>(&weights_[e]));
  }
  active_.assign(graph.num_edges(), 1);
  BuildProblem();
  return Status::Ok();
}

void PoseGraphProblem::BuildProblem() {
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.enable_fast_removal = false;
  problem_ = std::make_unique<ceres::Problem>(problem_options);
  for (auto& block : blocks_)
    problem_->AddParameterBlock(block.data(), 7, manifold_.get());
  residual_blocks_.assign(costs_.size(), nullptr);
  for (size_t e = 0; e < costs_.size(); ++e) {
    if (!active_[e]) continue;
    ceres::LossFunction* loss =
        weight_losses_.empty() ? loss_.get() : weight_losses_[e].get();
    residual_blocks_[e] = problem_->AddResidualBlock(
        costs_[e].get(), loss, blocks_[ends_[e].from].data(),
        blocks_[ends_[e].to].data());
  }
  for (const int k : anchors_)
    problem_->SetParameterBlockConstant(blocks_[k].data());
}

std::vector<ceres::ResidualBlockId> ResidualBlocksAmong(
    const std::vector<ceres::ResidualBlockId>& blocks,
    const std::vector<int>& edges) {
  std::vector<ceres::ResidualBlockId> among;
  among.reserve(edges.size());
  for (const int e : edges)
    if (blocks[e] != nullptr) among.push_back(blocks[e]);
  return among;
}

bool PoseGraphProblem::SetActiveEdges(const std::vector<char>& active) {
  if (active == active_) return false;
  active_ = active;
  BuildProblem();
  return true;
}

std::vector<SE3d> PoseGraphProblem::Poses() const {
  std::vector<SE3d> poses;
  poses.reserve(blocks_.size());
  for (const auto& block : blocks_)
    poses.push_back(SE3d::FromArray(block.data()));
  return poses;
}

std::vector<double> PoseGraphProblem::SquaredResiduals() const {
  std::vector<double> squared(costs_.size(), 0.0);
  std::vector<double> residual;
  for (size_t e = 0; e < costs_.size(); ++e) {
    residual.resize(costs_[e]->num_residuals());
    const double* parameters[] = {blocks_[ends_[e].from].data(),
                                  blocks_[ends_[e].to].data()};
    squared[e] = costs_[e]->Evaluate(parameters, residual.data(), nullptr)
                     ? Eigen::Map<const Eigen::VectorXd>(residual.data(),
                                                         residual.size())
                           .squaredNorm()
                     : HUGE_VAL;
  }
  return squared;
}

LinearSolverSetup ChooseLinearSolverSetup(const GraphTopology& topology,
                                          const std::vector<int>& anchors,
                                          const SolveOptions& options,
                                          const EdgeMask& active,
                                          int block_size) {
  LinearSolverSetup setup;
  std::string nested_reason;
  int held = topology.num_edges();
  if (!active.empty())
    held = static_cast<int>(std::count_if(active.begin(), active.end(),
                                          [](char a) { return a != 0; }));
  // The estimate is needed to choose the linear solver, or the library of a
  // sparse Cholesky (given or to be chosen).
  const bool needs_estimate =
      !options.linear_solver.has_value() ||
      (!options.sparse_library.has_value() &&
       *options.linear_solver == ceres::SPARSE_NORMAL_CHOLESKY);
  if (needs_estimate) {
    const FreeVertices free =
        NumberFreeVertices(topology.num_vertices(), anchors);
    const std::vector<std::pair<int, int>> couplings =
        FreeCouplings(topology, free, active);
    setup.estimate = EstimateCholesky(free.count(), couplings, block_size);
    // A large factorisation by CHOLMOD: counted, and run, in METIS's order
    // where that costs less than AMD's.
    const bool cholmod_may_factor =
        options.sparse_library.value_or(ceres::SUITE_SPARSE) ==
        ceres::SUITE_SPARSE;
    if (cholmod_may_factor && setup.estimate.complete &&
        setup.estimate.flops >= kNestedDissectionAboveFlops) {
      const std::vector<int> order =
          NestedDissectionOrder(free.count(), couplings);
      const CholeskyEstimate nested =
          order.empty() ? CholeskyEstimate()
                        : EstimateCholeskyUnder(order, couplings, block_size);
      if (!order.empty() && nested.complete &&
          nested.flops < setup.estimate.flops) {
        char line[120];
        std::snprintf(line, sizeof(line),
                      "in METIS's nested-dissection order, which it factors "
                      "in (AMD's: %.2g)",
                      setup.estimate.flops);
        nested_reason = line;
        setup.estimate = nested;
        setup.elimination_order.assign(topology.num_vertices(), -1);
        for (int v = 0; v < topology.num_vertices(); ++v)
          if (free.position[v] >= 0)
            setup.elimination_order[v] = order[free.position[v]];
      }
    }
  }
  if (options.linear_solver.has_value()) {
    setup.type = *options.linear_solver;
    setup.reason = "given";
  } else {
    setup.type = ChooseLinearSolver(setup.estimate, &setup.reason);
    if (setup.type == ceres::CGNR) {
      const int budget = CgIterationsWorthFactorising(
          setup.estimate, held, options.max_cg_iterations);
      if (budget > 0 && budget < kFewestCgIterationsPerStep) {
        setup.type = ceres::SPARSE_NORMAL_CHOLESKY;
        setup.reason += "; but CGNR would have to converge in " +
                        std::to_string(budget) +
                        " iterations per step to cost less";
      } else {
        setup.cg_iterations_worth_factorising = budget;
      }
    }
  }
  if (options.sparse_library.has_value()) {
    setup.library = *options.sparse_library;
  } else {
    std::string why;
    setup.library = ChooseSparseLibrary(setup.estimate, &why);
    if (setup.type == ceres::SPARSE_NORMAL_CHOLESKY) setup.reason += "; " + why;
  }
  if (needs_estimate && !active.empty() && held < topology.num_edges()) {
    setup.reason += " (the " + std::to_string(held) + " of " +
                    std::to_string(topology.num_edges()) + " edges GNC keeps)";
  }
  if (options.preconditioner == Preconditioner::kSubgraph) {
    if (setup.type == ceres::CGNR) {
      const SpanningForest forest =
          BreadthFirstForest(topology, anchors, active);
      for (const int v : forest.order)
        setup.subgraph_edges.push_back(forest.parent_edge[v]);
      setup.reason +=
          "; subgraph preconditioner: a breadth-first spanning "
          "tree of " +
          std::to_string(setup.subgraph_edges.size()) + " edges";
    } else {
      setup.reason += "; no preconditioner needed (subgraph is for cgnr)";
    }
  }
  if (!ceres::IsSparseLinearAlgebraLibraryTypeAvailable(setup.library))
    setup.library = ceres::EIGEN_SPARSE;
  // The order serves CHOLMOD's factorisation, now or after a watched cgnr.
  const bool factorises = setup.type == ceres::SPARSE_NORMAL_CHOLESKY &&
                          setup.library == ceres::SUITE_SPARSE;
  const bool may_factorise =
      setup.type == ceres::CGNR && setup.cg_iterations_worth_factorising > 0;
  if (!factorises && !may_factorise) {
    setup.elimination_order.clear();
  } else if (!setup.elimination_order.empty()) {
    setup.reason += "; flops counted " + nested_reason;
  }
  const bool iterative =
      setup.type == ceres::CGNR || setup.type == ceres::ITERATIVE_SCHUR;
  setup.function_tolerance = options.function_tolerance.value_or(
      iterative ? kIterativeFunctionTolerance : kDirectFunctionTolerance);
  return setup;
}

int CeresThreads(int requested, int residuals, int hardware) {
  if (requested > 0) return requested;
  return std::clamp(residuals / kResidualsPerCeresThread, 1,
                    std::max(1, hardware));
}

namespace {

// Ends a cgnr solve once a step's conjugate gradients ran `budget`
// iterations (the factorisation is then cheaper), and records that.
class CgWatch final : public ceres::IterationCallback {
 public:
  explicit CgWatch(int budget) : budget_(budget) {}
  ceres::CallbackReturnType operator()(
      const ceres::IterationSummary& it) override {
    if (it.linear_solver_iterations < budget_) return ceres::SOLVER_CONTINUE;
    cg_iterations_ = it.linear_solver_iterations;
    // Not SOLVER_ABORT: Ceres leaves the parameters at the start of a solve
    // that failed, and the factorisation goes on from where cgnr got to.
    return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
  }
  int cg_iterations() const { return cg_iterations_; }  // 0: never ended

 private:
  int budget_;
  int cg_iterations_ = 0;
};

// `later` continued from where `earlier` stopped: one summary of both.
void AppendSummary(const ceres::Solver::Summary& earlier,
                   ceres::Solver::Summary* later) {
  std::vector<ceres::IterationSummary> iterations = earlier.iterations;
  const double offset = earlier.total_time_in_seconds;
  for (size_t k = 1; k < later->iterations.size(); ++k) {
    ceres::IterationSummary it = later->iterations[k];
    it.iteration = static_cast<int>(iterations.size());
    it.cumulative_time_in_seconds += offset;
    iterations.push_back(it);
  }
  later->iterations = std::move(iterations);
  later->initial_cost = earlier.initial_cost;
  later->num_successful_steps += earlier.num_successful_steps;
  later->num_unsuccessful_steps += earlier.num_unsuccessful_steps;
  later->total_time_in_seconds += earlier.total_time_in_seconds;
  later->minimizer_time_in_seconds += earlier.minimizer_time_in_seconds;
  later->preprocessor_time_in_seconds += earlier.preprocessor_time_in_seconds;
  later->postprocessor_time_in_seconds += earlier.postprocessor_time_in_seconds;
  later->residual_evaluation_time_in_seconds +=
      earlier.residual_evaluation_time_in_seconds;
  later->jacobian_evaluation_time_in_seconds +=
      earlier.jacobian_evaluation_time_in_seconds;
  later->linear_solver_time_in_seconds += earlier.linear_solver_time_in_seconds;
  later->num_linear_solves += earlier.num_linear_solves;
  later->num_residual_evaluations += earlier.num_residual_evaluations;
  later->num_jacobian_evaluations += earlier.num_jacobian_evaluations;
}

// One Ceres solve; *cg_gave_way is the CG iterations of the step that ended
// a watched cgnr solve (0: it was not ended).
Status RunCeresOnce(const SolveOptions& options, const LinearSolverSetup& setup,
                    const std::vector<ceres::ResidualBlockId>& subgraph,
                    double min_function_tolerance, ceres::Problem* problem,
                    ceres::Solver::Summary* summary, int* cg_gave_way) {
  ceres::Solver::Options ceres_options;
  ceres_options.minimizer_type = ceres::TRUST_REGION;
  ceres_options.trust_region_strategy_type = options.trust_region;
  ceres_options.linear_solver_type = setup.type;
  ceres_options.sparse_linear_algebra_library_type = setup.library;
  ceres_options.num_threads =
      CeresThreads(options.num_threads, problem->NumResiduals(),
                   static_cast<int>(std::thread::hardware_concurrency()));
  if (!setup.subgraph_edges.empty()) {
    ceres_options.preconditioner_type = ceres::SUBSET;
    ceres_options.residual_blocks_for_subset_preconditioner.insert(
        subgraph.begin(), subgraph.end());
  }
  ceres_options.eta = options.cg_tolerance;
  ceres_options.max_linear_solver_iterations = options.max_cg_iterations;
  ceres_options.max_num_iterations = options.max_iterations;
  ceres_options.function_tolerance =
      std::max(setup.function_tolerance, min_function_tolerance);
  ceres_options.gradient_tolerance = options.gradient_tolerance;
  ceres_options.parameter_tolerance = options.parameter_tolerance;
  ceres_options.initial_trust_region_radius =
      options.initial_trust_region_radius;
  ceres_options.max_trust_region_radius = options.max_trust_region_radius;
  ceres_options.logging_type = ceres::SILENT;
  ceres_options.minimizer_progress_to_stdout = false;
  std::unique_ptr<CallbackAdapter> callback;
  if (options.on_iteration || options.cancel != nullptr) {
    callback = std::make_unique<CallbackAdapter>(options);
    ceres_options.callbacks.push_back(callback.get());
  }
  if (!setup.elimination_order.empty() &&
      setup.type == ceres::SPARSE_NORMAL_CHOLESKY &&
      setup.library == ceres::SUITE_SPARSE) {
    // One group per free vertex, in the order's sequence (Ceres keeps the
    // groups' order and orders within each), the held ones last.
    std::vector<double*> blocks;
    problem->GetParameterBlocks(&blocks);
    if (blocks.size() == setup.elimination_order.size()) {
      auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
      const int last = static_cast<int>(blocks.size());
      for (size_t v = 0; v < blocks.size(); ++v) {
        const int at = setup.elimination_order[v];
        ordering->AddElementToGroup(blocks[v], at >= 0 ? at : last);
      }
      ceres_options.linear_solver_ordering = std::move(ordering);
    }
  }
  std::optional<CgWatch> watch;
  if (setup.type == ceres::CGNR && setup.cg_iterations_worth_factorising > 0) {
    watch.emplace(setup.cg_iterations_worth_factorising);
    ceres_options.callbacks.push_back(&*watch);
  }
  std::string invalid;
  if (!ceres_options.IsValid(&invalid))
    return InvalidArgumentError("solver options: " + invalid);
  ceres::Solve(ceres_options, problem, summary);
  *cg_gave_way = watch ? watch->cg_iterations() : 0;
  return Status::Ok();
}

}  // namespace

LinearSolverSetup FactorisingInstead(const LinearSolverSetup& cgnr,
                                     const SolveOptions& options,
                                     int cg_iterations) {
  LinearSolverSetup direct = cgnr;
  direct.type = ceres::SPARSE_NORMAL_CHOLESKY;
  direct.subgraph_edges.clear();
  direct.cg_iterations_worth_factorising = 0;
  std::string why;
  direct.library =
      options.sparse_library.value_or(ChooseSparseLibrary(cgnr.estimate, &why));
  if (!ceres::IsSparseLinearAlgebraLibraryTypeAvailable(direct.library))
    direct.library = ceres::EIGEN_SPARSE;
  direct.function_tolerance =
      options.function_tolerance.value_or(kDirectFunctionTolerance);
  direct.reason +=
      "; an LM step's CG ran " + std::to_string(cg_iterations) +
      " iterations (the factorisation costs about " +
      std::to_string(cgnr.cg_iterations_worth_factorising) +
      "): sparse Cholesky from there on" +
      (direct.elimination_order.empty() || direct.library != ceres::SUITE_SPARSE
           ? ""
           : ", in METIS's nested-dissection order");
  return direct;
}

Status RunCeres(const SolveOptions& options, LinearSolverSetup* setup,
                const std::vector<ceres::ResidualBlockId>& subgraph,
                ceres::Problem* problem, ceres::Solver::Summary* summary,
                double min_function_tolerance) {
  int cg_gave_way = 0;
  Status status =
      RunCeresOnce(options, *setup, subgraph, min_function_tolerance, problem,
                   summary, &cg_gave_way);
  if (!status.ok() || cg_gave_way == 0) return status;
  const ceres::Solver::Summary cgnr = *summary;
  *setup = FactorisingInstead(*setup, options, cg_gave_way);
  status = RunCeresOnce(options, *setup, {}, min_function_tolerance, problem,
                        summary, &cg_gave_way);
  if (status.ok()) AppendSummary(cgnr, summary);
  return status;
}

template <typename Group>
void FillReport(const BasicPoseGraph<Group>& graph,
                const LinearSolverSetup& setup,
                std::vector<Group> initial_poses, std::vector<Group> poses,
                BasicSolveReport<Group>* report) {
  const ceres::Solver::Summary& s = report->summary;
  report->usable = s.IsSolutionUsable();
  report->termination = ceres::TerminationTypeToString(s.termination_type);
  report->message = s.message;
  // Ceres may "converge" at a start whose cost overflows (it stops on the
  // NaN gradient): that is no solution.
  if (report->usable && !std::isfinite(s.final_cost)) {
    report->usable = false;
    report->termination = "FAILURE";
    report->message = "the cost is not finite (" +
                      std::to_string(s.final_cost) +
                      "): poses or measurements too large for the information";
  }
  if (report->usable && report->interrupted) {
    report->termination = "INTERRUPTED";
    report->message =
        "stopped at the current iterate on request (SolveOptions::cancel)";
  }
  // iterations, the seconds and initial_cost add up every solve: Solve()
  // sets them from its SolveTotals.
  report->final_cost = s.final_cost;
  report->linear_solver = s.linear_solver_type_used;
  report->sparse_library = s.sparse_linear_algebra_library_type;
  report->cholesky_estimate = setup.estimate;
  report->linear_solver_reason = setup.reason;
  // What Ceres ran, not what was asked for.
  report->preconditioner = s.preconditioner_type_used == ceres::SUBSET
                               ? Preconditioner::kSubgraph
                               : Preconditioner::kJacobi;
  report->function_tolerance = setup.function_tolerance;
  report->g2o_chi2_initial = G2oChi2(graph, initial_poses);
  report->g2o_chi2_final = G2oChi2(graph, poses);
  report->chordal_initial = ChordalObjective(graph, initial_poses);
  report->chordal_final = ChordalObjective(graph, poses);
  report->initial_poses = std::move(initial_poses);
  report->poses = std::move(poses);
}

template void FillReport(const PoseGraph&, const LinearSolverSetup&,
                         std::vector<SE3d>, std::vector<SE3d>, SolveReport*);
template void FillReport(const PoseGraph2D&, const LinearSolverSetup&,
                         std::vector<SE2d>, std::vector<SE2d>,
                         PlanarSolveReport*);

}  // namespace internal
}  // namespace liegraph
