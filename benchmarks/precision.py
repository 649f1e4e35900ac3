"""``precision: float32`` beside float64: what single precision costs the validation cases, and
what it buys in speed and memory, in one run.

    .venv/bin/python benchmarks/precision.py [--ranks 1] [--resolution 142] [--steps 60]
        [--rounds 2] [--out benchmarks/results]

1. Accuracy: the hydrostatic tank, the Taylor-Green vortex and the dam break (their bundled
   resolutions), each run at both precisions and scored against its reference by
   ``sph_mpi.reference.evaluate``: each error at float32, at float64 and their ratio (the issue's
   target: within twice), and how far the two runs end apart (the rounding's own effect on the
   solution: the largest difference of density over rho0 and of position over dx, particle by
   particle at the last snapshot).
2. Speed and memory: the 2D dam break at ``--resolution`` (142: 45k particles), ``--steps`` steps
   after a warm-up, the two precisions alternated for ``--rounds`` rounds in this one process
   (the best of each kept): particle-steps per second, the two pair kernels' pairs per second, and
   the state's bytes per particle.
Not a test: nothing here asserts on time.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import tempfile
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from sph_mpi.case import dx_of, load_case  # noqa: E402
from sph_mpi.io import read_snapshot  # noqa: E402
from sph_mpi.reference import evaluate  # noqa: E402
from sph_mpi.reference.metrics import snapshots  # noqa: E402
from sph_mpi.runs import run_one  # noqa: E402

sys.path.insert(0, str(Path(__file__).parent))
from throughput import measure  # noqa: E402

PRECISIONS = ("float64", "float32")
CASES = {"hydrostatic_tank_2d": ("error_pressure_l2", "error_velocity_max"),
         "taylor_green_2d": ("error_decay", "error_l1"),
         "dam_break_2d": ("error_front_shifted_max", "error_front_speed")}


def _last(out):
    s = read_snapshot(snapshots(out)[-1], fields=["id", "position", "density"])
    order = np.argsort(s.fields["id"])
    return s.fields["position"][order], s.fields["density"][order].astype(np.float64)


def accuracy(ranks: int, scratch: Path) -> list[str]:
    rows = ["| case | error | float64 | float32 | ratio |", "|---|---|---|---|---|"]
    apart = ["| case | max abs(rho32 - rho64) / rho0 | max abs(x32 - x64) / dx | wall s float64 / float32 |",
             "|---|---|---|---|"]
    for name, errors in CASES.items():
        err, last, wall = {}, {}, {}
        for precision in PRECISIONS:
            out = scratch / f"{name}.{precision}"
            rc, wall[precision], line = run_one(name, load_case(name)["resolution"], ranks,
                                                [f"precision={precision}"], out, timeout=1800)
            if rc != 0:
                raise SystemExit(f"{name} at {precision} failed ({rc}): {line}")
            case = load_case(str(out / "case.yaml"))
            err[precision], last[precision] = evaluate(case, out), _last(out)
        for e in errors:
            a, b = abs(err["float64"][e]), abs(err["float32"][e])
            rows.append(f"| {name} | {e} | {a:.4g} | {b:.4g} | {b / a:.3f} |")
        (x64, r64), (x32, r32) = last["float64"], last["float32"]
        rho0 = case["physics"]["eos"]["rho0"]
        apart.append(f"| {name} | {np.abs(r32 - r64).max() / rho0:.2e} | {np.abs(x32 - x64).max() / dx_of(case):.2e} "
                     f"| {wall['float64']:.1f} / {wall['float32']:.1f} |")
    return rows + [""] + apart


def speed(resolution: int, steps: int, rounds: int) -> list[str]:
    best = {}
    for _ in range(rounds):
        for precision in PRECISIONS:
            r = measure("dam_break_2d", resolution, steps, 1, [f"precision={precision}"])
            if precision not in best or r["seconds_per_step"] < best[precision]["seconds_per_step"]:
                best[precision] = r
    rows = ["| precision | particles | ms a step | particle-steps/s | momentum pairs/s | continuity pairs/s "
            "| state B/particle |", "|---|---|---|---|---|---|---|"]
    for precision, r in best.items():
        k = r["stage_pairs_per_second"]
        rows.append(f"| {precision} | {r['particles']} | {1e3 * r['seconds_per_step']:.2f} "
                    f"| {r['particle_steps_per_second']:.3e} | {k['momentum']:.3e} | {k['continuity']:.3e} "
                    f"| {r['state_bytes_per_particle']:.0f} |")
    ratio = best["float64"]["seconds_per_step"] / best["float32"]["seconds_per_step"]
    rows.append(f"\nfloat32 against float64: {ratio:.3f}x the speed (best of {rounds} alternated rounds)")
    return rows


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--ranks", type=int, default=1, help="ranks of the accuracy runs")
    p.add_argument("--resolution", type=int, default=142)
    p.add_argument("--steps", type=int, default=60)
    p.add_argument("--rounds", type=int, default=2)
    p.add_argument("--out", help="write precision.md here")
    a = p.parse_args(argv)
    with tempfile.TemporaryDirectory() as scratch:
        lines = accuracy(a.ranks, Path(scratch))
    lines += ["", f"dam_break_2d at resolution {a.resolution}, one core, {a.steps} steps:", ""]
    lines += speed(a.resolution, a.steps, a.rounds)
    text = "\n".join([f"# float32 beside float64 ({platform.node()}, {a.ranks} rank(s) for accuracy)", "",
                      "`" + " ".join(["benchmarks/precision.py", *(argv or sys.argv[1:])]) + "`", "", *lines])
    print(text)
    if a.out:
        Path(a.out).mkdir(parents=True, exist_ok=True)
        (Path(a.out) / "precision.md").write_text(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
