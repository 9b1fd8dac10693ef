#!/usr/bin/env bash
# lcform quick start. On a fresh Debian 12 machine, as root (or with sudo):
#   ./quickstart.sh paper   installs what is missing, builds, runs the paper's scenario with its figures
#   ./quickstart.sh test    installs what is missing, builds, runs the whole test suite; then the same
#                           suite built with AddressSanitizer + UndefinedBehaviorSanitizer (build-asan),
#                           then the scenario loader's fuzzer for a bounded time (build-fuzz, 60 s)
#   ./quickstart.sh fuzz [SECONDS]   a longer fuzzing run of the scenario loader (default 600 s)
# All are idempotent; .ci/run calls `./quickstart.sh test`.
# Knobs: LCFORM_BUILD_DIR, LCFORM_JOBS, LCFORM_ASAN_DIR, LCFORM_FUZZ_DIR, LCFORM_FUZZ_SECONDS (the bounded run
# inside `test`; 0 skips it), LCFORM_SANITIZE=0 (skips the sanitized suite).
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(
  cmake g++ make git
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libceres-dev libnlopt-cxx-dev libompl-dev libfcl-dev
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libgtest-dev libbenchmark-dev libstb-dev
  python3-matplotlib python3-numpy python3-scipy ffmpeg ompl-demos
  clang libclang-rt-14-dev
)
BUILD_DIR=${LCFORM_BUILD_DIR:-build}
JOBS=${LCFORM_JOBS:-$(nproc)}
ASAN_DIR=${LCFORM_ASAN_DIR:-build-asan}
FUZZ_DIR=${LCFORM_FUZZ_DIR:-build-fuzz}
SANITIZERS="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
# Leaks are checked too. (Container-overflow checks stay on: with Ceres, glog,
# OMPL and yaml-cpp built without ASan they could give false reports across
# that boundary -- then set ASAN_OPTIONS=detect_container_overflow=0 -- but
# the suite runs clean with them today.)
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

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

# The whole test suite built with AddressSanitizer and UndefinedBehaviorSanitizer,
# at -O1 (fast enough to build and run on 2 cores), without the benchmarks.
# -Wno-maybe-uninitialized: g++ 12's flow analysis under the sanitizers
# reports false "may be used uninitialized" inside std::regex and
# std::function (the sanitizers' instrumentation hides the initialisation).
sanitized_tests() {
  echo "== building with AddressSanitizer + UndefinedBehaviorSanitizer in $ASAN_DIR ($JOBS jobs)"
  cmake -S . -B "$ASAN_DIR" -DCMAKE_BUILD_TYPE=None -DLCFORM_BUILD_BENCHMARKS=OFF \
    -DCMAKE_CXX_FLAGS="-O1 -g1 $SANITIZERS -Wno-maybe-uninitialized" >/dev/null
  cmake --build "$ASAN_DIR" -j "$JOBS"
  echo "== running the test suite under the sanitizers"
  # OMPL 1.5.2 (Debian 12) leaks states in LazyPRM::solve (ompl/ompl#833,
  # CVE-2021-41490, fixed upstream by ompl/ompl#909): not lcform's. libompl
  # has no frame pointers, so the leak's stack ends inside it: suppress by module.
  printf 'leak:libompl.so\n' >"$ASAN_DIR/lsan.supp"
  LSAN_OPTIONS=suppressions="$PWD/$ASAN_DIR/lsan.supp" ctest --test-dir "$ASAN_DIR" --output-on-failure -j "$JOBS"
}

# libFuzzer on the scenario loader for $1 seconds; the seed corpus is the
# shipped scenarios and the bad-input catalogue. Crashes are written to
# $FUZZ_DIR/crashes/ (make each a tests/bad_inputs/fuzz_*.yaml regression case).
fuzz() {
  local seconds=$1
  echo "== building the scenario loader's fuzzer in $FUZZ_DIR (clang, $JOBS jobs)"
  cmake -S . -B "$FUZZ_DIR" -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_COMPILER=clang++ -DLCFORM_BUILD_FUZZERS=ON \
    -DLCFORM_BUILD_BENCHMARKS=OFF -DCMAKE_CXX_FLAGS="-O1 -g1 -fsanitize=fuzzer-no-link $SANITIZERS" >/dev/null
  cmake --build "$FUZZ_DIR" -j "$JOBS" --target fuzz_scenario_loader
  mkdir -p "$FUZZ_DIR/corpus" "$FUZZ_DIR/crashes"
  cp experiments/scenarios/*.yaml tests/bad_inputs/*.yaml "$FUZZ_DIR/corpus/"
  echo "== fuzzing the scenario loader for $seconds s"
  "$FUZZ_DIR/tests/fuzz/fuzz_scenario_loader" "$FUZZ_DIR/corpus" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=4096 -max_len=8192 -dict=tests/fuzz/scenario.dict -artifact_prefix="$FUZZ_DIR/crashes/" \
    -print_final_stats=1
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
    [ "${LCFORM_SANITIZE:-1}" != 0 ] && sanitized_tests
    [ "${LCFORM_FUZZ_SECONDS:-60}" != 0 ] && fuzz "${LCFORM_FUZZ_SECONDS:-60}"
    echo "== all tests passed"
    ;;
  fuzz)
    install_packages
    fuzz "${2:-600}"
    ;;
  *)
    echo "usage: $0 [paper|test|fuzz [SECONDS]]" >&2
    exit 2
    ;;
esac
