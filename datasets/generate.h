// Synthetic pose graphs with ground truth: sphere, torus, grid, corridor and
// random-walk trajectories in 3-D, Manhattan-like and city-block worlds and
// the corridor in the plane, Gaussian measurement noise in the tangent
// space, optional outlier loop closures.
//
// - Vertices are numbered 0…N−1 along the walk; vertex 0 is at the identity
//   and is the one FIX'ed vertex. Edges: for each k the odometry edge
//   k−1 → k, then the loop closures j → k (j < k − 1).
// - Noise: Z = Z_true · se3::Exp([n_v; n_ω]), n_v ~ N(0, σ_t² I),
//   n_ω ~ N(0, σ_r² I), independent per edge.
// - Information (g2o's EDGE_SE3:QUAT convention, over [t; vec(q)]): the
//   translation block is I/σ_t²; the error quaternion of a rotation noise ω
//   is ≈ [ω/2; 1], so vec(q) has covariance σ_r²/4 I and the rotation block
//   is 4/σ_r² I. No cross terms.
// - Outliers: round(outlier_ratio × #loop closures) loop closures (never
//   odometry) get a random relative pose instead: a uniform rotation and a
//   translation uniform in a cube whose side is the diagonal of the
//   trajectory's bounding box.
// - Reproducible: the same options give the same graph, bit for bit, with
//   every standard library (see random.h). Poses and measurements are stored
//   so that writing and reading the graph reproduces it exactly.
#ifndef LIEGRAPH_DATASETS_GENERATE_H_
#define LIEGRAPH_DATASETS_GENERATE_H_

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "liegraph/core/enum_names.h"
#include "liegraph/core/pose_graph.h"
#include "liegraph/core/status.h"
#include "liegraph/datasets/outliers.h"

namespace liegraph {

// manhattan and city are planar shapes (trajectories.h); corridor is flat
// too, so it can be generated in either dimension.
enum class GeneratorShape {
  kSphere,
  kTorus,
  kGrid,
  kCorridor,
  kRandom,
  kManhattan,
  kCity
};

template <>
struct EnumNames<GeneratorShape> {
  static constexpr std::array<EnumName<GeneratorShape>, 7> kTable{{
      {GeneratorShape::kSphere, "sphere"},
      {GeneratorShape::kTorus, "torus"},
      {GeneratorShape::kGrid, "grid"},
      {GeneratorShape::kCorridor, "corridor"},
      {GeneratorShape::kRandom, "random"},
      {GeneratorShape::kManhattan, "manhattan"},
      {GeneratorShape::kCity, "city"},
  }};
};

// Whether the shape lies in a plane (it can make a planar graph).
bool IsPlanarShape(GeneratorShape shape);

struct GenerateOptions {
  GeneratorShape shape = GeneratorShape::kSphere;
  // Number of poses; 0: the shape's default (sphere 50×50, torus 100×50,
  // corridor 10×100, grid 1000, random 1000, manhattan 3500, city 10000).
  int poses = 0;
  // 3 (Generate) or 2 (GeneratePlanar, planar shapes only); 0: the shape's
  // own, 2 for manhattan and city, 3 for the others.
  int dimension = 0;
  // sphere, torus: rings and poses per ring; corridor: passes and poses per
  // pass. 0: derived from `poses` (per_ring ≈ √poses) or the default. When
  // poses, rings and per_ring are all given, poses = rings × per_ring.
  int rings = 0;
  int per_ring = 0;
  uint64_t seed = 1;
  double rotation_sigma = 0.01;     // rad, > 0
  double translation_sigma = 0.05;  // m, > 0
  double outlier_ratio = 0.0;       // fraction of loop closures, in [0, 1]
};

struct GeneratedGraph {
  // Noisy measurements; vertices = odometry composed along 0 → 1 → 2 …
  // from the true pose of vertex 0.
  PoseGraph graph;
  // Same vertices and edges with the true poses and exact measurements
  // (outlier edges included, with their true relative pose, so that it is
  // index-aligned with `graph`; TrueGraph() leaves them out).
  PoseGraph ground_truth;
  std::vector<bool> edge_is_outlier;  // per edge of `graph`
  // Per edge: true for the odometry edges k−1 → k.
  std::vector<bool> edge_is_odometry;
};

// The planar twin: SE(2) poses, noise Z = Z_true · se2::Exp([n_v; n_ω])
// (n_v ∈ R²), information diag(1/σ_t², 1/σ_t², 1/σ_r²) over g2o's
// [x, y, θ], outliers with a uniform angle and a translation uniform in a
// square of side the diagonal of the bounding box.
struct GeneratedGraph2D {
  PoseGraph2D graph;
  PoseGraph2D ground_truth;
  std::vector<bool> edge_is_outlier;
  std::vector<bool> edge_is_odometry;
};

// The dimension the options make: `dimension`, or the shape's own.
int GeneratedDimension(const GenerateOptions& options);

// Builds the graph; on error (an invalid argument such as "rotation_sigma
// must be > 0 (got 0)", or a planar dimension: GeneratePlanar) *out is
// untouched.
Status Generate(const GenerateOptions& options, GeneratedGraph* out);
// The same for planar graphs: dimension 2 with manhattan, city or corridor,
// or dimension 0 with manhattan or city (whose own dimension is 2).
Status GeneratePlanar(const GenerateOptions& options, GeneratedGraph2D* out);

// The ground truth as a file holds it: the true poses and only the true
// edges (an outlier's "measurement" is no true motion). liegraph_solve
// --ground_truth tells outliers from inliers by it: an edge is an outlier
// when the truth has no edge between the same two vertices.
PoseGraph TrueGraph(const GeneratedGraph& generated);
PoseGraph2D TrueGraph(const GeneratedGraph2D& generated);

}  // namespace liegraph

#endif  // LIEGRAPH_DATASETS_GENERATE_H_
