"""Self-gravity in a periodic box by a particle mesh (Hockney & Eastwood 1988, ch. 5-8).

In a periodic box the potential obeys Poisson's equation with the mean density taken out,

    del^2 phi = 4 pi G (rho - rho_mean),

which is Jeans's "swindle" made exact: a uniform periodic medium feels no force, and a
perturbation of wavenumber k feels -4 pi G rho_k / k^2. On a mesh of n^3 cells:

1. the masses are assigned to the mesh by cloud-in-cell (each to its 8 nearest cell centres,
   linearly weighted), in the order the caller gives them;
2. the potential's Fourier transform is phi_k = -4 pi G rho_k / (k^2 W(k)^2), W the assignment's
   window (prod over the axes of sinc^2(k_a dx / 2)), divided out twice, once for the assignment and
   once for the interpolation back, so a resolved mode is neither smoothed nor weakened;
3. the field a_k = -i k phi_k (spectral: exact for every mode the mesh holds) goes back to real
   space and is interpolated to the particles by the same cloud-in-cell weights (momentum is
   kept: the assignment and the interpolation are one operator and its transpose).

The mesh's cell is its softening: structure finer than a few cells is not resolved, which is the
point of a mesh for the long waves of a Jeans test, not for a collapse (the tree is for that).
Every rank that runs this with the same particles in the same order gets the same bits.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def _corners(x, lo, dx, n, cells, weights):
    """The 8 cells (periodic) nearest x and their cloud-in-cell weights, into cells (8 x 3) and weights (8)."""
    k = 0
    i0 = np.empty(3, np.int64)
    f = np.empty(3)
    for d in range(3):
        s = (x[d] - lo[d]) / dx[d] - 0.5  # in units of cells, from the first cell's centre
        fl = np.floor(s)
        i0[d] = int(fl) % n[d]
        f[d] = s - fl
    for a in range(2):
        wa = f[0] if a else 1.0 - f[0]
        for b in range(2):
            wb = f[1] if b else 1.0 - f[1]
            for c in range(2):
                cells[k, 0], cells[k, 1], cells[k, 2] = (i0[0] + a) % n[0], (i0[1] + b) % n[1], (i0[2] + c) % n[2]
                weights[k] = wa * wb * (f[2] if c else 1.0 - f[2])
                k += 1


@njit(cache=True)
def assign(x, m, lo, dx, n, rho):
    """rho[mesh] += m / cell volume by cloud-in-cell, the particles in their order."""
    vol = dx[0] * dx[1] * dx[2]
    cells, weights = np.empty((8, 3), np.int64), np.empty(8)
    for p in range(x.shape[0]):
        _corners(x[p], lo, dx, n, cells, weights)
        for k in range(8):
            rho[cells[k, 0], cells[k, 1], cells[k, 2]] += m[p] * weights[k] / vol


@njit(cache=True)
def interpolate(x, lo, dx, n, field, out):
    """out[p] = the mesh's field at particle p by the same cloud-in-cell weights."""
    comps = field.shape[0]
    cells, weights = np.empty((8, 3), np.int64), np.empty(8)
    for p in range(x.shape[0]):
        _corners(x[p], lo, dx, n, cells, weights)
        for c in range(comps):
            out[p, c] = 0.0
        for k in range(8):
            for c in range(comps):
                out[p, c] += weights[k] * field[c, cells[k, 0], cells[k, 1], cells[k, 2]]


def mesh_field(x, m, lo, hi, cells, G, at=None):
    """(accelerations, potentials) at the particles (or at the points ``at``) in the periodic box
    [lo, hi) on a mesh of ``cells`` cells per axis (the module docstring's steps). The mesh should
    have at most half as many cells along an axis as there are particles: finer, the lattice's own
    grain is divided by the window and comes back as noise."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    n = np.asarray(cells, np.int64)
    if n.shape != (3,) or np.any(n < 2):
        raise ValueError(f"a mesh needs at least 2 cells along each of 3 axes, not {cells}")
    dx = (hi - lo) / n
    rho = np.zeros(tuple(n))
    assign(np.ascontiguousarray(x), np.ascontiguousarray(m), lo, dx, n, rho)
    rho_k = np.fft.rfftn(rho)
    k = [2.0 * np.pi * np.fft.fftfreq(int(n[d]), d=dx[d]) for d in range(2)]
    k.append(2.0 * np.pi * np.fft.rfftfreq(int(n[2]), d=dx[2]))
    kx, ky, kz = np.meshgrid(*k, indexing="ij")
    k2 = kx * kx + ky * ky + kz * kz
    window = np.ones_like(k2)
    for kd, h in zip((kx, ky, kz), dx):
        window *= np.sinc(kd * h / (2.0 * np.pi)) ** 2  # np.sinc(t) = sin(pi t) / (pi t)
    k2[0, 0, 0] = 1.0
    phi_k = -4.0 * np.pi * G * rho_k / (k2 * window * window)
    phi_k[0, 0, 0] = 0.0  # the mean density exerts nothing: the swindle
    shape = tuple(int(c) for c in n)
    field = np.empty((4,) + shape)
    for d, kd in enumerate((kx, ky, kz)):
        # the Nyquist wave has no derivative a real field can hold: left out
        nyquist = np.isclose(np.abs(kd), np.pi / dx[d]) if n[d] % 2 == 0 else np.zeros(kd.shape, bool)
        field[d] = np.fft.irfftn(np.where(nyquist, 0.0, -1j * kd) * phi_k, s=shape, axes=(0, 1, 2))
    field[3] = np.fft.irfftn(phi_k, s=shape, axes=(0, 1, 2))
    xs = np.ascontiguousarray(x if at is None else at)
    out = np.empty((len(xs), 4))
    interpolate(xs, lo, dx, n, field, out)
    return out[:, :3].copy(), out[:, 3].copy()
