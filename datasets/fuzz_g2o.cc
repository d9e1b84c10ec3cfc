// libFuzzer target for ParseG2o. Besides crashes and sanitizer findings it
// checks the reader's contract on every input: an error is one line naming
// the input and leaves the graph untouched; an accepted graph is consistent
// and survives FormatG2o → ParseG2o exactly. It also splits every input into
// lines with small blocks and a small line cap (so that the block and cap
// paths of LineReader run on fuzzed inputs too) and checks them against a
// plain split.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "liegraph/core/pose_graph_builder.h"
#include "liegraph/datasets/g2o.h"
#include "liegraph/datasets/internal/graph_equality.h"
#include "liegraph/datasets/internal/line_reader.h"

namespace {

[[noreturn]] void Fail(const std::string& what) {
  std::fprintf(stderr, "fuzz_g2o: %s\n", what.c_str());
  std::abort();
}

// LineReader with blocks of 1–16 bytes and a cap of 64 against splitting
// at '\n' by hand.
void CheckLineSplitting(const std::string& text) {
  const size_t block = text.empty() ? 1 : 1 + (text[0] & 15);
  constexpr size_t kCap = 64;
  std::istringstream in(text);
  liegraph::LineReader reader(in, "fuzz", kCap, block);
  std::string_view line;
  size_t begin = 0;
  while (reader.Next(&line)) {
    const size_t end = text.find('\n', begin);
    const std::string expected =
        text.substr(begin, end == std::string::npos ? end : end - begin);
    if (line != expected) Fail("LineReader split differs");
    if (line.size() > kCap) Fail("LineReader passed the cap");
    begin = end == std::string::npos ? text.size() : end + 1;
  }
  const std::string& message = reader.status().message();
  if (!reader.status().ok() && message.rfind("fuzz", 0) != 0)
    Fail("LineReader error does not name the input: " + message);
  if (reader.status().ok() && begin < text.size())
    Fail("LineReader stopped early without an error");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  CheckLineSplitting(text);
  std::istringstream in(text);
  liegraph::PoseGraph graph;
  liegraph::PoseGraphBuilder("untouched").Build(&graph);
  liegraph::G2oReadReport report;
  const liegraph::Status status =
      liegraph::ParseG2o(in, "fuzz.g2o", &graph, &report);
  if (!status.ok()) {
    if (status.message().rfind("fuzz.g2o:", 0) != 0)
      Fail("error does not name the input: " + status.message());
    if (status.message().find('\n') != std::string::npos)
      Fail("error spans several lines");
    if (graph.source() != "untouched" || !graph.vertices().empty())
      Fail("graph changed on error");
    return 0;
  }
  if (graph.vertices().empty() || graph.edges().empty())
    Fail("accepted an empty graph");
  for (int e = 0; e < graph.num_edges(); ++e) {
    const liegraph::Edge& edge = graph.edges()[e];
    if (graph.IndexOf(edge.from) != graph.ends(e).from ||
        graph.IndexOf(edge.to) != graph.ends(e).to || edge.from == edge.to)
      Fail("accepted a bad edge");
  }
  if (report.components < 1) Fail("no components reported");

  std::istringstream written(liegraph::FormatG2o(graph));
  liegraph::PoseGraph again;
  const liegraph::Status reread =
      liegraph::ParseG2o(written, "written.g2o", &again);
  if (!reread.ok()) Fail("written graph rejected: " + reread.message());
  const std::string difference = liegraph::FirstDifference(graph, again);
  if (!difference.empty()) Fail("round trip differs: " + difference);
  return 0;
}
