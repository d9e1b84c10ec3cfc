// The heap set-up of tools/heap.h.
#include "liegraph/tools/heap.h"

#include <gflags/gflags.h>
#include <malloc.h>
#include <sys/auxv.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <vector>

namespace liegraph {

bool WantsHugePageTunable(HeapMode mode, const std::string& input) {
  if (!kHaveHugePageTunable || mode != HeapMode::kHugePages || input.empty() ||
      std::getenv(kStartedAgainVariable) != nullptr ||
      getauxval(AT_SECURE) != 0 || getauxval(AT_BASE) == 0)
    return false;
  struct stat file;
  return stat(input.c_str(), &file) == 0 && S_ISREG(file.st_mode) &&
         file.st_size >= kHugePageTunableInputBytes &&
         GlibcTunables().find("glibc.malloc.hugetlb=") == std::string::npos;
}

void RunAgainWithHugePageTunable(const std::string& argv0) {
  std::vector<char> program(4096);
  const ssize_t length =
      readlink("/proc/self/exe", program.data(), program.size() - 1);
  if (length <= 0 || static_cast<size_t>(length) >= program.size() - 1) return;
  program[length] = '\0';
  std::vector<std::string> arguments = {argv0};
  std::vector<gflags::CommandLineFlagInfo> flags;
  gflags::GetAllFlags(&flags);
  for (const gflags::CommandLineFlagInfo& flag : flags) {
    if (flag.is_default || flag.name == "flagfile" || flag.name == "fromenv" ||
        flag.name == "tryfromenv" || flag.name == "undefok")
      continue;
    arguments.push_back("--" + flag.name + "=" + flag.current_value);
  }
  std::vector<char*> argv;
  for (std::string& argument : arguments) argv.push_back(argument.data());
  argv.push_back(nullptr);
  const std::string before = GlibcTunables();
  const std::string after =
      before.empty() ? kHugePageTunable : before + ":" + kHugePageTunable;
  if (setenv("GLIBC_TUNABLES", after.c_str(), 1) != 0) return;
  setenv(kStartedAgainVariable, "1", 1);
  execv(program.data(), argv.data());
  // Still here: the exec failed. Carry on as started.
  unsetenv(kStartedAgainVariable);
  if (before.empty()) {
    unsetenv("GLIBC_TUNABLES");
  } else {
    setenv("GLIBC_TUNABLES", before.c_str(), 1);
  }
}

// A solve touches tens of megabytes of fresh heap (the graph, the chordal
// system, Ceres' Jacobian and normal equations), and on virtual machines
// each 4 KiB page fault costs several microseconds. So: keep freed memory in
// the heap instead of returning it to the kernel (LM allocates and frees the
// same large buffers every iteration), grow the heap once by 80 MiB and ask
// for transparent huge pages on it (bench/report.md, "heap" levers). Memory
// is still only committed when touched. Larger solves get huge pages on the
// rest of the heap from kHugePageTunable.
void TuneTheHeap(HeapMode mode) {
  if (mode == HeapMode::kGlibc) return;
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_TOP_PAD, 64 << 20);
  if (mode != HeapMode::kHugePages) return;
  const uintptr_t start = reinterpret_cast<uintptr_t>(sbrk(0));
  void* volatile grow = std::malloc(16 << 20);  // volatile: not elided
  const uintptr_t end = reinterpret_cast<uintptr_t>(sbrk(0));
  const uintptr_t huge_page = 2 << 20;
  const uintptr_t begin = (start + huge_page - 1) & ~(huge_page - 1);
  if (end > begin)
    madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  std::free(grow);
}

std::string GlibcTunables() {
  const char* value = std::getenv("GLIBC_TUNABLES");
  return value == nullptr ? "" : value;
}

bool StartedAgainWithHugePageTunable() {
  return std::getenv(kStartedAgainVariable) != nullptr &&
         GlibcTunables().find(kHugePageTunable) != std::string::npos;
}

}  // namespace liegraph
