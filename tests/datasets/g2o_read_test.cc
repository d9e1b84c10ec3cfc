// ParseG2o / ReadG2o: every accepted quirk of real files and every rejected
// input, each checked with its line number and reason.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "liegraph/datasets/g2o.h"
#include "liegraph/tests/support/graph_test_support.h"
#include "test_util.h"

namespace liegraph {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::Not;
using ::testing::StartsWith;
using testing_util::EdgeLine;
using testing_util::kIdentityInformation;
using testing_util::MinimalGraph;
using testing_util::Parse;
using testing_util::VertexLine;

// ---------------------------------------------------------------- accepted

TEST(G2oReadTest, ReadsVerticesEdgesAndInformation) {
  const std::string text =
      VertexLine(0) + VertexLine(1, "1 2 3 0 0 0 1") +
      EdgeLine(0, 1,
               "11 12 13 14 15 16 22 23 24 25 26 33 34 35 36 44 45 46 55 56 "
               "66",
               "0.5 -1.25 3 0 0 0 1");
  // Not positive definite, but the point here is the element order.
  PoseGraph graph;
  G2oReadReport report;
  ASSERT_TRUE(Parse(text, &graph, &report).ok());
  ASSERT_EQ(graph.vertices().size(), 2u);
  ASSERT_EQ(graph.edges().size(), 1u);
  EXPECT_EQ(graph.vertices()[1].id, 1);
  EXPECT_EQ(graph.vertices()[1].pose.translation(), Eigen::Vector3d(1, 2, 3));
  const Edge& edge = graph.edges()[0];
  EXPECT_EQ(edge.from, 0);
  EXPECT_EQ(edge.to, 1);
  EXPECT_EQ(edge.line, 3);
  EXPECT_EQ(edge.measurement.translation(), Eigen::Vector3d(0.5, -1.25, 3));
  for (int row = 0; row < 6; ++row)
    for (int col = 0; col < 6; ++col)
      EXPECT_EQ(edge.information(row, col),
                10 * (std::min(row, col) + 1) + std::max(row, col) + 1)
          << row << "," << col;
  EXPECT_EQ(graph.source(), "in.g2o");
  EXPECT_EQ(graph.IndexOf(1), 1);
  EXPECT_EQ(report.components, 1);
}

TEST(G2oReadTest, AcceptsRunsOfSpacesAndTabs) {
  const std::string text =
      "VERTEX_SE3:QUAT\t0  0 0 0\t\t0 0 0 1\n"
      "  VERTEX_SE3:QUAT 1   1 0 0 0 0 0 1   \n"
      "EDGE_SE3:QUAT 0\t1 1 0 0 0 0 0 1  " +
      std::string(kIdentityInformation) + "\t\n";
  PoseGraph graph;
  ASSERT_TRUE(Parse(text, &graph).ok());
  EXPECT_EQ(graph.vertices().size(), 2u);
  EXPECT_EQ(graph.edges().size(), 1u);
}

TEST(G2oReadTest, AcceptsCrlfLineEnds) {
  std::string text;
  for (const char c : MinimalGraph()) {
    if (c == '\n') text += '\r';
    text += c;
  }
  PoseGraph graph;
  G2oReadReport report;
  ASSERT_TRUE(Parse(text, &graph, &report).ok());
  EXPECT_EQ(graph.vertices()[1].pose.rotation().w(), 1.0);
  EXPECT_EQ(graph.edges()[0].information(5, 5), 1.0);
  EXPECT_THAT(report.warnings, IsEmpty());
}

TEST(G2oReadTest, AcceptsMissingFinalNewline) {
  std::string text = MinimalGraph();
  text.pop_back();
  PoseGraph graph;
  ASSERT_TRUE(Parse(text, &graph).ok());
  EXPECT_EQ(graph.edges().size(), 1u);
  EXPECT_EQ(graph.edges()[0].information(5, 5), 1.0);
}

TEST(G2oReadTest, AcceptsBlankLinesAndComments) {
  const std::string text =
      "# a whole-line comment\n\n   \n\t\n" + VertexLine(0) +
      "VERTEX_SE3:QUAT 1 1 0 0 0 0 0 1 # trailing\n" +
      "   # indented comment\n" + "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 " +
      kIdentityInformation + "#glued\n\n";
  PoseGraph graph;
  G2oReadReport report;
  ASSERT_TRUE(Parse(text, &graph, &report).ok());
  EXPECT_EQ(graph.vertices().size(), 2u);
  ASSERT_EQ(graph.edges().size(), 1u);
  EXPECT_EQ(graph.edges()[0].line, 8);
  EXPECT_THAT(report.warnings, IsEmpty());
}

TEST(G2oReadTest, AcceptsIdsThatAreNotContiguousOrStartAnywhere) {
  const std::string text = VertexLine(1000) + VertexLine(-7) + VertexLine(42) +
                           EdgeLine(1000, -7) + EdgeLine(42, 1000) + "FIX -7\n";
  PoseGraph graph;
  ASSERT_TRUE(Parse(text, &graph).ok());
  ASSERT_EQ(graph.vertices().size(), 3u);
  EXPECT_EQ(graph.vertices()[0].id, 1000);  // file order is kept
  EXPECT_EQ(graph.IndexOf(-7), 1);
  EXPECT_EQ(graph.IndexOf(42), 2);
  EXPECT_EQ(graph.IndexOf(0), -1);
  EXPECT_EQ(testing::FixedIds(graph), std::set<int64_t>({-7}));
}

TEST(G2oReadTest, AcceptsEdgesAndFixBeforeTheirVertices) {
  const std::string text =
      EdgeLine(0, 1) + "FIX 1\n" + VertexLine(0) + VertexLine(1);
  PoseGraph graph;
  ASSERT_TRUE(Parse(text, &graph).ok());
  EXPECT_EQ(graph.edges().size(), 1u);
  EXPECT_EQ(testing::FixedIds(graph), std::set<int64_t>({1}));
}

TEST(G2oReadTest, ReadsFixWithSeveralIdsAndSeveralLines) {
  const std::string text = VertexLine(0) + VertexLine(1) + VertexLine(2) +
                           EdgeLine(0, 1) + EdgeLine(1, 2) +
                           "FIX 0 2\nFIX 1\nFIX 0\n";
  PoseGraph graph;
  ASSERT_TRUE(Parse(text, &graph).ok());
  EXPECT_EQ(testing::FixedIds(graph), std::set<int64_t>({0, 1, 2}));
}

TEST(G2oReadTest, SkipsUnknownTagsWithOneWarningPerTag) {
  const std::string text =
      VertexLine(0) + "VERTEX_XYZ 5 1 2 3\n" + VertexLine(1) +
      "PARAMS_SE3OFFSET 0 0 0 0 0 0 0 1\n" + "VERTEX_XYZ 6 1 2 3\n" +
      EdgeLine(0, 1) + "VERTEX_XYZ 7 1 2 3\n";
  PoseGraph graph;
  G2oReadReport report;
  ASSERT_TRUE(Parse(text, &graph, &report).ok());
  EXPECT_EQ(graph.vertices().size(), 2u);
  EXPECT_THAT(report.warnings,
              ElementsAre("in.g2o: 3 lines with unknown tag 'VERTEX_XYZ' "
                          "skipped (first at line 2)",
                          "in.g2o: 1 line with unknown tag "
                          "'PARAMS_SE3OFFSET' skipped (first at line 4)"));
}

TEST(G2oReadTest, NormalisesSlightlyNonUnitQuaternionsWithAWarning) {
  // Norm 1 + 5e-8 (typical of 7-digit files): silent. Norm 1.001: warned.
  const std::string text = VertexLine(0, "0 0 0 0 0 0 1.00000005") +
                           VertexLine(1, "0 0 0 0.001 0 0 1.0009995") +
                           EdgeLine(0, 1);
  PoseGraph graph;
  G2oReadReport report;
  ASSERT_TRUE(Parse(text, &graph, &report).ok());
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_THAT(report.warnings[0],
              StartsWith("in.g2o:2: quaternion norm 1.001"));
  EXPECT_THAT(report.warnings[0], HasSubstr("normalised"));
  for (const Vertex& vertex : graph.vertices())
    EXPECT_NEAR(vertex.pose.rotation().norm(), 1.0, 1e-15);
  EXPECT_EQ(graph.vertices()[0].pose.rotation().w(), 1.0);
}

TEST(G2oReadTest, CapsRepeatedQuaternionWarnings) {
  std::string text;
  for (int k = 0; k < 25; ++k) text += VertexLine(k, "0 0 0 0 0 0 2");
  text += EdgeLine(0, 1);
  PoseGraph graph;
  G2oReadReport report;
  ASSERT_TRUE(Parse(text, &graph, &report).ok());
  ASSERT_EQ(report.warnings.size(), 12u);  // 10, a summary, components
  EXPECT_THAT(report.warnings[9], StartsWith("in.g2o:10: quaternion norm 2"));
  EXPECT_EQ(report.warnings[10],
            "in.g2o: 15 more non-unit quaternions normalised (warnings "
            "omitted)");
}

TEST(G2oReadTest, StoresQuaternionsWithNonNegativeW) {
  const std::string text =
      VertexLine(0, "0 0 0 0.6 0 0 -0.8") + VertexLine(1) + EdgeLine(0, 1);
  PoseGraph graph;
  ASSERT_TRUE(Parse(text, &graph).ok());
  EXPECT_NEAR(graph.vertices()[0].pose.rotation().w(), 0.8, 1e-15);
  EXPECT_NEAR(graph.vertices()[0].pose.rotation().x(), -0.6, 1e-15);
}

TEST(G2oReadTest, AcceptsPlusSignsAndExponents) {
  const std::string text = VertexLine(+3, "+1.5 -2e-3 .25 0 0 0 1E0") +
                           VertexLine(4) + "EDGE_SE3:QUAT +3 4 " +
                           "1 0 0 0 0 0 1 " + kIdentityInformation + "\n";
  PoseGraph graph;
  ASSERT_TRUE(Parse(text, &graph).ok());
  EXPECT_EQ(graph.vertices()[0].pose.translation(),
            Eigen::Vector3d(1.5, -2e-3, 0.25));
}

TEST(G2oReadTest, FlagsInformationThatIsNotPositiveDefiniteButHasGoodBlocks) {
  // Identity blocks with a coupling of 2 between x and the first rotation
  // coordinate: eigenvalues 1 ± 2.
  const std::string coupled = "1 0 0 2 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1";
  const std::string text = VertexLine(0) + VertexLine(1) + VertexLine(2) +
                           EdgeLine(0, 1) + EdgeLine(1, 2, coupled) +
                           EdgeLine(0, 2, coupled);
  PoseGraph graph;
  G2oReadReport report;
  ASSERT_TRUE(Parse(text, &graph, &report).ok());
  EXPECT_FALSE(!graph.edges()[0].information_positive_definite);
  EXPECT_TRUE(!graph.edges()[1].information_positive_definite);
  EXPECT_TRUE(!graph.edges()[2].information_positive_definite);
  EXPECT_EQ(graph.edges()[1].line, 5);
  EXPECT_EQ(graph.edges()[1].information(3, 0), 2.0);
  EXPECT_EQ(report.information_not_positive_definite, 2);
  EXPECT_THAT(report.warnings,
              ElementsAre("in.g2o: 2 edges have a 6x6 information matrix "
                          "that is not positive definite although both 3x3 "
                          "blocks are (first at line 5)"));
}

TEST(G2oReadTest, ReportsDisconnectedGraphs) {
  const std::string text = VertexLine(0) + VertexLine(1) + VertexLine(2) +
                           VertexLine(3) + VertexLine(4) + EdgeLine(0, 1) +
                           EdgeLine(2, 3);
  PoseGraph graph;
  G2oReadReport report;
  ASSERT_TRUE(Parse(text, &graph, &report).ok());
  EXPECT_EQ(report.components, 3);
  EXPECT_THAT(report.warnings,
              ElementsAre("in.g2o: the graph has 3 connected components"));
}

TEST(G2oReadTest, ReadG2oReadsAFileAndNamesIt) {
  testing_util::TempDir dir;
  const std::string path = dir.File("graph.g2o");
  testing_util::WriteText(path, MinimalGraph());
  PoseGraph graph;
  G2oReadReport report;
  ASSERT_TRUE(ReadG2o(path, &graph, &report).ok());
  EXPECT_EQ(graph.source(), path);
  EXPECT_EQ(graph.edges().size(), 1u);
}

// ---------------------------------------------------------------- rejected

// Parses `text`, which must fail; checks that the message contains
// `location` and `reason`, is one line, and that graph is left untouched.
void ExpectRejected(const std::string& text, const std::string& location,
                    const std::string& reason) {
  PoseGraph graph = testing::BuildGraph({{77, SE3d()}}, {}, {}, "sentinel");
  const Status status = Parse(text, &graph);
  ASSERT_FALSE(status.ok()) << text;
  EXPECT_THAT(status.message(), StartsWith(location)) << text;
  EXPECT_THAT(status.message(), HasSubstr(reason)) << text;
  EXPECT_THAT(status.message(), Not(HasSubstr("\n")));
  ASSERT_EQ(graph.vertices().size(), 1u);
  EXPECT_EQ(graph.vertices()[0].id, 77);
  EXPECT_EQ(graph.source(), "sentinel");
}

TEST(G2oRejectTest, WrongFieldCounts) {
  ExpectRejected(VertexLine(0) + "VERTEX_SE3:QUAT 1 0 0 0 0 0 1\n",
                 "in.g2o:2: ", "needs 8 values after the tag");
  ExpectRejected(VertexLine(0) + "VERTEX_SE3:QUAT 1 0 0 0 0 0 0 1 5\n",
                 "in.g2o:2: ", "found 9");
  ExpectRejected(
      VertexLine(0) + VertexLine(1) + "EDGE_SE3:QUAT 0 1 0 0 0 0 0 0 1 1 0 0\n",
      "in.g2o:3: ", "EDGE_SE3:QUAT needs 30 values");
  ExpectRejected(MinimalGraph() + "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 " +
                     kIdentityInformation + " 1\n",
                 "in.g2o:4: ", "found 31");
  ExpectRejected(MinimalGraph() + "FIX\n",
                 "in.g2o:4: ", "FIX needs at least one vertex id");
}

TEST(G2oRejectTest, TextWhereANumberIsExpected) {
  ExpectRejected(VertexLine(0) + VertexLine(1, "1.0abc 0 0 0 0 0 1"),
                 "in.g2o:2: ", "field x ('1.0abc') is not a number");
  ExpectRejected(VertexLine(0, "0 0 0 0 0 0 one"),
                 "in.g2o:1: ", "field qw ('one') is not a number");
  ExpectRejected(VertexLine(0, "0 0 0x10 0 0 0 1"),
                 "in.g2o:1: ", "field z ('0x10') is not a number");
  ExpectRejected(VertexLine(0) + VertexLine(1) +
                     EdgeLine(0, 1,
                              "1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 "
                              "1,0"),
                 "in.g2o:3: ", "field I(5,5) ('1,0') is not a number");
  ExpectRejected(VertexLine(0) + "VERTEX_SE3:QUAT 1.5 0 0 0 0 0 0 1\n",
                 "in.g2o:2: ", "vertex id '1.5' is not an integer");
  ExpectRejected(MinimalGraph() + "FIX 0 x\n",
                 "in.g2o:4: ", "FIX id 'x' is not an integer");
}

TEST(G2oRejectTest, NanAndInfinity) {
  ExpectRejected(VertexLine(0, "nan 0 0 0 0 0 1"),
                 "in.g2o:1: ", "field x ('nan') is not finite");
  ExpectRejected(VertexLine(0, "0 inf 0 0 0 0 1"),
                 "in.g2o:1: ", "field y ('inf') is not finite");
  ExpectRejected(
      VertexLine(0) + VertexLine(1) +
          EdgeLine(0, 1, kIdentityInformation, "1 0 0 -infinity 0 0 1"),
      "in.g2o:3: ", "field qx ('-infinity') is not finite");
  ExpectRejected(VertexLine(0, "1e999 0 0 0 0 0 1"),
                 "in.g2o:1: ", "field x ('1e999') is out of range");
  ExpectRejected(
      "VERTEX_SE3:QUAT 99999999999999999999 0 0 0 0 0 0 1\n",
      "in.g2o:1: ", "vertex id '99999999999999999999' is out of range");
}

TEST(G2oRejectTest, QuaternionOfNearZeroNorm) {
  ExpectRejected(VertexLine(0) + VertexLine(1, "0 0 0 0 0 0 0"),
                 "in.g2o:2: ", "quaternion norm 0 is below 1e-12");
  ExpectRejected(
      VertexLine(0) + VertexLine(1) +
          EdgeLine(0, 1, kIdentityInformation, "0 0 0 1e-13 0 0 1e-13"),
      "in.g2o:3: ", "is below 1e-12");
}

TEST(G2oRejectTest, InformationBlocksThatAreNotPositiveDefinite) {
  ExpectRejected(
      VertexLine(0) + VertexLine(1) +
          EdgeLine(0, 1, "-1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1"),
      "in.g2o:3: ",
      "the translation block of the information matrix is not positive "
      "definite");
  // Semidefinite rotation block (a zero on its diagonal).
  ExpectRejected(
      VertexLine(0) + VertexLine(1) +
          EdgeLine(0, 1, "1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 0"),
      "in.g2o:3: ",
      "the rotation block of the information matrix is not positive "
      "definite");
  // Indefinite translation block with a positive diagonal.
  ExpectRejected(
      VertexLine(0) + VertexLine(1) +
          EdgeLine(0, 1, "1 2 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1"),
      "in.g2o:3: ", "the translation block");
  // All zero (as some converters write for unknown information).
  ExpectRejected(VertexLine(0) + VertexLine(1) +
                     EdgeLine(0, 1,
                              "0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 "
                              "0"),
                 "in.g2o:3: ", "the translation block");
}

TEST(G2oRejectTest, DuplicateVertexId) {
  ExpectRejected(VertexLine(0) + VertexLine(1) + EdgeLine(0, 1) +
                     VertexLine(1, "5 5 5 0 0 0 1"),
                 "in.g2o:4: ", "duplicate vertex id 1 (first at line 2)");
}

TEST(G2oRejectTest, EdgeToUnknownVertex) {
  ExpectRejected(VertexLine(0) + VertexLine(1) + EdgeLine(0, 1) +
                     EdgeLine(0, 7) + EdgeLine(8, 1),
                 "in.g2o:4: ", "edge 0 -> 7: unknown vertex 7");
  // Unknown vertices are errors at the edge line even when later lines
  // define other vertices.
  ExpectRejected(EdgeLine(3, 1) + VertexLine(0) + VertexLine(1),
                 "in.g2o:1: ", "edge 3 -> 1: unknown vertex 3");
}

TEST(G2oRejectTest, SelfLoop) {
  ExpectRejected(MinimalGraph() + EdgeLine(1, 1),
                 "in.g2o:4: ", "edge 1 -> 1 is a self-loop");
}

TEST(G2oRejectTest, FixOfUnknownId) {
  ExpectRejected(MinimalGraph() + "FIX 0 9\n",
                 "in.g2o:4: ", "FIX of unknown vertex 9");
  // The earliest unresolved reference is the one reported.
  ExpectRejected(VertexLine(0) + "FIX 5\n" + VertexLine(1) + EdgeLine(0, 6),
                 "in.g2o:2: ", "FIX of unknown vertex 5");
}

TEST(G2oRejectTest, NoVerticesOrNoEdges) {
  ExpectRejected("", "in.g2o: ", "no vertices or edges (VERTEX_SE3:QUAT");
  ExpectRejected("# only a comment\n\n",
                 "in.g2o: ", "no vertices or edges (VERTEX_SE3:QUAT");
  ExpectRejected(VertexLine(0) + VertexLine(1),
                 "in.g2o: ", "no EDGE_SE3:QUAT edges");
}

TEST(G2oRejectTest, APlanarFileIsNotReadAsA3DGraph) {
  ExpectRejected(
      "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\n"
      "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n",
      "in.g2o: ", "a planar graph (VERTEX_SE2/EDGE_SE2), not a 3-D one");
}

TEST(G2oRejectTest, ReportsTheFirstBadLine) {
  ExpectRejected(VertexLine(0) + VertexLine(1) + EdgeLine(0, 1) +
                     VertexLine(2, "0 0 0 0 0 0") + VertexLine(1),
                 "in.g2o:4: ", "needs 8 values");
}

TEST(G2oRejectTest, LongOrBinaryFieldsAreQuotedShortAndPrintable) {
  // Control bytes in the first MiB make the input "not a text file"; past
  // it they reach the parser, which quotes them short and printable.
  std::string comments;
  while (comments.size() < (size_t{1} << 20) + 1000)
    comments += "# a comment line of some sixty bytes, to pass the first MiB\n";
  const std::string junk = std::string(100, 'z') + "\x01\x7f\xc3\xa9";
  PoseGraph graph;
  const Status status =
      Parse(comments + VertexLine(0, junk + " 0 0 0 0 0 1"), &graph);
  ASSERT_FALSE(status.ok());
  EXPECT_THAT(status.message(),
              HasSubstr("('" + std::string(40, 'z') + "...')"));
  EXPECT_LT(status.message().size(), 120u);
  const Status short_junk =
      Parse(comments + VertexLine(0, "z\x01\x7f\xc3\xa9 0 0 0 0 0 1"), &graph);
  EXPECT_THAT(short_junk.message(),
              HasSubstr("('z" + std::string(4, '?') + "')"));
}

TEST(G2oRejectTest, ReportIsOverwrittenOnError) {
  G2oReadReport report;
  report.warnings.push_back("stale");
  report.components = 9;
  PoseGraph graph;
  ASSERT_FALSE(Parse(VertexLine(0), &graph, &report).ok());
  EXPECT_THAT(report.warnings, IsEmpty());
  EXPECT_EQ(report.components, 0);
}

TEST(G2oRejectTest, UnreadableFiles) {
  testing_util::TempDir dir;
  PoseGraph graph;
  const std::string missing = dir.File("missing.g2o");
  Status status = ReadG2o(missing, &graph);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.message(),
            missing + ": cannot open: No such file or directory");
  status = ReadG2o(dir.path(), &graph);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.message(), dir.path() + ": cannot open: Is a directory");
  EXPECT_TRUE(graph.vertices().empty());
}

TEST(G2oRejectTest, ReadG2oNamesTheFileInLineErrors) {
  testing_util::TempDir dir;
  const std::string path = dir.File("bad.g2o");
  testing_util::WriteText(path, VertexLine(0) + VertexLine(0));
  PoseGraph graph;
  const Status status = ReadG2o(path, &graph);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.message(),
            path + ":2: duplicate vertex id 0 (first at line 1)");
}

// ---------------------------------------------------------------- progress

// A text of about `bytes` bytes: a chain of vertices and odometry edges.
std::string ChainText(size_t bytes) {
  std::string text;
  for (int v = 0; text.size() < bytes; ++v) {
    text += VertexLine(v);
    if (v > 0) text += EdgeLine(v - 1, v, kIdentityInformation);
  }
  return text;
}

TEST(G2oReadProgressTest, ReportsEachBlockUpToTheWholeInput) {
  const std::string text = ChainText(3u << 20);  // three and a bit blocks
  std::istringstream in(text);
  std::vector<uint64_t> done;
  G2oReadOptions options;
  options.on_progress = [&](uint64_t bytes, uint64_t total) {
    EXPECT_EQ(total, 12345u);  // passed through as given
    done.push_back(bytes);
  };
  PoseGraph graph;
  ASSERT_TRUE(ParseG2o(in, "chain", &graph, nullptr, options, 12345).ok());
  ASSERT_EQ(done.size(), 4u);
  EXPECT_TRUE(std::is_sorted(done.begin(), done.end()));
  EXPECT_EQ(done.front(), 1u << 20);
  EXPECT_EQ(done.back(), text.size());
}

TEST(G2oReadProgressTest, ACancelFlagStopsTheReadAndLeavesTheGraph) {
  const std::string text = ChainText(3u << 20);
  std::istringstream in(text);
  CancelFlag cancel{false};
  G2oReadOptions options;
  options.cancel = &cancel;
  int calls = 0;
  options.on_progress = [&](uint64_t, uint64_t) {
    if (++calls == 2) cancel = true;
  };
  PoseGraph graph;
  const Status status = ParseG2o(in, "chain", &graph, nullptr, options);
  EXPECT_EQ(status.code(), StatusCode::kCancelled);
  EXPECT_EQ(status.message(), "chain: interrupted while reading");
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(graph.num_vertices(), 0);
}

}  // namespace
}  // namespace liegraph
