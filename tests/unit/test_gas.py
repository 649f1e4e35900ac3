"""Gas dynamics: the exact Riemann solver, the h solve, and conservation by the pair sums."""

import numpy as np
import pytest
from lattice import lattice

from sph_mpi.kernels import get_kernel
from sph_mpi.key_tree import KeyTree
from sph_mpi.neighbours import NeighbourList
from sph_mpi.physics import gas
from sph_mpi.reference.riemann import riemann, star_state


def test_riemann_solver_reproduces_sods_star_state_and_waves():
    """Toro (2009) table 4.2, and the wave positions of shared/reference at t = 0.2."""
    p, u = star_state((1.0, 0.0, 1.0), (0.125, 0.0, 0.1), 1.4)
    assert abs(p - 0.30313) < 1e-5 and abs(u - 0.92745) < 1e-5
    x = np.array([0.2634 - 1e-3, 0.2634 + 1e-3, 0.4859 + 1e-3, 0.6855 - 1e-3, 0.6855 + 1e-3, 0.8504 - 1e-3,
                  0.8504 + 1e-3])
    rho, v, pr = riemann(x, 0.2, (1.0, 0.0, 1.0), (0.125, 0.0, 0.1), 1.4, 0.5)
    assert rho[0] == 1.0 and rho[1] < 1.0                       # rarefaction head at 0.2634
    assert abs(rho[2] - 0.42632) < 1e-5 and abs(rho[3] - 0.42632) < 1e-5  # past the tail at 0.4859
    assert abs(rho[4] - 0.26557) < 1e-5 and abs(rho[5] - 0.26557) < 1e-5  # contact at 0.6855
    assert rho[6] == 0.125 and pr[6] == 0.1 and v[6] == 0.0     # shock at 0.8504


def _cloud(dim, n, jitter, seed=0):
    x, dx = lattice(n, dim, jitter=jitter, seed=seed)
    return x, dx


def _neighbours(x, h, kernel, reach=1.2, n=None):
    grid = KeyTree(np.full(x.shape[1], -1.0), np.full(x.shape[1], 2.0), kernel.kappa * reach * h.max(), x,
                   np.arange(len(x)))
    return NeighbourList().build(grid, x, len(x) if n is None else n, h=reach * h, kappa=kernel.kappa)


@pytest.mark.parametrize("dim,n", [(1, 200), (2, 30), (3, 12)])
def test_h_solve_on_a_lattice_gives_eta_dx_and_the_density(dim, n):
    x, dx = _cloud(dim, n, 0.0)
    k, eta = get_kernel("cubic_spline", dim), 1.2
    m = np.full(len(x), dx**dim)
    h = np.full(len(x), 1.05 * eta * dx)   # start off the answer
    nl = _neighbours(x, h, k)
    out = {f: np.zeros(len(x)) for f in ("rho", "omega", "divv", "curlv")}
    flag = np.zeros(len(x), np.int8)
    gas.density_and_h(x, np.zeros_like(x), m, h, np.zeros(len(x), np.int8), nl.full().start, nl.full().nbr, k.code, dim,
                      k.sigma, len(x), eta, 1.2 * h, 1e-10, 50, out["rho"], out["omega"], out["divv"],
                      out["curlv"], flag)
    inner = np.all(np.abs(x - 0.5) < 0.5 - 3 * eta * dx, axis=1)
    # at the lattice's free edges h wants to outgrow the list's reach (the driver widens it)
    assert not flag[inner].any() and not (flag == 2).any()
    # the h that reproduces rho = m (eta / h)^d: the lattice's density to the kernel's accuracy
    assert np.allclose(out["rho"][inner], m[0] * (eta / h[inner]) ** dim, rtol=1e-8)
    assert np.abs(out["rho"][inner] - 1.0).max() < 0.01 and np.abs(h[inner] / (eta * dx) - 1).max() < 0.01
    assert np.abs(out["omega"][inner] - 1.0).max() < 0.05


def test_pair_sums_conserve_momentum_and_energy_to_round_off():
    """sum m a = 0 and sum m (v . a + du/dt) = 0 exactly for the pair sums (no external force)."""
    rng = np.random.default_rng(4)
    x, dx = _cloud(2, 24, 0.4, seed=4)
    n = len(x)
    k = get_kernel("cubic_spline", 2)
    m = 1.0 + 0.2 * rng.random(n)
    h = 1.2 * dx * (1.0 + 0.3 * rng.random(n))     # unequal smoothing lengths: the grad-h terms matter
    rho = 1.0 + 0.3 * rng.random(n)
    p = 1.0 + rng.random(n)
    cs = np.sqrt(1.4 * p / rho)
    omega = 0.9 + 0.2 * rng.random(n)
    u = p / (0.4 * rho)
    v = rng.normal(size=(n, 2))
    alpha = rng.random(n)
    nl = _neighbours(x, h, k)
    a, du, vs = np.zeros((n, 2)), np.zeros(n), np.zeros(n)
    gas.gas_forces(x, v, m, rho, p, cs, h, omega, u, alpha, np.zeros(n, np.int8), nl.half, k.code, 2,
                   k.sigma, n, 1.0, np.zeros(0), a, du, vs, False)
    mom = (m[:, None] * a).sum(axis=0)
    assert np.all(np.abs(mom) < 1e-12 * np.abs(m[:, None] * a).sum(axis=0))
    power = (m * ((v * a).sum(axis=1) + du)).sum()
    assert abs(power) < 1e-12 * np.abs(m * (v * a).sum(axis=1)).sum()
    assert np.all(vs >= cs)
    # self-gravity's grad-h term (a negative pressure on the force only): momentum still kept, and
    # without conductivity (whose signal speed self-gravity changes) u's rate untouched
    gz = -0.5 * rng.random(n)
    runs = {}
    for with_gz in (False, True):
        a2, du2 = np.zeros((n, 2)), np.zeros(n)
        gas.gas_forces(x, v, m, rho, p, cs, h, omega, u, alpha, np.zeros(n, np.int8), nl.half, k.code, 2,
                       k.sigma, n, 0.0, gz if with_gz else np.zeros(0), a2, du2, vs, with_gz)
        runs[with_gz] = a2, du2
    (a0, du0), (a2, du2) = runs[False], runs[True]
    assert np.all(np.abs((m[:, None] * a2).sum(axis=0)) < 1e-12 * np.abs(m[:, None] * a2).sum(axis=0))
    assert np.array_equal(du2, du0) and np.abs(a2 - a0).max() > 1e-3 * np.abs(a0).max()


def test_balsara_switch_turns_viscosity_off_in_pure_shear():
    divv = np.array([0.0, 1.0, 1.0])
    curlv = np.array([1.0, 0.0, 1.0])
    out = np.zeros(3)
    gas.balsara(divv, curlv, np.ones(3), np.ones(3), np.zeros(3, np.int8), 3, 1.0, True, out)
    assert out[0] < 1e-3 and abs(out[1] - 1.0) < 1e-3 and abs(out[2] - 0.5) < 1e-3


def test_the_shock_indicator_rises_in_a_growing_compression_and_decays_after():
    """Cullen & Dehnen's alpha: alpha_max where -div v grows fast against c / h, nothing where the
    compression holds steady, a decay over h / (0.1 c) once the shock has passed."""
    n = 3
    kind, cs, h, curl = np.zeros(n, np.int8), np.ones(n), np.full(n, 0.01), np.zeros(n)
    divv = np.array([-100.0, -5.0, 1.0])
    prev = np.array([0.0, -5.0, 1.0])     # a shock arriving; a steady infall; an expansion
    a_shock, alpha = np.array([0.0, 0.0, 0.8]), np.zeros(n)
    gas.cullen_dehnen(divv, prev, curl, cs, h, kind, n, 1.0, 1e-3, a_shock, alpha)
    assert a_shock[0] > 0.9 and alpha[0] == pytest.approx(a_shock[0] * 100 / (100 + 1e-2), rel=1e-12)
    assert a_shock[1] == 0.0 and alpha[1] == 0.0
    assert a_shock[2] == pytest.approx(0.8 * np.exp(-1e-3 * 0.1 / 0.01), rel=1e-12)
    assert np.array_equal(prev, divv)  # the next step's derivative starts here
    before = a_shock.copy()
    gas.cullen_dehnen(divv, prev, curl, cs, h, kind, n, 1.0, 0.0, a_shock, alpha)  # dt = 0: the evaluation at the start
    assert np.array_equal(a_shock, before)
