// SIGINT and SIGTERM for the long-running tools: the first one sets a
// cancel flag (the tool stops at its current iterate and writes its outputs
// as usual); a second one aborts at once, with the same exit status
// kExitInterrupted, after `on_abort` (which must be async-signal-safe: it
// removes a half-written temporary file), leaving every existing output as
// it was.
#ifndef LIEGRAPH_TOOLS_INTERRUPTS_H_
#define LIEGRAPH_TOOLS_INTERRUPTS_H_

#include "liegraph/core/status.h"

namespace liegraph {

// Installs the handlers (once per process) and returns the flag the first
// signal sets. `tool` names the tool in the line printed on stderr.
const CancelFlag* InstallInterruptHandlers(const char* tool,
                                           void (*on_abort)() = nullptr);

}  // namespace liegraph

#endif  // LIEGRAPH_TOOLS_INTERRUPTS_H_
