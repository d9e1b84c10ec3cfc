// What the liegraph tools share: the command line on gflags (one parse,
// validators for flags whose values are names, every error one line and
// exit status 2, --help with the tool's own flags first) and the exit
// status of each kind of failure.
#ifndef LIEGRAPH_TOOLS_COMMAND_LINE_H_
#define LIEGRAPH_TOOLS_COMMAND_LINE_H_

#include <string>

#include "liegraph/core/enum_names.h"
#include "liegraph/core/status.h"

namespace liegraph {

// The tools' exit statuses (docs/tools.md, "Exit status").
inline constexpr int kExitSuccess = 0;
inline constexpr int kExitSolverFailed = 1;   // the result is still written
inline constexpr int kExitBadInput = 2;       // bad flags or input
inline constexpr int kExitWriteFailed = 3;    // an output could not be written
inline constexpr int kExitInterrupted = 130;  // 128 + SIGINT, as shells do

// The exit status for a failed status (by its code).
int ExitStatusOf(const Status& status);

// Prints "tool: message" on stderr, with "; pass --flag" when the status
// suggests an option, and returns ExitStatusOf(status).
int ReportFailure(const Status& status);

// Parses the command line with gflags, which removes the flags from argv.
// A bad flag, or an argument that is not a flag, prints one line
// "tool: what is wrong" and exits with kExitBadInput. --help prints `usage`
// and the flags defined in `flags_file` (the tool's __FILE__), then how to
// list gflags' and glog's own, and exits with 0.
void ParseCommandLine(const char* usage, const char* flags_file, int* argc,
                      char*** argv);

namespace internal {
// Remembers why a validator rejected `flag`, for ParseCommandLine's message.
bool RejectFlag(const char* flag, const std::string& reason);
// Keeps `text` alive for the program's life (gflags keeps help pointers).
const char* KeepString(std::string text);
}  // namespace internal

// A gflags validator for a flag whose value names an `Enum` value:
//   DEFINE_validator(objective, &liegraph::IsNameOf<liegraph::Objective>);
template <typename Enum>
bool IsNameOf(const char* flag, const std::string& value) {
  Enum parsed;
  const Status status = ParseOption(std::string("--") + flag, value, &parsed);
  return status.ok() || internal::RejectFlag(flag, status.message());
}

// The same, for flags that also take "auto" (liegraph chooses).
template <typename Enum>
bool IsAutoOrNameOf(const char* flag, const std::string& value) {
  Enum parsed;
  if (value == "auto" || ParseName(value, &parsed)) return true;
  return internal::RejectFlag(flag, "unknown value '" + value + "' for --" +
                                        flag + " (expected auto, " +
                                        NameList<Enum>() + ")");
}

// Help text "what: a | b | c" for a flag whose values are Enum's names.
template <typename Enum>
const char* ChoicesHelp(const std::string& what) {
  return internal::KeepString(what + ": " + NameList<Enum>(" | "));
}

}  // namespace liegraph

#endif  // LIEGRAPH_TOOLS_COMMAND_LINE_H_
