"""The cell grid: particles binned into cubes aligned to the global domain origin.

Cells are cubes of side ``cell_size`` = radius / ``REACH`` on a grid aligned to the *global*
domain origin, so a particle falls in the same global cell on every rank. A rank bins its
owned and ghost rows into the part of that grid they cover (plus REACH empty layers around
it, so the stencil never leaves the grid), with a counting sort. Inert rows (walls) more
than REACH cells (the radius) beyond the cells of all active rows can pair with nobody: they
are *parked* in one last cell that no stencil reaches, so a tank's walls around empty air add
neither cells to the grid nor candidates to the search.

Inside a cell the rows are sorted by global id: with the cells' lexicographic order this is
the canonical order of :mod:`sph_mpi.neighbours`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

REACH = 2  # cells per interaction radius
# Row indices (the grid's order, the list's partners) are unsigned: numba guards every array
# access by a signed index against negative values (Python's wraparound), and an unsigned
# index skips that guard on each gather of a partner's fields: about a fifth off a pair loop.
ROW = np.uint32
_INT32_MAX = int(np.iinfo(np.int32).max)


class CellGrid:
    """Rows binned into global cells: ``rows[cell_start[c]:cell_start[c + 1]]`` lie in local cell c.

    That order is the canonical one: cells in lexicographic order of their global coordinates,
    rows inside a cell by global id; ``pos`` maps a row to its canonical position.

    ``reuse``, the grid of the previous step, lends its arrays (grown with a margin when too
    short): binning every step then allocates nothing, and the heap holds no freed copies.
    """

    def __init__(self, origin, radius, x, ids, reuse: "CellGrid | None" = None, inert=None):
        n, self.dim = x.shape
        self.cell_size = float(radius) / REACH
        self.origin = np.ascontiguousarray(origin, dtype=np.float64)
        # Inert rows more than REACH cells (the radius) beyond every active row's cell are parked.
        inert = np.zeros(0, np.bool_) if inert is None else inert[:n]
        lo, self.shape = _cell_range(x, self.origin, self.cell_size, inert, REACH if inert.shape[0] else 0)
        ncells = math.prod(int(c) for c in self.shape)
        old = reuse._buffers if reuse is not None else {}
        self._buffers = {name: _lend(old.get(name), rows, dtype, tail)
                         for name, rows, dtype, tail in (("rows", n, ROW, ()), ("pos", n, ROW, ()),
                                                         ("start", ncells + 2, np.int32, ()))}
        b = self._buffers
        # cell_start[ncells] is the start of the parking cell: the rows binned come before it
        self.rows, self.pos, self.cell_start = b["rows"][:n], b["pos"][:n], b["start"][: ncells + 2]
        _bin(x, ids, self.origin, self.cell_size, lo, self.shape, self.cell_start, self.rows, self.pos)
        _invert(self.rows, self.pos)
        self.n_binned = int(self.cell_start[ncells])
        self.stencil = stencil_offsets(self.shape)
        self.span = 2 * REACH + 1  # cells in each contiguous run along the last axis

    def pairs_guess(self) -> int:
        """Room for a first search's pairs: half the rows per occupied cell times the cells of a
        ball of REACH cells, and a quarter more (it grows by a fifth when short)."""
        n = self.rows.shape[0]
        occupied = max(int(np.count_nonzero(np.diff(self.cell_start))), 1)
        ball = {1: 2.0 * REACH, 2: np.pi * REACH**2, 3: 4.0 / 3.0 * np.pi * REACH**3}[self.dim]
        return int(1.25 * 0.5 * n / occupied * ball * n) + 4096

    @property
    def nbytes(self) -> int:
        """Bytes held by the grid's arrays (lent on to the next grid)."""
        return sum(b.nbytes for b in self._buffers.values())


def _lend(buf, rows, dtype, tail):
    """``buf`` if it holds ``rows`` rows, else a new array with a 32nd more (rows drift by a
    few per step; a rank that grows more than that reallocates once in a while)."""
    if buf is None or buf.shape[0] < rows:
        return np.empty((rows + rows // 32 + 16,) + tail, dtype)
    return buf


@njit(cache=True, inline="always")
def _global_cell(x, i, d, origin, inv):
    return np.int64(np.floor((x[i, d] - origin[d]) * inv))


@njit(cache=True)
def _cell_range(x, origin, cell_size, inert, margin):
    """The lowest global cell a row may be binned in and the local grid's shape.

    The binnable cells are those of the active (not inert) rows, and ``margin`` cells beyond
    them; the grid adds REACH empty layers each side (the stencil never leaves the grid). With
    no row inert, every row is active and nothing is parked.
    """
    n, dim = x.shape
    inv = 1.0 / cell_size
    lo = np.zeros(dim, np.int64)
    hi = np.full(dim, -1, np.int64)  # an empty range when no row is active: every row is parked
    first = True
    for i in range(n):
        if inert.shape[0] and inert[i]:
            continue
        for d in range(dim):
            c = _global_cell(x, i, d, origin, inv)
            if first or c < lo[d]:
                lo[d] = c
            if first or c > hi[d]:
                hi[d] = c
        first = False
    shape = np.empty(dim, np.int64)
    for d in range(dim):
        if not first:
            lo[d] -= margin
            hi[d] += margin
        shape[d] = hi[d] - lo[d] + 1 + 2 * REACH
    return lo, shape


@njit(cache=True)
def _bin(x, ids, origin, cell_size, lo, shape, start, rows, cell_of):
    """Counting sort of all rows into local cells, then each cell sorted by global id.

    A row outside the binnable cells (REACH of them inside each face of the grid) goes to the
    parking cell, number ncells, after every real cell, in row order. Fills start (ncells + 2,)
    (int32: a rank holds fewer than 2^31 cells and rows) and rows (n,); ``cell_of`` (n,) is
    scratch for each row's cell (the grid lends its ``pos`` array, which is filled only
    afterwards).
    """
    n, dim = x.shape
    inv = 1.0 / cell_size
    parking = start.shape[0] - 2
    for i in range(n):
        c = 0
        binned = True
        for d in range(dim):
            g = _global_cell(x, i, d, origin, inv) - lo[d] + REACH
            binned &= (g >= REACH) & (g < shape[d] - REACH)
            c = c * shape[d] + g
        cell_of[i] = c if binned else parking
    start[:] = 0
    for i in range(n):
        start[cell_of[i]] += 1
    for c in range(1, parking + 1):  # start[c]: the end of cell c ...
        start[c] += start[c - 1]
    start[parking + 1] = n
    for i in range(n - 1, -1, -1):  # ... and, once its rows are placed from the back, its start
        c = cell_of[i]
        start[c] -= 1
        rows[start[c]] = i
    # Insertion sort by global id inside each cell (a few to a few tens of rows each), walking
    # the rows rather than the cells: most cells of a rank's box can be empty (the air over a
    # tank), and a walk over them would cost more than the sort. Parked rows pair with nobody
    # and stay in row order.
    for k in range(1, start[parking]):
        r = rows[k]
        first = start[cell_of[r]]
        key = ids[r]
        m = k - 1
        while m >= first and ids[rows[m]] > key:
            rows[m + 1] = rows[m]
            m -= 1
        rows[m + 1] = r


@njit(cache=True)
def _invert(rows, pos):
    for q in range(rows.shape[0]):
        pos[rows[q]] = q


def bin_rows(x, ids, origin, cell_size):
    """(cell_start, rows, shape) of the rows binned into cells of ``cell_size``."""
    lo, shape = _cell_range(x, origin, cell_size, np.zeros(0, np.bool_), 0)
    start, rows = np.empty(int(np.prod(shape)) + 2, np.int32), np.empty(x.shape[0], ROW)
    _bin(x, ids, origin, cell_size, lo, shape, start, rows, np.empty(x.shape[0], ROW))
    return start[:-1], rows, shape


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


def cell_order(x, ids, n, origin, cell_size):
    """Permutation of rows [0, n) sorting them by (cell, id) for cells of ``cell_size``: rows
    that are neighbours in space end up close in memory."""
    return bin_rows(x[:n], ids[:n], np.ascontiguousarray(origin, dtype=np.float64), float(cell_size))[1]
