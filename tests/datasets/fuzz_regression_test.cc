// Fuzzing support for ParseG2o (scripts/fuzz.sh): hand-made edge cases and
// any input the fuzzer finds, kept as string literals, plus the seed corpus.
// Each must be handled without crashing and with the reader's contract
// (a one-line error naming the input, or an exact write/read round trip).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "liegraph/datasets/g2o.h"
#include "liegraph/datasets/internal/graph_equality.h"

namespace liegraph {
namespace {

// Returns "" when ParseG2o honours its contract on `text`.
std::string ContractViolation(const std::string& text) {
  std::istringstream in(text);
  PoseGraph graph;
  const Status status = ParseG2o(in, "fuzz.g2o", &graph);
  if (!status.ok()) {
    if (status.message().rfind("fuzz.g2o", 0) != 0) return "unnamed error";
    if (status.message().find('\n') != std::string::npos)
      return "multi-line error";
    return graph.vertices().empty() ? "" : "graph changed on error";
  }
  std::istringstream written(FormatG2o(graph));
  PoseGraph again;
  if (!ParseG2o(written, "written.g2o", &again).ok()) return "rewrite rejected";
  return FirstDifference(graph, again);
}

TEST(FuzzRegressionTest, HandcraftedEdgeCases) {
  const std::string information = " 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1";
  const std::string cases[] = {
      std::string("\0\0\0", 3),
      "VERTEX_SE3:QUAT",
      "#\n#\r\n\r\r\r",
      "FIX 0",
      "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 0 0 0 1e300 1e300 "
      "1e300 1e300\nEDGE_SE3:QUAT 0 1 0 0 0 0 0 0 1" +
          information,
      "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 0 0 0 0 0 0 "
      "4.9e-324\nEDGE_SE3:QUAT 0 1 0 0 0 0 0 0 1" +
          information,
      "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 0 0 0 0 0 0 1\n"
      "EDGE_SE3:QUAT 0 1 0 0 0 0 0 0 1 1e308 0 0 0 0 0 1e308 0 0 0 0 1e308 0 "
      "0 0 1e-308 0 0 1e-308 0 1e-308",
      "VERTEX_SE3:QUAT -9223372036854775808 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT "
      "9223372036854775807 0 0 0 0 0 0 1\nEDGE_SE3:QUAT "
      "-9223372036854775808 9223372036854775807 0 0 0 0 0 0 1" +
          information,
  };
  for (const std::string& text : cases)
    EXPECT_EQ(ContractViolation(text), "") << text;
}

TEST(FuzzRegressionTest, SeedCorpusHonoursTheContract) {
  const std::filesystem::path corpus =
      std::filesystem::path(LIEGRAPH_SOURCE_DIR) / "tests/datasets/fuzz/corpus";
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(corpus)) {
    std::ifstream in(entry.path(), std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)),
                           std::istreambuf_iterator<char>());
    EXPECT_EQ(ContractViolation(text), "") << entry.path();
    ++files;
  }
  EXPECT_GE(files, 5);
}

}  // namespace
}  // namespace liegraph
