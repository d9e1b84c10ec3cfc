// Solve(): checks the graph, picks the gauge, initialises, builds the
// ceres::Problem (the only place one is built) and reports the metrics.
#include "liegraph/solver/solve.h"

#include <ceres/loss_function.h>
#include <ceres/problem.h>
#include <ceres/types.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <array>
#include <chrono>
#include <memory>
#include <sstream>
#include <thread>

#include "liegraph/solver/initialize.h"
#include "liegraph/solver/metrics.h"

// The OpenMP runtime that SuiteSparse brings in, if one is loaded: weak, so
// that liegraph neither needs OpenMP to build nor links it itself.
extern "C" {
void omp_set_dynamic(int dynamic) __attribute__((weak));
int omp_get_dynamic() __attribute__((weak));
void omp_set_num_threads(int threads) __attribute__((weak));
int omp_get_max_threads() __attribute__((weak));
void omp_set_max_active_levels(int levels) __attribute__((weak));
int omp_get_max_active_levels() __attribute__((weak));
}

namespace liegraph {
namespace {

// Caps the threads of the OpenMP parallel regions started from this thread
// (including those with an explicit num_threads clause) and restores the
// previous setting when destroyed. One thread: no region may be active
// (max-active-levels 0), so each runs on the calling thread at no cost.
// More: dynamic adjustment bounded by the nthreads ICV (libgomp then reads
// /proc/loadavg at every region, which is why one thread does not use it:
// that was 9 % of a parking-garage solve).
class OpenMpThreadCap {
 public:
  explicit OpenMpThreadCap(int threads) {
    if (threads == 1 && omp_set_max_active_levels != nullptr &&
        omp_get_max_active_levels != nullptr) {
      mode_ = Mode::kInactive;
      max_active_levels_ = omp_get_max_active_levels();
      omp_set_max_active_levels(0);
    } else if (threads > 0 && omp_set_dynamic != nullptr &&
               omp_get_dynamic != nullptr && omp_set_num_threads != nullptr &&
               omp_get_max_threads != nullptr) {
      mode_ = Mode::kDynamic;
      dynamic_ = omp_get_dynamic();
      max_threads_ = omp_get_max_threads();
      omp_set_dynamic(1);
      omp_set_num_threads(threads);
    }
  }
  ~OpenMpThreadCap() {
    if (mode_ == Mode::kInactive) {
      omp_set_max_active_levels(max_active_levels_);
    } else if (mode_ == Mode::kDynamic) {
      omp_set_num_threads(max_threads_);
      omp_set_dynamic(dynamic_);
    }
  }
  OpenMpThreadCap(const OpenMpThreadCap&) = delete;
  OpenMpThreadCap& operator=(const OpenMpThreadCap&) = delete;

 private:
  enum class Mode { kNone, kInactive, kDynamic };
  Mode mode_ = Mode::kNone;
  int max_active_levels_ = 1;
  int dynamic_ = 0;
  int max_threads_ = 1;
};

template <typename Enum, size_t N>
bool ParseName(const std::string& name, const std::array<Enum, N>& values,
               Enum* out) {
  for (Enum v : values) {
    if (ToString(v) == name) {
      *out = v;
      return true;
    }
  }
  return false;
}

class CallbackAdapter final : public ceres::IterationCallback {
 public:
  explicit CallbackAdapter(
      std::function<void(const ceres::IterationSummary&)> f)
      : f_(std::move(f)) {}
  ceres::CallbackReturnType operator()(
      const ceres::IterationSummary& summary) override {
    f_(summary);
    return ceres::SOLVER_CONTINUE;
  }

 private:
  std::function<void(const ceres::IterationSummary&)> f_;
};

// "file:line: " for an edge, or "source: edge i->j: " for one made in code.
std::string EdgeLocation(const PoseGraph& graph, const Edge& edge) {
  std::ostringstream out;
  out << (graph.source.empty() ? "graph" : graph.source);
  if (edge.line > 0) {
    out << ":" << edge.line << ": ";
  } else {
    out << ": edge " << edge.from << "->" << edge.to << ": ";
  }
  return out.str();
}

bool IsPositiveDefinite(const Matrix6d& m) {
  return Eigen::LLT<Matrix6d>(m).info() == Eigen::Success;
}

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

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since)
      .count();
}

}  // namespace

std::string ToString(Initialization init) {
  switch (init) {
    case Initialization::kFile:
      return "file";
    case Initialization::kOdometry:
      return "odometry";
    case Initialization::kChordal:
      return "chordal";
  }
  return "unknown";
}
bool ParseInitialization(const std::string& name, Initialization* out) {
  return ParseName<Initialization, 3>(
      name,
      {Initialization::kFile, Initialization::kOdometry,
       Initialization::kChordal},
      out);
}
std::string ToString(Loss loss) {
  switch (loss) {
    case Loss::kNone:
      return "none";
    case Loss::kHuber:
      return "huber";
    case Loss::kCauchy:
      return "cauchy";
  }
  return "unknown";
}
bool ParseLoss(const std::string& name, Loss* out) {
  return ParseName<Loss, 3>(name, {Loss::kNone, Loss::kHuber, Loss::kCauchy},
                            out);
}
std::string ToString(InformationFix fix) {
  return fix == InformationFix::kRefuse ? "refuse" : "clamp";
}
bool ParseInformationFix(const std::string& name, InformationFix* out) {
  return ParseName<InformationFix, 2>(
      name, {InformationFix::kRefuse, InformationFix::kClamp}, out);
}

Matrix6d ClampInformation(const Matrix6d& information) {
  const Matrix6d symmetric = 0.5 * (information + information.transpose());
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eigen(symmetric);
  Eigen::Matrix<double, 6, 1> values = eigen.eigenvalues();
  const double floor =
      kInformationClampRelativeFloor * std::max(values.maxCoeff(), 1e-300);
  values = values.cwiseMax(floor);
  const Matrix6d clamped = eigen.eigenvectors() * values.asDiagonal() *
                           eigen.eigenvectors().transpose();
  return 0.5 * (clamped + clamped.transpose());
}

PoseGraph WithPoses(const PoseGraph& graph, const std::vector<SE3d>& poses) {
  PoseGraph result = graph;
  for (size_t k = 0; k < result.vertices.size() && k < poses.size(); ++k)
    result.vertices[k].pose = poses[k];
  return result;
}

Status Solve(const PoseGraph& input, const SolveOptions& options,
             SolveReport* report) {
  const std::string source = input.source.empty() ? "graph" : input.source;
  if (input.vertices.empty())
    return Status::Error(source + ": the graph has no vertices");
  if (input.edges.empty())
    return Status::Error(source + ": the graph has no edges");
  PoseGraph graph = input;
  graph.RebuildIndex();
  SolveReport result;

  std::vector<int> component;
  result.components = ConnectedComponents(graph, &component);
  if (result.components > 1 && !options.fix_each_component) {
    return Status::Error(
        source + ": the graph has " + std::to_string(result.components) +
        " connected components; pass --fix_each_component to hold one "
        "vertex of each constant");
  }

  // Information the objective cannot use.
  if (UsesFullInformation(options.objective)) {
    int bad = 0;
    const Edge* first = nullptr;
    for (Edge& edge : graph.edges) {
      if (IsPositiveDefinite(edge.information)) continue;
      if (first == nullptr) first = &input.edges[&edge - graph.edges.data()];
      ++bad;
      if (options.information_fix == InformationFix::kClamp)
        edge.information = ClampInformation(edge.information);
    }
    if (bad > 0 && options.information_fix == InformationFix::kRefuse) {
      return Status::Error(
          EdgeLocation(graph, *first) +
          "information matrix is not positive definite (" +
          std::to_string(bad) + " edge" + (bad == 1 ? "" : "s") +
          " like this); pass "
          "--information_fix=clamp to project them to the nearest positive-"
          "definite matrix, or use --objective=chordal (it reads only the "
          "diagonal blocks)");
    }
    if (options.information_fix == InformationFix::kClamp)
      result.information_clamped = bad;
  }

  // Gauge and initialisation.
  const std::vector<int> anchors =
      GaugeVertices(graph, options.fix_each_component);
  result.fixed_vertices = static_cast<int>(anchors.size());
  const auto init_start = std::chrono::steady_clock::now();
  std::vector<SE3d> poses(graph.vertices.size());
  for (size_t k = 0; k < poses.size(); ++k) poses[k] = graph.vertices[k].pose;
  Status init_status;
  if (options.init == Initialization::kOdometry) {
    init_status = InitializeOdometry(graph, anchors, &poses);
  } else if (options.init == Initialization::kChordal) {
    init_status = InitializeChordal(graph, anchors, &poses);
  }
  if (!init_status.ok())
    return Status::Error(ToString(options.init) +
                         " initialisation: " + init_status.message());
  result.init_seconds = Seconds(init_start);

  // The problem. The initial poses are read back from the blocks: exactly
  // where the optimiser starts.
  std::vector<std::array<double, 7>> blocks(poses.size());
  result.initial_poses.resize(poses.size());
  for (size_t k = 0; k < poses.size(); ++k) {
    poses[k].ToArray(blocks[k].data());
    result.initial_poses[k] = SE3d::FromArray(blocks[k].data());
  }
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.enable_fast_removal = false;
  ceres::Problem problem(problem_options);
  const std::unique_ptr<ceres::Manifold> manifold =
      MakePoseManifold(options.parametrization);
  const std::unique_ptr<ceres::LossFunction> loss =
      MakeLoss(options.loss, options.loss_scale);
  for (auto& block : blocks)
    problem.AddParameterBlock(block.data(), 7, manifold.get());
  for (const Edge& edge : graph.edges) {
    std::unique_ptr<ceres::CostFunction> cost =
        MakeEdgeCost(options.objective, options.jacobians, edge.measurement,
                     edge.information);
    if (cost == nullptr) {
      return Status::Error(EdgeLocation(graph, edge) +
                           "information cannot weight the " +
                           ToString(options.objective) + " objective");
    }
    const int i = graph.IndexOf(edge.from), j = graph.IndexOf(edge.to);
    if (i < 0 || j < 0)
      return Status::Error(EdgeLocation(graph, edge) +
                           "edge to an unknown vertex");
    problem.AddResidualBlock(cost.release(), loss.get(), blocks[i].data(),
                             blocks[j].data());
  }
  for (int k : anchors) problem.SetParameterBlockConstant(blocks[k].data());

  ceres::Solver::Options solver_options;
  solver_options.minimizer_type = ceres::TRUST_REGION;
  solver_options.trust_region_strategy_type = options.trust_region;
  // The estimate is needed to choose the linear solver, or the library of a
  // sparse Cholesky (given or to be chosen).
  const bool needs_estimate =
      !options.linear_solver.has_value() ||
      (!options.sparse_library.has_value() &&
       *options.linear_solver == ceres::SPARSE_NORMAL_CHOLESKY);
  if (needs_estimate) {
    std::vector<int> free_index(graph.vertices.size(), 0);
    for (int k : anchors) free_index[k] = -1;
    int free = 0;
    for (int& index : free_index)
      if (index == 0) index = free++;
    std::vector<std::pair<int, int>> couplings;
    couplings.reserve(graph.edges.size());
    for (const Edge& edge : graph.edges) {
      const int i = free_index[graph.IndexOf(edge.from)],
                j = free_index[graph.IndexOf(edge.to)];
      if (i >= 0 && j >= 0) couplings.emplace_back(i, j);
    }
    result.cholesky_estimate = EstimateCholesky(free, couplings);
  }
  if (options.linear_solver.has_value()) {
    solver_options.linear_solver_type = *options.linear_solver;
    result.linear_solver_reason = "given";
  } else {
    solver_options.linear_solver_type = ChooseLinearSolver(
        result.cholesky_estimate, &result.linear_solver_reason);
  }
  ceres::SparseLinearAlgebraLibraryType library;
  if (options.sparse_library.has_value()) {
    library = *options.sparse_library;
  } else {
    std::string why;
    library = ChooseSparseLibrary(result.cholesky_estimate, &why);
    if (solver_options.linear_solver_type == ceres::SPARSE_NORMAL_CHOLESKY)
      result.linear_solver_reason += "; " + why;
  }
  solver_options.sparse_linear_algebra_library_type =
      ceres::IsSparseLinearAlgebraLibraryTypeAvailable(library)
          ? library
          : ceres::EIGEN_SPARSE;
  solver_options.num_threads =
      options.num_threads > 0
          ? options.num_threads
          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  solver_options.eta = options.cg_tolerance;
  solver_options.max_linear_solver_iterations = options.max_cg_iterations;
  solver_options.max_num_iterations = options.max_iterations;
  const bool iterative =
      solver_options.linear_solver_type == ceres::CGNR ||
      solver_options.linear_solver_type == ceres::ITERATIVE_SCHUR;
  result.function_tolerance = options.function_tolerance.value_or(
      iterative ? kIterativeFunctionTolerance : kDirectFunctionTolerance);
  solver_options.function_tolerance = result.function_tolerance;
  solver_options.gradient_tolerance = options.gradient_tolerance;
  solver_options.parameter_tolerance = options.parameter_tolerance;
  solver_options.initial_trust_region_radius =
      options.initial_trust_region_radius;
  solver_options.max_trust_region_radius = options.max_trust_region_radius;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  std::unique_ptr<CallbackAdapter> callback;
  if (options.on_iteration) {
    callback = std::make_unique<CallbackAdapter>(options.on_iteration);
    solver_options.callbacks.push_back(callback.get());
  }
  std::string invalid;
  if (!solver_options.IsValid(&invalid))
    return Status::Error("solver options: " + invalid);
  {
    const OpenMpThreadCap cap(options.openmp_threads);
    ceres::Solve(solver_options, &problem, &result.summary);
  }

  const ceres::Solver::Summary& s = result.summary;
  result.usable = s.IsSolutionUsable();
  result.termination = ceres::TerminationTypeToString(s.termination_type);
  result.message = s.message;
  result.iterations = std::max(0, static_cast<int>(s.iterations.size()) - 1);
  result.solve_seconds = s.total_time_in_seconds;
  result.evaluation_seconds = s.residual_evaluation_time_in_seconds +
                              s.jacobian_evaluation_time_in_seconds;
  result.linear_solver_seconds = s.linear_solver_time_in_seconds;
  result.initial_cost = s.initial_cost;
  result.final_cost = s.final_cost;
  result.poses.resize(blocks.size());
  for (size_t k = 0; k < blocks.size(); ++k)
    result.poses[k] = SE3d::FromArray(blocks[k].data());
  result.g2o_chi2_initial = G2oChi2(input, result.initial_poses);
  result.g2o_chi2_final = G2oChi2(input, result.poses);
  result.chordal_initial = ChordalObjective(input, result.initial_poses);
  result.chordal_final = ChordalObjective(input, result.poses);
  *report = std::move(result);
  return Status::Ok();
}

}  // namespace liegraph
