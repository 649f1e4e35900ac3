"""The halo keeper: one halo plan, and the neighbour list searched with it, kept from step to step
while they still hold.

Building a plan costs a collective search for the rows each peer needs, and a neighbour list a
search over cells; replaying a plan costs only the exchange of values, and a list kept with a
skin a distance per candidate pair (:meth:`sph_mpi.neighbours.NeighbourList.prune`). A plan
selects the rows within radius (1 + HALO_SKIN) of each peer's box, and the list's candidates are
the pairs within the same reach; between two searches the rows stay with their ranks (they
migrate when the list is searched again), so a pair of rows that can have come within the
radius was within radius + 2 m at the search, m the farthest any row has moved since. Both hold
while m <= HALO_SKIN radius / 2, or until the rows, their order, the boxes or the radius change.

m is the sum over steps of the farthest move of any row on any rank: the same number on any
number of ranks, so every rank count searches at the same steps, in the same canonical order,
and the sums over the kept list stay bitwise the same. The one collective a step (an Allreduce
MAX of the step's farthest move and of a flag) is what makes the answer global.
"""

from __future__ import annotations

import numpy as np
from mpi4py import MPI

HALO_SKIN = 0.1  # plans and neighbour candidates reach this fraction of the radius further, to outlive a few steps


class HaloKeeper:
    """The plan in use, the radius it was built for, and how far any row has moved since."""

    def __init__(self, comm, dec):
        self.comm, self.dec = comm, dec
        self.plan = None
        self.radius = 0.0
        self.moved = 0.0  # a bound on how far any row of any rank has moved since the plan was built
        self._step = 0.0  # this rank's farthest move since the last decision
        self.plans = 0    # plans built (a kept one is replayed)
        self.resuming = False  # a restart's first exchange: the kept list is searched where its run did

    def resume(self, moved: float) -> None:
        """A restart of a run whose kept list had seen rows move ``moved`` since its search: the
        next exchange plans afresh but searches at the rows' positions of that search, and the
        bound goes on from ``moved``, so the restart searches again when the run would have."""
        self.plan, self.moved, self.resuming = None, moved, True

    def forget(self) -> None:
        """New rows (a start, a restart): the next exchange plans and searches afresh."""
        self.plan = None

    def add_motion(self, distance: float) -> None:
        self._step += distance

    def rows_that_can_leave(self):
        """While the plan holds, only the rows it sends can have left this rank (None: any)."""
        return None if self.plan is None else self.plan.rows_that_can_leave(self.moved + self._step)

    def holds(self, radius: float, fresh: bool) -> bool:
        """Whether the kept plan, and the list searched with it, hold for ``radius`` (collective:
        every rank gets the same answer, the one a single rank would get); ``fresh``: this rank's
        rows changed, or will. A restart resumes its run's list (:meth:`resume`) unless that run
        searched afresh at this step."""
        stale = self.plan is None or radius != self.radius
        local = np.array([self._step, float(fresh or (stale and not self.resuming))])
        self._step = 0.0
        if self.comm.size > 1:
            self.comm.Allreduce(MPI.IN_PLACE, local, op=MPI.MAX)
        self.moved += float(local[0])
        within = local[1] == 0.0 and self.moved <= 0.5 * HALO_SKIN * radius
        if not within:
            self.resuming = False
        return within and not self.resuming

    def new_plan(self, x: np.ndarray, n_owned: int, radius: float):
        """A new plan for the owned positions ``x`` (collective); the motion bound starts again,
        unless the plan resumes a kept list (it holds for longer than the list has left)."""
        self.radius = radius
        if not self.resuming:
            self.moved = 0.0
        self.resuming = False
        self.plans += 1
        self.plan = self.dec.halo_plan(x, n_owned, radius * (1.0 + HALO_SKIN))
        return self.plan
