"""The key tree's half list against brute force where radii span three decades, and its order."""

import numpy as np
import pytest

from sph_mpi.key_tree import LEAF, KeyTree
from sph_mpi.neighbours import NeighbourList


def _collapsed_cloud(dim, n, seed):
    """A dense core inside a sparse envelope, the radius following the spacing (a collapse's h)."""
    rng = np.random.default_rng(seed)
    r = rng.random(n) ** 3  # most rows near the centre
    direction = rng.normal(size=(n, dim))
    x = 0.5 + 0.5 * r[:, None] * direction / np.linalg.norm(direction, axis=1)[:, None]
    radius = 0.002 + 0.3 * r ** 1.5  # 0.002 at the centre, 0.3 at the edge
    return x, radius


def _half_pairs(nl, ids):
    """{(id of the listing row, id of the partner)} and a check that partners are in order."""
    out = set()
    for q in range(len(nl.order)):
        part = nl.nbr[nl.start[q]:nl.start[q + 1]]
        assert np.all(np.diff(nl.pos[part].astype(np.int64)) > 0), q  # later partners, in canonical order
        assert np.all(nl.pos[part] > q)
        i = nl.order[q]
        out.update((int(ids[i]), int(ids[j])) for j in part)
    return out


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_every_pair_within_the_larger_radius_once_with_ghosts_and_inert_rows(dim):
    n = {1: 400, 2: 1500, 3: 2500}[dim]
    x, radius = _collapsed_cloud(dim, n, dim)
    ids = np.random.default_rng(9).permutation(n).astype(np.int64)
    n_owned = int(0.7 * n)  # the rest act as ghosts
    inert = np.zeros(n, np.bool_)
    inert[::5] = True  # pairs of two inert rows are left out
    kappa = 2.0
    tree = KeyTree(np.zeros(dim), np.ones(dim), kappa * radius.max(), x, ids)
    nl = NeighbourList().build(tree, x, n_owned, h=radius / kappa, kappa=kappa, inert=inert)
    got = _half_pairs(nl, ids)
    assert len(got) == nl.pairs  # no pair twice
    d = np.sqrt(((x[:, None, :] - x[None, :, :]) ** 2).sum(axis=2))
    within = d < np.maximum(radius[:, None], radius[None, :])
    owned = np.arange(n) < n_owned
    wanted = within & (owned[:, None] | owned[None, :]) & ~(inert[:, None] & inert[None, :])
    np.fill_diagonal(wanted, False)
    i, j = np.nonzero(np.triu(wanted))
    expect = {tuple(sorted((int(ids[a]), int(ids[b])))) for a, b in zip(i, j)}
    assert {tuple(sorted(p)) for p in got} == expect
    assert nl.pairs > 10 * n // dim and radius.max() / radius.min() > 100


def test_order_and_list_are_the_same_whatever_the_row_order():
    x, radius = _collapsed_cloud(3, 2000, 4)
    ids = np.arange(2000, dtype=np.int64)
    lists = []
    for perm in (np.arange(2000), np.random.default_rng(2).permutation(2000)):
        xs, rs, idss = x[perm], radius[perm], ids[perm]
        tree = KeyTree(np.zeros(3), np.ones(3), rs.max(), xs, idss)
        nl = NeighbourList().build(tree, xs, 2000, h=rs, kappa=1.0)
        lists.append([(int(idss[nl.order[q]]), idss[nl.nbr[nl.start[q]:nl.start[q + 1]]].tolist())
                      for q in range(2000)])
    assert lists[0] == lists[1]


def test_leaves_hold_at_most_leaf_rows_and_cover_every_position_once():
    for n in (0, 1, LEAF, LEAF + 1, 1000):
        tree = KeyTree(np.zeros(2), np.ones(2), 0.1, np.random.default_rng(n).random((n, 2)), np.arange(n))
        first, last = tree.first[tree.first_leaf:], tree.last[tree.first_leaf:]
        assert np.all(last - first <= LEAF) and np.array_equal(first[1:], last[:-1])
        assert first[0] == 0 and last[-1] == n and (n == 0 or np.all(last > first))
