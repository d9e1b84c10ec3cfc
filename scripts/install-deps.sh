#!/usr/bin/env bash
# Installs the Debian packages liegraph needs to build, test, benchmark and
# plot. Idempotent, and quiet when everything is already present.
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
  pybind11-dev python3-dev     # the Python module (python/)
  python3-pytest python3-scipy # its tests; scipy is their independent reference
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
((${#missing[@]} == 0)) && exit 0

echo "install-deps: installing ${missing[*]}" >&2
sudo=""
[[ $(id -u) -ne 0 ]] && sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
