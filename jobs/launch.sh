# Sourced by the job scripts: how MPI tasks start inside a Slurm allocation (jobs/README.md).
#
#   sph_launch [-n N] COMMAND [ARGS...]     N tasks (default: all of the allocation's)
#
# One variable chooses, SPH_MPI_LAUNCH:
#   auto (or unset)  srun --mpi=PLUGIN with the process-management interface the MPI library
#                    under mpi4py speaks (Open MPI: pmix; MPICH, MVAPICH: pmi2; Intel MPI:
#                    pmi2 when I_MPI_PMI_LIBRARY names Slurm's libpmi2.so) when this Slurm has
#                    that plugin (srun --mpi=list); otherwise mpirun. The plugin is named on
#                    every srun, so the site's MpiDefault (none, pmix or pmi2) and a stray
#                    SLURM_MPI_TYPE do not matter.
#   srun:PLUGIN      srun --mpi=PLUGIN, as given (srun:pmix_v4, srun:pmi2, srun:none, ...)
#   mpirun           the MPI library's own mpirun inside the allocation, the fallback that works
#                    wherever srun's plugins do not fit the MPI library (it reads the allocation)
# Needs $venv (the project's virtual environment).

_sph_mpi_library() {
  # MPI_Get_library_version may be called before MPI_Init: the batch shell starts no MPI
  "$venv/bin/python" -c 'import mpi4py; mpi4py.rc.initialize = False
from mpi4py import MPI; print(MPI.Get_library_version().split(chr(0))[0].splitlines()[0])' 2> /dev/null || echo unknown
}

_sph_mpi_choose() {
  local want library plugins
  case "${SPH_MPI_LAUNCH:-auto}" in
    mpirun) echo mpirun; return ;;
    srun:*) echo "${SPH_MPI_LAUNCH}"; return ;;
    auto) ;;
    *) echo "SPH_MPI_LAUNCH=$SPH_MPI_LAUNCH: expected auto, mpirun or srun:PLUGIN" >&2; return 2 ;;
  esac
  library=$(_sph_mpi_library)
  case "$library" in
    *"Open MPI"*) want=pmix ;;
    *"Intel(R) MPI"*) want=${I_MPI_PMI_LIBRARY:+pmi2} ;;  # srun needs Slurm's libpmi2 named for Intel MPI
    *MPICH*|*MVAPICH*) want=pmi2 ;;
    *) want="" ;;
  esac
  plugins=$(srun --mpi=list 2>&1 || true)
  if [ -n "$want" ] && grep -qE "(^|[[:space:]])$want([[:space:]]|$)" <<< "$plugins"; then
    echo "srun:$want"
  else
    echo "sph_launch: no srun plugin for ${library} (srun has: $(grep -oE 'pmix[_a-z0-9]*|pmi2|none' <<< "$plugins" \
         | sort -u | tr '\n' ' ')); starting the tasks with mpirun" >&2
    echo mpirun
  fi
}

sph_launch() {
  local n=${SLURM_NTASKS:-1}
  if [ "${1:-}" = -n ]; then n=$2; shift 2; fi
  if [ -z "${_sph_mpi_how:-}" ]; then
    _sph_mpi_how=$(_sph_mpi_choose) || return 2
    echo "sph_launch: ${_sph_mpi_how/:/ --mpi=}" >&2
  fi
  case "$_sph_mpi_how" in
    mpirun) mpirun -n "$n" "$@" ;;
    srun:*) srun --mpi="${_sph_mpi_how#srun:}" -n "$n" "$@" ;;
  esac
}
