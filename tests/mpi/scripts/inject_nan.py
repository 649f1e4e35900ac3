"""Poison one particle's velocity at step 7 (after the step's forces): the watchdog must stop the
run at that step on every rank and checkpoint the last good state.

argv: OUTDIR
"""

import sys

import numpy as np

from sph_mpi.cli import main

OUT = sys.argv[1]

from sph_mpi.stepper import Stepper  # noqa: E402

real = Stepper.run_stages


def poisoned(self, dt, t, step, unstable):
    real(self, dt, t, step, unstable)
    if step == 7:
        ids = self.state.owned("id")
        hit = np.flatnonzero(ids == 17)
        self.state.owned("v")[hit] = np.nan


Stepper.run_stages = poisoned
sys.exit(main(["dam_break_2d", "--set", "resolution=16", "--set", "watchdog.backup_every=3", "--output", OUT]))
