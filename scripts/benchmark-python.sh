#!/usr/bin/env bash
# The Python module benchmark: builds the module and the C++ baseline
# (Release, in build-bench/, -j${JOBS:-1}), then runs bench/python_benchmark.py,
# which writes bench/python.md. Progress goes to stderr.
#
# Usage: scripts/benchmark-python.sh [--runs=9] [--calls=4] [--vectors=1000000]
#        scripts/benchmark-python.sh --help   (every option)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build="$root/build-bench"
if [[ " $* " != *" --help "* ]]; then
  "$root/scripts/install-deps.sh"
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" -j"${JOBS:-1}" --target liegraph_python liegraph_solve_call >/dev/null
fi
command="scripts/benchmark-python.sh"
for arg in "$@"; do command+=" $(printf '%q' "$arg")"; done
exec /usr/bin/python3 "$root/bench/python_benchmark.py" --build="$build" --command="$command" "$@"
