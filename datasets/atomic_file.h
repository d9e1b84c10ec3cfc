// Atomic file replacement: the contents go to a temporary file in the
// target's folder, which is then renamed over the target, so readers see
// either the old file or the complete new one, never a partial write.
#ifndef LIEGRAPH_DATASETS_ATOMIC_FILE_H_
#define LIEGRAPH_DATASETS_ATOMIC_FILE_H_

#include <string>

#include "liegraph/core/status.h"

namespace liegraph {

// The path that stands for standard input (ReadG2o) or standard output
// (WriteFileAtomically and the writers on it), as Unix tools take it.
inline constexpr const char* kStandardStream = "-";

// Writes `contents` to `path` atomically (no fsync: atomic against failures
// of this process, not against power loss). On failure the previous file,
// if any, is untouched, no temporary file is left behind, and the error is
// the I/O error "path: cannot write: reason". For "-" the contents go to
// standard output in one piece, flushed; that cannot be atomic: a failure
// (a closed pipe, a full disk) may leave part of them written, and the
// error names "<stdout>".
Status WriteFileAtomically(const std::string& path,
                           const std::string& contents);

// Removes the temporary file a WriteFileAtomically in progress has created,
// if any. Async-signal-safe (for a signal handler that ends the process);
// the target is left as it was.
void RemovePendingTemporaryFile() noexcept;

}  // namespace liegraph

#endif  // LIEGRAPH_DATASETS_ATOMIC_FILE_H_
