#!/usr/bin/env bash
# Installs the Debian packages liegraph needs to build, test, benchmark and
# plot. Idempotent, and quiet when everything is already present.
#
# Chromium, which only python/tests/test_view_browser.py needs (it opens the
# pages of scripts/view-graph.py headless, and skips without it), is
# installed only when asked: LIEGRAPH_BROWSER_TESTS=1 (scripts/test.sh sets
# it unless it is set already: the test command installs what the tests
# need).
set -euo pipefail

packages=(
  build-essential cmake
  libeigen3-dev libceres-dev libsuitesparse-dev
  libspectra-dev               # the certificate's Lanczos eigensolver (--certify)
  libopenblas0-serial          # the BLAS CHOLMOD calls (see README, Dependencies)
  libgflags-dev libgoogle-glog-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-dev        # libFuzzer and sanitizer runtimes (scripts/fuzz.sh)
  python3-matplotlib python3-numpy  # plots (scripts/plot_*.py through /usr/bin/python3)
  python3-plotly               # interactive pages (scripts/view-graph.py, liegraph.view)
  pybind11-dev python3-dev     # the Python module (python/)
  python3-pytest python3-scipy # its tests; scipy is their independent reference
)

installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }

# Whether apt has chromium, or cannot tell before an update (no package
# lists yet). Ubuntu has it only as a snap.
chromium_known() {
  apt-cache show chromium >/dev/null 2>&1 || ! compgen -G "/var/lib/apt/lists/*_Packages*" >/dev/null
}

missing=()
for p in "${packages[@]}"; do
  installed "$p" || missing+=("$p")
done
if [[ ${LIEGRAPH_BROWSER_TESTS:-0} == 1 ]] && ! installed chromium && chromium_known; then
  missing+=(chromium)
fi
((${#missing[@]} == 0)) && exit 0

echo "install-deps: installing ${missing[*]}" >&2
sudo=""
[[ $(id -u) -ne 0 ]] && sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
if [[ " ${missing[*]} " == *" chromium "* ]] && ! apt-cache show chromium >/dev/null 2>&1; then
  echo "install-deps: no chromium package here: the browser test will skip" >&2
  kept=()
  for p in "${missing[@]}"; do [[ $p == chromium ]] || kept+=("$p"); done
  missing=("${kept[@]}")
fi
if ((${#missing[@]})); then
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
