"""Weakly compressible SPH: density, equation of state, momentum, and dummy-particle walls.

Every function here is a numba kernel over arrays: rows [0, n) are written (owned rows), all
rows are read (owned and ghost). Pair kernels walk the canonical CSR neighbour list
(:mod:`sph_mpi.neighbours`), one particle i at a time, so each sum has a fixed order and the
result is bitwise the same on any number of ranks. Notation: r_ij = r_i - r_j,
grad_i W_ij = W'(r) r_ij / r, V_j = m_j / rho_j, eta^2 = 0.01 h^2.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from ..fields import FLUID, WALL
from ..kernels import shape, shape_slope
from ..specialise import by_dimension

EOS_LINEAR, EOS_TAIT = 0, 1


@njit(cache=True, parallel=True)
def density_summation(x, m, kind, start, nbr, code, dim, sigma, h, n, rho):
    """rho_i = sum_j m_j W_ij over every neighbour, walls included (fluid rows only)."""
    fac = sigma / h**dim
    for i in prange(n):
        if kind[i] != FLUID:
            continue
        s = 0.0
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            r2 = 0.0
            for d in range(dim):
                dx = x[i, d] - x[j, d]
                r2 += dx * dx
            s += m[j] * shape(code, dim, np.sqrt(r2) / h)
        rho[i] = fac * s


@njit(inline="always")
def _continuity(x, v, m, rho, kind, start, nbr, code, dim, sigma, h, n,
                delta, c0, rho0, gravity, drho, with_number_density, rhon):
    """d rho_i / dt = sum_j m_j (v_i - v_j) . grad_i W_ij  [+ delta-SPH diffusion]  (fluid rows).

    With delta > 0, the density diffusion of Molteni & Colagrossi (2009) with the hydrostatic
    correction of Fourtakas et al. (2019), on fluid-fluid pairs:
        + delta h c0 sum_j 2 (rho_j - rho_i - rho^H_ji) (r_ji . grad_i W_ij) / (r^2 + eta^2) V_j
    where rho^H_ji = rho0 g . (r_j - r_i) / c0^2 is the density difference hydrostatic equilibrium
    needs between j and i, so a fluid at rest under gravity is not diffused away from it. (For
    the Tait EOS the exact difference rho0 [(1 + rho0 g . r_ji / B)^(1/gamma) - 1] differs from
    this by about (gamma - 1) g r / (2 c0^2) of itself over a kernel's reach -- 1e-3 of rho^H,
    1e-7 rho0, in the bundled dam break -- and would cost a pow per pair.)

    With ``with_number_density`` the same pass also gives rhon_i = m_i sum_j W_ij (the
    transport-velocity formulation's particle volumes), sparing a second walk of the neighbours.
    """
    fac = sigma / h ** (dim + 1)
    fac_w = sigma / h**dim
    inv_h = 1.0 / h
    eta2 = 0.01 * h * h
    dch = delta * h * c0
    hydro = rho0 / (c0 * c0)
    for i in prange(n):
        if kind[i] != FLUID:
            continue
        s = 0.0
        diff = 0.0
        sw = shape(code, dim, 0.0) if with_number_density else 0.0  # the particle's own W(0)
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            r2 = 0.0
            vr = 0.0
            gr = 0.0  # g . (r_j - r_i)
            for d in range(dim):
                dx = x[i, d] - x[j, d]
                r2 += dx * dx
                vr += (v[i, d] - v[j, d]) * dx
                gr -= gravity[d] * dx
            if r2 == 0.0:
                continue
            r = np.sqrt(r2)
            dw = fac * shape_slope(code, dim, r * inv_h)  # W'(r) < 0
            s += m[j] * vr * dw / r
            if with_number_density:
                sw += shape(code, dim, r * inv_h)
            if dch > 0.0 and kind[j] == FLUID:
                # r_ji . grad_i W_ij = -r W'(r)
                diff += (rho[j] - rho[i] - hydro * gr) * (-r * dw) / (r2 + eta2) * (m[j] / rho[j])
        drho[i] = s + 2.0 * dch * diff
        if with_number_density:
            rhon[i] = m[i] * fac_w * sw


@njit(cache=True, parallel=True)
def equation_of_state(rho, kind, n, eos, rho0, c0, gamma, p_background, p):
    """Pressure of fluid rows: linear p = c0^2 (rho - rho0) (the course notes), or
    Tait p = B ((rho / rho0)^gamma - 1) with B = rho0 c0^2 / gamma; plus a background pressure."""
    c2 = c0 * c0
    B = rho0 * c2 / gamma
    seven = gamma == 7.0  # water's exponent: x^7 by three multiplications instead of a pow
    for i in prange(n):
        if kind[i] != FLUID:
            continue
        if eos == EOS_LINEAR:
            p[i] = c2 * (rho[i] - rho0) + p_background
        else:
            r = rho[i] / rho0
            if seven:
                r2 = r * r
                rg = r2 * r2 * r2 * r
            else:
                rg = r**gamma
            p[i] = B * (rg - 1.0) + p_background


@njit(cache=True, inline="always")
def density_from_pressure(eos, p, rho0, c0, gamma, p_background):
    """The inverse of :func:`equation_of_state` (used for wall particles)."""
    q = p - p_background
    if eos == EOS_LINEAR:
        return rho0 + q / (c0 * c0)
    B = rho0 * c0 * c0 / gamma
    base = 1.0 + q / B
    if base < 1e-6:
        base = 1e-6
    return rho0 * base ** (1.0 / gamma)


@njit(cache=True, parallel=True)
def wall_state(x, v, rho, p, kind, start, nbr, code, dim, sigma, h, n, gravity,
               eos, rho0, c0, gamma, p_background, no_slip, vw):
    """Pressure, density and viscous velocity of wall rows (Adami, Hu & Adams 2012, eq. 27-28).

        p_w = (sum_f p_f W_wf + g . sum_f rho_f r_wf W_wf) / sum_f W_wf     (static walls)
        rho_w = EOS^-1(p_w)
        v_w = 2 v_wall - sum_f v_f W_wf / sum_f W_wf   (no-slip), or v_wall (free-slip)

    A wall particle with no fluid neighbour gets p_background and rho0.
    """
    fac = sigma / h**dim
    for i in prange(n):
        if kind[i] != WALL:
            continue
        sw = 0.0
        sp = 0.0
        sg = 0.0
        sv0 = 0.0  # scalar accumulators: an array per particle would allocate in the hot loop
        sv1 = 0.0
        sv2 = 0.0
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            if kind[j] != FLUID:
                continue
            r2 = 0.0
            gr = 0.0
            for d in range(dim):
                dx = x[i, d] - x[j, d]
                r2 += dx * dx
                gr += gravity[d] * dx
            w = fac * shape(code, dim, np.sqrt(r2) / h)
            sw += w
            sp += p[j] * w
            sg += rho[j] * gr * w
            sv0 += v[j, 0] * w
            if dim > 1:
                sv1 += v[j, 1] * w
            if dim > 2:
                sv2 += v[j, 2] * w
        if sw > 0.0:
            pw = (sp + sg) / sw
            p[i] = pw
            rho[i] = density_from_pressure(eos, pw, rho0, c0, gamma, p_background)
            for d in range(dim):
                sv = sv0 if d == 0 else (sv1 if d == 1 else sv2)
                vw[i, d] = 2.0 * v[i, d] - sv / sw if no_slip else v[i, d]
        else:
            p[i] = p_background
            rho[i] = rho0
            for d in range(dim):
                vw[i, d] = v[i, d]


@njit(cache=True, parallel=True)
def pressure_over_density2(rho, p, n, out_prho2, out_irho):
    """Per-row p / rho^2 and 1 / rho (rows [0, n)): the pair loop then divides once per pair."""
    for i in prange(n):
        out_irho[i] = 1.0 / rho[i]
        out_prho2[i] = p[i] * out_irho[i] * out_irho[i]


@njit(inline="always")
def _momentum(x, v, vw, m, rho, prho2, irho, kind, start, nbr, code, dim, sigma, h, n,
              alpha, beta, c0, nu, wall_viscous, gravity, a):
    """dv_i/dt for fluid rows (the course notes' symmetric pressure force, plus viscosity):

        - sum_j m_j (p_i / rho_i^2 + p_j / rho_j^2 + Pi_ij) grad_i W_ij              pressure
        + sum_j m_j nu (rho_i + rho_j) / (rho_i rho_j) (r_ij . grad_i W_ij) / (r^2 + eta^2) v_ij
                                                        laminar viscosity (Morris et al. 1997)
        + g                                                                        body force

    Pi_ij = (-alpha c0 mu_ij + beta mu_ij^2) / rho_bar_ij when v_ij . r_ij < 0, else 0, with
    mu_ij = h v_ij . r_ij / (r^2 + eta^2) (Monaghan 1992). For a wall neighbour j the viscous
    terms use its wall velocity vw_j (no-slip), or are left out (``wall_viscous`` False:
    free-slip, Adami 2012). ``prho2`` = p / rho^2 and ``irho`` = 1 / rho per row
    (:func:`pressure_over_density2`).
    """
    fac = sigma / h ** (dim + 1)
    inv_h = 1.0 / h
    eta2 = 0.01 * h * h
    for i in prange(n):
        if kind[i] != FLUID:
            continue
        # scalar accumulators and components: an array per particle would allocate in the hot loop
        a0 = 0.0
        a1 = 0.0
        a2 = 0.0
        pi = prho2[i]
        xi0 = x[i, 0]
        vi0 = v[i, 0]
        xi1 = x[i, 1] if dim > 1 else 0.0
        vi1 = v[i, 1] if dim > 1 else 0.0
        xi2 = x[i, 2] if dim > 2 else 0.0
        vi2 = v[i, 2] if dim > 2 else 0.0
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            d0 = xi0 - x[j, 0]
            r2 = d0 * d0
            d1 = 0.0
            d2 = 0.0
            if dim > 1:
                d1 = xi1 - x[j, 1]
                r2 += d1 * d1
            if dim > 2:
                d2 = xi2 - x[j, 2]
                r2 += d2 * d2
            if r2 == 0.0:
                continue
            r = np.sqrt(r2)
            gw = fac * shape_slope(code, dim, r * inv_h) / r  # grad_i W_ij = gw r_ij
            pij = pi + prho2[j]
            wall = kind[j] != FLUID
            visc = 0.0
            w0 = 0.0  # v_ij, with the wall velocity for a wall neighbour
            w1 = 0.0
            w2 = 0.0
            if not wall or wall_viscous:
                vv = vw if wall else v
                w0 = vi0 - vv[j, 0]
                vr = w0 * d0
                if dim > 1:
                    w1 = vi1 - vv[j, 1]
                    vr += w1 * d1
                if dim > 2:
                    w2 = vi2 - vv[j, 2]
                    vr += w2 * d2
                if alpha > 0.0:
                    # computed for every pair and kept only for approaching ones: a select, not a
                    # branch (whether a pair approaches is random in a disordered flow)
                    mu = h * vr / (r2 + eta2)
                    av = (-alpha * c0 * mu + beta * mu * mu) / (0.5 * (rho[i] + rho[j]))
                    pij += av if vr < 0.0 else 0.0
                if nu > 0.0:
                    visc = m[j] * nu * (irho[i] + irho[j]) * gw * r2 / (r2 + eta2)
            s = -m[j] * pij * gw
            a0 += s * d0 + visc * w0
            a1 += s * d1 + visc * w1
            a2 += s * d2 + visc * w2
        a[i, 0] = a0 + gravity[0]
        if dim > 1:
            a[i, 1] = a1 + gravity[1]
        if dim > 2:
            a[i, 2] = a2 + gravity[2]


def _momentum_variant(dim):
    @njit(cache=True, parallel=True)
    def momentum_d(x, v, vw, m, rho, prho2, irho, kind, start, nbr, code, sigma, h, n, alpha, beta, c0, nu,
                   wall_viscous, gravity, a):
        _momentum(x, v, vw, m, rho, prho2, irho, kind, start, nbr, code, dim, sigma, h, n, alpha, beta, c0, nu,
                  wall_viscous, gravity, a)
    return momentum_d


def _continuity_variant(dim):
    @njit(cache=True, parallel=True)
    def continuity_d(x, v, m, rho, kind, start, nbr, code, sigma, h, n, delta, c0, rho0, gravity, drho,
                     with_number_density, rhon):
        _continuity(x, v, m, rho, kind, start, nbr, code, dim, sigma, h, n, delta, c0, rho0, gravity, drho,
                    with_number_density, rhon)
    return continuity_d


momentum = by_dimension(_momentum, _momentum_variant, 11)
continuity = by_dimension(_continuity, _continuity_variant, 8)
