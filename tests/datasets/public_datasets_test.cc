// The public benchmark files in LIEGRAPH_DATASETS_DIR (never copied into the
// repository): every 3D g2o file (*.g2o, and GTSAM's g2o-format *.txt)
// parses with the vertex and edge counts of its source, counted here
// independently, and survives write → read exactly; so does every planar
// one, the edge-only ones with a vertex per distinct id of their edges.
// Skipped when the folder does not exist.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

#include "liegraph/datasets/g2o.h"
#include "liegraph/datasets/internal/graph_equality.h"

namespace liegraph {
namespace {

struct TagCounts {
  int vertices = 0;
  int edges = 0;
};

// Counts lines whose first whitespace-separated word is the tag.
TagCounts CountTags(const std::string& path) {
  TagCounts counts;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string first;
    words >> first;
    counts.vertices += first == "VERTEX_SE3:QUAT";
    counts.edges += first == "EDGE_SE3:QUAT";
  }
  return counts;
}

std::vector<std::string> ThreeDimensionalG2oFiles(const std::string& folder) {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    const std::string extension = entry.path().extension().string();
    if (!entry.is_regular_file()) continue;
    if (extension != ".g2o" && extension != ".txt") continue;
    if (CountTags(entry.path().string()).vertices == 0) continue;  // not 3D
    files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(PublicDatasetsTest, EveryFileParsesWithItsCountsAndRoundTrips) {
  const std::string folder = LIEGRAPH_DATASETS_DIR;
  if (!std::filesystem::is_directory(folder))
    GTEST_SKIP() << "no public datasets at " << folder
                 << " (scripts/fetch-datasets.sh downloads them)";
  const std::vector<std::string> files = ThreeDimensionalG2oFiles(folder);
  if (files.empty()) GTEST_SKIP() << "no 3D g2o files in " << folder;
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    const TagCounts expected = CountTags(path);
    PoseGraph graph;
    G2oReadReport report;
    const Status status = ReadG2o(path, &graph, &report);
    ASSERT_TRUE(status.ok()) << status.message();
    EXPECT_EQ(static_cast<int>(graph.vertices().size()), expected.vertices);
    EXPECT_EQ(static_cast<int>(graph.edges().size()), expected.edges);
    int flagged = 0;
    for (const Edge& edge : graph.edges()) {
      flagged += !edge.information_positive_definite;
      EXPECT_GT(edge.line, 0);
    }
    EXPECT_EQ(flagged, report.information_not_positive_definite);
    std::cout << std::filesystem::path(path).filename().string() << ": "
              << graph.vertices().size() << " vertices, "
              << graph.edges().size() << " edges, "
              << report.information_not_positive_definite
              << " not positive definite, " << report.components
              << " component(s), " << report.warnings.size() << " warning(s)\n";
    for (const std::string& warning : report.warnings)
      std::cout << "  " << warning << "\n";

    std::istringstream written(FormatG2o(graph));
    PoseGraph again;
    ASSERT_TRUE(ParseG2o(written, "written.g2o", &again).ok());
    EXPECT_EQ(FirstDifference(graph, again), "");
  }
}

// Vertex lines, edge lines and the distinct ids the edges name, of a
// planar file.
struct PlanarCounts {
  int vertices = 0;
  int edges = 0;
  int edge_ids = 0;
};
PlanarCounts CountPlanarTags(const std::string& path) {
  PlanarCounts counts;
  std::set<long long> ids;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string first;
    words >> first;
    counts.vertices += first == "VERTEX_SE2";
    if (first != "EDGE_SE2") continue;
    ++counts.edges;
    long long i = 0, j = 0;
    words >> i >> j;
    ids.insert(i);
    ids.insert(j);
  }
  counts.edge_ids = static_cast<int>(ids.size());
  return counts;
}

TEST(PublicDatasetsTest, EveryPlanarFileParsesWithItsCountsAndRoundTrips) {
  const std::string folder = LIEGRAPH_DATASETS_DIR;
  if (!std::filesystem::is_directory(folder))
    GTEST_SKIP() << "no public datasets at " << folder;
  int planar = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".g2o")
      continue;
    const std::string path = entry.path().string();
    const PlanarCounts expected = CountPlanarTags(path);
    if (expected.edges == 0) continue;  // not planar
    SCOPED_TRACE(path);
    ++planar;
    PoseGraph2D graph;
    G2oReadReport report;
    const Status status = ReadG2o(path, &graph, &report);
    ASSERT_TRUE(status.ok()) << status.message();
    EXPECT_EQ(graph.num_edges(), expected.edges);
    if (expected.vertices > 0) {
      EXPECT_EQ(graph.num_vertices(), expected.vertices);
      EXPECT_EQ(graph.implied_vertices(), 0);
    } else {
      EXPECT_EQ(graph.num_vertices(), expected.edge_ids);
      EXPECT_EQ(graph.implied_vertices(), expected.edge_ids);
    }
    std::cout << entry.path().filename().string() << ": "
              << graph.num_vertices() << " vertices ("
              << graph.implied_vertices() << " implied), " << graph.num_edges()
              << " edges\n";
    const std::string text = FormatG2o(graph);
    std::istringstream written(text);
    PoseGraph2D again;
    ASSERT_TRUE(ParseG2o(written, "written.g2o", &again).ok());
    EXPECT_EQ(FormatG2o(again), text);
  }
  if (planar == 0) GTEST_SKIP() << "no planar g2o files in " << folder;
}

}  // namespace
}  // namespace liegraph
