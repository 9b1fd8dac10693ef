#!/usr/bin/env bash
# The speed-up of `lcform compare` on this machine's cores (benchmarks/README.md,
# "Compare beyond one thread"): one worker thread against --jobs 2 and against
# two MPI ranks (mpirun -np 2 ... --mpi), the three interleaved for REPEAT rounds
# (default 3), the fastest wall time of each kept, with the load average
# before and after and the CPU share and CPU seconds each run got (/usr/bin/time;
# on a loaded machine a share well below 100 % per worker means the cores were
# not there to be had, and the wall-clock speed-up says nothing about the code):
#   benchmarks/distributed_speedup.sh [BUILD_DIR] [SUITE.yaml] [more lcform compare options...]
# Defaults: build, experiments/suites/baselines.yaml (600 episodes). Needs lcform
# built with MPI for the MPI column (else it is left out).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
build=$(cd "${1:-$root/build}" && pwd)
suite=${2:-$root/experiments/suites/baselines.yaml}
shift $(( $# > 2 ? 2 : $# ))
repeat=${REPEAT:-3}
mpirun_flags=(--oversubscribe -np 2)
# One host: Open MPI's shared-memory transport only. Left to itself, MPI_Init
# probes every network transport it was built with (about 0.3 s a run here,
# `--seeds 1`: 0.45 s against 0.24 s), a fixed cost that a 5-second suite
# cannot amortise and that says nothing about the distribution of the
# episodes. Set OMPI_MCA_pml / OMPI_MCA_btl yourself to measure another
# configuration (on several hosts: btl self,vader,tcp or the fabric's).
export OMPI_MCA_pml=${OMPI_MCA_pml:-ob1} OMPI_MCA_btl=${OMPI_MCA_btl:-self,vader}
[ "$(id -u)" -eq 0 ] && mpirun_flags+=(--allow-run-as-root)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mpi=1
"$build/lcform" compare "$suite" --mpi --seeds 1 --no-plots -q --out "$tmp/probe" >/dev/null 2>&1 || mpi=0

# wall [s], CPU share and CPU seconds (user + system) of one run
measure() {
  /usr/bin/time -f "%e %P %U %S" -o "$tmp/time" "$@" >/dev/null 2>"$tmp/err" || { cat "$tmp/err" >&2; exit 1; }
  read -r wall share user sys < "$tmp/time"
  echo "$wall $share $(python3 -c "print(round($user + $sys, 2))")"
}
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg) ($(nproc) cores); MPI: OMPI_MCA_pml=$OMPI_MCA_pml OMPI_MCA_btl=$OMPI_MCA_btl"
best1=inf best2=inf bestm=inf
for ((r = 1; r <= repeat; ++r)); do
  read -r t1 c1 u1 < <(measure "$build/lcform" compare "$suite" --jobs 1 --no-plots -q --out "$tmp/jobs1" "$@")
  read -r t2 c2 u2 < <(measure "$build/lcform" compare "$suite" --jobs 2 --no-plots -q --out "$tmp/jobs2" "$@")
  line="round $r: --jobs 1 ${t1} s (CPU ${c1}, ${u1} s), --jobs 2 ${t2} s (CPU ${c2}, ${u2} s)"
  if [ $mpi = 1 ]; then
    read -r tm cm um < <(measure mpirun "${mpirun_flags[@]}" "$build/lcform" compare "$suite" --mpi --no-plots -q \
      --out "$tmp/mpi2" "$@")
    line="$line, mpirun -np 2 --mpi ${tm} s (CPU ${cm}, ${um} s)"
    bestm=$(python3 -c "print(min(float('$bestm'), $tm))")
  fi
  echo "$line"
  best1=$(python3 -c "print(min(float('$best1'), $t1))")
  best2=$(python3 -c "print(min(float('$best2'), $t2))")
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
python3 - "$best1" "$best2" "$bestm" <<'PY'
import sys
one, two, mpi = (float(x) for x in sys.argv[1:4])
print(f"fastest: --jobs 1 {one:.2f} s, --jobs 2 {two:.2f} s: speed-up {one / two:.2f}")
if mpi != float("inf"):
    print(f"         mpirun -np 2 --mpi {mpi:.2f} s: speed-up {one / mpi:.2f}")
PY
