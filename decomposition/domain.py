"""The global box and its periodic directions."""

from __future__ import annotations

from itertools import product

import numpy as np


class Domain:
    """An axis-aligned box [lo, hi); each axis is periodic or open.

    Along an open axis the box only anchors the cell grid: particles may leave it (a splash over
    a wall), and the outermost ranks' boxes extend to infinity there. Along a periodic axis
    positions are wrapped into [lo, hi) and neighbours see each other's images shifted by L.
    """

    def __init__(self, lo, hi, periodic=None):
        self.lo = np.asarray(lo, dtype=np.float64).copy()
        self.hi = np.asarray(hi, dtype=np.float64).copy()
        self.dim = self.lo.shape[0]
        if self.hi.shape != self.lo.shape or not np.all(self.hi > self.lo):
            raise ValueError(f"domain needs hi > lo in every direction (lo={self.lo}, hi={self.hi})")
        self.periodic = np.zeros(self.dim, bool) if periodic is None else np.asarray(periodic, bool).copy()
        self.length = self.hi - self.lo
        self._periodic_axes = np.flatnonzero(self.periodic).tolist()  # wrap() runs every step

    @property
    def any_periodic(self) -> bool:
        return bool(self.periodic.any())

    def wrap(self, x: np.ndarray) -> int:
        """Put positions back into [lo, hi) along periodic axes (in place); returns how many
        coordinates were wrapped.

        A particle moves far less than L in one step, so one add or subtract of L suffices;
        it is the same float operation on every rank, whichever rank owns the particle.
        """
        wrapped = 0
        for d in self._periodic_axes:
            col = x[:, d]
            past = col >= self.hi[d]
            col[past] -= self.length[d]
            wrapped += int(np.count_nonzero(past))
            past = col < self.lo[d]
            col[past] += self.length[d]
            wrapped += int(np.count_nonzero(past))
        return wrapped

    def image_shifts(self) -> np.ndarray:
        """Every non-zero periodic shift vector (k_d in {-1, 0, 1} times L_d on periodic axes)."""
        choices = [(-1, 0, 1) if p else (0,) for p in self.periodic]
        shifts = [np.array(k, dtype=np.float64) * self.length for k in product(*choices) if any(k)]
        return np.array(shifts).reshape(-1, self.dim)

    def check_radius(self, radius: float) -> None:
        """A particle may interact with at most one image of another: L >= 2 radius."""
        short = [d for d in np.flatnonzero(self.periodic) if self.length[d] < 2.0 * radius]
        if short:
            d = short[0]
            raise ValueError(f"periodic length {self.length[d]:g} along axis {d} is shorter than twice "
                             f"the interaction radius {radius:g}")
