// libFuzzer target for ParseG2o. Besides crashes and sanitizer findings it
// checks the reader's contract on every input: an error is one line naming
// the input and leaves the graph untouched; an accepted graph is consistent
// and survives FormatG2o → ParseG2o exactly.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "liegraph/core/pose_graph_builder.h"
#include "liegraph/datasets/g2o.h"
#include "liegraph/datasets/internal/graph_equality.h"

namespace {

[[noreturn]] void Fail(const std::string& what) {
  std::fprintf(stderr, "fuzz_g2o: %s\n", what.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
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
