// liegraph_solve's progress on stderr, phase by phase: reading, the graph
// check, each linear solve of the initialisation, building the problem,
// each optimiser iteration (with its CG iterations), each GNC step. On a
// terminal one line updated in place, with an estimate of the time left;
// into a file or pipe plain lines, optimiser iterations at most one per
// second. Part of the tool, not of the library.
#ifndef LIEGRAPH_SOLVER_INTERNAL_PROGRESS_PRINTER_H_
#define LIEGRAPH_SOLVER_INTERNAL_PROGRESS_PRINTER_H_

#include <ceres/iteration_callback.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

#include "liegraph/solver/initialize.h"
#include "liegraph/solver/solve.h"

namespace liegraph {

// Files smaller than this read too fast to need a progress line.
inline constexpr uint64_t kReadProgressMinBytes = uint64_t{16} << 20;

class ProgressPrinter {
 public:
  // `terminal`: update one line in place (stderr is a terminal).
  ProgressPrinter(std::FILE* out, bool terminal);
  ~ProgressPrinter() { Finish(); }

  void Reading(const std::string& name, uint64_t done, uint64_t total);
  void Phase(const PhaseProgress& phase);
  void InitStage(const ChordalStageProgress& stage);
  // `function_tolerance`: the solve's stopping rule, for the estimate.
  void Iteration(const ceres::IterationSummary& iteration,
                 double function_tolerance, int max_iterations);
  void Gnc(const GncStep& step);
  // Ends the line being updated, if any (before a summary or an error).
  void Finish();

 private:
  // `always`: print even into a file within the rate limit.
  void Emit(const std::string& text, bool always);

  std::FILE* out_;
  bool terminal_;
  bool line_open_ = false;
  std::chrono::steady_clock::time_point last_emit_{};
  std::chrono::steady_clock::time_point read_start_{};
  // The optimiser's last relative decrease, for the estimate of the time
  // left.
  double previous_cost_ = 0;
  double previous_decrease_ = 0;
};

// The number of iterations until the relative cost decrease falls below
// `tolerance`, if the decrease keeps shrinking by the ratio of the last two
// (linear convergence); -1 when that ratio says nothing (≥ 1 or ≤ 0).
int EstimatedIterationsLeft(double previous_decrease, double decrease,
                            double tolerance);

}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_INTERNAL_PROGRESS_PRINTER_H_
