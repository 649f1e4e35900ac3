"""Parallel HDF5 snapshots, XDMF series and restart files (imported as ``sph_mpi.io``).

Knows fields and a communicator, nothing about SPH.
"""

from .snapshot import (
    Snapshot,
    SnapshotError,
    mpi_hdf5_available,
    read_snapshot,
    slab,
    write_snapshot,
)

__all__ = ["Snapshot", "SnapshotError", "mpi_hdf5_available", "read_snapshot", "slab", "write_snapshot"]
