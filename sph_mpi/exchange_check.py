"""Check mode: catch a stage that reads a ghost field it did not declare, or writes one.

The halo refreshes are derived from what the stages declare (``scheme.plan_exchanges``), so a
kernel that gathers a field its stage does not list reads stale ghost values -- a bug that
shows only on several ranks, and only sometimes. With ``SPH_MPI_CHECK_EXCHANGES=1`` the driver
fills, before each stage, the ghost rows of every floating-point field that is not current on
ghosts at that point of the step with NaN (so a stale read poisons the result and the watchdog
stops the run), and afterwards verifies that the stage changed no field it does not declare.
It costs a copy of the state per stage: a debugging mode, run by the test suite on one case of
each scheme.
"""

from __future__ import annotations

import os

import numpy as np

ENV = "SPH_MPI_CHECK_EXCHANGES"


def enabled() -> bool:
    return os.environ.get(ENV, "") not in ("", "0")


class UndeclaredWrite(AssertionError):
    """A stage changed a field it does not declare among its writes."""


class ExchangeCheck:
    """Poisons stale ghost fields before a stage and checks its undeclared fields after it."""

    def __init__(self, state):
        self.state = state
        self._kept = {}

    def before(self, stage, fresh_on_ghosts) -> None:
        st = self.state
        for name in st.names:
            a = st[name]
            if name not in fresh_on_ghosts and np.issubdtype(a.dtype, np.floating):
                a[st.n_owned:] = np.nan
        self._kept = {n: st[n].copy() for n in st.names if n not in stage.writes}

    def after(self, stage) -> None:
        st = self.state
        for name, old in self._kept.items():
            if not np.array_equal(st[name], old, equal_nan=True):
                raise UndeclaredWrite(f"stage {stage.name} changed {name!r}, which is not among its writes "
                                      f"{list(stage.writes)}")
        self._kept = {}
