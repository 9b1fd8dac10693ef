#!/usr/bin/env bash
# lcform quick start. On a fresh Debian 12 machine, as root (or with sudo):
#   ./quickstart.sh paper   installs what is missing, builds, runs the paper's scenario with its figures
#   ./quickstart.sh test    installs what is missing, builds, runs the whole test suite
# Both are idempotent; .ci/run calls `./quickstart.sh test`.
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(
  cmake g++ make git
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libceres-dev libnlopt-cxx-dev libompl-dev libfcl-dev
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libgtest-dev libbenchmark-dev
  python3-matplotlib python3-numpy ompl-demos
)
BUILD_DIR=${LCFORM_BUILD_DIR:-build}
JOBS=${LCFORM_JOBS:-$(nproc)}

install_packages() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "== installing: ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo=sudo
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
}

build() {
  echo "== building in $BUILD_DIR ($JOBS jobs)"
  cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$BUILD_DIR" -j "$JOBS"
}

case "${1:-paper}" in
  paper)
    install_packages
    build
    echo "== running experiments/scenarios/paper.yaml"
    "$BUILD_DIR/lcform" run experiments/scenarios/paper.yaml --out out/paper
    ;;
  test)
    install_packages
    build
    echo "== running the test suite"
    ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS"
    ;;
  *)
    echo "usage: $0 [paper|test]" >&2
    exit 2
    ;;
esac
