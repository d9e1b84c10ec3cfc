// ProgressPrinter: liegraph_solve's progress lines
// (internal/progress_printer.h).
#include "liegraph/solver/internal/progress_printer.h"

#include <algorithm>
#include <cmath>

namespace liegraph {
namespace {

std::string Format(const char* format, double a = 0, double b = 0, double c = 0,
                   double d = 0) {
  char line[200];
  std::snprintf(line, sizeof(line), format, a, b, c, d);
  return line;
}

std::string SecondsLeft(double seconds) {
  if (!(seconds >= 0) || !std::isfinite(seconds)) return "";
  return Format("  ~%.0f s left", std::ceil(seconds));
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

std::string Padded(std::string name) {
  name.resize(std::max<size_t>(6, name.size()), ' ');
  return name;
}

}  // namespace

int EstimatedIterationsLeft(double previous_decrease, double decrease,
                            double tolerance) {
  if (!(decrease > 0) || !(previous_decrease > 0) || !(tolerance > 0))
    return -1;
  if (decrease <= tolerance) return 0;
  const double ratio = decrease / previous_decrease;
  if (!(ratio < 1)) return -1;
  return static_cast<int>(
      std::ceil(std::log(tolerance / decrease) / std::log(ratio)));
}

ProgressPrinter::ProgressPrinter(std::FILE* out, bool terminal)
    : out_(out), terminal_(terminal) {}

void ProgressPrinter::Emit(const std::string& text, bool always) {
  const auto now = std::chrono::steady_clock::now();
  if (terminal_) {
    // At most ten updates a second, except the lines that must show.
    if (!always && now - last_emit_ < std::chrono::milliseconds(100)) return;
    std::fprintf(out_, "\r%s\033[K", text.c_str());
    line_open_ = true;
  } else {
    if (!always && now - last_emit_ < std::chrono::seconds(1)) return;
    std::fprintf(out_, "%s\n", text.c_str());
  }
  std::fflush(out_);
  last_emit_ = now;
}

void ProgressPrinter::Finish() {
  if (!line_open_) return;
  std::fprintf(out_, "\n");
  std::fflush(out_);
  line_open_ = false;
}

void ProgressPrinter::Reading(const std::string& name, uint64_t done,
                              uint64_t total) {
  if (total < kReadProgressMinBytes) return;
  if (done <= (uint64_t{1} << 20))
    read_start_ = std::chrono::steady_clock::now();
  const double mib = 1.0 / (1 << 20);
  const double seconds = SecondsSince(read_start_);
  const double left =
      done > 0 ? seconds * static_cast<double>(total - std::min(done, total)) /
                     static_cast<double>(done)
               : -1;
  Emit("read   " + name +
           Format("  %.0f of %.0f MiB (%.0f %%)", done * mib, total * mib,
                  100.0 * done / total) +
           (terminal_ ? SecondsLeft(left) : ""),
       done >= total);
}

void ProgressPrinter::Phase(const PhaseProgress& phase) {
  if (phase.phase == "solve" && !phase.finished) {
    previous_cost_ = 0;
    previous_decrease_ = 0;
  }
  // Into a file only the ends; on a terminal also what is starting.
  if (!phase.finished) {
    if (terminal_) Emit(Padded(phase.phase) + " ...", true);
    return;
  }
  Emit(Padded(phase.phase) + Format(" done  %.3f s", phase.seconds), true);
  if (terminal_) Finish();
}

void ProgressPrinter::InitStage(const ChordalStageProgress& stage) {
  const std::string how =
      stage.used_cg
          ? "cg " + std::to_string(stage.cg_iterations) + " iterations"
          : "cholesky";
  char line[200];
  std::snprintf(line, sizeof(line), "init   %-12s solve %-3d %s  %.3f s",
                stage.stage, stage.solve, how.c_str(), stage.seconds);
  Emit(line, stage.solve == 0);
}

void ProgressPrinter::Iteration(const ceres::IterationSummary& it,
                                double function_tolerance, int max_iterations) {
  char line[200];
  std::snprintf(line, sizeof(line),
                "iter %4d  cost %.9e  |grad| %.3e  |step| %.3e  %s  %.3f s",
                it.iteration, it.cost, it.gradient_max_norm, it.step_norm,
                it.step_is_successful ? "ok " : "rej",
                it.cumulative_time_in_seconds);
  std::string text = line;
  if (it.linear_solver_iterations > 1)
    text += "  cg " + std::to_string(it.linear_solver_iterations);
  if (it.iteration > 0 && it.step_is_successful && previous_cost_ > 0) {
    const double decrease = (previous_cost_ - it.cost) / previous_cost_;
    int left = EstimatedIterationsLeft(previous_decrease_, decrease,
                                       function_tolerance);
    if (left >= 0) {
      left = std::min(left, max_iterations - it.iteration);
      const double per_iteration =
          it.cumulative_time_in_seconds / (it.iteration + 1);
      if (terminal_) text += SecondsLeft(left * per_iteration);
    }
    previous_decrease_ = decrease;
  }
  if (it.step_is_successful || it.iteration == 0) previous_cost_ = it.cost;
  Emit(text, it.iteration == 0);
}

void ProgressPrinter::Gnc(const GncStep& step) {
  char line[200];
  std::snprintf(line, sizeof(line),
                "gnc  %4d  mu %.3e  inliers %d  outliers %d  solves %d  "
                "cost %.6e",
                step.iteration, step.mu, step.inliers, step.outliers,
                step.solves, step.cost);
  Emit(line, true);
}

}  // namespace liegraph
