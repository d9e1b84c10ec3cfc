// The fixture of the tool tests: a fresh folder per test and a way to run
// liegraph_solve, liegraph_generate (or a script) as a user does, capturing
// the exit status and both output streams.
#ifndef LIEGRAPH_TESTS_SUPPORT_TOOL_TEST_SUPPORT_H_
#define LIEGRAPH_TESTS_SUPPORT_TOOL_TEST_SUPPORT_H_

#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace liegraph {
namespace testing {

namespace fs = std::filesystem;

struct RunResult {
  int exit_code = -1;
  std::string out, err;
};

inline std::string Slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class ToolTest : public ::testing::Test {
 protected:
  // A folder of its own (mkdtemp), so that runs at once do not collide.
  void SetUp() override {
    std::string pattern = ::testing::TempDir() + "liegraph_tool_XXXXXX";
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
  }
  void TearDown() override { fs::remove_all(dir_); }

  RunResult RunSolve(const std::string& arguments) const {
    return Exec(LIEGRAPH_SOLVE_BINARY, arguments);
  }
  RunResult RunGenerate(const std::string& arguments) const {
    return Exec(LIEGRAPH_GENERATE_BINARY, arguments);
  }
  std::string Path(const std::string& name) const {
    return (dir_ / name).string();
  }
  void Write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
  }
  const fs::path& dir() const { return dir_; }

  // Any program (a script, say), run as the two tools are.
  RunResult Exec(const std::string& binary,
                 const std::string& arguments) const {
    const std::string out = Path("stdout.txt"), err = Path("stderr.txt");
    const std::string command =
        binary + " " + arguments + " >" + out + " 2>" + err + " </dev/null";
    const int status = std::system(command.c_str());
    RunResult run;
    run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    run.out = Slurp(out);
    run.err = Slurp(err);
    return run;
  }

 private:
  fs::path dir_;
};

// The number after "key": in a JSON text (NaN if the key is missing).
inline double JsonNumber(const std::string& json, const std::string& key) {
  const size_t at = json.find("\"" + key + "\": ");
  if (at == std::string::npos) return std::nan("");
  return std::stod(json.substr(at + key.size() + 4));
}

// The string after "key": in a JSON text ("" if the key is missing).
inline std::string JsonString(const std::string& json, const std::string& key) {
  const size_t at = json.find("\"" + key + "\": \"");
  if (at == std::string::npos) return "";
  const size_t begin = at + key.size() + 5;
  return json.substr(begin, json.find('"', begin) - begin);
}

inline int Lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

}  // namespace testing
}  // namespace liegraph

#endif  // LIEGRAPH_TESTS_SUPPORT_TOOL_TEST_SUPPORT_H_
