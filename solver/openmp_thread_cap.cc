// OpenMpThreadCap on the OpenMP runtime that SuiteSparse brings in, if one is
// loaded.
#include "liegraph/solver/internal/openmp_thread_cap.h"

// Weak, so that liegraph neither needs OpenMP to build nor links it itself.
extern "C" {
void omp_set_dynamic(int dynamic) __attribute__((weak));
int omp_get_dynamic() __attribute__((weak));
void omp_set_num_threads(int threads) __attribute__((weak));
int omp_get_max_threads() __attribute__((weak));
void omp_set_max_active_levels(int levels) __attribute__((weak));
int omp_get_max_active_levels() __attribute__((weak));
}

namespace liegraph {
namespace internal {

OpenMpThreadCap::OpenMpThreadCap(int threads) {
  if (threads == 1 && omp_set_max_active_levels != nullptr &&
      omp_get_max_active_levels != nullptr) {
    mode_ = Mode::kInactive;
    max_active_levels_ = omp_get_max_active_levels();
    omp_set_max_active_levels(0);
  } else if (threads > 0 && omp_set_dynamic != nullptr &&
             omp_get_dynamic != nullptr && omp_set_num_threads != nullptr &&
             omp_get_max_threads != nullptr) {
    mode_ = Mode::kDynamic;
    dynamic_ = omp_get_dynamic();
    max_threads_ = omp_get_max_threads();
    omp_set_dynamic(1);
    omp_set_num_threads(threads);
  }
}

OpenMpThreadCap::~OpenMpThreadCap() {
  if (mode_ == Mode::kInactive) {
    omp_set_max_active_levels(max_active_levels_);
  } else if (mode_ == Mode::kDynamic) {
    omp_set_num_threads(max_threads_);
    omp_set_dynamic(dynamic_);
  }
}

}  // namespace internal
}  // namespace liegraph
