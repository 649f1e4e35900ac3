"""Smoothing kernels: normalisation, symmetry, compact support, gradient against finite differences."""

import math

import numpy as np
import pytest

from sph_mpi.kernels import KERNELS, get_kernel, shape_slope, slope_over_q

ALL = [(name, dim) for name in KERNELS for dim in (1, 2, 3)]


@pytest.mark.parametrize("name,dim", ALL)
def test_normalised_to_1e6(name, dim):
    k = get_kernel(name, dim)
    h = 0.7
    r = np.linspace(0.0, k.kappa * h, 200001)
    shell = {1: 2.0, 2: 2.0 * math.pi * r, 3: 4.0 * math.pi * r**2}[dim]
    total = np.trapezoid(k.w(r, h) * shell, r)
    assert abs(total - 1.0) < 1e-6, total


@pytest.mark.parametrize("name,dim", ALL)
def test_compact_support_positive_and_decreasing(name, dim):
    k = get_kernel(name, dim)
    h = 1.3
    r = np.linspace(0.0, 1.5 * k.kappa * h, 5001)
    w = k.w(r, h)
    inside = r < k.kappa * h
    assert np.all(w[~inside] == 0.0) and np.all(k.dw_dr(r[~inside], h) == 0.0)
    assert np.all(w[inside] > 0.0)
    assert np.all(np.diff(w[inside]) <= 1e-15)  # monotone: a kernel is a smoothing, not a filter
    assert k.dw_dr(0.0, h) == 0.0  # smooth at the origin: no self-force


@pytest.mark.parametrize("name,dim", ALL)
def test_symmetric_in_rij(name, dim):
    """W depends on |r_i - r_j| only, and grad_i W_ij = -grad_j W_ij."""
    k = get_kernel(name, dim)
    rng = np.random.default_rng(1)
    h = 0.9
    xi, xj = rng.random((50, dim)), rng.random((50, dim))
    rij = np.linalg.norm(xi - xj, axis=1)
    assert np.array_equal(k.w(rij, h), k.w(np.linalg.norm(xj - xi, axis=1), h))
    gi = k.dw_dr(rij, h)[:, None] * (xi - xj) / rij[:, None]
    gj = k.dw_dr(rij, h)[:, None] * (xj - xi) / rij[:, None]
    assert np.array_equal(gi, -gj)


@pytest.mark.parametrize("name,dim", ALL)
def test_gradient_matches_finite_differences(name, dim):
    k = get_kernel(name, dim)
    h = 1.1
    r = np.linspace(0.01, k.kappa * h * 0.999, 777)
    eps = 1e-6
    fd = (k.w(r + eps, h) - k.w(r - eps, h)) / (2 * eps)
    scale = np.abs(k.dw_dr(r, h)).max()
    assert np.abs(fd - k.dw_dr(r, h)).max() < 1e-7 * scale


def test_unknown_kernel_is_a_clear_error():
    with pytest.raises(ValueError, match="unknown kernel 'gauss'"):
        get_kernel("gauss", 2)


@pytest.mark.parametrize("name,dim", ALL)
def test_slope_over_q_is_the_slope_divided_by_q(name, dim):
    """The pair loops' division-free gradient factor f'(q) / q agrees with f'(q) / q itself."""
    k = get_kernel(name, dim)
    q = np.concatenate([np.linspace(1e-3, 1.2 * k.kappa, 4001), [0.5, 1.0, 2.0, k.kappa]])
    got = np.array([slope_over_q(k.code, dim, v) for v in q])
    want = np.array([shape_slope(k.code, dim, v) / v for v in q])
    assert np.allclose(got, want, rtol=1e-13, atol=1e-15)
