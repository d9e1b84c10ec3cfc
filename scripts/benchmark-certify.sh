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
root=$(cd "$(dirname "$0")/.." && pwd)
build="$root/build-bench"
if [[ " $* " != *" --help "* && " $* " != *" --report_only "* ]]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" -j"${JOBS:-1}" --target liegraph_solve liegraph_generate >/dev/null
fi
command="scripts/benchmark-certify.sh"
for arg in "$@"; do command+=" $(printf '%q' "$arg")"; done
exec /usr/bin/python3 "$root/bench/certify_benchmark.py" --build="$build" --command="$command" "$@"
