#!/usr/bin/env bash
# End-to-end benchmark of liegraph_solve: builds the two tools (Release, in
# build-bench/, -j${JOBS:-1}), then runs bench/benchmark.py, which writes
# bench/report.md and bench/plots/*.png. Progress goes to stderr.
#
# Usage: scripts/benchmark.sh [--runs=5] [--sections=levers,matrix,basin,scale,trajectories] ...
#        scripts/benchmark.sh --help        (every option of bench/benchmark.py)
# Public graphs are read from ../shared/datasets (skipped when absent);
# generated graphs and raw results go to --work (default /tmp/liegraph-bench).
set -euo pipefail
source "$(dirname "$0")/bench-runner.sh"
run_benchmark benchmark.sh benchmark.py "$@"
