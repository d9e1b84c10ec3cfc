// The liegraph_generate binary: exit codes, one-line errors, no files on
// bad flags, reproducible bytes, readable output.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>

#include "liegraph/datasets/g2o.h"
#include "liegraph/tests/support/graph_test_support.h"
#include "test_util.h"

namespace liegraph {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using testing_util::FileContents;
using testing_util::TempDir;

struct ToolRun {
  int exit_code = -1;
  std::string stderr_text;
};

ToolRun RunGenerate(const TempDir& dir, const std::string& arguments) {
  const std::string err =
      dir.path() + "/../" +
      std::filesystem::path(dir.path()).filename().string() + ".stderr";
  const std::string command = std::string("'") + LIEGRAPH_GENERATE_BINARY +
                              "' " + arguments + " 2>'" + err + "' >/dev/null";
  const int status = std::system(command.c_str());
  ToolRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.stderr_text = FileContents(err);
  std::filesystem::remove(err);
  return run;
}

void ExpectBadFlags(const std::string& arguments, const std::string& message) {
  ASSERT_FALSE(message.empty()) << "an empty message matches anything";
  TempDir dir;
  const ToolRun run =
      RunGenerate(dir, arguments + " --output=" + dir.File("out.g2o") +
                           " --ground_truth=" + dir.File("truth.g2o"));
  EXPECT_EQ(run.exit_code, 2) << arguments;
  EXPECT_THAT(run.stderr_text, HasSubstr(message)) << arguments;
  EXPECT_EQ(std::count(run.stderr_text.begin(), run.stderr_text.end(), '\n'), 1)
      << run.stderr_text;
  EXPECT_THAT(dir.Entries(), IsEmpty()) << arguments;
}

TEST(GenerateToolTest, BadFlagsExitWithTwoAndTouchNothing) {
  ExpectBadFlags(
      "--shape=cube",
      "liegraph_generate: unknown value 'cube' for --shape "
      "(expected sphere, torus, grid, corridor, random, manhattan, city)");
  ExpectBadFlags("--no_such_flag=3",
                 "unknown command line flag 'no_such_flag'");
  ExpectBadFlags("--poses=12abc",
                 "illegal value '12abc' specified for int32 flag 'poses'");
  ExpectBadFlags("--seed=-1",
                 "illegal value '-1' specified for uint64 flag 'seed'");
  ExpectBadFlags("--rotation_sigma=nan",
                 "rotation_sigma must be > 0 (got nan)");
  ExpectBadFlags("--rotation_sigma=-0.1", "rotation_sigma must be > 0");
  ExpectBadFlags("--outlier_ratio 2", "outlier_ratio must be in [0, 1]");
  ExpectBadFlags("--shape=grid --rings=3", "rings and per_ring apply only");
  ExpectBadFlags("stray", "unexpected argument 'stray'");
  // --poses takes the next argument, "--output=…", as its value.
  ExpectBadFlags("--poses", "specified for int32 flag 'poses'");
}

TEST(GenerateToolTest, EachOutputAloneAndNoTwoOnOneFile) {
  TempDir dir;
  // --output_inliers alone is enough (it used to be refused as the same
  // file as an empty --output and --ground_truth).
  ToolRun run = RunGenerate(dir, "--shape=grid --poses=50 --output_inliers=" +
                                     dir.File("inliers.g2o"));
  EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
  EXPECT_TRUE(std::filesystem::exists(dir.File("inliers.g2o")));
  run = RunGenerate(dir,
                    "--shape=grid --poses=50 --output=" + dir.File("same.g2o") +
                        " --output_inliers=" + dir.File("same.g2o"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.stderr_text,
              HasSubstr("--output and --output_inliers must be different"));
  EXPECT_FALSE(std::filesystem::exists(dir.File("same.g2o")));
}

TEST(GenerateToolTest, NothingToWriteIsABadFlag) {
  TempDir dir;
  const ToolRun run = RunGenerate(dir, "--shape=grid");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.stderr_text, HasSubstr("nothing to write"));
}

TEST(GenerateToolTest, WritesReadableReproducibleFiles) {
  TempDir dir;
  const std::string flags =
      "--shape=torus --rings=6 --per_ring=10 --seed=5 --outlier_ratio=0.1 "
      "--rotation_sigma=0.02 --translation_sigma=0.1";
  ToolRun run =
      RunGenerate(dir, flags + " --output=" + dir.File("a.g2o") +
                           " --ground_truth=" + dir.File("a_truth.g2o"));
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  run = RunGenerate(dir, flags + " --output " + dir.File("b.g2o"));
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  EXPECT_THAT(dir.Entries(), ElementsAre("a.g2o", "a_truth.g2o", "b.g2o"));
  EXPECT_EQ(FileContents(dir.File("a.g2o")), FileContents(dir.File("b.g2o")));
  EXPECT_NE(FileContents(dir.File("a.g2o")),
            FileContents(dir.File("a_truth.g2o")));
  // 59 odometry + 60 closures; the truth file leaves out the 6 outliers
  // (10% of the closures) that replaced closures in the noisy graph.
  for (const char* name : {"a.g2o", "a_truth.g2o"}) {
    PoseGraph graph;
    G2oReadReport report;
    ASSERT_TRUE(ReadG2o(dir.File(name), &graph, &report).ok());
    EXPECT_EQ(graph.vertices().size(), 60u);
    EXPECT_EQ(graph.edges().size(),
              std::string(name) == "a.g2o" ? 59u + 60u : 59u + 60u - 6u);
    EXPECT_EQ(testing::FixedIds(graph), std::set<int64_t>({0}));
    EXPECT_EQ(report.components, 1);
  }
}

TEST(GenerateToolTest, DashWritesTheGraphToStandardOutput) {
  TempDir dir;
  ASSERT_EQ(RunGenerate(
                dir, "--shape=grid --poses=30 --output=" + dir.File("file.g2o"))
                .exit_code,
            0);
  const std::string command = std::string("'") + LIEGRAPH_GENERATE_BINARY +
                              "' --shape=grid --poses=30 --output=- >'" +
                              dir.File("stdout.g2o") + "' 2>'" +
                              dir.File("stderr.txt") + "'";
  ASSERT_EQ(std::system(command.c_str()), 0);
  EXPECT_EQ(FileContents(dir.File("stdout.g2o")),
            FileContents(dir.File("file.g2o")));
  // The one-line summary moves to standard error.
  EXPECT_EQ(FileContents(dir.File("stderr.txt")),
            "grid: 30 poses, 58 edges (0 outliers)\n");
}

TEST(GenerateToolTest, UnwritableOutputExitsWithThree) {
  TempDir dir;
  const ToolRun run = RunGenerate(
      dir, "--shape=grid --poses=8 --output=" + dir.File("missing/out.g2o"));
  EXPECT_EQ(run.exit_code, 3);  // as liegraph_solve's failed writes
  EXPECT_THAT(run.stderr_text, HasSubstr("cannot write: No such file"));
  EXPECT_THAT(dir.Entries(), IsEmpty());
}

// The Vertigo policies and a misstated information from the command line:
// grouped closures offset from --reference, --information_scale on every
// edge, and the same on a generated graph (offsets from its truth).
TEST(GenerateToolTest, AddsGroupedOutliersAndMisstatesTheInformation) {
  TempDir dir;
  ASSERT_EQ(RunGenerate(dir, "--shape=grid --poses=60 --output=" +
                                 dir.File("clean.g2o") + " --ground_truth=" +
                                 dir.File("truth.g2o"))
                .exit_code,
            0);
  ToolRun run = RunGenerate(
      dir, "--input=" + dir.File("clean.g2o") + " --reference=" +
               dir.File("truth.g2o") +
               " --add_outliers=8 --outlier_policy=local_grouped "
               "--outlier_group_size=4 --outlier_neighborhood=10 "
               "--information_scale=0.01 --output=" +
               dir.File("out.g2o"));
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  PoseGraph clean, out;
  ASSERT_TRUE(ReadG2o(dir.File("clean.g2o"), &clean).ok());
  ASSERT_TRUE(ReadG2o(dir.File("out.g2o"), &out).ok());
  ASSERT_EQ(out.num_edges(), clean.num_edges() + 8);
  for (int e = 0; e < clean.num_edges(); ++e)
    EXPECT_TRUE(out.edges()[e].information.isApprox(
        0.01 * clean.edges()[e].information, 1e-15));
  for (int g = 0; g < 2; ++g)
    for (int m = 1; m < 4; ++m) {
      const auto& head = out.edges()[clean.num_edges() + 4 * g];
      const auto& edge = out.edges()[clean.num_edges() + 4 * g + m];
      EXPECT_EQ(edge.from, head.from + m);
      EXPECT_EQ(edge.to, head.to + m);
      EXPECT_LE(std::abs(head.to - head.from), 10);
    }
  // A generated graph takes them too.
  run = RunGenerate(dir, "--shape=grid --poses=60 --add_outliers=5 "
                         "--outlier_policy=random_grouped --output=" +
                             dir.File("gen.g2o"));
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  PoseGraph generated;
  ASSERT_TRUE(ReadG2o(dir.File("gen.g2o"), &generated).ok());
  EXPECT_EQ(generated.num_edges(), clean.num_edges() + 5);
}

TEST(GenerateToolTest, OutlierFlagsAreChecked) {
  ExpectBadFlags("--outlier_policy=clustered",
                 "unknown value 'clustered' for --outlier_policy (expected "
                 "random, local, random_grouped, local_grouped)");
  ExpectBadFlags("--reference=x.g2o",
                 "--reference applies with --input");
  ExpectBadFlags("--add_outliers=3 --outlier_policy=local "
                 "--outlier_neighborhood=1",
                 "outlier neighborhood must be >= 2 (got 1)");
  ExpectBadFlags("--information_scale=-1",
                 "information scale must be finite and > 0");
}

}  // namespace
}  // namespace liegraph
