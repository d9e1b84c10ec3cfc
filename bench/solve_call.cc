// The C++ baseline of the Python benchmark (bench/python_benchmark.py): reads
// a g2o file, then times `repeat` calls of Solve() (default options or the
// given num_threads, the
// library's own heap defaults, as an embedding program has them) and prints
// one wall time in seconds per line.
//
//   liegraph_solve_call graph.g2o [repeat] [num_threads]
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "liegraph/datasets/g2o.h"
#include "liegraph/solver/solve.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(
        stderr,
        "usage: liegraph_solve_call graph.g2o [repeat] [num_threads]\n");
    return 2;
  }
  const int repeat = argc > 2 ? std::atoi(argv[2]) : 5;
  liegraph::SolveOptions options;
  if (argc > 3) options.num_threads = std::atoi(argv[3]);
  liegraph::PoseGraph graph;
  const liegraph::Status status = liegraph::ReadG2o(argv[1], &graph);
  if (!status.ok()) {
    std::fprintf(stderr, "liegraph_solve_call: %s\n", status.message().c_str());
    return 2;
  }
  for (int k = 0; k < repeat; ++k) {
    liegraph::SolveReport report;
    const auto start = std::chrono::steady_clock::now();
    const liegraph::Status solved = liegraph::Solve(graph, options, &report);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    if (!solved.ok() || !report.usable) {
      std::fprintf(
          stderr, "liegraph_solve_call: %s\n",
          solved.ok() ? report.message.c_str() : solved.message().c_str());
      return 1;
    }
    std::printf("%.9f %.17g\n", seconds, report.final_cost);
  }
  return 0;
}
