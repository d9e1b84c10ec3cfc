// InstallInterruptHandlers: a flag on the first signal, _exit on the second.
#include "liegraph/tools/interrupts.h"

#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>

#include "liegraph/tools/command_line.h"

namespace liegraph {
namespace {

CancelFlag cancel_flag{false};
volatile sig_atomic_t signals_seen = 0;
void (*abort_hook)() = nullptr;
char first_message[256];
char second_message[256];

void Write(const char* text) {
  const ssize_t ignored = ::write(STDERR_FILENO, text, std::strlen(text));
  (void)ignored;
}

// Only async-signal-safe calls: an atomic store, write, the hook, _exit.
void OnSignal(int) {
  if (signals_seen++ == 0) {
    cancel_flag.store(true, std::memory_order_relaxed);
    Write(first_message);
    return;
  }
  if (abort_hook != nullptr) abort_hook();
  Write(second_message);
  ::_exit(kExitInterrupted);
}

}  // namespace

const CancelFlag* InstallInterruptHandlers(const char* tool,
                                           void (*on_abort)()) {
  abort_hook = on_abort;
  std::snprintf(first_message, sizeof(first_message),
                "\n%s: interrupted: stopping at the current iterate and "
                "writing the outputs (interrupt again to abort)\n",
                tool);
  std::snprintf(second_message, sizeof(second_message),
                "%s: aborted (outputs not yet written left as they were)\n",
                tool);
  struct sigaction action;
  std::memset(&action, 0, sizeof(action));
  action.sa_handler = OnSignal;
  // Each handler runs with both signals held, so the second waits for the
  // first to finish.
  sigemptyset(&action.sa_mask);
  sigaddset(&action.sa_mask, SIGINT);
  sigaddset(&action.sa_mask, SIGTERM);
  action.sa_flags = SA_RESTART;  // reads and writes go on after the first
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  return &cancel_flag;
}

}  // namespace liegraph
