#!/usr/bin/env bash
# The outlier-robustness section of the benchmark suite: builds the two
# tools (Release, in build-bench/, -j${JOBS:-1}) and runs
# bench/robust_benchmark.py, which writes bench/robust.md and
# bench/plots/robust-*.png. Progress goes to stderr.
#
# Usage: scripts/benchmark-robust.sh [--seeds=10] [--graphs=gen-sphere,...]
#        [--ratios=0,0.1,...] [--methods=none,huber,cauchy,gnc_tls,gnc_gm]
#        scripts/benchmark-robust.sh --help
# The public graphs are read from ../shared/datasets (skipped when absent).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build="$root/build-bench"
if [[ " $* " != *" --help "* ]]; then
  "$root/scripts/install-deps.sh"
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" -j"${JOBS:-1}" --target liegraph_solve liegraph_generate >/dev/null
fi
command="scripts/benchmark-robust.sh"
for arg in "$@"; do command+=" $(printf '%q' "$arg")"; done
exec /usr/bin/python3 "$root/bench/robust_benchmark.py" --build="$build" --command="$command" "$@"
