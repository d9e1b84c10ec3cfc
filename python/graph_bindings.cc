// liegraph.PoseGraph and PoseGraph2D (vertices and edges as numpy arrays, a
// graph built from arrays), g2o and TUM files, and generated graphs.
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "liegraph/core/pose_graph_builder.h"
#include "liegraph/datasets/g2o.h"
#include "liegraph/datasets/generate.h"
#include "liegraph/python/bindings.h"
#include "liegraph/python/graph_arrays.h"

namespace liegraph {
namespace python {
namespace {

// Reads `object` as int64 ids of shape `shape` (a TypeError unless it holds
// integers; a ValueError for another shape).
py::array_t<int64_t> ReadIds(py::handle object, const char* function,
                             const char* argument,
                             const std::vector<py::ssize_t>& shape) {
  py::array array = py::array::ensure(object);
  if (!array || (array.dtype().kind() != 'i' && array.dtype().kind() != 'u' &&
                 !(array.size() == 0 && array.dtype().kind() == 'f'))) {
    PyErr_Clear();
    throw py::type_error(std::string(function) + ": " + argument +
                         " must be an array of integer ids");
  }
  if (array.dtype().kind() == 'u' && array.size() > 0) {
    const py::object largest = array.attr("max")();
    if (largest.cast<uint64_t>() >
        static_cast<uint64_t>(std::numeric_limits<int64_t>::max()))
      throw py::value_error(std::string(function) + ": " + argument +
                            " holds an id above 2^63 - 1");
  }
  py::array_t<int64_t> ids =
      py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(
          array);
  if (ids.size() == 0 && ids.ndim() == 1 && shape.size() == 2)  // [] for none
    return py::array_t<int64_t>(std::vector<py::ssize_t>{0, shape[1]});
  bool matches = ids.ndim() == static_cast<py::ssize_t>(shape.size());
  for (size_t k = 0; matches && k < shape.size(); ++k)
    matches = shape[k] < 0 || ids.shape(k) == shape[k];
  if (!matches) {
    std::vector<py::ssize_t> got(ids.shape(), ids.shape() + ids.ndim());
    std::vector<py::ssize_t> item(shape.begin() + 1, shape.end());
    throw py::value_error(std::string(function) + ": " + argument +
                          " must have shape " + ShapeText(item, true) +
                          " (got " + ShapeText(got, false) + ")");
  }
  return ids;
}

// Rows of `array` (an (N, *item) float array), checked to number `count`.
py::array_t<double> ReadRows(py::handle object, const char* function,
                             const char* argument,
                             const std::vector<py::ssize_t>& item,
                             py::ssize_t count) {
  py::array_t<double> array = ReadDoubles(object, function, argument);
  if (array.size() == 0 && array.ndim() == 1 && count == 0) {  // [] for none
    std::vector<py::ssize_t> shape = item;
    shape.insert(shape.begin(), 0);
    return py::array_t<double>(shape);
  }
  bool single = false;
  const py::ssize_t n =
      CheckItemShape(array, item, function, argument, &single);
  if (single || n != count) {
    std::vector<py::ssize_t> got(array.shape(), array.shape() + array.ndim());
    std::ostringstream message;
    message << function << ": " << argument << " must have " << count
            << " rows of shape " << ShapeText(item, false) << " (got shape "
            << ShapeText(got, false) << ")";
    throw py::value_error(message.str());
  }
  return array;
}

// The reader's rules for the rows of `rows` (poses or measurements): a
// quaternion of norm below 1e-12 is an error, one whose norm is not 1
// (to 1e-6) is normalised with a warning. Angles need nothing.
template <typename Group>
void CheckRows(const py::array_t<double>& rows, const char* argument,
               const char* function) {
  if constexpr (GraphArrays<Group>::kPoseSize == 7) {
    const py::ssize_t n = rows.size() / 7;
    py::ssize_t off_unit = 0, first = -1;
    for (py::ssize_t k = 0; k < n; ++k) {
      const double norm =
          Eigen::Map<const Eigen::Vector4d>(rows.data() + 7 * k + 3).norm();
      if (!(norm >= 1e-12) && std::isfinite(norm))
        ThrowIfError(InvalidInputError(
            std::string(function) + ": " + argument + "[" + std::to_string(k) +
            "]: quaternion norm " + std::to_string(norm) + " is below 1e-12"));
      if (std::abs(norm - 1.0) > 1e-6 && off_unit++ == 0) first = k;
    }
    if (off_unit > 0) {
      const std::string warning =
          std::string(function) + ": " + std::to_string(off_unit) + " of " +
          argument + "' quaternions (the first " + argument + "[" +
          std::to_string(first) + "]) have a norm other than 1; normalised";
      if (PyErr_WarnEx(PyExc_UserWarning, warning.c_str(), 1) != 0)
        throw py::error_already_set();
    }
  } else {
    (void)rows;
    (void)argument;
    (void)function;
  }
}

}  // namespace

template <typename Group>
std::vector<Group> PosesForGraph(const BasicPoseGraph<Group>& graph,
                                 const py::object& poses,
                                 const char* function) {
  constexpr int kPose = GraphArrays<Group>::kPoseSize;
  const py::array_t<double> rows =
      ReadRows(poses, function, "poses", {kPose}, graph.num_vertices());
  CheckRows<Group>(rows, "poses", function);
  std::vector<Group> list;
  list.reserve(graph.num_vertices());
  for (int k = 0; k < graph.num_vertices(); ++k) {
    list.push_back(GraphArrays<Group>::PoseOf(rows.data() + k * kPose));
    if (!list.back().IsFinite())
      throw py::value_error(std::string(function) + ": pose " +
                            std::to_string(k) + " is not finite");
  }
  return list;
}
template std::vector<SE3d> PosesForGraph(const PoseGraph&, const py::object&,
                                         const char*);
template std::vector<SE2d> PosesForGraph(const PoseGraph2D&, const py::object&,
                                         const char*);

namespace {

template <typename Group>
BasicPoseGraph<Group> GraphFromArrays(
    const py::object& poses, const py::object& edges,
    const py::object& measurements, const py::object& information,
    const py::object& ids, const py::object& fixed, const std::string& source) {
  constexpr int kPose = GraphArrays<Group>::kPoseSize;
  constexpr int kDof = Group::kDof;
  const char* function = GraphArrays<Group>::kClassName;
  const py::array_t<double> pose_rows = ReadDoubles(poses, function, "poses");
  bool single = false;
  const py::ssize_t n =
      pose_rows.size() == 0 && pose_rows.ndim() == 1  // [] for none
          ? 0
          : CheckItemShape(pose_rows, {kPose}, function, "poses", &single);
  if (single)
    throw py::value_error(std::string(function) +
                          ": poses must have shape (N, " +
                          std::to_string(kPose) + ")");
  py::array_t<int64_t> vertex_ids = ids.is_none()
                                        ? py::array_t<int64_t>(n)
                                        : ReadIds(ids, function, "ids", {n});
  if (ids.is_none())
    for (py::ssize_t k = 0; k < n; ++k) vertex_ids.mutable_data()[k] = k;
  const py::array_t<int64_t> ends = ReadIds(edges, function, "edges", {-1, 2});
  const py::ssize_t m = ends.shape(0);
  const py::array_t<double> z =
      ReadRows(measurements, function, "measurements", {kPose}, m);
  py::array_t<double> omega;
  if (!information.is_none())
    omega = ReadRows(information, function, "information", {kDof, kDof}, m);
  CheckRows<Group>(pose_rows, "poses", function);
  CheckRows<Group>(z, "measurements", function);
  BasicPoseGraphBuilder<Group> builder(source.empty() ? "arrays" : source);
  builder.Reserve(n, m);
  for (py::ssize_t k = 0; k < n; ++k)
    builder.AddVertex(vertex_ids.data()[k],
                      GraphArrays<Group>::PoseOf(pose_rows.data() + k * kPose));
  for (py::ssize_t e = 0; e < m; ++e) {
    InformationOf<Group> info = InformationOf<Group>::Identity();
    if (!information.is_none())
      info =
          Eigen::Map<const InformationOf<Group>>(omega.data() + e * kDof * kDof)
              .transpose();
    builder.AddEdge(ends.data()[2 * e], ends.data()[2 * e + 1],
                    GraphArrays<Group>::PoseOf(z.data() + e * kPose), info);
  }
  if (!fixed.is_none()) {
    const py::array_t<int64_t> fixed_ids =
        ReadIds(fixed, function, "fixed", {-1});
    for (py::ssize_t k = 0; k < fixed_ids.size(); ++k)
      builder.Fix(fixed_ids.data()[k]);
  }
  BasicPoseGraph<Group> graph;
  ThrowIfError(builder.Build(&graph));
  return graph;
}

template <typename Group>
void BindGraph(py::module_& m, const char* doc) {
  using Graph = BasicPoseGraph<Group>;
  using Arrays = GraphArrays<Group>;
  constexpr int kDof = Group::kDof;
  py::class_<Graph>(m, Arrays::kClassName, doc)
      .def(py::init(&GraphFromArrays<Group>), py::arg("poses"),
           py::arg("edges"), py::arg("measurements"),
           py::arg("information") = py::none(), py::arg("ids") = py::none(),
           py::arg("fixed") = py::none(), py::arg("source") = "",
           "A graph from arrays: poses (N, P), edges (M, 2) of vertex ids, "
           "measurements (M, P), information (M, D, D) (None: identity), ids "
           "(N,) (None: 0 .. N-1), fixed ids. Checked by the reader's rules "
           "(InvalidInputError naming the element; quaternions of norm other "
           "than 1 normalised with a warning); information is symmetrised.")
      .def_property_readonly(
          "dimension", [](const Graph&) { return Group::kDimension; },
          "3, or 2 for a planar graph.")
      .def_property_readonly("source", &Graph::source,
                             "What the graph came from (its file, or the "
                             "generator's options); messages name it.")
      .def_property_readonly("num_vertices", &Graph::num_vertices,
                             "N, the number of vertices.")
      .def_property_readonly("num_edges", &Graph::num_edges,
                             "M, the number of edges.")
      .def_property_readonly(
          "implied_vertices", &Graph::implied_vertices,
          "Vertices made from the edges (files that list only edges).")
      .def_property_readonly(
          "ids",
          [](const Graph& g) {
            py::array_t<int64_t> ids(g.num_vertices());
            for (int k = 0; k < g.num_vertices(); ++k)
              ids.mutable_data()[k] = g.vertices()[k].id;
            return ids;
          },
          "Vertex ids (N,), in vertex order.")
      .def_property_readonly(
          "poses", [](const Graph& g) { return Arrays::Poses(g.poses()); },
          Arrays::kPosesDoc)
      .def_property_readonly(
          "edges",
          [](const Graph& g) {
            py::array_t<int64_t> ends({g.num_edges(), 2});
            for (int e = 0; e < g.num_edges(); ++e) {
              ends.mutable_data()[2 * e] = g.edges()[e].from;
              ends.mutable_data()[2 * e + 1] = g.edges()[e].to;
            }
            return ends;
          },
          "Edge endpoints (M, 2) as vertex ids [from, to].")
      .def_property_readonly(
          "edge_indices",
          [](const Graph& g) {
            py::array_t<int64_t> ends({g.num_edges(), 2});
            for (int e = 0; e < g.num_edges(); ++e) {
              ends.mutable_data()[2 * e] = g.ends(e).from;
              ends.mutable_data()[2 * e + 1] = g.ends(e).to;
            }
            return ends;
          },
          "Edge endpoints (M, 2) as vertex indices (rows of poses).")
      .def_property_readonly(
          "measurements",
          [](const Graph& g) {
            std::vector<Group> z;
            z.reserve(g.num_edges());
            for (const auto& edge : g.edges()) z.push_back(edge.measurement);
            return Arrays::Poses(z);
          },
          "Measurements Z_ij ~ g_i^-1 g_j (M, P), stored like poses.")
      .def_property_readonly(
          "information",
          [](const Graph& g) {
            py::array_t<double> info({g.num_edges(), kDof, kDof});
            for (int e = 0; e < g.num_edges(); ++e)
              Eigen::Map<InformationOf<Group>>{info.mutable_data() +
                                               e* kDof* kDof} =
                  g.edges()[e].information;  // symmetric: order irrelevant
            return info;
          },
          "Information matrices (M, D, D), over g2o's coordinates.")
      .def_property_readonly(
          "edge_lines",
          [](const Graph& g) {
            py::array_t<int64_t> lines(g.num_edges());
            for (int e = 0; e < g.num_edges(); ++e)
              lines.mutable_data()[e] = g.edges()[e].line;
            return lines;
          },
          "The 1-based file line of each edge (0 for edges made in code).")
      .def_property_readonly(
          "fixed",
          [](const Graph& g) {
            py::array_t<int64_t> ids(
                static_cast<py::ssize_t>(g.fixed().size()));
            for (size_t k = 0; k < g.fixed().size(); ++k)
              ids.mutable_data()[k] = g.vertices()[g.fixed()[k]].id;
            return ids;
          },
          "Ids of the vertices held fixed.")
      .def(
          "with_poses",
          [](const Graph& g, const py::object& poses) {
            return g.WithPoses(PosesForGraph(g, poses, "with_poses"));
          },
          py::arg("poses"),
          "The same graph (edges, fixed vertices) with other poses (N, P).")
      .def("__repr__", [](const Graph& g) {
        return std::string(Arrays::kClassName) + "(" +
               std::to_string(g.num_vertices()) + " poses, " +
               std::to_string(g.num_edges()) + " edges, source='" + g.source() +
               "')";
      });
}

// The dimension= argument: 0 for None, else 2 or 3 (checked before any
// reading).
int WantedDimension(const py::object& dimension) {
  if (dimension.is_none()) return 0;
  return static_cast<int>(ReadInteger(dimension, "dimension", 2, 3));
}

// `graph` as the Python object of its dimension (which must be `wanted`
// unless that is 0), after warning about what the reader flagged.
py::object GraphObject(AnyPoseGraph&& graph, const G2oReadReport& report,
                       const std::string& name, int wanted) {
  if (wanted != 0 && wanted != graph.dimension)
    ThrowIfError(InvalidInputError(
        name + ": a " + (graph.dimension == 2 ? "planar" : "3-D") +
        " graph, but dimension=" + std::to_string(wanted) + " asks for " +
        (wanted == 2 ? "planar" : "3-D")));
  for (const std::string& warning : report.warnings)
    if (PyErr_WarnEx(PyExc_UserWarning, warning.c_str(), 1) != 0)
      throw py::error_already_set();
  if (graph.dimension == 2) return py::cast(std::move(graph.graph2d));
  return py::cast(std::move(graph.graph3d));
}

py::object ReadGraph(const py::object& file, const py::object& dimension) {
  const std::string path = PathOf(file, "read_g2o", "path");
  const int wanted = WantedDimension(dimension);
  AnyPoseGraph graph;
  G2oReadReport report;
  Status status;
  {
    CancelFlag cancel{false};
    InterruptScope interrupts(&cancel);
    G2oReadOptions options;
    options.cancel = &cancel;
    py::gil_scoped_release release;
    status = ReadAnyG2o(path, &graph, &report, options);
    if (status.ok() && interrupts.interrupted())
      status = CancelledError("interrupted while reading " + path);
  }
  ThrowIfError(status);
  return GraphObject(std::move(graph), report, path, wanted);
}

py::object ParseGraph(const std::string& text, const std::string& name,
                      const py::object& dimension) {
  const int wanted = WantedDimension(dimension);
  AnyPoseGraph graph;
  G2oReadReport report;
  std::istringstream in(text);
  ThrowIfError(ParseAnyG2o(in, name, &graph, &report));
  return GraphObject(std::move(graph), report, name, wanted);
}

template <typename Graph>
void BindFiles(py::module_& m) {
  m.def(
      "write_g2o",
      [](const Graph& g, const py::object& path) {
        ThrowIfError(WriteG2o(g, PathOf(path, "write_g2o", "path")));
      },
      py::arg("graph"), py::arg("path"),
      "Writes the graph as g2o (every double round-trips), atomically: a "
      "temporary file renamed over path.");
  m.def(
      "write_tum",
      [](const Graph& g, const py::object& path) {
        ThrowIfError(WriteTum(g, PathOf(path, "write_tum", "path")));
      },
      py::arg("graph"), py::arg("path"),
      "Writes the trajectory as TUM lines 'id tx ty tz qx qy qz qw', "
      "atomically.");
  m.def(
      "format_g2o", [](const Graph& g) { return FormatG2o(g); },
      py::arg("graph"), "The g2o text write_g2o writes.");
}

// Per-edge flags as a bool array.
py::array_t<bool> Flags(const std::vector<bool>& flags) {
  py::array_t<bool> out(static_cast<py::ssize_t>(flags.size()));
  for (size_t k = 0; k < flags.size(); ++k) out.mutable_data()[k] = flags[k];
  return out;
}

template <typename Generated>
py::tuple GeneratedTuple(const Generated& generated, bool labels) {
  if (!labels) return py::make_tuple(generated.graph, TrueGraph(generated));
  py::dict flags;
  flags["outlier"] = Flags(generated.edge_is_outlier);
  flags["odometry"] = Flags(generated.edge_is_odometry);
  return py::make_tuple(generated.graph, TrueGraph(generated), flags);
}

py::tuple GenerateGraph(const std::string& shape, int poses, int dimension,
                        int rings, int per_ring, uint64_t seed,
                        double rotation_sigma, double translation_sigma,
                        double outlier_ratio, bool labels) {
  GenerateOptions options;
  ThrowIfError(ParseOption("shape", shape, &options.shape));
  options.poses = poses;
  options.dimension = dimension;
  options.rings = rings;
  options.per_ring = per_ring;
  options.seed = seed;
  options.rotation_sigma = rotation_sigma;
  options.translation_sigma = translation_sigma;
  options.outlier_ratio = outlier_ratio;
  if (GeneratedDimension(options) == 2) {
    GeneratedGraph2D generated;
    Status status;
    {
      py::gil_scoped_release release;
      status = GeneratePlanar(options, &generated);
    }
    ThrowIfError(status);
    return GeneratedTuple(generated, labels);
  }
  GeneratedGraph generated;
  Status status;
  {
    py::gil_scoped_release release;
    status = Generate(options, &generated);
  }
  ThrowIfError(status);
  return GeneratedTuple(generated, labels);
}

template <typename Graph>
void BindAddOutliers(py::module_& m) {
  m.def(
      "add_outliers",
      [](const Graph& graph, int count, uint64_t seed,
         const std::string& policy, int group_size, int neighborhood,
         double offset_translation, double offset_rotation,
         const py::object& reference) {
        if (count < 0)
          ThrowIfError(
              InvalidArgumentError("add_outliers: count must be >= 0 (got " +
                                   std::to_string(count) + ")"));
        OutlierOptions options;
        options.count = count;
        options.seed = seed;
        if (!ParseName(policy, &options.policy))
          ThrowIfError(InvalidArgumentError(
              "add_outliers: policy must be one of " +
              NameList<OutlierPolicy>() + " (got '" + policy + "')"));
        options.group_size = group_size;
        options.neighborhood = neighborhood;
        options.offset_translation = offset_translation;
        options.offset_rotation = offset_rotation;
        std::vector<typename Graph::Pose> poses;
        if (!reference.is_none())
          poses = PosesForGraph(graph, reference, "add_outliers");
        Graph out;
        std::vector<bool> is_outlier;
        ThrowIfError(AddOutliers(graph, options, poses, &out, &is_outlier));
        return py::make_tuple(out, Flags(is_outlier));
      },
      py::arg("graph"), py::arg("count"), py::arg("seed") = 1, py::kw_only(),
      py::arg("policy") = "random", py::arg("group_size") = 10,
      py::arg("neighborhood") = 20, py::arg("offset_translation") = 3.0,
      py::arg("offset_rotation") = 0.35, py::arg("reference") = py::none(),
      "Wrong loop closures appended, as liegraph_generate --add_outliers "
      "makes them: policy 'random' (random vertices and relative poses), "
      "'local' (vertices at most `neighborhood` ids apart), "
      "'random_grouped' / 'local_grouped' (groups of `group_size` "
      "consecutive closures that agree with each other, closing one stretch "
      "onto another moved by one offset of `offset_translation` m and "
      "`offset_rotation` rad). `reference` (N poses, default the graph's "
      "own) is what the offsets are from, e.g. a clean solve. The "
      "information is a typical edge's. Returns (graph, is_outlier per "
      "edge).");
  m.def(
      "scale_information",
      [](const Graph& graph, double factor) {
        Graph out;
        ThrowIfError(ScaleInformation(graph, factor, &out));
        return out;
      },
      py::arg("graph"), py::arg("factor"),
      "The graph with every edge's information multiplied by `factor` (> 0): "
      "noise misstated by sqrt(factor) in sigma (liegraph_generate "
      "--information_scale).");
}

}  // namespace

void BindGraphs(py::module_& m) {
  BindGraph<SE3d>(
      m,
      "A 3-D pose graph: vertices with poses [tx ty tz qx qy qz qw] "
      "(T_world_vertex) and edges i -> j measuring Z_ij ~ g_i^-1 "
      "g_j with a 6x6 information over g2o's [t; vec(q)]. "
      "Immutable; arrays are copies.");
  BindGraph<SE2d>(m,
                  "A planar pose graph: poses [x y theta], edges with a 3x3 "
                  "information over g2o's [x y theta]. Immutable; arrays are "
                  "copies.");
  m.def("read_g2o", &ReadGraph, py::arg("path"),
        py::arg("dimension") = py::none(),
        "Reads a g2o file (VERTEX_SE3:QUAT/EDGE_SE3:QUAT or VERTEX_SE2/"
        "EDGE_SE2, FIX; edge-only files too) as PoseGraph or PoseGraph2D; "
        "dimension=2 or 3 requires that dimension. Errors are "
        "InvalidInputError('file:line: reason'); the reader's warnings are "
        "UserWarnings. Ctrl-C stops it (KeyboardInterrupt).");
  m.def("parse_g2o", &ParseGraph, py::arg("text"), py::arg("name") = "<string>",
        py::arg("dimension") = py::none(),
        "read_g2o on text; messages name it `name`.");
  BindFiles<PoseGraph>(m);
  BindFiles<PoseGraph2D>(m);
  BindAddOutliers<PoseGraph>(m);
  BindAddOutliers<PoseGraph2D>(m);
  const GenerateOptions defaults;
  m.def("generate", &GenerateGraph,
        py::arg("shape") = std::string(NameOf(defaults.shape)),
        py::arg("poses") = defaults.poses,
        py::arg("dimension") = defaults.dimension,
        py::arg("rings") = defaults.rings,
        py::arg("per_ring") = defaults.per_ring,
        py::arg("seed") = defaults.seed,
        py::arg("rotation_sigma") = defaults.rotation_sigma,
        py::arg("translation_sigma") = defaults.translation_sigma,
        py::arg("outlier_ratio") = defaults.outlier_ratio,
        py::arg("labels") = false,
        "A synthetic graph and its ground truth, as liegraph_generate makes "
        "them (same options, same seed, same graph): returns (graph, truth), "
        "truth with the true poses and only the true edges; labels=True adds "
        "a dict of per-edge bool arrays 'outlier' and 'odometry'.");
}

}  // namespace python
}  // namespace liegraph
