// WriteG2o / FormatG2o / WriteTum: exact round trips, the number format,
// and atomic replacement (failures leave nothing behind and clobber
// nothing).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>

#include <cstdio>
#include <random>
#include <sstream>

#include "liegraph/datasets/g2o.h"
#include "liegraph/datasets/internal/graph_equality.h"
#include "liegraph/datasets/internal/text_fields.h"
#include "test_util.h"

namespace liegraph {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using testing_util::EdgeLine;
using testing_util::FileContents;
using testing_util::MinimalGraph;
using testing_util::Parse;
using testing_util::TempDir;
using testing_util::VertexLine;

std::string Printf17g(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.17g", value);
  return buffer;
}

// A g2o text with random 17-digit poses (quaternions not exactly unit) and
// random positive-definite information, as a stress test of exactness.
std::string RandomGraphText(int vertices, uint64_t seed) {
  std::mt19937_64 engine(seed);
  auto uniform = [&engine](double low, double high) {
    return low + (high - low) * (engine() >> 11) * 0x1.0p-53;
  };
  std::string text;
  for (int k = 0; k < vertices; ++k) {
    text += "VERTEX_SE3:QUAT " + std::to_string(3 * k + 5);
    for (int c = 0; c < 7; ++c) text += " " + Printf17g(uniform(-1, 1));
    text += "\n";
  }
  for (int k = 1; k < vertices; ++k) {
    Matrix6d a = Matrix6d::Zero();
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) a(r, c) = uniform(-1, 1);
    const Matrix6d information = a * a.transpose() + 0.1 * Matrix6d::Identity();
    text += "EDGE_SE3:QUAT " + std::to_string(3 * (k - 1) + 5) + " " +
            std::to_string(3 * k + 5);
    for (int c = 0; c < 7; ++c) text += " " + Printf17g(uniform(-1, 1));
    for (int r = 0; r < 6; ++r)
      for (int c = r; c < 6; ++c) text += " " + Printf17g(information(r, c));
    text += "\n";
  }
  return text + "FIX 5 8\n";
}

TEST(G2oWriteTest, NumbersAreWrittenLikePrintf17g) {
  const double values[] = {
      0.1,  -0.0, 1.0 / 3.0, 1e-300, 4.9e-324, 1.7e308, 123456789012345678.0,
      -2.5, 100.0};
  for (const double value : values) {
    std::string text;
    AppendDouble(value, &text);
    EXPECT_EQ(text, Printf17g(value));
  }
}

TEST(G2oWriteTest, FormatsVerticesFixAndUpperTriangle) {
  const std::string text =
      VertexLine(4, "0.5 0 0 0 0 0 1") + VertexLine(9) +
      EdgeLine(4, 9, "1 0.25 0 0 0 0 2 0 0 0 0 3 0 0 0 4 0 0 5 0 6") +
      "FIX 9\n";
  PoseGraph graph;
  ASSERT_TRUE(Parse(text, &graph).ok());
  EXPECT_EQ(FormatG2o(graph),
            "VERTEX_SE3:QUAT 4 0.5 0 0 0 0 0 1\n"
            "VERTEX_SE3:QUAT 9 0 0 0 0 0 0 1\n"
            "FIX 9\n"
            "EDGE_SE3:QUAT 4 9 1 0 0 0 0 0 1 1 0.25 0 0 0 0 2 0 0 0 0 3 0 0 "
            "0 4 0 0 5 0 6\n");
}

TEST(G2oWriteTest, ReadWriteReadIsExact) {
  const std::string coupled = "1 0 0 2 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1";
  const std::string text =
      "# quirks\r\n" + VertexLine(10, "0.1 0.2 0.3 0.1 0.2 0.3 0.9") +
      VertexLine(-4, "1e-5 2 3 0 0 0.7071068 0.7071068") + VertexLine(7) +
      EdgeLine(10, -4, coupled, "0.3 0.2 0.1 0.01 0.02 0.03 0.999") +
      EdgeLine(-4, 7) + "FIX 7 10\nUNKNOWN_TAG 1\n";
  PoseGraph first;
  ASSERT_TRUE(Parse(text, &first).ok());
  TempDir dir;
  const std::string path = dir.File("out.g2o");
  ASSERT_TRUE(WriteG2o(first, path).ok());
  PoseGraph second;
  ASSERT_TRUE(ReadG2o(path, &second).ok());
  EXPECT_EQ(FirstDifference(first, second), "");
  EXPECT_FALSE(second.edges()[0].information_positive_definite);
  EXPECT_THAT(second.fixed(),
              ::testing::ElementsAre(second.IndexOf(10), second.IndexOf(7)));
  // Writing again gives the same bytes.
  EXPECT_EQ(FormatG2o(second), FileContents(path));
}

TEST(G2oWriteTest, RoundTripIsExactForManyRandomValues) {
  PoseGraph first;
  ASSERT_TRUE(Parse(RandomGraphText(3000, 11), &first).ok());
  PoseGraph second;
  ASSERT_TRUE(Parse(FormatG2o(first), &second).ok());
  EXPECT_EQ(FirstDifference(first, second), "");
}

TEST(G2oWriteTest, WriteIntoMissingFolderFailsAndCreatesNothing) {
  TempDir dir;
  const std::string path = dir.File("no/such/folder/out.g2o");
  PoseGraph graph;
  ASSERT_TRUE(Parse(MinimalGraph(), &graph).ok());
  const Status status = WriteG2o(graph, path);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.message(),
            path + ": cannot write: No such file or directory");
  EXPECT_THAT(dir.Entries(), IsEmpty());
  const Status tum = WriteTum(graph, path);
  ASSERT_FALSE(tum.ok());
  EXPECT_THAT(tum.message(), HasSubstr(path + ": cannot write: "));
}

TEST(G2oWriteTest, SuccessfulWriteReplacesTheFileAndLeavesNoTemporary) {
  TempDir dir;
  const std::string path = dir.File("out.g2o");
  testing_util::WriteText(path, "old contents\n");
  PoseGraph graph;
  ASSERT_TRUE(Parse(MinimalGraph(), &graph).ok());
  ASSERT_TRUE(WriteG2o(graph, path).ok());
  EXPECT_EQ(FileContents(path), FormatG2o(graph));
  EXPECT_THAT(dir.Entries(), ElementsAre("out.g2o"));
}

// A failure while the data is written (here: the file-size limit) keeps the
// previous file and removes the temporary one. Works for root too, which
// permission-based failures would not.
TEST(G2oWriteTest, FailedWriteDoesNotClobberTheExistingFile) {
  TempDir dir;
  const std::string path = dir.File("out.g2o");
  testing_util::WriteText(path, "old contents\n");
  PoseGraph graph;
  ASSERT_TRUE(Parse(RandomGraphText(200, 3), &graph).ok());

  rlimit saved{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &saved), 0);
  void (*saved_handler)(int) = signal(SIGXFSZ, SIG_IGN);
  rlimit small = saved;
  small.rlim_cur = 4096;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  const Status status = WriteG2o(graph, path);
  setrlimit(RLIMIT_FSIZE, &saved);
  signal(SIGXFSZ, saved_handler);

  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.message(), path + ": cannot write: File too large");
  EXPECT_EQ(FileContents(path), "old contents\n");
  EXPECT_THAT(dir.Entries(), ElementsAre("out.g2o"));
}

TEST(G2oWriteTest, RenameOntoAFolderFailsAndKeepsIt) {
  TempDir dir;
  const std::string path = dir.File("taken");
  std::filesystem::create_directory(path);
  testing_util::WriteText(path + "/inside", "keep");
  PoseGraph graph;
  ASSERT_TRUE(Parse(MinimalGraph(), &graph).ok());
  const Status status = WriteG2o(graph, path);
  ASSERT_FALSE(status.ok());
  EXPECT_THAT(status.message(), HasSubstr(path + ": cannot write: "));
  EXPECT_EQ(FileContents(path + "/inside"), "keep");
  EXPECT_THAT(dir.Entries(), ElementsAre("taken"));
}

// A graph is valid by construction; only poses moved by WithPoses can make
// one the reader would reject.
TEST(G2oWriteTest, RefusesPosesTheReaderWouldReject) {
  TempDir dir;
  const std::string path = dir.File("out.g2o");
  testing_util::WriteText(path, "old contents\n");
  PoseGraph graph;
  ASSERT_TRUE(Parse(MinimalGraph(), &graph).ok());
  const SE3d not_finite(Eigen::Quaterniond::Identity(),
                        Eigen::Vector3d(0, std::nan(""), 0));
  const PoseGraph moved = graph.WithPoses({SE3d(), not_finite});
  for (const Status& status : {WriteG2o(moved, path), WriteTum(moved, path)}) {
    ASSERT_FALSE(status.ok());
    EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
    EXPECT_EQ(status.message(),
              path + ": cannot write: vertex 1 has a non-finite pose");
  }
  EXPECT_EQ(FileContents(path), "old contents\n");
}

TEST(TumWriteTest, WritesStampAndPoseSortedById) {
  const std::string text = VertexLine(5, "1 2 3 0 0 0 1") +
                           VertexLine(2, "0.25 0.5 0.75 0 0 0.6 0.8") +
                           EdgeLine(5, 2);
  PoseGraph graph;
  ASSERT_TRUE(Parse(text, &graph).ok());
  TempDir dir;
  const std::string path = dir.File("trajectory.txt");
  ASSERT_TRUE(WriteTum(graph, path).ok());
  const std::string z = Printf17g(graph.vertices()[1].pose.rotation().z());
  const std::string w = Printf17g(graph.vertices()[1].pose.rotation().w());
  EXPECT_EQ(FileContents(path),
            "2 0.25 0.5 0.75 0 0 " + z + " " + w + "\n5 1 2 3 0 0 0 1\n");
  EXPECT_THAT(dir.Entries(), ElementsAre("trajectory.txt"));

  // The written numbers are the stored doubles.
  std::istringstream in(FileContents(path));
  double stamp, values[7];
  in >> stamp;
  for (double& value : values) in >> value;
  EXPECT_EQ(stamp, 2);
  EXPECT_EQ(values[5], graph.vertices()[1].pose.rotation().z());
  EXPECT_EQ(values[6], graph.vertices()[1].pose.rotation().w());
}

}  // namespace
}  // namespace liegraph
