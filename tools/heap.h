// The tools' heap set-up (liegraph_solve --heap): what malloc does with the
// large buffers a solve allocates, touches once and frees again.
#ifndef LIEGRAPH_TOOLS_HEAP_H_
#define LIEGRAPH_TOOLS_HEAP_H_

#include <array>
#include <string>
#include <vector>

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
// every chunk it maps and every growth of its heap (glibc ≥ 2.35).
inline constexpr char kHugePageTunable[] = "glibc.malloc.hugetlb=1";

// Inputs from this size on are solved with kHugePageTunable. Below it (a
// grid of 30 000 poses is 25 MB) the tunable saved nothing measurable, and
// starting the tool a second time costs about 7 ms (README, Benchmarks).
inline constexpr long long kHugePageTunableInputBytes = 64ll << 20;

// Whether a run with `mode` on the graph file `input` should be started again
// with kHugePageTunable: kHugePages, `input` a file of at least
// kHugePageTunableInputBytes, glibc ≥ 2.35, and GLIBC_TUNABLES not setting
// glibc.malloc.hugetlb yet (to any value: `=0` is how a user opts out).
bool WantsHugePageTunable(HeapMode mode, const std::string& input);

// glibc reads GLIBC_TUNABLES only when a process starts. This runs the
// program again (/proc/self/exe, `arguments` as argv) with kHugePageTunable
// appended to GLIBC_TUNABLES, and so does not return, unless the exec fails:
// then it restores GLIBC_TUNABLES and returns (the tool runs on 4 KiB
// pages). Call it first thing in main, before any input is read or output
// written.
void RunAgainWithHugePageTunable(const std::vector<std::string>& arguments);

// The malloc settings of `mode` for this process (mallopt; for kHugePages,
// also a first heap growth advised for huge pages, which is what remains
// when the tunable is unavailable).
void TuneTheHeap(HeapMode mode);

// GLIBC_TUNABLES as this process was started with it ("" if unset).
std::string GlibcTunables();

}  // namespace liegraph

#endif  // LIEGRAPH_TOOLS_HEAP_H_
