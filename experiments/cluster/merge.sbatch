#!/bin/bash
# Joins the N shards of a suite into its outputs, once every task of the job
# array has ended well (submit_shards.sh submits it with
# --dependency=afterok:<array job>). By hand:
#   sbatch experiments/cluster/merge.sbatch OUT N [merge options, e.g. --no-plots]
#SBATCH --job-name=lcform-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
#SBATCH --output=slurm-%x-%j.out
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: sbatch $0 OUT N [lcform merge options...]" >&2
  exit 2
fi
out=$1
n=$2
shift 2
shards=()
for ((k = 1; k <= n; ++k)); do shards+=("$out-shard-$k-of-$n"); done
# merge names any shard that is missing, duplicated or of another suite or version (exit 2).
exec "${LCFORM:-build/lcform}" merge "${shards[@]}" --out "$out" "$@"
