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


_MPI_TYPES: dict = {}


def _mpi_type(a: np.ndarray):
    """The MPI datatype of a's elements (looked up once per dtype: exchanges ask every step)."""
    t = _MPI_TYPES.get(a.dtype)
    if t is None:
        t = _MPI_TYPES[a.dtype] = from_numpy_dtype(a.dtype)
    return t


def _row_width(a: np.ndarray) -> int:
    w = 1
    for s in a.shape[1:]:
        w *= s
    return w


class KeptArrays:
    """Arrays kept from message to message, by name: the staging of outgoing rows, one per
    field, and the halo selection's hit lists.

    Why not a fresh ``a[rows]`` per message: Open MPI's shared-memory transport pays for every
    send buffer it has not seen before (and for each one freed), several times the copy itself:
    13.8 kB of positions to the other rank took 49.5 us from a fresh array and 15.9 us packed
    into a kept one (2 ranks, this machine). A buffer only grows, by an 8th beyond the need, so
    after the first steps every exchange sends from memory MPI already knows.

    Lifetime: owned by a :class:`~sph_mpi.decomposition.Decomposition` and lent to each plan
    it builds; one exchange (or migration) at a time uses it.
    """

    def __init__(self):
        self._pool: dict[str, np.ndarray] = {}

    def array(self, name: str, rows: int, dtype, tail: tuple = ()) -> np.ndarray:
        """The kept array for ``name``, its first ``rows`` rows (contents undefined)."""
        buf = self._pool.get(name)
        if buf is None or buf.shape[0] < rows or buf.dtype != dtype or buf.shape[1:] != tail:
            buf = self._pool[name] = np.empty((rows + rows // 8 + 16,) + tail, dtype)
        return buf[:rows]

    def gather(self, name: str, a: np.ndarray, rows: np.ndarray) -> np.ndarray:
        """``a[rows]`` written into the kept buffer for ``name`` (a view of its first rows)."""
        out = self.array(name, len(rows), a.dtype, a.shape[1:])
        np.take(a, rows, axis=0, out=out, mode="clip")  # rows are in range; "raise" would copy twice
        return out


def migrate(comm, dest: np.ndarray | None, arrays: dict[str, np.ndarray],
            buffers: KeptArrays | None = None, leaving: int | None = None) -> dict[str, np.ndarray] | None:
    """Send row i of every array to rank ``dest[i]``; returns this rank's new rows, or None when
    no row leaves or arrives here (the rows stay as they are: nothing is copied).

    Rows that stay keep their order and come first, then the received rows by source rank.
    ``leaving``, when the caller knows it, is how many rows have ``dest != comm.rank`` (most
    steps none do, and then nothing is scanned); with none leaving, ``dest`` may be None.
    Collective: every rank calls it with the same field names.
    """
    me, P = comm.rank, comm.size
    if dest is None and leaving != 0:
        raise ValueError("migrate: dest may be None only when no row leaves")
    n = len(dest) if dest is not None else len(next(iter(arrays.values())))
    if leaving == 0:  # nothing to scan: only the counts go round, in case rows arrive
        stay = None
        leave = order = np.zeros(0, np.int64)
        send_counts = np.zeros(P, np.int64)
    else:
        stay = dest == me
        leave = np.flatnonzero(~stay)
        order = leave[np.argsort(dest[leave], kind="stable")]
        send_counts = np.bincount(dest[leave], minlength=P).astype(np.int64)
    if P == 1:
        return None if not leave.size else {k: a[:n][stay] for k, a in arrays.items()}
    buffers = buffers if buffers is not None else KeptArrays()
    recv_counts = np.empty(P, np.int64)
    comm.Alltoall(send_counts, recv_counts)
    if not leave.size and not recv_counts.any():
        return None
    send_off = np.concatenate([[0], np.cumsum(send_counts)])
    recv_off = np.concatenate([[0], np.cumsum(recv_counts)])
    n_keep = n - leave.size
    out = {}
    reqs = []
    packed = {}
    for k, a in arrays.items():
        a = a[:n]
        new = np.empty((n_keep + int(recv_off[-1]),) + a.shape[1:], dtype=a.dtype)
        new[:n_keep] = a if stay is None else a[stay]
        out[k] = new
        packed[k] = buffers.gather(k, a, order)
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
def _select_ghost_rows(x, lo, hi, shift, hit_row, hit_cand):
    """Rows whose position + shift[c] lies strictly inside (lo[c], hi[c]), for every candidate c.

    Returns (rows, counts, m): the m hits ordered by candidate, then by row, and each
    candidate's count. One pass over the rows records the hits in hit_row/hit_cand; a
    counting sort over the hits orders them. When there are more hits than hit_row holds,
    only m is meaningful: the caller retries with m rows of room.
    """
    n, dim = x.shape
    nc = lo.shape[0]
    cap = hit_row.shape[0]
    counts = np.zeros(nc, np.int64)
    m = 0
    for i in range(n):
        for c in range(nc):
            if _inside(x, i, lo, hi, shift, c, dim):
                if m < cap:
                    hit_row[m] = i
                    hit_cand[m] = c
                m += 1
                counts[c] += 1
    rows = np.empty(m if m <= cap else 0, np.int64)
    if m > cap:
        return rows, counts, m
    fill = np.empty(nc, np.int64)
    acc = 0
    for c in range(nc):
        fill[c] = acc
        acc += counts[c]
    for k in range(m):
        c = hit_cand[k]
        rows[fill[c]] = hit_row[k]
        fill[c] += 1
    return rows, counts, m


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
        # this rank's own periodic images first, then the peers in rank order: the order the
        # ghost rows take, so the plan's self and send rows are two contiguous pieces
        keep = np.flatnonzero(keep)
        keep = keep[np.argsort(rk[keep] != me, kind="stable")]
        self.lo, self.hi = np.ascontiguousarray(lo[keep]), np.ascontiguousarray(hi[keep])
        self.shift, self.rank = np.ascontiguousarray(sh[keep]), rk[keep]
        self.n_self = int(np.count_nonzero(self.rank == me))
        self.shifted = bool(self.shift.any())  # some candidate is a periodic image
        self.tree, self.radius = tree, radius


class HaloPlan:
    """Who gets which of this rank's rows as ghosts, with which periodic shift.

    Built from the owned positions, then replayed for any list of fields as often as needed
    (:meth:`exchange`), for as long as the same rows stay put well enough: a caller that plans
    with a radius wider than it needs may keep the plan, over several steps, until some row
    may have moved that margin (:meth:`rows_that_can_leave` serves its migration meanwhile).
    Ghost rows land after the owned rows:
    ``[n_owned, n_owned + n_ghost)``: first this rank's own periodic images, then the rows
    received from each peer in rank order.

    A row is sent to rank r (with shift s) when its shifted position lies within ``radius`` of
    r's box, in every axis. That is a superset of what r's particles can reach, so every
    neighbour within ``radius`` of an owned particle is present as an owned or ghost row.
    """

    def __init__(self, comm, tree: RCBTree, domain: Domain, x: np.ndarray, n_owned: int, radius: float,
                 candidates: "HaloCandidates | None" = None, buffers: KeptArrays | None = None):
        self.comm = comm
        self.radius = radius
        self.buffers = buffers if buffers is not None else KeptArrays()
        me, P, dim = comm.rank, comm.size, domain.dim
        self.n_owned = n_owned
        x = x[:n_owned]
        c = candidates if candidates is not None else HaloCandidates(tree, domain, me, radius)
        if P == 1 and not len(c.rank):  # one rank, nothing periodic: no ghosts, every step
            self._nothing_to_exchange(dim)
            return
        if len(c.rank):
            rows, counts = self._select(x, c)
        else:
            rows, counts = np.zeros(0, np.int64), np.zeros(0, np.int64)
        cut = int(counts[:c.n_self].sum())
        self.self_rows, self.send_rows = rows[:cut], rows[cut:]
        if c.shifted:
            shift = np.repeat(c.shift, counts, axis=0)
            self.self_shift, self.send_shift = shift[:cut], shift[cut:]
        else:  # no periodic image among the candidates: positions travel as they are
            self.self_shift, self.send_shift = np.zeros((0, dim)), None
        self.send_counts = np.zeros(P, np.int64)
        np.add.at(self.send_counts, c.rank[c.n_self:], counts[c.n_self:])
        self.recv_counts = np.empty(P, np.int64)
        if P > 1:
            comm.Alltoall(self.send_counts, self.recv_counts)
        else:
            self.recv_counts[:] = 0
        self.n_ghost = int(len(self.self_rows) + self.recv_counts.sum())
        self._messages(n_owned + len(self.self_rows))

    def _select(self, x: np.ndarray, c: HaloCandidates):
        """(rows, per-candidate counts) of the rows each candidate needs; the hit buffers are
        kept by the lender and sized for a boundary layer, grown when a plan needs more."""
        room = len(x) // 16 + 1024
        while True:
            hit_row = self.buffers.array("halo hit rows", room, np.int64)
            hit_cand = self.buffers.array("halo hit candidates", room, np.int32)
            rows, counts, m = _select_ghost_rows(np.ascontiguousarray(x), c.lo, c.hi, c.shift, hit_row, hit_cand)
            if m <= len(hit_row):
                return rows, counts
            room = m

    def _messages(self, first_ghost: int) -> None:
        """Each peer's receive range (ghost rows) and send range (of the packed rows), as Python
        ints: an exchange replays them for every field with no numpy arithmetic of its own."""
        send_end = np.cumsum(self.send_counts).tolist()
        recv_end = (first_ghost + np.cumsum(self.recv_counts)).tolist()
        send, recv = self.send_counts.tolist(), self.recv_counts.tolist()
        self._recv = [(r, recv_end[r] - recv[r], recv_end[r]) for r in range(len(recv)) if recv[r]]
        self._send = [(r, send_end[r] - send[r], send_end[r]) for r in range(len(send)) if send[r]]
        self.peers = sorted({r for r, _, _ in self._recv} | {r for r, _, _ in self._send})

    def _nothing_to_exchange(self, dim: int) -> None:
        """The plan the general construction gives without candidates on one rank, made directly
        (a dozen numpy calls on empty arrays cost more than the rest of a small case's halo)."""
        self.self_rows = self.send_rows = np.zeros(0, np.int64)
        self.self_shift = self.send_shift = np.zeros((0, dim))
        self.send_counts, self.recv_counts = np.zeros(1, np.int64), np.zeros(1, np.int64)
        self.n_ghost = 0
        self._recv, self._send, self.peers = [], [], []

    def rows_that_can_leave(self, moved: float) -> np.ndarray | None:
        """The rows that can have left this rank's box once no row has moved farther than
        ``moved`` since the plan: the rows sent to peers, when ``moved`` is short of the plan's
        radius (every other row lay at least that far from every peer's box along some axis,
        and the boxes tile space); None (any row) otherwise. The rows, the boxes and the
        periodic wraps must be those of the plan."""
        return self.send_rows if moved < self.radius else None

    @property
    def n_sent(self) -> int:
        return int(len(self.send_rows))

    def exchange(self, arrays: dict[str, np.ndarray], shifted: str | None = None) -> None:
        """Fill the ghost rows of every array from their owners (in place).

        Each array must have room for ``n_owned + n_ghost`` rows; the one named ``shifted``
        (the positions) gets each row's periodic shift added on the way.
        """
        n0, ns = self.n_owned, len(self.self_rows)
        reqs = []
        comm = self.comm
        for k, a in arrays.items():
            if ns:
                a[n0:n0 + ns] = a[self.self_rows]
                if k == shifted:
                    a[n0:n0 + ns] += self.self_shift
            if not self.peers:
                continue
            t, w = _mpi_type(a), _row_width(a)
            for r, lo, hi in self._recv:
                reqs.append(comm.Irecv([a[lo:hi], (hi - lo) * w, t], source=r, tag=_TAG_HALO))
            packed = self.buffers.gather(k, a, self.send_rows)
            if k == shifted and self.send_shift is not None:
                packed += self.send_shift
            for r, lo, hi in self._send:
                reqs.append(comm.Isend([packed[lo:hi], (hi - lo) * w, t], dest=r, tag=_TAG_HALO))
        if reqs:
            MPI.Request.Waitall(reqs)

    def restricted(self, rows: np.ndarray) -> "RestrictedExchange":
        """The same plan for a subset of rows only: ``rows`` marks, over owned and ghost rows
        alike, the rows to refresh (a property each ghost shares with its owner row, such as a
        particle's kind). Build it once per plan and replay it like the plan."""
        return RestrictedExchange(self, rows)


class RestrictedExchange:
    """A halo plan replayed for the marked rows only: fewer bytes when a stage changed some rows
    (its ghosts elsewhere keep their values, current already).

    Sender and receiver agree on every message without talking: each ghost row carries the mark
    of the row it copies, so of the rows a plan sends to a peer, the marked ones are exactly the
    marked ghost rows that peer receives from this rank, in the same order.
    """

    def __init__(self, plan: HaloPlan, rows: np.ndarray):
        self.plan = plan
        n0 = plan.n_owned
        keep_self = np.flatnonzero(rows[n0:n0 + len(plan.self_rows)])  # the images' own marks
        self.self_rows, self.self_slots = plan.self_rows[keep_self], n0 + keep_self
        self.self_shift = plan.self_shift[keep_self] if len(plan.self_shift) else plan.self_shift
        self._send, self._recv = [], []
        send_keep = rows[plan.send_rows] if len(plan.send_rows) else np.zeros(0, bool)
        parts, at = [], 0
        for r, lo, hi in plan._send:  # each peer's marked rows, packed one peer after the other
            sel = lo + np.flatnonzero(send_keep[lo:hi])
            self._send.append((r, at, at + len(sel)))
            parts.append(sel)
            at += len(sel)
        picked = np.concatenate(parts) if parts else np.zeros(0, np.int64)
        self.send_rows = plan.send_rows[picked]
        self.send_shift = plan.send_shift[picked] if plan.send_shift is not None else None
        for r, lo, hi in plan._recv:  # the marked ghost rows each peer fills, in its order
            self._recv.append((r, lo + np.flatnonzero(rows[lo:hi])))
        self.recv_slots = np.concatenate([s for _, s in self._recv]) if self._recv else np.zeros(0, np.int64)

    @property
    def n_rows(self) -> int:
        """Ghost rows this exchange refreshes."""
        return int(len(self.self_slots) + len(self.recv_slots))

    def exchange(self, arrays: dict[str, np.ndarray], shifted: str | None = None) -> None:
        """Fill the marked ghost rows of every array from their owners (in place)."""
        plan, comm = self.plan, self.plan.comm
        reqs, landing = [], []
        for k, a in arrays.items():
            if len(self.self_rows):
                a[self.self_slots] = a[self.self_rows]
                if k == shifted:
                    a[self.self_slots] += self.self_shift
            if not plan.peers:
                continue
            t, w = _mpi_type(a), _row_width(a)
            inbox = plan.buffers.array(f"restricted in {k}", len(self.recv_slots), a.dtype, a.shape[1:])
            at = 0
            for r, slots in self._recv:
                if len(slots):
                    reqs.append(comm.Irecv([inbox[at:at + len(slots)], len(slots) * w, t], source=r, tag=_TAG_HALO))
                at += len(slots)
            packed = plan.buffers.gather(f"restricted out {k}", a, self.send_rows)
            if k == shifted and self.send_shift is not None:
                packed += self.send_shift
            for r, lo, hi in self._send:
                if hi > lo:
                    reqs.append(comm.Isend([packed[lo:hi], (hi - lo) * w, t], dest=r, tag=_TAG_HALO))
            landing.append((a, inbox))
        if reqs:
            MPI.Request.Waitall(reqs)
        for a, inbox in landing:
            a[self.recv_slots] = inbox