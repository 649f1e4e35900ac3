"""Moving rows of named arrays between ranks: migration to owners, and halo (ghost) exchange.

Both are buffer-based point-to-point messages on numpy arrays (never pickled objects): the
counts go through one Alltoall, then each pair of ranks that has something to trade posts one
Isend/Irecv per field.
"""

from __future__ import annotations

import numpy as np
from mpi4py import MPI
from mpi4py.util.dtlib import from_numpy_dtype
from numba import njit

from .domain import Domain
from .rcb import RCBTree

_TAG_MIGRATE, _TAG_HALO = 11, 12


def _mpi_type(a: np.ndarray):
    return from_numpy_dtype(a.dtype)


def _row_width(a: np.ndarray) -> int:
    return int(np.prod(a.shape[1:], dtype=np.int64))


def migrate(comm, dest: np.ndarray, arrays: dict[str, np.ndarray]) -> dict[str, np.ndarray] | None:
    """Send row i of every array to rank ``dest[i]``; returns this rank's new rows, or None when
    no row leaves or arrives here (the rows stay as they are: nothing is copied).

    Rows that stay keep their order and come first, then the received rows by source rank.
    Collective: every rank calls it with the same field names.
    """
    me, P = comm.rank, comm.size
    n = len(dest)
    stay = dest == me
    if P == 1:
        return None if stay.all() else {k: a[:n][stay] for k, a in arrays.items()}
    leave = np.flatnonzero(~stay)
    order = leave[np.argsort(dest[leave], kind="stable")]
    send_counts = np.bincount(dest[leave], minlength=P).astype(np.int64)
    recv_counts = np.empty(P, np.int64)
    comm.Alltoall(send_counts, recv_counts)
    if not leave.size and not recv_counts.any():
        return None
    send_off = np.concatenate([[0], np.cumsum(send_counts)])
    recv_off = np.concatenate([[0], np.cumsum(recv_counts)])
    n_keep = int(stay.sum())
    out = {}
    reqs = []
    packed = {}
    for k, a in arrays.items():
        a = a[:n]
        new = np.empty((n_keep + int(recv_off[-1]),) + a.shape[1:], dtype=a.dtype)
        new[:n_keep] = a[stay]
        out[k] = new
        packed[k] = np.ascontiguousarray(a[order])
        t, w = _mpi_type(a), _row_width(a)
        for r in range(P):
            if recv_counts[r]:
                buf = new[n_keep + recv_off[r]: n_keep + recv_off[r + 1]]
                reqs.append(comm.Irecv([buf, int(recv_counts[r]) * w, t], source=r, tag=_TAG_MIGRATE))
        for r in range(P):
            if send_counts[r]:
                buf = packed[k][send_off[r]:send_off[r + 1]]
                reqs.append(comm.Isend([buf, int(send_counts[r]) * w, t], dest=r, tag=_TAG_MIGRATE))
    MPI.Request.Waitall(reqs)
    return out


@njit(cache=True, inline="always")
def _inside(x, i, lo, hi, shift, c, dim):
    """x[i] + shift[c] lies strictly inside the box (lo[c], hi[c])."""
    for d in range(dim):
        y = x[i, d] + shift[c, d]
        if not (y > lo[c, d] and y < hi[c, d]):
            return False
    return True


@njit(cache=True)
def _select_ghost_rows(x, lo, hi, shift):
    """Rows whose position + shift[c] lies strictly inside (lo[c], hi[c]), for every candidate c.

    Returns (rows, candidate) ordered by candidate, then by row: one pass to count, one to fill.
    """
    n, dim = x.shape
    nc = lo.shape[0]
    counts = np.zeros(nc + 1, np.int64)
    for i in range(n):
        for c in range(nc):
            if _inside(x, i, lo, hi, shift, c, dim):
                counts[c + 1] += 1
    for c in range(nc):
        counts[c + 1] += counts[c]
    fill = counts[:-1].copy()
    rows = np.empty(counts[nc], np.int64)
    cand = np.empty(counts[nc], np.int64)
    for i in range(n):
        for c in range(nc):
            if _inside(x, i, lo, hi, shift, c, dim):
                rows[fill[c]] = i
                cand[fill[c]] = c
                fill[c] += 1
    return rows, cand


class HaloCandidates:
    """The (rank r, shift s) pairs that can bring this rank's box within ``radius`` of r's box:
    all (P x number of shifts) box tests at once. They depend on the boxes and the radius
    only, so a decomposition keeps them from plan to plan until either changes."""

    def __init__(self, tree: RCBTree, domain: Domain, me: int, radius: float):
        P, dim = tree.nparts, domain.dim
        shifts = np.vstack([np.zeros((1, dim)), domain.image_shifts()])
        if P == 1 and len(shifts) == 1:  # one rank, nothing periodic: nobody needs ghosts
            shifts = shifts[:0]
        mybox = tree.boxes[me]
        lo = np.repeat(tree.boxes[:, 0] - radius, len(shifts), axis=0)
        hi = np.repeat(tree.boxes[:, 1] + radius, len(shifts), axis=0)
        sh = np.tile(shifts, (P, 1))
        rk = np.repeat(np.arange(P), len(shifts))
        keep = ~(np.any(mybox[0] + sh >= hi, axis=1) | np.any(mybox[1] + sh <= lo, axis=1))
        keep &= ~((rk == me) & ~sh.any(axis=1))  # never to itself unshifted
        self.lo, self.hi = np.ascontiguousarray(lo[keep]), np.ascontiguousarray(hi[keep])
        self.shift, self.rank = np.ascontiguousarray(sh[keep]), rk[keep]
        self.tree, self.radius = tree, radius


class HaloPlan:
    """Who gets which of this rank's rows as ghosts, with which periodic shift.

    Built once after each migration from the owned positions, then replayed for any list of
    fields as often as needed (:meth:`exchange`). Ghost rows land after the owned rows:
    ``[n_owned, n_owned + n_ghost)``: first this rank's own periodic images, then the rows
    received from each peer in rank order.

    A row is sent to rank r (with shift s) when its shifted position lies within ``radius`` of
    r's box, in every axis. That is a superset of what r's particles can reach, so every
    neighbour within ``radius`` of an owned particle is present as an owned or ghost row.
    """

    def __init__(self, comm, tree: RCBTree, domain: Domain, x: np.ndarray, n_owned: int, radius: float,
                 candidates: "HaloCandidates | None" = None):
        self.comm = comm
        me, P, dim = comm.rank, comm.size, domain.dim
        self.n_owned = n_owned
        x = x[:n_owned]
        c = candidates if candidates is not None else HaloCandidates(tree, domain, me, radius)
        if P == 1 and not len(c.rank):  # one rank, nothing periodic: no ghosts, every step
            self._nothing_to_exchange(dim)
            return
        if len(c.rank):
            rows, cand = _select_ghost_rows(np.ascontiguousarray(x), c.lo, c.hi, c.shift)
            shift, rank = c.shift[cand], c.rank[cand]
        else:
            rows, shift, rank = np.zeros(0, np.int64), np.zeros((0, dim)), np.zeros(0, np.int64)
        self_sel = rank == me
        self.self_rows, self.self_shift = rows[self_sel], np.ascontiguousarray(shift[self_sel])
        order = np.argsort(rank[~self_sel], kind="stable")
        self.send_rows = rows[~self_sel][order]
        self.send_shift = np.ascontiguousarray(shift[~self_sel][order])
        self.send_counts = np.bincount(rank[~self_sel], minlength=P).astype(np.int64)
        self.recv_counts = np.empty(P, np.int64)
        if P > 1:
            comm.Alltoall(self.send_counts, self.recv_counts)
        else:
            self.recv_counts[:] = 0
        self.send_off = np.concatenate([[0], np.cumsum(self.send_counts)])
        self.recv_off = np.concatenate([[0], np.cumsum(self.recv_counts)]) + len(self.self_rows)
        self.n_ghost = int(len(self.self_rows) + self.recv_counts.sum())
        self.peers = [r for r in range(P) if self.send_counts[r] or self.recv_counts[r]]

    def _nothing_to_exchange(self, dim: int) -> None:
        """The plan the general construction gives without candidates on one rank, made directly
        (a dozen numpy calls on empty arrays cost more than the rest of a small case's halo)."""
        self.self_rows = self.send_rows = np.zeros(0, np.int64)
        self.self_shift = self.send_shift = np.zeros((0, dim))
        self.send_counts, self.recv_counts = np.zeros(1, np.int64), np.zeros(1, np.int64)
        self.send_off, self.recv_off = np.zeros(2, np.int64), np.zeros(2, np.int64)
        self.n_ghost = 0
        self.peers = []

    @property
    def n_sent(self) -> int:
        return int(len(self.send_rows))

    def exchange(self, arrays: dict[str, np.ndarray], shifted: str | None = None) -> None:
        """Fill the ghost rows of every array from their owners (in place).

        Each array must have room for ``n_owned + n_ghost`` rows; the one named ``shifted``
        (the positions) gets each row's periodic shift added on the way.
        """
        n0 = self.n_owned
        reqs, keep = [], []
        P = self.comm.size
        for k, a in arrays.items():
            ns = len(self.self_rows)
            if ns:
                a[n0:n0 + ns] = a[self.self_rows]
                if k == shifted:
                    a[n0:n0 + ns] += self.self_shift
            if P == 1 or not self.peers:
                continue
            t, w = _mpi_type(a), _row_width(a)
            for r in self.peers:
                c = int(self.recv_counts[r])
                if c:
                    buf = a[n0 + self.recv_off[r]: n0 + self.recv_off[r] + c]
                    reqs.append(self.comm.Irecv([buf, c * w, t], source=r, tag=_TAG_HALO))
            packed = a[self.send_rows]
            if k == shifted:
                packed += self.send_shift
            keep.append(packed)
            for r in self.peers:
                c = int(self.send_counts[r])
                if c:
                    buf = packed[self.send_off[r]:self.send_off[r + 1]]
                    reqs.append(self.comm.Isend([buf, c * w, t], dest=r, tag=_TAG_HALO))
        if reqs:
            MPI.Request.Waitall(reqs)
