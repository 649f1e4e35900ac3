"""Gravity softened by the SPH kernel itself (Price & Monaghan 2007, MNRAS 374, 1347, sec. 2).

A particle of mass m is a kernel-shaped cloud W(r, h), not a point, so the gravity it exerts is
that of the cloud: the mass inside radius r is m mu(q), q = r / h, with the enclosed fraction

    mu(q) = 4 pi sigma_3 int_0^q f(s) s^2 ds,   mu(q >= kappa) = 1,

(f the kernel's shape and sigma_3 its 3D normalisation, :mod:`sph_mpi.kernels`). The potential
and the field of a particle of unit mass, with G = 1:

    phi(r, h) = -psi(q) / h,      psi(q) = 1 / q                                 (q >= kappa),
                                  psi(q) = 1 / kappa + int_q^kappa mu(s) / s^2 ds (q < kappa),
    phi'(r, h) = mu(q) / r^2      (the acceleration of a test mass is -G m phi' r_hat),

and, for smoothing lengths that follow the density, the potential's change with h (the grad-h
term of Price & Monaghan 2007, eq. 27),

    d phi / d h = (psi(q) - mu(q) / q) / h^2    (0 for q >= kappa).

Outside the support the cloud is a point mass: the field is Newton's exactly, so the tree's
multipoles (:mod:`sph_mpi.physics.gravity_tree`) need no softening.

Why the kernel and not a Plummer sphere: the gas's pressure force and its gravity are then
resolved on the same scale, the condition for a collapse that fragments only where the Jeans
length says it should (Bate & Burkert 1997), and the field is Newtonian beyond kappa h instead
of approaching it only as r grows.

The kernel's shape f is a piecewise polynomial on [0, 1), [1, 2), [2, 3) (the quintic spline) or
one piece on [0, 2) (the Wendland kernels), so mu, psi and mu / q^2 are piecewise polynomials
with a few negative powers. Their coefficients are built here once, in Python, by exact
polynomial arithmetic on the kernel's pieces (the same on every rank); the njit evaluators take
them as arrays.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numba import njit, prange
from numpy.polynomial import polynomial as P

from ..fields import FLUID
from ..kernels import CUBIC_SPLINE, QUINTIC_SPLINE, WENDLAND_C2, WENDLAND_C4, get_kernel

LOW = -2  # the lowest power of q in any of the tables (mu / q^2 has a 1 / q^2 term)
DEGREE = 11  # the highest power: f of the Wendland C4 kernel has degree 8, so mu has degree 11


def _power(base: np.ndarray, k: int) -> np.ndarray:
    out = np.array([1.0])
    for _ in range(k):
        out = P.polymul(out, base)
    return out


def shape_pieces(code: int) -> list[tuple[float, float, np.ndarray]]:
    """The kernel's f as (lower, upper, coefficients in ascending powers of q) pieces, in 3D."""
    one_minus_half = np.array([1.0, -0.5])
    if code == CUBIC_SPLINE:
        return [(0.0, 1.0, np.array([1.0, 0.0, -1.5, 0.75])),
                (1.0, 2.0, 0.25 * _power(np.array([2.0, -1.0]), 3))]
    if code == WENDLAND_C2:
        return [(0.0, 2.0, P.polymul(_power(one_minus_half, 4), [1.0, 2.0]))]
    if code == WENDLAND_C4:
        return [(0.0, 2.0, P.polymul(_power(one_minus_half, 6), [1.0, 3.0, 35.0 / 12.0]))]
    if code == QUINTIC_SPLINE:
        a, b, c = (_power(np.array([k, -1.0]), 5) for k in (3.0, 2.0, 1.0))
        return [(0.0, 1.0, P.polyadd(P.polysub(a, 6.0 * b), 15.0 * c)),
                (1.0, 2.0, P.polysub(a, 6.0 * b)), (2.0, 3.0, a)]
    raise ValueError(f"no softening for kernel code {code}")


def _laurent(coefficients: np.ndarray, shift: int) -> np.ndarray:
    """Ascending coefficients of q^shift * poly as a row of powers LOW..DEGREE."""
    row = np.zeros(DEGREE - LOW + 1)
    for k, c in enumerate(coefficients):
        if c != 0.0:
            row[k + shift - LOW] += c
    return row


@dataclass(frozen=True)
class Softening:
    """One kernel's softening tables: piece bounds and, per piece, the Laurent coefficients
    (powers LOW..DEGREE) of mu(q), of mu(q) / q^2 (the field) and of psi(q) (the potential)."""

    kappa: float
    bounds: np.ndarray  # upper bound of each piece (the last is kappa)
    enclosed: np.ndarray  # pieces x powers: mu
    field: np.ndarray  # pieces x powers: mu / q^2
    potential: np.ndarray  # pieces x powers: psi

    @classmethod
    @lru_cache(maxsize=None)  # once per kernel: the tree is built every step
    def of(cls, kernel_name: str) -> Softening:
        k = get_kernel(kernel_name, 3)
        pieces = shape_pieces(k.code)
        mu, field = [], []
        below = 0.0  # mu at the piece's lower bound
        for lower, upper, f in pieces:
            antiderivative = P.polyint(P.polymul(f, [0.0, 0.0, 4.0 * np.pi * k.sigma]))
            poly = P.polyadd(antiderivative, [below - P.polyval(lower, antiderivative)])
            below = P.polyval(upper, poly)
            mu.append(_laurent(poly, 0))
            field.append(_laurent(poly, -2))
        # psi from the outside in: psi(q) = psi(b) + A(b) - A(q), A the antiderivative of mu / q^2
        potential = [None] * len(pieces)
        psi_upper = 1.0 / k.kappa
        for p in range(len(pieces) - 1, -1, -1):
            lower, upper, _f = pieces[p]
            anti = np.zeros(DEGREE - LOW + 1)
            for i, c in enumerate(field[p]):
                power = i + LOW
                if c == 0.0:
                    continue
                if power == -1:
                    raise ArithmeticError("a 1/q term in the field would make the potential a logarithm")
                anti[power + 1 - LOW] += c / (power + 1)
            psi = -anti
            psi[0 - LOW] += psi_upper + _laurent_value(anti, upper)
            potential[p] = psi
            psi_upper = _laurent_value(psi, lower) if lower > 0.0 else np.nan
        return cls(k.kappa, np.array([b for _, b, _ in pieces]), np.array(mu), np.array(field),
                   np.array(potential))


def _laurent_value(row: np.ndarray, q: float) -> float:
    return float(sum(c * q ** (i + LOW) for i, c in enumerate(row) if c != 0.0))


@njit(cache=True, inline="always")
def _evaluate(table, bounds, q):
    """sum_p c_p q^p over the piece of q (Horner's rule on the powers >= 0, then q^-1, q^-2)."""
    piece = 0
    while piece < bounds.shape[0] - 1 and q >= bounds[piece]:
        piece += 1
    row = table[piece]
    s = 0.0
    for i in range(row.shape[0] - 1, -LOW - 1, -1):
        s = s * q + row[i]
    if row[0] != 0.0 or row[1] != 0.0:
        iq = 1.0 / q
        s += (row[1] + row[0] * iq) * iq
    return s


@njit(cache=True, inline="always")
def field_over_r(r, h, kappa, bounds, field):
    """phi'(r, h) / r: the softened field of a unit mass at distance r, divided by r, so that
    the acceleration is -G m (field_over_r) (x_i - x_j). 1 / r^3 beyond kappa h; 0 at r = 0."""
    if r >= kappa * h:
        return 1.0 / (r * r * r)
    if r == 0.0:
        return 0.0
    return _evaluate(field, bounds, r / h) / (h * h * r)


@njit(cache=True, inline="always")
def potential(r, h, kappa, bounds, psi):
    """phi(r, h) of a unit mass: -1 / r beyond kappa h, -psi(q) / h inside (finite at r = 0)."""
    if r >= kappa * h:
        return -1.0 / r
    if r == 0.0:
        return -psi[0, -LOW] / h
    return -_evaluate(psi, bounds, r / h) / h


@njit(cache=True, inline="always")
def potential_h_slope(r, h, kappa, bounds, psi, mu):
    """d phi / d h (r, h) = (psi(q) - mu(q) / q) / h^2: the grad-h term; 0 beyond kappa h."""
    if r >= kappa * h:
        return 0.0
    if r == 0.0:
        return psi[0, -LOW] / (h * h)
    q = r / h
    return (_evaluate(psi, bounds, q) - _evaluate(mu, bounds, q) / q) / (h * h)


@njit(cache=True, inline="always")
def pair_field(r, hi, hj, kappa, bounds, field, psi):
    """The pair's field over r and potential per unit mass, symmetrised in the two smoothing
    lengths (Price & Monaghan 2007, eq. 11): [phi'(r, h_i) + phi'(r, h_j)] / (2 r) and
    [phi(r, h_i) + phi(r, h_j)] / 2. Beyond both supports, Newton's with one division."""
    if r >= kappa * max(hi, hj):
        ir = 1.0 / r
        return ir * ir * ir, -ir
    return (0.5 * (field_over_r(r, hi, kappa, bounds, field) + field_over_r(r, hj, kappa, bounds, field)),
            pair_potential(r, hi, hj, kappa, bounds, psi))


@njit(cache=True, inline="always")
def pair_potential(r, hi, hj, kappa, bounds, psi):
    """The potential per unit mass of :func:`pair_field` alone, the same number: for the sums that
    need no field (a sink candidate's self-energy), half the table lookups."""
    if r >= kappa * max(hi, hj):
        return -(1.0 / r)
    return 0.5 * (potential(r, hi, kappa, bounds, psi) + potential(r, hj, kappa, bounds, psi))


@njit(cache=True, parallel=True)
def softening_grad_h(x, m, h, rho, kind, start, nbr, n, kappa, bounds, psi, mu, G, gz):
    """gz_i = (G / 2) zeta_i of fluid rows [0, n) over their neighbours in the gather view (itself
    included), the grad-h term of softened gravity with adaptive h (Price & Monaghan 2007, eqs. 26-27):

        zeta_i = (dh_i / drho_i) sum_j m_j d phi(r_ij, h_i) / d h_i,   dh / drho = -h / (3 rho),

    which enters the force beside the pressure, -sum_j m_j [(G / 2) zeta_i / Omega_i grad_i W(h_i)
    + (G / 2) zeta_j / Omega_j grad_i W(h_j)], so that the softening's change with h does work
    and the energy with the particles' own clouds, (G / 2) sum_i sum_j m_i m_j phi_ij, is kept."""
    for i in prange(n):
        if kind[i] != FLUID:
            gz[i] = 0.0
            continue
        hi = h[i]
        s = 0.0
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            if kind[j] != FLUID:
                continue  # a sink's softening is its own (sph_mpi.sinks), fixed, with no grad-h term
            dx, dy, dz = x[i, 0] - x[j, 0], x[i, 1] - x[j, 1], x[i, 2] - x[j, 2]
            s += m[j] * potential_h_slope(np.sqrt(dx * dx + dy * dy + dz * dz), hi, kappa, bounds, psi, mu)
        gz[i] = 0.5 * G * (-hi / (3.0 * rho[i])) * s
