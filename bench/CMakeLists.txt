# bench/: Google Benchmark micro-benchmarks (the Lie core, one edge's
# evaluation). scripts/bench-micro.sh runs them with repetitions and prints
# medians and ratios against the baseline measured in the same run.
find_package(benchmark REQUIRED)
add_executable(liegraph_lie_benchmark lie_benchmark.cc)
target_link_libraries(liegraph_lie_benchmark PRIVATE liegraph::lie Ceres::ceres benchmark::benchmark)
liegraph_warnings(liegraph_lie_benchmark)
add_executable(liegraph_edge_benchmark edge_benchmark.cc)
target_link_libraries(liegraph_edge_benchmark PRIVATE liegraph::solver benchmark::benchmark)
liegraph_warnings(liegraph_edge_benchmark)
# The C++ side of bench/python_benchmark.py (scripts/benchmark-python.sh).
add_executable(liegraph_solve_call solve_call.cc)
target_link_libraries(liegraph_solve_call PRIVATE liegraph::solver liegraph::datasets)
liegraph_warnings(liegraph_solve_call)
