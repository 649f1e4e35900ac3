"""The exact solution of the Riemann problem for an ideal gas (Toro 2009, chapter 4).

    rho, u, p = riemann(x, t, left=(rho_L, u_L, p_L), right=(rho_R, u_R, p_R), gamma=1.4, x0=0.5)

The star-region pressure solves f_L(p) + f_R(p) + u_R - u_L = 0 by Newton iteration, where f_K
is the shock (p > p_K) or rarefaction (p <= p_K) branch; the solution is then sampled at
s = (x - x0) / t. For Sod's problem (1, 0, 1 | 0.125, 0, 0.1), gamma 1.4: p* = 0.30313,
u* = 0.92745, rho*_L = 0.42632, rho*_R = 0.26557 (Toro's table 4.2).
"""

from __future__ import annotations

import math

import numpy as np


def _f(p, rho, pk, ck, g):
    """f_K(p) and its derivative (Toro eq. 4.6-4.7)."""
    if p > pk:  # shock
        A, B = 2.0 / ((g + 1.0) * rho), (g - 1.0) / (g + 1.0) * pk
        sq = math.sqrt(A / (p + B))
        return (p - pk) * sq, sq * (1.0 - 0.5 * (p - pk) / (p + B))
    r = p / pk  # rarefaction
    return 2.0 * ck / (g - 1.0) * (r ** ((g - 1.0) / (2.0 * g)) - 1.0), r ** (-(g + 1.0) / (2.0 * g)) / (rho * ck)


def star_state(left, right, gamma):
    """(p*, u*) of the star region."""
    (rl, ul, pl), (rr, ur, pr) = left, right
    cl, cr = math.sqrt(gamma * pl / rl), math.sqrt(gamma * pr / rr)
    if 2.0 * (cl + cr) / (gamma - 1.0) <= ur - ul:
        raise ValueError("the initial states generate a vacuum")
    p = max(1e-12, 0.5 * (pl + pr) - 0.125 * (ur - ul) * (rl + rr) * (cl + cr))  # PV guess
    for _ in range(100):
        fl, dl = _f(p, rl, pl, cl, gamma)
        fr, dr = _f(p, rr, pr, cr, gamma)
        new = max(1e-12, p - (fl + fr + ur - ul) / (dl + dr))
        if abs(new - p) < 1e-14 * (new + p):
            p = new
            break
        p = new
    fl, _ = _f(p, rl, pl, cl, gamma)
    fr, _ = _f(p, rr, pr, cr, gamma)
    return p, 0.5 * (ul + ur) + 0.5 * (fr - fl)


def riemann(x, t, left, right, gamma=1.4, x0=0.5):
    """Density, velocity and pressure at positions x and time t > 0."""
    x = np.asarray(x, dtype=float)
    (rl, ul, pl), (rr, ur, pr) = left, right
    g = gamma
    cl, cr = math.sqrt(g * pl / rl), math.sqrt(g * pr / rr)
    ps, us = star_state(left, right, g)
    s = (x - x0) / t
    rho, u, p = np.empty_like(s), np.empty_like(s), np.empty_like(s)
    gm = (g - 1.0) / (g + 1.0)
    for side in (-1, 1):
        rk, uk, pk, ck = (rl, ul, pl, cl) if side < 0 else (rr, ur, pr, cr)
        sel = (s < us) if side < 0 else (s >= us)
        ss = s[sel]
        if ps > pk:  # shock on this side
            rho_star = rk * (ps / pk + gm) / (gm * ps / pk + 1.0)
            speed = uk + side * ck * math.sqrt((g + 1.0) / (2.0 * g) * ps / pk + (g - 1.0) / (2.0 * g))
            out = side * (ss - speed) > 0  # beyond the shock: the undisturbed state
            r_, u_, p_ = np.where(out, rk, rho_star), np.where(out, uk, us), np.where(out, pk, ps)
        else:  # rarefaction on this side
            rho_star = rk * (ps / pk) ** (1.0 / g)
            c_star = ck * (ps / pk) ** ((g - 1.0) / (2.0 * g))
            head, tail = uk + side * ck, us + side * c_star
            out = side * (ss - head) > 0
            star = side * (ss - tail) < 0
            # inside the fan (Toro 4.56 / 4.63)
            fan_u = 2.0 / (g + 1.0) * (-side * ck + (g - 1.0) / 2.0 * uk + ss)
            fan_c = 2.0 / (g + 1.0) * ck - side * (g - 1.0) / (g + 1.0) * (uk - ss)
            fan_rho = rk * np.maximum(fan_c / ck, 0.0) ** (2.0 / (g - 1.0))
            fan_p = pk * np.maximum(fan_c / ck, 0.0) ** (2.0 * g / (g - 1.0))
            r_ = np.where(out, rk, np.where(star, rho_star, fan_rho))
            u_ = np.where(out, uk, np.where(star, us, fan_u))
            p_ = np.where(out, pk, np.where(star, ps, fan_p))
        rho[sel], u[sel], p[sel] = r_, u_, p_
    return rho, u, p
