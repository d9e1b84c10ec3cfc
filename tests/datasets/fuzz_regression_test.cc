// Fuzzing support for ParseG2o (scripts/fuzz.sh): hand-made edge cases and
// any input the fuzzer finds, kept as string literals, plus the seed corpus.
// Each must be handled without crashing and with the reader's contract
// (a one-line error naming the input, or an exact write/read round trip).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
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

// "" if ParseG2o accepts `text`, else its message.
std::string Verdict(const std::string& text) {
  std::istringstream in(text);
  PoseGraph graph;
  return ParseG2o(in, "fuzz.g2o", &graph).message();
}

const std::string kInformation = " 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1";

// Each case with what the reader must say of it ("" for accepted): a
// reader that rejected (or accepted) everything fails here.
TEST(FuzzRegressionTest, HandcraftedEdgeCases) {
  const struct {
    std::string text;
    std::string verdict;
  } cases[] = {
      {std::string("\0\0\0", 3), "fuzz.g2o: not a text file"},
      {"VERTEX_SE3:QUAT",
       "fuzz.g2o:1: VERTEX_SE3:QUAT needs 8 values after the tag (id x y z qx "
       "qy qz qw), found 0"},
      {"#\n#\r\n\r\r\r",
       "fuzz.g2o: no vertices or edges (VERTEX_SE3:QUAT / EDGE_SE3:QUAT or "
       "VERTEX_SE2 / EDGE_SE2 lines)"},
      {"FIX 0",
       "fuzz.g2o: no vertices or edges (VERTEX_SE3:QUAT / EDGE_SE3:QUAT or "
       "VERTEX_SE2 / EDGE_SE2 lines)"},
      {"VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 0 0 0 1e300 1e300 "
       "1e300 1e300\nEDGE_SE3:QUAT 0 1 0 0 0 0 0 0 1" +
           kInformation,
       ""},
      {"VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 0 0 0 0 0 0 "
       "4.9e-324\nEDGE_SE3:QUAT 0 1 0 0 0 0 0 0 1" +
           kInformation,
       "fuzz.g2o:2: quaternion norm 4.94065646e-324 is below 1e-12"},
      {"VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 0 0 0 0 0 0 1\n"
       "EDGE_SE3:QUAT 0 1 0 0 0 0 0 0 1 1e308 0 0 0 0 0 1e308 0 0 0 0 1e308 0 "
       "0 0 1e-308 0 0 1e-308 0 1e-308",
       ""},
      // Found by the fuzzer: a huge off-diagonal entry overflowed when the
      // builder symmetrised it as ½(Ω + Ωᵀ), and was written back as inf.
      {"VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\n"
       "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 1 0 0 2 01e308 0 1 0 0 0 0 1 0 0 0 1 0 "
       "0 1 0 10",
       ""},
      {"VERTEX_SE3:QUAT -9223372036854775808 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT "
       "9223372036854775807 0 0 0 0 0 0 1\nEDGE_SE3:QUAT "
       "-9223372036854775808 9223372036854775807 0 0 0 0 0 0 1" +
           kInformation,
       ""},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(Verdict(c.text), c.verdict) << c.text;
    EXPECT_EQ(ContractViolation(c.text), "") << c.text;
  }
}

// Every file of the seed corpus, classified: a file added to the corpus
// must be added here too.
TEST(FuzzRegressionTest, SeedCorpusHonoursTheContract) {
  const std::map<std::string, std::string> verdicts = {
      {"bad_number.g2o", "fuzz.g2o:2: field x ('1.0abc') is not a number"},
      {"disconnected.g2o", ""},
      {"edges_first.g2o", ""},
      {"minimal.g2o", ""},
      {"not_positive_definite.g2o", ""},
      {"quirks.g2o", ""},
      {"rejected.g2o", "fuzz.g2o:1: field x ('nan') is not finite"},
  };
  const std::filesystem::path corpus =
      std::filesystem::path(LIEGRAPH_SOURCE_DIR) / "tests/datasets/fuzz/corpus";
  size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(corpus)) {
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    std::ifstream in(entry.path(), std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)),
                           std::istreambuf_iterator<char>());
    const auto verdict = verdicts.find(name);
    ASSERT_NE(verdict, verdicts.end()) << "not classified";
    EXPECT_EQ(Verdict(text), verdict->second);
    EXPECT_EQ(ContractViolation(text), "");
    ++files;
  }
  EXPECT_EQ(files, verdicts.size());
}

}  // namespace
}  // namespace liegraph
