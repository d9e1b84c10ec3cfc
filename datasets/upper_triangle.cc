// Packing of the 6×6 information matrix of EDGE_SE3:QUAT lines.
#include "liegraph/datasets/internal/upper_triangle.h"

namespace liegraph {

Matrix6d InformationFromUpperTriangle(
    const std::array<double, kUpperTriangleSize>& upper) {
  Matrix6d information;
  int k = 0;
  for (int row = 0; row < 6; ++row) {
    for (int col = row; col < 6; ++col) {
      information(row, col) = upper[k];
      information(col, row) = upper[k];
      ++k;
    }
  }
  return information;
}

std::array<double, kUpperTriangleSize> UpperTriangle(
    const Matrix6d& information) {
  std::array<double, kUpperTriangleSize> upper{};
  int k = 0;
  for (int row = 0; row < 6; ++row)
    for (int col = row; col < 6; ++col) upper[k++] = information(row, col);
  return upper;
}

}  // namespace liegraph
