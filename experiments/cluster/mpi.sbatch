#!/bin/bash
# A comparison suite over the ranks of one MPI job (README, "Comparisons on a
# cluster"): every rank runs episodes as rank 0 hands them out, rank 0
# journals them and writes the outputs. From the repository's root:
#   sbatch --ntasks=64 experiments/cluster/mpi.sbatch SUITE.yaml OUT [compare options...]
# Needs lcform built with MPI (LCFORM_WITH_MPI, on when CMake finds Debian's
# libopenmpi-dev) and the same build and files on every node. --resume: a
# requeued job continues from the journal beside OUT.
#SBATCH --job-name=lcform-mpi
#SBATCH --ntasks=16
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=slurm-%x-%j.out
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: sbatch --ntasks=N $0 SUITE.yaml OUT [lcform compare options...]" >&2
  exit 2
fi
suite=$1
out=$2
shift 2
# Open MPI's mpirun takes the ranks and hosts from the SLURM allocation.
# MPIRUN: another launcher with its flags, e.g. "srun --mpi=pmix" or "mpirun --oversubscribe -np 2".
exec ${MPIRUN:-mpirun} "${LCFORM:-build/lcform}" compare "$suite" --mpi --out "$out" --resume --quiet "$@"
