// liegraph_solve on planar files as a user runs it: a planar --output
// (VERTEX_SE2 / EDGE_SE2) that reads back, the JSON's dimension and implied
// vertices, edge-only files solved with every vertex written, and the
// one-line exit-2 errors of init=file without poses, --dimension and files
// that mix dimensions.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>

#include "liegraph/datasets/g2o.h"
#include "liegraph/tests/support/tool_test_support.h"

namespace liegraph {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

using testing::JsonNumber;
using testing::Lines;
using testing::RunResult;
using testing::Slurp;
using PlanarSolveTool = testing::ToolTest;

// A square of four poses, odometry with loop closures, the vertices the
// odometry composed with noise, as a planar g2o text.
std::string SquareEdges() {
  return "EDGE_SE2 10 20 1.02 0.01 1.58 100 0 0 100 0 400\n"
         "EDGE_SE2 20 30 0.98 -0.02 1.55 100 0 0 100 0 400\n"
         "EDGE_SE2 30 40 1.01 0.03 1.60 100 0 0 100 0 400\n"
         "EDGE_SE2 40 10 0.99 0.02 1.56 100 0 0 100 0 400\n"
         "EDGE_SE2 10 30 1.03 0.97 3.12 50 5 0 80 0 300\n";
}
std::string SquareFile() {
  return "VERTEX_SE2 10 0 0 0\n"
         "VERTEX_SE2 20 1.1 0 1.6\n"
         "VERTEX_SE2 30 1 1.1 3.1\n"
         "VERTEX_SE2 40 0 0.9 -1.5\n" +
         SquareEdges();
}

int CountPrefix(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  std::string line;
  int count = 0;
  while (std::getline(in, line)) count += line.rfind(prefix, 0) == 0;
  return count;
}

TEST_F(PlanarSolveTool, WritesAPlanarGraphTrajectoryAndSummary) {
  Write("square.g2o", SquareFile());
  const RunResult run = RunSolve(
      "--quiet --input=" + Path("square.g2o") + " --output=" + Path("out.g2o") +
      " --output_tum=" + Path("out.tum") + " --summary_json=" + Path("s.json"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("planar, 4 poses, 5 edges"));
  EXPECT_THAT(run.out, HasSubstr("CONVERGENCE"));
  const std::string written = Slurp(Path("out.g2o"));
  EXPECT_EQ(CountPrefix(written, "VERTEX_SE2 "), 4);
  EXPECT_EQ(CountPrefix(written, "EDGE_SE2 "), 5);
  EXPECT_EQ(Lines(written), 9);
  EXPECT_THAT(written, Not(HasSubstr("SE3")));
  PoseGraph2D input, solved;
  ASSERT_TRUE(ReadG2o(Path("square.g2o"), &input).ok());
  const Status status = ReadG2o(Path("out.g2o"), &solved);
  ASSERT_TRUE(status.ok()) << status.message();
  ASSERT_EQ(solved.num_vertices(), 4);
  ASSERT_EQ(solved.num_edges(), 5);
  for (int e = 0; e < 5; ++e) {  // the edges as they were read
    EXPECT_EQ(solved.edges()[e].from, input.edges()[e].from);
    EXPECT_EQ(solved.edges()[e].measurement.angle(),
              input.edges()[e].measurement.angle());
    EXPECT_EQ(solved.edges()[e].information, input.edges()[e].information);
  }
  // The gauge (id 10) kept, the others moved.
  EXPECT_EQ(solved.vertices()[0].pose.translation(), Eigen::Vector2d::Zero());
  EXPECT_EQ(solved.vertices()[0].pose.angle(), 0.0);
  EXPECT_NE(solved.vertices()[1].pose.angle(),
            input.vertices()[1].pose.angle());
  // TUM: one line per pose, z = 0.
  const std::string tum = Slurp(Path("out.tum"));
  EXPECT_EQ(Lines(tum), 4);
  std::istringstream lines(tum);
  double stamp, v[7];
  while (lines >> stamp >> v[0] >> v[1] >> v[2] >> v[3] >> v[4] >> v[5] >> v[6])
    EXPECT_EQ(v[2], 0.0) << stamp;
  const std::string json = Slurp(Path("s.json"));
  EXPECT_EQ(JsonNumber(json, "dimension"), 2);
  EXPECT_EQ(JsonNumber(json, "implied_vertices"), 0);
  EXPECT_EQ(JsonNumber(json, "poses"), 4);
  EXPECT_EQ(JsonNumber(json, "edges"), 5);
  EXPECT_THAT(json, HasSubstr("\"parametrization\": \"se2\""));
  EXPECT_LT(JsonNumber(json, "final_cost"), JsonNumber(json, "initial_cost"));
}

TEST_F(PlanarSolveTool, PlanarChoicesAreNamedInTheSummary) {
  Write("square.g2o", SquareFile());
  const RunResult run = RunSolve("--quiet --input=" + Path("square.g2o") +
                                 " --objective=se2log "
                                 "--parametrization=angle_r2 --summary_json=" +
                                 Path("s.json"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string json = Slurp(Path("s.json"));
  EXPECT_THAT(json, HasSubstr("\"objective\": \"se2log\""));
  EXPECT_THAT(json, HasSubstr("\"parametrization\": \"angle_r2\""));
  // A 3-D choice on a planar graph is a bad flag for it.
  const RunResult bad = RunSolve("--quiet --input=" + Path("square.g2o") +
                                 " --parametrization=quaternion");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err,
            "liegraph_solve: parametrization quaternion is for 3-D graphs; "
            "planar graphs take se2, se2_left or angle_r2\n");
}

TEST_F(PlanarSolveTool, EdgeOnlyFileSolvesAndWritesEveryVertex) {
  Write("edges.g2o", SquareEdges());
  const RunResult run = RunSolve("--quiet --input=" + Path("edges.g2o") +
                                 " --output=" + Path("out.g2o") +
                                 " --summary_json=" + Path("s.json"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.err, HasSubstr("warning: " + Path("edges.g2o") +
                                 ": no VERTEX_SE2 lines: 4 vertices implied "
                                 "by the edges (no initial guess)"));
  EXPECT_THAT(run.out, HasSubstr("(vertices implied by the edges)"));
  const std::string written = Slurp(Path("out.g2o"));
  EXPECT_THAT(written, StartsWith("VERTEX_SE2 10 0 0 0\nVERTEX_SE2 20 "));
  EXPECT_EQ(CountPrefix(written, "VERTEX_SE2 "), 4);
  PoseGraph2D solved;
  G2oReadReport report;
  ASSERT_TRUE(ReadG2o(Path("out.g2o"), &solved, &report).ok());
  ASSERT_EQ(solved.num_vertices(), 4);
  EXPECT_EQ(solved.implied_vertices(), 0);  // they are vertex lines now
  const int64_t ids[] = {10, 20, 30, 40};
  for (int k = 0; k < 4; ++k) EXPECT_EQ(solved.vertices()[k].id, ids[k]);
  // Solved, not left at the identity: about a unit apart round the square.
  for (int k = 1; k < 4; ++k)
    EXPECT_GT(solved.vertices()[k].pose.translation().norm(), 0.5) << k;
  const std::string json = Slurp(Path("s.json"));
  EXPECT_EQ(JsonNumber(json, "dimension"), 2);
  EXPECT_EQ(JsonNumber(json, "implied_vertices"), 4);
}

TEST_F(PlanarSolveTool, InitFileOnAnEdgeOnlyFileExitsWithTwo) {
  Write("edges.g2o", SquareEdges());
  const RunResult run =
      RunSolve("--quiet --init=file --input=" + Path("edges.g2o") +
               " --output=" + Path("out.g2o"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_EQ(run.err, "liegraph_solve: " + Path("edges.g2o") +
                         ": no vertex lines (4 vertices implied by the "
                         "edges): init file has no poses to start from; pass "
                         "--init=chordal\n");
  EXPECT_FALSE(fs::exists(Path("out.g2o")));
}

TEST_F(PlanarSolveTool, DimensionFlagInsistsOnADimension) {
  Write("square.g2o", SquareFile());
  Write("cube.g2o",
        "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\n"
        "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 "
        "1 0 1\n");
  RunResult run =
      RunSolve("--quiet --dimension=3 --input=" + Path("square.g2o") +
               " --output=" + Path("o.g2o"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "liegraph_solve: " + Path("square.g2o") +
                         ": a planar graph, but --dimension asks for 3-D\n");
  EXPECT_FALSE(fs::exists(Path("o.g2o")));
  run = RunSolve("--quiet --dimension=2 --input=" + Path("cube.g2o"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "liegraph_solve: " + Path("cube.g2o") +
                         ": a 3-D graph, but --dimension asks for planar\n");
  // The right dimension, or auto, solves.
  EXPECT_EQ(
      RunSolve("--quiet --dimension=2 --input=" + Path("square.g2o")).exit_code,
      0);
  EXPECT_EQ(
      RunSolve("--quiet --dimension=3 --input=" + Path("cube.g2o")).exit_code,
      0);
  run = RunSolve("--dimension=4 --input=" + Path("square.g2o"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_THAT(run.err, HasSubstr("expected auto, 2 or 3"));
}

TEST_F(PlanarSolveTool, EdgeOnlyFileOfTheWrongDimensionIsOneLine) {
  Write("edges.g2o", SquareEdges());
  const RunResult run =
      RunSolve("--quiet --dimension=3 --input=" + Path("edges.g2o"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "liegraph_solve: " + Path("edges.g2o") +
                         ": a planar graph, but --dimension asks for 3-D\n");
}

TEST_F(PlanarSolveTool, MixedDimensionFileExitsWithTwoAtItsLine) {
  Write("mixed.g2o",
        "# a planar file\nVERTEX_SE2 0 0 0 0\n"
        "VERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\n"
        "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n");
  Write("previous.g2o", "previous contents\n");
  const RunResult run = RunSolve("--quiet --input=" + Path("mixed.g2o") +
                                 " --output=" + Path("previous.g2o") +
                                 " --summary_json=" + Path("s.json"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "liegraph_solve: " + Path("mixed.g2o") +
                         ":3: VERTEX_SE3:QUAT in a planar file (line 2 is "
                         "VERTEX_SE2): a file holds poses of one dimension\n");
  EXPECT_EQ(Slurp(Path("previous.g2o")), "previous contents\n");
  EXPECT_FALSE(fs::exists(Path("s.json")));
}

TEST_F(PlanarSolveTool, GroundTruthMustHaveTheInputsDimension) {
  Write("square.g2o", SquareFile());
  Write("cube.g2o",
        "VERTEX_SE3:QUAT 10 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 20 1 0 0 0 0 0 1\n"
        "EDGE_SE3:QUAT 10 20 1 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 "
        "0 1 0 1\n");
  RunResult run = RunSolve("--quiet --input=" + Path("square.g2o") +
                           " --ground_truth=" + Path("cube.g2o"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "liegraph_solve: " + Path("cube.g2o") +
                         ": a 3-D graph, but the input is planar\n");
  // A planar truth (here the input itself) gives the planar ATE.
  Write("truth.g2o", SquareFile());
  run = RunSolve("--quiet --input=" + Path("square.g2o") + " --ground_truth=" +
                 Path("truth.g2o") + " --summary_json=" + Path("s.json"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_GE(JsonNumber(Slurp(Path("s.json")), "ate_rmse_m"), 0);
}

// Issue "A certificate is never vacuous": the winding local minimum of a
// planar 8-cycle round a regular polygon, translation information 1e6 and
// rotation information 1e-6, certified where it stands. Its objective
// (9.4e-6) was once below the rounding floor and reported certified with a
// relative bound of 1; now the text line and the JSON refuse it and say
// why.
TEST_F(PlanarSolveTool, CertifyRefusesATinyKappaLocalMinimumAndSaysWhy) {
  std::ostringstream file;
  file.precision(17);
  const int n = 8;
  const double pi = 3.14159265358979323846;
  double x = 0, y = 0;
  for (int k = 0; k < n; ++k) {
    const double angle = 2 * pi * k / n;
    file << "VERTEX_SE2 " << k << " " << x << " " << y << " "
         << (angle > pi ? angle - 2 * pi : angle) << "\n";
    x += std::cos(angle);
    y += std::sin(angle);
  }
  for (int k = 0; k < n; ++k)
    file << "EDGE_SE2 " << k << " " << (k + 1) % n
         << " 1 0 0 1e6 0 0 1e6 0 1e-6\n";
  Write("polygon.g2o", file.str());
  const RunResult run =
      RunSolve("--input=" + Path("polygon.g2o") +
               " --init=file --objective=chordal --certify --max_iterations=0 "
               "--nostaircase --summary_json=" +
               Path("s.json"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out,
              HasSubstr("certificate      NOT certified: the solution may be "
                        "a local minimum of the SE-Sync objective"));
  EXPECT_THAT(run.out, Not(HasSubstr("global optimum")));
  const std::string json = Slurp(Path("s.json"));
  EXPECT_THAT(json, HasSubstr("\"certified\": false"));
  EXPECT_THAT(json,
              HasSubstr("\"certificate_verdict\": \"negative_curvature\""));
  EXPECT_NEAR(JsonNumber(json, "certificate_objective"), 9.3725830020e-6,
              1e-15);
  EXPECT_LT(JsonNumber(json, "certificate_objective_resolution"), 1e-12);
  EXPECT_GT(JsonNumber(json, "relative_suboptimality_bound"),
            JsonNumber(json, "certify_tolerance"));
}

}  // namespace
}  // namespace liegraph
