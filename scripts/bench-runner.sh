# Sourced by the benchmark wrappers (scripts/benchmark*.sh):
#   run_benchmark NAME SCRIPT.py ARGS...
# builds the two tools (Release, in build-bench/, -j${JOBS:-1}) unless
# --help or --report_only is given, then runs bench/SCRIPT.py with
# --build and --command (the wrapper's command line, for the report).
run_benchmark() {
  local name=$1 script=$2
  shift 2
  local root build command
  root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
  build="$root/build-bench"
  if [[ " $* " != *" --help "* && " $* " != *" --report_only "* ]]; then
    cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
    cmake --build "$build" -j"${JOBS:-1}" --target liegraph_solve liegraph_generate >/dev/null
  fi
  command="scripts/$name"
  for arg in "$@"; do command+=" $(printf '%q' "$arg")"; done
  exec /usr/bin/python3 "$root/bench/$script" --build="$build" --command="$command" "$@"
}
