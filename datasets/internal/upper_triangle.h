// The 21 upper-triangular entries of a 6×6 information matrix, row by row
// ((0,0) (0,1) … (0,5) (1,1) … (5,5)), as EDGE_SE3:QUAT lines store them.
#ifndef LIEGRAPH_DATASETS_INTERNAL_UPPER_TRIANGLE_H_
#define LIEGRAPH_DATASETS_INTERNAL_UPPER_TRIANGLE_H_

#include <array>

#include "liegraph/core/pose_graph.h"

namespace liegraph {

constexpr int kUpperTriangleSize = 21;

// The symmetric matrix with upper triangle `upper`.
Matrix6d InformationFromUpperTriangle(
    const std::array<double, kUpperTriangleSize>& upper);

// The upper triangle of `information` (the lower one is ignored).
std::array<double, kUpperTriangleSize> UpperTriangle(
    const Matrix6d& information);

}  // namespace liegraph

#endif  // LIEGRAPH_DATASETS_INTERNAL_UPPER_TRIANGLE_H_
