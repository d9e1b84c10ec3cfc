// The heap set-up of tools/heap.h.
#include "liegraph/tools/heap.h"

#include <malloc.h>
#include <sys/auxv.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>

namespace liegraph {

namespace {

// The path the tool starts itself again by: AT_EXECFN, the path a process
// was started by, then tells a second start from the first.
constexpr char kSelf[] = "/proc/self/exe";

// Whether every --flagfile in `arguments` (gflags: -flagfile or --flagfile,
// `=value` or the next argument, comma-separated files) is a regular file.
bool FlagFilesReadableAgain(const std::vector<std::string>& arguments) {
  for (size_t i = 1; i < arguments.size(); ++i) {
    std::string name = arguments[i];
    if (name == "--") break;
    name.erase(0, name.find_first_not_of('-'));
    std::string value;
    if (name.rfind("flagfile=", 0) == 0) {
      value = name.substr(9);
    } else if (name == "flagfile" && i + 1 < arguments.size()) {
      value = arguments[i + 1];
    } else {
      continue;
    }
    for (size_t begin = 0; begin <= value.size();) {
      const size_t end = std::min(value.find(',', begin), value.size());
      struct stat file;
      const std::string path = value.substr(begin, end - begin);
      if (!path.empty() &&
          (stat(path.c_str(), &file) != 0 || !S_ISREG(file.st_mode)))
        return false;
      begin = end + 1;
    }
  }
  return true;
}

}  // namespace

bool WantsHugePageTunable(HeapMode mode, const std::string& input,
                          const std::vector<std::string>& arguments) {
  if (!kHaveHugePageTunable || mode != HeapMode::kHugePages || input.empty())
    return false;
  const char* started_as = reinterpret_cast<const char*>(getauxval(AT_EXECFN));
  if (started_as != nullptr && std::strcmp(started_as, kSelf) == 0)
    return false;  // started again already: never a second time
  struct stat file;
  return stat(input.c_str(), &file) == 0 && S_ISREG(file.st_mode) &&
         file.st_size >= kHugePageTunableInputBytes &&
         getauxval(AT_SECURE) == 0 &&
         GlibcTunables().find("glibc.malloc.hugetlb=") == std::string::npos &&
         FlagFilesReadableAgain(arguments);
}

void RunAgainWithHugePageTunable(const std::vector<std::string>& arguments) {
  if (arguments.empty()) return;
  const std::string before = GlibcTunables();
  const std::string after =
      before.empty() ? kHugePageTunable : before + ":" + kHugePageTunable;
  if (setenv("GLIBC_TUNABLES", after.c_str(), 1) != 0) return;
  std::vector<char*> argv;
  for (const std::string& argument : arguments)
    argv.push_back(const_cast<char*>(argument.c_str()));
  argv.push_back(nullptr);
  execv(kSelf, argv.data());
  // Still here: the exec failed. Carry on as started.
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
  const char* started_as = reinterpret_cast<const char*>(getauxval(AT_EXECFN));
  return started_as != nullptr && std::strcmp(started_as, kSelf) == 0 &&
         GlibcTunables().find(kHugePageTunable) != std::string::npos;
}

}  // namespace liegraph
