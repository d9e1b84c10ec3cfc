// Generate: option checking, the shapes' trajectories (trajectories.h),
// noise, outliers and the odometry initial guess.
#include "liegraph/datasets/generate.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <utility>

#include "liegraph/core/pose_graph_builder.h"
#include "liegraph/datasets/internal/noise.h"
#include "liegraph/datasets/internal/random.h"
#include "liegraph/datasets/internal/trajectories.h"

namespace liegraph {
namespace {

constexpr int kMinimumPoses = 2;
constexpr int64_t kMaximumPoses = 10'000'000;

using internal::kNoiseStream;
using internal::kOutlierStream;
using internal::kShapeStream;
using internal::Noise;
using internal::TrajectoryScale;

struct Layout {
  int poses = 0;
  int per_ring = 0;  // sphere, torus, corridor
};

// The shortest text that reads back as `value` (0.05, not
// 0.050000000000000003).
std::string Number(double value) {
  char buffer[32];
  const std::to_chars_result result =
      std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

bool UsesRings(GeneratorShape shape) {
  return shape == GeneratorShape::kSphere || shape == GeneratorShape::kTorus ||
         shape == GeneratorShape::kCorridor;
}

Status ResolveLayout(const GenerateOptions& options, Layout* layout) {
  if (NameOf(options.shape) == "unknown")
    return InvalidArgumentError("unknown shape");
  if (options.poses < 0 || options.rings < 0 || options.per_ring < 0)
    return InvalidArgumentError("poses, rings and per_ring must be >= 0");
  if (!UsesRings(options.shape)) {
    if (options.rings != 0 || options.per_ring != 0)
      return InvalidArgumentError(
          "rings and per_ring apply only to sphere, torus and corridor");
    const int default_poses = options.shape == GeneratorShape::kManhattan ? 3500
                              : options.shape == GeneratorShape::kCity ? 10000
                                                                       : 1000;
    layout->poses = options.poses > 0 ? options.poses : default_poses;
  } else {
    // sphere 50×50 (sphere2500), torus 100×50 (torus3D), corridor 10×100.
    const bool torus = options.shape == GeneratorShape::kTorus;
    const bool corridor = options.shape == GeneratorShape::kCorridor;
    const int default_rings = torus ? 100 : corridor ? 10 : 50;
    const int default_per_ring = corridor ? 100 : 50;
    const int64_t poses = options.poses;
    const int64_t rings = options.rings;
    int64_t per_ring = options.per_ring;
    if (poses > 0 && rings > 0 && per_ring > 0 && poses != rings * per_ring)
      return InvalidArgumentError("poses (" + std::to_string(poses) +
                                  ") must equal rings x per_ring (" +
                                  std::to_string(rings * per_ring) +
                                  ") when all three are given");
    if (per_ring == 0) {
      if (poses > 0 && rings > 0)
        per_ring = (poses + rings - 1) / rings;
      else if (poses > 0)
        per_ring = std::max<int64_t>(
            3, std::llround(std::sqrt(static_cast<double>(poses))));
      else
        per_ring = default_per_ring;
    }
    const int64_t total =
        poses > 0 ? poses : (rings > 0 ? rings : default_rings) * per_ring;
    const int minimum_per_ring = corridor ? 2 : 3;
    if (per_ring < minimum_per_ring)
      return InvalidArgumentError(
          "per_ring must be >= " + std::to_string(minimum_per_ring) + " for " +
          std::string(NameOf(options.shape)) + " (got " +
          std::to_string(per_ring) + ")");
    if (total > kMaximumPoses)
      return InvalidArgumentError("too many poses: " + std::to_string(total) +
                                  " (at most " + std::to_string(kMaximumPoses) +
                                  ")");
    layout->poses = static_cast<int>(total);
    layout->per_ring = static_cast<int>(per_ring);
  }
  if (layout->poses < kMinimumPoses)
    return InvalidArgumentError("poses must be >= 2 (got " +
                                std::to_string(layout->poses) + ")");
  if (layout->poses > kMaximumPoses)
    return InvalidArgumentError("too many poses: " +
                                std::to_string(layout->poses));
  return Status::Ok();
}

Status CheckNoiseOptions(const GenerateOptions& options) {
  if (!(std::isfinite(options.rotation_sigma) && options.rotation_sigma > 0))
    return InvalidArgumentError("rotation_sigma must be > 0 (got " +
                                Number(options.rotation_sigma) + ")");
  if (!(std::isfinite(options.translation_sigma) &&
        options.translation_sigma > 0))
    return InvalidArgumentError("translation_sigma must be > 0 (got " +
                                Number(options.translation_sigma) + ")");
  if (!(options.outlier_ratio >= 0.0 && options.outlier_ratio <= 1.0))
    return InvalidArgumentError("outlier_ratio must be in [0, 1] (got " +
                                Number(options.outlier_ratio) + ")");
  return Status::Ok();
}

Trajectory MakeTrajectory(const GenerateOptions& options,
                          const Layout& layout) {
  Random random(Random::StreamSeed(options.seed, kShapeStream));
  switch (options.shape) {
    case GeneratorShape::kSphere:
      return SphereTrajectory(layout.poses, layout.per_ring);
    case GeneratorShape::kTorus:
      return TorusTrajectory(layout.poses, layout.per_ring);
    case GeneratorShape::kGrid:
      return GridTrajectory(layout.poses);
    case GeneratorShape::kCorridor:
      return CorridorTrajectory(layout.poses, layout.per_ring);
    case GeneratorShape::kManhattan:
      return ManhattanTrajectory(layout.poses, &random);
    case GeneratorShape::kCity:
      return CityTrajectory(layout.poses);
    case GeneratorShape::kRandom:
      break;
  }
  return RandomWalkTrajectory(layout.poses, &random);
}

std::string Description(const GenerateOptions& options, const Layout& layout) {
  std::ostringstream text;
  text << "liegraph::Generate shape=" << NameOf(options.shape)
       << (GeneratedDimension(options) == 2 ? " dimension=2" : "")
       << " poses=" << layout.poses;
  if (layout.per_ring > 0) text << " per_ring=" << layout.per_ring;
  text << " seed=" << options.seed
       << " rotation_sigma=" << Number(options.rotation_sigma)
       << " translation_sigma=" << Number(options.translation_sigma)
       << " outlier_ratio=" << Number(options.outlier_ratio);
  return text.str();
}

// The poses in the frame of the first one, so vertex 0 is the identity.
template <typename Group>
std::vector<Group> RelativeToFirstPose(const std::vector<SE3d>& trajectory) {
  std::vector<Group> poses;
  poses.reserve(trajectory.size());
  for (const SE3d& pose : trajectory)
    poses.push_back(Noise<Group>::FromTrajectory(pose));
  const Group first_inverse = poses[0].Inverse();
  for (Group& pose : poses) pose = (first_inverse * pose).Normalized();
  poses[0] = Group();
  return poses;
}

// One edge of the generated graphs, by vertex number.
template <typename Group>
struct EdgeSpec {
  int from = 0;
  int to = 0;
  Group measurement;
};

// In file order the edges k−1 → k, each followed by the closures j → k,
// with exact measurements; *odometry marks the k−1 → k ones.
template <typename Group>
std::vector<EdgeSpec<Group>> ExactEdges(
    const std::vector<Group>& truth,
    const std::vector<std::pair<int, int>>& loop_closures,
    std::vector<bool>* odometry) {
  std::vector<EdgeSpec<Group>> edges;
  const int n = static_cast<int>(truth.size());
  auto add_edge = [&](int from, int to, bool is_odometry) {
    edges.push_back(
        {from, to, (truth[from].Inverse() * truth[to]).Normalized()});
    odometry->push_back(is_odometry);
  };
  size_t next = 0;
  for (int k = 1; k < n; ++k) {
    add_edge(k - 1, k, true);
    for (; next < loop_closures.size() && loop_closures[next].second == k;
         ++next)
      add_edge(loop_closures[next].first, k, false);
  }
  return edges;
}

// Noisy copies of the exact measurements, one Gaussian per tangent
// coordinate of each edge, in order.
template <typename Group>
std::vector<EdgeSpec<Group>> AddNoise(const GenerateOptions& options,
                                      std::vector<EdgeSpec<Group>> edges) {
  Random noise(Random::StreamSeed(options.seed, kNoiseStream));
  for (EdgeSpec<Group>& edge : edges)
    edge.measurement =
        Noise<Group>::Perturb(edge.measurement, options.translation_sigma,
                              options.rotation_sigma, &noise);
  return edges;
}

// Replaces a uniformly chosen round(ratio × #closures) loop closures;
// returns which edges were replaced.
template <typename Group>
std::vector<bool> ReplaceLoopClosuresByOutliers(
    const GenerateOptions& options, double scale,
    const std::vector<bool>& odometry, std::vector<EdgeSpec<Group>>* edges) {
  std::vector<bool> outlier(edges->size(), false);
  std::vector<size_t> closures;
  for (size_t e = 0; e < edges->size(); ++e)
    if (!odometry[e]) closures.push_back(e);
  const size_t outliers = static_cast<size_t>(std::llround(
      options.outlier_ratio * static_cast<double>(closures.size())));
  Random random(Random::StreamSeed(options.seed, kOutlierStream));
  for (size_t c = 0; c < outliers; ++c) {  // partial Fisher–Yates
    const size_t pick = c + random.UniformIndex(closures.size() - c);
    std::swap(closures[c], closures[pick]);
  }
  std::sort(closures.begin(), closures.begin() + outliers);
  for (size_t c = 0; c < outliers; ++c) {
    outlier[closures[c]] = true;
    (*edges)[closures[c]].measurement =
        Noise<Group>::RandomRelativePose(scale, &random);
  }
  return outlier;
}

// The initial guess: the noisy odometry composed from the true first pose.
template <typename Group>
std::vector<Group> ComposeOdometry(const Group& first,
                                   const std::vector<EdgeSpec<Group>>& edges,
                                   const std::vector<bool>& odometry) {
  std::vector<Group> poses = {first};
  for (size_t e = 0; e < edges.size(); ++e)
    if (odometry[e])
      poses.push_back((poses.back() * edges[e].measurement).Normalized());
  return poses;
}

// Vertices 0 … n − 1 at `poses`, the edges, vertex 0 fixed.
template <typename Group>
BasicPoseGraph<Group> MakeGraph(
    const std::string& source, const std::vector<Group>& poses,
    const std::vector<EdgeSpec<Group>>& edges,
    const typename Noise<Group>::Information& information) {
  BasicPoseGraphBuilder<Group> builder(source);
  builder.Reserve(poses.size(), edges.size());
  for (size_t k = 0; k < poses.size(); ++k)
    builder.AddVertex(static_cast<int64_t>(k), poses[k]);
  for (const EdgeSpec<Group>& edge : edges)
    builder.AddEdge(edge.from, edge.to, edge.measurement, information);
  builder.Fix(0);
  BasicPoseGraph<Group> graph;
  builder.Build(&graph);  // valid by construction
  return graph;
}

template <typename Group, typename Generated>
Status GenerateIn(const GenerateOptions& options, Generated* out) {
  Layout layout;
  Status status = ResolveLayout(options, &layout);
  if (status.ok()) status = CheckNoiseOptions(options);
  if (!status.ok()) return status;

  const Trajectory trajectory = MakeTrajectory(options, layout);
  const std::vector<Group> truth = RelativeToFirstPose<Group>(trajectory.poses);
  Generated result;
  const std::vector<EdgeSpec<Group>> exact =
      ExactEdges(truth, trajectory.loop_closures, &result.edge_is_odometry);
  std::vector<EdgeSpec<Group>> noisy = AddNoise(options, exact);
  result.edge_is_outlier = ReplaceLoopClosuresByOutliers(
      options, TrajectoryScale(truth), result.edge_is_odometry, &noisy);

  const std::string description = Description(options, layout);
  const auto information = Noise<Group>::InformationFromSigmas(
      options.translation_sigma, options.rotation_sigma);
  result.graph = MakeGraph(
      description, ComposeOdometry(truth[0], noisy, result.edge_is_odometry),
      noisy, information);
  result.ground_truth =
      MakeGraph(description + " (ground truth)", truth, exact, information);
  *out = std::move(result);
  return Status::Ok();
}

}  // namespace

bool IsPlanarShape(GeneratorShape shape) {
  return shape == GeneratorShape::kManhattan ||
         shape == GeneratorShape::kCity || shape == GeneratorShape::kCorridor;
}

int GeneratedDimension(const GenerateOptions& options) {
  if (options.dimension != 0) return options.dimension;
  return options.shape == GeneratorShape::kManhattan ||
                 options.shape == GeneratorShape::kCity
             ? 2
             : 3;
}

Status Generate(const GenerateOptions& options, GeneratedGraph* out) {
  const int dimension = GeneratedDimension(options);
  if (dimension != 3)
    return InvalidArgumentError(
        "dimension " + std::to_string(dimension) + " (shape " +
        std::string(NameOf(options.shape)) +
        "): this makes 3-D graphs (dimension 3); planar ones are "
        "GeneratePlanar's");
  return GenerateIn<SE3d>(options, out);
}

Status GeneratePlanar(const GenerateOptions& options, GeneratedGraph2D* out) {
  const int dimension = GeneratedDimension(options);
  if (dimension != 2)
    return InvalidArgumentError("dimension " + std::to_string(dimension) +
                                ": GeneratePlanar makes planar graphs "
                                "(dimension 2)");
  if (!IsPlanarShape(options.shape))
    return InvalidArgumentError(
        "shape " + std::string(NameOf(options.shape)) +
        " is not planar; planar graphs take manhattan, city or corridor");
  return GenerateIn<SE2d>(options, out);
}

namespace {

template <typename Generated>
auto TrueGraphOf(const Generated& generated) {
  std::vector<char> keep(generated.ground_truth.num_edges(), 1);
  for (size_t e = 0; e < keep.size(); ++e)
    keep[e] = !generated.edge_is_outlier[e];
  return KeepEdges(generated.ground_truth, keep);
}

}  // namespace

PoseGraph TrueGraph(const GeneratedGraph& generated) {
  return TrueGraphOf(generated);
}
PoseGraph2D TrueGraph(const GeneratedGraph2D& generated) {
  return TrueGraphOf(generated);
}

}  // namespace liegraph
