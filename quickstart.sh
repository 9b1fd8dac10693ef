#!/usr/bin/env bash
# lcform quick start. On a fresh Debian 12 machine, as root (or with sudo):
#   ./quickstart.sh paper   installs what is missing, builds the `lcform` program (only what the paper's run and
#                           its figures need), runs the paper's scenario with its figures
#   ./quickstart.sh test    installs what is missing, builds everything, runs the whole test suite (build/, g++, Release);
#                           then one clang tree (build-asan) with AddressSanitizer + UndefinedBehaviorSanitizer
#                           runs the suite (less the tests labelled `figures` and `install`, see
#                           sanitized_tests) and fuzzes the loaders, the writers and the step for a bounded
#                           time (60 s in all, split across the targets)
#   ./quickstart.sh fuzz [SECONDS]   a longer fuzzing run of every target (default 600 s in all, build-asan)
# All are idempotent; .ci/run calls `LCFORM_WERROR=1 ./quickstart.sh test` (what it takes: docs/install.md).
# Knobs: LCFORM_BUILD_DIR, LCFORM_JOBS, LCFORM_ASAN_DIR, LCFORM_FUZZ_SEED (its seed, 1), LCFORM_FUZZ_SECONDS (the bounded run
# inside `test`; 0 skips it), LCFORM_SANITIZE=0 (skips the sanitized suite), LCFORM_CCACHE=0 (no ccache).
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(
  cmake g++ make git
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libceres-dev libnlopt-cxx-dev libompl-dev libfcl-dev
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libgtest-dev libbenchmark-dev libstb-dev
  python3-matplotlib python3-numpy python3-scipy ffmpeg ompl-demos
  pybind11-dev python3-dev python3-pytest python3-pandas
  clang libclang-rt-14-dev
  openmpi-bin libopenmpi-dev
)
BUILD_DIR=${LCFORM_BUILD_DIR:-build}
JOBS=${LCFORM_JOBS:-$(nproc)}
# One tree for the sanitized suite and the fuzzers (LCFORM_FUZZ_DIR, the old
# name of the fuzzers' tree, is still read).
ASAN_DIR=${LCFORM_ASAN_DIR:-${LCFORM_FUZZ_DIR:-build-asan}}
SANITIZERS="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
# Leaks are checked too. (Container-overflow checks stay on: with Ceres, glog,
# OMPL and yaml-cpp built without ASan they could give false reports across
# that boundary -- then set ASAN_OPTIONS=detect_container_overflow=0 -- but
# the suite runs clean with them today.)
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# ccache, where it is installed, for the rebuilds of a working copy (a fresh
# clone gains nothing from it); LCFORM_CCACHE=0 builds without it. It changes
# the speed of a build, never what is built: the flags, headers and the
# tests' precompiled header are the same with it and without (its sloppiness
# lets it cache the compilations that read the precompiled header).
LAUNCHER=()
if [ "${LCFORM_CCACHE:-1}" != 0 ] && command -v ccache >/dev/null; then
  LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  export CCACHE_SLOPPINESS=${CCACHE_SLOPPINESS:-pch_defines,time_macros,include_file_mtime,include_file_ctime}
fi
# -Werror only where asked for (.ci/run): the same flags otherwise.
case "${LCFORM_WERROR:-0}" in
  1|ON|on|yes) WERROR=ON ;;
  *) WERROR=OFF ;;
esac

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

# build [TARGET...]: configures $BUILD_DIR and builds the targets named (all without).
build() {
  echo "== building ${*:-everything} in $BUILD_DIR ($JOBS jobs)"
  cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=/usr/bin/python3 \
    -DLCFORM_WERROR="$WERROR" "${LAUNCHER[@]}" >/dev/null
  cmake --build "$BUILD_DIR" -j "$JOBS" ${1:+--target "$@"}
}

# The sanitizer tree: the libraries, the whole test suite and the fuzzers,
# built once with clang, AddressSanitizer and UndefinedBehaviorSanitizer at
# -O1 (fast enough to build and run on 2 cores), everything instrumented for
# libFuzzer (-fsanitize=fuzzer-no-link; only the fuzz targets link libFuzzer
# itself, the test programs keep GoogleTest's main). Without the benchmarks,
# MPI and Python: Open MPI's own allocations are not the suite's to check
# (the MPI form is tested in the plain build).
configure_sanitized() {
  cmake -S . -B "$ASAN_DIR" -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_COMPILER=clang++ -DLCFORM_BUILD_FUZZERS=ON \
    -DLCFORM_BUILD_BENCHMARKS=OFF -DLCFORM_WITH_PYTHON=OFF -DLCFORM_WITH_MPI=OFF -DLCFORM_WERROR="$WERROR" "${LAUNCHER[@]}" \
    -DCMAKE_CXX_FLAGS="-O1 -g1 -fsanitize=fuzzer-no-link $SANITIZERS" >/dev/null
}

# The test suite under the sanitizers, less the tests labelled `results`
# (the shipped scenarios' recorded hashes: a plain-build check of the results,
# not of memory), `docs` (the manual's commands: what they run is tested
# under the sanitizers by the tests of each command) and `install`
# (PackageInstall.ExternalPluginRuns: cmake --install and two small external
# projects built and run, 45 s under ASan) and `figures` (FigureFormats.*:
# matplotlib and ffmpeg drawing the figures and animations of runs that
# other tests already run under the sanitizers): neither checks anything the
# sanitizers add, and both run in the plain build's suite.
sanitized_tests() {
  echo "== building with AddressSanitizer + UndefinedBehaviorSanitizer in $ASAN_DIR (clang, $JOBS jobs)"
  configure_sanitized
  cmake --build "$ASAN_DIR" -j "$JOBS"
  echo "== running the test suite under the sanitizers"
  LSAN_OPTIONS=$(lsan_options) ctest --test-dir "$ASAN_DIR" --output-on-failure -j "$JOBS" \
    --label-exclude '^(install|figures|results|docs)$'
}

# OMPL 1.5.2 (Debian 12) leaks states in LazyPRM::solve (ompl/ompl#833,
# CVE-2021-41490, fixed upstream by ompl/ompl#909): not lcform's. libompl
# has no frame pointers, so the leak's stack ends inside it: suppress by module
# (for the sanitized suite and for fuzz_step, whose scenarios plan with OMPL).
lsan_options() {
  printf 'leak:libompl.so\n' >"$ASAN_DIR/lsan.supp"
  echo "suppressions=$PWD/$ASAN_DIR/lsan.supp"
}

# libFuzzer on the loaders, the writers and the step for $1 seconds in all,
# split evenly across the targets (tests/fuzz/README.md): the scenario, suite
# and tuning loaders, the --set grammar, the CSV/JSON writers with arbitrary
# names, and the simulation step on random valid scenarios (fuzz_step).
# Seed corpora: the shipped files, the bad-input catalogue, tests/fuzz/corpus_*.
# Crashes are written to $ASAN_DIR/crashes/ (make each a tests/bad_inputs/fuzz_*
# regression case, or for fuzz_step a file of tests/fuzz/corpus_step/).
FUZZ_TARGETS=(fuzz_scenario_loader fuzz_suite_loader fuzz_tuning_loader fuzz_overrides fuzz_writers fuzz_step)
# $2: libFuzzer's seed; empty: a new one each run. The bounded run of `test`
# takes a fixed one, so that it runs a prefix of one sequence of inputs every
# time (a CI result never depends on the draw); `fuzz` explores anew.
fuzz() {
  local seconds=$1 seed=${2:-}
  local each=$(( seconds / ${#FUZZ_TARGETS[@]} ))
  [ "$each" -lt 1 ] && each=1
  echo "== building the fuzzers in $ASAN_DIR (clang, $JOBS jobs)"
  configure_sanitized
  cmake --build "$ASAN_DIR" -j "$JOBS" --target "${FUZZ_TARGETS[@]}"
  mkdir -p "$ASAN_DIR/crashes"
  for target in "${FUZZ_TARGETS[@]}"; do
    local corpus="$ASAN_DIR/corpus/$target" dict=""
    mkdir -p "$corpus"
    case $target in
      fuzz_scenario_loader) cp experiments/scenarios/*.yaml tests/scenarios/*.yaml tests/bad_inputs/scn_*.yaml "$corpus/"
                            dict=tests/fuzz/scenario.dict ;;
      fuzz_suite_loader)    cp experiments/suites/*.yaml tests/bad_inputs/suite_*.yaml "$corpus/"; dict=tests/fuzz/suite.dict ;;
      fuzz_tuning_loader)   cp experiments/tuning/*.yaml tests/bad_inputs/tune_*.yaml "$corpus/"; dict=tests/fuzz/tuning.dict ;;
      fuzz_overrides)       cp tests/fuzz/corpus_overrides/* "$corpus/"; dict=tests/fuzz/scenario.dict ;;
      fuzz_writers)         cp tests/fuzz/corpus_writers/* "$corpus/" ;;
      fuzz_step)            cp tests/fuzz/corpus_step/* "$corpus/" ;;  # bytes as choices: no dictionary
    esac
    echo "== fuzzing $target for $each s"
    LSAN_OPTIONS=$(lsan_options) "$ASAN_DIR/tests/fuzz/$target" "$corpus" -max_total_time="$each" ${seed:+-seed=$seed} -timeout=10 -rss_limit_mb=4096 -max_len=8192 \
      ${dict:+-dict=$dict} -artifact_prefix="$ASAN_DIR/crashes/$target-" -print_final_stats=1
  done
}

case "${1:-paper}" in
  paper)
    install_packages
    # Only the program: its libraries and nothing else (the tests, benchmarks,
    # Python module and conformance kit are `test`'s).
    build lcform
    echo "== running experiments/scenarios/paper.yaml"
    "$BUILD_DIR/lcform" run experiments/scenarios/paper.yaml --out out/paper
    ;;
  test)
    install_packages
    build
    echo "== running the test suite"
    ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS"
    [ "${LCFORM_SANITIZE:-1}" != 0 ] && sanitized_tests
    [ "${LCFORM_FUZZ_SECONDS:-60}" != 0 ] && fuzz "${LCFORM_FUZZ_SECONDS:-60}" "${LCFORM_FUZZ_SEED:-1}"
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
