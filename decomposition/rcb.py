"""Recursive coordinate bisection of the global box into one box per rank.

A node holding P ranks is cut across its longest axis at the coordinate where the weight on
the lower side is floor(P / 2) / P of the node's weight; the halves recurse with floor(P / 2)
and ceil(P / 2) ranks. The cut is found from weighted histograms summed over all ranks (one
Allreduce per refinement round for all nodes of a level at once), refined three times, so no
particle data is ever gathered. Every rank ends with the same tree and so knows every box.
"""

from __future__ import annotations

import numpy as np
from mpi4py import MPI
from numba import njit

from .domain import Domain

_BINS = 256
_ROUNDS = 3


@njit(cache=True, inline="always")
def _leaf_rank(x, i, axis, cut, left, right, leaf_rank):
    """The leaf rank of x[i], walking the tree from the root (node 0): x < cut goes left."""
    node = 0
    while leaf_rank[node] < 0:
        node = left[node] if x[i, axis[node]] < cut[node] else right[node]
    return leaf_rank[node]


@njit(cache=True, inline="always")
def _in_box(x, i, lo, hi):
    """x[i] lies in the box [lo, hi) (branch-free: numba compiles the short-circuit form 2x
    slower)."""
    inside = True
    for d in range(x.shape[1]):
        inside &= (x[i, d] >= lo[d]) & (x[i, d] < hi[d])
    return inside


@njit(cache=True)
def _descend(x, axis, cut, left, right, leaf_rank, out):
    """out[i] = the leaf rank of x[i]."""
    for i in range(x.shape[0]):
        out[i] = _leaf_rank(x, i, axis, cut, left, right, leaf_rank)


@njit(cache=True)
def _descend_unless_inside(x, lo, hi, me, axis, cut, left, right, leaf_rank, out):
    """As _descend, but a row inside box [lo, hi) of leaf ``me`` is given ``me`` without the walk
    (every cut on the path to that leaf is a face of its box, or lies beyond one); returns how
    many rows are not given ``me``."""
    others = 0
    for i in range(x.shape[0]):
        if _in_box(x, i, lo, hi):
            out[i] = me
        else:
            out[i] = _leaf_rank(x, i, axis, cut, left, right, leaf_rank)
            others += out[i] != me
    return others


@njit(cache=True)
def _any_outside(x, rows, lo, hi):
    """Whether any of x[rows] lies outside the box [lo, hi)."""
    for i in rows:
        if not _in_box(x, i, lo, hi):
            return True
    return False


class RCBTree:
    """Leaf boxes (``boxes[r]`` = (lo, hi) of rank r) and a vectorised owner lookup."""

    def __init__(self, dim, axis, cut, left, right, leaf_rank, boxes):
        self.dim = dim
        self.axis, self.cut, self.left, self.right = axis, cut, left, right
        self.leaf_rank = leaf_rank
        self.boxes = boxes  # (P, 2, dim)

    @property
    def nparts(self) -> int:
        return self.boxes.shape[0]

    def owner(self, x: np.ndarray) -> np.ndarray:
        """Rank owning each position (int32): x < cut goes to the lower child."""
        out = np.empty(x.shape[0], np.int32)
        _descend(x, self.axis, self.cut, self.left, self.right, self.leaf_rank, out)
        return out

    def any_outside(self, x: np.ndarray, rows: np.ndarray, me: int) -> bool:
        """Whether any of the rows x[rows] lies outside rank ``me``'s box."""
        lo, hi = self.boxes[me]
        return bool(_any_outside(x, rows, lo, hi))

    def owner_and_leaving(self, x: np.ndarray, me: int) -> tuple[np.ndarray, int]:
        """(owner(x), how many rows rank ``me`` does not own): the test against me's own box
        first, the tree walk only for the rows outside it (a few per step)."""
        out = np.empty(x.shape[0], np.int32)
        lo, hi = self.boxes[me]
        n = _descend_unless_inside(x, lo, hi, me, self.axis, self.cut, self.left, self.right, self.leaf_rank, out)
        return out, int(n)

    @classmethod
    def single(cls, domain: Domain) -> "RCBTree":
        return cls(domain.dim, *(np.zeros(1, t) for t in (np.int64, np.float64, np.int64, np.int64)),
                   np.zeros(1, np.int64), _outer_box(domain)[None])

    @classmethod
    def build(cls, comm, domain: Domain, x: np.ndarray, weights: np.ndarray) -> "RCBTree":
        """Collective: partition the weighted positions of all ranks into ``comm.size`` boxes."""
        P, dim = comm.size, domain.dim
        if P == 1:
            return cls.single(domain)
        # Along open axes the particles' global extent bounds the cuts (boxes there reach infinity).
        lo_loc = x.min(axis=0) if len(x) else np.full(dim, np.inf)
        hi_loc = x.max(axis=0) if len(x) else np.full(dim, -np.inf)
        ext_lo = np.empty(dim)
        ext_hi = np.empty(dim)
        comm.Allreduce(lo_loc, ext_lo, op=MPI.MIN)
        comm.Allreduce(hi_loc, ext_hi, op=MPI.MAX)
        ext_lo = np.where(domain.periodic, domain.lo, np.minimum(ext_lo, domain.lo))
        ext_hi = np.where(domain.periodic, domain.hi, np.maximum(ext_hi, domain.hi))

        axis, cut, left, right, leaf = [0], [0.0], [-1], [-1], [-1]
        box_lo, box_hi = [ext_lo.copy()], [ext_hi.copy()]
        nranks, first = [P], [0]
        member = np.zeros(len(x), np.int64)  # node each local particle is in
        level = [0]
        while level:
            split = [n for n in level if nranks[n] > 1]
            for n in level:
                if nranks[n] == 1:
                    leaf[n] = first[n]
            if not split:
                break
            # For every node of the level at once: its axis, and the cut by histogram refinement.
            ax = np.array([int(np.argmax(box_hi[n] - box_lo[n])) for n in split])
            a = np.array([box_lo[n][ax[k]] for k, n in enumerate(split)])
            b = np.array([box_hi[n][ax[k]] for k, n in enumerate(split)])
            frac = np.array([(nranks[n] // 2) / nranks[n] for n in split])
            slot = np.full(len(axis), -1, np.int64)
            slot[split] = np.arange(len(split))
            mine = slot[member]  # which of the nodes being cut each local particle is in
            sel = mine >= 0
            coord = x[sel, ax[mine[sel]]] if sel.any() else np.zeros(0)
            wsel, msel = weights[sel], mine[sel]
            total = np.zeros(len(split))
            np.add.at(total, msel, wsel)
            comm.Allreduce(MPI.IN_PLACE, total, op=MPI.SUM)
            below = np.zeros(len(split))  # weight known to lie below a
            for _ in range(_ROUNDS):
                width = (b - a) / _BINS
                hist = np.zeros((len(split), _BINS))
                inside = (coord >= a[msel]) & (coord < b[msel])
                k = np.clip(((coord[inside] - a[msel[inside]]) / width[msel[inside]]).astype(np.int64), 0, _BINS - 1)
                np.add.at(hist, (msel[inside], k), wsel[inside])
                comm.Allreduce(MPI.IN_PLACE, hist, op=MPI.SUM)
                cum = below[:, None] + np.cumsum(hist, axis=1)
                target = frac * total
                kk = np.minimum((cum < target[:, None]).sum(axis=1), _BINS - 1)  # bin the target falls in
                rows = np.arange(len(split))
                below = cum[rows, kk] - hist[rows, kk]
                a, b = a + kk * width, a + (kk + 1) * width
            cuts = 0.5 * (a + b)
            new_level = []
            for k, n in enumerate(split):
                axis[n], cut[n] = int(ax[k]), float(cuts[k])
                nl, nr = nranks[n] // 2, nranks[n] - nranks[n] // 2
                for side, cnt, fst in ((0, nl, first[n]), (1, nr, first[n] + nl)):
                    lo_c, hi_c = box_lo[n].copy(), box_hi[n].copy()
                    (hi_c if side == 0 else lo_c)[ax[k]] = cuts[k]
                    axis.append(0); cut.append(0.0); left.append(-1); right.append(-1); leaf.append(-1)
                    box_lo.append(lo_c); box_hi.append(hi_c); nranks.append(cnt); first.append(fst)
                    (left if side == 0 else right)[n] = len(axis) - 1
                    new_level.append(len(axis) - 1)
            # Move local particles one level down.
            if len(x):
                for k, n in enumerate(split):
                    idx = np.flatnonzero(member == n)
                    go_left = x[idx, ax[k]] < cuts[k]
                    member[idx] = np.where(go_left, left[n], right[n])
            level = new_level
        tree_axis, tree_cut = np.array(axis, np.int64), np.array(cut)
        tree_left, tree_right, tree_leaf = np.array(left, np.int64), np.array(right, np.int64), np.array(leaf, np.int64)
        boxes = np.empty((P, 2, dim))
        outer = _outer_box(domain)
        for n in range(len(axis)):
            if tree_leaf[n] >= 0:
                lo_b, hi_b = box_lo[n].copy(), box_hi[n].copy()
                # Faces on the global extent become the domain's outer faces (infinite if open).
                on_lo, on_hi = lo_b <= ext_lo, hi_b >= ext_hi
                lo_b[on_lo], hi_b[on_hi] = outer[0][on_lo], outer[1][on_hi]
                boxes[tree_leaf[n]] = (lo_b, hi_b)
        return cls(dim, tree_axis, tree_cut, tree_left, tree_right, tree_leaf, boxes)


def _outer_box(domain: Domain) -> np.ndarray:
    """The whole space a decomposition covers: the domain along periodic axes, all of R elsewhere."""
    lo = np.where(domain.periodic, domain.lo, -np.inf)
    hi = np.where(domain.periodic, domain.hi, np.inf)
    return np.array([lo, hi])
