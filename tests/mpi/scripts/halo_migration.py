"""Halo and migration on a hand-built fixture, checked against a brute-force global view.

argv: PERIODIC_X (0/1) RADIUS
Each rank starts with a random slab of a jittered lattice in [0, 1]^2 (periodic in x if asked,
open in y), partitions it, migrates, builds a halo plan and exchanges fields; every rank checks
that it holds, as owned or ghost rows, exactly the particles within RADIUS of its own.
"""

import sys

import numpy as np
from mpi4py import MPI

from sph_mpi.decomposition import Decomposition, Domain

comm = MPI.COMM_WORLD
periodic_x, radius = bool(int(sys.argv[1])), float(sys.argv[2])
domain = Domain([0.0, 0.0], [1.0, 1.0], [periodic_x, False])
N = 40
rng = np.random.default_rng(1)
g = (np.arange(N) + 0.5) / N
allx = np.stack(np.meshgrid(g, g, indexing="ij"), axis=-1).reshape(-1, 2) + (rng.random((N * N, 2)) - 0.5) * 0.02
allid = np.arange(N * N, dtype=np.int64)
# an arbitrary initial distribution: rank r starts with every P-th particle
mine = allid % comm.size == comm.rank
rows = {"x": allx[mine].copy(), "id": allid[mine], "f": 1.5 * allid[mine], "kind": (allid[mine] % 3).astype(np.int8)}


def tensor(ids):
    """A symmetric 2D tensor per row (xx, xy, yy), a function of the id: tensors travel like any field."""
    return np.stack([ids * 1.0, -0.5 * ids, ids + 0.25], axis=1)


rows["S"] = tensor(allid[mine])

dec = Decomposition(comm, domain)
dec.partition(rows["x"], np.ones(len(rows["x"])))
rows = dec.migrate(rows, "x") or rows
# every row is in its owner's box, nothing was lost or duplicated
assert np.all(dec.owners(rows["x"]) == comm.rank)
ids = np.concatenate(comm.allgather(rows["id"]))
assert np.array_equal(np.sort(ids), allid), "migration lost or duplicated particles"
assert np.array_equal(rows["f"], 1.5 * rows["id"]) and np.array_equal(rows["kind"], rows["id"] % 3)
assert np.array_equal(rows["S"], tensor(rows["id"])), "a tensor field did not follow its particles"
counts = comm.allgather(len(rows["id"]))
imbalance = max(counts) / np.mean(counts)

n = len(rows["id"])
plan = dec.halo_plan(rows["x"], n, radius)
cap = n + plan.n_ghost
state = {}
for k, a in rows.items():
    state[k] = np.zeros((cap,) + a.shape[1:], a.dtype)
    state[k][:n] = a
plan.exchange(state, shifted="x")
x, idr = state["x"], state["id"]
assert np.array_equal(state["f"][n:], 1.5 * idr[n:]), "ghost field values differ from their owners'"
assert np.array_equal(state["S"][n:], tensor(idr[n:])), "ghost tensors differ from their owners'"
# ghost positions are the owners' positions, shifted by a whole period at most
d = x[n:] - allx[idr[n:]]
assert np.allclose(d[:, 1], 0.0, atol=0) and np.all(np.isin(np.round(d[:, 0], 12), [0.0, 1.0, -1.0]))

# brute force: every particle within radius of an owned one (minimum image along periodic x)
for i in range(n):
    diff = allx - x[i]
    if periodic_x:
        diff[:, 0] -= np.round(diff[:, 0])
    want = set(allid[np.linalg.norm(diff, axis=1) < radius].tolist())
    have = set(idr[np.linalg.norm(x - x[i], axis=1) < radius].tolist())
    assert want == have, (comm.rank, i, want ^ have)

# replay the same plan for new values of a field
state["f"][:n] = -state["id"][:n]
plan.exchange({"f": state["f"]})
assert np.array_equal(state["f"][n:], -idr[n:]), "replayed exchange did not refresh the ghosts"
# a typed refresh: only the rows of kind 1 (the mark every ghost shares with its owner row)
state["f"][:n] = 7.0 * state["id"][:n]
marked = state["kind"] == 1
sub = plan.restricted(marked)
sub.exchange({"f": state["f"], "x": state["x"]}, shifted="x")
ghost = np.arange(n, cap)
assert sub.n_rows == int(marked[n:].sum())
assert np.array_equal(state["f"][ghost[marked[n:]]], 7.0 * idr[n:][marked[n:]]), "a marked ghost was not refreshed"
assert np.array_equal(state["f"][ghost[~marked[n:]]], -idr[n:][~marked[n:]]), "an unmarked ghost was changed"
d = state["x"][n:] - allx[idr[n:]]  # positions re-sent with their periodic shifts
assert np.all(np.isin(np.round(d[:, 0], 12), [0.0, 1.0, -1.0]))
# While no row has moved as far as a plan's radius, only the rows it sends can have left this
# rank's box: moving every row by up to 0.9 radius (without crossing a periodic face, which
# the driver treats as a change of rows), the owners found from those suspects are the owners.
step = rng.normal(size=(n, 2))
moved = rows["x"] + step / np.linalg.norm(step, axis=1)[:, None] * 0.9 * radius * rng.random((n, 1))
moved[:, 0] = np.clip(moved[:, 0], 1e-9, 1.0 - 1e-9) if periodic_x else moved[:, 0]
suspects = plan.rows_that_can_leave(0.9 * radius)
assert suspects is not None and len(suspects) < n and plan.rows_that_can_leave(radius) is None
left = dec.owners(moved) != comm.rank
assert np.all(np.isin(np.flatnonzero(left), suspects)), "a row the plan does not send left the box"
full = dec.migrate({"x": moved.copy(), "id": rows["id"].copy()}, "x")
short = dec.migrate({"x": moved.copy(), "id": rows["id"].copy()}, "x", suspects=suspects)
assert (full is None) == (short is None)
if full is not None:
    assert all(np.array_equal(full[k], short[k]) for k in full)
assert comm.size == 1 or comm.allreduce(int(left.sum())) > 0  # some rows crossed a box face
ok = comm.allreduce(1)
if comm.rank == 0:
    print(f"OK ranks={comm.size} imbalance={imbalance:.3f} ghosts_rank0={plan.n_ghost}")
