#!/usr/bin/env bash
#SBATCH --job-name=sph-mpi
#SBATCH --ntasks=4
#SBATCH --time=01:00:00
#SBATCH --output=%x-%j.out
# One case on N tasks.   cd REPO && sbatch [--ntasks=N] jobs/run.sbatch CASE [sph-mpi options...]
# Environment: SPH_MPI_VENV (default REPO/.venv), SPH_MPI_OUTPUT (default runs/CASE-JOBID),
# NUMBA_CACHE_DIR (default REPO/.numba_cache: compiled once, shared by every task and job),
# SPH_MPI_LAUNCH (how tasks start: auto, srun:PLUGIN or mpirun; jobs/launch.sh).
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:?submit from the repository root}"
[ $# -ge 1 ] || { echo "usage: sbatch jobs/run.sbatch CASE [options]" >&2; exit 2; }
venv=${SPH_MPI_VENV:-$PWD/.venv}
export NUMBA_CACHE_DIR=${NUMBA_CACHE_DIR:-$PWD/.numba_cache}
case=$1; shift
out=${SPH_MPI_OUTPUT:-runs/$case-${SLURM_JOB_ID:-0}}
source jobs/launch.sh
sph_launch "$venv/bin/sph-mpi" "$case" --output "$out" "$@"
