"""Compile the kernels of every bundled scheme into numba's cache: ``python -m sph_mpi.warmup``.

``make env`` runs it once per version of the sources, so that the first ``make run`` (or any
bundled case) starts stepping in seconds instead of compiling for a minute. Each bundled case
takes two steps in this process at its default (CI-sized) resolution, which compiles every
kernel its scheme, dimension and remedies use, and the liquids validated in float32 again in it
(their kernels' float32 variants); then some take two steps on two ranks, for the
decomposition's kernels (migration and halos exist only with several ranks).
"""

from __future__ import annotations

import os
import sys
import tempfile
import time

TWO_RANKS = ("dam_break_2d", "sod_1d", "dam_break_3d")
# precision: float32 compiles its own variant of every kernel it calls (their arrays are float32)
FLOAT32 = ("dam_break_2d", "taylor_green_2d", "hydrostatic_tank_2d")


def warm(log=print) -> int:
    from mpi4py import MPI

    from .cases import bundled_cases
    from .case import load_case
    from .driver import Simulation
    from .runs import run_one

    t0 = time.perf_counter()
    runs = [(name, []) for name in bundled_cases()] + [(name, ["precision=float32"]) for name in FLOAT32]
    for name, sets in runs:
        sim = Simulation(load_case(name, ["output.every=null", *sets]), MPI.COMM_SELF, None)
        sim.initialise()
        sim.run(max_steps=2)
        log(f"warm-up: {' '.join([name, *sets])} compiled ({time.perf_counter() - t0:.0f} s so far)")
    with tempfile.TemporaryDirectory() as tmp:
        two_ranks = [(name, []) for name in TWO_RANKS] + [(FLOAT32[0], ["precision=float32"])]
        for k, (name, sets) in enumerate(two_ranks):
            label = " ".join([name, *sets])
            resolution = load_case(name)["resolution"]
            rc, _, last = run_one(name, resolution, 2, sets, os.path.join(tmp, str(k)), 900, steps=2)
            if rc != 0:
                log(f"warm-up: {label} on 2 ranks failed (exit {rc}): {last}")
                return 1
            log(f"warm-up: {label} on 2 ranks compiled ({time.perf_counter() - t0:.0f} s so far)")
    return 0


if __name__ == "__main__":  # pragma: no cover - run by jobs/setup_env.sh
    sys.exit(warm())
