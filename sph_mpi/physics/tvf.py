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
def momentum_tvf(x, v, vt, vw, m, rho, p, kind, start, nbr, code, dim, sigma, h, n,
                 nu, p_background, wall_viscous, subtract_average, gravity, a, at):
    """dv/dt (into a) and the background-pressure acceleration (into at) of fluid rows.

    With ``subtract_average``, p~_ij uses p - p_avg,i, p_avg,i being the mean pressure of i's
    neighbours (Basa, Quinlan & Lastiwka 2009, as in the EDAC scheme of Ramachandran & Puri
    2019): a uniform pressure level then exerts no force on a disordered arrangement. The
    pair force is no longer antisymmetric, so momentum is conserved only to that error.
    """
    fac = sigma / h ** (dim + 1)
    for i in prange(n):
        if kind[i] != FLUID:
            continue
        pavg = 0.0
        if subtract_average:
            for k in range(start[i], start[i + 1]):
                pavg += p[nbr[k]]
            pavg /= start[i + 1] - start[i]
        vi2 = (m[i] / rho[i]) ** 2
        a0 = 0.0  # scalar accumulators: arrays would allocate per particle
        a1 = 0.0
        a2 = 0.0
        b0 = 0.0
        b1 = 0.0
        b2 = 0.0
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            r2 = 0.0
            for d in range(dim):
                dx = x[i, d] - x[j, d]
                r2 += dx * dx
            if r2 == 0.0:
                continue
            r = np.sqrt(r2)
            gw = fac * shape_slope(code, dim, r / h) / r   # grad_i W_ij = gw r_ij; dW/dr / r = gw
            vv = vi2 + (m[j] / rho[j]) ** 2
            wall = kind[j] != FLUID
            pt = (rho[j] * (p[i] - pavg) + rho[i] * (p[j] - pavg)) / (rho[i] + rho[j])
            # (A_i . grad W)_d = rho_i v_i,d ((v~_i - v_i) . grad W), and the same for a fluid j
            dvi = 0.0
            dvj = 0.0
            for d in range(dim):
                rd = x[i, d] - x[j, d]
                dvi += (vt[i, d] - v[i, d]) * rd
                if not wall:
                    dvj += (vt[j, d] - v[j, d]) * rd
            eta = 0.0
            if nu > 0.0 and (not wall or wall_viscous):
                eta = 2.0 * nu * rho[i] * rho[j] / (rho[i] + rho[j])
            vv_src = vw if wall else v
            for d in range(dim):
                rd = x[i, d] - x[j, d]
                f = -pt * gw * rd
                f += 0.5 * (rho[i] * v[i, d] * dvi + (0.0 if wall else rho[j] * v[j, d] * dvj)) * gw
                f += eta * (v[i, d] - vv_src[j, d]) * gw
                fb = -p_background * gw * rd
                if d == 0:
                    a0 += vv * f
                    b0 += vv * fb
                elif d == 1:
                    a1 += vv * f
                    b1 += vv * fb
                else:
                    a2 += vv * f
                    b2 += vv * fb
        inv = 1.0 / m[i]
        a[i, 0] = a0 * inv + gravity[0]
        at[i, 0] = b0 * inv
        if dim > 1:
            a[i, 1] = a1 * inv + gravity[1]
            at[i, 1] = b1 * inv
        if dim > 2:
            a[i, 2] = a2 * inv + gravity[2]
            at[i, 2] = b2 * inv


@njit(cache=True, parallel=True)
def transport_velocity(vt, v, at, kind, n, dt):
    """v~ = v + a_b dt on fluid rows (walls: v~ = v)."""
    dim = v.shape[1]
    for i in prange(n):
        for d in range(dim):
            vt[i, d] = v[i, d] + (at[i, d] * dt if kind[i] == FLUID else 0.0)
