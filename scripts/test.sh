#!/usr/bin/env bash
# The test command: installs what is missing, builds from nothing into
# build/ (RelWithDebInfo: optimised, asserts on) and runs the whole suite.
# With LIEGRAPH_SANITIZE=1 it builds into build-sanitize/ with ASan+UBSan and
# runs the manifold and dataset tests there.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
LIEGRAPH_BROWSER_TESTS=${LIEGRAPH_BROWSER_TESTS:-1} "$root/scripts/install-deps.sh"
jobs=${LIEGRAPH_JOBS:-$(nproc)}
if [[ ${LIEGRAPH_SANITIZE:-0} == 1 ]]; then
  build="$root/build-sanitize"
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLIEGRAPH_SANITIZE=ON \
        -DLIEGRAPH_BUILD_BENCHMARKS=OFF >/dev/null
  # One build of the three layers' test targets (cmake --build with several
  # targets builds them one after the other).
  cmake --build "$build" -j"$jobs" --target liegraph_sanitized_tests
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  (cd "$build" && ctest --output-on-failure -j"$jobs" -L '^(manifold|core|datasets)$')
else
  build="$root/build"
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
  cmake --build "$build" -j"$jobs"
  (cd "$build" && ctest --output-on-failure -j"$jobs")
fi
