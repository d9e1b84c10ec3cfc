// scripts/plot-graph.py as a user runs it: a PNG of the requested size from
// a generated graph (start, solved, ground truth, outliers; projections and
// 3-D view), written atomically, and every bad input refused with one line
// (the reader's file:line for a bad graph) and exit status 2.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "liegraph/tests/support/tool_test_support.h"

namespace liegraph {
namespace {

using ::testing::HasSubstr;
using testing::Lines;
using testing::RunResult;
using testing::Slurp;
using ::testing::StartsWith;
namespace fs = std::filesystem;

constexpr char kPython[] = "/usr/bin/python3";

struct PngSize {
  uint32_t width = 0, height = 0;
};

// Width and height from the IHDR chunk, which every PNG starts with after
// its 8-byte signature; zero when the file is not a PNG.
PngSize ReadPngSize(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char header[24] = {};
  in.read(reinterpret_cast<char*>(header), sizeof(header));
  const unsigned char signature[8] = {0x89, 'P',  'N',  'G',
                                      '\r', '\n', 0x1a, '\n'};
  if (!in || !std::equal(signature, signature + 8, header) ||
      std::string(reinterpret_cast<char*>(header) + 12, 4) != "IHDR") {
    return {};
  }
  auto big_endian = [&](int at) {
    return uint32_t{header[at]} << 24 | uint32_t{header[at + 1]} << 16 |
           uint32_t{header[at + 2]} << 8 | uint32_t{header[at + 3]};
  };
  return {big_endian(16), big_endian(20)};
}

class PlotGraphTest : public testing::ToolTest {
 protected:
  void SetUp() override {
    ToolTest::SetUp();
    if (std::system((std::string(kPython) +
                     " -c 'import matplotlib, numpy' 2>/dev/null")
                        .c_str()) != 0) {
      GTEST_SKIP() << kPython << " lacks matplotlib or numpy "
                   << "(scripts/install-deps.sh installs them)";
    }
  }

  RunResult Plot(const std::string& arguments) const {
    return Exec(kPython, std::string(LIEGRAPH_PLOT_GRAPH_SCRIPT) +
                             " --solve_binary=" + LIEGRAPH_SOLVE_BINARY + " " +
                             arguments);
  }

  // A small grid with wrong loop closures, its truth, and its robust solve.
  void MakeSolvedGraph() const {
    ASSERT_EQ(
        RunGenerate("--shape=grid --poses=64 --outlier_ratio=0.2 "
                    "--seed=4 --output=" +
                    Path("in.g2o") + " --ground_truth=" + Path("truth.g2o"))
            .exit_code,
        0);
    ASSERT_EQ(
        RunSolve("--input=" + Path("in.g2o") +
                 " --robust=gnc_tls --quiet --output=" + Path("solved.g2o") +
                 " --summary_json=" + Path("summary.json"))
            .exit_code,
        0);
  }

  int FilesInFolder() const {
    int n = 0;
    for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir())) {
      ++n;
    }
    return n;
  }
};

TEST_F(PlotGraphTest, WritesAPngOfTheRequestedSizeAndNothingElse) {
  MakeSolvedGraph();
  const int files_before = FilesInFolder();
  const RunResult run = Plot(Path("in.g2o") + " " + Path("solved.g2o") +
                             " --ground_truth=" + Path("truth.g2o") +
                             " --outliers=" + Path("summary.json") +
                             " --size=900x600 -o " + Path("out.png"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const PngSize size = ReadPngSize(Path("out.png"));
  EXPECT_EQ(size.width, 900u);
  EXPECT_EQ(size.height, 600u);
  // out.png, plus the two captured streams of the run; no temporary left.
  EXPECT_EQ(FilesInFolder(), files_before + 1);
}

TEST_F(PlotGraphTest, ThreeDViewOfOneStateAtTheDefaultSize) {
  MakeSolvedGraph();
  const RunResult run =
      Plot(Path("in.g2o") + " --view=3d -o " + Path("out.png"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const PngSize size = ReadPngSize(Path("out.png"));
  EXPECT_EQ(size.width, 1200u);
  EXPECT_EQ(size.height, 800u);
}

TEST_F(PlotGraphTest, ABadGraphGetsTheReadersLineAndLeavesTheOutputAlone) {
  Write("bad.g2o",
        "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n"
        "VERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\n"
        "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 x 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 "
        "0 0 1 0 1\n");
  Write("out.png", "an earlier picture");
  const RunResult run = Plot(Path("bad.g2o") + " -o " + Path("out.png"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_THAT(run.err, StartsWith("plot-graph.py: " + Path("bad.g2o") +
                                  ":3: field qw ('x') is not a number"));
  EXPECT_EQ(Slurp(Path("out.png")), "an earlier picture");
}

TEST_F(PlotGraphTest, AMissingSolvedFileIsNamed) {
  MakeSolvedGraph();
  const RunResult run = Plot(Path("in.g2o") + " " + Path("absent.g2o") +
                             " -o " + Path("out.png"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_THAT(run.err, HasSubstr(Path("absent.g2o") + ": cannot open"));
  EXPECT_FALSE(fs::exists(Path("out.png")));
}

TEST_F(PlotGraphTest, BadOptionValuesExitTwoWithOneLine) {
  MakeSolvedGraph();
  const std::string in = Path("in.g2o");
  const std::string out = " -o " + Path("out.png");
  const struct {
    std::string arguments, message;
  } cases[] = {
      {in + " --size=900" + out, "--size=900: expected WIDTHxHEIGHT"},
      {in + " --size=20x20" + out, "--size=20x20: each side must be"},
      // A plain solve's summary has no classification to draw.
      {in + " --outliers=" + Path("plain.json") + out, "no \"outlier_edges\""},
      {in + " --outliers=" + Path("in.g2o") + out, ":1: not JSON"},
      {in + " --view=side" + out, "invalid choice: 'side'"},
  };
  ASSERT_EQ(RunSolve("--input=" + in +
                     " --quiet --max_iterations=0 "
                     "--summary_json=" +
                     Path("plain.json"))
                .exit_code,
            0);
  for (const auto& c : cases) {
    const RunResult run = Plot(c.arguments);
    EXPECT_EQ(run.exit_code, 2) << c.arguments;
    EXPECT_THAT(run.err, HasSubstr(c.message)) << c.arguments;
    EXPECT_FALSE(fs::exists(Path("out.png"))) << c.arguments;
  }
}

}  // namespace
}  // namespace liegraph
