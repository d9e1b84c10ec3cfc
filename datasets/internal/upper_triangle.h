// The upper-triangular entries of an N×N information matrix, row by row
// ((0,0) (0,1) … (0,N−1) (1,1) … (N−1,N−1)), as g2o edge lines store them:
// 21 for EDGE_SE3:QUAT's 6×6, 6 for EDGE_SE2's 3×3.
#ifndef LIEGRAPH_DATASETS_INTERNAL_UPPER_TRIANGLE_H_
#define LIEGRAPH_DATASETS_INTERNAL_UPPER_TRIANGLE_H_

#include <Eigen/Core>
#include <array>

namespace liegraph {

template <int N>
inline constexpr int kUpperTriangleSizeOf = N*(N + 1) / 2;
inline constexpr int kUpperTriangleSize = kUpperTriangleSizeOf<6>;

// The symmetric matrix with upper triangle `upper`.
template <int N>
Eigen::Matrix<double, N, N> InformationFromUpperTriangle(
    const std::array<double, kUpperTriangleSizeOf<N>>& upper) {
  Eigen::Matrix<double, N, N> information;
  int k = 0;
  for (int row = 0; row < N; ++row) {
    for (int col = row; col < N; ++col) {
      information(row, col) = upper[k];
      information(col, row) = upper[k];
      ++k;
    }
  }
  return information;
}

// The upper triangle of `information` (the lower one is ignored).
template <int N>
std::array<double, kUpperTriangleSizeOf<N>> UpperTriangle(
    const Eigen::Matrix<double, N, N>& information) {
  std::array<double, kUpperTriangleSizeOf<N>> upper{};
  int k = 0;
  for (int row = 0; row < N; ++row)
    for (int col = row; col < N; ++col) upper[k++] = information(row, col);
  return upper;
}

}  // namespace liegraph

#endif  // LIEGRAPH_DATASETS_INTERNAL_UPPER_TRIANGLE_H_
