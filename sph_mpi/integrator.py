"""Kick-drift-kick leapfrog (the course notes' integrator) and the time-step limits.

One step of length dt, with rates (a, d rho/dt, du/dt) known at the start:

    kick   v += a dt/2   (and rho += drho dt/2 under the continuity equation, u += du dt/2)
    drift  x += v dt
    -- migrate, halo, neighbours; the scheme's stages compute the new rates --
    kick   v += a dt/2   (rho and u are closed by stages of their own, before the EOS needs them)

Fluid, solid and sink rows are integrated; walls are fixed dummy particles (or placed by their
prescribed motion) and a clamped solid's rows keep the zero velocity momentum gives them.

The next step's dt is the smallest of the limits below over every particle (one Allreduce MIN):

    dt_cfl   = C_cfl h / (c0 + |v|max)        acoustic CFL
    dt_visc  = 0.125 h^2 / nu                 viscous diffusion (Morris et al. 1997)
    dt_force = 0.25 sqrt(h / |a|max)          body and pressure forces
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .fields import CLAMPED, FLUID, SINK, SOLID


@njit(inline="always")
def integrated(k):
    """Whether rows of kind ``k`` are integrated (fluid, solid and sinks; a clamp's rows have a = 0)."""
    return k == FLUID or k == SOLID or k == CLAMPED or k == SINK


@njit(cache=True, parallel=True)
def kick_vector(q, rate, kind, n, dt):
    """q += rate dt on integrated rows (velocity; a tensor's columns too)."""
    dim = q.shape[1]
    for i in prange(n):
        if integrated(kind[i]):
            for d in range(dim):
                q[i, d] += rate[i, d] * dt


@njit(cache=True, parallel=True)
def kick_scalar(q, rate, kind, n, dt):
    """q += rate dt on integrated rows (density, internal energy)."""
    for i in prange(n):
        if integrated(kind[i]):
            q[i] += rate[i] * dt


@njit(cache=True, parallel=True)
def drift(x, v, kind, n, dt):
    """x += v dt on integrated rows; returns max |v| dt, how far the farthest of them moved."""
    dim = x.shape[1]
    v2max = 0.0
    for i in prange(n):
        if integrated(kind[i]):
            v2 = 0.0
            for d in range(dim):
                x[i, d] += v[i, d] * dt
                v2 += v[i, d] * v[i, d]
            v2max = max(v2max, v2)
    return np.sqrt(v2max) * dt


@njit(cache=True, parallel=True)
def max_speed_and_acceleration(v, a, kind, n):
    """(max |v|, max |a|) over integrated rows (over the threads: a max is the same however they split)."""
    vmax2 = 0.0
    amax2 = 0.0
    dim = v.shape[1]
    for i in prange(n):
        v2 = 0.0
        a2 = 0.0
        if integrated(kind[i]):
            for d in range(dim):
                v2 += v[i, d] * v[i, d]
                a2 += a[i, d] * a[i, d]
        vmax2 = max(vmax2, v2 if v2 >= 0.0 else 0.0)  # a NaN row is left out (the watchdog names it)
        amax2 = max(amax2, a2 if a2 >= 0.0 else 0.0)
    return np.sqrt(vmax2), np.sqrt(amax2)


def stable_dt(h: float, c0: float, vmax: float, amax: float, nu: float, cfl: float) -> dict[str, float]:
    """The three limits above, by name (inf where a limit does not apply)."""
    limits = {"cfl": cfl * h / (c0 + vmax)}
    limits["viscous"] = 0.125 * h * h / nu if nu > 0 else math.inf
    limits["force"] = 0.25 * math.sqrt(h / amax) if amax > 0 else math.inf
    return limits
