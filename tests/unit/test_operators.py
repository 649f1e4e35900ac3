"""The particle approximation operators on lattices (the course notes' formulas)."""

import numpy as np
import pytest
from lattice import lattice

from sph_mpi import operators as op
from sph_mpi.kernels import KERNELS, get_kernel
from sph_mpi.cells import CellGrid
from sph_mpi.neighbours import NeighbourList


def setup(name, dim, n, eta=1.3, jitter=0.0):
    x, dx = lattice(n, dim, jitter=jitter)
    k = get_kernel(name, dim)
    h = eta * dx
    nl = NeighbourList().build(CellGrid(np.zeros(dim), k.kappa * h, x, np.arange(len(x))), x, len(x),
                               radius=k.kappa * h)
    m = np.full(len(x), dx**dim)
    rho = np.ones(len(x))
    interior = np.all(np.abs(x - 0.5) < 0.5 - k.kappa * h - 1e-9, axis=1)
    return k, nl, x, m, rho, h, interior


KD = [(name, dim) for name in KERNELS for dim in (1, 2, 3)]


@pytest.mark.parametrize("name,dim", KD)
def test_corrected_gradient_and_divergence_exact_for_linear_fields(name, dim):
    """Exact at every particle (boundary rows too), on a jittered lattice."""
    k, nl, x, m, rho, h, _ = setup(name, dim, {1: 40, 2: 24, 3: 10}[dim], jitter=0.3)
    a = np.arange(1.0, dim + 1.0)
    g = op.gradient(k, nl, x, m, rho, x @ a + 2.0, h, corrected=True)
    assert np.abs(g - a).max() < 1e-10
    field = x * a  # A_c = a_c x_c: div = sum a
    div = op.divergence(k, nl, x, m, rho, field, h, corrected=True)
    assert np.abs(div - a.sum()).max() < 1e-10


@pytest.mark.parametrize("name,dim", KD)
def test_difference_and_symmetric_forms_on_linear_fields_in_the_interior(name, dim):
    """Without the correction the error is the lattice's discrete moment: a few percent at h = 1.3 dx."""
    k, nl, x, m, rho, h, inner = setup(name, dim, {1: 40, 2: 30, 3: 14}[dim])
    a = np.arange(1.0, dim + 1.0)
    for form in ("difference", "symmetric"):
        g = op.gradient(k, nl, x, m, rho, x @ a + 5.0 * (form == "difference"), h, form=form)
        assert np.abs(g[inner] - a).max() < 0.07 * a.max(), form
        d = op.divergence(k, nl, x, m, rho, x * a, h, form=form)
        assert np.abs(d[inner] - a.sum()).max() < 0.07 * a.sum(), form


@pytest.mark.parametrize("name,dim", KD)
def test_interpolation_reproduces_constants_in_the_interior(name, dim):
    k, nl, x, m, rho, h, inner = setup(name, dim, {1: 40, 2: 30, 3: 14}[dim])
    s = op.interpolate(k, nl, x, m, rho, np.full(len(x), 3.0), h)
    assert np.abs(s[inner] - 3.0).max() < 0.035


@pytest.mark.parametrize("name", list(KERNELS))
@pytest.mark.parametrize("dim", [2, 3])
def test_laplacian_and_hessian_of_quadratics_converge_as_h_shrinks(name, dim):
    """h shrinks and the neighbour count grows (SPH's convergence limit): the error falls."""
    levels = [(20, 1.3), (40, 1.6), (80, 2.0)] if dim == 2 else [(12, 1.3), (20, 1.6), (32, 2.0)]
    lap_err, hess_err = [], []
    for n, eta in levels:
        k, nl, x, m, rho, h, inner = setup(name, dim, n, eta=eta)
        w = np.arange(1.0, dim + 1.0)
        q = ((x - 0.5) ** 2 * w).sum(axis=1)
        exact = np.diag(2.0 * w)
        lap = op.laplacian(k, nl, x, m, rho, q, h)
        hess = op.hessian(k, nl, x, m, rho, q, h)
        lap_err.append(np.abs(lap[inner] - np.trace(exact)).max() / np.trace(exact))
        hess_err.append(np.abs(hess[inner] - exact).max() / exact.max())
    assert hess_err[0] > hess_err[1] > hess_err[2], hess_err
    assert lap_err[2] < lap_err[0], lap_err
    assert lap_err[0] < 0.03 and hess_err[0] < 0.13
    assert lap_err[2] < 0.002 and hess_err[2] < 0.017


@pytest.mark.parametrize("name", list(KERNELS))
def test_laplacian_and_hessian_of_quadratics_in_1d(name):
    k, nl, x, m, rho, h, inner = setup(name, 1, 60)
    q = 3.0 * (x[:, 0] - 0.5) ** 2
    assert np.abs(op.laplacian(k, nl, x, m, rho, q, h)[inner] - 6.0).max() < 0.03 * 6
    assert np.abs(op.hessian(k, nl, x, m, rho, q, h)[inner, 0, 0] - 6.0).max() < 0.03 * 6
