#!/usr/bin/env bash
#SBATCH --job-name=sph-mpi-chain
#SBATCH --ntasks=4
#SBATCH --time=04:00:00
#SBATCH --signal=USR1@180
#SBATCH --output=%x-%j.out
# A long run as a chain of jobs.   cd REPO && sbatch jobs/restart_chain.sbatch CASE OUTPUT_DIR [options]
#
# 180 s before the time limit Slurm sends SIGUSR1 to every task (--signal=USR1@180, no "B:"):
# the ranks finish their step together, write a checkpoint and exit 0. This script then reads
# OUTPUT_DIR/summary.json and, unless the case has completed, submits itself again; the next
# job continues from the newest checkpoint (on however many tasks it is given). Stops after
# SPH_MPI_MAX_CHAIN jobs (default 50), or at once on an error or an instability (exit 3).
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:?submit from the repository root}"
[ $# -ge 2 ] || { echo "usage: sbatch jobs/restart_chain.sbatch CASE OUTPUT_DIR [options]" >&2; exit 2; }
venv=${SPH_MPI_VENV:-$PWD/.venv}
export NUMBA_CACHE_DIR=${NUMBA_CACHE_DIR:-$PWD/.numba_cache}
case=$1; out=$2; shift 2
depth=${SPH_MPI_CHAIN_DEPTH:-1}
latest=$(ls -1 "$out"/checkpoint_*.h5 2>/dev/null | tail -n 1 || true)
if [ -n "$latest" ]; then
  echo "chain job $depth: continuing from $latest"
  srun "$venv/bin/sph-mpi" "$case" --output "$out" --restart "$latest" "$@"
else
  echo "chain job $depth: starting $case in $out"
  srun "$venv/bin/sph-mpi" "$case" --output "$out" "$@"
fi
status=$("$venv/bin/python" -c 'import json, sys; print(json.load(open(sys.argv[1]))["status"])' "$out/summary.json")
echo "chain job $depth: $status"
if [ "$status" = completed ]; then
  exit 0
fi
if [ "$depth" -ge "${SPH_MPI_MAX_CHAIN:-50}" ]; then
  echo "chain job $depth: SPH_MPI_MAX_CHAIN reached; not resubmitting" >&2
  exit 1
fi
SPH_MPI_CHAIN_DEPTH=$((depth + 1)) sbatch --export=ALL "$PWD/jobs/restart_chain.sbatch" "$case" "$out" "$@"
