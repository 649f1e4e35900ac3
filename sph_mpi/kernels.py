"""Smoothing kernels W(r, h) = sigma_d / h^d f(q), q = r / h, with compact support q < kappa.

| kernel        | code | kappa | f(q)                                                             |
|---------------|------|-------|------------------------------------------------------------------|
| cubic_spline  | 0    | 2     | 1 - 3/2 q^2 + 3/4 q^3 (q < 1);  (2 - q)^3 / 4 (1 <= q < 2)        |
| quintic_spline| 1    | 3     | (3-q)^5 - 6 (2-q)^5 + 15 (1-q)^5, each term only where positive  |
| wendland_c2   | 2    | 2     | (1 - q/2)^4 (2 q + 1)           [1D: (1 - q/2)^3 (3/2 q + 1)]      |
| wendland_c4   | 3    | 2     | (1 - q/2)^6 (35/12 q^2 + 3 q + 1) [1D: (1 - q/2)^5 (2 q^2 + 5/2 q + 1)] |

sigma_d normalises each to unit integral (Monaghan 1992; Morris 1996; Wendland 1995 as scaled
by Dehnen & Aly 2012 to support 2h). The gradient is grad_i W_ij = sigma_d / h^(d+1) f'(q) e_ij
with e_ij = (r_i - r_j) / |r_i - r_j|.

The hot loops select a kernel by its integer code (``shape``/``shape_slope`` are inlined into
every pair loop): numba cannot cache a function that takes another jitted function as an
argument, and the branch on a loop-invariant code is free next to the arithmetic.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

CUBIC_SPLINE, QUINTIC_SPLINE, WENDLAND_C2, WENDLAND_C4 = 0, 1, 2, 3

_SIGMA = {
    CUBIC_SPLINE: {1: 2.0 / 3.0, 2: 10.0 / (7.0 * math.pi), 3: 1.0 / math.pi},
    QUINTIC_SPLINE: {1: 1.0 / 120.0, 2: 7.0 / (478.0 * math.pi), 3: 1.0 / (120.0 * math.pi)},
    WENDLAND_C2: {1: 5.0 / 8.0, 2: 7.0 / (4.0 * math.pi), 3: 21.0 / (16.0 * math.pi)},
    WENDLAND_C4: {1: 3.0 / 4.0, 2: 9.0 / (4.0 * math.pi), 3: 495.0 / (256.0 * math.pi)},
}
_KAPPA = {CUBIC_SPLINE: 2.0, QUINTIC_SPLINE: 3.0, WENDLAND_C2: 2.0, WENDLAND_C4: 2.0}


@dataclass(frozen=True)
class Kernel:
    """A kernel's identity and constants; the arithmetic lives in the njit functions below."""

    name: str
    code: int
    dim: int

    @property
    def kappa(self) -> float:
        """Support radius in units of h."""
        return _KAPPA[self.code]

    @property
    def sigma(self) -> float:
        """Normalisation sigma_d (W = sigma_d / h^d f(q))."""
        return _SIGMA[self.code][self.dim]

    def support(self, h: float) -> float:
        return self.kappa * h

    def w(self, r, h):
        """W(r, h) for an array of distances (numpy; for tests and post-processing)."""
        r = np.asarray(r, dtype=np.float64)
        out = np.empty(r.size)
        _w_many(self.code, self.dim, self.sigma, float(h), r.ravel(), out)
        return out.reshape(r.shape)

    def dw_dr(self, r, h):
        """dW/dr (r, h) for an array of distances."""
        r = np.asarray(r, dtype=np.float64)
        out = np.empty(r.size)
        _dw_many(self.code, self.dim, self.sigma, float(h), r.ravel(), out)
        return out.reshape(r.shape)


KERNELS = {"cubic_spline": CUBIC_SPLINE, "quintic_spline": QUINTIC_SPLINE,
           "wendland_c2": WENDLAND_C2, "wendland_c4": WENDLAND_C4}


def get_kernel(name: str, dim: int) -> Kernel:
    if name not in KERNELS:
        raise ValueError(f"unknown kernel {name!r}; known: {', '.join(KERNELS)}")
    if dim not in (1, 2, 3):
        raise ValueError(f"dimension must be 1, 2 or 3, not {dim}")
    return Kernel(name, KERNELS[name], dim)


@njit(cache=True, inline="always")
def shape(code, dim, q):
    """f(q), the kernel's shape function (W = sigma_d / h^d f(q))."""
    if code == WENDLAND_C2:
        if q >= 2.0:
            return 0.0
        t = 1.0 - 0.5 * q
        if dim == 1:
            return t * t * t * (1.5 * q + 1.0)
        t2 = t * t
        return t2 * t2 * (2.0 * q + 1.0)
    if code == CUBIC_SPLINE:
        if q >= 2.0:
            return 0.0
        if q < 1.0:
            return 1.0 - 1.5 * q * q + 0.75 * q * q * q
        t = 2.0 - q
        return 0.25 * t * t * t
    if code == WENDLAND_C4:
        if q >= 2.0:
            return 0.0
        t = 1.0 - 0.5 * q
        if dim == 1:
            t5 = t * t * t * t * t
            return t5 * (2.0 * q * q + 2.5 * q + 1.0)
        t2 = t * t
        return t2 * t2 * t2 * (35.0 / 12.0 * q * q + 3.0 * q + 1.0)
    # quintic spline
    if q >= 3.0:
        return 0.0
    a = 3.0 - q
    s = a * a * a * a * a
    if q < 2.0:
        b = 2.0 - q
        s -= 6.0 * b * b * b * b * b
        if q < 1.0:
            c = 1.0 - q
            s += 15.0 * c * c * c * c * c
    return s


@njit(cache=True, inline="always")
def _wendland_slope_over_q(code, dim, q):
    """f'(q) / q of the Wendland kernels, inside the support (q < 2): a polynomial."""
    t = 1.0 - 0.5 * q
    if code == WENDLAND_C2:
        if dim == 1:
            return -3.0 * t * t
        return -5.0 * t * t * t
    if dim == 1:
        t4 = t * t * t * t
        return -3.5 * t4 * (1.0 + 2.0 * q)
    t5 = t * t * t * t * t
    return -(14.0 / 3.0) * t5 * (1.0 + 2.5 * q)


@njit(cache=True, inline="always")
def shape_slope(code, dim, q):
    """f'(q) = df/dq (grad W = sigma_d / h^(d+1) f'(q) e_ij). Zero at q = 0 for every kernel."""
    if code == WENDLAND_C2 or code == WENDLAND_C4:
        if q >= 2.0:
            return 0.0
        return q * _wendland_slope_over_q(code, dim, q)
    if code == CUBIC_SPLINE:
        if q >= 2.0:
            return 0.0
        if q < 1.0:
            return -3.0 * q + 2.25 * q * q
        t = 2.0 - q
        return -0.75 * t * t
    if q >= 3.0:
        return 0.0
    a = 3.0 - q
    s = -5.0 * a * a * a * a
    if q < 2.0:
        b = 2.0 - q
        s += 30.0 * b * b * b * b
        if q < 1.0:
            c = 1.0 - q
            s -= 75.0 * c * c * c * c
    return s


@njit(cache=True, inline="always")
def slope_over_q(code, dim, q):
    """f'(q) / q, for q > 0: grad_i W_ij = sigma_d / h^(d+2) (f'(q) / q) r_ij.

    The pair loops take the gradient in this form because for the Wendland kernels f'(q) / q is
    a polynomial: the division by r that grad W = W'(r) r_ij / r costs per pair is gone (a
    division is as slow as the rest of a kernel evaluation). The splines divide where they must.
    """
    if code == WENDLAND_C2 or code == WENDLAND_C4:
        if q >= 2.0:
            return 0.0
        return _wendland_slope_over_q(code, dim, q)
    if code == CUBIC_SPLINE and q < 1.0:
        return -3.0 + 2.25 * q
    return shape_slope(code, dim, q) / q


@njit(cache=True)
def _w_many(code, dim, sigma, h, r, out):
    fac = sigma / h**dim
    for i in range(r.shape[0]):
        out[i] = fac * shape(code, dim, r[i] / h)


@njit(cache=True)
def _dw_many(code, dim, sigma, h, r, out):
    fac = sigma / h ** (dim + 1)
    for i in range(r.shape[0]):
        out[i] = fac * shape_slope(code, dim, r[i] / h)
