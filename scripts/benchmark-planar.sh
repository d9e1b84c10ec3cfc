#!/usr/bin/env bash
# The planar benchmark: builds the two tools (Release, in build-bench/,
# -j${JOBS:-1}), then runs bench/planar_benchmark.py, which writes
# bench/planar.md. Progress goes to stderr.
#
# Usage: scripts/benchmark-planar.sh [--runs=5] [--sections=optimum,matrix,basin] ...
#        scripts/benchmark-planar.sh --help   (every option)
# Public planar graphs are read from ../shared/datasets (skipped when
# absent); generated graphs and raw results go to --work
# (default /tmp/liegraph-bench-planar).
set -euo pipefail
source "$(dirname "$0")/bench-runner.sh"
run_benchmark benchmark-planar.sh planar_benchmark.py "$@"
