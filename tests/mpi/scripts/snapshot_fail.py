"""A rank that fails during a snapshot write must not leave a file under the final name.

argv: DIR HOW
  dtype   rank 1 offers a field with another dtype (caught before any collective call)
  whole   rank 1 offers a whole dataset of another shape: the ranks are not one replica
  raise   the last rank raises inside the collective write, after the file is open (as a full
          disk does; on one rank too)
"""

import sys

import numpy as np
from mpi4py import MPI

import sph_mpi.io.snapshot as snap
from sph_mpi.errors import install_mpi_excepthook

install_mpi_excepthook()
comm = MPI.COMM_WORLD
d, how = sys.argv[1], sys.argv[2]
n = 4
fields = {"id": np.arange(n, dtype=np.int64), "density": np.ones(n)}
if how == "dtype" and comm.rank == 1:
    fields["density"] = np.ones(n, dtype=np.float32)
if how == "raise" and comm.rank == comm.size - 1:
    real = snap._rows_io

    def failing(*a, **k):
        raise RuntimeError("injected failure in the middle of a write")

    snap._rows_io = failing
whole = {"mesh": {"position": np.zeros((3 if how == "whole" and comm.rank == 1 else 2, 1))}}
snap.write_snapshot(comm, f"{d}/snap.h5", fields, step=0, time=0.0, dim=1, whole=whole)
