"""The transport-velocity formulation (Adami, Hu & Adams 2013, J. Comput. Phys. 241).

Particles are advected with a transport velocity v~ instead of v. The difference is the push of
a constant background pressure p_b, which keeps the particles evenly spaced (no voids, no
clumping, no tensile instability) without changing the flow; the momentum equation carries the
extra stress A = rho v (x) (v~ - v) that this difference creates:

    rho_i  = m_i sum_j W_ij                                   (number density), V_i = m_i / rho_i
    dv_i/dt = 1/m_i sum_j (V_i^2 + V_j^2) [ -p~_ij grad_i W_ij + (A_i + A_j)/2 . grad_i W_ij
                                            + eta_ij v_ij / r_ij dW/dr ] + g
    dv~_i/dt - dv_i/dt = -p_b / m_i sum_j (V_i^2 + V_j^2) grad_i W_ij
    p~_ij = (rho_j p_i + rho_i p_j) / (rho_i + rho_j),  eta_ij = 2 eta_i eta_j / (eta_i + eta_j),  eta = rho nu

Time stepping (their section 3.4): v += a dt/2; v~ = v + a_b dt/2; x += v~ dt; forces; v += a dt/2.
Wall neighbours (Adami 2012 dummy particles) enter with their extrapolated pressure and, for
the viscous term, their wall velocity; they carry no A.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from ..fields import FLUID
from ..kernels import shape, shape_slope
from ..specialise import by_dimension


@njit(cache=True, parallel=True)
def number_density(x, m, kind, start, nbr, code, dim, sigma, h, n, rho):
    """rho_i = m_i sum_j W_ij on fluid rows: the density of the particle arrangement itself."""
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
            s += shape(code, dim, np.sqrt(r2) / h)
        rho[i] = m[i] * fac * s


@njit(cache=True, parallel=True)
def volume_squared(m, rho, n, out):
    """V_i^2 = (m_i / rho_i)^2 per row: the pair loop then reads it instead of dividing."""
    for i in prange(n):
        v = m[i] / rho[i]
        out[i] = v * v


@njit(inline="always")
def _momentum_tvf(x, v, vt, vw, m, rho, v2, p, kind, start, nbr, code, dim, sigma, h, n,
                  nu, p_background, wall_viscous, subtract_average, gravity, a, at):
    """dv/dt (into a) and the background-pressure acceleration (into at) of fluid rows.

    ``v2`` holds V_j^2 per row (:func:`volume_squared`). With ``subtract_average``, p~_ij uses
    p - p_avg,i, p_avg,i being the mean pressure of i's neighbours (Basa, Quinlan & Lastiwka
    2009, as in the EDAC scheme of Ramachandran & Puri 2019): a uniform pressure level then
    exerts no force on a disordered arrangement. The pair force is no longer antisymmetric, so
    momentum is conserved only to that error.
    """
    fac = sigma / h ** (dim + 1)
    inv_h = 1.0 / h
    for i in prange(n):
        if kind[i] != FLUID:
            continue
        pavg = 0.0
        if subtract_average:
            for k in range(start[i], start[i + 1]):
                pavg += p[nbr[k]]
            pavg /= start[i + 1] - start[i]
        pi = p[i] - pavg
        rhoi = rho[i]
        # scalar components and accumulators: arrays would allocate per particle
        xi0 = x[i, 0]
        xi1 = x[i, 1] if dim > 1 else 0.0
        xi2 = x[i, 2] if dim > 2 else 0.0
        vi0 = v[i, 0]
        vi1 = v[i, 1] if dim > 1 else 0.0
        vi2 = v[i, 2] if dim > 2 else 0.0
        ui0 = vt[i, 0] - vi0  # v~_i - v_i
        ui1 = vt[i, 1] - vi1 if dim > 1 else 0.0
        ui2 = vt[i, 2] - vi2 if dim > 2 else 0.0
        a0 = 0.0
        a1 = 0.0
        a2 = 0.0
        b0 = 0.0
        b1 = 0.0
        b2 = 0.0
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
            gw = fac * shape_slope(code, dim, r * inv_h) / r   # grad_i W_ij = gw r_ij; dW/dr / r = gw
            vv = (v2[i] + v2[j]) * gw
            wall = kind[j] != FLUID
            rhoj = rho[j]
            inv = 1.0 / (rhoi + rhoj)
            f = -(rhoj * pi + rhoi * (p[j] - pavg)) * inv  # -p~_ij
            # (A_i + A_j)/2 . grad W: A = rho v (x) (v~ - v); (A . r_ij)_d = rho v_d ((v~ - v) . r_ij)
            ai = rhoi * (ui0 * d0 + ui1 * d1 + ui2 * d2)
            aj0 = 0.0
            aj1 = 0.0
            aj2 = 0.0
            if not wall:
                uj = (vt[j, 0] - v[j, 0]) * d0
                if dim > 1:
                    uj += (vt[j, 1] - v[j, 1]) * d1
                if dim > 2:
                    uj += (vt[j, 2] - v[j, 2]) * d2
                uj *= rhoj
                aj0 = uj * v[j, 0]
                aj1 = uj * v[j, 1] if dim > 1 else 0.0
                aj2 = uj * v[j, 2] if dim > 2 else 0.0
            eta = 0.0
            if nu > 0.0 and (not wall or wall_viscous):
                eta = 2.0 * nu * rhoi * rhoj * inv
            vv_src = vw if wall else v
            w0 = vi0 - vv_src[j, 0]
            w1 = vi1 - vv_src[j, 1] if dim > 1 else 0.0
            w2 = vi2 - vv_src[j, 2] if dim > 2 else 0.0
            a0 += vv * (f * d0 + 0.5 * (ai * vi0 + aj0) + eta * w0)
            a1 += vv * (f * d1 + 0.5 * (ai * vi1 + aj1) + eta * w1)
            a2 += vv * (f * d2 + 0.5 * (ai * vi2 + aj2) + eta * w2)
            pb = -p_background * vv
            b0 += pb * d0
            b1 += pb * d1
            b2 += pb * d2
        inv_m = 1.0 / m[i]
        a[i, 0] = a0 * inv_m + gravity[0]
        at[i, 0] = b0 * inv_m
        if dim > 1:
            a[i, 1] = a1 * inv_m + gravity[1]
            at[i, 1] = b1 * inv_m
        if dim > 2:
            a[i, 2] = a2 * inv_m + gravity[2]
            at[i, 2] = b2 * inv_m


@njit(cache=True, parallel=True)
def transport_velocity(vt, v, at, kind, n, dt):
    """v~ = v + a_b dt on fluid rows (walls: v~ = v)."""
    dim = v.shape[1]
    for i in prange(n):
        for d in range(dim):
            vt[i, d] = v[i, d] + (at[i, d] * dt if kind[i] == FLUID else 0.0)


def _momentum_tvf_variant(dim):
    @njit(cache=True, parallel=True)
    def momentum_tvf_d(x, v, vt, vw, m, rho, v2, p, kind, start, nbr, code, sigma, h, n, nu, p_background,
                       wall_viscous, subtract_average, gravity, a, at):
        _momentum_tvf(x, v, vt, vw, m, rho, v2, p, kind, start, nbr, code, dim, sigma, h, n, nu, p_background,
                      wall_viscous, subtract_average, gravity, a, at)
    return momentum_tvf_d


momentum_tvf = by_dimension(_momentum_tvf, _momentum_tvf_variant, 12)
