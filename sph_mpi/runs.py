"""Running cases from other programs: one run as its own process, and a case's description.

Used by the study (:mod:`sph_mpi.study`), the stability suite (:mod:`sph_mpi.stability`) and
``sph-mpi --check``, none of which needs the CLI for it.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time


def run_one(case_name, resolution, ranks, sets, out, timeout, steps=None):
    """Run ``sph-mpi CASE`` at ``resolution`` on ``ranks`` ranks (mpirun beyond one) into ``out``;
    returns (exit status, wall seconds, the last line it printed on stderr). -1: timed out."""
    env = dict(os.environ)
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    env.setdefault("OMPI_MCA_rmaps_base_oversubscribe", "1")
    cmd = [sys.executable, "-m", "sph_mpi", case_name, "--set", f"resolution={resolution}", "--output", str(out), "-q",
           "--overwrite"]
    for s in sets:
        cmd += ["--set", s]
    if steps is not None:
        cmd += ["--steps", str(steps)]
    if ranks > 1:
        cmd = ["mpirun", "-n", str(ranks)] + cmd
    t = time.perf_counter()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=timeout)
        rc, err = p.returncode, p.stderr.strip().splitlines()
    except subprocess.TimeoutExpired:
        rc, err = -1, [f"timed out after {timeout} s"]
    wall = time.perf_counter() - t
    return rc, wall, (err[-1] if err else "")



def describe(case: dict, scheme) -> list[str]:
    """What ``--check`` prints: the resolved setup, the stages in order and the fields."""
    from .admission import MEMORY_ROWS_AT_LEAST
    from .fields import COUNTED, FIELDS, row_bytes

    counts = dict.fromkeys(COUNTED.values(), 0)
    for b in scheme.builders:  # counted, not built: --check answers at any resolution
        counts[COUNTED[b.kind]] += b.kept()
    n = sum(counts.values())
    row = row_bytes(case["dim"], scheme.fields, case["precision"])
    lines = [f"case {case['name']}: {case['dim']}D, resolution {case['resolution']} "
             f"(dx = {scheme.dx:.4g} m), h = {scheme.h:.4g} m, kernel {scheme.kernel.name}, "
             f"support {scheme.radius:.4g} m",
             f"particles: {counts['fluid']} fluid, {counts['wall']} wall"
             + (f", {counts['solid']} solid" if counts["solid"] else "")
             + (f", {counts['sink']} sink" if counts["sink"] else ""),
             f"memory: {row} bytes per particle in the state ({case['precision']}); a run holds 2.9-3.4x that "
             f"(benchmarks/memory.py), never under {MEMORY_ROWS_AT_LEAST:g}x: "
             f"{MEMORY_ROWS_AT_LEAST * row * n / 1024.0**3:.3g} GiB over all ranks",
             "stages, in order:"]
    lines += [f"  {i + 1:2d}. {s}" for i, s in enumerate(scheme.describe())]
    lines.append("fields (conserved = migrated and checkpointed):")
    for f in scheme.fields:
        role = "conserved" if f in scheme.conserved else "derived"
        lines.append(f"  {f:8s} {FIELDS[f].dataset:25s} {FIELDS[f].unit:10s} {role}")
    t = case["time"]
    dt = f"fixed dt {t['dt']:g} s" if t["dt"] else f"adaptive dt, CFL {t['cfl']:g}"
    lines.append(f"time: to t = {t['end']:g} s, {dt}")
    return lines


