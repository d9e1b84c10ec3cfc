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
root=$(cd "$(dirname "$0")/.." && pwd)
build="$root/build-bench"
if [[ " $* " != *" --help "* && " $* " != *" --report_only "* ]]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" -j"${JOBS:-1}" --target liegraph_solve liegraph_generate >/dev/null
fi
command="scripts/benchmark-planar.sh"
for arg in "$@"; do command+=" $(printf '%q' "$arg")"; done
exec /usr/bin/python3 "$root/bench/planar_benchmark.py" --build="$build" --command="$command" "$@"
