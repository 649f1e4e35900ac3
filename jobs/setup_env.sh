#!/usr/bin/env bash
# Build the sph-mpi environment: system Open MPI + parallel HDF5, a venv at .venv/, h5py built
# against that HDF5 with MPI, and the project installed editable.
#
# Idempotent: a stamp in .venv/ records what was installed; a second run only re-checks it
# (seconds). Every step fails loudly (set -e, and an explicit check of h5py's MPI support).
#
# On a cluster, skip the apt step (SPH_MPI_NO_APT=1), `module load` your MPI and parallel HDF5
# first, and point HDF5_DIR at the parallel HDF5 install (see README.md, "On a cluster").
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
venv="$root/.venv"
py=${PYTHON:-python3}
stamp="$venv/.sph-mpi-env"
say() { printf 'make env: %s\n' "$*"; }
die() { printf 'make env: error: %s\n' "$*" >&2; exit 1; }

# The stamp names every input of the environment, so a change to any of them redoes the install.
want=$(cat jobs/constraints.txt pyproject.toml jobs/setup_env.sh | sha256sum | cut -c1-16)

# 1. System MPI and parallel HDF5 (Debian/Ubuntu). Missing packages only; skipped on clusters.
debs="openmpi-bin libopenmpi-dev libhdf5-openmpi-dev pkg-config"
if [ "${SPH_MPI_NO_APT:-0}" != 1 ] && command -v dpkg >/dev/null 2>&1; then
  missing=""
  for d in $debs; do dpkg -s "$d" >/dev/null 2>&1 || missing="$missing $d"; done
  if [ -n "$missing" ]; then
    command -v apt-get >/dev/null || die "missing system packages:$missing (and no apt-get to install them)"
    sudo=""; [ "$(id -u)" = 0 ] || sudo="sudo"
    say "installing system packages:$missing"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends $missing
  fi
fi
command -v mpicc >/dev/null || die "mpicc not found: install Open MPI (or module load an MPI)"
command -v mpirun >/dev/null || die "mpirun not found: install Open MPI (or module load an MPI)"

if [ -z "${HDF5_DIR:-}" ]; then
  for d in /usr/lib/x86_64-linux-gnu/hdf5/openmpi /usr/lib/aarch64-linux-gnu/hdf5/openmpi /usr/lib64/openmpi; do
    [ -f "$d/include/H5pubconf.h" ] || [ -f "$d/include/hdf5.h" ] && { HDF5_DIR=$d; break; }
  done
fi
[ -n "${HDF5_DIR:-}" ] || die "no parallel HDF5 found: set HDF5_DIR to its install prefix"
export HDF5_DIR

# Numba compiles each kernel on its first use (about a minute per scheme, silent before this
# step existed): compile the bundled schemes into the cache the runs use, once per version of
# the sources and cache folder (SPH_MPI_NO_WARMUP=1 skips it, e.g. on a cluster's login node).
warm_kernels() {
  [ "${SPH_MPI_NO_WARMUP:-0}" = 1 ] && return 0
  local key mark="$venv/.sph-mpi-warm"
  key="$(find sph_mpi decomposition io -name '*.py' | LC_ALL=C sort | xargs cat | sha256sum | cut -c1-16) ${NUMBA_CACHE_DIR:-}"
  [ -f "$mark" ] && [ "$(cat "$mark")" = "$key" ] && return 0
  say "compiling the bundled schemes' kernels into numba's cache (${NUMBA_CACHE_DIR:-__pycache__}; a few minutes, once)"
  "$venv/bin/python" -m sph_mpi.warmup || die "compiling the kernels failed"
  echo "$key" > "$mark"
}

# 2. Fast path: everything is already there and was built from the same inputs.
if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ] \
   && "$venv/bin/python" -c "import h5py, mpi4py, numba, yaml, sph_mpi, vtkmodules; assert h5py.get_config().mpi" \
      2>/dev/null; then
  warm_kernels
  say "up to date ($venv)"
  exit 0
fi

# 3. The venv and the pure-wheel dependencies (pinned, so CI and users get what was tested).
[ -x "$venv/bin/python" ] || { say "creating $venv"; "$py" -m venv "$venv"; }
pip="$venv/bin/python -m pip"
$pip install -q --upgrade pip
$pip install -q -c jobs/constraints.txt "setuptools>=77" wheel packaging "cython>=3,<4" pkgconfig \
  numpy "mpi4py>=4" numba pyyaml matplotlib meshio scipy pytest vtk

# 4. h5py against the parallel HDF5. Never with build isolation: it would compile mpi4py from
#    source (that build has grown past 20 GiB here). pip's wheel cache does not know which MPI a
#    cached h5py was built for, so a cached build is accepted only if it imports with MPI.
h5mpi() { "$venv/bin/python" -c "import h5py, sys; sys.exit(0 if h5py.get_config().mpi else 1)" 2>/dev/null; }
if ! h5mpi; then
  say "building h5py against $HDF5_DIR (a few minutes)"
  CC=mpicc HDF5_MPI=ON $pip install -q -c jobs/constraints.txt --no-build-isolation --no-binary=h5py h5py \
    || die "h5py build failed"
  if ! h5mpi; then
    say "the cached h5py has no MPI: rebuilding without pip's cache"
    $pip uninstall -q -y h5py
    CC=mpicc HDF5_MPI=ON $pip install -q -c jobs/constraints.txt --no-cache-dir --no-build-isolation \
      --no-binary=h5py h5py || die "h5py build failed"
  fi
  h5mpi || die "h5py was built but has no MPI support (is $HDF5_DIR a parallel HDF5?)"
fi

# 5. The project itself, editable.
$pip install -q --no-build-isolation --no-deps -e . || die "installing sph-mpi failed"
"$venv/bin/python" -c "import sph_mpi, sph_mpi.io, sph_mpi.decomposition" || die "sph_mpi does not import"
echo "$want" > "$stamp"
warm_kernels
say "ready: $venv/bin/sph-mpi ($("$venv/bin/python" -c 'import mpi4py.MPI as M; print(M.Get_library_version().splitlines()[0].strip(chr(0)))'))"
