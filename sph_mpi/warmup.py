"""Compile the kernels of every bundled scheme into numba's cache: ``python -m sph_mpi.warmup``.

``make env`` runs it once per version of the sources, so that the first ``make run`` (or any
bundled case) starts stepping in seconds instead of compiling for a minute. Each bundled case
takes two steps in this process at its default (CI-sized) resolution, which compiles every
kernel its scheme, dimension and remedies use; then two of them take two steps on two ranks,
for the decomposition's kernels (migration and halos exist only with several ranks).
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time

TWO_RANKS = ("dam_break_2d", "sod_1d", "dam_break_3d")


def warm(log=print) -> int:
    from mpi4py import MPI

    from .cases import bundled_cases
    from .case import load_case
    from .driver import Simulation

    t0 = time.perf_counter()
    for name in bundled_cases():
        sim = Simulation(load_case(name, ["output.every=null"]), MPI.COMM_SELF, None)
        sim.initialise()
        sim.run(max_steps=2)
        log(f"warm-up: {name} compiled ({time.perf_counter() - t0:.0f} s so far)")
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    with tempfile.TemporaryDirectory() as tmp:
        for name in TWO_RANKS:
            cmd = ["mpirun", "-n", "2", sys.executable, "-m", "sph_mpi", name, "--steps", "2", "-q",
                   "--output", os.path.join(tmp, name)]
            r = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=900)
            if r.returncode != 0:
                log(f"warm-up: {name} on 2 ranks failed (exit {r.returncode}): {r.stderr.strip()[-300:]}")
                return 1
            log(f"warm-up: {name} on 2 ranks compiled ({time.perf_counter() - t0:.0f} s so far)")
    return 0


if __name__ == "__main__":  # pragma: no cover - run by jobs/setup_env.sh
    sys.exit(warm())
