"""Neighbour search: a cell-linked list and a compressed neighbour list.

Cells are cubes of side ``cell_size`` = radius / ``REACH`` on a grid aligned to the *global*
domain origin, so a particle falls in the same global cell on every
rank. A rank bins its owned and ghost rows into the part of that grid they cover (plus one
empty layer around it, so the 3^d stencil never leaves the grid), with a counting sort.

Canonical order (DESIGN.md section 4): inside each cell the rows are sorted by global id, and
the stencil is walked in one fixed order. Every neighbour list therefore lists a particle's
neighbours in an order that depends on positions and ids only, never on which rank holds which
particle or in which row: sums over it are bitwise identical on any number of ranks.

The neighbour list is CSR: the neighbours of row i are ``nbr[start[i]:start[i + 1]]``; a row is
its own first-or-later neighbour (r = 0), which the density sum needs and the gradient terms skip.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .specialise import by_dimension


REACH = 2  # cells per interaction radius


class CellGrid:
    """Rows binned into global cells: ``rows[cell_start[c]:cell_start[c + 1]]`` lie in local cell c.

    ``x_sorted`` holds the positions in that order, so the neighbour search reads them
    sequentially instead of through the row indirection.
    """

    def __init__(self, origin, radius, x, ids):
        self.dim = x.shape[1]
        self.cell_size = float(radius) / REACH
        self.origin = np.ascontiguousarray(origin, dtype=np.float64)
        self.cell_of, self.cell_start, self.rows, self.shape = bin_rows(x, ids, self.origin, self.cell_size)
        self.stencil = stencil_offsets(self.shape)
        self.span = 2 * REACH + 1  # cells in each contiguous run along the last axis
        self.x_sorted = x[self.rows]


@njit(cache=True, inline="always")
def _global_cell(x, i, d, origin, inv):
    return np.int64(np.floor((x[i, d] - origin[d]) * inv))


@njit(cache=True)
def bin_rows(x, ids, origin, cell_size):
    """Counting sort of all rows into local cells, then each cell sorted by global id.

    Returns (cell_of (n,), cell_start (ncells + 1,), rows (n,), shape (dim,)). The global cell
    of a row is computed twice rather than stored (an (n, d) array the size of the positions).
    """
    n, dim = x.shape
    inv = 1.0 / cell_size
    lo = np.zeros(dim, np.int64)
    hi = np.zeros(dim, np.int64)
    for d in range(dim):
        lo[d] = _global_cell(x, 0, d, origin, inv) if n > 0 else 0
        hi[d] = lo[d]
    for i in range(n):
        for d in range(dim):
            c = _global_cell(x, i, d, origin, inv)
            if c < lo[d]:
                lo[d] = c
            if c > hi[d]:
                hi[d] = c
    shape = np.empty(dim, np.int64)
    ncells = 1
    for d in range(dim):
        shape[d] = hi[d] - lo[d] + 1 + 2 * REACH  # empty layers each side: the stencil never leaves the grid
        ncells *= shape[d]
    cell_of = np.empty(n, np.int32)  # int32: a rank holds fewer than 2^31 cells and rows
    for i in range(n):
        c = 0
        for d in range(dim):
            c = c * shape[d] + (_global_cell(x, i, d, origin, inv) - lo[d] + REACH)
        cell_of[i] = c
    start = np.zeros(ncells + 1, np.int32)  # int32 offsets: the grid covers empty space too
    for i in range(n):
        start[cell_of[i] + 1] += 1
    for c in range(ncells):
        start[c + 1] += start[c]
    fill = start[:-1].copy()
    rows = np.empty(n, np.int32)
    for i in range(n):
        c = cell_of[i]
        rows[fill[c]] = i
        fill[c] += 1
    # Insertion sort by global id inside each cell (a few to a few tens of rows each).
    for c in range(ncells):
        for k in range(start[c] + 1, start[c + 1]):
            r = rows[k]
            key = ids[r]
            m = k - 1
            while m >= start[c] and ids[rows[m]] > key:
                rows[m + 1] = rows[m]
                m -= 1
            rows[m + 1] = r
    return cell_of, start, rows, shape


@njit(cache=True)
def stencil_offsets(shape):
    """Linear offsets of the first cell of each run of 2 REACH + 1 stencil cells along the last axis.

    The (2 REACH + 1)^d cells around a cell, walked in one fixed order on every rank:
    lexicographic in the global cell offsets (o_0, ..., o_{d-1}), last axis fastest, whatever the
    local grid's shape. Along the last axis the cells of a run are adjacent in the row-major
    grid, so their rows are one contiguous range ``rows[cell_start[c]:cell_start[c + span]]``:
    the search walks (2 REACH + 1)^(d-1) ranges, in exactly that order.
    """
    dim = shape.shape[0]
    w = 2 * REACH + 1
    n = w ** (dim - 1)
    out = np.empty(n, np.int64)
    for k in range(n):
        rem = k
        off = -REACH  # the run along the last axis starts REACH cells back
        stride = shape[dim - 1]
        for d in range(dim - 2, -1, -1):
            o = rem % w - REACH
            rem //= w
            off += o * stride
            stride *= shape[d]
        out[k] = off
    return out


@njit(inline="always")
def _neighbours_fixed_body(x, xs, dim, n_query, cell_of, cell_start, rows, stencil, span, radius, start, nbr):
    """Fill start[0:n_query+1] and nbr; returns the number of pairs, or -1 if nbr is too short."""
    r2max = radius * radius
    cap = nbr.shape[0]
    k = 0
    start[0] = 0
    for i in range(n_query):
        ci = cell_of[i]
        xi0 = x[i, 0]
        xi1 = x[i, 1] if dim > 1 else 0.0
        xi2 = x[i, 2] if dim > 2 else 0.0
        for s in range(stencil.shape[0]):
            c = ci + stencil[s]
            a, b = cell_start[c], cell_start[c + span]
            if k + (b - a) > cap:
                return -1  # too small: the caller retries with more room
            for jj in range(a, b):
                d0 = xi0 - xs[jj, 0]
                r2 = d0 * d0
                if dim > 1:
                    d1 = xi1 - xs[jj, 1]
                    r2 += d1 * d1
                if dim > 2:
                    d2 = xi2 - xs[jj, 2]
                    r2 += d2 * d2
                # Branch-free: always store, advance only when within reach. In a disordered
                # flow the accept/reject pattern is random, and a branch here mispredicts often.
                nbr[k] = rows[jj]
                k += r2 < r2max
        start[i + 1] = k
    return k


@njit(inline="always")
def _neighbours_variable_body(x, xs, dim, h, kappa, n_query, cell_of, cell_start, rows, stencil, span, start, nbr):
    """As _neighbours_fixed, with the symmetric radius kappa max(h_i, h_j) of each pair."""
    cap = nbr.shape[0]
    k = 0
    start[0] = 0
    for i in range(n_query):
        ci = cell_of[i]
        hi = h[i]
        for s in range(stencil.shape[0]):
            c = ci + stencil[s]
            a, b = cell_start[c], cell_start[c + span]
            if k + (b - a) > cap:
                return -1
            for jj in range(a, b):
                j = rows[jj]
                r2 = 0.0
                for d in range(dim):
                    dx = x[i, d] - xs[jj, d]
                    r2 += dx * dx
                hij = hi if hi > h[j] else h[j]
                rad = kappa * hij
                nbr[k] = j  # branch-free, as in the fixed-radius search
                k += r2 < rad * rad
        start[i + 1] = k
    return k


def _fixed_variant(dim):
    @njit(cache=True)
    def neighbours_d(x, xs, n_query, cell_of, cell_start, rows, stencil, span, radius, start, nbr):
        return _neighbours_fixed_body(x, xs, dim, n_query, cell_of, cell_start, rows, stencil, span, radius, start,
                                      nbr)
    return neighbours_d


def _variable_variant(dim):
    @njit(cache=True)
    def neighbours_d(x, xs, h, kappa, n_query, cell_of, cell_start, rows, stencil, span, start, nbr):
        return _neighbours_variable_body(x, xs, dim, h, kappa, n_query, cell_of, cell_start, rows, stencil, span,
                                         start, nbr)
    return neighbours_d


_neighbours_fixed = by_dimension(_neighbours_fixed_body, _fixed_variant, 2)
_neighbours_variable = by_dimension(_neighbours_variable_body, _variable_variant, 2)


class NeighbourList:
    """CSR neighbours of the first ``n_query`` rows, in canonical order.

    ``radius`` is a fixed interaction radius, or ``h`` (per row) with ``kappa`` gives the pair
    radius kappa max(h_i, h_j). One search buffer is kept from build to build (it is the largest
    array a run holds): sized to the last build's pairs plus a margin, grown when too short.
    """

    def __init__(self):
        self._start = np.zeros(1, np.int64)
        self._buf = np.zeros(0, np.int32)
        self.start = self._start[:1]
        self.nbr = self._buf[:0]

    def build(self, grid: CellGrid, x, n_query: int, radius: float | None = None, h=None, kappa=None):
        if self._start.shape[0] < n_query + 1:
            self._start = np.empty(n_query + 1 + n_query // 8, np.int64)
        start = self._start[: n_query + 1]
        if self._buf.shape[0] == 0:
            self._buf = np.empty(32 * max(n_query, 1), np.int32)
        elif self._buf.shape[0] > 1.3 * self.pairs + 8192:  # shrink to the pairs plus a margin
            self._buf = np.empty(int(1.05 * self.pairs) + 4096, np.int32)
        while True:
            if h is None:
                k = _neighbours_fixed(x, grid.x_sorted, x.shape[1], n_query, grid.cell_of, grid.cell_start,
                                      grid.rows, grid.stencil, grid.span, float(radius), start, self._buf)
            else:
                k = _neighbours_variable(x, grid.x_sorted, x.shape[1], h, float(kappa), n_query, grid.cell_of,
                                         grid.cell_start, grid.rows, grid.stencil, grid.span, start, self._buf)
            if k >= 0:
                break
            self._buf = np.empty(int(1.2 * self._buf.shape[0]) + 4096, np.int32)
        # (the branch-free search stores every candidate of a stencil range before deciding, so
        # the buffer keeps room for one such range beyond the pairs)
        self.start, self.nbr = start, self._buf[:k]
        return self

    @property
    def pairs(self) -> int:
        return int(self.nbr.shape[0])


def brute_force_neighbours(x, n_query, radius):
    """Reference neighbour sets by checking every pair (tests only): list of sorted row arrays."""
    out = []
    for i in range(n_query):
        r = np.sqrt(((x - x[i]) ** 2).sum(axis=1))
        out.append(np.flatnonzero(r < radius))
    return out


@njit(cache=True)
def cell_order(x, ids, n, origin, cell_size):
    """Permutation of rows [0, n) sorting them by (cell, id) for cells of ``cell_size``: rows
    that are neighbours in space end up close in memory."""
    cell_of, start, rows, shape = bin_rows(x[:n], ids[:n], origin, cell_size)
    return rows
