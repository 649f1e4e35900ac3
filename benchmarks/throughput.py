"""Throughput of the whole step (liquid, gas or solid): particle-steps per second per core, and where time goes.

    .venv/bin/python benchmarks/throughput.py [--case dam_break_2d] [--resolution 142]
        [--steps 100] [--repeats 3] [--set KEY=VALUE ...] [--json FILE]
        [--after T | --restart CHECKPOINT] [--warmup N]
    mpirun -n 2 .venv/bin/python benchmarks/throughput.py ...     (per-rank figures, summed)

Each repeat runs ``--steps`` steps on an already flowing state (a warm-up run first settles
the flow and loads numba's cache, so compilation never counts), timed per stage. ``--after T``
first runs the flow to simulated time T: a neighbour list kept over steps is searched more often
where the flow is fast (a dam break's surge), and each row reports its searches per step.
``--restart CHECKPOINT`` (with ``--case`` the run's own case.yaml) measures from a run's checkpoint
instead: a late state (a collapse's dense core) that would take an hour to reach. The best
repeat is reported: on a shared machine the minimum is the figure least disturbed by others.
Not a test: nothing here asserts on time.
"""

from __future__ import annotations

import argparse
import json
import resource
import sys
import time

import numba
from mpi4py import MPI

from sph_mpi.case import load_case
from sph_mpi.driver import Simulation
from sph_mpi.physics.pairs import PAIR_WALKS


def _searches(sim) -> int:
    """Neighbour searches so far (a revision without kept lists searches every step: -1)."""
    return getattr(sim.stepper.nl, "builds", -1)


def measure(case_name, resolution, steps, repeats, sets, warmup=300, threads=1, comm=MPI.COMM_WORLD, after=0.0,
            restart=None):
    numba.set_num_threads(threads)
    case = load_case(case_name, ([] if restart else [f"resolution={resolution}"]) + ["output.every=null", *sets])
    resolution = case["resolution"]
    sim = Simulation(case, comm, None)
    t0 = time.perf_counter()
    if restart:
        sim.restore(restart)
    else:
        sim.initialise()
    setup = time.perf_counter() - t0
    while sim.t < after:
        sim.run(max_steps=100)
    sim.run(max_steps=warmup)
    best = None
    for _ in range(repeats):
        sim.timers.clear()
        comm.Barrier()
        t, searched = time.perf_counter(), _searches(sim)
        sim.run(max_steps=steps)
        comm.Barrier()
        elapsed = time.perf_counter() - t
        if best is None or elapsed < best[0]:
            best = (elapsed, dict(sim.timers), (_searches(sim) - searched) / steps if searched >= 0 else 1.0)
    elapsed, timers, searches = best
    n_total = sum(sim.counts.values())
    per_stage = {k: comm.allreduce(v, op=MPI.MAX) / steps for k, v in timers.items() if k != "stepping"}
    pairs = comm.allreduce(sim.stepper.nl.pairs)
    rss = comm.allreduce(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024)
    return {
        "case": case_name, "resolution": resolution, "ranks": comm.size, "threads": threads,
        "particles": n_total, "fluid_particles": sim.counts["fluid"], "solid_particles": sim.counts["solid"],
        "steps": steps, "time": sim.t, "searches_per_step": searches,
        "seconds_per_step": elapsed / steps,
        "particle_steps_per_second": n_total * steps / elapsed,
        "particle_steps_per_second_per_core": n_total * steps / elapsed / (comm.size * threads),
        "fluid_particle_steps_per_second": sim.counts["fluid"] * steps / elapsed,
        "neighbour_pairs_per_second": pairs * steps / elapsed,
        # each pair kernel's rate through the list (pairs / its stage's seconds; a kernel that takes
        # terms on some rows only, as wall_state on walls, evaluates fewer pairs than it is credited)
        "stage_pairs_per_second": {k: pairs / v for k, v in per_stage.items() if k in PAIR_WALKS and v > 0},
        "pairs_per_particle": pairs / n_total,
        "stage_seconds_per_step": per_stage,
        "setup_seconds": setup,
        "peak_rss_bytes_per_particle": rss / n_total,
        "state_bytes_per_particle": comm.allreduce(sim.state.nbytes()) / n_total,
        "ghost_fraction": comm.allreduce(sim.state.n_ghost) / n_total,
        "load_imbalance": sim.balance.imbalance,
    }


def report(r) -> str:
    lines = [f"{r['case']} resolution {r['resolution']}: {r['particles']} particles ({r['fluid_particles']} fluid) "
             f"on {r['ranks']} rank(s) x {r['threads']} thread(s)",
             f"  {r['particle_steps_per_second']:.3e} particle-steps/s  ({r['particle_steps_per_second_per_core']:.3e} "
             f"per core; fluid {r['fluid_particle_steps_per_second']:.3e}); "
             f"{r['neighbour_pairs_per_second']:.3e} neighbour pairs/s, {r['pairs_per_particle']:.1f} per particle",
             "  pairs/s through each pair kernel: " + ", ".join(
                 f"{k} {v:.3e}" for k, v in sorted(r["stage_pairs_per_second"].items())),
             f"  at t = {r['time']:.4g} s, {r['searches_per_step']:.2f} neighbour searches per step",
             f"  {1e3 * r['seconds_per_step']:.2f} ms per step; memory: state {r['state_bytes_per_particle']:.0f} "
             f"B/particle, peak RSS {r['peak_rss_bytes_per_particle']:.0f} B/particle; ghosts "
             f"{100 * r['ghost_fraction']:.1f}%"]
    total = r["seconds_per_step"]
    for k, v in sorted(r["stage_seconds_per_step"].items(), key=lambda kv: -kv[1]):
        if k != "setup":
            lines.append(f"    {k:22s} {1e3 * v:8.3f} ms  {100 * v / total:5.1f}%")
    return "\n".join(lines)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--case", default="dam_break_2d")
    p.add_argument("--resolution", type=int, default=142, help="dam break: 142 gives 40,328 fluid particles")
    p.add_argument("--resolutions", help="a sweep: comma-separated resolutions, one table row each")
    p.add_argument("--steps", type=int, default=100)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--after", type=float, default=0.0, help="run the flow to this simulated time first (s)")
    p.add_argument("--restart", metavar="CHECKPOINT", help="start from this checkpoint of a run of --case")
    p.add_argument("--warmup", type=int, default=300, help="steps run before the measured ones")
    p.add_argument("--set", action="append", default=[])
    p.add_argument("--json", help="also write the result here")
    a = p.parse_args(argv)
    if a.resolutions:
        rows = [measure(a.case, int(res), a.steps, a.repeats, a.set, a.warmup, a.threads, after=a.after)
                for res in a.resolutions.split(",")]
        if MPI.COMM_WORLD.rank == 0:
            print(sweep_table(rows))
            if a.json:
                with open(a.json, "w") as f:
                    json.dump(rows, f, indent=2)
        return 0
    r = measure(a.case, a.resolution, a.steps, a.repeats, a.set, a.warmup, a.threads, after=a.after, restart=a.restart)
    if MPI.COMM_WORLD.rank == 0:
        print(report(r))
        if a.json:
            with open(a.json, "w") as f:
                json.dump(r, f, indent=2)
    return 0


STAGES = [("neighbour search", ("neighbours",)), ("density", ("continuity", "close_density", "density_summation",
           "number_density", "density_and_h", "equation_of_state", "ideal_gas", "solid_continuity",
                                       "close_deviatoric_stress", "stress_state")),
          ("forces", ("momentum", "momentum_tvf", "wall_state", "gas_forces", "viscosity_switch", "particle_shifting",
                      "stress_rate", "solid_momentum")),
          ("halo", ("halo",)), ("migration", ("migrate",)), ("output", ("output",))]


def sweep_table(rows) -> str:
    """One row per run: all particles and the fluid apart (walls are stepped but not solved for),
    the time per stage group, and then each pair kernel's pairs per second per core."""
    kernels = sorted({k for r in rows for k in r["stage_pairs_per_second"]})
    head = ("| case | resolution | particles | fluid | ranks | particle-steps/s per core | fluid particle-steps/s "
            "per core | pairs/s per core | t (s) | searches/step | ms/step | "
            + " | ".join(f"{n} ms" for n, _ in STAGES) + " |")
    lines = [head, "|" + "---|" * (11 + len(STAGES))]
    for r in rows:
        st = r["stage_seconds_per_step"]
        cores = r["ranks"] * r["threads"]
        cells = [f"{1e3 * sum(st.get(k, 0.0) for k in keys):.3f}" for _, keys in STAGES]
        lines.append(f"| {r['case']} | {r['resolution']} | {r['particles']} | {r['fluid_particles']} | {r['ranks']} | "
                     f"{r['particle_steps_per_second_per_core']:.3e} | "
                     f"{r['fluid_particle_steps_per_second'] / cores:.3e} | {r['neighbour_pairs_per_second'] / cores:.3e} | "
                     f"{r['time']:.3g} | {r['searches_per_step']:.2f} | "
                     f"{1e3 * r['seconds_per_step']:.2f} | " + " | ".join(cells) + " |")
    lines += ["", "Pairs per second per core through each pair kernel (the list's pairs over the kernel's stage time):",
              "", "| resolution | " + " | ".join(kernels) + " |", "|---|" + "---|" * len(kernels)]
    for r in rows:
        cores = r["ranks"] * r["threads"]
        lines.append(f"| {r['resolution']} | " + " | ".join(
            f"{r['stage_pairs_per_second'][k] / cores:.3e}" if k in r["stage_pairs_per_second"] else ""
            for k in kernels) + " |")
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main())
