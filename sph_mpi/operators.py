"""The particle approximation of a field and of its derivatives, for any field.

With V_j = m_j / rho_j, r_ij = r_i - r_j, e_ij = r_ij / |r_ij| and grad_i W_ij = W'(r_ij) e_ij:

    interpolation        A_i             = sum_j V_j A_j W_ij
    gradient, difference grad A_i        = - sum_j V_j A_ij grad_i W_ij,         A_ij = A_i - A_j
    gradient, symmetric  (grad B / rho)_i = sum_j m_j (B_i / rho_i^2 + B_j / rho_j^2) grad_i W_ij
    divergence, diff.    div A_i         = - sum_j V_j A_ij . grad_i W_ij
    divergence, symm.    (div B / rho)_i = sum_j m_j (B_i / rho_i^2 + B_j / rho_j^2) . grad_i W_ij
    Laplacian            lap A_i         = 2 sum_j V_j A_ij / r_ij  grad_i W_ij . e_ij
    Hessian              (grad grad A)_i = sum_j V_j A_ij / r_ij [(d + 2) e_ij (x) grad_i W_ij
                                                                  - I grad_i W_ij . e_ij]

These are the SPH course notes' formulas (shared seed). The notes write the difference forms
with "grad W_ij" meaning grad_j W_ij = -grad_i W_ij; here every gradient is grad_i, so the minus
sign is explicit. ``corrected=True`` multiplies the difference gradient and divergence by the
inverse of L_i = - sum_j V_j r_ij (x) grad_i W_ij (Bonet & Lok 1999), which makes them exact
for linear fields at any particle, near a free surface too.

All functions compute the owned rows [0, n_owned) of a :class:`~sph_mpi.neighbours.NeighbourList`,
from its gather view (:meth:`~sph_mpi.neighbours.NeighbourList.full`).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .kernels import Kernel, shape, shape_slope


@njit(cache=True)
def _interpolate(x, m, rho, a, start, nbr, code, dim, sigma, h, out):
    fac = sigma / h**dim
    for i in range(out.shape[0]):
        s = 0.0
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            r2 = 0.0
            for d in range(dim):
                dx = x[i, d] - x[j, d]
                r2 += dx * dx
            s += m[j] / rho[j] * a[j] * fac * shape(code, dim, np.sqrt(r2) / h)
        out[i] = s


@njit(cache=True)
def _correction_matrix(x, m, rho, start, nbr, code, dim, sigma, h, out):
    """L_i = - sum_j V_j r_ij (x) grad_i W_ij (Bonet & Lok 1999)."""
    fac = sigma / h ** (dim + 1)
    for i in range(out.shape[0]):
        L = out[i]
        L[:, :] = 0.0
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            r2 = 0.0
            for d in range(dim):
                dx = x[i, d] - x[j, d]
                r2 += dx * dx
            if r2 == 0.0:
                continue
            r = np.sqrt(r2)
            g = fac * shape_slope(code, dim, r / h) / r  # grad_i W = g r_ij
            vj = m[j] / rho[j]
            for a in range(dim):
                for b in range(dim):
                    L[a, b] -= vj * (x[i, a] - x[j, a]) * g * (x[i, b] - x[j, b])


@njit(cache=True)
def _gradient_difference(x, m, rho, a, start, nbr, code, dim, sigma, h, out):
    fac = sigma / h ** (dim + 1)
    for i in range(out.shape[0]):
        for d in range(dim):
            out[i, d] = 0.0
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            r2 = 0.0
            for d in range(dim):
                dx = x[i, d] - x[j, d]
                r2 += dx * dx
            if r2 == 0.0:
                continue
            r = np.sqrt(r2)
            g = fac * shape_slope(code, dim, r / h) / r
            c = -m[j] / rho[j] * (a[i] - a[j]) * g
            for d in range(dim):
                out[i, d] += c * (x[i, d] - x[j, d])


@njit(cache=True)
def _gradient_symmetric(x, m, rho, b, start, nbr, code, dim, sigma, h, out):
    fac = sigma / h ** (dim + 1)
    for i in range(out.shape[0]):
        for d in range(dim):
            out[i, d] = 0.0
        bi = b[i] / (rho[i] * rho[i])
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            r2 = 0.0
            for d in range(dim):
                dx = x[i, d] - x[j, d]
                r2 += dx * dx
            if r2 == 0.0:
                continue
            r = np.sqrt(r2)
            g = fac * shape_slope(code, dim, r / h) / r
            c = m[j] * (bi + b[j] / (rho[j] * rho[j])) * g
            for d in range(dim):
                out[i, d] += c * (x[i, d] - x[j, d])
        for d in range(dim):
            out[i, d] *= rho[i]


@njit(cache=True)
def _divergence_difference(x, m, rho, a, start, nbr, code, dim, sigma, h, out):
    fac = sigma / h ** (dim + 1)
    for i in range(out.shape[0]):
        s = 0.0
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            r2 = 0.0
            dot = 0.0
            for d in range(dim):
                dx = x[i, d] - x[j, d]
                r2 += dx * dx
                dot += (a[i, d] - a[j, d]) * dx
            if r2 == 0.0:
                continue
            r = np.sqrt(r2)
            s -= m[j] / rho[j] * dot * fac * shape_slope(code, dim, r / h) / r
        out[i] = s


@njit(cache=True)
def _divergence_symmetric(x, m, rho, b, start, nbr, code, dim, sigma, h, out):
    fac = sigma / h ** (dim + 1)
    for i in range(out.shape[0]):
        s = 0.0
        ri2 = rho[i] * rho[i]
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            r2 = 0.0
            dot = 0.0
            rj2 = rho[j] * rho[j]
            for d in range(dim):
                dx = x[i, d] - x[j, d]
                r2 += dx * dx
                dot += (b[i, d] / ri2 + b[j, d] / rj2) * dx
            if r2 == 0.0:
                continue
            r = np.sqrt(r2)
            s += m[j] * dot * fac * shape_slope(code, dim, r / h) / r
        out[i] = s * rho[i]


@njit(cache=True)
def _laplacian(x, m, rho, a, start, nbr, code, dim, sigma, h, out):
    fac = sigma / h ** (dim + 1)
    for i in range(out.shape[0]):
        s = 0.0
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            r2 = 0.0
            for d in range(dim):
                dx = x[i, d] - x[j, d]
                r2 += dx * dx
            if r2 == 0.0:
                continue
            r = np.sqrt(r2)
            # grad_i W_ij . e_ij = W'(r)
            s += 2.0 * m[j] / rho[j] * (a[i] - a[j]) / r * fac * shape_slope(code, dim, r / h)
        out[i] = s


@njit(cache=True)
def _hessian(x, m, rho, a, start, nbr, code, dim, sigma, h, out):
    fac = sigma / h ** (dim + 1)
    for i in range(out.shape[0]):
        out[i, :, :] = 0.0
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            r2 = 0.0
            for d in range(dim):
                dx = x[i, d] - x[j, d]
                r2 += dx * dx
            if r2 == 0.0:
                continue
            r = np.sqrt(r2)
            dw = fac * shape_slope(code, dim, r / h)  # grad_i W . e = W'(r); grad_i W = W' e
            c = m[j] / rho[j] * (a[i] - a[j]) / r * dw
            for p in range(dim):
                ep = (x[i, p] - x[j, p]) / r
                for q in range(dim):
                    eq = (x[i, q] - x[j, q]) / r
                    out[i, p, q] += (dim + 2.0) * c * ep * eq
                out[i, p, p] -= c


def _gather(nl):
    full = nl.full()  # every neighbour of a row in one place, in canonical order
    return full.start, full.nbr


def _args(kernel: Kernel, nl, x, m, rho, h):
    return (np.ascontiguousarray(x, dtype=np.float64), np.ascontiguousarray(m, dtype=np.float64),
            np.ascontiguousarray(rho, dtype=np.float64)), (*_gather(nl), kernel.code, kernel.dim,
                                                           kernel.sigma, float(h))


def interpolate(kernel, nl, x, m, rho, a, h, n=None):
    """A_i = sum_j V_j A_j W_ij for the first n rows (default: every query row of ``nl``)."""
    n = nl.n_owned if n is None else n
    (x, m, rho), k = _args(kernel, nl, x, m, rho, h)
    out = np.empty(n)
    _interpolate(x, m, rho, np.ascontiguousarray(a, dtype=np.float64), *k, out)
    return out


def correction_matrices(kernel, nl, x, m, rho, h):
    """Inverse of L_i = - sum_j V_j r_ij (x) grad_i W_ij, shape (n, d, d). A row whose
    neighbours do not span d dimensions (|det L| < 1e-6: none, or a line of them) gets the
    identity, no correction, instead of an inverse that does not exist."""
    n = nl.n_owned
    (x, m, rho), k = _args(kernel, nl, x, m, rho, h)
    out = np.empty((n, kernel.dim, kernel.dim))
    _correction_matrix(x, m, rho, *k, out)
    singular = np.abs(np.linalg.det(out)) < 1e-6
    out[singular] = np.eye(kernel.dim)
    return np.linalg.inv(out)


def gradient(kernel, nl, x, m, rho, a, h, form="difference", corrected=False):
    """grad A for a scalar field: ``form`` 'difference' or 'symmetric' (see the module docstring)."""
    n = nl.n_owned
    (x, m, rho), k = _args(kernel, nl, x, m, rho, h)
    a = np.ascontiguousarray(a, dtype=np.float64)
    out = np.empty((n, kernel.dim))
    if form == "difference":
        _gradient_difference(x, m, rho, a, *k, out)
        if corrected:
            out = np.einsum("iab,ib->ia", correction_matrices(kernel, nl, x, m, rho, h), out)
    elif form == "symmetric":
        if corrected:
            raise ValueError("the symmetric form has no linear correction (it conserves momentum instead)")
        _gradient_symmetric(x, m, rho, a, *k, out)
    else:
        raise ValueError(f"unknown form {form!r}: 'difference' or 'symmetric'")
    return out


def divergence(kernel, nl, x, m, rho, a, h, form="difference", corrected=False):
    """div A for a vector field of shape (rows, dim)."""
    n = nl.n_owned
    (x, m, rho), k = _args(kernel, nl, x, m, rho, h)
    a = np.ascontiguousarray(a, dtype=np.float64)
    out = np.empty(n)
    if form == "difference":
        if corrected:
            # div A = trace(L^-1 G), G_ab = - sum_j V_j (A_ij)_b (grad_i W_ij)_a
            comps = np.stack([gradient(kernel, nl, x, m, rho, a[:, c], h) for c in range(kernel.dim)], axis=2)
            Linv = correction_matrices(kernel, nl, x, m, rho, h)
            out = np.einsum("iab,ibc->iac", Linv, comps).trace(axis1=1, axis2=2)
        else:
            _divergence_difference(x, m, rho, a, *k, out)
    elif form == "symmetric":
        _divergence_symmetric(x, m, rho, a, *k, out)
    else:
        raise ValueError(f"unknown form {form!r}: 'difference' or 'symmetric'")
    return out


def laplacian(kernel, nl, x, m, rho, a, h):
    """lap A_i = 2 sum_j V_j A_ij / r_ij grad_i W_ij . e_ij."""
    n = nl.n_owned
    (x, m, rho), k = _args(kernel, nl, x, m, rho, h)
    out = np.empty(n)
    _laplacian(x, m, rho, np.ascontiguousarray(a, dtype=np.float64), *k, out)
    return out


def hessian(kernel, nl, x, m, rho, a, h):
    """The (d + 2) form of the Hessian, shape (rows, dim, dim)."""
    n = nl.n_owned
    (x, m, rho), k = _args(kernel, nl, x, m, rho, h)
    out = np.empty((n, kernel.dim, kernel.dim))
    _hessian(x, m, rho, np.ascontiguousarray(a, dtype=np.float64), *k, out)
    return out
