// Errors as values. A Status is ok, or carries a code (what kind of failure,
// which the tools turn into an exit status) and one human-readable line; file
// errors read "file:line: what is wrong".
#ifndef LIEGRAPH_CORE_STATUS_H_
#define LIEGRAPH_CORE_STATUS_H_

#include <atomic>
#include <string>
#include <string_view>
#include <utility>

namespace liegraph {

enum class StatusCode {
  kOk,
  // An option (a SolveOptions or GenerateOptions field, a flag) has a value
  // outside its range.
  kInvalidArgument,
  // The data cannot be used: a file that cannot be opened, read or parsed,
  // a graph that breaks a rule of the model or that the solver cannot solve.
  kInvalidInput,
  // An output could not be written.
  kIoError,
  // A computation failed on valid input (a singular system, no finite
  // result).
  kNumericalFailure,
  // Stopped early because the caller asked for it.
  kCancelled,
};

// "ok", "invalid argument", "invalid input", "I/O error", "numerical
// failure", "cancelled".
std::string_view StatusCodeName(StatusCode code);

class Status {
 public:
  Status() = default;  // ok
  Status(StatusCode code, std::string message)
      : code_(code), message_(std::move(message)) {}
  static Status Ok() { return Status(); }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }

  // An option assignment, in the library's option names, that lets the
  // failed call proceed (e.g. "fix_each_component=true"); empty if none.
  // Front ends translate it into their own terms (a flag, a keyword).
  const std::string& suggested_option() const { return suggested_option_; }
  Status WithSuggestedOption(std::string option) const {
    Status s = *this;
    s.suggested_option_ = std::move(option);
    return s;
  }
  // The same status with `prefix` put before its message.
  Status WithPrefix(std::string_view prefix) const {
    Status s = *this;
    s.message_.insert(0, prefix);
    return s;
  }

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
  std::string suggested_option_;
};

inline Status InvalidArgumentError(std::string message) {
  return Status(StatusCode::kInvalidArgument, std::move(message));
}
inline Status InvalidInputError(std::string message) {
  return Status(StatusCode::kInvalidInput, std::move(message));
}
inline Status IoError(std::string message) {
  return Status(StatusCode::kIoError, std::move(message));
}
inline Status NumericalFailureError(std::string message) {
  return Status(StatusCode::kNumericalFailure, std::move(message));
}
inline Status CancelledError(std::string message) {
  return Status(StatusCode::kCancelled, std::move(message));
}

// A caller's request to stop (SolveOptions::cancel, G2oReadOptions::cancel):
// a flag that a signal handler or another thread may set; null never stops.
using CancelFlag = std::atomic<bool>;
inline bool IsCancelled(const CancelFlag* cancel) {
  return cancel != nullptr && cancel->load(std::memory_order_relaxed);
}

inline std::string_view StatusCodeName(StatusCode code) {
  switch (code) {
    case StatusCode::kOk:
      return "ok";
    case StatusCode::kInvalidArgument:
      return "invalid argument";
    case StatusCode::kInvalidInput:
      return "invalid input";
    case StatusCode::kIoError:
      return "I/O error";
    case StatusCode::kNumericalFailure:
      return "numerical failure";
    case StatusCode::kCancelled:
      return "cancelled";
  }
  return "unknown";
}

}  // namespace liegraph

#endif  // LIEGRAPH_CORE_STATUS_H_
