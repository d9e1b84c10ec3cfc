// Atomic file replacement: the contents go to a temporary file in the
// target's folder, which is then renamed over the target, so readers see
// either the old file or the complete new one, never a partial write.
#ifndef LIEGRAPH_DATASETS_ATOMIC_FILE_H_
#define LIEGRAPH_DATASETS_ATOMIC_FILE_H_

#include <string>

#include "liegraph/core/status.h"

namespace liegraph {

// Writes `contents` to `path` atomically (no fsync: atomic against failures
// of this process, not against power loss). On failure the previous file,
// if any, is untouched, no temporary file is left behind, and the error is
// the I/O error "path: cannot write: reason".
Status WriteFileAtomically(const std::string& path,
                           const std::string& contents);

}  // namespace liegraph

#endif  // LIEGRAPH_DATASETS_ATOMIC_FILE_H_
