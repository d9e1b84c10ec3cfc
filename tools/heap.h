// The tools' heap set-up (liegraph_solve --heap): what malloc does with the
// large buffers a solve allocates, touches once and frees again.
#ifndef LIEGRAPH_TOOLS_HEAP_H_
#define LIEGRAPH_TOOLS_HEAP_H_

#include <array>
#include <cstdint>
#include <string>

#include "liegraph/core/enum_names.h"

namespace liegraph {

// kHugePages: keep freed memory and back the heap with transparent huge
// pages; kKeep: only keep freed memory; kGlibc: malloc's defaults.
enum class HeapMode { kHugePages, kKeep, kGlibc };

template <>
struct EnumNames<HeapMode> {
  static constexpr std::array<EnumName<HeapMode>, 3> kTable{{
      {HeapMode::kHugePages, "huge_pages"},
      {HeapMode::kKeep, "keep"},
      {HeapMode::kGlibc, "glibc"},
  }};
};

// The glibc tunable that makes malloc ask for transparent huge pages on
// every chunk it maps and every growth of its heap, and whether this build's
// C library has it (glibc ≥ 2.35).
inline constexpr char kHugePageTunable[] = "glibc.malloc.hugetlb=1";
#if defined(__GLIBC__) && \
    (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 35))
inline constexpr bool kHaveHugePageTunable = true;
#else
inline constexpr bool kHaveHugePageTunable = false;
#endif

// Inputs from this size on (a grid of about 80 000 poses) are solved with
// kHugePageTunable. Below it (a grid of 30 000 poses is 25 MB) the tunable
// saved nothing measurable, and starting the tool a second time costs about
// 7 ms (docs/benchmarks.md).
inline constexpr int64_t kHugePageTunableInputBytes = int64_t{64} << 20;

// Set (to 1) in a second start: it never starts a third time, and says
// what it is.
inline constexpr char kStartedAgainVariable[] =
    "LIEGRAPH_STARTED_AGAIN_FOR_HUGE_PAGES";

// Whether a run with `mode` on the graph file `input` should be started again
// with kHugePageTunable: kHugePages, `input` a file of at least
// kHugePageTunableInputBytes, kHaveHugePageTunable, GLIBC_TUNABLES not
// setting glibc.malloc.hugetlb yet (to any value: `=0` is how a user opts
// out), not a second start already, not a secure-execution process (setuid:
// glibc may drop the tunable), and started through the dynamic loader (not
// as `ld.so ./liegraph_solve`, whose program file is the loader).
bool WantsHugePageTunable(HeapMode mode, const std::string& input);

// glibc reads GLIBC_TUNABLES only when a process starts. This runs the
// program file (/proc/self/exe's target, so that the process keeps its name)
// again with argv[0] `argv0` and the flags as gflags parsed them (each flag
// not at its default as --name=value: what --flagfile and --fromenv gave is
// in them, and no file or pipe is read twice), kHugePageTunable appended to
// GLIBC_TUNABLES and kStartedAgainVariable set. It does not return, unless
// the exec fails: then it restores the environment and returns (the tool
// runs on 4 KiB pages). Call it right after the command line is parsed,
// before any input is read or output written.
void RunAgainWithHugePageTunable(const std::string& argv0);

// The malloc settings of `mode` for this process (mallopt; for kHugePages,
// also a first heap growth advised for huge pages, which is what remains
// when the tunable is unavailable).
void TuneTheHeap(HeapMode mode);

// GLIBC_TUNABLES in this process's environment ("" if unset).
std::string GlibcTunables();

// Whether this process is RunAgainWithHugePageTunable's second start
// (kStartedAgainVariable set, kHugePageTunable in GLIBC_TUNABLES).
bool StartedAgainWithHugePageTunable();

}  // namespace liegraph

#endif  // LIEGRAPH_TOOLS_HEAP_H_
