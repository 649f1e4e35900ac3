"""Particle shifting: its concentration gradient against brute force, and its surface behaviour."""

import numpy as np
from lattice import lattice

from sph_mpi.kernels import get_kernel
from sph_mpi.cells import CellGrid
from sph_mpi.neighbours import NeighbourList
from sph_mpi.physics.shifting import shifting_velocity


def run(x, kind, v, k, h, dx, A=2.0, R=0.2, surface=0.75, n=None):
    n = len(x) if n is None else n
    m = np.full(len(x), dx * dx)
    rho = np.ones(len(x))
    nl = NeighbourList().build(CellGrid(np.full(2, -1.0), k.support(h), x, np.arange(len(x))), x, n,
                               radius=k.support(h))
    vs = np.zeros((len(x), 2))
    acc = np.empty((len(x), 7))
    shifting_velocity(x, v, m, rho, kind, nl.half, k.code, 2, k.sigma, h, n, dx, A, R, surface, acc, vs)
    return vs, m, rho


def test_matches_the_brute_force_gradient_in_the_bulk():
    k = get_kernel("wendland_c2", 2)
    x, dx = lattice(30, 2, jitter=0.3, seed=2)
    h = 1.3 * dx
    v = np.tile([1.0, 0.5], (len(x), 1))
    kind = np.zeros(len(x), np.int8)
    vs, m, rho = run(x, kind, v, k, h, dx)
    rij = x[:, None, :] - x[None, :, :]
    r = np.linalg.norm(rij, axis=2)
    with np.errstate(invalid="ignore", divide="ignore"):
        gw = np.where(r > 0, k.dw_dr(r, h) / r, 0.0)
    ratio = k.w(r, h) / k.w(dx, h)
    grad = ((dx * dx) * (1 + 0.2 * ratio**4) * gw)[..., None] * rij
    expect = -2.0 * h * np.linalg.norm(v, axis=1)[:, None] * grad.sum(axis=1)
    inner = np.all(np.abs(x - 0.5) < 0.5 - k.support(h), axis=1)
    np.testing.assert_allclose(vs[inner], expect[inner], rtol=1e-10, atol=1e-12)
    # it points away from where the particles crowd: shifting reduces the spread of the spacing
    assert np.abs(vs[inner]).max() > 0


def test_no_shift_on_a_perfect_lattice_or_at_rest():
    k = get_kernel("wendland_c2", 2)
    x, dx = lattice(24, 2)
    kind = np.zeros(len(x), np.int8)
    vs, _, _ = run(x, kind, np.ones_like(x), k, 1.3 * dx, dx)
    inner = np.all(np.abs(x - 0.5) < 0.5 - k.support(1.3 * dx), axis=1)
    assert np.abs(vs[inner]).max() < 1e-12
    xj, _ = lattice(24, 2, jitter=0.3)
    vs, _, _ = run(xj, kind, np.zeros_like(x), k, 1.3 * dx, dx)
    assert not vs.any()  # D = A h |v| dt: nothing moves a particle at rest


def test_free_surface_particles_move_only_along_the_surface():
    k = get_kernel("wendland_c2", 2)
    x, dx = lattice(30, 2, jitter=0.2, seed=5)
    x = x[x[:, 1] < 0.5]  # a free surface at y = 0.5, fluid below
    kind = np.zeros(len(x), np.int8)
    vs, _, _ = run(x, kind, np.tile([1.0, 0.0], (len(x), 1)), k, 1.3 * dx, dx)
    top = (x[:, 1] > 0.5 - dx) & (np.abs(x[:, 0] - 0.5) < 0.3)
    below = (x[:, 1] < 0.5 - 4 * dx) & (x[:, 1] > 0.2) & (np.abs(x[:, 0] - 0.5) < 0.3)
    # near the surface the (inward) normal part is gone; in the bulk shifting acts in both directions
    assert np.abs(vs[top, 1]).mean() < 0.2 * np.abs(vs[top, 0]).mean()
    assert np.abs(vs[below, 1]).mean() > 0.3 * np.abs(vs[below, 0]).mean()
