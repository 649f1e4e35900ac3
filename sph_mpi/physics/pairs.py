"""Small pieces every pair kernel of :mod:`sph_mpi.physics` shares (inlined into each).

The pair kernels walk the half neighbour list of :class:`sph_mpi.neighbours.NeighbourList` in
two phases over its slabs of canonical positions, one slab per numba thread:

1. each slab adds its pairs' terms to the rows of the *next* slab (the only other slab its
   pairs reach);
2. each slab walks its own rows in canonical order, keeping a row's sum in registers and adding
   the pair terms to its later partners in the same slab.

Every row thus receives its terms in canonical order of the partner, on any number of ranks or
threads, so the results are bitwise identical; and a pair's distance, kernel value and shared
factors are computed once for both rows.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..kernels import shape
from ..neighbours import later_split

__all__ = ["later_split", "separation", "shape_of_pair", "add_vector"]


@njit(inline="always")
def separation(x, i, j, dim):
    """r_ij = r_i - r_j as (d0, d1, d2) (zero beyond dim) and |r_ij|^2."""
    d0 = x[i, 0] - x[j, 0]
    r2 = d0 * d0
    d1 = 0.0
    d2 = 0.0
    if dim > 1:
        d1 = x[i, 1] - x[j, 1]
        r2 += d1 * d1
    if dim > 2:
        d2 = x[i, 2] - x[j, 2]
        r2 += d2 * d2
    return d0, d1, d2, r2


@njit(inline="always")
def shape_of_pair(x, i, j, code, dim, inv_h):
    """f(|r_i - r_j| / h): the kernel's shape at a pair's distance (W_ij = sigma_d h^-d f)."""
    r2 = separation(x, i, j, dim)[3]
    return shape(code, dim, np.sqrt(r2) * inv_h)


@njit(inline="always")
def add_vector(a, j, dim, c0, c1, c2):
    """a[j] += (c0, c1, c2)[:dim]."""
    a[j, 0] += c0
    if dim > 1:
        a[j, 1] += c1
    if dim > 2:
        a[j, 2] += c2
