"""Poison one particle's velocity at step 7 (after the step's forces): the watchdog must stop the
run at that step on every rank and checkpoint the last good state.

argv: OUTDIR
"""

import sys

import numpy as np

from sph_mpi.cli import main

OUT = sys.argv[1]

import sph_mpi.driver as driver  # noqa: E402

real = driver.Simulation._run_stages


def poisoned(self, dt):
    real(self, dt)
    if self.step == 7:
        ids = self.state.owned("id")
        hit = np.flatnonzero(ids == 17)
        self.state.owned("v")[hit] = np.nan


driver.Simulation._run_stages = poisoned
sys.exit(main(["dam_break_2d", "--set", "resolution=16", "--set", "watchdog.backup_every=3", "--output", OUT]))
