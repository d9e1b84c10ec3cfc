#!/usr/bin/env bash
# liegraph beside SE-Sync, g2o, GTSAM and Ceres' examples in one run: builds
# the two tools (Release, in build-bench/, -j${JOBS:-1}), then runs
# bench/peers_benchmark.py, which writes bench/peers.md. The peers are
# found through LIEGRAPH_PEERS (the folder ../shared/peers/build-peers.sh
# fills) or one variable per peer (bench/peers.py); missing ones are
# skipped and named in the report. Progress goes to stderr.
#
# Usage: LIEGRAPH_PEERS=$HOME/peers scripts/benchmark-peers.sh [--runs=5]
#        [--graphs=sphere2500,intel] [--work=/tmp/liegraph-bench-peers]
set -euo pipefail
source "$(dirname "$0")/bench-runner.sh"
run_benchmark benchmark-peers.sh peers_benchmark.py "$@"
