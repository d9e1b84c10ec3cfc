// What liegraph_solve reports and writes once a graph is solved: the JSON
// summary, the text summary and the output files. Part of
// the tool, not of the library.
#ifndef LIEGRAPH_SOLVER_INTERNAL_LIEGRAPH_SOLVE_OUTPUT_H_
#define LIEGRAPH_SOLVER_INTERNAL_LIEGRAPH_SOLVE_OUTPUT_H_

#include <cstdio>
#include <optional>
#include <string>

#include "liegraph/core/pose_graph.h"
#include "liegraph/core/status.h"
#include "liegraph/solver/metrics.h"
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
  std::string heap;         // --heap
  double read_seconds = 0;  // the input and the ground truth
  BasicSolveReport<Group> report;
  std::optional<TrajectoryErrors> errors;  // with a ground truth
  // With a ground truth and a robust solve.
  std::optional<OutlierClassification> classification;
};
using SolveToolRun = BasicSolveToolRun<SE3d>;
using PlanarSolveToolRun = BasicSolveToolRun<SE2d>;

struct OutputPaths {
  std::string output;          // g2o
  std::string output_tum;      // TUM trajectory
  std::string output_inliers;  // g2o without the edges judged outliers
  std::string summary_json;
};

// The JSON summary (every figure of the run, the per-iteration trace, the
// outlier edges of a robust solve, peak memory).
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
