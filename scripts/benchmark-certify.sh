#!/usr/bin/env bash
# The certification benchmark: builds the two tools (Release, in build-bench/,
# -j${JOBS:-1}), then runs bench/certify_benchmark.py, which writes
# bench/certify.md. Progress goes to stderr.
#
# Usage: scripts/benchmark-certify.sh [--runs=3] [--extra="--num_threads=1"] ...
#        scripts/benchmark-certify.sh --help   (every option)
# Public graphs are read from ../shared/datasets (skipped when
# absent); generated graphs and raw results go to --work
# (default /tmp/liegraph-bench-certify).
set -euo pipefail
source "$(dirname "$0")/bench-runner.sh"
run_benchmark benchmark-certify.sh certify_benchmark.py "$@"
