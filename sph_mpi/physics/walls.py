"""Dummy-particle walls (Adami, Hu & Adams 2012): the pressure, density and velocity a wall
particle presents to the fluid, extrapolated from its fluid neighbours every step.

A pair kernel over the half neighbour list ``half`` (:mod:`sph_mpi.physics.wcsph` describes it),
visiting each wall-fluid pair once, in the two phases of :mod:`.pairs`.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from ..fields import FLUID, WALL
from ..kernels import shape
from ..specialise import by_dimension
from .pairs import later_split
from .wcsph import density_from_pressure


@njit(inline="always")
def _wall_pair(x, v, rho, p, w, f, code, dim, inv_h, gravity, ab):
    """The terms a fluid row f adds to the sums of a wall row w: W, (p_f + rho_f (g - a_w) . r_wf) W,
    v_f W (the common factor sigma_d / h^d cancels in the ratios); a_w the wall row's prescribed
    acceleration (``ab``: empty for walls at rest)."""
    r2 = 0.0
    gr = 0.0
    moving = ab.shape[0] > 0
    for d in range(dim):
        dx = x[w, d] - x[f, d]
        r2 += dx * dx
        if moving:
            gr += (gravity[d] - ab[w, d]) * dx
        else:
            gr += gravity[d] * dx
    wt = shape(code, dim, np.sqrt(r2) * inv_h)
    return (wt, (p[f] + rho[f] * gr) * wt, v[f, 0] * wt, (v[f, 1] * wt if dim > 1 else 0.0),
            (v[f, 2] * wt if dim > 2 else 0.0))


@njit(inline="always")
def _add_wall_terms(rho, p, vw, w, dim, sw, sp, s0, s1, s2):
    rho[w] += sw
    p[w] += sp
    vw[w, 0] += s0
    if dim > 1:
        vw[w, 1] += s1
    if dim > 2:
        vw[w, 2] += s2


@njit(inline="always")
def _add_wall_reference(ref, mat, rho0_t, c0_t, w, f, sw):
    """Several materials: the wall row w's kernel-weighted sums of its fluid neighbours' rho0 and c0^2."""
    if mat.shape[0] > 0:
        k = mat[f]
        ref[w, 0] += sw * rho0_t[k]
        ref[w, 1] += sw * c0_t[k] * c0_t[k]


@njit(inline="always")
def _wall_state(x, v, rho, p, kind, mat, half, code, dim, sigma, h, n, gravity, ab,
                eos, rho0_t, c0_t, gamma, p_background, no_slip, vw, ref):
    """Pressure, density and viscous velocity of wall rows (Adami, Hu & Adams 2012, eq. 27-28).

        p_w = (sum_f p_f W_wf + (g - a_w) . sum_f rho_f r_wf W_wf) / sum_f W_wf
                                        (a_w: ``ab``, a moving wall's acceleration; empty: at rest)
        rho_w = EOS^-1(p_w)
        v_w = 2 v_wall - sum_f v_f W_wf / sum_f W_wf   (no-slip), or v_wall (free-slip)

    A wall particle with no fluid neighbour gets p_background and rho0. The sums are gathered in
    the wall rows' own rho, p and vw, then turned into the values. With several materials
    (``mat`` not empty) the EOS inverted is the one of rho0_w = sum_f rho0_f W_wf / sum_f W_wf
    and c0_w^2 likewise: the material of the layer the wall faces (a blend where two meet),
    summed in ``ref`` (2 columns per row); with one, material 0's.
    """
    order, pos, bounds, start, nbr = half
    inv_h = 1.0 / h
    multi = mat.shape[0] > 0
    for i in prange(order.shape[0]):
        if kind[i] == WALL:
            rho[i] = 0.0
            p[i] = 0.0
            for d in range(dim):
                vw[i, d] = 0.0
            if multi:
                ref[i, 0] = 0.0
                ref[i, 1] = 0.0
    for t in prange(bounds.shape[0] - 1):  # phase 1: into the next slab's wall rows
        b = bounds[t + 1]
        for q in range(bounds[t], b):
            i = order[q]
            if kind[i] != FLUID:
                continue
            for k in range(later_split(start, nbr, pos, q, b), start[q + 1]):
                j = nbr[k]
                if kind[j] == WALL:
                    sw, sp, s0, s1, s2 = _wall_pair(x, v, rho, p, j, i, code, dim, inv_h, gravity, ab)
                    _add_wall_terms(rho, p, vw, j, dim, sw, sp, s0, s1, s2)
                    _add_wall_reference(ref, mat, rho0_t, c0_t, j, i, sw)
    for t in prange(bounds.shape[0] - 1):  # phase 2: the slab's own rows
        b = bounds[t + 1]
        for q in range(bounds[t], b):
            i = order[q]
            if kind[i] == WALL:
                aw, ap, a0, a1, a2 = rho[i], p[i], vw[i, 0], 0.0, 0.0
                if dim > 1:
                    a1 = vw[i, 1]
                if dim > 2:
                    a2 = vw[i, 2]
                for k in range(start[q], start[q + 1]):
                    j = nbr[k]
                    if kind[j] == FLUID:
                        sw, sp, s0, s1, s2 = _wall_pair(x, v, rho, p, i, j, code, dim, inv_h, gravity, ab)
                        aw += sw
                        ap += sp
                        a0 += s0
                        a1 += s1
                        a2 += s2
                        _add_wall_reference(ref, mat, rho0_t, c0_t, i, j, sw)
                rho[i] = aw
                p[i] = ap
                vw[i, 0] = a0
                if dim > 1:
                    vw[i, 1] = a1
                if dim > 2:
                    vw[i, 2] = a2
            elif kind[i] == FLUID:
                for k in range(start[q], later_split(start, nbr, pos, q, b)):
                    j = nbr[k]
                    if kind[j] == WALL:
                        sw, sp, s0, s1, s2 = _wall_pair(x, v, rho, p, j, i, code, dim, inv_h, gravity, ab)
                        _add_wall_terms(rho, p, vw, j, dim, sw, sp, s0, s1, s2)
                        _add_wall_reference(ref, mat, rho0_t, c0_t, j, i, sw)
    for i in prange(n):
        if kind[i] != WALL:
            continue
        sw = rho[i]
        if sw > 0.0:
            pw = p[i] / sw
            p[i] = pw
            if multi:
                rho[i] = density_from_pressure(eos, pw, ref[i, 0] / sw, np.sqrt(ref[i, 1] / sw), gamma, p_background)
            else:
                rho[i] = density_from_pressure(eos, pw, rho0_t[0], c0_t[0], gamma, p_background)
            for d in range(dim):
                vw[i, d] = 2.0 * v[i, d] - vw[i, d] / sw if no_slip else v[i, d]
        else:
            p[i] = p_background
            rho[i] = rho0_t[0]
            for d in range(dim):
                vw[i, d] = v[i, d]


def _wall_state_variant(dim):
    @njit(cache=True, parallel=True)
    def wall_state_d(x, v, rho, p, kind, mat, half, code, sigma, h, n, gravity, ab, eos, rho0_t, c0_t, gamma,
                     p_background, no_slip, vw, ref):
        _wall_state(x, v, rho, p, kind, mat, half, code, dim, sigma, h, n, gravity, ab, eos, rho0_t, c0_t, gamma,
                    p_background, no_slip, vw, ref)
    return wall_state_d


wall_state = by_dimension(_wall_state, _wall_state_variant, 8)
