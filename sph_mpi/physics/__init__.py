"""SPH physics: each module holds numba kernels over arrays (never over objects, never MPI)."""
