"""Strong (and weak) scaling: the same case on 1, 2, ... ranks, runs interleaved, best of each.

    .venv/bin/python benchmarks/scaling.py [--ranks 1,2 | --layouts 1x1,1x2,2x1] [--resolution 142] [--rounds 3]
        [--case dam_break_2d] [--weak] [--ceiling] [--out scaling.md]

On a larger machine: ``--ranks 1,2,4,8,16`` (``jobs/scaling.sbatch`` does the same through
Slurm). Each round runs every rank count once (benchmarks/throughput.py under mpirun), so a
slow spell on a shared machine hits all counts alike; the best round of each count is kept.
Strong scaling keeps the resolution; ``--weak`` scales it with sqrt(ranks) (2D) so that each
rank keeps the same number of particles.

``--layouts 1x1,1x2,2x1`` runs ranks x numba threads per rank (``sph-mpi --threads``): the slabs
of the pair walk (:mod:`sph_mpi.physics.pairs`) then share a rank's rows, the results bitwise
the same as on one thread. A layout's cores are the product; ``--ranks 1,2`` is ``--layouts
1x1,2x1``.

Reported per layout: seconds per step, speedup over the smallest count, parallel
efficiency, particle-steps/s (and per core), ghost particles as a fraction of owned, and the
load imbalance (max/mean weighted particles).

``--ceiling`` also measures what the machine itself allows: n *independent* one-rank,
one-thread copies run at once, n the layout's cores (no communication at all), their aggregate throughput relative to one copy alone.
On a machine whose cores share a memory channel, a cache or a physical core (SMT, a VM's
vCPUs), that is below n, and no parallel code can beat it; the MPI speedup is then best read
against it ("vs ceiling").
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent


def run_once(ranks, case, resolution, steps, repeats, sets, mpirun, threads=1):
    with tempfile.NamedTemporaryFile(suffix=".json", delete=False) as f:
        out = f.name
    if threads > 1 and Path(mpirun[0]).name in ("mpirun", "mpiexec"):  # each rank its cores, not one
        mpirun = [*mpirun, "--map-by", f"slot:PE={threads}"]
    cmd = [*mpirun, "-n", str(ranks), sys.executable, str(HERE / "throughput.py"), "--case", case,
           "--resolution", str(resolution), "--steps", str(steps), "--repeats", str(repeats), "--json", out,
           "--threads", str(threads)]
    for s in sets:
        cmd += ["--set", s]
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL, timeout=3600)
    r = json.loads(Path(out).read_text())
    os.unlink(out)
    return r


def run_concurrent_copies(n, case, resolution, steps, repeats, sets):
    """n one-rank throughput runs started together; returns each one's seconds per step."""
    outs, procs = [], []
    for _ in range(n):
        f = tempfile.NamedTemporaryFile(suffix=".json", delete=False)
        outs.append(f.name)
        f.close()
        cmd = [sys.executable, str(HERE / "throughput.py"), "--case", case, "--resolution", str(resolution),
               "--steps", str(steps), "--repeats", str(repeats), "--json", outs[-1]]
        for s in sets:
            cmd += ["--set", s]
        procs.append(subprocess.Popen(cmd, stdout=subprocess.DEVNULL))
    for pr in procs:
        pr.wait(timeout=3600)
    times = [json.loads(Path(o).read_text())["seconds_per_step"] for o in outs]
    for o in outs:
        os.unlink(o)
    return times


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--ranks", default="1,2")
    p.add_argument("--layouts", help="ranks x threads per rank, e.g. 1x1,1x2,2x1 (instead of --ranks)")
    p.add_argument("--case", default="dam_break_2d")
    p.add_argument("--resolution", type=int, default=142)
    p.add_argument("--steps", type=int, default=100)
    p.add_argument("--repeats", type=int, default=2, help="timed repeats inside each run")
    p.add_argument("--rounds", type=int, default=3, help="interleaved rounds over all rank counts")
    p.add_argument("--weak", action="store_true", help="scale the resolution with sqrt(ranks)")
    p.add_argument("--set", action="append", default=[])
    p.add_argument("--mpirun", default="mpirun", help="launcher, e.g. 'srun' or 'mpirun --bind-to core'")
    p.add_argument("--ceiling", action="store_true",
                   help="also run n independent one-rank copies at once: the machine's own limit")
    p.add_argument("--out", help="write the table (markdown) and a .json beside it")
    a = p.parse_args(argv)
    layouts = [tuple(int(v) for v in lay.split("x")) for lay in a.layouts.split(",")] if a.layouts else \
        [(int(r), 1) for r in a.ranks.split(",")]
    best, ceiling = {}, {}
    for _ in range(a.rounds):
        measured = set()  # the ceiling of each core count, once a round
        for ranks, threads in layouts:
            cores = ranks * threads
            res = a.resolution if not a.weak else int(round(a.resolution * ranks ** 0.5))
            r = run_once(ranks, a.case, res, a.steps, a.repeats, a.set, a.mpirun.split(), threads)
            if (ranks, threads) not in best or r["seconds_per_step"] < best[ranks, threads]["seconds_per_step"]:
                best[ranks, threads] = r
            if a.ceiling and cores > 1 and not a.weak and cores not in measured:
                t = run_concurrent_copies(cores, a.case, res, a.steps, a.repeats, a.set)
                ceiling.setdefault(cores, []).append(max(t))
                measured.add(cores)
    base, base_cores = best[layouts[0]], layouts[0][0] * layouts[0][1]
    rows = ["| ranks | threads | particles | s/step | speedup | efficiency | particle-steps/s | per core | ghosts/owned"
            " | imbalance" + (" | ceiling | vs ceiling |" if ceiling else " |"),
            "|---|---|---|---|---|---|---|---|---|---|" + ("---|---|" if ceiling else "")]
    for ranks, threads in layouts:
        r, cores = best[ranks, threads], ranks * threads
        speedup = base["seconds_per_step"] / r["seconds_per_step"]
        if a.weak:
            speedup *= ranks / layouts[0][0]
        eff = speedup / (cores / base_cores)
        # the ceiling: n copies' aggregate rate over one alone's (n x one's time / the slowest copy's)
        top = cores * base["seconds_per_step"] / min(ceiling[cores]) if cores in ceiling else 1.0
        rows.append(f"| {ranks} | {threads} | {r['particles']} | {r['seconds_per_step']:.4f} | {speedup:.2f} | "
                    f"{eff:.2f} | {r['particle_steps_per_second']:.3e} | {r['particle_steps_per_second_per_core']:.3e}"
                    f" | {r['ghost_fraction']:.3f} | {r['load_imbalance']:.3f} |"
                    + (f" {top:.2f} | {speedup / top:.2f} |" if ceiling else ""))
    kind = "weak" if a.weak else "strong"
    text = (f"{kind} scaling, {a.case} resolution {a.resolution}, best of {a.rounds} interleaved rounds\n\n"
            + "\n".join(rows))
    print(text)
    if a.out:
        Path(a.out).parent.mkdir(parents=True, exist_ok=True)
        Path(a.out).write_text(text + "\n")
        runs = {f"{ranks}x{threads}": r for (ranks, threads), r in best.items()}
        Path(a.out).with_suffix(".json").write_text(json.dumps({"runs": runs, "ceiling_seconds_per_step": ceiling},
                                                               indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
