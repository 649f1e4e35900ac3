"""Per-row temporaries shared by everything that runs in a step, one user at a time."""

from __future__ import annotations

import numpy as np


class Scratch:
    """Per-row float64 buffers that a step's parts use while they run and drop when they end:
    the neighbour search's positions in cell order, the stages' p / rho^2, m / rho, partial
    sums. The parts run one after another, so one set serves them all: a run holds the largest
    scratch any one part needs, not the sum. Each slot grows by a 32nd when short."""

    def __init__(self):
        self._slots: dict[int, np.ndarray] = {}

    def rows(self, slot: int, rows: int, width: int = 0) -> np.ndarray:
        """Slot ``slot`` as a (rows,) array, or (rows, width) when width > 0. Contents are left
        from whichever part used the slot last: a user writes before it reads."""
        size = rows * max(width, 1)
        buf = self._slots.get(slot)
        if buf is None or buf.shape[0] < size:
            buf = self._slots[slot] = np.empty(size + size // 32 + 64)
        return buf[:size].reshape((rows, width)) if width else buf[:size]

    @property
    def nbytes(self) -> int:
        return sum(b.nbytes for b in self._slots.values())
