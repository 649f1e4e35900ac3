"""The key tree: rows sorted along the Morton curve, a balanced binary tree over that order, for
the neighbour search of a scheme whose smoothing lengths differ by orders of magnitude.

A cell grid's cells are as large as the largest radius, so where a collapsing cloud's core is
300 times denser than its envelope (h 0.0015 against 0.46 in ``boss_bodenheimer_3d``), the core's
few cells hold thousands of rows each and the search over them is quadratic: 1.4 s a step of
2.8 s at 33.5k particles. Trees are what gravity codes do here (GADGET, Phantom, SWIFT's
adaptive cells): each row gathers the rows within its own radius, skipping every node whose box
lies beyond it, so the work follows the pairs, not the cells; a pair within the larger radius of
its two rows only is handed by the row that found it to the other (:func:`half_tree_pairs`).

Canonical order (DESIGN.md section 4): the rows sorted by (Morton key, global id), the keys
quantising a cube fixed by the domain and the global radius, so it depends on positions and ids
only, never on ranks or rows. The tree is implicit: node k has children 2k + 1 and 2k + 2, and
covers a contiguous range of canonical positions, halves of its parent's; its leaves hold at
most LEAF rows. Walked depth first, left child first, it meets positions in increasing order, so
each row's partners come out in canonical order with no sort.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .cells import ROW
from .physics.morton import cells_and_keys, cube_of
from .specialise import by_dimension

LEAF = 8  # rows per leaf at most: enough to amortise a node's box test, few enough to prune well


class KeyTree:
    """Rows in canonical (Morton key, id) order and the node ranges of the balanced tree over them.

    ``rows[q]`` is the row at canonical position q and ``pos`` the inverse, as for
    :class:`sph_mpi.cells.CellGrid`; node k covers positions ``first[k]:last[k]``, and nodes from
    ``first_leaf`` on are leaves. The nodes' boxes and radii belong to a search (they change with
    the positions and the radii each step): :func:`half_tree_pairs` computes them.
    """

    def __init__(self, lo, hi, radius: float, x, ids):
        n, self.dim = x.shape
        # a cube holding the domain and every ghost image within the radius beyond its faces
        reach = float(radius)
        corner, side = cube_of(np.asarray(lo, np.float64) - reach, np.asarray(hi, np.float64) + reach)
        x3 = np.zeros((n, 3))
        x3[:, : self.dim] = x[:n]
        c3 = np.zeros(3)
        c3[: self.dim] = corner
        keys = cells_and_keys(x3, c3, side)[1]
        self.rows = np.lexsort((ids[:n], keys)).astype(ROW)
        self.pos = np.empty(n, ROW)
        self.pos[self.rows] = np.arange(n, dtype=ROW)
        depth = 0
        while -(-n // (1 << depth)) > LEAF:
            depth += 1
        self.first_leaf = (1 << depth) - 1
        self.first, self.last = _node_ranges(n, depth)

    def pairs_guess(self) -> int:
        """Room for a first search's half list: 60 partners a row in 3D, where eta 1.2 and the
        reach's margin give about 50 (it grows by a fifth when short)."""
        return {1: 4, 2: 16, 3: 60}[self.dim] * self.rows.shape[0] + 4096

    @property
    def nbytes(self) -> int:
        return self.rows.nbytes + self.pos.nbytes + self.first.nbytes + self.last.nbytes


@njit(cache=True)
def _node_ranges(n, depth):
    """first[k], last[k]: node k at level d, the i-th of its level, covers [n i / 2^d, n (i+1) / 2^d)."""
    nodes = (1 << (depth + 1)) - 1
    first = np.empty(nodes, np.int64)
    last = np.empty(nodes, np.int64)
    for d in range(depth + 1):
        for i in range(1 << d):
            k = (1 << d) - 1 + i
            first[k] = (n * i) >> d
            last[k] = (n * (i + 1)) >> d
    return first, last


@njit(cache=True)
def _node_boxes(xs, radius, flag, first, last, first_leaf):
    """Each node's bounding box, largest radius and union of flags: leaves from their rows, then
    each parent from its two children."""
    n, dim = xs.shape
    nodes = first.shape[0]
    lo = np.empty((nodes, dim))
    hi = np.empty((nodes, dim))
    rmax = np.zeros(nodes)
    fl = np.zeros(nodes, np.int8)
    for k in range(nodes - 1, -1, -1):
        if k >= first_leaf:
            for d in range(dim):
                lo[k, d] = np.inf
                hi[k, d] = -np.inf
            for p in range(first[k], last[k]):
                for d in range(dim):
                    lo[k, d] = min(lo[k, d], xs[p, d])
                    hi[k, d] = max(hi[k, d], xs[p, d])
                rmax[k] = max(rmax[k], radius[p])
                fl[k] |= flag[p]
        else:
            a, b = 2 * k + 1, 2 * k + 2
            for d in range(dim):
                lo[k, d] = min(lo[a, d], lo[b, d])
                hi[k, d] = max(hi[a, d], hi[b, d])
            rmax[k] = max(rmax[a], rmax[b])
            fl[k] = fl[a] | fl[b]
    return lo, hi, rmax, fl


@njit(inline="always")
def _gap2(lo, hi, k, a_lo, a_hi, a, dim):
    """The squared distance between node k's box and the box [a_lo[a], a_hi[a]] (a point when both
    are one row of positions), summed term by term as a pair's distance is."""
    d2 = 0.0
    for d in range(dim):
        below = lo[k, d] - a_hi[a, d]
        above = a_lo[a, d] - hi[k, d]
        e = below if below > above else above
        if e > 0.0:
            d2 += e * e
    return d2


@njit(inline="always")
def _half_tree_body(xs, dim, radius, flag, rows, first, last, first_leaf, keep, start, nbr, work):
    """The half list of rows in canonical slots (``xs``, ``radius``, ``flag`` in slot order): for
    each slot q its partners p > q with |x_q - x_p| < max(radius_q, radius_p) and
    (flag_q | flag_p) == ``keep``, as rows in canonical order, into start[0:n+1] and nbr; returns
    the number of pairs, -1 if nbr is too short, -2 if ``work`` is. ``work`` (three slots a handed
    pair, below) holds them while they are sorted: the caller keeps it from search to search, as
    it keeps nbr (first writes to fresh memory cost more than the search on a virtual machine).

    Each slot gathers only within its own radius, so the tree prunes by the query's radius alone
    (a node holding one large radius would otherwise be opened by every query it reaches). A pair
    is within the larger radius when it is within either: slot q keeps the later partners it
    gathers, and hands an earlier one p the pair when p's own radius falls short of it (p's gather
    missed it). The handed pairs arrive in increasing q, are sorted by p (a stable counting sort),
    and merge with p's own in canonical order, in place: each slot's own partners are gathered
    into nbr, and the merge walks the slots from the last, each list from its end, writing
    nowhere it has still to read. Distances are computed the same way from either
    side (the square of a negated difference is the same number), so every pair is kept once.

    The rows of one leaf share one walk of the tree: it lists the leaves within the largest of
    their radii of the leaf's box, in canonical order, and each row then tests those leaves' boxes
    against its own radius before their rows. A node is skipped when no pair of it can pass the
    flag test, or when its box's distance is at least the radius; a box distance is rounded like
    a pair's, term by term, and rounding is monotone, so it never exceeds the distance of a pair
    inside: a skip never loses a pair.
    """
    n = xs.shape[0]
    lo, hi, rmax, fl = _node_boxes(xs, radius, flag, first, last, first_leaf)
    cap = nbr.shape[0]
    own = nbr                            # each slot's later partners within its radius, as slots
    room = work.shape[0] // 3
    handed_p = work[:room]               # (p, q): the pair for slot p that only q's radius reaches
    handed_q = work[room:2 * room]
    incoming = work[2 * room:3 * room]   # the handed pairs sorted by p
    own_start = np.empty(n + 1, np.int64)
    stack = np.empty(64, np.int64)       # the depth is log2(n / LEAF): 64 levels is 2^64 rows
    near = np.empty(first.shape[0] - first_leaf, np.int64)  # the leaves a leaf's rows may reach
    m = 0
    h = 0
    own_start[0] = 0
    for g in range(first_leaf, first.shape[0] if n > 0 else 0):
        # the leaves within reach of leaf g's box, for its rows' largest radius, in canonical order
        fg = fl[g]
        rg2 = rmax[g] * rmax[g]
        count = 0
        top = 0
        stack[0] = 0
        while top >= 0:
            k = stack[top]
            top -= 1
            if (fg | fl[k]) & keep != keep:
                continue
            if _gap2(lo, hi, k, lo, hi, g, dim) >= rg2:
                continue
            if k < first_leaf:
                stack[top + 1] = 2 * k + 2  # the right child waits below the left one
                stack[top + 2] = 2 * k + 1
                top += 2
            else:
                near[count] = k
                count += 1
        for q in range(first[g], last[g]):
            fq = flag[q]
            rq2 = radius[q] * radius[q]
            for c in range(count):
                k = near[c]
                if (fq | fl[k]) != keep:
                    continue
                if _gap2(lo, hi, k, xs, xs, q, dim) >= rq2:
                    continue
                if m + (last[k] - first[k]) > cap:
                    return -1  # too small: the caller retries with more room
                if h + (last[k] - first[k]) > room:
                    return -2
                for p in range(first[k], last[k]):
                    r2 = 0.0
                    for d in range(dim):
                        dx = xs[q, d] - xs[p, d]
                        r2 += dx * dx
                    found = (r2 < rq2) & ((fq | flag[p]) == keep)
                    own[m] = p  # branch-free, as in the cells' search
                    m += found & (p > q)
                    handed_p[h] = p
                    handed_q[h] = q
                    h += found & (p < q) & (r2 >= radius[p] * radius[p])
            own_start[q + 1] = m
    if m + h > cap:
        return -1
    # the handed pairs by p, stably (each p's in increasing q)
    in_start = np.zeros(n + 1, np.int64)
    for t in range(h):
        in_start[handed_p[t] + 1] += 1
    for p in range(n):
        in_start[p + 1] += in_start[p]
    fill = in_start[:-1].copy()
    for t in range(h):
        incoming[fill[handed_p[t]]] = handed_q[t]
        fill[handed_p[t]] += 1
    # each slot's list: its own and its handed partners, merged in canonical order from the back
    start[n] = m + h
    for q in range(n - 1, -1, -1):
        a, a_first = own_start[q + 1] - 1, own_start[q]
        b, b_first = in_start[q + 1] - 1, in_start[q]
        w = a + in_start[q + 1]  # (w - a = the handed pairs still to place, from this slot and before)
        while a >= a_first or b >= b_first:
            if b < b_first or (a >= a_first and own[a] > incoming[b]):
                nbr[w] = rows[own[a]]
                a -= 1
            else:
                nbr[w] = rows[incoming[b]]
                b -= 1
            w -= 1
        start[q] = a_first + b_first
    return m + h


def _tree_variant(dim):
    @njit(cache=True)
    def half_tree_d(xs, radius, flag, rows, first, last, first_leaf, keep, start, nbr, work):
        return _half_tree_body(xs, dim, radius, flag, rows, first, last, first_leaf, keep, start, nbr, work)
    return half_tree_d


half_tree_pairs = by_dimension(_half_tree_body, _tree_variant, 1)
