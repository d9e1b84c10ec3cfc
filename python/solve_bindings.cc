// liegraph._solve (solve()'s C++ half: keywords → SolveOptions, the solve
// without the GIL, the summary fields as a dict) and the metrics.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <chrono>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "liegraph/datasets/g2o.h"
#include "liegraph/python/bindings.h"
#include "liegraph/python/graph_arrays.h"
#include "liegraph/solver/internal/liegraph_solve_output.h"
#include "liegraph/solver/metrics.h"
#include "liegraph/solver/planar.h"
#include "liegraph/solver/solve.h"

namespace liegraph {
namespace python {
namespace {

// A Python callback's exception, kept until the solve returns (the callback
// also stops the solve through the cancel flag).
struct CallbackState {
  CancelFlag cancel{false};
  std::optional<py::error_already_set> error;
  std::vector<py::object> callbacks;  // the callables the options call
};

// One keyword of solve(): its default (as the command line spells it) and
// how it sets SolveOptions.
struct Keyword {
  std::string name;
  std::function<py::object()> default_value;
  std::function<void(py::handle, SolveOptions*, CallbackState*)> set;
};

[[noreturn]] void WrongType(const std::string& name, const char* expected,
                            py::handle value) {
  throw py::type_error(
      "solve(): " + name + " must be " + expected + " (got " +
      std::string(py::str(py::type::of(value).attr("__name__"))) + ")");
}

template <typename Enum>
Keyword EnumKeyword(const char* name, Enum SolveOptions::*field) {
  return {
      name,
      [field] { return py::str(std::string(NameOf(SolveOptions().*field))); },
      [name, field](py::handle value, SolveOptions* options, CallbackState*) {
        if (!py::isinstance<py::str>(value))
          WrongType(name, ("a str (" + NameList<Enum>() + ")").c_str(), value);
        ThrowIfError(
            ParseOption(name, value.cast<std::string>(), &(options->*field)));
      }};
}

// Values that may also be "auto" (liegraph chooses).
template <typename Enum>
Keyword AutoEnumKeyword(const char* name,
                        std::optional<Enum> SolveOptions::*field) {
  return {
      name, [] { return py::str("auto"); },
      [name, field](py::handle value, SolveOptions* options, CallbackState*) {
        if (!py::isinstance<py::str>(value))
          WrongType(name, ("a str (auto, " + NameList<Enum>() + ")").c_str(),
                    value);
        const std::string text = value.cast<std::string>();
        if (text == "auto") {
          (options->*field).reset();
          return;
        }
        Enum parsed{};
        if (!ParseName(text, &parsed))
          ThrowIfError(InvalidArgumentError(
              "unknown value '" + text + "' for " + name + " (expected auto, " +
              NameList<Enum>() + ")"));
        options->*field = parsed;
      }};
}

std::string KeywordName(const char* name) {
  return std::string("solve(): ") + name;
}

Keyword DoubleKeyword(const char* name, double SolveOptions::*field) {
  return {
      name, [field] { return py::float_(SolveOptions().*field); },
      [name, field](py::handle value, SolveOptions* options, CallbackState*) {
        options->*field = ReadReal(value, KeywordName(name));
      }};
}

// Not given (None): chosen per solve (see SolveOptions).
Keyword OptionalDoubleKeyword(const char* name,
                              std::optional<double> SolveOptions::*field) {
  return {
      name, [] { return py::none(); },
      [name, field](py::handle value, SolveOptions* options, CallbackState*) {
        if (value.is_none()) {
          (options->*field).reset();
          return;
        }
        options->*field = ReadReal(value, KeywordName(name));
      }};
}

Keyword IntKeyword(const char* name, int SolveOptions::*field) {
  return {
      name, [field] { return py::int_(SolveOptions().*field); },
      [name, field](py::handle value, SolveOptions* options, CallbackState*) {
        options->*field = static_cast<int>(ReadInteger(
            value, KeywordName(name), std::numeric_limits<int>::min(),
            std::numeric_limits<int>::max()));
      }};
}

Keyword BoolKeyword(const char* name, bool SolveOptions::*field) {
  return {
      name, [field] { return py::bool_(SolveOptions().*field); },
      [name, field](py::handle value, SolveOptions* options, CallbackState*) {
        options->*field = ReadBool(value, KeywordName(name));
      }};
}

// A callback keyword: the Python callable becomes the option's
// std::function, which takes the GIL to call it, and on an exception keeps
// it and stops the solve. The solver copies and destroys its options
// without the GIL, so the std::function holds no reference of its own: the
// callable is owned by `state` (which outlives the solve) and captured as a
// bare pointer.
template <typename Arg>
Keyword CallbackKeyword(const char* name,
                        std::function<void(const Arg&)> SolveOptions::*field,
                        std::function<py::dict(const Arg&)> to_dict) {
  return {
      name, [] { return py::none(); },
      [name, field, to_dict](py::handle value, SolveOptions* options,
                             CallbackState* state) {
        if (value.is_none()) return;
        if (!PyCallable_Check(value.ptr()))
          WrongType(name, "callable or None", value);
        state->callbacks.push_back(py::reinterpret_borrow<py::object>(value));
        PyObject* callback = value.ptr();
        options->*field = [callback, to_dict, state](const Arg& arg) {
          py::gil_scoped_acquire acquire;
          if (state->error) return;
          try {
            const py::handle function(callback);
            function(to_dict(arg));
          } catch (py::error_already_set& error) {
            state->error = std::move(error);
            state->cancel.store(true);
          }
        };
      }};
}

const std::vector<Keyword>& Keywords() {
  static const std::vector<Keyword> keywords = [] {
    std::vector<Keyword> k;
    k.push_back(EnumKeyword("objective", &SolveOptions::objective));
    k.push_back(EnumKeyword("parametrization", &SolveOptions::parametrization));
    k.push_back(EnumKeyword("jacobians", &SolveOptions::jacobians));
    k.push_back(EnumKeyword("init", &SolveOptions::init));
    k.push_back(EnumKeyword("loss", &SolveOptions::loss));
    k.push_back(DoubleKeyword("loss_scale", &SolveOptions::loss_scale));
    k.push_back(EnumKeyword("robust", &SolveOptions::robust));
    k.push_back(
        DoubleKeyword("inlier_threshold", &SolveOptions::inlier_threshold));
    k.push_back(EnumKeyword("trusted_edges", &SolveOptions::trusted_edges));
    k.push_back(EnumKeyword("inlier_scale", &SolveOptions::inlier_scale));
    k.push_back(DoubleKeyword("inlier_scale_margin",
                              &SolveOptions::inlier_scale_margin));
    k.push_back({"trusted_edge_indices", [] { return py::tuple(); },
                 [](py::handle value, SolveOptions* options, CallbackState*) {
                   std::vector<int> indices;
                   PyObject* iterator = PyObject_GetIter(value.ptr());
                   if (iterator == nullptr) {
                     PyErr_Clear();
                     WrongType("trusted_edge_indices",
                               "a sequence of edge indices", value);
                   }
                   Py_DECREF(iterator);
                   for (py::handle item :
                        py::reinterpret_borrow<py::iterable>(value))
                     indices.push_back(static_cast<int>(
                         ReadInteger(item,
                                     KeywordName("trusted_edge_indices") + "[" +
                                         std::to_string(indices.size()) + "]",
                                     0, std::numeric_limits<int>::max())));
                   options->trusted_edge_indices = std::move(indices);
                 }});
    k.push_back(EnumKeyword("gnc_start", &SolveOptions::gnc_start));
    k.push_back(DoubleKeyword("gnc_mu_step", &SolveOptions::gnc_mu_step));
    k.push_back(
        IntKeyword("gnc_max_iterations", &SolveOptions::gnc_max_iterations));
    k.push_back(EnumKeyword("chordal_solver", &SolveOptions::chordal_solver));
    k.push_back(BoolKeyword("certify", &SolveOptions::certify));
    k.push_back(
        DoubleKeyword("certify_tolerance", &SolveOptions::certify_tolerance));
    k.push_back(BoolKeyword("staircase", &SolveOptions::staircase));
    k.push_back(
        IntKeyword("staircase_max_rank", &SolveOptions::staircase_max_rank));
    k.push_back(EnumKeyword("information_fix", &SolveOptions::information_fix));
    k.push_back(
        BoolKeyword("fix_each_component", &SolveOptions::fix_each_component));
    k.push_back(IntKeyword("max_iterations", &SolveOptions::max_iterations));
    k.push_back(IntKeyword("num_threads", &SolveOptions::num_threads));
    k.push_back(IntKeyword("openmp_threads", &SolveOptions::openmp_threads));
    k.push_back(EnumKeyword("trust_region", &SolveOptions::trust_region));
    k.push_back(AutoEnumKeyword("linear_solver", &SolveOptions::linear_solver));
    k.push_back(
        AutoEnumKeyword("sparse_library", &SolveOptions::sparse_library));
    k.push_back(DoubleKeyword("cg_tolerance", &SolveOptions::cg_tolerance));
    k.push_back(
        IntKeyword("max_cg_iterations", &SolveOptions::max_cg_iterations));
    k.push_back(EnumKeyword("preconditioner", &SolveOptions::preconditioner));
    k.push_back(OptionalDoubleKeyword("function_tolerance",
                                      &SolveOptions::function_tolerance));
    k.push_back(
        DoubleKeyword("gradient_tolerance", &SolveOptions::gradient_tolerance));
    k.push_back(DoubleKeyword("parameter_tolerance",
                              &SolveOptions::parameter_tolerance));
    k.push_back(DoubleKeyword("initial_trust_region_radius",
                              &SolveOptions::initial_trust_region_radius));
    k.push_back(DoubleKeyword("max_trust_region_radius",
                              &SolveOptions::max_trust_region_radius));
    k.push_back(CallbackKeyword<ceres::IterationSummary>(
        "on_iteration", &SolveOptions::on_iteration,
        [](const ceres::IterationSummary& it) {
          py::dict d;
          d["iteration"] = it.iteration;
          d["cost"] = it.cost;
          d["cost_change"] = it.cost_change;
          d["gradient_max_norm"] = it.gradient_max_norm;
          d["step_norm"] = it.step_norm;
          d["step_is_successful"] = it.step_is_successful;
          d["trust_region_radius"] = it.trust_region_radius;
          d["linear_solver_iterations"] = it.linear_solver_iterations;
          d["cumulative_seconds"] = it.cumulative_time_in_seconds;
          return d;
        }));
    k.push_back(CallbackKeyword<PhaseProgress>(
        "on_phase", &SolveOptions::on_phase, [](const PhaseProgress& p) {
          py::dict d;
          d["phase"] = p.phase;
          d["finished"] = p.finished;
          d["seconds"] = p.seconds;
          return d;
        }));
    k.push_back(CallbackKeyword<GncStep>(
        "on_gnc_step", &SolveOptions::on_gnc_step, [](const GncStep& s) {
          py::dict d;
          d["iteration"] = s.iteration;
          d["mu"] = s.mu;
          d["inliers"] = s.inliers;
          d["outliers"] = s.outliers;
          d["solves"] = s.solves;
          d["cost"] = s.cost;
          return d;
        }));
    k.push_back(CallbackKeyword<ChordalStageProgress>(
        "on_init_stage", &SolveOptions::on_init_stage,
        [](const ChordalStageProgress& s) {
          py::dict d;
          d["stage"] = std::string(s.stage);
          d["solve"] = s.solve;
          d["used_cg"] = s.used_cg;
          d["cg_iterations"] = s.cg_iterations;
          d["seconds"] = s.seconds;
          return d;
        }));
    return k;
  }();
  return keywords;
}

SolveOptions OptionsOf(const py::dict& keywords, CallbackState* state) {
  SolveOptions options;
  for (const auto& [key, value] : keywords) {
    const std::string name = py::str(key);
    const Keyword* keyword = nullptr;
    for (const Keyword& k : Keywords())
      if (k.name == name) keyword = &k;
    if (keyword == nullptr)
      throw py::type_error("solve() got an unexpected keyword argument '" +
                           name + "'");
    keyword->set(value, &options, state);
  }
  ThrowIfError(ValidateSolveOptions(options));
  return options;
}

// The summary's fields as a Python dict (tables as float64 arrays).
class DictFields : public SummaryFields {
 public:
  py::dict dict;

 private:
  void AddString(std::string_view key, std::string_view value) override {
    dict[py::str(std::string(key))] = py::str(std::string(value));
  }
  void AddNumber(std::string_view key, double value) override {
    dict[py::str(std::string(key))] = py::float_(value);
  }
  void AddInteger(std::string_view key, int value) override {
    dict[py::str(std::string(key))] = py::int_(value);
  }
  void AddBool(std::string_view key, bool value) override {
    dict[py::str(std::string(key))] = py::bool_(value);
  }
  void AddTable(std::string_view key,
                const std::vector<std::vector<double>>& rows,
                int columns_when_empty) override {
    const py::ssize_t columns = rows.empty()
                                    ? columns_when_empty
                                    : static_cast<py::ssize_t>(rows[0].size());
    py::array_t<double> table({static_cast<py::ssize_t>(rows.size()), columns});
    for (size_t r = 0; r < rows.size(); ++r)
      for (py::ssize_t c = 0; c < columns; ++c)
        table.mutable_data()[r * columns + c] = rows[r][c];
    dict[py::str(std::string(key))] = table;
  }
};

// The ground truth: None, a graph of the same dimension, or a g2o path
// (of the same dimension: the tool's message otherwise).
template <typename Group>
std::optional<BasicPoseGraph<Group>> TruthOf(const py::object& truth) {
  using Graph = BasicPoseGraph<Group>;
  if (truth.is_none()) return std::nullopt;
  if (py::isinstance<Graph>(truth)) return truth.cast<Graph>();
  if (py::isinstance<PoseGraph>(truth) || py::isinstance<PoseGraph2D>(truth))
    throw py::type_error(
        std::string("solve(): ground_truth must be a ") +
        GraphArrays<Group>::kClassName + " like the graph (got " +
        std::string(py::str(py::type::of(truth).attr("__name__"))) + ")");
  const std::string path = PathOf(truth, "solve()", "ground_truth");
  AnyPoseGraph any;
  ThrowIfError(ReadAnyG2o(path, &any));
  if (any.dimension != Group::kDimension)
    ThrowIfError(InvalidInputError(
        path + ": a " + (any.dimension == 2 ? "planar" : "3-D") +
        " graph, but the input is " +
        (Group::kDimension == 2 ? "planar" : "3-D")));
  if constexpr (Group::kDimension == 2) {
    return any.graph2d;
  } else {
    return any.graph3d;
  }
}

template <typename Group>
py::tuple SolveFromPython(const BasicPoseGraph<Group>& graph,
                          const py::dict& keywords,
                          const py::object& ground_truth) {
  CallbackState state;
  BasicSolveToolRun<Group> run;
  run.options = OptionsFor(graph, OptionsOf(keywords, &state));
  const std::optional<BasicPoseGraph<Group>> truth =
      TruthOf<Group>(ground_truth);
  run.dataset = graph.source();
  run.graph = &graph;
  run.heap = "python";
  run.options.cancel = &state.cancel;
  Status status;
  bool sigint = false;            // Ctrl-C, even after the solver's last check
  double solve_call_seconds = 0;  // the C++ Solve() call, for benchmarks
  {
    InterruptScope interrupts(&state.cancel);
    {
      py::gil_scoped_release release;
      const auto start = std::chrono::steady_clock::now();
      status = SolveGraph(graph, run.options, &run.report);
      solve_call_seconds = std::chrono::duration<double>(
                               std::chrono::steady_clock::now() - start)
                               .count();
    }
    sigint = interrupts.interrupted();
  }
  run.options.cancel = nullptr;
  if (state.error) throw std::move(*state.error);
  ThrowIfError(status);
  if (truth) {
    TrajectoryErrors errors;
    ThrowIfError(
        CompareToGroundTruth(graph.WithPoses(run.report.poses), *truth, &errors)
            .WithPrefix("ground truth: "));
    run.errors = errors;
    if (run.options.robust != Robust::kNone)
      run.classification =
          ClassifyOutliers(graph, run.report.outlier_edges, *truth);
  }
  DictFields fields;
  AddSummaryFields(run, &fields);
  // What the JSON summary has no room for (its "poses" is their number).
  py::dict arrays;
  arrays["poses"] = GraphArrays<Group>::Poses(run.report.poses);
  arrays["initial_poses"] = GraphArrays<Group>::Poses(run.report.initial_poses);
  arrays["edge_weights"] = py::array_t<double>(
      static_cast<py::ssize_t>(run.report.edge_weights.size()),
      run.report.edge_weights.data());
  py::array_t<int64_t> indices(
      static_cast<py::ssize_t>(run.report.outlier_edges.size()));
  for (size_t k = 0; k < run.report.outlier_edges.size(); ++k)
    indices.mutable_data()[k] = run.report.outlier_edges[k];
  arrays["outlier_edge_indices"] = indices;
  arrays["message"] = run.report.message;
  arrays["ctrl_c"] = sigint;
  arrays["solve_call_seconds"] = solve_call_seconds;
  return py::make_tuple(fields.dict, arrays);
}

py::dict ErrorsDict(const TrajectoryErrors& errors) {
  py::dict d;
  d["ate_rmse_m"] = errors.ate_rmse_m;
  d["rotation_rmse_deg"] = errors.rotation_rmse_deg;
  d["rpe_rmse_m"] = errors.rpe_rmse_m;
  d["matched"] = errors.matched;
  return d;
}

template <typename Group>
void BindSolveFor(py::module_& m) {
  using Graph = BasicPoseGraph<Group>;
  m.def("_solve", &SolveFromPython<Group>, py::arg("graph"), py::arg("options"),
        py::arg("ground_truth") = py::none());
  m.def(
      "g2o_chi2",
      [](const Graph& graph, const py::object& poses) {
        return G2oChi2(graph, poses.is_none()
                                  ? graph.poses()
                                  : PosesForGraph(graph, poses, "g2o_chi2"));
      },
      py::arg("graph"), py::arg("poses") = py::none(),
      "g2o's chi2, sum of e^T Omega e (EdgeSE3 / EdgeSE2 error), at `poses` "
      "(N, P) or the graph's own.");
  m.def(
      "chordal_objective",
      [](const Graph& graph, const py::object& poses) {
        return ChordalObjective(
            graph, poses.is_none()
                       ? graph.poses()
                       : PosesForGraph(graph, poses, "chordal_objective"));
      },
      py::arg("graph"), py::arg("poses") = py::none(),
      "The SE-Sync objective sum kappa |R_j - R_i R_ij|_F^2 + tau |t_j - t_i - "
      "R_i t_ij|^2 (no 1/2), at `poses` (N, P) or the graph's own.");
  m.def(
      "trajectory_errors",
      [](const Graph& estimate, const Graph& truth) {
        TrajectoryErrors errors;
        ThrowIfError(CompareToGroundTruth(estimate, truth, &errors));
        return ErrorsDict(errors);
      },
      py::arg("estimate"), py::arg("truth"),
      "ATE (after the best rigid alignment), rotation RMSE and RPE against a "
      "ground truth, vertices matched by id: a dict with the summary's names "
      "ate_rmse_m, rotation_rmse_deg, rpe_rmse_m, matched.");
}

}  // namespace

void BindSolve(py::module_& m) {
  BindSolveFor<SE3d>(m);
  BindSolveFor<SE2d>(m);
  m.def(
      "_solve_option_defaults",
      [] {
        py::dict d;
        for (const Keyword& k : Keywords())
          d[py::str(k.name)] = k.default_value();
        return d;
      },
      "solve()'s keywords and their defaults, in order.");
}

}  // namespace python
}  // namespace liegraph
