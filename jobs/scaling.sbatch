#!/usr/bin/env bash
#SBATCH --job-name=sph-mpi-scaling
#SBATCH --ntasks=16
#SBATCH --time=02:00:00
#SBATCH --output=%x-%j.out
# Strong and weak scaling sweeps inside one allocation, then one table of every summary.json.
#   cd REPO && sbatch [--ntasks=16] jobs/scaling.sbatch [CASE] [RESOLUTION] [STEPS]
# Strong: the same case at RESOLUTION on 1, 2, 4, ... SLURM_NTASKS tasks. Weak: RESOLUTION x
# sqrt(tasks) (2D) so that each task keeps the same particles. Output: scaling-JOBID/.
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:?submit from the repository root}"
venv=${SPH_MPI_VENV:-$PWD/.venv}
export NUMBA_CACHE_DIR=${NUMBA_CACHE_DIR:-$PWD/.numba_cache}
source jobs/launch.sh   # SPH_MPI_LAUNCH: how tasks start
case=${1:-dam_break_2d}; res=${2:-142}; steps=${3:-200}
top=${SPH_MPI_OUTPUT:-scaling-${SLURM_JOB_ID:-0}}
counts=""; n=1
while [ "$n" -le "$SLURM_NTASKS" ]; do counts="$counts $n"; n=$((n * 2)); done
"$venv/bin/sph-mpi" "$case" --set resolution="$res" --check > /dev/null   # validate once, up front
for n in $counts; do
  sph_launch -n "$n" "$venv/bin/sph-mpi" "$case" --set resolution="$res" --set output.every=null --steps "$steps" \
       --output "$top/strong/n$n" --overwrite -q
  wres=$("$venv/bin/python" -c "import math, sys; print(round($res * math.sqrt($n)))")
  sph_launch -n "$n" "$venv/bin/sph-mpi" "$case" --set resolution="$wres" --set output.every=null --steps "$steps" \
       --output "$top/weak/n$n" --overwrite -q
done
"$venv/bin/python" jobs/collect_scaling.py "$top/strong"/n* --kind strong > "$top/strong.md"
"$venv/bin/python" jobs/collect_scaling.py "$top/weak"/n* --kind weak > "$top/weak.md"
cat "$top/strong.md" "$top/weak.md"
