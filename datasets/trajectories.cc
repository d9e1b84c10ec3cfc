// The geometry and loop-closure patterns of the synthetic shapes.
#include "liegraph/datasets/internal/trajectories.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace liegraph {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The pose at `position` whose x axis is `heading` and whose z axis is as
// close to `up` as possible (another axis is used when they are parallel).
SE3d PoseFromHeading(const Eigen::Vector3d& position,
                     const Eigen::Vector3d& heading,
                     const Eigen::Vector3d& up) {
  const Eigen::Vector3d x = heading.normalized();
  Eigen::Vector3d z = up - up.dot(x) * x;
  if (z.norm() < 1e-6) {
    const Eigen::Vector3d other = std::abs(x.x()) < 0.9
                                      ? Eigen::Vector3d::UnitX()
                                      : Eigen::Vector3d::UnitY();
    z = other - other.dot(x) * x;
  }
  z.normalize();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return SE3d(R, position);
}

int CeilDiv(int a, int b) { return (a + b - 1) / b; }

}  // namespace

Trajectory SphereTrajectory(int poses, int per_ring) {
  Trajectory out;
  const int rings = CeilDiv(poses, per_ring);
  const double radius = std::max(1.0, per_ring / (2.0 * kPi));
  for (int k = 0; k < poses; ++k) {
    const int ring = k / per_ring;
    const double polar = kPi * (ring + 1) / (rings + 1);
    const double longitude = 2.0 * kPi * (k % per_ring) / per_ring;
    const Eigen::Vector3d normal(std::sin(polar) * std::cos(longitude),
                                 std::sin(polar) * std::sin(longitude),
                                 std::cos(polar));
    const Eigen::Vector3d heading(-std::sin(longitude), std::cos(longitude),
                                  0.0);
    out.poses.push_back(PoseFromHeading(radius * normal, heading, normal));
    if (k >= per_ring) out.loop_closures.emplace_back(k - per_ring, k);
  }
  return out;
}

Trajectory TorusTrajectory(int poses, int per_ring) {
  Trajectory out;
  const int rings = CeilDiv(poses, per_ring);
  const double tube = std::max(1.0, per_ring / (2.0 * kPi));
  const double major = 3.0 * tube;
  const bool closed = rings >= 3 && poses == rings * per_ring;
  for (int k = 0; k < poses; ++k) {
    const double u = 2.0 * kPi * (k / per_ring) / rings;
    const double v = 2.0 * kPi * (k % per_ring) / per_ring;
    const Eigen::Vector3d center(major * std::cos(u), major * std::sin(u), 0.0);
    const Eigen::Vector3d normal(std::cos(v) * std::cos(u),
                                 std::cos(v) * std::sin(u), std::sin(v));
    const Eigen::Vector3d heading(-std::sin(v) * std::cos(u),
                                  -std::sin(v) * std::sin(u), std::cos(v));
    out.poses.push_back(
        PoseFromHeading(center + tube * normal, heading, normal));
    // Closing the torus: the last ring meets the first (ring 0 comes first,
    // as j < k).
    if (closed && k >= (rings - 1) * per_ring)
      out.loop_closures.emplace_back(k % per_ring, k);
    if (k >= per_ring) out.loop_closures.emplace_back(k - per_ring, k);
  }
  return out;
}

Trajectory GridTrajectory(int poses) {
  int side = 1;
  while (static_cast<int64_t>(side) * side * side < poses) ++side;
  // Snake order: layers along z, rows along y reversed on odd layers, and x
  // reversed on odd rows (counted over all layers) so each step is 1 m.
  std::vector<Eigen::Vector3i> cells(poses);
  std::vector<int> index_of_cell(static_cast<size_t>(side) * side * side, -1);
  auto cell_index = [side](const Eigen::Vector3i& c) {
    return (static_cast<size_t>(c.z()) * side + c.y()) * side + c.x();
  };
  for (int k = 0; k < poses; ++k) {
    const int layer = k / (side * side);
    const int in_layer = k % (side * side);
    const int row = in_layer / side;
    const int column = in_layer % side;
    const int global_row = layer * side + row;
    const int x = global_row % 2 == 1 ? side - 1 - column : column;
    const int y = layer % 2 == 1 ? side - 1 - row : row;
    cells[k] = Eigen::Vector3i(x, y, layer);
    index_of_cell[cell_index(cells[k])] = k;
  }
  Trajectory out;
  const std::array<Eigen::Vector3i, 6> offsets = {
      Eigen::Vector3i(1, 0, 0), Eigen::Vector3i(-1, 0, 0),
      Eigen::Vector3i(0, 1, 0), Eigen::Vector3i(0, -1, 0),
      Eigen::Vector3i(0, 0, 1), Eigen::Vector3i(0, 0, -1)};
  for (int k = 0; k < poses; ++k) {
    const Eigen::Vector3d position = cells[k].cast<double>();
    const Eigen::Vector3d heading =
        k + 1 < poses
            ? Eigen::Vector3d((cells[k + 1] - cells[k]).cast<double>())
            : Eigen::Vector3d((cells[k] - cells[k - 1]).cast<double>());
    out.poses.push_back(
        PoseFromHeading(position, heading, Eigen::Vector3d::UnitZ()));
    std::vector<int> earlier;
    for (const Eigen::Vector3i& offset : offsets) {
      const Eigen::Vector3i n = cells[k] + offset;
      if ((n.array() < 0).any() || (n.array() >= side).any()) continue;
      const int j = index_of_cell[cell_index(n)];
      if (j >= 0 && j < k - 1) earlier.push_back(j);
    }
    std::sort(earlier.begin(), earlier.end());
    for (const int j : earlier) out.loop_closures.emplace_back(j, k);
  }
  return out;
}

Trajectory CorridorTrajectory(int poses, int per_pass) {
  constexpr double kLaneWidth = 0.5;
  Trajectory out;
  for (int k = 0; k < poses; ++k) {
    const int pass = k / per_pass;
    const int step = k % per_pass;
    const bool forward = pass % 2 == 0;
    const Eigen::Vector3d position(forward ? step : per_pass - 1 - step,
                                   kLaneWidth * (pass % 2), 0.0);
    const Eigen::Vector3d heading(forward ? 1.0 : -1.0, 0.0, 0.0);
    out.poses.push_back(
        PoseFromHeading(position, heading, Eigen::Vector3d::UnitZ()));
    // Same place on the previous pass (walked the other way).
    if (pass > 0) {
      const int j = (pass - 1) * per_pass + (per_pass - 1 - step);
      if (j < k - 1) out.loop_closures.emplace_back(j, k);
    }
  }
  return out;
}

namespace {

constexpr double kClosureRadius = 1.5;

// Positions hashed into cubes of side kClosureRadius: the earlier poses
// within that radius of a point are in its cube or the 26 around it.
class PositionHash {
 public:
  void Add(const Eigen::Vector3d& position, int index) {
    cells_[Key(Cell(position))].push_back(index);
  }
  // (distance, index) of the added positions nearer than kClosureRadius,
  // nearest first (ties by index).
  std::vector<std::pair<double, int>> Near(
      const Eigen::Vector3d& position,
      const std::vector<Eigen::Vector3d>& positions) const {
    std::vector<std::pair<double, int>> near;
    const Eigen::Matrix<int64_t, 3, 1> cell = Cell(position);
    for (int64_t dx = -1; dx <= 1; ++dx)
      for (int64_t dy = -1; dy <= 1; ++dy)
        for (int64_t dz = -1; dz <= 1; ++dz) {
          const auto found =
              cells_.find(Key(cell + Eigen::Matrix<int64_t, 3, 1>(dx, dy, dz)));
          if (found == cells_.end()) continue;
          for (const int j : found->second) {
            const double distance = (positions[j] - position).norm();
            if (distance < kClosureRadius) near.emplace_back(distance, j);
          }
        }
    std::sort(near.begin(), near.end());
    return near;
  }

 private:
  static Eigen::Matrix<int64_t, 3, 1> Cell(const Eigen::Vector3d& p) {
    return Eigen::Matrix<int64_t, 3, 1>(
        static_cast<int64_t>(std::floor(p.x() / kClosureRadius)),
        static_cast<int64_t>(std::floor(p.y() / kClosureRadius)),
        static_cast<int64_t>(std::floor(p.z() / kClosureRadius)));
  }
  static int64_t Key(const Eigen::Matrix<int64_t, 3, 1>& c) {
    constexpr int64_t kOffset = int64_t{1} << 20;
    return ((c.x() + kOffset) << 42) | ((c.y() + kOffset) << 21) |
           (c.z() + kOffset);
  }
  std::unordered_map<int64_t, std::vector<int>> cells_;
};

Eigen::Vector3d Heading(double yaw, double pitch) {
  return Eigen::Vector3d(std::cos(pitch) * std::cos(yaw),
                         std::cos(pitch) * std::sin(yaw), std::sin(pitch));
}

}  // namespace

Trajectory RandomWalkTrajectory(int poses, Random* random) {
  constexpr double kStep = 1.0;
  constexpr int kMinimumGap = 10;
  constexpr int kMaxClosuresPerPose = 2;
  constexpr double kMaxPitch = 0.5;
  const double half_side = std::max(3.0, 1.2 * std::cbrt(double(poses)));

  PositionHash hash;
  std::vector<Eigen::Vector3d> positions;
  Trajectory out;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  double pitch = 0.0;
  for (int k = 0; k < poses; ++k) {
    Eigen::Vector3d heading = Heading(yaw, pitch);
    if (k > 0) {
      const double turn = random->Gaussian();
      const double climb = random->Gaussian();
      yaw += 0.35 * turn;
      pitch = std::clamp(pitch + 0.1 * climb, -kMaxPitch, kMaxPitch);
      // Bounce off the walls of the box.
      const Eigen::Vector3d next = position + kStep * Heading(yaw, pitch);
      if (std::abs(next.x()) > half_side) yaw = kPi - yaw;
      if (std::abs(next.y()) > half_side) yaw = -yaw;
      if (std::abs(next.z()) > half_side) pitch = -pitch;
      heading = Heading(yaw, pitch);
      position += kStep * heading;
    }
    positions.push_back(position);
    out.poses.push_back(
        PoseFromHeading(position, heading, Eigen::Vector3d::UnitZ()));
    if (k >= kMinimumGap) hash.Add(positions[k - kMinimumGap], k - kMinimumGap);
    // Loop closures to the nearest earlier poses within the radius.
    const std::vector<std::pair<double, int>> near =
        hash.Near(position, positions);
    std::vector<int> chosen;
    for (size_t c = 0; c < near.size() && c < kMaxClosuresPerPose; ++c)
      chosen.push_back(near[c].second);
    std::sort(chosen.begin(), chosen.end());
    for (const int j : chosen) out.loop_closures.emplace_back(j, k);
  }
  return out;
}

namespace {

constexpr int kClosureMinimumGap = 10;
constexpr int kClosuresPerPlace = 2;

// Integer lattice positions walked in 1 m steps: the poses (heading = the
// direction of the next step; the last keeps the previous one) and the
// closures to the latest earlier visits of the same position.
class LatticeWalk {
 public:
  explicit LatticeWalk(int poses) : poses_(poses) {}
  bool Full() const { return static_cast<int>(cells_.size()) >= poses_; }
  // Walks from the current position to (x, y) along x, then along y.
  void WalkTo(int64_t x, int64_t y) {
    if (cells_.empty()) {
      cells_.push_back({x, y});
      return;
    }
    while (!Full()) {
      const auto [cx, cy] = cells_.back();
      if (cx != x) {
        cells_.push_back({cx + (x > cx ? 1 : -1), cy});
      } else if (cy != y) {
        cells_.push_back({cx, cy + (y > cy ? 1 : -1)});
      } else {
        return;
      }
    }
  }
  void Step(int dx, int dy) {
    if (Full()) return;
    const auto [cx, cy] = cells_.back();
    cells_.push_back({cx + dx, cy + dy});
  }
  const std::array<int64_t, 2>& position() const { return cells_.back(); }

  Trajectory Finish() const {
    Trajectory out;
    const int n = static_cast<int>(cells_.size());
    std::unordered_map<int64_t, std::vector<int>> visits;
    Eigen::Vector3d heading = Eigen::Vector3d::UnitX();
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d here(static_cast<double>(cells_[k][0]),
                                 static_cast<double>(cells_[k][1]), 0.0);
      if (k + 1 < n) {
        const Eigen::Vector3d next(static_cast<double>(cells_[k + 1][0]),
                                   static_cast<double>(cells_[k + 1][1]), 0.0);
        heading = next - here;
      }
      out.poses.push_back(
          PoseFromHeading(here, heading, Eigen::Vector3d::UnitZ()));
      std::vector<int>& earlier =
          visits[cells_[k][0] * 4'000'000'000LL + cells_[k][1]];
      int added = 0;
      for (auto it = earlier.rbegin();
           it != earlier.rend() && added < kClosuresPerPlace; ++it) {
        if (*it > k - kClosureMinimumGap) continue;
        out.loop_closures.emplace_back(*it, k);
        ++added;
      }
      earlier.push_back(k);
    }
    std::sort(out.loop_closures.begin(), out.loop_closures.end(),
              [](const auto& a, const auto& b) {
                return a.second != b.second ? a.second < b.second
                                            : a.first < b.first;
              });
    return out;
  }

 private:
  int poses_;
  std::vector<std::array<int64_t, 2>> cells_;
};

}  // namespace

Trajectory ManhattanTrajectory(int poses, Random* random) {
  constexpr int kStreet = 8;
  const int64_t blocks = std::max<int64_t>(
      2, std::llround(1.3 * std::sqrt(static_cast<double>(poses)) / kStreet));
  const int64_t side = blocks * kStreet;
  LatticeWalk walk(poses);
  walk.WalkTo(0, 0);
  int dx = 1, dy = 0;
  while (!walk.Full()) {
    const auto [x, y] = walk.position();
    if (x % kStreet == 0 && y % kStreet == 0) {
      // At a crossing: on (½), left or right (¼ each), never out of the
      // square; turn back only at a dead end.
      const int choices[3][2] = {{dx, dy}, {-dy, dx}, {dy, -dx}};
      const double u = random->Uniform();
      int pick = u < 0.5 ? 0 : (u < 0.75 ? 1 : 2);
      for (int tries = 0; tries < 3; ++tries, pick = (pick + 1) % 3) {
        const int64_t nx = x + kStreet * choices[pick][0];
        const int64_t ny = y + kStreet * choices[pick][1];
        if (nx >= 0 && nx <= side && ny >= 0 && ny <= side) break;
      }
      const int64_t nx = x + kStreet * choices[pick][0];
      const int64_t ny = y + kStreet * choices[pick][1];
      if (nx >= 0 && nx <= side && ny >= 0 && ny <= side) {
        dx = choices[pick][0];
        dy = choices[pick][1];
      } else {
        dx = -dx;
        dy = -dy;
      }
    }
    walk.Step(dx, dy);
  }
  return walk.Finish();
}

Trajectory CityTrajectory(int poses) {
  constexpr int kBlock = 10;
  constexpr int kPerBlock = 4 * kBlock + kBlock;  // around it, then on
  const int64_t blocks =
      std::max<int64_t>(1, (poses + kPerBlock - 1) / kPerBlock);
  const int64_t columns = std::max<int64_t>(
      2, std::llround(std::ceil(std::sqrt(static_cast<double>(blocks)))));
  // The blocks' south-west corners in snake order, row by row.
  std::vector<std::array<int64_t, 2>> order;
  for (int64_t b = 0; b < columns * columns; ++b) {
    const int64_t row = b / columns, column = b % columns;
    order.push_back({kBlock * (row % 2 == 0 ? column : columns - 1 - column),
                     kBlock * row});
  }
  LatticeWalk walk(poses);
  walk.WalkTo(0, 0);
  for (int pass = 0; !walk.Full(); ++pass) {
    for (size_t b = 0; b < order.size() && !walk.Full(); ++b) {
      const auto [x, y] = order[pass % 2 == 0 ? b : order.size() - 1 - b];
      walk.WalkTo(x, y);  // along the shared street
      walk.WalkTo(x + kBlock, y);
      walk.WalkTo(x + kBlock, y + kBlock);
      walk.WalkTo(x, y + kBlock);
      walk.WalkTo(x, y);
    }
  }
  return walk.Finish();
}

}  // namespace liegraph
