#!/usr/bin/env bash
# The scale benchmark: builds the two tools (Release, in build-bench/,
# -j${JOBS:-1}), then runs bench/scale_benchmark.py, which writes
# bench/scale.md. Progress goes to stderr.
#
# Usage: scripts/benchmark-scale.sh [--poses=10000,30000,100000,300000,1000000]
#        [--shapes=grid,sphere,random] [--max_poses=sphere:100000,random:100000] ...
#        scripts/benchmark-scale.sh --help   (every option)
# Only generated graphs (no datasets needed); they and the raw results go to
# --work (default /tmp/liegraph-bench-scale). The default (grids of 10k-300k
# poses, spheres and random graphs of 10k-100k) takes about 10 minutes (the
# 100k random graph alone 7); 1 000 000 poses (opt-in, grids) about 4 more.
set -euo pipefail
source "$(dirname "$0")/bench-runner.sh"
run_benchmark benchmark-scale.sh scale_benchmark.py "$@"
