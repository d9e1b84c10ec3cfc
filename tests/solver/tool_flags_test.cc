// liegraph_solve's flags one by one, as a user tries them: each is accepted,
// changes what the tool says, and a bad value exits with 2 and one line;
// the summary JSON's trace and memory; exit status 1 on a solver failure;
// atomic outputs; the reader's thresholds and an unreadable input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "liegraph/datasets/g2o.h"
#include "liegraph/tests/support/tool_test_support.h"
#include "liegraph/tools/heap.h"

namespace liegraph {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::JsonNumber;
using testing::JsonString;
using testing::Lines;
using ::testing::Not;
using testing::RunResult;
using testing::Slurp;

class SolveFlags : public testing::ToolTest {
 protected:
  void SetUp() override {
    ToolTest::SetUp();
    ASSERT_EQ(
        RunGenerate("--shape=grid --poses=125 --output=" + Path("grid.g2o"))
            .exit_code,
        0);
  }
  // Solves the grid with `flags`; the summary JSON's text.
  std::string SolveGrid(const std::string& flags, RunResult* run = nullptr) {
    const RunResult result =
        RunSolve("--quiet --input=" + Path("grid.g2o") +
                 " --summary_json=" + Path("s.json") + " " + flags);
    EXPECT_EQ(result.exit_code, 0) << flags << ": " << result.err;
    if (run != nullptr) *run = result;
    return Slurp(Path("s.json"));
  }
  void ExpectBadValue(const std::string& flags, const std::string& message) {
    const RunResult run =
        RunSolve("--input=" + Path("grid.g2o") +
                 " --output=" + Path("never.g2o") + " " + flags);
    EXPECT_EQ(run.exit_code, 2) << flags;
    EXPECT_EQ(Lines(run.err), 1) << flags << ": " << run.err;
    EXPECT_THAT(run.err, HasSubstr(message)) << flags;
    EXPECT_FALSE(fs::exists(Path("never.g2o"))) << flags;
  }
};

TEST_F(SolveFlags, TrustRegion) {
  EXPECT_EQ(JsonString(SolveGrid(""), "trust_region"), "levenberg_marquardt");
  RunResult run;
  const std::string json =
      SolveGrid("--trust_region=dogleg --ceres_report", &run);
  EXPECT_EQ(JsonString(json, "trust_region"), "dogleg");
  EXPECT_THAT(run.err, HasSubstr("DOGLEG"));
  ExpectBadValue("--trust_region=newton",
                 "unknown value 'newton' for --trust_region (expected "
                 "levenberg_marquardt, dogleg)");
}

TEST_F(SolveFlags, InitialTrustRegionRadius) {
  const std::string near_gauss_newton = SolveGrid("");
  const std::string damped = SolveGrid("--initial_trust_region_radius=1e-2");
  EXPECT_EQ(JsonNumber(damped, "initial_trust_region_radius"), 1e-2);
  // A small first radius damps the first steps: more iterations.
  EXPECT_GT(JsonNumber(damped, "iterations"),
            JsonNumber(near_gauss_newton, "iterations"));
  ExpectBadValue("--initial_trust_region_radius=0",
                 "initial_trust_region_radius must be finite and > 0 (got 0)");
  ExpectBadValue("--initial_trust_region_radius=1e20",
                 "max_trust_region_radius must be >= "
                 "initial_trust_region_radius");
}

TEST_F(SolveFlags, ConjugateGradientTolerancesAndIterations) {
  const std::string loose = SolveGrid("--linear_solver=cgnr");
  EXPECT_EQ(JsonString(loose, "linear_solver"), "cgnr");
  EXPECT_EQ(JsonNumber(loose, "cg_tolerance"), 0.3);
  EXPECT_EQ(JsonNumber(loose, "max_cg_iterations"), 500);
  EXPECT_EQ(JsonString(loose, "preconditioner"), "jacobi");
  const std::string tree =
      SolveGrid("--linear_solver=cgnr --preconditioner=subgraph");
  EXPECT_EQ(JsonString(tree, "preconditioner"), "subgraph");
  EXPECT_THAT(JsonString(tree, "linear_solver_reason"),
              HasSubstr("subgraph preconditioner"));
  ExpectBadValue("--preconditioner=ilu",
                 "unknown value 'ilu' for --preconditioner");
  ExpectBadValue(
      "--preconditioner=subgraph --linear_solver=sparse_normal_cholesky",
      "preconditioner subgraph is for linear_solver cgnr");
  const std::string capped =
      SolveGrid("--linear_solver=cgnr --max_cg_iterations=1");
  EXPECT_EQ(JsonNumber(capped, "max_cg_iterations"), 1);
  // One CG step per LM step is a poor step: more LM iterations.
  EXPECT_GT(JsonNumber(capped, "iterations"), JsonNumber(loose, "iterations"));
  const std::string tight =
      SolveGrid("--linear_solver=cgnr --cg_tolerance=1e-6");
  EXPECT_EQ(JsonNumber(tight, "cg_tolerance"), 1e-6);
  EXPECT_LE(JsonNumber(tight, "iterations"), JsonNumber(loose, "iterations"));
  ExpectBadValue("--cg_tolerance=1.5", "cg_tolerance must be in (0, 1)");
  ExpectBadValue("--max_cg_iterations=0", "max_cg_iterations must be >= 1");
}

TEST_F(SolveFlags, Heap) {
  for (const char* mode : {"huge_pages", "keep", "glibc"}) {
    EXPECT_EQ(JsonString(SolveGrid(std::string("--heap=") + mode), "heap"),
              mode);
    EXPECT_EQ(JsonString(SolveGrid(std::string("--heap ") + mode), "heap"),
              mode);
  }
  ExpectBadValue("--heap=tcmalloc", "unknown value 'tcmalloc' for --heap");
}

// --heap=huge_pages runs the tool again with glibc's huge-page tunable added
// to the user's GLIBC_TUNABLES when the input is large (here: the grid and
// 64 MiB of comments), once; a hugetlb the user set (=0 opts out) is kept;
// smaller inputs and the other modes leave the environment as it is. The
// second start gets the flags as parsed, so a flag file is read once.
TEST_F(SolveFlags, HeapHugePageTunable) {
  if (!kHaveHugePageTunable)
    GTEST_SKIP() << "glibc.malloc.hugetlb needs glibc 2.35 or later";
  {
    std::ofstream big(Path("big.g2o"));
    big << Slurp(Path("grid.g2o"));
    const std::string comment = "# " + std::string(1021, 'x') + "\n";
    for (int64_t written = 0; written < kHugePageTunableInputBytes;
         written += static_cast<int64_t>(comment.size()))
      big << comment;
  }
  // The summary's glibc_tunables, with " (again)" if the run says it was
  // started again; `run` gets the run.
  const auto tunables_seen = [this](const std::string& environment,
                                    const std::string& flags,
                                    RunResult* run = nullptr) {
    fs::remove(Path("s.json"));
    const RunResult result =
        Exec("timeout 60 env " + environment + " " + LIEGRAPH_SOLVE_BINARY,
             "--quiet --summary_json=" + Path("s.json") + " " + flags);
    EXPECT_EQ(result.exit_code, 0) << environment << " " << flags << result.err;
    if (run != nullptr) *run = result;
    const std::string json = Slurp(Path("s.json"));
    const bool again = json.find("\"started_again_for_huge_pages\": true") !=
                       std::string::npos;
    return JsonString(json, "glibc_tunables") + (again ? " (again)" : "");
  };
  const std::string big = "--input=" + Path("big.g2o");
  const std::string small = "--input=" + Path("grid.g2o");
  const std::string unset = "-u GLIBC_TUNABLES";
  const std::string again = std::string(kHugePageTunable) + " (again)";
  EXPECT_EQ(tunables_seen(unset, big), again);
  EXPECT_EQ(tunables_seen("GLIBC_TUNABLES=glibc.malloc.arena_max=2", big),
            "glibc.malloc.arena_max=2:" + again);
  EXPECT_EQ(tunables_seen("GLIBC_TUNABLES=glibc.malloc.hugetlb=0", big),
            "glibc.malloc.hugetlb=0");
  EXPECT_EQ(tunables_seen(unset, small), "");
  EXPECT_EQ(tunables_seen(unset, big + " --heap=keep"), "");
  EXPECT_EQ(tunables_seen(unset, big + " --heap=glibc"), "");
  // The second start gets every flag: the command line's and those of a flag
  // file named in a flag file.
  Write("inner.txt", "--max_iterations=1\n");
  Write("outer.txt", "--flagfile=" + Path("inner.txt") + "\n");
  RunResult run;
  EXPECT_EQ(tunables_seen(unset,
                          big + " --output " + Path("solved.g2o") +
                              " -flagfile " + Path("outer.txt"),
                          &run),
            again);
  EXPECT_TRUE(fs::exists(Path("solved.g2o")));
  EXPECT_THAT(run.out, HasSubstr("after 1 iterations"));
  // A second start never starts a third.
  EXPECT_EQ(tunables_seen(unset + " " + kStartedAgainVariable + "=1", big), "");
}

TEST_F(SolveFlags, CeresReport) {
  RunResult run;
  SolveGrid("", &run);
  EXPECT_THAT(run.err, Not(HasSubstr("Solver Summary")));
  SolveGrid("--ceres_report", &run);
  EXPECT_THAT(run.err, HasSubstr("Solver Summary"));
  EXPECT_THAT(run.err, HasSubstr("Linear solver"));
  ExpectBadValue("--ceres_report=maybe", "ceres_report");
}

TEST_F(SolveFlags, TheTraceHasOneRowPerIterationAndPeakMemoryIsThere) {
  const std::string json = SolveGrid("");
  const int iterations = static_cast<int>(JsonNumber(json, "iterations"));
  ASSERT_GT(iterations, 0);
  const size_t begin = json.find("\"trace\": [");
  ASSERT_NE(begin, std::string::npos);
  const std::string trace = json.substr(begin, json.find("]]", begin) - begin);
  // Rows: iteration 0 (the start) and one per iteration.
  EXPECT_EQ(std::count(trace.begin(), trace.end(), '\n'), iterations + 1);
  EXPECT_THAT(trace, HasSubstr("\n    [" + std::to_string(iterations) + ", "));
  const double peak = JsonNumber(json, "peak_rss_mb");
  EXPECT_GT(peak, 5);
  EXPECT_LT(peak, 2000);
}

// A start whose cost overflows: Ceres cannot solve it. Exit status 1, and
// the result (here: the start) is still written.
TEST_F(SolveFlags, SolverFailureExitsWithOneAndWritesTheResult) {
  const std::string information =
      " 1e10 0 0 0 0 0 1e10 0 0 0 0 1e10 0 0 0 1 0 0 1 0 1\n";
  Write("huge.g2o",
        "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n"
        "VERTEX_SE3:QUAT 1 1e300 0 0 0 0 0 1\n"
        "VERTEX_SE3:QUAT 2 -1e300 0 0 0 0 0 1\n"
        "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1" +
            information + "EDGE_SE3:QUAT 1 2 1 0 0 0 0 0 1" + information);
  const RunResult run = RunSolve(
      "--quiet --init=file --input=" + Path("huge.g2o") +
      " --output=" + Path("out.g2o") + " --summary_json=" + Path("s.json"));
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_THAT(run.out, HasSubstr("FAILURE"));
  PoseGraph written;
  ASSERT_TRUE(ReadG2o(Path("out.g2o"), &written).ok());
  EXPECT_EQ(written.num_vertices(), 3);
  EXPECT_EQ(JsonString(Slurp(Path("s.json")), "termination"), "FAILURE");
  EXPECT_THAT(Slurp(Path("s.json")), HasSubstr("\"usable\": false"));
}

// An output that cannot be written leaves what was there and no temporary
// file, and exits with 3; so for each output flag.
TEST_F(SolveFlags, OutputsAreWrittenAtomically) {
  for (const char* flag : {"--output", "--output_tum", "--summary_json"}) {
    SCOPED_TRACE(flag);
    fs::create_directory(Path("taken"));
    Write("taken/keep", "kept");
    const RunResult run = RunSolve("--quiet --input=" + Path("grid.g2o") + " " +
                                   flag + "=" + Path("taken"));
    EXPECT_EQ(run.exit_code, 3);
    EXPECT_EQ(Lines(run.err), 1) << run.err;
    EXPECT_THAT(run.err, HasSubstr(Path("taken") + ": cannot write: "));
    EXPECT_EQ(Slurp(Path("taken/keep")), "kept");
    for (const auto& entry : fs::directory_iterator(Path("")))
      EXPECT_THAT(entry.path().filename().string(), Not(HasSubstr(".tmp.")));
    fs::remove_all(Path("taken"));
  }
}

// The reader's thresholds at their boundaries, through the tool: a
// quaternion norm off 1 by 0.9e-6 is silent, by 1.1e-6 warned; a norm of
// 1.1e-12 is normalised, one of 0.9e-12 refused.
TEST_F(SolveFlags, QuaternionNormThresholds) {
  const std::string information =
      " 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\n";
  auto graph = [&](const std::string& qw) {
    return "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 1 0 0 0 0 0 " +
           qw + "\nEDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1" + information;
  };
  Write("quiet.g2o", graph("1.0000009"));
  Write("warned.g2o", graph("1.0000011"));
  Write("tiny.g2o", graph("1.1e-12"));
  Write("zero.g2o", graph("0.9e-12"));
  RunResult run = RunSolve("--quiet --input=" + Path("quiet.g2o"));
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_THAT(run.err, Not(HasSubstr("warning")));
  run = RunSolve("--quiet --input=" + Path("warned.g2o"));
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_THAT(run.err, HasSubstr("warned.g2o:2: quaternion norm 1.0000011 is "
                                 "not 1; normalised"));
  run = RunSolve("--quiet --input=" + Path("tiny.g2o"));
  EXPECT_EQ(run.exit_code, 0) << run.err;
  run = RunSolve("--quiet --input=" + Path("zero.g2o"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr("zero.g2o:2: quaternion norm 9e-13 is below "
                                 "1e-12"));
}

// A file the user may not read. As root, the tool runs as nobody (setpriv,
// util-linux): root reads every file.
TEST_F(SolveFlags, UnreadableInputIsABadInput) {
  Write("secret.g2o", Slurp(Path("grid.g2o")));
  ASSERT_EQ(::chmod(Path("secret.g2o").c_str(), 0), 0);
  std::string prefix;
  if (::geteuid() == 0) {
    if (std::system("command -v setpriv >/dev/null") != 0)
      GTEST_SKIP() << "running as root and setpriv is missing";
    // nobody must reach the folder to find the file.
    ::chmod(Path("").c_str(), 0755);
    prefix = "setpriv --reuid=65534 --regid=65534 --clear-groups ";
  }
  const std::string command = prefix + LIEGRAPH_SOLVE_BINARY +
                              " --input=" + Path("secret.g2o") + " 2>" +
                              Path("err.txt");
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_EQ(Slurp(Path("err.txt")), "liegraph_solve: " + Path("secret.g2o") +
                                        ": cannot open: Permission denied\n");
}

// The robust solve as a user runs it on a corrupted graph: the outliers in
// the JSON and the summary, precision and recall against the ground truth,
// the graph without them, and bad values of its flags.
TEST_F(SolveFlags, RobustSolveReportsAndWritesItsOutliers) {
  ASSERT_EQ(
      RunGenerate("--shape=sphere --poses=400 --seed=2 "
                  "--outlier_ratio=0.4 --output=" +
                  Path("bad.g2o") + " --ground_truth=" + Path("truth.g2o") +
                  " --output_inliers=" + Path("clean.g2o"))
          .exit_code,
      0);
  PoseGraph corrupted, clean;
  ASSERT_TRUE(ReadG2o(Path("bad.g2o"), &corrupted).ok());
  ASSERT_TRUE(ReadG2o(Path("clean.g2o"), &clean).ok());
  const int planted = corrupted.num_edges() - clean.num_edges();
  ASSERT_GT(planted, 50);
  const RunResult run = RunSolve(
      "--input=" + Path("bad.g2o") + " --ground_truth=" + Path("truth.g2o") +
      " --robust=gnc_tls --output_inliers=" + Path("inliers.g2o") +
      " --summary_json=" + Path("s.json"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.err, HasSubstr("gnc "));  // the GNC steps' progress
  EXPECT_THAT(run.out,
              HasSubstr(std::to_string(planted) + " outliers of " +
                        std::to_string(corrupted.num_edges()) + " edges"));
  EXPECT_THAT(run.out, HasSubstr("precision 1.0000, recall 1.0000"));
  const std::string json = Slurp(Path("s.json"));
  EXPECT_EQ(JsonNumber(json, "outliers"), planted);
  EXPECT_EQ(JsonNumber(json, "outlier_precision"), 1.0);
  EXPECT_EQ(JsonNumber(json, "true_outliers"), planted);
  // A generated graph's information is right: the estimates are near 1.
  EXPECT_THAT(json, HasSubstr("\"inlier_scale\": \"estimated\""));
  EXPECT_GE(JsonNumber(json, "inlier_scale_rounds"), 1);
  for (const char* key : {"inlier_translation_scale", "inlier_rotation_scale",
                          "inlier_noise_scale"}) {
    EXPECT_GT(JsonNumber(json, key), 0.3) << key;
    EXPECT_LT(JsonNumber(json, key), 3.0) << key;
  }
  EXPECT_GT(JsonNumber(json, "inlier_scale_factor"), 0.3);
  EXPECT_LT(JsonNumber(json, "inlier_scale_factor"), 10.0);
  EXPECT_THAT(run.out, HasSubstr("inlier scale     estimated: the noise's "
                                 "variance is "));
  // One row per outlier: from, to, line, weight.
  const size_t begin = json.find("\"outlier_edges\": [");
  ASSERT_NE(begin, std::string::npos);
  const std::string rows = json.substr(begin, json.find("]]", begin) - begin);
  EXPECT_EQ(std::count(rows.begin(), rows.end(), '\n'), planted);
  PoseGraph inliers;
  ASSERT_TRUE(ReadG2o(Path("inliers.g2o"), &inliers).ok());
  EXPECT_EQ(inliers.num_edges(), clean.num_edges());
  for (int e = 0; e < inliers.num_edges(); ++e) {
    EXPECT_EQ(inliers.edges()[e].from, clean.edges()[e].from);
    EXPECT_EQ(inliers.edges()[e].to, clean.edges()[e].to);
  }
}

TEST_F(SolveFlags, RobustFlagsRefuseBadValues) {
  ExpectBadValue("--robust=ransac", "unknown value 'ransac' for --robust");
  ExpectBadValue("--robust=gnc_tls --inlier_threshold=1.5",
                 "inlier_threshold must be in (0, 1)");
  ExpectBadValue("--robust=gnc_tls --trusted_edges=loops",
                 "unknown value 'loops' for --trusted_edges");
  ExpectBadValue("--robust=gnc_tls --inlier_scale=median",
                 "unknown value 'median' for --inlier_scale");
  ExpectBadValue("--robust=gnc_tls --inlier_scale_margin=0.5",
                 "inlier_scale_margin must be >= 1");
  ExpectBadValue("--robust=gnc_tls --gnc_mu_step=1",
                 "gnc_mu_step must be finite and > 1");
  ExpectBadValue("--robust=gnc_tls --loss=cauchy",
                 "loss must be none with robust gnc_tls");
  ExpectBadValue("--robust=gnc_gm --objective=chordal",
                 "needs whitened residuals");
  ExpectBadValue("--robust=gnc_tls --gnc_start=odometry",
                 "unknown value 'odometry' for --gnc_start");
}

// A write that fails part-way (here: a file-size limit below the output's
// size, its signal ignored so that write() fails with EFBIG) leaves an
// existing regular file as it was: the temporary file is dropped, never
// renamed over it.
TEST_F(SolveFlags, AFailedWriteKeepsTheExistingFileWhole) {
  Write("out.g2o", "the previous solution\n");
  const RunResult run = Exec(
      "ulimit -f 2; trap '' XFSZ; " LIEGRAPH_SOLVE_BINARY,
      "--quiet --input=" + Path("grid.g2o") + " --output=" + Path("out.g2o"));
  EXPECT_EQ(run.exit_code, 3) << run.err;
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_THAT(run.err, HasSubstr(Path("out.g2o") + ": cannot write"));
  EXPECT_EQ(Slurp(Path("out.g2o")), "the previous solution\n");
  for (const auto& entry : fs::directory_iterator(Path("")))
    EXPECT_THAT(entry.path().filename().string(), Not(HasSubstr(".tmp.")));
}

TEST_F(SolveFlags, TheInlierOutputIsAtomic) {
  fs::create_directory(Path("taken"));
  const RunResult run =
      RunSolve("--quiet --robust=gnc_tls --input=" + Path("grid.g2o") +
               " --output_inliers=" + Path("taken"));
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_THAT(run.err, HasSubstr(Path("taken") + ": cannot write: "));
  for (const auto& entry : fs::directory_iterator(Path("")))
    EXPECT_THAT(entry.path().filename().string(), Not(HasSubstr(".tmp.")));
}

}  // namespace
}  // namespace liegraph
