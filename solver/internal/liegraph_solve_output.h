// What liegraph_solve reports and writes once a graph is solved: the JSON
// summary, the text summary and the output files. Part of
// the tool, not of the library.
#ifndef LIEGRAPH_SOLVER_INTERNAL_LIEGRAPH_SOLVE_OUTPUT_H_
#define LIEGRAPH_SOLVER_INTERNAL_LIEGRAPH_SOLVE_OUTPUT_H_

#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "liegraph/core/pose_graph.h"
#include "liegraph/core/status.h"
#include "liegraph/solver/metrics.h"
#include "liegraph/solver/planar.h"
#include "liegraph/solver/solve.h"

namespace liegraph {

// A finished run: what was solved, how, and what came out. For 3-D graphs
// (SolveToolRun) and planar ones (PlanarSolveToolRun, whose options are
// the planar ones that ran: PlanarOptions).
template <typename Group>
struct BasicSolveToolRun {
  std::string dataset;  // the input's name
  const BasicPoseGraph<Group>* graph = nullptr;
  SolveOptions options;
  std::string heap;            // --heap
  std::string glibc_tunables;  // GLIBC_TUNABLES in the environment
  bool started_again = false;  // for huge pages (tools/heap.h)
  double read_seconds = 0;     // the input and the ground truth
  BasicSolveReport<Group> report;
  std::optional<TrajectoryErrors> errors;  // with a ground truth
  // With a ground truth and a robust solve.
  std::optional<OutlierClassification> classification;
};
using SolveToolRun = BasicSolveToolRun<SE3d>;
using PlanarSolveToolRun = BasicSolveToolRun<SE2d>;

// Solve() or SolvePlanar(), by the graph's dimension, and the options as
// they run for it (PlanarOptions for planar graphs): what a front end that
// takes either kind of graph calls.
inline Status SolveGraph(const PoseGraph& graph, const SolveOptions& options,
                         SolveReport* report) {
  return Solve(graph, options, report);
}
inline Status SolveGraph(const PoseGraph2D& graph, const SolveOptions& options,
                         PlanarSolveReport* report) {
  return SolvePlanar(graph, options, report);
}
inline SolveOptions OptionsFor(const PoseGraph&, const SolveOptions& options) {
  return options;
}
inline SolveOptions OptionsFor(const PoseGraph2D&,
                               const SolveOptions& options) {
  return PlanarOptions(options);
}

struct OutputPaths {
  std::string output;          // g2o
  std::string output_tum;      // TUM trajectory
  std::string output_inliers;  // g2o without the edges judged outliers
  std::string summary_json;
};

// Where the summary's fields go: the JSON text (SummaryJson), or another
// front end's own record (the Python module's dict), so that every front end
// reports the same fields by the same names. Rows are tables of numbers
// (the per-iteration trace, the outlier edges).
class SummaryFields {
 public:
  virtual ~SummaryFields() = default;
  void Add(std::string_view key, std::string_view value) {
    AddString(key, value);
  }
  void Add(std::string_view key, const char* value) { AddString(key, value); }
  void Add(std::string_view key, const std::string& value) {
    AddString(key, value);
  }
  void Add(std::string_view key, double value) { AddNumber(key, value); }
  void Add(std::string_view key, int value) { AddInteger(key, value); }
  void Add(std::string_view key, bool value) { AddBool(key, value); }
  // `columns`: the width of every row, also when there are none.
  void AddRows(std::string_view key,
               const std::vector<std::vector<double>>& rows, int columns) {
    AddTable(key, rows, columns);
  }

 private:
  virtual void AddString(std::string_view key, std::string_view value) = 0;
  virtual void AddNumber(std::string_view key, double value) = 0;
  virtual void AddInteger(std::string_view key, int value) = 0;
  virtual void AddBool(std::string_view key, bool value) = 0;
  virtual void AddTable(std::string_view key,
                        const std::vector<std::vector<double>>& rows,
                        int columns) = 0;
};

// Every figure of the run, the per-iteration trace, the outlier edges of a
// robust solve, peak memory: the summary's fields, in order.
template <typename Group>
void AddSummaryFields(const BasicSolveToolRun<Group>& run,
                      SummaryFields* fields);

// The summary as JSON (--summary_json).
template <typename Group>
std::string SummaryJson(const BasicSolveToolRun<Group>& run);

// Each output asked for, atomically (or to standard output for "-").
template <typename Group>
Status WriteOutputs(const BasicSolveToolRun<Group>& run,
                    const OutputPaths& paths);

// The human-readable summary.
template <typename Group>
void PrintSummary(const BasicSolveToolRun<Group>& run, std::FILE* out);

}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_INTERNAL_LIEGRAPH_SOLVE_OUTPUT_H_
