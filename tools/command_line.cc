// ParseCommandLine and the exit statuses (see command_line.h).
//
// gflags reports a bad command line on stderr, as "ERROR: …" lines, and then
// calls gflags_exitfunc(1). ParseCommandLine sends stderr to a temporary
// file while gflags parses; on an error the hook prints the first of
// gflags' lines, in the tool's words (a validator's own reason where one
// rejected the flag), and exits with kExitBadInput.
#include "liegraph/tools/command_line.h"

#include <gflags/gflags.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <deque>
#include <map>
#include <vector>

DECLARE_bool(help);

namespace GFLAGS_NAMESPACE {
// gflags' exit hook (exported by libgflags, declared by its own tests).
extern void (*gflags_exitfunc)(int);
}  // namespace GFLAGS_NAMESPACE

namespace liegraph {
namespace {

std::string& Tool() {
  static std::string tool;
  return tool;
}

std::map<std::string, std::string>& FlagReasons() {
  static std::map<std::string, std::string> reasons;
  return reasons;
}

// stderr redirected into a temporary file, and back.
class StderrCapture {
 public:
  void Begin() {
    std::fflush(stderr);
    file_ = std::tmpfile();
    if (file_ == nullptr) return;
    saved_ = ::dup(2);
    if (saved_ < 0 || ::dup2(::fileno(file_), 2) < 0) End();
  }
  // Restores stderr and returns what was written to it meanwhile.
  std::string End() {
    if (file_ == nullptr) return "";
    std::fflush(stderr);
    if (saved_ >= 0) {
      ::dup2(saved_, 2);
      ::close(saved_);
      saved_ = -1;
    }
    std::string text;
    std::rewind(file_);
    char buffer[4096];
    size_t got;
    while ((got = std::fread(buffer, 1, sizeof(buffer), file_)) > 0)
      text.append(buffer, got);
    std::fclose(file_);
    file_ = nullptr;
    return text;
  }

 private:
  std::FILE* file_ = nullptr;
  int saved_ = -1;
};

StderrCapture& Capture() {
  static StderrCapture capture;
  return capture;
}

[[noreturn]] void BadCommandLine(const std::string& reason) {
  std::fprintf(stderr, "%s: %s\n", Tool().c_str(), reason.c_str());
  std::exit(kExitBadInput);
}

// The first error in gflags' report, without its "ERROR: " and with a
// validator's reason in place of "failed validation of new value …".
std::string FirstError(const std::string& report) {
  const std::string prefix = "ERROR: ";
  size_t begin = report.find(prefix);
  begin = begin == std::string::npos ? 0 : begin + prefix.size();
  std::string line = report.substr(begin, report.find('\n', begin) - begin);
  if (line.rfind("failed validation of new value", 0) == 0) {
    const size_t close = line.rfind('\'');
    const size_t open = line.rfind('\'', close - 1);
    const auto reason =
        FlagReasons().find(line.substr(open + 1, close - open - 1));
    if (reason != FlagReasons().end()) line = reason->second;
  }
  return line.empty() ? "bad command line" : line;
}

void ExitOnFlagError(int) { BadCommandLine(FirstError(Capture().End())); }

void PrintHelp(const char* flags_file) {
  std::printf("%s: %s\n\nFlags:\n", Tool().c_str(), gflags::ProgramUsage());
  std::vector<gflags::CommandLineFlagInfo> flags;
  gflags::GetAllFlags(&flags);
  for (const gflags::CommandLineFlagInfo& flag : flags)
    if (flag.filename == flags_file)
      std::printf("%s", gflags::DescribeOneFlag(flag).c_str());
  std::printf(
      "\ngflags' and glog's own flags (--flagfile, --v, …): --helpfull\n");
}

}  // namespace

namespace internal {

bool RejectFlag(const char* flag, const std::string& reason) {
  FlagReasons()[flag] = reason;
  return false;
}

const char* KeepString(std::string text) {
  static std::deque<std::string> kept;
  kept.push_back(std::move(text));
  return kept.back().c_str();
}

}  // namespace internal

int ExitStatusOf(const Status& status) {
  switch (status.code()) {
    case StatusCode::kOk:
      return kExitSuccess;
    case StatusCode::kInvalidArgument:
    case StatusCode::kInvalidInput:
      return kExitBadInput;
    case StatusCode::kIoError:
      return kExitWriteFailed;
    case StatusCode::kNumericalFailure:
      return kExitSolverFailed;
    case StatusCode::kCancelled:
      return kExitInterrupted;
  }
  return kExitBadInput;
}

int ReportFailure(const Status& status) {
  std::string line = Tool() + ": " + status.message();
  const std::string& option = status.suggested_option();
  if (!option.empty()) {
    const size_t equals = option.find('=');
    const std::string value =
        equals == std::string::npos ? "" : option.substr(equals + 1);
    line += "; pass --" + (value == "true" ? option.substr(0, equals) : option);
  }
  std::fprintf(stderr, "%s\n", line.c_str());
  return ExitStatusOf(status);
}

void ParseCommandLine(const char* usage, const char* flags_file, int* argc,
                      char*** argv) {
  const std::string argv0 = (*argv)[0];
  Tool() = argv0.substr(argv0.find_last_of('/') + 1);
  gflags::SetUsageMessage(usage);
  GFLAGS_NAMESPACE::gflags_exitfunc = &ExitOnFlagError;
  Capture().Begin();
  gflags::ParseCommandLineNonHelpFlags(argc, argv, /*remove_flags=*/true);
  const std::string said = Capture().End();
  std::fputs(said.c_str(), stderr);  // gflags' warnings, if any
  if (FLAGS_help) {
    PrintHelp(flags_file);
    std::exit(kExitSuccess);
  }
  gflags::HandleCommandLineHelpFlags();  // --helpfull, --version, …
  if (*argc > 1)
    BadCommandLine("unexpected argument '" + std::string((*argv)[1]) + "'");
}

}  // namespace liegraph
