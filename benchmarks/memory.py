"""Memory per particle: the marginal peak RSS between two sizes, and the arrays a run holds.

    .venv/bin/python benchmarks/memory.py [--case dam_break_2d] [--resolutions 100,200] [--steps 50]

Each size runs in its own process: a tiny run first loads the interpreter, numba, MPI and the
compiled kernels, then the resident memory (VmRSS) is read and its high-water mark reset
(Linux's clear_refs) before the run is built, and both are read again after --steps steps.
The differences per particle are what each particle costs, held and at the peak (set-up and
every step's temporaries included); the fixed part every run holds (about 200 MiB here, mostly
compiled code) is left out. The arrays are listed by owner: the particle state (fields x
capacity), the neighbour list, the cell grid, the scratch (the search's positions in cell
order, then the stages' temporaries), and the watchdog's copy of the last good state.
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys


def one(case, resolution, steps, sets=()):
    import numba
    from mpi4py import MPI

    from sph_mpi.case import load_case
    from sph_mpi.driver import Simulation

    numba.set_num_threads(1)
    warm = Simulation(load_case(case, ["resolution=8", "output.every=null"]), MPI.COMM_WORLD, None)
    warm.initialise()
    warm.run(max_steps=2)
    del warm
    rss0 = _rss()
    with open("/proc/self/clear_refs", "w") as f:
        f.write("5")  # the peak from here on
    sim = Simulation(load_case(case, [f"resolution={resolution}", "output.every=null", *sets]), MPI.COMM_WORLD, None)
    sim.initialise()
    sim.run(max_steps=steps)
    rss1, hwm = _rss(), _hwm()
    n = sim.counts["fluid"] + sim.counts["wall"]
    arrays = {
        "state": sim.state.nbytes(),
        "neighbour_list": sim.stepper.nl.nbytes,
        "cell_grid": sim.stepper.grid.nbytes,
        "scratch": sim.stepper.scratch.nbytes + sum(s._flag.nbytes for s in sim.scheme.stages if hasattr(s, "_flag")),
        "watchdog_backup": sim._backup.nbytes,
        "watchdog_flags": sim.watchdog._flag.nbytes,
    }
    return {"particles": n, "rss_added": rss1 - rss0, "bytes_per_particle": (rss1 - rss0) / n,
            "peak_added": hwm - rss0,
            "peak_rss": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024,
            "arrays": arrays, "pairs_per_particle": sim.stepper.nl.pairs / max(sim.state.n_owned, 1)}


def _rss() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * resource.getpagesize()


def _hwm() -> int:
    with open("/proc/self/status") as f:
        return next(int(line.split()[1]) * 1024 for line in f if line.startswith("VmHWM"))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--case", default="dam_break_2d")
    p.add_argument("--resolutions", default="100,200")
    p.add_argument("--steps", type=int, default=50)
    p.add_argument("--set", action="append", default=[], help="case overrides, e.g. watchdog.backup_every=null")
    p.add_argument("--one", type=int, help=argparse.SUPPRESS)
    a = p.parse_args(argv)
    if a.one is not None:
        print(json.dumps(one(a.case, a.one, a.steps, a.set)))
        return 0
    res = [int(r) for r in a.resolutions.split(",")]
    runs = []
    for r in res:
        cmd = [sys.executable, __file__, "--case", a.case, "--steps", str(a.steps), "--one", str(r)]
        for s_ in a.set:
            cmd += ["--set", s_]
        out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
        runs.append(json.loads(out.strip().splitlines()[-1]))
    small, large = runs[0], runs[-1]
    dn = large["particles"] - small["particles"]
    marginal = (large["rss_added"] - small["rss_added"]) / dn
    marginal_peak = (large["peak_added"] - small["peak_added"]) / dn
    for r in runs:
        print(f"{a.case}: {r['particles']} particles added {r['rss_added'] / 2**20:.1f} MiB of resident memory, "
              f"{r['bytes_per_particle']:.0f} bytes per particle; {r['peak_added'] / r['particles']:.0f} at the peak")
    print(f"  marginal between the sizes: {marginal:.0f} bytes per particle held, {marginal_peak:.0f} at the peak")
    print(f"  arrays held at {large['particles']} particles ({large['pairs_per_particle']:.1f} pairs each), bytes per particle:")
    for k, v in large["arrays"].items():
        print(f"    {k:24s} {v / large['particles']:7.1f}")
    total = sum(large["arrays"].values()) / large["particles"]
    print(f"    {'total':24s} {total:7.1f}")
    print(json.dumps({"marginal_bytes_per_particle": marginal, "marginal_peak_bytes_per_particle": marginal_peak,
                      "runs": runs}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
