#include "liegraph/solver/internal/blas.h"

#include <dlfcn.h>

namespace liegraph {

std::string BlasLibraryInUse() {
  void* symbol = dlsym(RTLD_DEFAULT, "dgemm_");
  Dl_info info;
  if (symbol == nullptr || dladdr(symbol, &info) == 0 ||
      info.dli_fname == nullptr)
    return "";
  return info.dli_fname;
}

}  // namespace liegraph
