#!/bin/bash
# One shard of a comparison suite, as a task of a SLURM job array (README,
# "Comparisons on a cluster"). Submitted by submit_shards.sh, or by hand from
# the repository's root:
#   sbatch --array=1-N experiments/cluster/shard.sbatch SUITE.yaml OUT [compare options...]
# Task K runs `lcform compare SUITE --shard K/N` into OUT-shard-K-of-N on
# --cpus-per-task threads. --resume: a task that is requeued (preempted, a
# node lost) continues from its journal instead of starting again.
#SBATCH --job-name=lcform-shard
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=slurm-%x-%A_%a.out
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: sbatch --array=1-N $0 SUITE.yaml OUT [lcform compare options...]" >&2
  exit 2
fi
suite=$1
out=$2
shift 2
k=${SLURM_ARRAY_TASK_ID:?run as a task of a job array: sbatch --array=1-N}
n=${LCFORM_SHARDS:-${SLURM_ARRAY_TASK_COUNT:?}}
exec "${LCFORM:-build/lcform}" compare "$suite" --shard "$k/$n" --out "$out-shard-$k-of-$n" --resume \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" --quiet "$@"
