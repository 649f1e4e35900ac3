"""Particle shifting (Lind, Xu, Stansby & Rogers 2012), free-surface aware.

Particles are moved a little down the gradient of their own concentration, so they stay
evenly spaced (no voids, no clumps) without changing the flow:

    grad C_i = sum_j V_j [1 + R (W_ij / W(dx))^4] grad_i W_ij           (R = 0.2: anti-clumping)
    dr_i     = -D grad C_i,  D = A h |v_i| dt                            (Skillen et al. 2013)

It is stored as a shifting velocity v_s = -A h |v_i| grad C_i, applied at the next drift
(x += (v + v_s) dt), so it scales with whatever dt that step takes. Near a free surface
(div r_i = -sum_j V_j r_ij . grad_i W_ij below ``surface`` times its bulk value, the dimension d)
only the part tangent to the surface is kept (Lind 2012), the normal being the direction of the
plain gradient sum_j V_j grad_i W_ij: shifting along it would pull the surface inwards. Particles with no neighbours worth the name (div r below a
quarter of d: spray) are not shifted. Wall particles complete the kernel and are not shifted.
The hydrodynamic fields are not corrected for the (small) displacement.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from ..fields import FLUID
from ..kernels import shape, shape_slope


@njit(cache=True, parallel=True)
def shifting_velocity(x, v, m, rho, kind, start, nbr, code, dim, sigma, h, n, dx, A, R, surface, vs):
    fac_w = sigma / h**dim
    fac_g = sigma / h ** (dim + 1)
    inv_h = 1.0 / h
    w_dx = fac_w * shape(code, dim, dx * inv_h)
    for i in prange(n):
        for d in range(dim):
            vs[i, d] = 0.0
        if kind[i] != FLUID:
            continue
        g0 = 0.0  # grad C with the anti-clumping term: what the particle is shifted down
        g1 = 0.0
        g2 = 0.0
        c0 = 0.0  # plain grad C: its direction is the surface normal
        c1 = 0.0
        c2 = 0.0
        divr = 0.0
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            r2 = 0.0
            for d in range(dim):
                dd = x[i, d] - x[j, d]
                r2 += dd * dd
            if r2 == 0.0:
                continue
            r = np.sqrt(r2)
            q = r * inv_h
            gw = fac_g * shape_slope(code, dim, q) / r  # grad_i W_ij = gw r_ij
            vj = m[j] / rho[j]
            ratio = fac_w * shape(code, dim, q) / w_dx
            plain = vj * gw
            c = plain * (1.0 + R * ratio * ratio * ratio * ratio)
            g0 += c * (x[i, 0] - x[j, 0])
            c0 += plain * (x[i, 0] - x[j, 0])
            if dim > 1:
                g1 += c * (x[i, 1] - x[j, 1])
                c1 += plain * (x[i, 1] - x[j, 1])
            if dim > 2:
                g2 += c * (x[i, 2] - x[j, 2])
                c2 += plain * (x[i, 2] - x[j, 2])
            divr -= plain * r2
        if divr < 0.25 * dim:
            continue  # spray: leave it alone
        if divr < surface * dim:
            # keep the part tangent to the surface, whose normal is along the plain grad C
            cn = np.sqrt(c0 * c0 + c1 * c1 + c2 * c2)
            if cn > 0.0:
                n0, n1, n2 = c0 / cn, c1 / cn, c2 / cn
                dot = g0 * n0 + g1 * n1 + g2 * n2
                g0 -= dot * n0
                g1 -= dot * n1
                g2 -= dot * n2
        speed = 0.0
        for d in range(dim):
            speed += v[i, d] * v[i, d]
        coef = -A * h * np.sqrt(speed)
        vs[i, 0] = coef * g0
        if dim > 1:
            vs[i, 1] = coef * g1
        if dim > 2:
            vs[i, 2] = coef * g2
