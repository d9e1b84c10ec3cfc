// Generate: graph structure of every shape, ground truth consistency, the
// odometry initial guess, noise statistics, outliers, determinism and exact
// write/read round trips.
#include "liegraph/datasets/generate.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "liegraph/core/graph_algorithms.h"
#include "liegraph/core/pose_graph_builder.h"
#include "liegraph/datasets/g2o.h"
#include "liegraph/datasets/internal/graph_equality.h"
#include "liegraph/tests/support/graph_test_support.h"
#include "test_util.h"

namespace liegraph {

// Test names and messages show the shape and size, not the bytes.
void PrintTo(const GenerateOptions& o, std::ostream* os) {
  *os << NameOf(o.shape) << " poses=" << o.poses << " seed=" << o.seed;
}

namespace {

using ::testing::HasSubstr;
using Vector6d = Vector6<double>;

GeneratedGraph MustGenerate(const GenerateOptions& options) {
  GeneratedGraph out;
  const Status status = Generate(options, &out);
  EXPECT_TRUE(status.ok()) << status.message();
  return out;
}

GenerateOptions Shape(const std::string& shape, int poses, int rings = 0,
                      int per_ring = 0) {
  GenerateOptions options;
  EXPECT_TRUE(ParseName(shape, &options.shape)) << shape;
  options.poses = poses;
  options.rings = rings;
  options.per_ring = per_ring;
  return options;
}

double PoseDistance(const SE3d& a, const SE3d& b) {
  return se3::Log(a.Inverse() * b).norm();
}

int CountLoopClosures(const GeneratedGraph& g) {
  int closures = 0;
  for (const bool odometry : g.edge_is_odometry) closures += !odometry;
  return closures;
}

// ------------------------------------------------ properties of all shapes

class GenerateShapeTest : public ::testing::TestWithParam<GenerateOptions> {};

TEST_P(GenerateShapeTest, HasTheDocumentedStructure) {
  const GeneratedGraph g = MustGenerate(GetParam());
  const PoseGraph& graph = g.graph;
  const PoseGraph& truth = g.ground_truth;
  const int n = static_cast<int>(graph.vertices().size());
  ASSERT_GE(n, 2);
  ASSERT_EQ(truth.vertices().size(), graph.vertices().size());
  ASSERT_EQ(truth.edges().size(), graph.edges().size());
  ASSERT_EQ(g.edge_is_outlier.size(), graph.edges().size());
  ASSERT_EQ(g.edge_is_odometry.size(), graph.edges().size());
  for (int k = 0; k < n; ++k) {
    EXPECT_EQ(graph.vertices()[k].id, k);
    EXPECT_EQ(truth.vertices()[k].id, k);
  }
  EXPECT_EQ(truth.vertices()[0].pose.Matrix(), Eigen::Matrix4d::Identity());
  EXPECT_EQ(graph.vertices()[0].pose.Matrix(), Eigen::Matrix4d::Identity());
  EXPECT_EQ(testing::FixedIds(graph), std::set<int64_t>({0}));
  EXPECT_EQ(testing::FixedIds(truth), std::set<int64_t>({0}));
  EXPECT_EQ(ConnectedComponents(graph.topology()), 1);

  int odometry = 0;
  int64_t previous_to = 0;
  for (size_t e = 0; e < graph.edges().size(); ++e) {
    const Edge& edge = graph.edges()[e];
    EXPECT_EQ(edge.from, truth.edges()[e].from);
    EXPECT_EQ(edge.to, truth.edges()[e].to);
    EXPECT_GE(edge.to, previous_to) << "edges are ordered by their later end";
    previous_to = edge.to;
    if (g.edge_is_odometry[e]) {
      EXPECT_EQ(edge.from, edge.to - 1);
      EXPECT_EQ(edge.to, ++odometry);
    } else {
      EXPECT_LT(edge.from, edge.to - 1);
    }
    // Ground truth measurements are exact relative poses.
    const SE3d relative = truth.vertices()[edge.from].pose.Inverse() *
                          truth.vertices()[edge.to].pose;
    EXPECT_LT(PoseDistance(relative, truth.edges()[e].measurement), 1e-9);
    EXPECT_EQ(edge.information, truth.edges()[e].information);
  }
  EXPECT_EQ(odometry, n - 1);
  EXPECT_GT(CountLoopClosures(g), 0);

  // Vertices of the noisy graph: the noisy odometry composed from vertex 0.
  SE3d composed;
  int k = 0;
  for (size_t e = 0; e < graph.edges().size(); ++e) {
    if (!g.edge_is_odometry[e]) continue;
    composed = composed * graph.edges()[e].measurement;
    ++k;
    ASSERT_LT(PoseDistance(composed, graph.vertices()[k].pose), 1e-9) << k;
    composed = graph.vertices()[k].pose;
  }
}

TEST_P(GenerateShapeTest, HeadsAlongTheDirectionOfTravel) {
  const PoseGraph& truth = MustGenerate(GetParam()).ground_truth;
  const int n = static_cast<int>(truth.vertices().size());
  for (int k = 1; k < n; ++k) {
    const SE3d& pose = truth.vertices()[k].pose;
    const Eigen::Vector3d forward = pose.RotationMatrix().col(0);
    const Eigen::Vector3d from_previous =
        (pose.translation() - truth.vertices()[k - 1].pose.translation())
            .normalized();
    double alignment = forward.dot(from_previous);
    if (k + 1 < n) {
      const Eigen::Vector3d to_next =
          (truth.vertices()[k + 1].pose.translation() - pose.translation())
              .normalized();
      alignment = std::max(alignment, forward.dot(to_next));
    }
    EXPECT_GT(alignment, 0.9) << "pose " << k;
  }
}

TEST_P(GenerateShapeTest, WrittenGraphsReadBackExactly) {
  const GeneratedGraph g = MustGenerate(GetParam());
  for (const PoseGraph* graph : {&g.graph, &g.ground_truth}) {
    PoseGraph again;
    std::istringstream in(FormatG2o(*graph));
    ASSERT_TRUE(ParseG2o(in, "generated.g2o", &again).ok());
    EXPECT_EQ(FirstDifference(*graph, again), "");
  }
}

TEST_P(GenerateShapeTest, InformationIsTheInverseCovarianceInG2oCoordinates) {
  GenerateOptions options = GetParam();
  options.translation_sigma = 0.2;
  options.rotation_sigma = 0.05;
  const GeneratedGraph g = MustGenerate(options);
  Matrix6d expected = Matrix6d::Zero();
  expected.diagonal() << 25, 25, 25, 1600, 1600, 1600;  // 1/σ_t², 4/σ_r²
  for (const Edge& edge : g.graph.edges())
    ASSERT_TRUE(edge.information.isApprox(expected, 1e-14));
}

INSTANTIATE_TEST_SUITE_P(
    Shapes, GenerateShapeTest,
    ::testing::Values(Shape("sphere", 300), Shape("sphere", 0, 6, 20),
                      Shape("torus", 0, 8, 12), Shape("torus", 250, 0, 30),
                      Shape("grid", 300), Shape("grid", 64),
                      Shape("corridor", 0, 4, 25), Shape("random", 600)),
    [](const ::testing::TestParamInfo<GenerateOptions>& info) {
      return std::string(NameOf(info.param.shape)) + std::to_string(info.index);
    });

// ------------------------------------------------ shape-specific structure

TEST(GenerateTest, DefaultSphereIsLikeSphere2500) {
  const GeneratedGraph g = MustGenerate(GenerateOptions());
  EXPECT_EQ(g.graph.vertices().size(), 2500u);
  EXPECT_EQ(g.graph.edges().size(), 4949u);  // 2499 odometry + 49×50 rings
  for (size_t e = 0; e < g.graph.edges().size(); ++e) {
    if (!g.edge_is_odometry[e]) {
      EXPECT_EQ(g.graph.edges()[e].to - g.graph.edges()[e].from, 50);
    }
  }
}

TEST(GenerateTest, RingsAndPosesChooseTheSize) {
  EXPECT_EQ(MustGenerate(Shape("sphere", 0, 10, 20)).graph.edges().size(),
            199u + 180u);
  EXPECT_EQ(MustGenerate(Shape("sphere", 0, 10, 20)).graph.vertices().size(),
            200u);
  // --poses alone: per_ring = round(√poses).
  const GeneratedGraph from_poses = MustGenerate(Shape("sphere", 100));
  EXPECT_EQ(from_poses.graph.vertices().size(), 100u);
  EXPECT_EQ(from_poses.graph.edges().size(), 99u + 90u);
  // A partial last ring.
  EXPECT_EQ(MustGenerate(Shape("sphere", 105, 0, 10)).graph.vertices().size(),
            105u);
  EXPECT_EQ(MustGenerate(Shape("torus", 0, 0, 0)).graph.vertices().size(),
            5000u);
}

TEST(GenerateTest, TorusClosesTheLastRingOntoTheFirst) {
  const GeneratedGraph g = MustGenerate(Shape("torus", 0, 10, 20));
  EXPECT_EQ(g.graph.edges().size(), 199u + 180u + 20u);
  int wrap = 0;
  for (const Edge& edge : g.graph.edges())
    if (edge.from < 20 && edge.to >= 180) ++wrap;
  EXPECT_EQ(wrap, 20);
}

TEST(GenerateTest, GridLinksExactlyTheLatticeNeighbours) {
  const GeneratedGraph g = MustGenerate(Shape("grid", 1000));
  EXPECT_EQ(g.graph.edges().size(), 2700u);  // 3 × 10 × 10 × 9
  for (const Edge& edge : g.ground_truth.edges())
    EXPECT_NEAR(edge.measurement.translation().norm(), 1.0, 1e-9);
}

TEST(GenerateTest, CorridorLinksTheSamePlaceOnConsecutivePasses) {
  const GeneratedGraph g = MustGenerate(Shape("corridor", 0, 4, 25));
  EXPECT_EQ(CountLoopClosures(g), 3 * 25 - 3);  // minus the three U-turns
  for (size_t e = 0; e < g.ground_truth.edges().size(); ++e) {
    if (!g.edge_is_odometry[e]) {
      EXPECT_NEAR(g.ground_truth.edges()[e].measurement.translation().norm(),
                  0.5, 1e-9);
    }
  }
}

TEST(GenerateTest, RandomWalkClosesLoopsBetweenNearbyPoses) {
  const GeneratedGraph g = MustGenerate(Shape("random", 800));
  std::vector<int> closures_at(800, 0);
  for (size_t e = 0; e < g.ground_truth.edges().size(); ++e) {
    if (g.edge_is_odometry[e]) continue;
    const Edge& edge = g.ground_truth.edges()[e];
    EXPECT_LE(edge.from, edge.to - 10);
    EXPECT_LT(edge.measurement.translation().norm(), 1.5);
    ++closures_at[edge.to];
  }
  for (const int count : closures_at) EXPECT_LE(count, 2);
  EXPECT_GT(CountLoopClosures(g), 50);
}

// ------------------------------------------------------------------ noise

// Log(Z_true⁻¹ Z) over the inlier edges: sample mean ≈ 0 and sample
// covariance ≈ diag(σ_t² I, σ_r² I), within 4.5 standard errors.
void ExpectNoiseStatistics(const GenerateOptions& options) {
  const GeneratedGraph g = MustGenerate(options);
  std::vector<Vector6d> samples;
  for (size_t e = 0; e < g.graph.edges().size(); ++e) {
    if (g.edge_is_outlier[e]) continue;
    samples.push_back(se3::Log(g.ground_truth.edges()[e].measurement.Inverse() *
                               g.graph.edges()[e].measurement));
  }
  const double n = static_cast<double>(samples.size());
  Vector6d mean = Vector6d::Zero();
  for (const Vector6d& x : samples) mean += x;
  mean /= n;
  Matrix6d covariance = Matrix6d::Zero();
  for (const Vector6d& x : samples)
    covariance += (x - mean) * (x - mean).transpose();
  covariance /= n - 1;
  Vector6d sigma;
  sigma << Eigen::Vector3d::Constant(options.translation_sigma),
      Eigen::Vector3d::Constant(options.rotation_sigma);
  constexpr double kTolerance = 4.5;  // standard errors
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(mean(i), 0.0, kTolerance * sigma(i) / std::sqrt(n)) << i;
    EXPECT_NEAR(covariance(i, i), sigma(i) * sigma(i),
                kTolerance * sigma(i) * sigma(i) * std::sqrt(2.0 / (n - 1)))
        << i;
    for (int j = 0; j < i; ++j)
      EXPECT_NEAR(covariance(i, j), 0.0,
                  kTolerance * sigma(i) * sigma(j) / std::sqrt(n))
          << i << "," << j;
  }
}

TEST(GenerateNoiseTest, DefaultSigmasOnTheDefaultSphere) {
  ExpectNoiseStatistics(GenerateOptions());
}

TEST(GenerateNoiseTest, LargeSigmasOnAGridWithOutliers) {
  GenerateOptions options = Shape("grid", 2000);
  options.rotation_sigma = 0.2;
  options.translation_sigma = 0.5;
  options.outlier_ratio = 0.1;
  options.seed = 99;
  ExpectNoiseStatistics(options);
}

// --------------------------------------------------------------- outliers

TEST(GenerateOutlierTest, ReplacesTheRequestedFractionOfLoopClosures) {
  GenerateOptions options = Shape("grid", 1000);
  options.outlier_ratio = 0.25;
  const GeneratedGraph g = MustGenerate(options);
  const int closures = CountLoopClosures(g);
  ASSERT_EQ(closures, 2700 - 999);
  int outliers = 0;
  int far = 0;
  for (size_t e = 0; e < g.graph.edges().size(); ++e) {
    if (!g.edge_is_outlier[e]) continue;
    ++outliers;
    EXPECT_FALSE(g.edge_is_odometry[e]);
    far += PoseDistance(g.ground_truth.edges()[e].measurement,
                        g.graph.edges()[e].measurement) > 0.5;
  }
  EXPECT_EQ(outliers, std::lround(0.25 * closures));
  EXPECT_GE(far, outliers - 2);

  // The inliers are the same measurements as without outliers.
  options.outlier_ratio = 0.0;
  const GeneratedGraph clean = MustGenerate(options);
  for (size_t e = 0; e < g.graph.edges().size(); ++e) {
    EXPECT_FALSE(clean.edge_is_outlier[e]);
    if (!g.edge_is_outlier[e]) {
      EXPECT_EQ(g.graph.edges()[e].measurement.Matrix(),
                clean.graph.edges()[e].measurement.Matrix());
    }
  }
}

TEST(GenerateOutlierTest, RatioOneReplacesEveryLoopClosure) {
  GenerateOptions options = Shape("sphere", 0, 5, 10);
  options.outlier_ratio = 1.0;
  const GeneratedGraph g = MustGenerate(options);
  for (size_t e = 0; e < g.graph.edges().size(); ++e)
    EXPECT_EQ(g.edge_is_outlier[e], !g.edge_is_odometry[e]);
}

// ------------------------------------------------------------ determinism

TEST(GenerateDeterminismTest, SameOptionsGiveTheSameGraphAndBytes) {
  GenerateOptions options = Shape("random", 500);
  options.outlier_ratio = 0.2;
  options.seed = 1234;
  const GeneratedGraph a = MustGenerate(options);
  const GeneratedGraph b = MustGenerate(options);
  EXPECT_EQ(FirstDifference(a.graph, b.graph), "");
  EXPECT_EQ(FirstDifference(a.ground_truth, b.ground_truth), "");
  EXPECT_EQ(a.edge_is_outlier, b.edge_is_outlier);

  testing_util::TempDir dir;
  ASSERT_TRUE(WriteG2o(a.graph, dir.File("a.g2o")).ok());
  ASSERT_TRUE(WriteG2o(b.graph, dir.File("b.g2o")).ok());
  const std::string bytes = testing_util::FileContents(dir.File("a.g2o"));
  EXPECT_FALSE(bytes.empty());
  EXPECT_EQ(bytes, testing_util::FileContents(dir.File("b.g2o")));

  options.seed = 1235;
  EXPECT_NE(FormatG2o(MustGenerate(options).graph), bytes);
}

// ----------------------------------------------------------------- errors

TEST(GenerateErrorTest, RejectsBadOptionsAndLeavesTheOutputAlone) {
  struct Case {
    GenerateOptions options;
    std::string message;
  };
  std::vector<Case> cases;
  auto add = [&cases](GenerateOptions options, const std::string& message) {
    cases.push_back({std::move(options), message});
  };
  GenerateOptions o;
  o.shape = static_cast<GeneratorShape>(99);
  add(o, "unknown shape");
  add(Shape("sphere", 1), "poses must be >= 2 (got 1)");
  add(Shape("grid", 1), "poses must be >= 2 (got 1)");
  add(Shape("sphere", -5), "must be >= 0");
  add(Shape("grid", 100, 5), "rings and per_ring apply only to");
  add(Shape("random", 100, 0, 5), "rings and per_ring apply only to");
  add(Shape("sphere", 100, 5, 10),
      "poses (100) must equal rings x per_ring (50)");
  add(Shape("torus", 0, 5, 2), "per_ring must be >= 3 for torus (got 2)");
  add(Shape("sphere", 0, 100000, 1000), "too many poses");
  o = GenerateOptions();
  o.rotation_sigma = 0;
  add(o, "rotation_sigma must be > 0 (got 0)");
  o = GenerateOptions();
  o.translation_sigma = std::nan("");
  add(o, "translation_sigma must be > 0");
  o = GenerateOptions();
  o.outlier_ratio = 1.5;
  add(o, "outlier_ratio must be in [0, 1] (got 1.5)");
  for (const Case& c : cases) {
    GeneratedGraph out;
    PoseGraphBuilder("sentinel").Build(&out.graph);
    const Status status = Generate(c.options, &out);
    ASSERT_FALSE(status.ok()) << c.message;
    EXPECT_THAT(status.message(), HasSubstr(c.message));
    EXPECT_EQ(out.graph.source(), "sentinel");
    EXPECT_TRUE(out.edge_is_outlier.empty());
  }
}

}  // namespace
}  // namespace liegraph

namespace liegraph {
namespace {

// ------------------------------------------------------ corrupting a graph

TEST(AddOutliersTest, AppendsReproducibleWrongClosures) {
  GenerateOptions options;
  options.shape = GeneratorShape::kTorus;
  options.poses = 300;
  GeneratedGraph generated;
  ASSERT_TRUE(Generate(options, &generated).ok());
  const PoseGraph& graph = generated.graph;
  PoseGraph a, b, c;
  std::vector<bool> outlier_a, outlier_b;
  ASSERT_TRUE(AddOutliers(graph, 40, 9, &a, &outlier_a).ok());
  ASSERT_TRUE(AddOutliers(graph, 40, 9, &b, &outlier_b).ok());
  ASSERT_TRUE(AddOutliers(graph, 40, 10, &c, nullptr).ok());
  EXPECT_EQ(FormatG2o(a), FormatG2o(b));
  EXPECT_NE(FormatG2o(a), FormatG2o(c));
  ASSERT_EQ(a.num_edges(), graph.num_edges() + 40);
  ASSERT_EQ(outlier_a.size(), static_cast<size_t>(a.num_edges()));
  EXPECT_EQ(std::count(outlier_a.begin(), outlier_a.end(), true), 40);
  // The original edges come first, unchanged, then the outliers.
  for (int e = 0; e < graph.num_edges(); ++e) {
    EXPECT_FALSE(outlier_a[e]);
    EXPECT_EQ(a.edges()[e].from, graph.edges()[e].from);
    EXPECT_EQ(a.edges()[e].measurement.Matrix(),
              graph.edges()[e].measurement.Matrix());
  }
  // Each outlier joins two different vertices with a typical information
  // (every generated edge has the same one) and a far-off measurement.
  int far = 0;
  for (int e = graph.num_edges(); e < a.num_edges(); ++e) {
    const Edge& edge = a.edges()[e];
    EXPECT_NE(edge.from, edge.to);
    // A loop closure: consecutive ids would be odometry, which GNC trusts.
    EXPECT_NE(std::abs(edge.from - edge.to), 1);
    EXPECT_EQ(edge.information, graph.edges()[0].information);
    const SE3d truth =
        generated.ground_truth.vertices()[a.ends(e).from].pose.Inverse() *
        generated.ground_truth.vertices()[a.ends(e).to].pose;
    far += (edge.measurement.translation() - truth.translation()).norm() > 1;
  }
  EXPECT_GE(far, 35);
  EXPECT_EQ(testing::FixedIds(a), testing::FixedIds(graph));
}

TEST(AddOutliersTest, RefusesWhatItCannotDo) {
  PoseGraph out;
  const PoseGraph one = testing::BuildGraph({{0, SE3d()}}, {});
  EXPECT_EQ(AddOutliers(one, 3, 1, &out, nullptr).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(AddOutliers(one, -1, 1, &out, nullptr).code(),
            StatusCode::kInvalidArgument);
  EXPECT_TRUE(AddOutliers(one, 0, 1, &out, nullptr).ok());
  // Two vertices with consecutive ids have no pair a loop closure can join;
  // with ids 0 and 2 they have one, and with three vertices there is always
  // one.
  const PoseGraph pair = testing::BuildGraph({{0, SE3d()}, {1, SE3d()}},
                                             {testing::MakeEdge(0, 1)});
  EXPECT_EQ(AddOutliers(pair, 1, 1, &out, nullptr).code(),
            StatusCode::kInvalidArgument);
  const PoseGraph apart = testing::BuildGraph({{0, SE3d()}, {2, SE3d()}},
                                              {testing::MakeEdge(0, 2)});
  ASSERT_TRUE(AddOutliers(apart, 5, 1, &out, nullptr).ok());
  EXPECT_EQ(out.num_edges(), 6);
  const PoseGraph three =
      testing::BuildGraph({{0, SE3d()}, {1, SE3d()}, {2, SE3d()}},
                          {testing::MakeEdge(0, 1), testing::MakeEdge(1, 2)});
  ASSERT_TRUE(AddOutliers(three, 20, 1, &out, nullptr).ok());
  for (int e = 2; e < out.num_edges(); ++e)
    EXPECT_EQ(std::abs(out.edges()[e].from - out.edges()[e].to), 2);
}

TEST(TrueGraphTest, LeavesTheOutliersOut) {
  GenerateOptions options;
  options.shape = GeneratorShape::kGrid;
  options.poses = 125;
  options.outlier_ratio = 0.3;
  GeneratedGraph generated;
  ASSERT_TRUE(Generate(options, &generated).ok());
  const PoseGraph truth = TrueGraph(generated);
  const int outliers =
      static_cast<int>(std::count(generated.edge_is_outlier.begin(),
                                  generated.edge_is_outlier.end(), true));
  ASSERT_GT(outliers, 10);
  EXPECT_EQ(truth.num_edges(), generated.graph.num_edges() - outliers);
  EXPECT_EQ(truth.num_vertices(), generated.graph.num_vertices());
  int k = 0;
  for (int e = 0; e < generated.graph.num_edges(); ++e) {
    if (generated.edge_is_outlier[e]) continue;
    EXPECT_EQ(truth.edges()[k].from, generated.ground_truth.edges()[e].from);
    ++k;
  }
}

}  // namespace
}  // namespace liegraph

namespace liegraph {
namespace {

GeneratedGraph2D MustGeneratePlanar(const GenerateOptions& options) {
  GeneratedGraph2D out;
  const Status status = GeneratePlanar(options, &out);
  EXPECT_TRUE(status.ok()) << status.message();
  return out;
}

GenerateOptions PlanarShape(GeneratorShape shape, int poses) {
  GenerateOptions options;
  options.shape = shape;
  options.poses = poses;
  options.dimension = 2;
  return options;
}

class GeneratePlanarTest : public ::testing::TestWithParam<GeneratorShape> {};

// The documented structure: ids 0…n−1, vertex 0 fixed at the identity,
// the odometry first at each k, closures j → k with j ≤ k − 10, noise-free
// truth whose measurements are exactly g_i⁻¹ g_j, and the walk on the 1 m
// lattice with headings along the axes.
TEST_P(GeneratePlanarTest, HasTheDocumentedStructure) {
  const GeneratedGraph2D g = MustGeneratePlanar(PlanarShape(GetParam(), 600));
  ASSERT_EQ(g.graph.num_vertices(), 600);
  EXPECT_EQ(g.graph.fixed(), std::vector<int>{0});
  EXPECT_EQ(g.graph.vertices()[0].pose.translation().norm(), 0.0);
  int closures = 0;
  for (int e = 0; e < g.graph.num_edges(); ++e) {
    const EdgeEnds& ends = g.graph.ends(e);
    if (g.edge_is_odometry[e]) {
      EXPECT_EQ(ends.to, ends.from + 1);
      continue;
    }
    ++closures;
    if (GetParam() != GeneratorShape::kCorridor) {
      EXPECT_LE(ends.from, ends.to - 10);
    }
    const auto& truth = g.ground_truth;
    const SE2d exact = truth.vertices()[ends.from].pose.Inverse() *
                       truth.vertices()[ends.to].pose;
    const Eigen::Vector3d difference =
        se2::Log(SE2d(exact.Inverse() * truth.edges()[e].measurement));
    EXPECT_LT(difference.norm(), 1e-9);
    if (GetParam() != GeneratorShape::kCorridor) {
      // Closures join visits of the same place.
      EXPECT_LT(exact.translation().norm(), 1e-9);
    }
  }
  EXPECT_GT(closures, 30) << NameOf(GetParam());
  for (const Vertex2D& vertex : g.ground_truth.vertices()) {
    const double quarter_turns = vertex.pose.angle() / (so2::kPi / 2);
    EXPECT_NEAR(quarter_turns, std::round(quarter_turns), 1e-9);
  }
  const Eigen::Matrix3d information = g.graph.edges()[0].information;
  EXPECT_EQ(information(0, 0), 400.0);        // 1 / 0.05²
  EXPECT_NEAR(information(2, 2), 1e4, 1e-9);  // 1 / 0.01²
  EXPECT_EQ(information(0, 2), 0.0);
}

TEST_P(GeneratePlanarTest, IsReproducibleAndReadsBackExactly) {
  GenerateOptions options = PlanarShape(GetParam(), 400);
  options.outlier_ratio = 0.2;
  const std::string text = FormatG2o(MustGeneratePlanar(options).graph);
  EXPECT_EQ(FormatG2o(MustGeneratePlanar(options).graph), text);
  std::istringstream in(text);
  PoseGraph2D read;
  ASSERT_TRUE(ParseG2o(in, "generated", &read).ok());
  EXPECT_EQ(FormatG2o(read), text);
  options.seed = 2;
  if (GetParam() == GeneratorShape::kManhattan) {
    EXPECT_NE(FormatG2o(MustGeneratePlanar(options).graph), text);
  }
}

TEST_P(GeneratePlanarTest, OutliersReplaceTheRequestedFractionOfClosures) {
  GenerateOptions options = PlanarShape(GetParam(), 500);
  options.outlier_ratio = 0.3;
  const GeneratedGraph2D g = MustGeneratePlanar(options);
  int closures = 0, outliers = 0;
  for (int e = 0; e < g.graph.num_edges(); ++e) {
    closures += !g.edge_is_odometry[e];
    outliers += g.edge_is_outlier[e];
    if (g.edge_is_outlier[e]) {
      EXPECT_FALSE(g.edge_is_odometry[e]);
    }
  }
  EXPECT_EQ(outliers, std::lround(0.3 * closures));
  EXPECT_EQ(TrueGraph(g).num_edges(), g.graph.num_edges() - outliers);
}

INSTANTIATE_TEST_SUITE_P(Shapes, GeneratePlanarTest,
                         ::testing::Values(GeneratorShape::kManhattan,
                                           GeneratorShape::kCity,
                                           GeneratorShape::kCorridor),
                         [](const auto& info) {
                           return std::string(NameOf(info.param));
                         });

TEST(GeneratePlanarTest, PlanarShapesDefaultToTwoDimensions) {
  GenerateOptions options;
  options.shape = GeneratorShape::kManhattan;
  EXPECT_EQ(GeneratedDimension(options), 2);
  options.shape = GeneratorShape::kCorridor;
  EXPECT_EQ(GeneratedDimension(options), 3);
  GeneratedGraph out;
  options.shape = GeneratorShape::kCity;
  options.poses = 100;
  EXPECT_THAT(Generate(options, &out).message(),
              HasSubstr("planar ones are GeneratePlanar's"));
  options.dimension = 3;  // a flat 3-D graph
  ASSERT_TRUE(Generate(options, &out).ok());
  EXPECT_EQ(out.graph.num_vertices(), 100);
  GeneratedGraph2D planar;
  options.shape = GeneratorShape::kSphere;
  options.dimension = 2;
  EXPECT_THAT(GeneratePlanar(options, &planar).message(),
              HasSubstr("shape sphere is not planar"));
}

TEST(AddOutliersTest, CorruptsAPlanarGraph) {
  const GeneratedGraph2D g =
      MustGeneratePlanar(PlanarShape(GeneratorShape::kManhattan, 300));
  PoseGraph2D out;
  std::vector<bool> is_outlier;
  ASSERT_TRUE(AddOutliers(g.graph, 7, 3, &out, &is_outlier).ok());
  EXPECT_EQ(out.num_edges(), g.graph.num_edges() + 7);
  EXPECT_EQ(std::count(is_outlier.begin(), is_outlier.end(), true), 7);
  EXPECT_EQ(out.edges().back().information, g.graph.edges()[0].information);
}

}  // namespace
}  // namespace liegraph
