// A scoped cap on the threads of the OpenMP parallel regions that SuiteSparse
// starts from this thread (see SolveOptions::openmp_threads).
#ifndef LIEGRAPH_SOLVER_INTERNAL_OPENMP_THREAD_CAP_H_
#define LIEGRAPH_SOLVER_INTERNAL_OPENMP_THREAD_CAP_H_

namespace liegraph {
namespace internal {

// Caps the threads of the OpenMP parallel regions started from this thread
// (including those with an explicit num_threads clause) and restores the
// previous setting when destroyed. One thread: no region may be active
// (max-active-levels 0), so each runs on the calling thread at no cost.
// More: dynamic adjustment bounded by the nthreads ICV (libgomp then reads
// /proc/loadavg at every region, which is why one thread does not use it).
// 0, or no OpenMP runtime in the process: does nothing.
class OpenMpThreadCap {
 public:
  explicit OpenMpThreadCap(int threads);
  ~OpenMpThreadCap();
  OpenMpThreadCap(const OpenMpThreadCap&) = delete;
  OpenMpThreadCap& operator=(const OpenMpThreadCap&) = delete;

 private:
  enum class Mode { kNone, kInactive, kDynamic };
  Mode mode_ = Mode::kNone;
  int max_active_levels_ = 1;
  int dynamic_ = 0;
  int max_threads_ = 1;
};

}  // namespace internal
}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_INTERNAL_OPENMP_THREAD_CAP_H_
