// scripts/view-graph.py as a user runs it: one self-contained HTML page from
// a generated graph (start, solved, ground truth, rejected edges; 3-D and
// planar), written atomically, and every bad input refused with one line
// (the reader's file:line for a bad graph) and exit status 2. The page in a
// browser: python/tests/test_view_browser.py.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "liegraph/tests/support/tool_test_support.h"

namespace liegraph {
namespace {

using ::testing::HasSubstr;
using testing::JsonNumber;
using testing::Lines;
using ::testing::Not;
using testing::RunResult;
using testing::Slurp;
using ::testing::StartsWith;
namespace fs = std::filesystem;

constexpr char kPython[] = "/usr/bin/python3";

class ViewGraphTest : public testing::ToolTest {
 protected:
  void SetUp() override {
    ToolTest::SetUp();
    if (std::system((std::string(kPython) +
                     " -c 'import plotly, numpy, matplotlib' 2>/dev/null")
                        .c_str()) != 0) {
      GTEST_SKIP() << kPython << " lacks plotly, numpy or matplotlib "
                   << "(scripts/install-deps.sh installs them)";
    }
  }

  RunResult View(const std::string& arguments) const {
    return Exec(kPython, std::string(LIEGRAPH_VIEW_GRAPH_SCRIPT) +
                             " --module_dir=" + LIEGRAPH_PYTHON_DIR + " " +
                             arguments);
  }

  // A small grid (or another shape) with wrong loop closures, its truth, and
  // its robust solve.
  void MakeSolvedGraph(const std::string& name = "in",
                       const std::string& shape = "grid") const {
    ASSERT_EQ(RunGenerate("--shape=" + shape +
                          " --poses=64 --outlier_ratio=0.2 --seed=4"
                          " --output=" +
                          Path(name + ".g2o") +
                          " --ground_truth=" + Path(name + "_truth.g2o"))
                  .exit_code,
              0);
    ASSERT_EQ(RunSolve("--input=" + Path(name + ".g2o") +
                       " --robust=gnc_tls --quiet --output=" +
                       Path(name + "_solved.g2o") +
                       " --summary_json=" + Path(name + ".json"))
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

TEST_F(ViewGraphTest, WritesOneSelfContainedPageAndNothingElse) {
  MakeSolvedGraph();
  const int files_before = FilesInFolder();
  const RunResult run =
      View(Path("in.g2o") + " " + Path("in_solved.g2o") + " --ground_truth=" +
           Path("in_truth.g2o") + " --outliers=" + Path("in.json") +
           " --axes_every=8 --color=residual -o " + Path("out.html"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const std::string page = Slurp(Path("out.html"));
  EXPECT_THAT(page, StartsWith("<!DOCTYPE html>"));
  EXPECT_THAT(page, HasSubstr("plotly.js v"));  // embedded, not fetched
  EXPECT_THAT(page, Not(HasSubstr("<script src=")));
  EXPECT_THAT(page, HasSubstr("id=\"liegraph-data\""));
  const int outliers =
      static_cast<int>(JsonNumber(Slurp(Path("in.json")), "outliers"));
  ASSERT_GT(outliers, 0);
  EXPECT_THAT(page, HasSubstr("rejected by the robust solve (" +
                              std::to_string(outliers) + ")"));
  EXPECT_THAT(page, HasSubstr("ground truth (aligned)"));
  EXPECT_THAT(page, HasSubstr("log10 χ²"));
  EXPECT_THAT(page, HasSubstr("pose axes, every 8 poses"));
  // out.html, plus the two captured streams of the run; no temporary left.
  EXPECT_EQ(FilesInFolder(), files_before + 1);
}

TEST_F(ViewGraphTest, APlanarGraphIsDrawnIn2D) {
  ASSERT_EQ(RunGenerate("--shape=manhattan --poses=100 --seed=2 --output=" +
                        Path("planar.g2o"))
                .exit_code,
            0);
  const RunResult run = View(Path("planar.g2o") + " -o " + Path("out.html"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string page = Slurp(Path("out.html"));
  EXPECT_THAT(page, HasSubstr("\"dimension\":2"));
  EXPECT_THAT(page, HasSubstr("\"type\":\"scattergl\""));
}

TEST_F(ViewGraphTest, ABadGraphGetsTheReadersLineAndLeavesTheOutputAlone) {
  Write("bad.g2o",
        "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n"
        "VERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\n"
        "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 x 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 "
        "0 0 1 0 1\n");
  Write("out.html", "an earlier page");
  const RunResult run = View(Path("bad.g2o") + " -o " + Path("out.html"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_THAT(run.err, StartsWith("view-graph.py: " + Path("bad.g2o") +
                                  ":3: field qw ('x') is not a number"));
  EXPECT_EQ(Slurp(Path("out.html")), "an earlier page");
}

TEST_F(ViewGraphTest, AMissingSolvedFileIsNamed) {
  MakeSolvedGraph();
  const RunResult run = View(Path("in.g2o") + " " + Path("absent.g2o") +
                             " -o " + Path("out.html"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_THAT(run.err, HasSubstr(Path("absent.g2o") + ": cannot open"));
  EXPECT_FALSE(fs::exists(Path("out.html")));
}

TEST_F(ViewGraphTest, AFolderThatIsNotThereIsNamed) {
  MakeSolvedGraph();
  const std::string output = Path("no/such/folder/out.html");
  const RunResult run = View(Path("in.g2o") + " -o " + output);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_THAT(run.err, HasSubstr("No such file or directory"));
}

TEST_F(ViewGraphTest, BadOptionValuesExitTwo) {
  MakeSolvedGraph();
  MakeSolvedGraph("other", "sphere");
  ASSERT_EQ(RunSolve("--input=" + Path("in.g2o") +
                     " --quiet --max_iterations=0 --summary_json=" +
                     Path("plain.json"))
                .exit_code,
            0);
  ASSERT_EQ(RunGenerate("--shape=grid --poses=20 --seed=1 --output=" +
                        Path("small.g2o"))
                .exit_code,
            0);
  const std::string in = Path("in.g2o");
  const std::string out = " -o " + Path("out.html");
  const struct {
    std::string arguments, message;
    bool one_line;
  } cases[] = {
      // A plain solve's summary has no classification to draw.
      {in + " --outliers=" + Path("plain.json") + out, "no \"outlier_edges\"",
       true},
      {in + " --outliers=" + in + out, ":1: not JSON", true},
      {in + " --outliers=" + Path("other.json") + out,
       "the summary of another graph", true},
      {in + " " + Path("small.g2o") + out, "its vertices are not those of",
       true},
      {in + " --ground_truth=" + Path("small.g2o") + out, "lacks vertex", true},
      // argparse's own: the usage, then the message.
      {in + " --color=side" + out, "invalid choice: 'side'", false},
      {in + " --axes_every=-1" + out, "-1 is less than 0", false},
      {in + " --max_edges=0" + out, "0 is less than 1", false},
  };
  for (const auto& c : cases) {
    const RunResult run = View(c.arguments);
    EXPECT_EQ(run.exit_code, 2) << c.arguments;
    EXPECT_THAT(run.err, HasSubstr(c.message)) << c.arguments;
    if (c.one_line) EXPECT_EQ(Lines(run.err), 1) << run.err;
    EXPECT_FALSE(fs::exists(Path("out.html"))) << c.arguments;
  }
}

}  // namespace
}  // namespace liegraph
