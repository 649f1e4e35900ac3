"""Compressible SPH for an ideal gas, with adaptive smoothing lengths (Springel & Hernquist 2002;
Price 2012, J. Comput. Phys. 231).

Density and smoothing length are solved together, per particle, by Newton iteration on

    rho_i = sum_j m_j W(r_ij, h_i)   and   h_i = eta (m_i / rho_i)^(1/d)

with the grad-h term Omega_i = 1 + h_i / (d rho_i) sum_j m_j dW_ij(h_i)/dh. Then

    p = (gamma - 1) rho u,   c = sqrt(gamma p / rho)

    dv_i/dt = - sum_j m_j [ p_i / (Omega_i rho_i^2) grad_i W_ij(h_i) + p_j / (Omega_j rho_j^2) grad_i W_ij(h_j) ]
              - sum_j m_j Pi_ij grad_i Wbar_ij
    du_i/dt =   p_i / (Omega_i rho_i^2) sum_j m_j v_ij . grad_i W_ij(h_i)
              + 1/2 sum_j m_j Pi_ij v_ij . grad_i Wbar_ij
              + sum_j m_j alpha_u v_u (u_i - u_j) / rhobar_ij  e_ij . grad_i Wbar_ij

Artificial viscosity (Monaghan 1997, in Springel 2005's form) for approaching pairs, w_ij =
v_ij . e_ij < 0: Pi_ij = -(alpha_ij / 2) (c_i + c_j - 3 w_ij) w_ij / rhobar_ij, with alpha_ij =
alpha (f_i + f_j) / 2 and the Balsara (1995) switch f_i = |div v| / (|div v| + |curl v| + 1e-4 c/h),
which keeps viscosity out of shear flows. Artificial conductivity (Price 2008) with signal speed
v_u = sqrt(|p_i - p_j| / rhobar_ij) smooths u across contact discontinuities (under self-gravity
v_u = |v_ij . e_ij|, Wadsley, Veeravalli & Couchman 2008: a star's pressure gradient is in
equilibrium, and the pressure-driven speed drained a polytrope's core of its heat, its central
density rising 7-fold in 10 dynamical times). Wbar is the mean of
the kernels at h_i and h_j. Every pair term is antisymmetric, so momentum and total energy are
conserved by the pair sums.

The time step is C h_i / v_sig,i with v_sig,i = max_j (c_i + c_j - 3 min(w_ij, 0)): the largest
signal speed among a particle's neighbours (the limiter of Saitoh & Makino 2009). With one global
time step it bounds every particle, so a cold particle next to a blast is stepped at the blast's
pace.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from ..fields import FLUID, SINK
from ..kernels import shape, shape_slope
from ..specialise import by_dimension
from .pairs import pair_walk, scalar, vector


@njit(inline="always")
def _density_and_h(x, v, m, h, kind, start, nbr, code, dim, sigma, n, eta, h_limit, tol, max_iter,
                   rho, omega, divv, curlv, flag):
    """Solve h_i and rho_i together; also Omega_i, div v_i and |curl v|_i at the solution.

    flag[i] = 1 if h_i had to stop at h_limit[i] (the neighbour list's reach), 2 if Newton did
    not converge in max_iter steps, else 0.
    """
    for i in prange(n):
        flag[i] = 0
        if kind[i] != FLUID:
            continue
        hi = h[i]
        mi = m[i]
        it = 0
        rs = 0.0
        drdh = 0.0
        while True:
            fac = sigma / hi**dim
            inv_h = 1.0 / hi
            rs = 0.0
            drdh = 0.0
            for k in range(start[i], start[i + 1]):
                j = nbr[k]
                if kind[j] != FLUID:
                    continue  # a sink is a point mass: its gravity is its own stage's, not in rho
                r2 = 0.0
                for d in range(dim):
                    dd = x[i, d] - x[j, d]
                    r2 += dd * dd
                q = np.sqrt(r2) * inv_h
                f = shape(code, dim, q)
                rs += m[j] * f
                drdh -= m[j] * (dim * f + q * shape_slope(code, dim, q))
            rs *= fac
            drdh *= fac * inv_h
            target = mi * (eta * inv_h) ** dim
            F = rs - target
            dF = drdh + dim * target * inv_h
            hn = hi - F / dF if dF != 0.0 else 1.2 * hi
            if hn < 0.7 * hi:   # damp the step: Newton overshoots where the neighbour count jumps
                hn = 0.7 * hi
            elif hn > 1.3 * hi:
                hn = 1.3 * hi
            if hn > h_limit[i]:
                hn = h_limit[i]
                if hi == h_limit[i]:
                    flag[i] = 1
                    break
            it += 1
            done = abs(hn - hi) < tol * hi
            hi = hn
            if done:
                break
            if it >= max_iter:
                flag[i] = 2
                break
        # rho, Omega, div v and curl v at the final h
        fac = sigma / hi**dim
        fac_g = sigma / hi ** (dim + 1)
        inv_h = 1.0 / hi
        rs = 0.0
        drdh = 0.0
        dv = 0.0
        c0 = 0.0
        c1 = 0.0
        c2 = 0.0
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            if kind[j] != FLUID:
                continue
            r2 = 0.0
            vr = 0.0
            for d in range(dim):
                dd = x[i, d] - x[j, d]
                r2 += dd * dd
                vr += (v[i, d] - v[j, d]) * dd
            r = np.sqrt(r2)
            q = r * inv_h
            f = shape(code, dim, q)
            fp = shape_slope(code, dim, q)
            rs += m[j] * f
            drdh -= m[j] * (dim * f + q * fp)
            if r > 0.0:
                g = fac_g * fp / r  # grad_i W_ij = g r_ij
                dv -= m[j] * vr * g
                if dim == 2:
                    c2 += m[j] * g * ((v[i, 0] - v[j, 0]) * (x[i, 1] - x[j, 1])
                                      - (v[i, 1] - v[j, 1]) * (x[i, 0] - x[j, 0]))
                elif dim == 3:
                    w0 = v[i, 0] - v[j, 0]
                    w1 = v[i, 1] - v[j, 1]
                    w2 = v[i, 2] - v[j, 2]
                    r0 = x[i, 0] - x[j, 0]
                    r1 = x[i, 1] - x[j, 1]
                    rr2 = x[i, 2] - x[j, 2]
                    c0 += m[j] * g * (w1 * rr2 - w2 * r1)
                    c1 += m[j] * g * (w2 * r0 - w0 * rr2)
                    c2 += m[j] * g * (w0 * r1 - w1 * r0)
        rs *= fac
        h[i] = hi
        rho[i] = rs
        om = 1.0 + hi / (dim * rs) * drdh * fac * inv_h
        omega[i] = om
        divv[i] = dv / (om * rs)
        curlv[i] = np.sqrt(c0 * c0 + c1 * c1 + c2 * c2) / (om * rs)


@njit(cache=True, parallel=True)
def ideal_gas(rho, u, kind, n, gamma, p, cs):
    """p = (gamma - 1) rho u, c = sqrt(gamma p / rho) on rows [0, n)."""
    for i in prange(n):
        if kind[i] != FLUID:
            continue
        p[i] = (gamma - 1.0) * rho[i] * u[i]
        cs[i] = np.sqrt(gamma * p[i] / rho[i]) if p[i] > 0.0 else 0.0


@njit(cache=True, parallel=True)
def barotropic_gas(rho, kind, n, gamma, c_iso, rho_crit, p, cs, u):
    """p = c_s^2 rho sqrt(1 + (rho / rho_crit)^(2 (gamma - 1))) on rows [0, n): isothermal below
    rho_crit, adiabatic of index gamma above (Bate, Bonnell & Bromm 2003, MNRAS 339, 577; with
    rho_crit = inf the isothermal gas p = c_s^2 rho). The sound speed is dp/drho:

        c^2 = c_s^2 (1 + gamma x) / sqrt(1 + x),   x = (rho / rho_crit)^(2 (gamma - 1)).

    u = p / ((gamma - 1) rho) is written for what reads it (the sinks' thermal energy, the budget):
    the thermal energy of a gas of that index at the EOS's temperature, not integrated (the gas
    exchanges heat with a bath that keeps its temperature)."""
    for i in prange(n):
        if kind[i] != FLUID:
            continue
        x = (rho[i] / rho_crit) ** (2.0 * (gamma - 1.0))
        s = np.sqrt(1.0 + x)
        p[i] = c_iso * c_iso * rho[i] * s
        cs[i] = c_iso * np.sqrt((1.0 + gamma * x) / s)
        u[i] = p[i] / ((gamma - 1.0) * rho[i])


@njit(inline="always")
def _balsara_switched(alpha, divv, curlv, cs, h):
    """alpha f, f = |div v| / (|div v| + |curl v| + 1e-4 c / h): Balsara's (1995) factor, near 0 in shear."""
    d = abs(divv)
    return alpha * d / (d + curlv + 1e-4 * cs / h + 1e-300)


CD_DECAY = 0.1  # alpha decays behind a shock over h / (CD_DECAY c): a few smoothing lengths (Cullen & Dehnen 2010)


@njit(cache=True, parallel=True)
def cullen_dehnen(divv, divv_prev, curlv, cs, h, kind, n, alpha_max, dt, alpha_shock, out):
    """A shock indicator for the viscosity (Cullen & Dehnen 2010, MNRAS 408, 669, in the form of
    SPHENIX: Borrow et al. 2022, MNRAS 511, 2367). Compression alone is no shock: a collapse
    converges smoothly everywhere, and a viscosity that acts there resists the infall. A shock is
    where the compression grows fast. With the growth of -div v along the particle's path since the
    last step,

        S_i = max(-(div v_i - div v_i,prev) / dt, 0)   where div v_i < 0, else 0,
        alpha_loc = alpha_max h^2 S / (h^2 S + c^2),

    alpha_shock rises to alpha_loc at once and otherwise decays to it over tau = h / (0.1 c):
    alpha_shock <- alpha_loc + (alpha_shock - alpha_loc) exp(-dt / tau). The viscosity's alpha is
    alpha_shock times the Balsara factor (:func:`balsara`), which keeps it out of shear. dt = 0 (the
    evaluation at the start) leaves alpha_shock as it is; div v_prev becomes div v."""
    for i in prange(n):
        if kind[i] != FLUID:
            continue
        s = 0.0
        if dt > 0.0 and divv[i] < 0.0:
            s = max(-(divv[i] - divv_prev[i]) / dt, 0.0)
        h2s = h[i] * h[i] * s
        loc = alpha_max * h2s / (h2s + cs[i] * cs[i]) if h2s > 0.0 else 0.0
        a = alpha_shock[i]
        if loc >= a:
            a = loc
        elif cs[i] > 0.0:
            a = loc + (a - loc) * np.exp(-dt * CD_DECAY * cs[i] / h[i])
        alpha_shock[i] = a
        divv_prev[i] = divv[i]
        out[i] = _balsara_switched(a, divv[i], curlv[i], cs[i], h[i])


@njit(cache=True, parallel=True)
def balsara(divv, curlv, cs, h, kind, n, alpha, switch, out):
    """alpha_i = alpha f_i, f_i = |div v| / (|div v| + |curl v| + 1e-4 c / h) (or alpha: no switch)."""
    for i in prange(n):
        if kind[i] != FLUID:
            continue
        if switch:
            out[i] = _balsara_switched(alpha, divv[i], curlv[i], cs[i], h[i])
        else:
            out[i] = alpha


@njit(inline="always")
def _gas_pair(x, v, m, rho, p, cs, h, omega, u, alpha, kind, i, j, code, dim, sigma, alpha_u, gz, with_gz):
    """One pair's terms: (a_i along r_ij, du_i, a_j along r_ij, du_j, signal speed); the
    accelerations are coefficients of r_ij (a_i = c_i r_ij), zero for a pair with a sink in it.
    ``with_gz``: self-gravity's grad-h term, (G / 2) zeta / Omega beside p / (Omega rho^2) in the
    force (not in the p dV work; :func:`sph_mpi.physics.softening.softening_grad_h`)."""
    if kind[i] != FLUID or kind[j] != FLUID:
        return 0.0, 0.0, 0.0, 0.0, 0.0  # a sink takes no pressure: its gravity is the sinks' stage's
    r2 = 0.0
    for d in range(dim):
        dd = x[i, d] - x[j, d]
        r2 += dd * dd
    if r2 == 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0
    r = np.sqrt(r2)
    hi = h[i]
    hj = h[j]
    # e_ij . grad_i W at each smoothing length (zero beyond each support)
    gi = sigma / hi ** (dim + 1) * shape_slope(code, dim, r / hi)
    gj = sigma / hj ** (dim + 1) * shape_slope(code, dim, r / hj)
    if gi == 0.0 and gj == 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0  # beyond both supports: the list reaches further than the kernels do
    gbar = 0.5 * (gi + gj)
    w = 0.0  # v_ij . e_ij (= v_ji . e_ji)
    for d in range(dim):
        w += (v[i, d] - v[j, d]) * (x[i, d] - x[j, d])
    w /= r
    pr_i = p[i] / (omega[i] * rho[i] * rho[i])
    pr_j = p[j] / (omega[j] * rho[j] * rho[j])
    bracket = pr_i * gi + pr_j * gj   # times m e_ij: the pressure force
    if with_gz:
        bracket += gz[i] / omega[i] * gi + gz[j] / omega[j] * gj
    du_i = pr_i * w * gi
    du_j = pr_j * w * gj
    sig = cs[i] + cs[j] - 3.0 * (w if w < 0.0 else 0.0)
    rhobar = 0.5 * (rho[i] + rho[j])
    if w < 0.0:
        pi_ij = -0.25 * (alpha[i] + alpha[j]) * sig * w / rhobar
        bracket += pi_ij * gbar
        du_i += 0.5 * pi_ij * w * gbar
        du_j += 0.5 * pi_ij * w * gbar
    if alpha_u > 0.0:
        # under self-gravity a pressure gradient is hydrostatic, not a contact to smooth: the
        # signal speed |v_ij . e_ij| of Wadsley et al. (2008) (Price et al. 2018, PASA 35, eq. 43)
        v_u = abs(w) if with_gz else np.sqrt(abs(p[i] - p[j]) / rhobar)
        cond = alpha_u * v_u * (u[i] - u[j]) / rhobar * gbar
        du_i += cond
        du_j -= cond
    e = bracket / r
    return -m[j] * e, m[j] * du_i, m[i] * e, m[i] * du_j, sig


@njit(inline="always")
def _gas_terms(i, j, x, v, m, rho, p, cs, h, omega, u, alpha, kind, code, dim, sigma, alpha_u, gz, with_gz):
    """(a along r_ij, du, v_sig) of i, then of j."""
    ci, dui, cj, duj, sig = _gas_pair(x, v, m, rho, p, cs, h, omega, u, alpha, kind, i, j, code, dim, sigma, alpha_u,
                                      gz, with_gz)
    d0 = x[i, 0] - x[j, 0]
    d1 = x[i, 1] - x[j, 1] if dim > 1 else 0.0
    d2 = x[i, 2] - x[j, 2] if dim > 2 else 0.0
    return ci * d0, ci * d1, ci * d2, dui, sig, cj * d0, cj * d1, cj * d2, duj, sig


_gas_walk = pair_walk("gas_forces", vector("a") + scalar("du") + scalar("vsig", "max"), pair=_gas_terms)


@njit(inline="always")
def _gas_forces(x, v, m, rho, p, cs, h, omega, u, alpha, kind, half, code, dim, sigma, n,
                alpha_u, gz, a, du, vsig, with_gz):
    """dv/dt, du/dt and v_sig of fluid rows (the module docstring's equations); ``gz`` (G / 2)
    zeta of every row under self-gravity (``with_gz``), else empty."""
    for i in prange(half[0].shape[0]):
        for d in range(dim):
            a[i, d] = 0.0
        du[i] = 0.0
        vsig[i] = cs[i]
    _gas_walk(half, a=a, du=du, vsig=vsig, x=x, v=v, m=m, rho=rho, p=p, cs=cs, h=h, omega=omega, u=u, alpha=alpha,
              kind=kind, code=code, dim=dim, sigma=sigma, alpha_u=alpha_u, gz=gz, with_gz=with_gz)


@njit(cache=True)
def courant_dt(h, vsig, a, kind, n, cfl):
    """min_i of C h_i / v_sig,i and 0.25 sqrt(h_i / |a_i|) over fluid rows; a sink's, whose h is
    its softening length, by the second alone (its orbit about another sink, Bate et al. 1995)."""
    dim = a.shape[1]
    best = np.inf
    for i in range(n):
        if kind[i] != FLUID and kind[i] != SINK:
            continue
        if kind[i] == FLUID and vsig[i] > 0.0:
            t = cfl * h[i] / vsig[i]
            if t < best:
                best = t
        a2 = 0.0
        for d in range(dim):
            a2 += a[i, d] * a[i, d]
        if a2 > 0.0:
            t = 0.25 * np.sqrt(h[i] / np.sqrt(a2))
            if t < best:
                best = t
    return best


def _density_and_h_variant(dim):
    @njit(cache=True, parallel=True)
    def density_and_h_d(x, v, m, h, kind, start, nbr, code, sigma, n, eta, h_limit, tol, max_iter, rho, omega,
                        divv, curlv, flag):
        _density_and_h(x, v, m, h, kind, start, nbr, code, dim, sigma, n, eta, h_limit, tol, max_iter, rho, omega,
                       divv, curlv, flag)
    return density_and_h_d


def _gas_forces_variant(dim, with_gz):
    @njit(cache=True, parallel=True)
    def gas_forces_d(x, v, m, rho, p, cs, h, omega, u, alpha, kind, half, code, sigma, n, alpha_u, gz, a, du, vsig,
                     with_gz_arg):  # the variant's constant with_gz stands for it
        _gas_forces(x, v, m, rho, p, cs, h, omega, u, alpha, kind, half, code, dim, sigma, n, alpha_u, gz, a, du, vsig,
                    with_gz)
    return gas_forces_d


density_and_h = by_dimension(_density_and_h, _density_and_h_variant, 8)
gas_forces = by_dimension(_gas_forces, _gas_forces_variant, 13, flag=lambda args: args[21])
