"""Closed-form solutions (the formulas of shared/reference/README.md)."""

from __future__ import annotations

import numpy as np


def taylor_green_velocity(x: np.ndarray, t: float, U: float, Re: float, L: float = 1.0) -> np.ndarray:
    """u = -U e^{bt} cos(2 pi x/L) sin(2 pi y/L), v = U e^{bt} sin(2 pi x/L) cos(2 pi y/L), b = -8 pi^2 / Re."""
    e = U * np.exp(-8.0 * np.pi**2 / Re * t)
    k = 2.0 * np.pi / L
    return np.stack([-e * np.cos(k * x[:, 0]) * np.sin(k * x[:, 1]),
                     e * np.sin(k * x[:, 0]) * np.cos(k * x[:, 1])], axis=1)


def taylor_green_decay(t: float, Re: float) -> float:
    """max|u|(t) / U = e^{bt}."""
    return float(np.exp(-8.0 * np.pi**2 / Re * t))


def poiseuille_velocity(y: np.ndarray, t: float, F: float, L: float, nu: float, terms: int = 400) -> np.ndarray:
    """Start-up of body-force driven flow between plates at y = 0 and L (Morris et al. 1997):

    u(y, t) = F y (L - y) / (2 nu) - sum_n 4 F L^2 / (nu pi^3 (2n+1)^3) sin((2n+1) pi y / L)
                                                 exp(-(2n+1)^2 pi^2 nu t / L^2)
    """
    u = F * y * (L - y) / (2.0 * nu)
    for n in range(terms):
        k = 2 * n + 1
        u = u - 4.0 * F * L**2 / (nu * np.pi**3 * k**3) * np.sin(k * np.pi * y / L) \
            * np.exp(-(k**2) * np.pi**2 * nu * t / L**2)
    return u


def couette_velocity(y: np.ndarray, t: float, V0: float, L: float, nu: float, terms: int = 400) -> np.ndarray:
    """Start-up of plane Couette flow, top plate y = L moving at V0:
    u = V0 y / L + sum_{n>=1} (2 V0 / (n pi)) (-1)^n sin(n pi y / L) exp(-nu n^2 pi^2 t / L^2)."""
    u = V0 * y / L
    for n in range(1, terms + 1):
        u = u + 2.0 * V0 / (n * np.pi) * (-1) ** n * np.sin(n * np.pi * y / L) * np.exp(-nu * n**2 * np.pi**2 * t / L**2)
    return u


def hydrostatic_pressure(y: np.ndarray, rho0: float, g: float, H: float) -> np.ndarray:
    """p = rho0 g (H - y)."""
    return rho0 * g * (H - y)


def layered_hydrostatic_pressure(y: np.ndarray, layers, g: float) -> np.ndarray:
    """p(y) = sum over the layers (lo, hi, rho0) above y of rho0 g (hi - max(y, lo)): each layer
    weighs on everything below it (a stack of liquids at rest, the top one's surface free)."""
    p = np.zeros_like(y, dtype=float)
    for lo, hi, rho0 in layers:
        p += rho0 * g * np.clip(hi - np.maximum(y, lo), 0.0, None)
    return p


def wavenumber(omega: float, depth: float, g: float = 9.81) -> float:
    """k of linear water waves, omega^2 = g k tanh(k d), by Newton's method from the deep-water k."""
    k = omega * omega / g
    for _ in range(50):
        f = g * k * np.tanh(k * depth) - omega * omega
        df = g * np.tanh(k * depth) + g * k * depth / np.cosh(k * depth) ** 2
        step = f / df
        k -= step
        if abs(step) < 1e-14 * k:
            break
    return float(k)


def biesel_height_over_stroke(k: float, depth: float) -> float:
    """Linear piston wavemaker theory (Biesel & Suquet 1951; Dean & Dalrymple 1991, eq. 6.19):
    the progressive wave's height over the piston's stroke, H / S = 2 (cosh 2kd - 1) / (sinh 2kd + 2kd)."""
    kd2 = 2.0 * k * depth
    return float(2.0 * (np.cosh(kd2) - 1.0) / (np.sinh(kd2) + kd2))
