#!/usr/bin/env bash
#SBATCH --job-name=sph-mpi-chain
#SBATCH --ntasks=4
#SBATCH --time=04:00:00
#SBATCH --signal=USR1@180
#SBATCH --output=%x-%j.out
# A long run as a chain of jobs.   cd REPO && sbatch [options] jobs/restart_chain.sbatch CASE OUTPUT_DIR [sph-mpi options]
#
# Before the time limit Slurm sends SIGUSR1 to every task (--signal=USR1@180, no "B:"): the ranks
# finish their step together, write a checkpoint and exit 0. This script then reads
# OUTPUT_DIR/summary.json and, unless the case has completed, submits itself again with the
# resources this job was given (tasks, nodes, CPUs per task, time limit, partition, account,
# QoS, job name, output file); the next job continues from the newest checkpoint. Options in
# SPH_MPI_CHAIN_SBATCH (e.g. "--ntasks=8") override them for the jobs that follow. The signal is
# the one thing Slurm does not tell a job: give it as SBATCH_SIGNAL=USR1@40 (kept by every job
# of the chain) rather than as --signal on the command line (kept by the first job only; the
# chain then refuses to resubmit when this script's USR1@180 would not fit the time limit).
# Stops after SPH_MPI_MAX_CHAIN jobs (default 50), or at once on an error or an instability.
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:?submit from the repository root}"
[ $# -ge 2 ] || { echo "usage: sbatch jobs/restart_chain.sbatch CASE OUTPUT_DIR [options]" >&2; exit 2; }
venv=${SPH_MPI_VENV:-$PWD/.venv}
export NUMBA_CACHE_DIR=${NUMBA_CACHE_DIR:-$PWD/.numba_cache}
source jobs/launch.sh   # SPH_MPI_LAUNCH: how tasks start
script=$PWD/jobs/restart_chain.sbatch
case=$1; out=$2; shift 2
depth=${SPH_MPI_CHAIN_DEPTH:-1}
latest=$(ls -1 "$out"/checkpoint_*.h5 2>/dev/null | tail -n 1 || true)
if [ -n "$latest" ]; then
  echo "chain job $depth ($SLURM_JOB_ID): continuing from $latest"
  sph_launch "$venv/bin/sph-mpi" "$case" --output "$out" --restart "$latest" "$@"
else
  echo "chain job $depth ($SLURM_JOB_ID): starting $case in $out"
  sph_launch "$venv/bin/sph-mpi" "$case" --output "$out" "$@"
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

# ---- the next job asks for what this one was given (scontrol knows it; #SBATCH lines do not)
declare -A job
for kv in $(scontrol show job -o "$SLURM_JOB_ID"); do
  [[ $kv == *=* ]] && job[${kv%%=*}]=${kv#*=}
done
given() { [ -n "${job[$1]:-}" ] && [ "${job[$1]}" != "(null)" ] && [ "${job[$1]}" != "N/A" ]; }
keep=(--ntasks="$SLURM_NTASKS" --nodes="${SLURM_JOB_NUM_NODES:-1}")
[ -n "${SLURM_CPUS_PER_TASK:-}" ] && keep+=(--cpus-per-task="$SLURM_CPUS_PER_TASK")
given TimeLimit && keep+=(--time="${job[TimeLimit]}")
given Partition && keep+=(--partition="${job[Partition]}")
given Account && keep+=(--account="${job[Account]}")
given QOS && keep+=(--qos="${job[QOS]}")
given JobName && keep+=(--job-name="${job[JobName]}")
pattern() {  # an output file of this job as its pattern: this job's id in the file name back to %j
  echo "${1%/*}/$(sed -E "s/(^|[^0-9])$SLURM_JOB_ID([^0-9]|\$)/\1%j\2/g" <<< "${1##*/}")"
}
given StdOut && keep+=(--output="$(pattern "${job[StdOut]}")")
given StdErr && [ "${job[StdErr]}" != "${job[StdOut]:-}" ] && keep+=(--error="$(pattern "${job[StdErr]}")")

seconds() {  # Slurm's [days-]hours:minutes:seconds, or minutes, in seconds; empty for UNLIMITED
  local t=$1 d=0 h=0 m=0 s=0
  [[ $t =~ ^[0-9] ]] || return 0
  if [[ $t == *-* ]]; then d=${t%%-*}; t=${t#*-}; fi
  IFS=: read -r -a p <<< "$t"
  case ${#p[@]} in
    1) m=${p[0]} ;;
    2) m=${p[0]}; s=${p[1]} ;;
    3) h=${p[0]}; m=${p[1]}; s=${p[2]} ;;
  esac
  echo $(( ((10#$d * 24 + 10#$h) * 60 + 10#$m) * 60 + 10#$s ))
}
signal=${SBATCH_SIGNAL:-$(sed -n 's/^#SBATCH --signal=//p' "$script" | head -n 1)}
lead=${signal##*@}; [ "$lead" = "$signal" ] && lead=60   # Slurm's default: 60 s
limit=$(seconds "${job[TimeLimit]:-UNLIMITED}")
if [ -n "$limit" ] && [ "$lead" -ge "$limit" ]; then
  echo "chain job $depth: the next job's signal $signal would come before it starts (time limit ${limit} s);" \
       "restart the chain with SBATCH_SIGNAL=USR1@SECONDS (Slurm does not tell a job its --signal)" >&2
  exit 1
fi
# shellcheck disable=SC2086  # SPH_MPI_CHAIN_SBATCH is a list of options
SPH_MPI_CHAIN_DEPTH=$((depth + 1)) sbatch --export=ALL "${keep[@]}" ${SPH_MPI_CHAIN_SBATCH:-} \
  "$script" "$case" "$out" "$@"
