// liegraph_solve under SIGINT and SIGTERM, as a user at a terminal or a
// job scheduler sends them: the first signal during the solve ends it at
// the current iterate, which is written (a valid graph, at a cost no higher
// than the start's) with exit status 130; a second signal aborts at once and
// leaves the old output byte for byte; a signal while reading writes
// nothing. And the progress names each phase.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <string>
#include <vector>

#include "liegraph/datasets/g2o.h"
#include "liegraph/tests/support/tool_test_support.h"

namespace liegraph {
namespace testing {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::Not;

// A running liegraph_solve with its stderr (and optionally stdin) on pipes.
class SolveProcess {
 public:
  SolveProcess(const std::vector<std::string>& arguments, bool pipe_stdin) {
    int err[2], in[2] = {-1, -1};
    EXPECT_EQ(pipe(err), 0);
    if (pipe_stdin) {
      EXPECT_EQ(pipe(in), 0);
    }
    pid_ = fork();
    if (pid_ == 0) {
      dup2(err[1], STDERR_FILENO);
      const int null = open("/dev/null", O_RDWR);
      dup2(null, STDOUT_FILENO);
      dup2(pipe_stdin ? in[0] : null, STDIN_FILENO);
      std::vector<char*> argv;
      argv.push_back(const_cast<char*>(LIEGRAPH_SOLVE_BINARY));
      for (const std::string& a : arguments)
        argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    close(err[1]);
    err_ = err[0];
    if (pipe_stdin) {
      close(in[0]);
      in_ = in[1];
    }
  }
  ~SolveProcess() {
    if (in_ >= 0) close(in_);
    if (err_ >= 0) close(err_);
    if (pid_ > 0 && !waited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }

  // Reads stderr until it holds `text` (true) or ends (false).
  bool WaitFor(const std::string& text) {
    char buffer[4096];
    while (err_text_.find(text) == std::string::npos) {
      const ssize_t n = read(err_, buffer, sizeof(buffer));
      if (n <= 0) return false;
      err_text_.append(buffer, static_cast<size_t>(n));
    }
    return true;
  }
  void Signal(int signal) { kill(pid_, signal); }
  // Writes `text` to the process's stdin (blocks until it reads); false if
  // the process closed it first (it stopped reading).
  bool Feed(const std::string& text) {
    signal(SIGPIPE, SIG_IGN);  // a closed pipe: EPIPE, not death
    size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = write(in_, text.data() + done, text.size() - done);
      if (n <= 0) return false;
      done += static_cast<size_t>(n);
    }
    return true;
  }
  void CloseStdin() {
    close(in_);
    in_ = -1;
  }
  // The exit status (-1 if killed by a signal), once stderr has ended.
  int Wait() {
    WaitFor("\x01never");
    int status = 0;
    waitpid(pid_, &status, 0);
    waited_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  const std::string& err() const { return err_text_; }

 private:
  pid_t pid_ = -1;
  int err_ = -1, in_ = -1;
  bool waited_ = false;
  std::string err_text_;
};

class ToolInterruptTest : public ToolTest {
 protected:
  // A 25 000-pose grid (about 21 MB: read with progress), whose solve from
  // odometry with no stopping tolerance runs for many seconds.
  void SetUp() override {
    ToolTest::SetUp();
    const RunResult run =
        RunGenerate("--shape=grid --poses=25000 --output=" + Path("grid.g2o"));
    ASSERT_EQ(run.exit_code, 0) << run.err;
  }
  std::vector<std::string> LongSolve(const std::string& output) const {
    return {"--input=" + Path("grid.g2o"),
            "--output=" + output,
            "--summary_json=" + Path("summary.json"),
            "--init=odometry",
            "--objective=g2o",
            "--function_tolerance=0",
            "--gradient_tolerance=0",
            "--parameter_tolerance=0",
            "--max_iterations=100000"};
  }
  // The files in the test's folder.
  std::vector<std::string> Files() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(Path("")))
      names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
};

TEST_F(ToolInterruptTest, TheFirstSignalWritesTheCurrentIterate) {
  SolveProcess solve(LongSolve(Path("solved.g2o")), false);
  ASSERT_TRUE(solve.WaitFor("iter    0")) << solve.err();
  solve.Signal(SIGINT);
  EXPECT_EQ(solve.Wait(), 130) << solve.err();
  EXPECT_THAT(solve.err(), HasSubstr("interrupted: stopping at the current"));

  // A valid graph, at a cost no higher than the start's: the g2o χ² of
  // what was written, evaluated afresh, against the start's.
  PoseGraph solved;
  ASSERT_TRUE(ReadG2o(Path("solved.g2o"), &solved).ok());
  EXPECT_EQ(solved.num_vertices(), 25000);
  const std::string json = Slurp(Path("summary.json"));
  EXPECT_EQ(JsonString(json, "termination"), "INTERRUPTED");
  EXPECT_THAT(json, HasSubstr("\"interrupted\": true"));
  const RunResult evaluated =
      RunSolve("--input=" + Path("solved.g2o") +
               " --init=file --max_iterations=0 --objective=g2o --quiet "
               "--summary_json=" +
               Path("evaluated.json"));
  ASSERT_EQ(evaluated.exit_code, 0) << evaluated.err;
  const double written =
      JsonNumber(Slurp(Path("evaluated.json")), "g2o_chi2_initial");
  EXPECT_LE(written, JsonNumber(json, "g2o_chi2_initial"));
  EXPECT_NEAR(written, JsonNumber(json, "g2o_chi2_final"), 1e-6 * written);
  EXPECT_GE(JsonNumber(json, "iterations"), 0);
}

TEST_F(ToolInterruptTest, ASecondSignalLeavesTheOldOutputByteForByte) {
  const std::string old_text = "an earlier result\n";
  Write("solved.g2o", old_text);
  SolveProcess solve(LongSolve(Path("solved.g2o")), false);
  ASSERT_TRUE(solve.WaitFor("iter    0")) << solve.err();
  // Two different signals: both arrive (two SIGINTs could merge into one).
  solve.Signal(SIGINT);
  solve.Signal(SIGTERM);
  EXPECT_EQ(solve.Wait(), 130) << solve.err();
  EXPECT_THAT(solve.err(), HasSubstr("aborted"));
  EXPECT_EQ(Slurp(Path("solved.g2o")), old_text);
  // Nothing else appeared: no summary, no temporary file.
  const std::vector<std::string> expected = {"grid.g2o", "solved.g2o",
                                             "stderr.txt", "stdout.txt"};
  EXPECT_EQ(Files(), expected);
}

TEST_F(ToolInterruptTest, ASignalWhileReadingWritesNothing) {
  SolveProcess solve({"--input=-", "--output=" + Path("solved.g2o")}, true);
  const std::string text = Slurp(Path("grid.g2o"));
  // More than a pipe holds: once written, the tool is reading.
  ASSERT_TRUE(solve.Feed(text.substr(0, 1 << 20)));
  solve.Signal(SIGINT);
  // The tool may stop reading at once (at its next block) or read this too.
  solve.Feed(text.substr(1 << 20, 1 << 20));
  solve.CloseStdin();
  EXPECT_EQ(solve.Wait(), 130) << solve.err();
  EXPECT_THAT(solve.err(), HasSubstr("interrupted"));
  EXPECT_FALSE(fs::exists(Path("solved.g2o")));
}

TEST_F(ToolInterruptTest, TheProgressNamesEachPhase) {
  const RunResult run =
      RunSolve("--input=" + Path("grid.g2o") +
               " --max_iterations=2 --output=" + Path("solved.g2o"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  for (const char* phase :
       {"read   " /* 21 MB: above the size that shows it */, "check  done",
        "init   rotations    solve 0", "init   translations solve 0",
        "init   done", "build  done", "iter    0", "solve  done"})
    EXPECT_THAT(run.err, HasSubstr(phase));
  EXPECT_THAT(run.err, HasSubstr("(100 %)"));  // the read's last line
  EXPECT_THAT(run.out, Not(HasSubstr("iter ")));
  EXPECT_THAT(
      RunSolve("--input=" + Path("grid.g2o") + " --max_iterations=2 --quiet")
          .err,
      IsEmpty());
}

}  // namespace
}  // namespace testing
}  // namespace liegraph
