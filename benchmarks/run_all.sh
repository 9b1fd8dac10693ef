#!/usr/bin/env bash
# Runs every benchmark and writes one JSON file (see benchmarks/README.md):
#   benchmarks/run_all.sh [BUILD_DIR] [OUT.json]      (defaults: build-bench, bench.json)
# 1. lcform_bench (Google Benchmark): laws, the paper step and its ratio to the
#    hand-written loop, allocations, scale in N and M, whole runs;
# 2. wall time of `lcform compare` (smoke suite) and `lcform tune` (3 Ceres
#    iterations of paper_gains) with 1 and 2 worker threads, best of REPEAT;
# 3. benchmarks/summarize.py merges them, adds the fitted growth exponents and
#    the speed-ups, and prints the README's table.
# Environment: BENCH_ARGS (extra lcform_bench flags, e.g. --benchmark_filter=Paper),
# REPEAT (default 3), SKIP_THROUGHPUT=1 to leave out step 2.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
build=$(cd "${1:-$root/build-bench}" && pwd)
out=${2:-bench.json}
repeat=${REPEAT:-3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

"$build/lcform_bench" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
  --benchmark_out="$tmp/bench.json" --benchmark_out_format=json ${BENCH_ARGS:-}

: > "$tmp/throughput.txt"
if [[ "${SKIP_THROUGHPUT:-0}" != 1 ]]; then
  cd "$root"
  for jobs in 1 2; do
    for ((r = 0; r < repeat; ++r)); do
      s=$(date +%s.%N)
      "$build/lcform" compare experiments/suites/smoke.yaml --jobs "$jobs" --no-plots --quiet --out "$tmp/compare"
      echo "compare $jobs $(echo "$(date +%s.%N) - $s" | bc)" >> "$tmp/throughput.txt"
      s=$(date +%s.%N)
      "$build/lcform" tune experiments/tuning/paper_gains.yaml --set backend.threads="$jobs" \
        --set backend.max_iterations=3 --no-plots --quiet --out "$tmp/tune"
      echo "tune $jobs $(echo "$(date +%s.%N) - $s" | bc)" >> "$tmp/throughput.txt"
    done
  done
fi
python3 "$here/summarize.py" "$tmp/bench.json" "$tmp/throughput.txt" "$out"
# The Python module's costs (issue 14), where the build has it: printed, not merged.
if [[ -d "$build/python/lcform" ]]; then
  PYTHONPATH="$build/python" /usr/bin/python3 "$here/bench_python.py" || echo "bench_python.py: a Python run took more than 1.2 times the C++ run"
fi
