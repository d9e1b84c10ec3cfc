// liegraph_solve as a user runs it: the embedded default, exit statuses,
// one-line errors with file:line, untouched outputs on bad input, the JSON
// summary and the written graph and trajectory.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "liegraph/datasets/g2o.h"
#include "liegraph/tests/support/tool_test_support.h"

namespace liegraph {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

using testing::Lines;
using testing::RunResult;
using testing::Slurp;
using SolveTool = testing::ToolTest;

TEST_F(SolveTool, EmbeddedDefaultSolvesAGeneratedSphere) {
  const RunResult run = RunSolve("--quiet --summary_json=" + Path("s.json"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.err, HasSubstr("embedded default"));
  EXPECT_THAT(run.out, HasSubstr("vs ground truth"));
  EXPECT_THAT(run.out, HasSubstr("CONVERGENCE"));
  const std::string json = Slurp(Path("s.json"));
  for (const char* key :
       {"\"dataset\": \"generated:sphere\"", "\"poses\": 2500",
        "\"ate_rmse_m\"", "\"rotation_rmse_deg\"", "\"rpe_rmse_m\"",
        "\"g2o_chi2_final\"", "\"chordal_final\"",
        "\"termination\": \"CONVERGENCE\""})
    EXPECT_THAT(json, HasSubstr(key));
}

// CHOLMOD must call the BLAS the build chose (LIEGRAPH_USE_OPENBLAS), not
// the one Debian's Ceres drags in: the summary names the library that
// defines the process's dgemm_.
TEST_F(SolveTool, FactorisationUsesTheConfiguredBlas) {
  const RunResult run =
      RunSolve("--quiet --max_iterations=0 --summary_json=" + Path("s.json"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string json = Slurp(Path("s.json"));
  const size_t at = json.find("\"blas\": \"");
  ASSERT_NE(at, std::string::npos) << json;
  const size_t begin = at + 9;
  const std::string blas = json.substr(begin, json.find('"', begin) - begin);
  ASSERT_FALSE(blas.empty()) << "no loaded library defines dgemm_";
  const std::string configured = LIEGRAPH_BLAS_LIBRARY;
  if (configured.empty()) GTEST_SKIP() << "built without LIEGRAPH_USE_OPENBLAS";
  EXPECT_EQ(fs::canonical(blas), fs::canonical(configured));
}

TEST_F(SolveTool, ProgressLinesGoToStderr) {
  ASSERT_EQ(RunGenerate("--shape=grid --poses=64 --output=" + Path("g.g2o"))
                .exit_code,
            0);
  const RunResult run = RunSolve("--input=" + Path("g.g2o"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.err, HasSubstr("iter    0  cost"));
  EXPECT_THAT(run.out, Not(HasSubstr("iter ")));
}

TEST_F(SolveTool, WritesTheSolutionTrajectoryAndSummary) {
  ASSERT_EQ(RunGenerate("--shape=torus --poses=200 --output=" + Path("g.g2o") +
                        " --ground_truth=" + Path("t.g2o"))
                .exit_code,
            0);
  const RunResult run = RunSolve(
      "--quiet --input=" + Path("g.g2o") + " --ground_truth=" + Path("t.g2o") +
      " --output=" + Path("out.g2o") + " --output_tum=" + Path("out.tum") +
      " --summary_json=" + Path("s.json") +
      " --objective=g2o --parametrization=so3xr3");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  PoseGraph solved;
  ASSERT_TRUE(ReadG2o(Path("out.g2o"), &solved).ok());
  EXPECT_EQ(solved.vertices().size(), 200u);
  EXPECT_EQ(Lines(Slurp(Path("out.tum"))), 200);
  const std::string json = Slurp(Path("s.json"));
  EXPECT_THAT(json, HasSubstr("\"objective\": \"g2o\""));
  EXPECT_THAT(json, HasSubstr("\"parametrization\": \"so3xr3\""));
  EXPECT_THAT(json, HasSubstr("\"ate_rmse_m\""));
}

TEST_F(SolveTool, MaxIterationsZeroReportsTheStart) {
  ASSERT_EQ(RunGenerate("--shape=sphere --poses=100 --output=" + Path("g.g2o"))
                .exit_code,
            0);
  const RunResult run = RunSolve(
      "--quiet --max_iterations=0 --init=file --input=" + Path("g.g2o") +
      " --summary_json=" + Path("s.json"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string json = Slurp(Path("s.json"));
  auto value = [&](const std::string& key) {
    const size_t at = json.find("\"" + key + "\": ");
    return std::stod(json.substr(at + key.size() + 4));
  };
  EXPECT_EQ(value("iterations"), 0);
  EXPECT_EQ(value("initial_cost"), value("final_cost"));
  EXPECT_EQ(value("g2o_chi2_initial"), value("g2o_chi2_final"));
}

// --certify: the certificate's verdict and figures in the JSON and one line
// of the summary, of the chordal stage with the default objective and of
// the solution with objective chordal; a planar graph too.
TEST_F(SolveTool, CertifyReportsTheCertificate) {
  ASSERT_EQ(RunGenerate("--shape=grid --poses=300 --output=" + Path("g.g2o"))
                .exit_code,
            0);
  ASSERT_EQ(
      RunGenerate("--shape=manhattan --poses=300 --output=" + Path("p.g2o"))
          .exit_code,
      0);
  struct Case {
    std::string arguments;
    std::string of;
  };
  for (const Case& c :
       {Case{"--input=" + Path("g.g2o"), "chordal_stage"},
        Case{"--input=" + Path("g.g2o") + " --objective=chordal", "solution"},
        Case{"--input=" + Path("p.g2o"), "chordal_stage"}}) {
    const RunResult run = RunSolve(c.arguments + " --quiet --certify " +
                                   "--summary_json=" + Path("s.json"));
    ASSERT_EQ(run.exit_code, 0) << c.arguments << ": " << run.err;
    EXPECT_THAT(run.out, HasSubstr("is the global optimum of the SE-Sync "
                                   "objective within"))
        << run.out;
    const std::string json = Slurp(Path("s.json"));
    EXPECT_THAT(json, HasSubstr("\"certify\": true"));
    EXPECT_THAT(json, HasSubstr("\"certified\": true"));
    EXPECT_EQ(testing::JsonString(json, "certificate_of"), c.of);
    EXPECT_LE(testing::JsonNumber(json, "relative_suboptimality_bound"), 1e-6);
    EXPECT_GE(testing::JsonNumber(json, "certificate_lower_bound"),
              (1 - 1e-6) * testing::JsonNumber(json, "certificate_objective"));
    EXPECT_GT(testing::JsonNumber(json, "certify_seconds"), 0);
    if (c.of == "solution")
      EXPECT_DOUBLE_EQ(testing::JsonNumber(json, "certificate_objective"),
                       testing::JsonNumber(json, "chordal_final"));
    else
      EXPECT_GT(testing::JsonNumber(json, "chordal_stage_iterations"), 0);
  }
  const RunResult robust =
      RunSolve("--input=" + Path("g.g2o") + " --certify --robust=gnc_tls");
  EXPECT_EQ(robust.exit_code, 2);
  EXPECT_EQ(Lines(robust.err), 1) << robust.err;
  EXPECT_THAT(robust.err, HasSubstr("certify needs robust none"));
}

// --certify from a saddle (an 8-cycle of identity measurements whose file
// poses wind once about z): the staircase climbs, and the certified optimum
// (0) is in the JSON and the text; --nostaircase leaves the refusal.
TEST_F(SolveTool, CertifyClimbsTheStaircaseFromASaddle) {
  std::ostringstream file;
  file.precision(17);
  const int n = 8;
  for (int k = 0; k < n; ++k) {
    const double half = 3.14159265358979323846 * k / n;
    file << "VERTEX_SE3:QUAT " << k << " 0 0 0 0 0 " << std::sin(half) << " "
         << std::cos(half) << "\n";
  }
  for (int k = 0; k < n; ++k) {
    file << "EDGE_SE3:QUAT " << k << " " << (k + 1) % n << " 0 0 0 0 0 0 1";
    for (int r = 0; r < 6; ++r)
      for (int c = r; c < 6; ++c) file << (r == c ? " 1" : " 0");
    file << "\n";
  }
  Write("w.g2o", file.str());
  const std::string common = "--input=" + Path("w.g2o") +
                             " --objective=chordal --init=file --certify "
                             "--summary_json=" +
                             Path("s.json");
  const RunResult run = RunSolve(common);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("staircase "));
  EXPECT_THAT(run.out, HasSubstr("is the global optimum"));
  std::string json = Slurp(Path("s.json"));
  EXPECT_THAT(json, HasSubstr("\"staircase_ran\": true"));
  EXPECT_THAT(json, HasSubstr("\"certified\": true"));
  EXPECT_GE(testing::JsonNumber(json, "staircase_certified_rank"), 4);
  EXPECT_LT(testing::JsonNumber(json, "chordal_final"), 1e-12);
  EXPECT_LT(testing::JsonNumber(json, "chordal_final"),
            testing::JsonNumber(json, "chordal_initial"));
  const RunResult off = RunSolve(common + " --nostaircase");
  ASSERT_EQ(off.exit_code, 0) << off.err;
  EXPECT_THAT(off.out, HasSubstr("NOT certified"));
  json = Slurp(Path("s.json"));
  EXPECT_THAT(json, HasSubstr("\"staircase_ran\": false"));
  EXPECT_THAT(json, HasSubstr("\"certified\": false"));
}

TEST_F(SolveTool, BadFlagsExitWithTwoAndOneLine) {
  for (const std::string& arguments :
       {std::string("--iterations=3"), std::string("--objective=se3"),
        std::string("--max_iterations=ten"),
        std::string("--loss=huber --loss_scale=-1"), std::string("stray")}) {
    const RunResult run = RunSolve(arguments);
    EXPECT_EQ(run.exit_code, 2) << arguments;
    EXPECT_EQ(Lines(run.err), 1) << arguments << ": " << run.err;
    EXPECT_THAT(run.err, HasSubstr("liegraph_solve: "));
  }
  EXPECT_THAT(RunSolve("--objective=se3").err,
              HasSubstr("expected se3log, so3r3log, g2o, chordal"));
}

TEST_F(SolveTool, BadInputExitsWithTwoAndTouchesNoOutput) {
  Write("bad.g2o",
        "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n"
        "VERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\n"
        "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 one 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 "
        "1 0 1\n");
  Write("previous.g2o", "previous contents\n");
  const RunResult run = RunSolve("--input=" + Path("bad.g2o") +
                                 " --output=" + Path("previous.g2o") +
                                 " --summary_json=" + Path("s.json"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_THAT(run.err, HasSubstr("bad.g2o:3: "));
  EXPECT_EQ(Slurp(Path("previous.g2o")), "previous contents\n");
  EXPECT_FALSE(fs::exists(Path("s.json")));
  for (const auto& entry :
       fs::directory_iterator(Path("")))  // no temporary left behind
    EXPECT_THAT(entry.path().filename().string(), Not(HasSubstr("tmp")));

  const RunResult missing =
      RunSolve("--input=" + Path("missing.g2o") + " --output=" + Path("o.g2o"));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, HasSubstr("missing.g2o: cannot open"));
  EXPECT_FALSE(fs::exists(Path("o.g2o")));
}

TEST_F(SolveTool, RefusesToOverwriteItsInput) {
  ASSERT_EQ(RunGenerate("--shape=sphere --poses=100 --output=" + Path("g.g2o"))
                .exit_code,
            0);
  const std::string before = Slurp(Path("g.g2o"));
  const RunResult run =
      RunSolve("--input=" + Path("g.g2o") + " --output=" + Path("g.g2o"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(Slurp(Path("g.g2o")), before);
}

// Standard streams: "-" reads standard input and writes standard output, so
// the tools sit in a pipe; the result is the same as through files.
TEST_F(SolveTool, GenerateIntoSolveThroughAPipeEqualsThroughFiles) {
  ASSERT_EQ(RunGenerate("--shape=torus --poses=300 --seed=4 --output=" +
                        Path("g.g2o"))
                .exit_code,
            0);
  ASSERT_EQ(RunSolve("--quiet --input=" + Path("g.g2o") +
                     " --output=" + Path("files.g2o"))
                .exit_code,
            0);
  const std::string pipe = std::string(LIEGRAPH_GENERATE_BINARY) +
                           " --shape=torus --poses=300 --seed=4 --output=- | " +
                           LIEGRAPH_SOLVE_BINARY +
                           " --quiet --input=- --output=- >" +
                           Path("piped.g2o") + " 2>" + Path("piped.err");
  ASSERT_EQ(std::system(pipe.c_str()), 0) << Slurp(Path("piped.err"));
  EXPECT_EQ(Slurp(Path("piped.g2o")), Slurp(Path("files.g2o")));
  // With the graph on standard output, the summary moves to standard error.
  EXPECT_THAT(Slurp(Path("piped.err")), HasSubstr("termination"));
  EXPECT_THAT(Slurp(Path("piped.err")), HasSubstr("dataset          <stdin>"));
}

TEST_F(SolveTool, AnEndlessLineOnStandardInputIsRefusedInBoundedMemory) {
  // 50 MB without a newline, under a 300 MB address-space limit: reading
  // it whole would not fit (it did not, before the line cap).
  const std::string command =
      "bash -c \"ulimit -v 300000; head -c 50000000 /dev/zero | tr '\\\\0' a"
      " | " +
      std::string(LIEGRAPH_SOLVE_BINARY) +
      " --input=- --output=" + Path("out.g2o") + "\" 2>" + Path("err.txt");
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_EQ(Slurp(Path("err.txt")),
            "liegraph_solve: <stdin>:1: line longer than 1048576 bytes\n");
  EXPECT_FALSE(fs::exists(Path("out.g2o")));
}

TEST_F(SolveTool, BinaryInputIsNotAG2oFile) {
  const RunResult run =
      RunSolve("--input=" + std::string(LIEGRAPH_SOLVE_BINARY));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "liegraph_solve: " + std::string(LIEGRAPH_SOLVE_BINARY) +
                         ": not a text file\n");
}

TEST_F(SolveTool, StandardStreamsCannotBeSharedByTwoFiles) {
  for (const std::string& arguments :
       {std::string("--output=- --summary_json=-"),
        std::string("--output_tum=- --output=-"),
        std::string("--input=- --ground_truth=-")}) {
    const RunResult run = RunSolve(arguments);
    EXPECT_EQ(run.exit_code, 2) << arguments;
    EXPECT_EQ(Lines(run.err), 1) << run.err;
  }
}

}  // namespace
}  // namespace liegraph
