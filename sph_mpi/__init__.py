"""sph-mpi: distributed smoothed particle hydrodynamics (weakly compressible and gas dynamics).

Layout (DESIGN.md): physics and time stepping in ``sph_mpi``, domain decomposition in
``sph_mpi.decomposition``, parallel HDF5 output in ``sph_mpi.io``, bundled cases in
``sph_mpi.cases``. The command line is ``sph-mpi`` (:mod:`sph_mpi.cli`).
"""

__version__ = "0.1.0"
