#!/bin/bash
# Submits a comparison suite to SLURM as a job array of N shards and a merge
# job that runs once they have all ended well (README, "Comparisons on a cluster"):
#   experiments/cluster/submit_shards.sh SUITE.yaml N [OUT] [-- lcform compare options...]
# OUT defaults to out/<the suite file's name>. Run it from the repository's
# root (LCFORM=path/to/lcform otherwise). sbatch's own settings (partition,
# account, time) come from the scripts' #SBATCH lines or the SBATCH_*
# environment variables, e.g. SBATCH_PARTITION=short SBATCH_TIMELIMIT=2:00:00.
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 SUITE.yaml N [OUT] [-- lcform compare options...]" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
suite=$1
n=$2
shift 2
out="out/$(basename "${suite%.*}")"
if [ $# -gt 0 ] && [ "$1" != "--" ]; then out=$1; shift; fi
[ $# -gt 0 ] && [ "$1" == "--" ] && shift
array=$(sbatch --parsable --array="1-$n" --export="ALL,LCFORM_SHARDS=$n" "$here/shard.sbatch" "$suite" "$out" "$@")
array=${array%%;*}
merge=$(sbatch --parsable --dependency="afterok:$array" "$here/merge.sbatch" "$out" "$n")
echo "submitted shards: job array $array (1-$n); merge: job ${merge%%;*} (after every shard ended well) into $out"
