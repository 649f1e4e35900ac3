"""The halo keeper: one halo plan kept from step to step while it still holds.

Building a plan costs a collective search for the rows each peer needs; replaying one costs only
the exchange of values. A plan selects the rows within radius (1 + HALO_SKIN) of each peer's box,
so it stays complete until some owned row has moved HALO_SKIN radius — bounded by the sum of
every step's farthest drift, which :meth:`HaloKeeper.add_motion` accumulates — or until the
rows, their order, the boxes or the radius change. Every rank must agree to keep it, since a new
plan is collective (one Allreduce MIN of a flag).
"""

from __future__ import annotations

import numpy as np
from mpi4py import MPI

HALO_SKIN = 0.1  # halo plans reach this fraction of the radius further, to outlive a few steps


class HaloKeeper:
    """The plan in use, the radius it was built for, and how far any row has moved since."""

    def __init__(self, comm, dec):
        self.comm, self.dec = comm, dec
        self.plan = None
        self.radius = 0.0
        self.moved = 0.0  # a bound on how far any owned row has moved since the plan was built
        self.plans = 0    # plans built (a kept one is replayed)

    def forget(self) -> None:
        """New rows (a start, a restart): the next exchange plans afresh."""
        self.plan = None

    def add_motion(self, distance: float) -> None:
        self.moved += distance

    def rows_that_can_leave(self):
        """While the plan holds, only the rows it sends can have left this rank (None: any)."""
        return None if self.plan is None else self.plan.rows_that_can_leave(self.moved)

    def plan_for(self, x: np.ndarray, n_owned: int, radius: float, fresh: bool):
        """The kept plan while it holds, else a new one (collective); ``fresh``: the rows changed."""
        keep = (self.plan is not None and not fresh and radius == self.radius
                and self.moved <= HALO_SKIN * radius)
        if self.comm.size > 1:
            flag = np.array([int(keep)])
            self.comm.Allreduce(MPI.IN_PLACE, flag, op=MPI.MIN)
            keep = bool(flag[0])
        if not keep:
            self.radius, self.moved = radius, 0.0
            self.plans += 1
            self.plan = self.dec.halo_plan(x, n_owned, radius * (1.0 + HALO_SKIN))
            return self.plan, False
        return self.plan, True
