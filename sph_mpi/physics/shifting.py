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
The hydrodynamic fields are not corrected for the (small) displacement. The sums walk the half
neighbour list in the two phases of :mod:`.pairs`.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from ..fields import FLUID
from ..kernels import shape, slope_over_q
from .pairs import columns, pair_walk, vector


@njit(inline="always")
def _shift_pair(x, m, rho, kind, i, j, code, dim, fac_w, fac_g, inv_h, R, w_dx):
    """A pair's shared factors: the anti-clumping factor 1 + R (W_ij / W(dx))^4, the plain
    terms V_j grad_i W_ij / r_ij of i and V_i grad_j W_ji / r_ji of j (zero for a row that is
    not fluid), and r_ij^2."""
    r2 = 0.0
    for d in range(dim):
        dd = x[i, d] - x[j, d]
        r2 += dd * dd
    if r2 == 0.0:
        return 0.0, 0.0, 0.0, 0.0
    q = np.sqrt(r2) * inv_h
    gw = fac_g * slope_over_q(code, dim, q)  # grad_i W_ij = gw r_ij
    ratio = fac_w * shape(code, dim, q) / w_dx
    clump = 1.0 + R * ratio * ratio * ratio * ratio
    plain_i = m[j] / rho[j] * gw if kind[i] == FLUID else 0.0
    plain_j = m[i] / rho[i] * gw if kind[j] == FLUID else 0.0
    return clump, plain_i, plain_j, r2


@njit(inline="always")
def _shift_terms(i, j, x, m, rho, kind, code, dim, fac_w, fac_g, inv_h, R, w_dx):
    """(grad C with anti-clumping, plain grad C, div r) of i along r_ij, then of j along r_ji."""
    clump, plain_i, plain_j, r2 = _shift_pair(x, m, rho, kind, i, j, code, dim, fac_w, fac_g, inv_h, R, w_dx)
    d0 = x[i, 0] - x[j, 0]
    d1 = x[i, 1] - x[j, 1] if dim > 1 else 0.0
    d2 = x[i, 2] - x[j, 2] if dim > 2 else 0.0
    e0, e1, e2 = -d0, -d1, -d2  # r_ji
    return (plain_i * clump * d0, plain_i * clump * d1, plain_i * clump * d2, plain_i * d0, plain_i * d1,
            plain_i * d2, -plain_i * r2,
            plain_j * clump * e0, plain_j * clump * e1, plain_j * clump * e2, plain_j * e0, plain_j * e1,
            plain_j * e2, -plain_j * r2)


_shift_walk = pair_walk("shifting_velocity", vector("acc", 0) + vector("acc", 3) + columns("acc", 6),
                        pair=_shift_terms)


@njit(cache=True, parallel=True)
def shifting_velocity(x, v, m, rho, kind, half, code, dim, sigma, h, n, dx, A, R, surface, acc, vs):
    """v_s of fluid rows [0, n); ``acc`` (rows, 7) is scratch for the sums."""
    fac_w = sigma / h**dim
    fac_g = sigma / h ** (dim + 2)  # grad W = fac_g (f'(q) / q) r_ij
    inv_h = 1.0 / h
    w_dx = fac_w * shape(code, dim, dx * inv_h)
    for i in prange(half[0].shape[0]):
        for c in range(7):
            acc[i, c] = 0.0
    _shift_walk(half, acc=acc, x=x, m=m, rho=rho, kind=kind, code=code, dim=dim, fac_w=fac_w, fac_g=fac_g,
                inv_h=inv_h, R=R, w_dx=w_dx)
    for i in prange(n):
        for d in range(dim):
            vs[i, d] = 0.0
        if kind[i] != FLUID:
            continue
        g0 = acc[i, 0]  # grad C with the anti-clumping term: what the particle is shifted down
        g1 = acc[i, 1] if dim > 1 else 0.0
        g2 = acc[i, 2] if dim > 2 else 0.0
        c0 = acc[i, 3]  # plain grad C: its direction is the surface normal
        c1 = acc[i, 4] if dim > 1 else 0.0
        c2 = acc[i, 5] if dim > 2 else 0.0
        divr = acc[i, 6]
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
