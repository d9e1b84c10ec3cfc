// Planar g2o files (VERTEX_SE2 / EDGE_SE2) through ParseG2o, ParseAnyG2o and
// ReadG2o: the information's upper-triangle placement, angle normalisation,
// the quirks the 3-D reader tolerates, every rejected input with its
// file:line, one dimension per file, edge-only files (vertices implied by
// the edges, in both dimensions), exact write → read round trips and the
// TUM trajectory of a planar graph.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "liegraph/core/pose_graph_builder.h"
#include "liegraph/datasets/g2o.h"
#include "test_util.h"

namespace liegraph {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::Not;
using ::testing::StartsWith;
using testing_util::FileContents;
using testing_util::TempDir;
using testing_util::WriteText;

constexpr double kPi = 3.14159265358979323846;

// The upper triangle of the 3×3 identity, as 6 g2o fields.
constexpr const char* kIdentity3 = "1 0 0 1 0 1";

std::string Vertex2(int64_t id, const std::string& pose = "0 0 0") {
  return "VERTEX_SE2 " + std::to_string(id) + " " + pose + "\n";
}

std::string Edge2(int64_t from, int64_t to,
                  const std::string& information = kIdentity3,
                  const std::string& pose = "1 0 0") {
  return "EDGE_SE2 " + std::to_string(from) + " " + std::to_string(to) + " " +
         pose + " " + information + "\n";
}

// Two vertices and one edge between them.
std::string MinimalPlanar() {
  return Vertex2(0) + Vertex2(1, "1 0 0") + Edge2(0, 1);
}

Status Parse2(const std::string& text, PoseGraph2D* graph,
              G2oReadReport* report = nullptr) {
  std::istringstream in(text);
  return ParseG2o(in, "in.g2o", graph, report);
}

Status ParseAny(const std::string& text, AnyPoseGraph* graph,
                G2oReadReport* report = nullptr) {
  std::istringstream in(text);
  return ParseAnyG2o(in, "in.g2o", graph, report);
}

std::string Printf17g(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.17g", value);
  return buffer;
}

// "" when the two planar graphs have the same vertices, edges (ends,
// measurements, information, flags) and fixed set, every double compared
// with ==; otherwise the first difference.
std::string PlanarDifference(const PoseGraph2D& a, const PoseGraph2D& b) {
  auto same_pose = [](const SE2d& p, const SE2d& q) {
    return p.angle() == q.angle() && p.translation() == q.translation();
  };
  if (a.num_vertices() != b.num_vertices()) return "vertex counts differ";
  for (int k = 0; k < a.num_vertices(); ++k) {
    if (a.vertices()[k].id != b.vertices()[k].id)
      return "vertex " + std::to_string(k) + ": ids differ";
    if (!same_pose(a.vertices()[k].pose, b.vertices()[k].pose))
      return "vertex " + std::to_string(k) + ": poses differ";
  }
  if (a.num_edges() != b.num_edges()) return "edge counts differ";
  for (int k = 0; k < a.num_edges(); ++k) {
    const Edge2D &x = a.edges()[k], &y = b.edges()[k];
    if (x.from != y.from || x.to != y.to)
      return "edge " + std::to_string(k) + ": ends differ";
    if (!same_pose(x.measurement, y.measurement))
      return "edge " + std::to_string(k) + ": measurements differ";
    if (x.information != y.information)
      return "edge " + std::to_string(k) + ": information differs";
    if (x.information_positive_definite != y.information_positive_definite)
      return "edge " + std::to_string(k) + ": flags differ";
  }
  if (a.fixed() != b.fixed()) return "fixed vertices differ";
  if (a.implied_vertices() != b.implied_vertices())
    return "implied vertex counts differ";
  return "";
}

// ---------------------------------------------------------------- accepted

TEST(G2oPlanarReadTest, ReadsVerticesEdgesAndTheUpperTriangle) {
  const std::string text = Vertex2(0) + Vertex2(1, "1 2 0.5") +
                           Edge2(0, 1, "11 12 13 22 23 33", "0.5 -1.25 0.75");
  PoseGraph2D graph;
  G2oReadReport report;
  const Status status = Parse2(text, &graph, &report);
  ASSERT_TRUE(status.ok()) << status.message();
  ASSERT_EQ(graph.num_vertices(), 2);
  ASSERT_EQ(graph.num_edges(), 1);
  EXPECT_EQ(graph.vertices()[1].id, 1);
  EXPECT_EQ(graph.vertices()[1].pose.translation(), Eigen::Vector2d(1, 2));
  EXPECT_EQ(graph.vertices()[1].pose.angle(), 0.5);
  const Edge2D& edge = graph.edges()[0];
  EXPECT_EQ(edge.from, 0);
  EXPECT_EQ(edge.to, 1);
  EXPECT_EQ(edge.line, 3);
  EXPECT_EQ(edge.measurement.translation(), Eigen::Vector2d(0.5, -1.25));
  EXPECT_EQ(edge.measurement.angle(), 0.75);
  // I11 I12 I13 I22 I23 I33, row by row, mirrored below the diagonal.
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col)
      EXPECT_EQ(edge.information(row, col),
                10 * (std::min(row, col) + 1) + std::max(row, col) + 1)
          << row << "," << col;
  // Its leading minors are 11, 98 and 873: positive definite.
  EXPECT_TRUE(edge.information_positive_definite);
  EXPECT_EQ(graph.source(), "in.g2o");
  EXPECT_EQ(graph.implied_vertices(), 0);
  EXPECT_EQ(report.components, 1);
  EXPECT_EQ(report.implied_vertices, 0);
  EXPECT_THAT(report.warnings, IsEmpty());
}

TEST(G2oPlanarReadTest, ParseAnyG2oTellsTheDimension) {
  AnyPoseGraph planar;
  ASSERT_TRUE(ParseAny(MinimalPlanar(), &planar).ok());
  EXPECT_EQ(planar.dimension, 2);
  EXPECT_EQ(planar.graph2d.num_edges(), 1);
  EXPECT_EQ(planar.graph3d.num_vertices(), 0);
  AnyPoseGraph spatial;
  ASSERT_TRUE(ParseAny(testing_util::MinimalGraph(), &spatial).ok());
  EXPECT_EQ(spatial.dimension, 3);
  EXPECT_EQ(spatial.graph3d.num_edges(), 1);
  EXPECT_EQ(spatial.graph2d.num_vertices(), 0);
}

TEST(G2oPlanarReadTest, NormalisesAnglesIntoMinusPiPi) {
  const std::string text =
      Vertex2(0, "0 0 4") + Vertex2(1, "0 0 -3.141592653589793") +
      Vertex2(2, "0 0 3.141592653589793") + Vertex2(3, "0 0 -7") +
      Vertex2(4, "0 0 1e10") + Vertex2(5, "0 0 -1e300") +
      Vertex2(6, "0 0 9.42477796076938") + Edge2(0, 1) + Edge2(1, 2) +
      Edge2(2, 3, kIdentity3, "0 0 10") + Edge2(3, 4, kIdentity3, "0 0 -4") +
      Edge2(4, 5) + Edge2(5, 6);
  PoseGraph2D graph;
  ASSERT_TRUE(Parse2(text, &graph).ok());
  const double expected[] = {4 - 2 * kPi, kPi, kPi, -7 + 2 * kPi};
  for (int k = 0; k < 4; ++k)
    EXPECT_NEAR(graph.vertices()[k].pose.angle(), expected[k], 1e-15) << k;
  // −π itself is stored as π, the end of the range that belongs to it.
  EXPECT_EQ(graph.vertices()[1].pose.angle(), kPi);
  EXPECT_EQ(graph.vertices()[2].pose.angle(), kPi);
  // Far-out angles land in the range too, with their sine and cosine kept.
  for (int k = 0; k < graph.num_vertices(); ++k) {
    const double angle = graph.vertices()[k].pose.angle();
    EXPECT_GT(angle, -kPi) << k;
    EXPECT_LE(angle, kPi) << k;
  }
  EXPECT_NEAR(std::sin(graph.vertices()[4].pose.angle()), std::sin(1e10), 1e-6);
  EXPECT_NEAR(std::cos(graph.vertices()[4].pose.angle()), std::cos(1e10), 1e-6);
  EXPECT_NEAR(std::abs(graph.vertices()[6].pose.angle()), kPi, 1e-14);  // 3π
  EXPECT_NEAR(graph.edges()[2].measurement.angle(), 10 - 4 * kPi, 1e-15);
  EXPECT_NEAR(graph.edges()[3].measurement.angle(), -4 + 2 * kPi, 1e-15);
}

TEST(G2oPlanarReadTest, AcceptsRunsOfSpacesAndTabs) {
  const std::string text =
      "VERTEX_SE2\t0  0 0\t\t0\n"
      "  VERTEX_SE2 1   1 0 0   \n"
      "EDGE_SE2 0\t1 1 0 0  1 0 0\t1 0 1\t\n";
  PoseGraph2D graph;
  ASSERT_TRUE(Parse2(text, &graph).ok());
  EXPECT_EQ(graph.num_vertices(), 2);
  ASSERT_EQ(graph.num_edges(), 1);
  EXPECT_EQ(graph.edges()[0].information, Eigen::Matrix3d::Identity());
}

TEST(G2oPlanarReadTest, AcceptsCrlfLineEnds) {
  std::string text;
  for (const char c : MinimalPlanar()) {
    if (c == '\n') text += '\r';
    text += c;
  }
  PoseGraph2D graph;
  G2oReadReport report;
  ASSERT_TRUE(Parse2(text, &graph, &report).ok());
  EXPECT_EQ(graph.vertices()[1].pose.translation()(0), 1.0);
  EXPECT_EQ(graph.edges()[0].information(2, 2), 1.0);
  EXPECT_THAT(report.warnings, IsEmpty());
}

TEST(G2oPlanarReadTest, AcceptsMissingFinalNewline) {
  std::string text = Vertex2(0) + Vertex2(1) + Edge2(0, 1, "1 0 0 1 0 7");
  text.pop_back();
  PoseGraph2D graph;
  ASSERT_TRUE(Parse2(text, &graph).ok());
  ASSERT_EQ(graph.num_edges(), 1);
  EXPECT_EQ(graph.edges()[0].information(2, 2), 7.0);  // the last field
}

TEST(G2oPlanarReadTest, AcceptsBlankLinesAndComments) {
  const std::string text = "# a whole-line comment\n\n   \n\t\n" + Vertex2(0) +
                           "VERTEX_SE2 1 1 0 0 # trailing\n" +
                           "   # indented comment\n" + "EDGE_SE2 0 1 1 0 0 " +
                           kIdentity3 + "#glued\n\n";
  PoseGraph2D graph;
  G2oReadReport report;
  ASSERT_TRUE(Parse2(text, &graph, &report).ok());
  EXPECT_EQ(graph.num_vertices(), 2);
  ASSERT_EQ(graph.num_edges(), 1);
  EXPECT_EQ(graph.edges()[0].line, 8);
  EXPECT_EQ(graph.edges()[0].information(2, 2), 1.0);
  EXPECT_THAT(report.warnings, IsEmpty());
}

TEST(G2oPlanarReadTest, AcceptsEdgesAndFixBeforeTheirVertices) {
  const std::string text =
      Edge2(7, -3) + "FIX -3\n" + Vertex2(7) + Vertex2(-3, "1 1 1");
  PoseGraph2D graph;
  ASSERT_TRUE(Parse2(text, &graph).ok());
  ASSERT_EQ(graph.num_vertices(), 2);
  EXPECT_EQ(graph.vertices()[0].id, 7);  // file order is kept
  EXPECT_EQ(graph.IndexOf(-3), 1);
  EXPECT_THAT(graph.fixed(), ElementsAre(1));
  EXPECT_EQ(graph.ends(0).from, 0);
  EXPECT_EQ(graph.ends(0).to, 1);
}

TEST(G2oPlanarReadTest, ReadsFixWithSeveralIdsAndSeveralLines) {
  const std::string text = Vertex2(0) + Vertex2(1) + Vertex2(2) + Edge2(0, 1) +
                           Edge2(1, 2) + "FIX 0 2\nFIX 2\n";
  PoseGraph2D graph;
  ASSERT_TRUE(Parse2(text, &graph).ok());
  EXPECT_THAT(graph.fixed(), ElementsAre(0, 2));
}

TEST(G2oPlanarReadTest, SkipsUnknownTagsWithOneWarningPerTag) {
  const std::string text = Vertex2(0) + "VERTEX_XY 5 1 2\n" + Vertex2(1) +
                           "VERTEX_XY 6 1 2\n" + Edge2(0, 1);
  PoseGraph2D graph;
  G2oReadReport report;
  ASSERT_TRUE(Parse2(text, &graph, &report).ok());
  EXPECT_EQ(graph.num_vertices(), 2);
  EXPECT_THAT(report.warnings,
              ElementsAre("in.g2o: 2 lines with unknown tag 'VERTEX_XY' "
                          "skipped (first at line 2)"));
}

TEST(G2oPlanarReadTest, FlagsInformationThatIsNotPositiveDefinite) {
  // Translation block I, angle entry 1, and a coupling of 2 between x and
  // θ: eigenvalues 1 ± 2.
  const std::string coupled = "1 0 2 1 0 1";
  const std::string text =
      Vertex2(0) + Vertex2(1) + Vertex2(2) + Edge2(0, 1) + Edge2(1, 2, coupled);
  PoseGraph2D graph;
  G2oReadReport report;
  ASSERT_TRUE(Parse2(text, &graph, &report).ok());
  EXPECT_TRUE(graph.edges()[0].information_positive_definite);
  EXPECT_FALSE(graph.edges()[1].information_positive_definite);
  EXPECT_EQ(graph.edges()[1].information(2, 0), 2.0);
  EXPECT_EQ(report.information_not_positive_definite, 1);
  EXPECT_THAT(report.warnings,
              ElementsAre("in.g2o: 1 edge has a 3x3 information matrix that "
                          "is not positive definite although its translation "
                          "block and angle entry are (first at line 5)"));
}

TEST(G2oPlanarReadTest, ReportsDisconnectedGraphs) {
  const std::string text = Vertex2(0) + Vertex2(1) + Vertex2(2) + Vertex2(3) +
                           Edge2(0, 1) + Edge2(2, 3);
  PoseGraph2D graph;
  G2oReadReport report;
  ASSERT_TRUE(Parse2(text, &graph, &report).ok());
  EXPECT_EQ(report.components, 2);
  EXPECT_THAT(report.warnings,
              ElementsAre("in.g2o: the graph has 2 connected components"));
}

// ---------------------------------------------------------- edge-only files

TEST(G2oEdgeOnlyTest, PlanarVerticesAreImpliedAtTheIdentityInIdOrder) {
  const std::string text =
      Edge2(5, 2, kIdentity3, "1 2 0.5") + Edge2(2, 9) + Edge2(9, 5);
  PoseGraph2D graph;
  G2oReadReport report;
  const Status status = Parse2(text, &graph, &report);
  ASSERT_TRUE(status.ok()) << status.message();
  ASSERT_EQ(graph.num_vertices(), 3);
  EXPECT_EQ(graph.vertices()[0].id, 2);
  EXPECT_EQ(graph.vertices()[1].id, 5);
  EXPECT_EQ(graph.vertices()[2].id, 9);
  for (const Vertex2D& vertex : graph.vertices()) {
    EXPECT_EQ(vertex.pose.angle(), 0.0) << vertex.id;
    EXPECT_EQ(vertex.pose.translation(), Eigen::Vector2d::Zero()) << vertex.id;
  }
  EXPECT_EQ(graph.IndexOf(5), 1);
  EXPECT_EQ(graph.ends(0).from, 1);
  EXPECT_EQ(graph.ends(0).to, 0);
  EXPECT_EQ(graph.edges()[0].measurement.angle(), 0.5);
  EXPECT_EQ(graph.implied_vertices(), 3);
  EXPECT_EQ(report.implied_vertices, 3);
  EXPECT_EQ(report.components, 1);
  EXPECT_THAT(report.warnings,
              ElementsAre("in.g2o: no VERTEX_SE2 lines: 3 vertices implied by "
                          "the edges (no initial guess)"));
}

TEST(G2oEdgeOnlyTest, SpatialVerticesAreImpliedAtTheIdentityInIdOrder) {
  const std::string text = testing_util::EdgeLine(10, 4) +
                           testing_util::EdgeLine(4, 7) +
                           testing_util::EdgeLine(7, 11);
  std::istringstream in(text);
  PoseGraph graph;
  G2oReadReport report;
  const Status status = ParseG2o(in, "in.g2o", &graph, &report);
  ASSERT_TRUE(status.ok()) << status.message();
  ASSERT_EQ(graph.num_vertices(), 4);
  const int64_t ids[] = {4, 7, 10, 11};
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(graph.vertices()[k].id, ids[k]);
    EXPECT_EQ(graph.vertices()[k].pose.Matrix(), Eigen::Matrix4d::Identity());
  }
  EXPECT_EQ(graph.implied_vertices(), 4);
  EXPECT_EQ(report.implied_vertices, 4);
  EXPECT_THAT(report.warnings,
              ElementsAre("in.g2o: no VERTEX_SE3:QUAT lines: 4 vertices "
                          "implied by the edges (no initial guess)"));
}

TEST(G2oEdgeOnlyTest, FixNamesAnImpliedVertex) {
  PoseGraph2D graph;
  ASSERT_TRUE(Parse2("FIX 3\n" + Edge2(1, 3) + Edge2(3, 8), &graph).ok());
  EXPECT_THAT(graph.fixed(), ElementsAre(graph.IndexOf(3)));
  EXPECT_EQ(graph.IndexOf(3), 1);
  // A FIX of an id no edge names is still an unknown vertex.
  const Status status = Parse2(Edge2(1, 3) + "FIX 4\n", &graph);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.message(), "in.g2o:2: FIX of unknown vertex 4");
}

TEST(G2oEdgeOnlyTest, OnlyAFileWithoutVertexLinesImpliesVertices) {
  // One vertex line: the other ids the edges name are unknown vertices.
  PoseGraph2D graph;
  const Status status = Parse2(Vertex2(1) + Edge2(1, 3), &graph);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.message(), "in.g2o:2: edge 1 -> 3: unknown vertex 3");
}

TEST(G2oEdgeOnlyTest, ImpliedVerticesSurviveARoundTripAsVertexLines) {
  PoseGraph2D graph;
  ASSERT_TRUE(Parse2(Edge2(1, 0) + Edge2(0, 2), &graph).ok());
  const std::string text = FormatG2o(graph);
  EXPECT_THAT(text, StartsWith("VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 0 0 0\n"
                               "VERTEX_SE2 2 0 0 0\nEDGE_SE2 1 0 "));
  PoseGraph2D again;
  G2oReadReport report;
  ASSERT_TRUE(Parse2(text, &again, &report).ok());
  EXPECT_EQ(again.implied_vertices(), 0);  // written out: no longer implied
  EXPECT_THAT(report.warnings, IsEmpty());
}

// ---------------------------------------------------------------- rejected

// Parses `text` as a planar graph, which must fail; checks that the message
// starts with `location`, contains `reason`, is one line, and that *graph
// is left untouched.
void ExpectRejected(const std::string& text, const std::string& location,
                    const std::string& reason) {
  PoseGraph2D graph;
  PoseGraph2DBuilder builder("sentinel");
  builder.AddVertex(77, SE2d(0.5, Eigen::Vector2d(1, 2)));
  ASSERT_TRUE(builder.Build(&graph).ok());
  const Status status = Parse2(text, &graph);
  ASSERT_FALSE(status.ok()) << text;
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(status.message(), StartsWith(location)) << text;
  EXPECT_THAT(status.message(), HasSubstr(reason)) << text;
  EXPECT_THAT(status.message(), Not(HasSubstr("\n")));
  ASSERT_EQ(graph.num_vertices(), 1);
  EXPECT_EQ(graph.vertices()[0].id, 77);
  EXPECT_EQ(graph.source(), "sentinel");
  // ParseAnyG2o says the same.
  AnyPoseGraph any;
  EXPECT_EQ(ParseAny(text, &any).message(), status.message());
  EXPECT_EQ(any.dimension, 0);
}

TEST(G2oPlanarRejectTest, WrongFieldCounts) {
  ExpectRejected(Vertex2(0) + "VERTEX_SE2 1 0 0\n", "in.g2o:2: ",
                 "VERTEX_SE2 needs 4 values after the tag (id x y theta), "
                 "found 3");
  ExpectRejected(Vertex2(0) + "VERTEX_SE2 1 0 0 0 5\n",
                 "in.g2o:2: ", "found 5");
  ExpectRejected(MinimalPlanar() + "EDGE_SE2 0 1 1 0 0 1 0 0 1 0\n",
                 "in.g2o:4: ",
                 "EDGE_SE2 needs 11 values after the tag (i j x y theta and 6 "
                 "information entries), found 10");
  ExpectRejected(MinimalPlanar() + "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1 1\n",
                 "in.g2o:4: ", "needs 11 values");
  ExpectRejected(MinimalPlanar() + "FIX\n",
                 "in.g2o:4: ", "FIX needs at least one vertex id");
}

TEST(G2oPlanarRejectTest, TextWhereANumberIsExpectedNamesTheField) {
  ExpectRejected(Vertex2(0) + Vertex2(1, "1.0abc 0 0"),
                 "in.g2o:2: ", "field x ('1.0abc') is not a number");
  ExpectRejected(Vertex2(0, "0 y 0"),
                 "in.g2o:1: ", "field y ('y') is not a number");
  ExpectRejected(Vertex2(0, "0 0 pi"),
                 "in.g2o:1: ", "field theta ('pi') is not a number");
  ExpectRejected(MinimalPlanar() + Edge2(0, 1, kIdentity3, "1 0 0x1"),
                 "in.g2o:4: ", "field theta ('0x1') is not a number");
  ExpectRejected(MinimalPlanar() + Edge2(0, 1, "1 0 0 1 one 1"),
                 "in.g2o:4: ", "field I(1,2) ('one') is not a number");
  ExpectRejected(MinimalPlanar() + Edge2(0, 1, "1 0 0 1 0 1,0"),
                 "in.g2o:4: ", "field I(2,2) ('1,0') is not a number");
  ExpectRejected(Vertex2(0) + "VERTEX_SE2 1.5 0 0 0\n",
                 "in.g2o:2: ", "vertex id '1.5' is not an integer");
  ExpectRejected(MinimalPlanar() + "EDGE_SE2 0 b 1 0 0 1 0 0 1 0 1\n",
                 "in.g2o:4: ", "edge vertex id 'b' is not an integer");
}

TEST(G2oPlanarRejectTest, NanAndInfinity) {
  ExpectRejected(Vertex2(0, "nan 0 0"),
                 "in.g2o:1: ", "field x ('nan') is not finite");
  ExpectRejected(Vertex2(0, "0 0 -inf"),
                 "in.g2o:1: ", "field theta ('-inf') is not finite");
  ExpectRejected(MinimalPlanar() + Edge2(0, 1, "1 0 0 1 0 NaN"),
                 "in.g2o:4: ", "field I(2,2) ('NaN') is not finite");
  ExpectRejected(Vertex2(0, "0 0 1e999"),
                 "in.g2o:1: ", "field theta ('1e999') is out of range");
}

TEST(G2oPlanarRejectTest, InformationBlocksThatAreNotPositiveDefinite) {
  const std::string translation =
      "the translation block of the information matrix is not positive "
      "definite";
  const std::string rotation =
      "the rotation block of the information matrix is not positive definite";
  ExpectRejected(MinimalPlanar() + Edge2(0, 1, "-1 0 0 1 0 1"),
                 "in.g2o:4: ", "edge 0 -> 1: " + translation);
  // Indefinite with a positive diagonal, and singular.
  ExpectRejected(MinimalPlanar() + Edge2(0, 1, "1 2 0 1 0 1"),
                 "in.g2o:4: ", translation);
  ExpectRejected(MinimalPlanar() + Edge2(0, 1, "1 1 0 1 0 1"),
                 "in.g2o:4: ", translation);
  // The angle entry: zero and negative.
  ExpectRejected(MinimalPlanar() + Edge2(0, 1, "1 0 0 1 0 0"),
                 "in.g2o:4: ", "edge 0 -> 1: " + rotation);
  ExpectRejected(MinimalPlanar() + Edge2(0, 1, "1 0 0 1 0 -5"),
                 "in.g2o:4: ", rotation);
  ExpectRejected(MinimalPlanar() + Edge2(0, 1, "0 0 0 0 0 0"),
                 "in.g2o:4: ", translation);
}

TEST(G2oPlanarRejectTest, DuplicateVertexId) {
  ExpectRejected(MinimalPlanar() + Vertex2(1, "5 5 5"),
                 "in.g2o:4: ", "duplicate vertex id 1 (first at line 2)");
}

TEST(G2oPlanarRejectTest, SelfLoop) {
  ExpectRejected(MinimalPlanar() + Edge2(1, 1),
                 "in.g2o:4: ", "edge 1 -> 1 is a self-loop");
}

TEST(G2oPlanarRejectTest, EdgeToUnknownVertex) {
  ExpectRejected(MinimalPlanar() + Edge2(0, 7) + Edge2(8, 1),
                 "in.g2o:4: ", "edge 0 -> 7: unknown vertex 7");
  ExpectRejected(Edge2(3, 1) + Vertex2(0) + Vertex2(1),
                 "in.g2o:1: ", "edge 3 -> 1: unknown vertex 3");
  ExpectRejected(MinimalPlanar() + "FIX 0 9\n",
                 "in.g2o:4: ", "FIX of unknown vertex 9");
}

TEST(G2oPlanarRejectTest, NoEdges) {
  ExpectRejected(Vertex2(0) + Vertex2(1), "in.g2o: ", "no EDGE_SE2 edges");
}

TEST(G2oPlanarRejectTest, MixedDimensionsEitherWay) {
  const std::string spatial_first =
      testing_util::VertexLine(0) + testing_util::VertexLine(1) + Edge2(0, 1);
  ExpectRejected(spatial_first, "in.g2o:3: ", "");
  PoseGraph2D planar;
  EXPECT_EQ(Parse2(spatial_first, &planar).message(),
            "in.g2o:3: EDGE_SE2 in a 3-D file (line 1 is VERTEX_SE3:QUAT): a "
            "file holds poses of one dimension");
  const std::string planar_first =
      "# comment\n" + Vertex2(0) + testing_util::VertexLine(1);
  ExpectRejected(planar_first, "in.g2o:3: ", "");
  EXPECT_EQ(
      Parse2(planar_first, &planar).message(),
      "in.g2o:3: VERTEX_SE3:QUAT in a planar file (line 2 is VERTEX_SE2): "
      "a file holds poses of one dimension");
  // An edge line sets the dimension as well as a vertex line, and the
  // message is the same whichever graph type is asked for.
  const std::string edge_first = Edge2(0, 1) + testing_util::EdgeLine(0, 1);
  PoseGraph spatial;
  std::istringstream in(edge_first);
  EXPECT_EQ(ParseG2o(in, "in.g2o", &spatial).message(),
            "in.g2o:2: EDGE_SE3:QUAT in a planar file (line 1 is EDGE_SE2): a "
            "file holds poses of one dimension");
}

TEST(G2oPlanarRejectTest, EachGraphTypeRefusesTheOtherDimension) {
  TempDir dir;
  const std::string planar = dir.File("planar.g2o");
  const std::string spatial = dir.File("spatial.g2o");
  WriteText(planar, MinimalPlanar());
  WriteText(spatial, testing_util::MinimalGraph());
  PoseGraph graph3d;
  Status status = ReadG2o(planar, &graph3d);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_EQ(status.message(),
            planar +
                ": a planar graph (VERTEX_SE2/EDGE_SE2), not a 3-D one: read "
                "it as a PoseGraph2D");
  EXPECT_EQ(graph3d.num_vertices(), 0);
  PoseGraph2D graph2d;
  status = ReadG2o(spatial, &graph2d);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_EQ(status.message(),
            spatial +
                ": a 3-D graph (VERTEX_SE3:QUAT/EDGE_SE3:QUAT), not a planar "
                "one: read it as a PoseGraph");
  EXPECT_EQ(graph2d.num_vertices(), 0);
  // Each reads its own.
  ASSERT_TRUE(ReadG2o(planar, &graph2d).ok());
  EXPECT_EQ(graph2d.source(), planar);
  ASSERT_TRUE(ReadG2o(spatial, &graph3d).ok());
  AnyPoseGraph any;
  ASSERT_TRUE(ReadAnyG2o(planar, &any).ok());
  EXPECT_EQ(any.dimension, 2);
}

TEST(G2oPlanarRejectTest, ReadG2oNamesTheFileInLineErrors) {
  TempDir dir;
  const std::string path = dir.File("bad.g2o");
  WriteText(path, Vertex2(0) + Vertex2(0));
  PoseGraph2D graph;
  const Status status = ReadG2o(path, &graph);
  EXPECT_EQ(status.message(),
            path + ":2: duplicate vertex id 0 (first at line 1)");
}

// ------------------------------------------------------------- round trips

TEST(G2oPlanarWriteTest, FormatsVerticesFixAndUpperTriangle) {
  const std::string text = Vertex2(4, "0.5 -2 0.25") + Vertex2(9) +
                           Edge2(4, 9, "1 0.25 0.5 2 0.75 3", "1 2 -0.5") +
                           "FIX 9\n";
  PoseGraph2D graph;
  ASSERT_TRUE(Parse2(text, &graph).ok());
  EXPECT_EQ(FormatG2o(graph),
            "VERTEX_SE2 4 0.5 -2 0.25\n"
            "VERTEX_SE2 9 0 0 0\n"
            "FIX 9\n"
            "EDGE_SE2 4 9 1 2 -0.5 1 0.25 0.5 2 0.75 3\n");
}

TEST(G2oPlanarWriteTest, WriteThenReadIsExact) {
  const std::string text = "# quirks\r\n" + Vertex2(10, "0.1 0.2 5") +
                           Vertex2(-4, "1e-5 2 -3.141592653589793") +
                           Vertex2(7, "3 4 0.3") +
                           Edge2(10, -4, "1 0 2 1 0 1", "0.3 0.2 -4") +
                           Edge2(-4, 7, "2 0.1 0.01 3 0.02 40", "1 1 3.1") +
                           "FIX 7 10\nUNKNOWN_TAG 1\n";
  PoseGraph2D first;
  ASSERT_TRUE(Parse2(text, &first).ok());
  TempDir dir;
  const std::string path = dir.File("out.g2o");
  ASSERT_TRUE(WriteG2o(first, path).ok());
  PoseGraph2D second;
  ASSERT_TRUE(ReadG2o(path, &second).ok());
  EXPECT_EQ(PlanarDifference(first, second), "");
  EXPECT_EQ(FormatG2o(second), FileContents(path));
  EXPECT_FALSE(second.edges()[0].information_positive_definite);
  EXPECT_THAT(second.fixed(), ElementsAre(0, 2));
  EXPECT_EQ(second.vertices()[1].pose.angle(), kPi);
}

TEST(G2oPlanarWriteTest, RoundTripIsExactForManyRandomValues) {
  std::mt19937_64 engine(5);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::string text;
  const int n = 500;
  for (int k = 0; k < n; ++k) {
    text += "VERTEX_SE2 " + std::to_string(3 * k + 1);
    text += " " + Printf17g(100 * uniform(engine));
    text += " " + Printf17g(100 * uniform(engine));
    text += " " + Printf17g(kPi * uniform(engine)) + "\n";
  }
  for (int k = 1; k < n; ++k) {
    Eigen::Matrix3d a;
    for (int c = 0; c < 9; ++c) a(c) = uniform(engine);
    const Eigen::Matrix3d information =
        a * a.transpose() + 0.1 * Eigen::Matrix3d::Identity();
    text += "EDGE_SE2 " + std::to_string(3 * (k - 1) + 1) + " " +
            std::to_string(3 * k + 1);
    for (int c = 0; c < 3; ++c) text += " " + Printf17g(uniform(engine));
    for (int r = 0; r < 3; ++r)
      for (int c = r; c < 3; ++c) text += " " + Printf17g(information(r, c));
    text += "\n";
  }
  PoseGraph2D first;
  ASSERT_TRUE(Parse2(text + "FIX 4\n", &first).ok());
  // The text was written the way FormatG2o writes (17 digits, FIX after
  // the vertices) except for FIX's place, so the formatted text is the
  // input with the FIX line moved.
  std::string vertices = text.substr(0, text.find("EDGE_SE2"));
  EXPECT_EQ(FormatG2o(first),
            vertices + "FIX 4\n" + text.substr(vertices.size()));
  PoseGraph2D second;
  ASSERT_TRUE(Parse2(FormatG2o(first), &second).ok());
  EXPECT_EQ(PlanarDifference(first, second), "");
}

TEST(G2oPlanarWriteTest, RefusesPosesTheReaderWouldReject) {
  TempDir dir;
  const std::string path = dir.File("out.g2o");
  WriteText(path, "old contents\n");
  PoseGraph2D graph;
  ASSERT_TRUE(Parse2(MinimalPlanar(), &graph).ok());
  const PoseGraph2D moved =
      graph.WithPoses({SE2d(), SE2d(std::nan(""), Eigen::Vector2d(1, 0))});
  for (const Status& status : {WriteG2o(moved, path), WriteTum(moved, path)}) {
    EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
    EXPECT_EQ(status.message(),
              path + ": cannot write: vertex 1 has a non-finite pose");
  }
  EXPECT_EQ(FileContents(path), "old contents\n");
}

TEST(TumPlanarWriteTest, ZIsZeroAndTheQuaternionTurnsAboutZ) {
  const std::string text = Vertex2(5, "1 2 0") + Vertex2(2, "0.25 -0.5 2") +
                           Vertex2(3, "0 0 3.141592653589793") + Edge2(5, 2) +
                           Edge2(2, 3);
  PoseGraph2D graph;
  ASSERT_TRUE(Parse2(text, &graph).ok());
  TempDir dir;
  const std::string path = dir.File("trajectory.txt");
  ASSERT_TRUE(WriteTum(graph, path).ok());
  const std::string contents = FileContents(path);
  EXPECT_EQ(contents, FormatTum(graph));
  EXPECT_EQ(contents, "2 0.25 -0.5 0 0 0 " + Printf17g(std::sin(1.0)) + " " +
                          Printf17g(std::cos(1.0)) + "\n3 0 0 0 0 0 1 " +
                          Printf17g(std::cos(kPi / 2)) + "\n5 1 2 0 0 0 0 1\n");
  // Each line read back is the planar pose: the rotation about z by θ.
  std::istringstream in(contents);
  for (const int64_t id : {2, 3, 5}) {
    double stamp, v[7];
    in >> stamp;
    for (double& value : v) in >> value;
    EXPECT_EQ(stamp, id);
    const SE2d& pose = graph.vertices()[graph.IndexOf(id)].pose;
    EXPECT_EQ(v[0], pose.translation()(0));
    EXPECT_EQ(v[1], pose.translation()(1));
    EXPECT_EQ(v[2], 0.0);
    const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    const Eigen::Matrix3d R = q.toRotationMatrix();
    EXPECT_LT((R.topLeftCorner<2, 2>() - pose.RotationMatrix()).norm(), 1e-15)
        << id;
    EXPECT_NEAR(R(2, 2), 1.0, 1e-15);
  }
}

}  // namespace
}  // namespace liegraph
