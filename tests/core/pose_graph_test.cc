// The graph core: the builder's rules and messages, the topology and its id
// index, graphs that share their edges, the graph algorithms, positive
// definiteness and its projection, Status codes and the enum-name tables.
#include "liegraph/core/pose_graph.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <array>

#include "liegraph/core/enum_names.h"
#include "liegraph/core/graph_algorithms.h"
#include "liegraph/core/information.h"
#include "liegraph/core/pose_graph_builder.h"
#include "liegraph/tests/support/graph_test_support.h"

namespace liegraph {
namespace {

using testing::BuildGraph;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::MakeEdge;
using testing::TryBuildGraph;

std::vector<Vertex> Vertices(const std::vector<int64_t>& ids) {
  std::vector<Vertex> vertices;
  for (const int64_t id : ids) vertices.push_back({id, SE3d()});
  return vertices;
}

// Vertices 0, 10, 20, … and edges between them by position.
PoseGraph GraphWithEdges(int vertices,
                         const std::vector<std::pair<int, int>>& edges) {
  std::vector<int64_t> ids;
  for (int k = 0; k < vertices; ++k) ids.push_back(10 * k);
  std::vector<Edge> list;
  for (const auto& [from, to] : edges)
    list.push_back(MakeEdge(10 * from, 10 * to));
  return BuildGraph(Vertices(ids), list);
}

TEST(PoseGraphBuilderTest, BuildsTheGraphWithItsIndexAndEnds) {
  const PoseGraph graph =
      BuildGraph(Vertices({7, -3, 100}), {MakeEdge(100, 7), MakeEdge(-3, 7)},
                 {100, 100, -3}, "made");
  EXPECT_EQ(graph.source(), "made");
  EXPECT_EQ(graph.num_vertices(), 3);
  EXPECT_EQ(graph.IndexOf(7), 0);
  EXPECT_EQ(graph.IndexOf(-3), 1);
  EXPECT_EQ(graph.IndexOf(100), 2);
  EXPECT_EQ(graph.IndexOf(8), -1);
  EXPECT_EQ(graph.ends(0).from, 2);
  EXPECT_EQ(graph.ends(0).to, 0);
  EXPECT_EQ(graph.ends(1).from, 1);
  EXPECT_THAT(graph.fixed(), ElementsAre(1, 2));  // indices, once each
}

TEST(PoseGraphBuilderTest, DenseIdsNeedNoMapAndOutOfSequenceIdsStillResolve) {
  const PoseGraph dense = BuildGraph(Vertices({0, 1, 2}), {MakeEdge(0, 2)});
  EXPECT_EQ(dense.IndexOf(2), 2);
  EXPECT_EQ(dense.IndexOf(3), -1);
  EXPECT_EQ(dense.IndexOf(-1), -1);
  // Dense at first, then an id out of sequence: the map is made then.
  const PoseGraph mixed =
      BuildGraph(Vertices({0, 1, 5, 2}), {MakeEdge(5, 2), MakeEdge(0, 1)});
  EXPECT_EQ(mixed.IndexOf(5), 2);
  EXPECT_EQ(mixed.IndexOf(2), 3);
  EXPECT_EQ(mixed.IndexOf(3), -1);
  EXPECT_EQ(mixed.ends(0).from, 2);
  EXPECT_EQ(mixed.ends(0).to, 3);
}

TEST(PoseGraphBuilderTest, EdgesMayComeBeforeTheirVertices) {
  PoseGraphBuilder builder;
  builder.AddEdge(1, 0, SE3d(), Matrix6d::Identity());
  builder.AddVertex(0, SE3d());
  builder.AddVertex(1, SE3d());
  PoseGraph graph;
  ASSERT_TRUE(builder.Build(&graph).ok());
  EXPECT_EQ(graph.ends(0).from, 1);
}

TEST(PoseGraphBuilderTest, RefusesWhatBreaksTheModelNamingTheElement) {
  PoseGraph graph;
  const auto error = [&](const std::vector<Vertex>& vertices,
                         const std::vector<Edge>& edges,
                         const std::vector<int64_t>& fixed = {}) {
    const Status status = TryBuildGraph(vertices, edges, fixed, &graph);
    EXPECT_EQ(status.code(), StatusCode::kInvalidInput) << status.message();
    return status.message();
  };
  EXPECT_EQ(error(Vertices({0, 1, 0}), {}), "test: duplicate vertex id 0");
  EXPECT_EQ(error(Vertices({0, 1}), {MakeEdge(1, 1)}),
            "test: edge 1 -> 1 is a self-loop");
  EXPECT_EQ(error(Vertices({0, 1}), {MakeEdge(0, 7)}),
            "test: edge 0 -> 7: unknown vertex 7");
  EXPECT_EQ(error(Vertices({0, 1}), {MakeEdge(0, 1)}, {9}),
            "test: FIX of unknown vertex 9");
  Matrix6d singular_rotation = Matrix6d::Identity();
  singular_rotation(4, 4) = 0;
  EXPECT_THAT(
      error(Vertices({0, 1}), {MakeEdge(0, 1, SE3d(), singular_rotation)}),
      HasSubstr("rotation block of the information matrix is not "
                "positive definite"));
  Matrix6d negative_translation = Matrix6d::Identity();
  negative_translation(0, 0) = -1;
  EXPECT_THAT(
      error(Vertices({0, 1}), {MakeEdge(0, 1, SE3d(), negative_translation)}),
      HasSubstr("translation block"));
  Matrix6d not_finite = Matrix6d::Identity();
  not_finite(1, 2) = NAN;
  EXPECT_THAT(error(Vertices({0, 1}), {MakeEdge(0, 1, SE3d(), not_finite)}),
              HasSubstr("information matrix is not finite"));
  const SE3d far(Eigen::Quaterniond::Identity(),
                 Eigen::Vector3d(INFINITY, 0, 0));
  EXPECT_THAT(error({{0, SE3d()}, {1, far}}, {}),
              HasSubstr("vertex 1: the pose is not finite"));
  EXPECT_THAT(error(Vertices({0, 1}), {MakeEdge(0, 1, far)}),
              HasSubstr("the measurement is not finite"));
}

TEST(PoseGraphBuilderTest, ReportsTheFirstErrorAndLinesWhenGiven) {
  PoseGraphBuilder builder("f.g2o");
  EXPECT_TRUE(builder.AddVertex(4, SE3d(), 2).ok());
  const Status duplicate = builder.AddVertex(4, SE3d(), 9);
  EXPECT_EQ(duplicate.message(),
            "f.g2o:9: duplicate vertex id 4 (first at line 2)");
  builder.AddEdge(4, 4, SE3d(), Matrix6d::Identity(), 11);  // a later error
  EXPECT_EQ(builder.status().message(), duplicate.message());
  PoseGraph graph = GraphWithEdges(2, {{0, 1}});
  EXPECT_EQ(builder.Build(&graph).message(), duplicate.message());
  EXPECT_EQ(graph.num_vertices(), 2);  // untouched
}

TEST(PoseGraphBuilderTest, ReferenceErrorsComeInLineOrder) {
  PoseGraphBuilder builder("f.g2o");
  builder.AddVertex(0, SE3d(), 1);
  builder.Fix(8, 2);
  builder.AddEdge(0, 9, SE3d(), Matrix6d::Identity(), 3);
  PoseGraph graph;
  EXPECT_EQ(builder.Build(&graph).message(),
            "f.g2o:2: FIX of unknown vertex 8");
}

TEST(PoseGraphBuilderTest, SymmetrisesAndFlagsInformationThatIsNotDefinite) {
  Matrix6d asymmetric = Matrix6d::Identity();
  asymmetric(0, 3) = 0.4;  // (3, 0) stays 0
  Matrix6d indefinite = Matrix6d::Identity();
  indefinite(0, 3) = indefinite(3, 0) = 2.0;  // blocks fine, whole not
  const PoseGraph graph = BuildGraph(
      Vertices({0, 1}),
      {MakeEdge(0, 1, SE3d(), asymmetric), MakeEdge(1, 0, SE3d(), indefinite)});
  EXPECT_EQ(graph.edges()[0].information(0, 3), 0.2);
  EXPECT_EQ(graph.edges()[0].information(3, 0), 0.2);
  EXPECT_TRUE(graph.edges()[0].information_positive_definite);
  EXPECT_FALSE(graph.edges()[1].information_positive_definite);
}

TEST(PoseGraphBuilderTest, ImpliesVerticesThatOnlyEdgesName) {
  PoseGraphBuilder builder;
  builder.AddVertex(
      5, SE3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(1, 2, 3)));
  builder.AddEdge(9, 5, SE3d(), Matrix6d::Identity());
  builder.AddEdge(2, 9, SE3d(), Matrix6d::Identity());
  builder.ImplyMissingVertices();
  PoseGraph graph;
  ASSERT_TRUE(builder.Build(&graph).ok());
  ASSERT_EQ(graph.num_vertices(), 3);
  EXPECT_EQ(graph.vertices()[1].id, 2);
  EXPECT_EQ(graph.vertices()[2].id, 9);
  EXPECT_EQ(graph.vertices()[2].pose.translation(), Eigen::Vector3d::Zero());
  EXPECT_EQ(graph.ends(1).from, 1);
}

// The implied vertices are counted, and once every vertex has been given a
// pose (a solve's result) none counts as implied any more; a part of the
// graph keeps the count.
TEST(PoseGraphBuilderTest, CountsImpliedVerticesUntilPosesAreGiven) {
  PoseGraph2DBuilder builder("edges");
  builder.AddEdge(0, 1, SE2d(), Eigen::Matrix3d::Identity());
  builder.AddEdge(1, 2, SE2d(), Eigen::Matrix3d::Identity());
  builder.ImplyMissingVertices();
  PoseGraph2D graph;
  ASSERT_TRUE(builder.Build(&graph).ok());
  EXPECT_EQ(graph.implied_vertices(), 3);
  EXPECT_EQ(KeepEdges(graph, {1, 0}).implied_vertices(), 3);
  EXPECT_EQ(graph.WithPoses({SE2d()}).implied_vertices(), 3);  // not all
  EXPECT_EQ(graph.WithPoses(graph.poses()).implied_vertices(), 0);
}

TEST(PoseGraphTest, WithPosesMovesVerticesAndSharesTheRest) {
  const PoseGraph graph = GraphWithEdges(3, {{0, 1}, {1, 2}});
  const SE3d moved(Eigen::Quaterniond(0, 1, 0, 0), Eigen::Vector3d(1, 0, 0));
  const PoseGraph other = graph.WithPoses({SE3d(), moved});
  EXPECT_EQ(other.vertices()[1].pose.translation(), moved.translation());
  EXPECT_EQ(other.vertices()[2].pose.translation(), Eigen::Vector3d::Zero());
  EXPECT_EQ(graph.vertices()[1].pose.translation(), Eigen::Vector3d::Zero());
  EXPECT_EQ(&other.edges(), &graph.edges());  // shared, not copied
  EXPECT_EQ(other.IndexOf(20), 2);
  EXPECT_EQ(other.poses().size(), 3u);
}

TEST(DisjointSetsTest, UnitesSetsTransitivelyAndKeepsTheOthersApart) {
  DisjointSets sets(7);
  for (int x = 0; x < 7; ++x) EXPECT_EQ(sets.Find(x), x);
  sets.Unite(0, 1);
  sets.Unite(2, 3);
  sets.Unite(3, 4);
  sets.Unite(4, 2);  // already one set
  sets.Unite(1, 4);  // {0, 1, 2, 3, 4}
  for (int x = 1; x <= 4; ++x) EXPECT_EQ(sets.Find(x), sets.Find(0));
  EXPECT_NE(sets.Find(5), sets.Find(0));
  EXPECT_NE(sets.Find(5), sets.Find(6));
  EXPECT_EQ(sets.Find(5), 5);
  // A long chain united from its far end stays one set.
  DisjointSets chain(10000);
  for (int x = 9999; x > 0; --x) chain.Unite(x, x - 1);
  for (int x = 0; x < 10000; x += 999) EXPECT_EQ(chain.Find(x), chain.Find(0));
}

TEST(ConnectedComponentsTest, NumbersComponentsByTheirFirstVertex) {
  const PoseGraph graph = GraphWithEdges(7, {{5, 6}, {1, 3}, {3, 0}, {4, 5}});
  std::vector<int> component;
  EXPECT_EQ(ConnectedComponents(graph.topology(), &component), 3);
  EXPECT_THAT(component, ElementsAre(0, 0, 1, 0, 2, 2, 2));
  EXPECT_EQ(ConnectedComponents(PoseGraph().topology()), 0);
}

TEST(ConnectedComponentsTest, LongChainIsOneComponent) {
  std::vector<std::pair<int, int>> edges;
  for (int k = 1; k < 100000; ++k) edges.emplace_back(k, k - 1);
  EXPECT_EQ(ConnectedComponents(GraphWithEdges(100000, edges).topology()), 1);
}

TEST(BreadthFirstForestTest, ReachesEveryVertexParentsFirst) {
  // 0 - 1 - 2, 3 - 4, and 1 - 3; roots 0 and 4.
  const PoseGraph graph = GraphWithEdges(5, {{0, 1}, {1, 2}, {3, 4}, {1, 3}});
  const SpanningForest forest = BreadthFirstForest(graph.topology(), {0, 4});
  EXPECT_EQ(forest.unreached, 0);
  EXPECT_THAT(forest.order, ElementsAre(1, 3, 2));
  EXPECT_THAT(forest.parent_edge, ElementsAre(-1, 0, 1, 2, -1));
  // Without the edge 1 - 3 (masked) and from 0 only: 3 and 4 are unreached.
  const SpanningForest masked =
      BreadthFirstForest(graph.topology(), {0}, EdgeMask{1, 1, 1, 0});
  EXPECT_EQ(masked.unreached, 2);
  EXPECT_EQ(masked.first_unreached, 3);
  EXPECT_THAT(masked.order, ElementsAre(1, 2));
}

TEST(KeepConnectedTest, AddsTheFewestEdgesThatRestoreTheComponents) {
  // Two components: 0-1-2-3 with a cycle 1-2-3, and 4-5.
  const PoseGraph graph =
      GraphWithEdges(6, {{0, 1}, {1, 2}, {2, 3}, {3, 1}, {4, 5}, {0, 2}});
  // Nothing wanted: a spanning forest in edge order.
  EXPECT_THAT(KeepConnected(graph.topology(), {}),
              ElementsAre(1, 1, 1, 0, 1, 0));
  // Wanted edges stay, whether or not they close cycles; 0-1 and 1-2 are
  // not needed once 2-3, 3-1 and 0-2 are wanted, 4-5 is.
  EXPECT_THAT(KeepConnected(graph.topology(), EdgeMask{0, 0, 1, 1, 0, 1}),
              ElementsAre(0, 0, 1, 1, 1, 1));
  // Only usable edges are added (0-1 is not): 0 comes in through 0-2.
  EXPECT_THAT(KeepConnected(graph.topology(), {}, EdgeMask{0, 1, 1, 1, 1, 1}),
              ElementsAre(0, 1, 1, 0, 1, 1));
  // Everything wanted: everything kept.
  EXPECT_THAT(KeepConnected(graph.topology(), EdgeMask(6, 1)),
              ElementsAre(1, 1, 1, 1, 1, 1));
  // The components of the result are the graph's.
  const EdgeMask kept = KeepConnected(graph.topology(), EdgeMask{0, 0, 0, 1});
  std::vector<std::pair<int, int>> edges;
  for (int e = 0; e < graph.num_edges(); ++e)
    if (kept[e]) edges.emplace_back(graph.ends(e).from, graph.ends(e).to);
  EXPECT_EQ(ConnectedComponents(GraphWithEdges(6, edges).topology()), 2);
}

TEST(FreeVerticesTest, NumbersTheVerticesNotHeldAndTheirCouplings) {
  const PoseGraph graph = GraphWithEdges(4, {{0, 1}, {1, 2}, {2, 3}, {3, 1}});
  const FreeVertices free = NumberFreeVertices(4, {0, 2});
  EXPECT_THAT(free.position, ElementsAre(-1, 0, -1, 1));
  EXPECT_THAT(free.vertices, ElementsAre(1, 3));
  EXPECT_THAT(FreeCouplings(graph.topology(), free),
              ElementsAre(std::make_pair(1, 0)));
  EXPECT_TRUE(
      FreeCouplings(graph.topology(), free, EdgeMask{1, 1, 1, 0}).empty());
}

TEST(InformationTest, PositiveDefinitenessSurvivesExtremeScales) {
  EXPECT_TRUE(
      IsPositiveDefinite(Eigen::Matrix3d(1e300 * Eigen::Matrix3d::Identity())));
  EXPECT_TRUE(IsPositiveDefinite(
      Eigen::Matrix3d(1e-300 * Eigen::Matrix3d::Identity())));
  Eigen::Matrix3d huge = Eigen::Matrix3d::Constant(1e308);
  huge.diagonal().setConstant(1.7e308);
  EXPECT_TRUE(IsPositiveDefinite(huge));
  huge(0, 1) = huge(1, 0) = 1.7e308;  // singular leading 2×2 block
  EXPECT_FALSE(IsPositiveDefinite(huge));
  EXPECT_FALSE(IsPositiveDefinite(Eigen::Matrix3d(Eigen::Matrix3d::Zero())));
  EXPECT_FALSE(IsPositiveDefinite(Matrix6d(-Matrix6d::Identity())));
  EXPECT_TRUE(IsPositiveDefinite(Eigen::Matrix<double, 1, 1>(2.0)));
}

TEST(InformationTest, NearestPositiveDefiniteFloorsTheEigenvalues) {
  Matrix6d indefinite = Matrix6d::Identity();
  indefinite(0, 3) = indefinite(3, 0) = 2.0;  // eigenvalues 3, 1, …, −1
  const Matrix6d fixed = NearestPositiveDefinite(indefinite);
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eigen(fixed);
  EXPECT_NEAR(eigen.eigenvalues().minCoeff(),
              kInformationClampRelativeFloor * 3.0, 1e-12);
  EXPECT_NEAR(eigen.eigenvalues().maxCoeff(), 3.0, 1e-12);
  EXPECT_TRUE(IsPositiveDefinite(fixed));
  // A positive-definite matrix whose eigenvalues are above the floor is
  // its own nearest one.
  Matrix6d good = Matrix6d::Identity();
  good(1, 4) = good(4, 1) = 0.5;
  EXPECT_LT((NearestPositiveDefinite(good) - good).norm(), 1e-14);
}

TEST(InformationTest, NearestPositiveDefiniteChangesOnlyTheNegativeDirection) {
  Matrix6d m = Matrix6d::Identity() * 10;
  m(0, 3) = m(3, 0) = 20.0;  // eigenvalues 30 and −10 in that plane
  const Matrix6d c = NearestPositiveDefinite(m);
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eigen(c);
  EXPECT_GE(eigen.eigenvalues().minCoeff(),
            kInformationClampRelativeFloor * 30 * (1 - 1e-9));
  EXPECT_TRUE(Eigen::LLT<Matrix6d>(c).info() == Eigen::Success);
  // A positive-definite matrix is unchanged.
  EXPECT_LT((NearestPositiveDefinite(Matrix6d::Identity() * 3) -
             Matrix6d::Identity() * 3)
                .norm(),
            1e-14);
  // Only the negative direction u = (e0 − e3)/√2 changed: m + 10 uuᵀ (to the
  // floor).
  EXPECT_NEAR(c(0, 0), 15.0, 1e-4);
  EXPECT_NEAR(c(0, 3), 15.0, 1e-4);
  EXPECT_NEAR(c(1, 1), 10.0, 1e-12);
}

enum class Colour { kRed, kDarkBlue };

}  // namespace

template <>
struct EnumNames<Colour> {
  static constexpr std::array<EnumName<Colour>, 2> kTable{
      {{Colour::kRed, "red"}, {Colour::kDarkBlue, "dark_blue"}}};
};

namespace {

TEST(EnumNamesTest, OneTableGivesNamesParsingAndTheList) {
  EXPECT_EQ(NameOf(Colour::kDarkBlue), "dark_blue");
  EXPECT_EQ(NameOf(static_cast<Colour>(7)), "unknown");
  Colour colour = Colour::kRed;
  EXPECT_TRUE(ParseName("dark_blue", &colour));
  EXPECT_EQ(colour, Colour::kDarkBlue);
  EXPECT_FALSE(ParseName("Red", &colour));
  EXPECT_EQ(colour, Colour::kDarkBlue);
  EXPECT_EQ(NameList<Colour>(), "red, dark_blue");
  EXPECT_EQ(NameList<Colour>(" | "), "red | dark_blue");
  const Status bad = ParseOption("--colour", "green", &colour);
  EXPECT_EQ(bad.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(bad.message(),
            "unknown value 'green' for --colour (expected red, dark_blue)");
}

TEST(StatusTest, CarriesCodeMessageAndSuggestion) {
  EXPECT_TRUE(Status().ok());
  const Status s = InvalidInputError("g: two components")
                       .WithSuggestedOption("fix_each_component=true")
                       .WithPrefix("solve: ");
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_EQ(s.message(), "solve: g: two components");
  EXPECT_EQ(s.suggested_option(), "fix_each_component=true");
  EXPECT_EQ(StatusCodeName(IoError("x").code()), "I/O error");
}

}  // namespace
}  // namespace liegraph
