"""Cell-linked list, the half neighbour list and its gather view against brute force, and the
canonical order."""

import numpy as np
import pytest

from sph_mpi.cells import REACH, CellGrid, cell_order
from sph_mpi.key_tree import KeyTree
from sph_mpi.neighbours import NeighbourList, brute_force_neighbours


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_same_sets_as_brute_force_with_ghost_rows(dim):
    rng = np.random.default_rng(dim)
    n, n_query = {1: 300, 2: 900, 3: 1500}[dim], {1: 200, 2: 600, 3: 1000}[dim]
    x = rng.random((n, dim)) * 2.0 - 0.3  # some rows at negative coordinates: floor, not truncation
    ids = rng.permutation(n).astype(np.int64)
    radius = 0.17
    grid = CellGrid(np.full(dim, -1.0), radius, x, ids)
    nl = NeighbourList().build(grid, x, n_query, radius=radius).full()  # rows >= n_query act as ghosts
    ref = brute_force_neighbours(x, n_query, radius)
    for i in range(n_query):
        got = nl.nbr[nl.start[i]:nl.start[i + 1]]
        assert np.array_equal(np.sort(got), ref[i]), i


def test_periodic_images_are_found_as_ghost_rows():
    """A periodic image is a ghost row at a shifted position: it is found like any other row."""
    L, radius = 1.0, 0.15
    rng = np.random.default_rng(3)
    owned = rng.random((400, 2)) * L
    shifts = [np.array([sx, sy]) for sx in (-L, 0, L) for sy in (-L, 0, L) if (sx, sy) != (0, 0)]
    images = np.concatenate([owned + s for s in shifts])
    x = np.concatenate([owned, images])
    ids = np.concatenate([np.arange(400)] * 9).astype(np.int64)
    grid = CellGrid(np.zeros(2), radius, x, ids)
    nl = NeighbourList().build(grid, x, 400, radius=radius).full()
    for i in range(400):
        got = np.sort(nl.nbr[nl.start[i]:nl.start[i + 1]])
        d = owned - owned[i]
        d -= L * np.round(d / L)  # minimum image
        expect_ids = np.flatnonzero(np.linalg.norm(d, axis=1) < radius)
        assert np.array_equal(np.sort(ids[got]), expect_ids), i


def test_order_is_canonical_whatever_the_row_order():
    """Neighbours come out in an order fixed by positions and ids alone (DESIGN section 4)."""
    rng = np.random.default_rng(7)
    x = rng.random((800, 2))
    ids = np.arange(800, dtype=np.int64)
    radius = 0.1
    perm = rng.permutation(800)
    lists = []
    for order in (np.arange(800), perm):
        xs, idss = x[order], ids[order]
        nl = NeighbourList().build(CellGrid(np.zeros(2), radius, xs, idss), xs, 800, radius=radius).full()
        by_id = {}
        for i in range(800):
            by_id[idss[i]] = idss[nl.nbr[nl.start[i]:nl.start[i + 1]]].tolist()
        lists.append(by_id)
    assert lists[0] == lists[1]


def test_variable_radius_uses_the_larger_h_of_a_pair():
    rng = np.random.default_rng(11)
    x = rng.random((500, 3))
    h = 0.03 + 0.05 * rng.random(500)
    kappa = 2.0
    grid = KeyTree(np.zeros(3), np.ones(3), kappa * h.max(), x, np.arange(500, dtype=np.int64))
    nl = NeighbourList().build(grid, x, 500, h=h, kappa=kappa).full()
    for i in range(0, 500, 7):
        r = np.linalg.norm(x - x[i], axis=1)
        expect = np.flatnonzero(r < kappa * np.maximum(h, h[i]))
        assert np.array_equal(np.sort(nl.nbr[nl.start[i]:nl.start[i + 1]]), expect)


def test_cell_order_groups_rows_by_cell_then_id():
    rng = np.random.default_rng(5)
    x = rng.random((300, 2))
    ids = rng.permutation(300).astype(np.int64)
    order = cell_order(x, ids, 300, np.zeros(2), 0.25)
    assert sorted(order.tolist()) == list(range(300))
    cells = np.floor(x[order] / 0.25).astype(int)
    key = [tuple(c) + (i,) for c, i in zip(cells, ids[order])]
    assert key == sorted(key)


def test_half_list_holds_each_needed_pair_once_in_canonical_order():
    """Each pair within reach once, in the row that comes first; none between two ghosts or two
    inert rows; a row's partners in canonical order; the gather view is its exact transpose.
    Inert rows out of every active row's reach (a band of them beyond x = 1 + radius, owned and
    ghost) are parked and get no pairs; those just within reach are binned."""
    rng = np.random.default_rng(13)
    n, n_owned, radius = 1200, 800, 0.08
    x = rng.random((n, 2))
    ids = rng.permutation(n).astype(np.int64)
    inert = rng.random(n) < 0.3
    far = inert & (rng.random(n) < 0.5)
    x[far, 0] = 1.0 + radius * rng.random(far.sum()) * 6.0  # some within reach of x < 1, most not
    grid = CellGrid(np.zeros(2), radius, x, ids, inert=inert)
    parked = grid.rows[grid.n_binned:]
    cell = np.floor(x[:, 0] / grid.cell_size)  # parked: more than REACH cells beyond every active row
    assert set(parked.tolist()) == set(np.flatnonzero(cell > cell[~inert].max() + REACH).tolist())
    assert 100 < len(parked) < far.sum()
    gap = np.linalg.norm(x[parked][:, None] - x[~inert][None, :], axis=2)
    assert gap.min() > radius  # so out of reach of every row that could pair with them
    nl = NeighbourList().build(grid, x, n_owned, radius=radius, inert=inert)
    got = set()
    for q in range(n):
        part = nl.nbr[nl.start[q]:nl.start[q + 1]]
        assert np.all(nl.pos[part] > q) and np.all(np.diff(nl.pos[part]) > 0)
        got |= {(min(nl.order[q], j), max(nl.order[q], j)) for j in part.tolist()}
    assert len(got) == nl.pairs  # no pair twice
    d = np.linalg.norm(x[:, None] - x[None, :], axis=2)
    i, j = np.nonzero(np.triu(d < radius, 1))
    keep = ((i < n_owned) | (j < n_owned)) & ~(inert[i] & inert[j])
    assert got == set(zip(i[keep].tolist(), j[keep].tolist()))
    full = nl.full()
    for r in range(n_owned):
        row = full.nbr[full.start[r]:full.start[r + 1]]
        assert np.all(np.diff(nl.pos[row]) > 0)  # canonical order, the row itself included
        near = (d[r] < radius) & ~(inert & inert[r])
        near[r] = True  # a row is always its own neighbour, inert or not
        expect = np.flatnonzero(near)
        assert np.array_equal(np.sort(row), expect), r


def test_slabs_never_let_a_pair_skip_a_slab():
    rng = np.random.default_rng(17)
    x = rng.random((3000, 2))
    grid = CellGrid(np.zeros(2), 0.05, x, np.arange(3000, dtype=np.int64))
    nl = NeighbourList().build(grid, x, 3000, radius=0.05, slabs=4)
    assert nl.bounds.tolist() == np.linspace(0, 3000, 5).astype(int).tolist()
    slab = np.searchsorted(nl.bounds, np.arange(3000), side="right") - 1
    for q in range(3000):
        part = nl.pos[nl.nbr[nl.start[q]:nl.start[q + 1]]]
        assert np.all(slab[part] - slab[q] <= 1)
    # a rank too thin for that many slabs gets fewer: here pairs span the whole of it, and only
    # two slabs (which no pair can skip) remain
    thin = NeighbourList().build(CellGrid(np.zeros(2), 2.0, x, np.arange(3000, dtype=np.int64)), x, 3000,
                                 radius=2.0, slabs=4)
    assert thin.bounds.tolist() == [0, 1500, 3000]


def test_a_reused_grid_bins_exactly_as_a_fresh_one():
    """Lending the previous grid's arrays changes nothing: same order, offsets and positions,
    for a smaller and for a larger set of rows (which outgrows the lent arrays)."""
    rng = np.random.default_rng(23)
    old = CellGrid(np.zeros(2), 0.1, rng.random((900, 2)), np.arange(900, dtype=np.int64))
    for n in (500, 2000):
        x = rng.random((n, 2)) * 1.3
        ids = rng.permutation(n).astype(np.int64)
        fresh, lent = CellGrid(np.zeros(2), 0.1, x, ids), CellGrid(np.zeros(2), 0.1, x, ids, reuse=old)
        for name in ("rows", "pos", "cell_start"):
            assert np.array_equal(getattr(fresh, name), getattr(lent, name)), name
        assert np.array_equal(lent.pos[lent.rows], np.arange(n))
        old = lent


@pytest.mark.parametrize("dim", [2, 3])
def test_a_list_kept_with_a_skin_and_pruned_holds_every_pair_a_new_search_finds(dim):
    """Verlet list: candidates searched within radius (1 + skin); after every row (ghosts
    included) has moved up to skin radius / 2, the pruned candidates are exactly the pairs of a
    new search, in the canonical order of the first search; and the list the build itself gives
    is the plain search's."""
    rng = np.random.default_rng(11 + dim)
    n, n_owned, radius, skin = {2: 1500, 3: 3000}[dim], {2: 1000, 3: 2000}[dim], 0.12, 0.1
    x = rng.random((n, dim))
    ids = rng.permutation(n).astype(np.int64)
    inert = rng.random(n) < 0.2  # walls: their pairs with each other are left out, kept or not
    grid = CellGrid(np.zeros(dim), radius * (1 + skin), x, ids, inert=inert)
    kept = NeighbourList().build(grid, x, n_owned, radius=radius, inert=inert, skin=skin)
    plain = NeighbourList().build(CellGrid(np.zeros(dim), radius, x, ids, inert=inert), x, n_owned,
                                  radius=radius, inert=inert)

    def pairs(nl):  # unordered: which row of a pair holds it follows the cells' size
        return {tuple(sorted((int(ids[nl.order[q]]), int(ids[j])))) for q in range(len(nl.order))
                for j in nl.nbr[nl.start[q]:nl.start[q + 1]]}

    assert pairs(kept) == pairs(plain) and kept.cand.shape[0] > 1.1 * kept.pairs
    step = rng.normal(size=(n, dim))
    moved = x + step / np.linalg.norm(step, axis=1)[:, None] * (0.5 * skin * radius) * rng.random((n, 1))
    kept.prune(moved, chunks=1)
    one = kept.start.copy(), kept.nbr.copy()
    for chunks in (2, 5):  # pruned by runs of positions at once (threads): the very same list
        kept.prune(moved, chunks=chunks)
        assert np.array_equal(kept.start, one[0]) and np.array_equal(kept.nbr, one[1]), chunks
    fresh = NeighbourList().build(CellGrid(np.zeros(dim), radius, moved, ids, inert=inert), moved, n_owned,
                                  radius=radius, inert=inert)
    assert pairs(kept) == pairs(fresh) and kept.pairs > 5 * n
    for q in range(len(kept.order)):  # each row's partners in the first search's canonical order
        part = kept.nbr[kept.start[q]:kept.start[q + 1]]
        assert np.all(np.diff(kept.pos[part].astype(np.int64)) > 0), q
    with pytest.raises(ValueError, match="fixed radius"):
        NeighbourList().build(grid, x, n_owned, h=np.full(n, 0.06), kappa=2.0, skin=skin)
