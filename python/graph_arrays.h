// How a graph's poses look in numpy, per group: SE3d as [tx ty tz qx qy qz
// qw] rows (7), SE2d as [x y theta] rows (3).
#ifndef LIEGRAPH_PYTHON_GRAPH_ARRAYS_H_
#define LIEGRAPH_PYTHON_GRAPH_ARRAYS_H_

#include <pybind11/numpy.h>

#include <vector>

#include "liegraph/core/pose_graph.h"

namespace liegraph {
namespace python {

template <typename Group>
struct GraphArrays;

template <typename Group>
struct PoseRows {
  // The poses as an (N, kPoseSize) array.
  static pybind11::array_t<double> Poses(const std::vector<Group>& poses) {
    constexpr int kSize = GraphArrays<Group>::kPoseSize;
    pybind11::array_t<double> rows(
        {static_cast<pybind11::ssize_t>(poses.size()),
         static_cast<pybind11::ssize_t>(kSize)});
    double* out = rows.mutable_data();
    for (size_t k = 0; k < poses.size(); ++k) poses[k].ToArray(out + k * kSize);
    return rows;
  }
  static Group PoseOf(const double* row) { return Group::FromArray(row); }
};

template <>
struct GraphArrays<SE3d> : PoseRows<SE3d> {
  static constexpr int kPoseSize = 7;
  static constexpr const char* kClassName = "PoseGraph";
  static constexpr const char* kPosesDoc =
      "Vertex poses (N, 7): [tx ty tz qx qy qz qw], T_world_vertex.";
};

template <>
struct GraphArrays<SE2d> : PoseRows<SE2d> {
  static constexpr int kPoseSize = 3;
  static constexpr const char* kClassName = "PoseGraph2D";
  static constexpr const char* kPosesDoc =
      "Vertex poses (N, 3): [x y theta], theta in (-pi, pi].";
};

// `poses` (N, P) for `graph`'s vertices, checked as a graph's poses are
// (shape, the reader's quaternion rules, finite); errors name `function`.
template <typename Group>
std::vector<Group> PosesForGraph(const BasicPoseGraph<Group>& graph,
                                 const pybind11::object& poses,
                                 const char* function);

}  // namespace python
}  // namespace liegraph

#endif  // LIEGRAPH_PYTHON_GRAPH_ARRAYS_H_
