"""Neighbour search: a half neighbour list in canonical order, over the cells of :mod:`sph_mpi.cells`
(one radius) or the tree of :mod:`sph_mpi.key_tree` (a radius per row).

Canonical order (DESIGN.md section 4): cells in lexicographic order of their global
coordinates, the rows inside a cell by global id (the tree: rows by Morton key, then id). It
depends on positions and ids only, never on which rank holds which particle or in which row.

The list is a *half* list: each pair within reach is stored once, in the row of whichever of
the two comes first in canonical order, and a row's partners are listed in canonical order. A
pair kernel visits the rows in canonical order and adds each pair's terms to both rows, so
every row receives its terms in canonical order of the partner -- the same order on any
number of ranks and threads, hence bitwise identical sums -- and each pair's distance, kernel
and shared factors are computed once instead of twice. :meth:`NeighbourList.full` derives the
gather view (every neighbour of a row, itself included, in the same canonical order) for the
few computations that need all of a row's neighbours at once.
"""

from __future__ import annotations

import numpy as np
from numba import get_num_threads, njit, prange

from .cells import _INT32_MAX, ROW, CellGrid
from .key_tree import KeyTree, half_tree_pairs
from .scratch import Scratch
from .specialise import by_dimension


# flag bits of a row: owned, and taking part in pair sums (not inert); a pair is kept when at
# least one of its rows is owned and at least one is not inert
_OWNED, _ACTIVE = 1, 2
_KEEP = _OWNED | _ACTIVE


@njit(inline="always")
def _distance2(xi0, xi1, xi2, x, j, dim):
    """|x_i - x[j]|^2, x_i given by its components (those beyond dim unused)."""
    d0 = xi0 - x[j, 0]
    r2 = d0 * d0
    if dim > 1:
        d1 = xi1 - x[j, 1]
        r2 += d1 * d1
    if dim > 2:
        d2 = xi2 - x[j, 2]
        r2 += d2 * d2
    return r2


@njit(inline="always")
def _half_fixed_body(xs, dim, cell_start, rows, stencil, span, flag, radius, start, nbr):
    """Fill start[0:n+1] and nbr with the half list; returns the number of pairs, or -1 if nbr is
    too short. Row slot q is the row at canonical position q."""
    r2max = radius * radius
    cap = nbr.shape[0]
    n = rows.shape[0]
    mid = stencil.shape[0] // 2  # the run holding the row's own cell
    k = 0
    start[0] = 0
    ci = 0  # the cell of slot q: slots are in cell order, so it only moves forward
    parked = cell_start[cell_start.shape[0] - 2]  # slots from here on hold parked rows
    for q in range(n):
        if q >= parked:  # inert and out of every active row's reach: no pairs
            start[q + 1] = k
            continue
        while cell_start[ci + 1] <= q:
            ci += 1
        fi = flag[q]
        xi0 = xs[q, 0]
        xi1 = xs[q, 1] if dim > 1 else 0.0
        xi2 = xs[q, 2] if dim > 2 else 0.0
        for s in range(mid, stencil.shape[0]):  # runs before the own one hold earlier rows only
            c = ci + stencil[s]
            a, b = cell_start[c], cell_start[c + span]
            if s == mid:
                a = q + 1  # the own run: the rows after this one
            if k + (b - a) > cap:
                return -1  # too small: the caller retries with more room
            for jj in range(np.uint64(a), np.uint64(b)):  # unsigned: no wraparound guard (ROW)
                r2 = _distance2(xi0, xi1, xi2, xs, jj, dim)
                j = rows[jj]
                # Branch-free: always store, advance only for a pair within reach that someone
                # needs. In a disordered flow the accept/reject pattern is random, and a branch
                # here mispredicts often.
                nbr[k] = j
                k += (r2 < r2max) & ((fi | flag[jj]) == _KEEP)
        start[q + 1] = k
    return k


def _fixed_variant(dim):
    @njit(cache=True)
    def half_fixed_d(xs, cell_start, rows, stencil, span, flag, radius, start, nbr):
        return _half_fixed_body(xs, dim, cell_start, rows, stencil, span, flag, radius, start, nbr)
    return half_fixed_d


_half_fixed = by_dimension(_half_fixed_body, _fixed_variant, 1)


@njit(inline="always")
def _prune_body(x, dim, order, cand_start, cand, radius, start, nbr, chunks):
    """The pairs of the candidate list still within ``radius`` at the positions ``x``, in the
    candidates' order, into start[0:n+1] and nbr (room for every candidate); returns their
    number. A subset of a half list in canonical order is one too, and keeps its slabs valid.

    Each of ``chunks`` runs of positions (one per thread) keeps its pairs where its candidates
    begin (a run's pairs are no more than its candidates), then the runs close up, in order, each
    moved left onto the end of the one before: the same list for any number of chunks."""
    r2max = radius * radius
    n = order.shape[0]
    chunks = max(1, min(chunks, n // 256))
    kept = np.empty(chunks, np.int64)
    for t in prange(chunks):
        q0, q1 = n * t // chunks, n * (t + 1) // chunks
        k = cand_start[q0]
        for q in range(q0, q1):
            i = order[q]
            xi0 = x[i, 0]
            xi1 = x[i, 1] if dim > 1 else 0.0
            xi2 = x[i, 2] if dim > 2 else 0.0
            for c in range(cand_start[q], cand_start[q + 1]):
                j = cand[c]
                nbr[k] = j  # branch-free, as in the search
                k += _distance2(xi0, xi1, xi2, x, j, dim) < r2max
            start[q + 1] = k
        kept[t] = k - cand_start[q0]
    start[0] = 0
    end = kept[0]
    for t in range(1, chunks):  # a left move onto the pairs before: a forward copy reads before it writes
        q0, q1 = n * t // chunks, n * (t + 1) // chunks
        shift = cand_start[q0] - end
        for k in range(end, end + kept[t]):
            nbr[k] = nbr[k + shift]
        for q in range(q0, q1):
            start[q + 1] -= shift
        end += kept[t]
    return end


def _prune_variant(dim):
    @njit(cache=True, parallel=True)
    def prune_d(x, order, cand_start, cand, radius, start, nbr, chunks):
        return _prune_body(x, dim, order, cand_start, cand, radius, start, nbr, chunks)
    return prune_d


_prune = by_dimension(_prune_body, _prune_variant, 1)

@njit(cache=True)
def _slot_flags(rows, n_owned, inert, flag):
    """The flags of the row in each canonical slot: the search reads them in slot order, like
    its copy of the positions, not through the row indirection."""
    for q in range(rows.shape[0]):
        i = rows[q]
        f = _OWNED if i < n_owned else 0
        if inert.shape[0] == 0 or not inert[i]:
            f |= _ACTIVE
        flag[q] = f


@njit(cache=True)
def _slabs_are_valid(start, nbr, pos, bounds):
    """True if every pair of a slab ends in the same or the next slab (what the two-phase
    threaded pair sums rely on)."""
    for t in range(bounds.shape[0] - 2):
        limit = bounds[t + 2]
        for q in range(bounds[t], bounds[t + 1]):
            if start[q + 1] > start[q] and pos[nbr[start[q + 1] - 1]] >= limit:
                return False
    return True


@njit(cache=True)
def _transpose(rows, start, nbr, n_owned, fstart, fnbr):
    """The gather view of the half list: for each owned row i (indexed by row), every partner
    and i itself, in canonical order: earlier partners, then i, then its own later partners."""
    n = rows.shape[0]
    fstart[:] = 0
    for q in range(n):
        i = rows[q]
        for k in range(start[q], start[q + 1]):
            j = nbr[k]
            if j < n_owned:
                fstart[j + 1] += 1
        if i < n_owned:
            fstart[i + 1] += start[q + 1] - start[q] + 1
    for i in range(n_owned):
        fstart[i + 1] += fstart[i]
    fill = fstart[:-1].copy()
    for q in range(n):  # canonical order: each row's earlier partners arrive in that order
        i = rows[q]
        if i < n_owned:
            fnbr[fill[i]] = i
            fill[i] += 1
            for k in range(start[q], start[q + 1]):
                fnbr[fill[i]] = nbr[k]
                fill[i] += 1
        for k in range(start[q], start[q + 1]):
            j = nbr[k]
            if j < n_owned:
                fnbr[fill[j]] = i
                fill[j] += 1


@njit(inline="always")
def later_split(start, nbr, pos, q, bound):
    """The first pair k of row slot q whose partner lies at canonical position >= bound (a row's
    partners are in canonical order, so those form a tail of its pairs)."""
    k = start[q + 1]
    while k > start[q] and pos[nbr[k - 1]] >= bound:
        k -= 1
    return k


class GatherList:
    """CSR neighbours of each owned row i, i itself included: ``nbr[start[i]:start[i + 1]]``."""

    def __init__(self, start, nbr):
        self.start, self.nbr = start, nbr

    @property
    def pairs(self) -> int:
        return int(self.nbr.shape[0])


class NeighbourList:
    """The half neighbour list of every local row, in canonical order.

    Row slot q holds the row at canonical position q (``order[q]``; ``pos`` is the inverse) and
    lists, in canonical order, the partners at later positions: ``nbr[start[q]:start[q + 1]]``.
    Each pair within reach appears once, so a pair kernel computes its shared terms once and
    adds them to both rows. Pairs of two ghost rows are left out (no owned row needs them), and
    so are pairs of two ``inert`` rows (wall particles, which never interact with each other).

    Pair kernels take ``half`` = (order, pos, bounds, start, nbr): ``bounds`` cuts the canonical
    positions into slabs, one per numba thread, with every pair inside one slab or between a
    slab and the next (sph_mpi.physics explains the two-phase sums this allows).

    ``radius`` is a fixed interaction radius, or ``h`` (per row) with ``kappa`` gives the pair
    radius kappa max(h_i, h_j).

    A list kept over steps (a Verlet list, ``skin`` > 0, fixed radius only): the search keeps,
    as *candidates*, every pair within radius (1 + skin), and the list is the candidates within
    the radius. While no row has moved farther than skin radius / 2 since the search, no pair
    outside the candidates can have come within the radius, so :meth:`prune` at the rows' new
    positions gives every pair a new search would give, in the canonical order of the search:
    a candidate pair costs one distance a step instead of a search over cells.

    The buffers (the largest arrays a run holds) are kept from build to build: sized to the last
    build's pairs plus a margin, grown when too short.
    """

    def __init__(self):
        self._search_start = np.zeros(1, np.int32)
        self._search_buf = np.zeros(0, ROW)
        self._start = self._search_start  # without a skin the list is the search's own
        self._buf = self._search_buf
        self._flag = np.zeros(0, np.int8)
        self._tree_work = np.zeros(0, ROW)  # the key tree's pairs handed between rows, kept like the pairs
        self.start = self._start[:1]
        self.nbr = self._buf[:0]
        self.cand_start, self.cand = self.start, self.nbr
        self.order = np.zeros(0, ROW)
        self.pos = np.zeros(0, ROW)
        self.bounds = np.zeros(2, np.int64)
        self.n_owned = 0
        self.radius = 0.0  # the pairs' reach under a kept list (what prune keeps)
        self.builds = 0  # searches over cells or the tree (the prunes between them are not counted)
        self._full = None

    def build(self, grid: CellGrid | KeyTree, x, n_owned: int, radius: float | None = None, h=None, kappa=None,
              inert=None, slabs: int = 1, scratch: Scratch | None = None, skin: float = 0.0):
        """The list of the rows of ``grid`` (positions ``x``); with ``skin`` > 0 (a fixed
        ``radius`` only) the candidates within radius (1 + skin) too, for :meth:`prune`. A fixed
        radius searches a :class:`~sph_mpi.cells.CellGrid`, per-row radii (``h``, ``kappa``) a
        :class:`~sph_mpi.key_tree.KeyTree`.

        The search reads the positions in canonical order, sequentially rather than through the
        row indirection, from a copy in slot 0 of ``scratch`` (a Scratch of its own if none is
        given): the copy lives only as long as the search, so it shares its memory with the
        stages' temporaries. The rows' flags are kept in canonical order too (a gather through
        the rows cost a tenth of the search, more on a rank whose ghost rows sit apart from its
        owned ones)."""
        if skin and h is not None:
            raise ValueError("a neighbour list kept over steps needs one fixed radius")
        if (h is None) != isinstance(grid, CellGrid):
            raise TypeError("a fixed radius searches a CellGrid, per-row radii a KeyTree")
        n = grid.rows.shape[0]
        xs = (scratch or Scratch()).rows(0, n, x.shape[1])
        np.take(x[:n], grid.rows, axis=0, out=xs)
        if self._flag.shape[0] < n:
            self._flag = np.empty(n + n // 8, np.int8)
        flag = self._flag[:n]
        _slot_flags(grid.rows, n_owned, np.zeros(0, np.bool_) if inert is None else inert[:n], flag)
        reach = None if h is not None else float(radius) * (1.0 + skin)
        start, k = self._search(grid, xs, n, flag, reach, h, kappa)
        self.cand_start, self.cand = start, self._search_buf[:k]
        self.order, self.pos, self.n_owned = grid.rows, grid.pos, n_owned
        self.radius = 0.0 if h is not None else float(radius)
        self.builds += 1
        if skin:
            self.prune(x)
        else:
            self._start, self._buf = self._search_start, self._search_buf
            self.start, self.nbr = self.cand_start, self.cand
            self._full = None
        self.bounds = self._slab_bounds(n, slabs)  # valid for the candidates, so for any prune
        return self

    def _search(self, grid, xs, n, flag, radius, h, kappa):
        """The half list of the search (cells or tree) into the search buffers: (offsets, pairs)."""
        if self._search_buf.shape[0] == 0:
            self._search_buf = np.empty(grid.pairs_guess(), ROW)
        elif self._search_buf.shape[0] > 1.3 * self.cand.shape[0] + 8192:  # shrink to the pairs and a margin
            self._search_buf = np.empty(int(1.05 * self.cand.shape[0]) + 4096, ROW)
        dim = xs.shape[1]
        if h is not None:  # each row's reach in slot order, read beside its position
            slot_radius = float(kappa) * h[grid.rows]
        while True:
            self._search_start = start = _offsets(self._search_start, n, self._search_buf.shape[0])
            if h is None:
                k = _half_fixed(xs, dim, grid.cell_start, grid.rows, grid.stencil,
                                grid.span, flag, radius, start, self._search_buf)
            else:
                if self._tree_work.shape[0] == 0:  # a first guess: a quarter of the pairs handed
                    self._tree_work = np.empty(3 * (self._search_buf.shape[0] // 4), ROW)
                k = half_tree_pairs(xs, dim, slot_radius, flag, grid.rows, grid.first, grid.last, grid.first_leaf,
                                    _KEEP, start, self._search_buf, self._tree_work)
            if k >= 0:
                # (the branch-free search stores every candidate of a stencil range before
                # deciding, so the buffer keeps room for one such range beyond the pairs)
                return start[: n + 1], k
            if k == -2:  # the tree's pairs handed between rows: three slots each, grown apart from the list
                self._tree_work = np.empty(3 * (int(1.5 * self._tree_work.shape[0] // 3) + 4096), ROW)
                continue
            self._search_buf = np.empty(int(1.2 * self._search_buf.shape[0]) + 4096, ROW)

    def prune(self, x, chunks: int | None = None) -> None:
        """The list at the positions ``x``: the candidates of the last build within its radius.
        Valid while no row has moved farther than skin radius / 2 since that build (the caller
        keeps that bound: the halo keeper's). In ``chunks`` runs of positions at once (default:
        one per numba thread); the list is the same for any number."""
        n, m = self.order.shape[0], self.cand.shape[0]
        if self._buf is self._search_buf or not m <= self._buf.shape[0] <= 1.3 * m + 8192:
            self._buf = np.empty(m + m // 16 + 4096, ROW)  # the pairs are at most the candidates
        self._start = _offsets(None if self._start is self._search_start else self._start, n, self._buf.shape[0])
        k = _prune(x, x.shape[1], self.order, self.cand_start, self.cand, self.radius, self._start, self._buf,
                   get_num_threads() if chunks is None else chunks)
        self.start, self.nbr = self._start[: n + 1], self._buf[:k]
        self._full = None

    def _slab_bounds(self, n: int, slabs: int):
        """As many slabs as asked for (threads), fewer if a rank is too thin for them."""
        while slabs > 1:
            bounds = np.linspace(0, n, slabs + 1).astype(np.int64)
            if _slabs_are_valid(self.cand_start, self.cand, self.pos, bounds):
                return bounds
            slabs //= 2
        return np.array([0, n], np.int64)

    @property
    def half(self):
        return self.order, self.pos, self.bounds, self.start, self.nbr

    @property
    def pairs(self) -> int:
        return int(self.nbr.shape[0])

    @property
    def nbytes(self) -> int:
        """Bytes held by the buffers of the search and the list, and the row flags (not the grid's order)."""
        held = self._search_buf.nbytes + self._search_start.nbytes + self._flag.nbytes + self._tree_work.nbytes
        if self._buf is not self._search_buf:
            held += self._buf.nbytes + self._start.nbytes
        return held

    def full(self) -> GatherList:
        """The gather view (built once per list, for the kernels that need every neighbour of
        a row in one place: per-particle iterations, the operators of :mod:`sph_mpi.operators`)."""
        if self._full is None:
            self._full = gather_view(self.order, self.start, self.nbr, self.n_owned)
        return self._full


def gather_view(order, start, nbr, n_owned: int) -> GatherList:
    """The gather view of a half list (``order``, ``start``, ``nbr`` as in NeighbourList) for its
    first ``n_owned`` rows: :meth:`NeighbourList.full` of the list, or of its candidates."""
    fstart = np.empty(n_owned + 1, np.int64)
    # each owned row: itself plus its partners; a pair with two owned rows counts twice
    fnbr = np.empty(n_owned + 2 * nbr.shape[0], nbr.dtype)
    _transpose(order, start, nbr, n_owned, fstart, fnbr)
    return GatherList(fstart, fnbr[: fstart[-1]])


def _offsets(buf, n: int, pairs_room: int):
    """Room for the pair offsets of n rows (``buf`` when it fits): int32 while the pair buffer's
    length fits in it (half the bytes of int64; 2^31 pairs would be some 200 million particles
    on one rank)."""
    dtype = np.int32 if pairs_room < _INT32_MAX else np.int64
    if buf is None or buf.shape[0] < n + 1 or buf.dtype != dtype:
        return np.empty(n + 1 + n // 32, dtype)
    return buf


def brute_force_neighbours(x, n_query, radius):
    """Reference neighbour sets by checking every pair (tests only): list of sorted row arrays."""
    out = []
    for i in range(n_query):
        r = np.sqrt(((x - x[i]) ** 2).sum(axis=1))
        out.append(np.flatnonzero(r < radius))
    return out
