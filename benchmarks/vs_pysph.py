"""sph-mpi side by side with PySPH 1.0b2 on this machine: throughput and errors, same run.

    .venv/bin/python benchmarks/vs_pysph.py --install          # PySPH into .venv-pysph (~3 min, once)
    .venv/bin/python benchmarks/vs_pysph.py [--what dam_break,taylor_green,sod] [--out benchmarks/results]

PySPH is run serially as in shared/PEERS.md (``--no-openmp``, OMP_NUM_THREADS=1, its cache in a
separate HOME) after a warm-up run that compiles its equations; its time is its own "Run took"
(the solver loop, without set-up or compilation). Ours is run after a warm-up too (numba's cache
loaded), its time is the run's wall_seconds from summary.json (set-up and stepping, without the
Python start-up). Output is reduced to the first and last states on both sides.

    dam_break     PySPH's dam_break_2d (WCSPH, Wendland C2, h = 1.3 dx, dx = 0.03) against our
                  dam_break_2d at resolution 34 (dx = 0.0294: 2312 fluid particles against 2278),
                  same kernel, c0 and end time; ratio of particle-steps/s
    taylor_green  PySPH's taylor_green (EDAC, quintic spline, h = dx, Re 100) at nx 25 and 50 to
                  t = 0.5 against ours at several resolutions: its L1 velocity error and wall time
    sod           PySPH's sod_shocktube (ADKE, 640 + 80 particles) and our sod_1d at the same count,
                  both to t = 0.2, both scored by one function over the same interior window
"""

from __future__ import annotations

import argparse
import glob
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
PYSPH_VENV = ROOT / ".venv-pysph"
PYSPH_HOME = ROOT / ".pysph-home"


def install():
    if not (PYSPH_VENV / "bin" / "python").exists():
        subprocess.run([sys.executable, "-m", "venv", str(PYSPH_VENV)], check=True)
    subprocess.run([str(PYSPH_VENV / "bin" / "pip"), "install", "-q", "pysph==1.0b2", "matplotlib", "h5py"], check=True)


def pysph(example, args, out):
    env = dict(os.environ, HOME=str(PYSPH_HOME), OMP_NUM_THREADS="1")
    PYSPH_HOME.mkdir(exist_ok=True)
    cmd = [str(PYSPH_VENV / "bin" / "python"), "-m", f"pysph.examples.{example}", "--no-openmp", "--pfreq",
           "10000000", "-d", str(out), *args]
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=str(out.parent))
    took = re.findall(r"Run took: ([0-9.]+) secs", p.stdout + p.stderr)
    if p.returncode != 0 or not took:
        raise RuntimeError(f"PySPH {example} failed: {p.stderr[-2000:]}")
    files = sorted(glob.glob(str(out / "*.hdf5")))
    steps = int(re.findall(r"_(\d+)\.hdf5$", files[-1])[0])
    import h5py

    with h5py.File(files[-1], "r") as f:
        counts = {k: int((f[f"particles/{k}/arrays/tag"][:] == 0).sum()) for k in f["particles"]}
    return {"seconds": float(took[-1]), "steps": steps, "counts": counts, "last": files[-1]}


def ours(case, sets, out):
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    cmd = [sys.executable, "-m", "sph_mpi", case, "--output", str(out), "-q", "--overwrite"]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, capture_output=True, env=env)
    return json.loads((out / "summary.json").read_text())


def dam_break(work, tf):
    pysph("dam_break_2d", ["--tf", "0.02"], work / "pysph_db_warm")
    p = pysph("dam_break_2d", ["--tf", str(tf)], work / "pysph_db")
    sets = ["resolution=34", f"time.end={tf}", "output.every=null", "physics.viscosity.alpha=0.1"]
    ours("dam_break_2d", sets + ["time.end=0.01"], work / "ours_db")  # warm-up
    s = ours("dam_break_2d", sets, work / "ours_db")
    pf = p["counts"]["fluid"] * p["steps"] / p["seconds"]
    pa = sum(p["counts"].values()) * p["steps"] / p["seconds"]
    of = s["fluid_particles"] * s["steps"] / s["wall_seconds"]
    oa = s["particles"] * s["steps"] / s["wall_seconds"]
    return {"pysph": {**p, "fluid_psps": pf, "all_psps": pa}, "ours": {"seconds": s["wall_seconds"], "steps": s["steps"],
            "fluid": s["fluid_particles"], "particles": s["particles"], "fluid_psps": of, "all_psps": oa},
            "ratio_fluid_psps": of / pf, "ratio_all_psps": oa / pa, "ratio_wall_time_same_end": p["seconds"] / s["wall_seconds"]}


def taylor_green(work, nxs_pysph, res_ours):
    pysph("taylor_green", ["--scheme", "edac", "--nx", "10", "--tf", "0.01"], work / "pysph_tg_warm")
    rows = []
    for nx in nxs_pysph:
        out = work / f"pysph_tg_{nx}"
        p = pysph("taylor_green", ["--scheme", "edac", "--nx", str(nx), "--tf", "0.5"], out)
        l1 = float(np.load(out / "results.npz")["l1"][-1])
        rows.append({"code": "PySPH EDAC", "resolution": nx, "seconds": p["seconds"], "l1": l1, "steps": p["steps"]})
    from sph_mpi.case import load_case
    from sph_mpi.reference import evaluate

    ours("taylor_green_2d", ["resolution=16", "time.end=0.01"], work / "ours_tg_warm")
    for r in res_ours:
        out = work / f"ours_tg_{r}"
        s = ours("taylor_green_2d", [f"resolution={r}", "time.end=0.5", "output.every=0.5"], out)
        e = evaluate(load_case(str(out / "case.yaml")), out)
        rows.append({"code": "sph-mpi", "resolution": r, "seconds": s["wall_seconds"], "l1": e["error_l1"],
                     "steps": s["steps"]})
    return rows


def sod_l1(x, rho, x0, t, window):
    from sph_mpi.reference.riemann import riemann

    sel = (x >= x0 + window[0]) & (x <= x0 + window[1])
    r, _, _ = riemann(x[sel], t, (1.0, 0.0, 1.0), (0.125, 0.0, 0.1), 1.4, x0)
    return float(np.abs(rho[sel] - r).mean()), int(sel.sum())


def sod(work, window=(-0.45, 0.45)):
    pysph("gas_dynamics.sod_shocktube", ["--tf", "0.01"], work / "pysph_sod_warm")
    p = pysph("gas_dynamics.sod_shocktube", ["--tf", "0.2"], work / "pysph_sod")
    import h5py

    with h5py.File(p["last"], "r") as f:
        a = f["particles/fluid/arrays"]
        real = a["tag"][:] == 0
        px, prho = a["x"][:][real], a["rho"][:][real]
    pl1, pn = sod_l1(px, prho, 0.0, 0.2, window)
    ours("sod_1d", ["time.end=0.01"], work / "ours_sod_warm")
    out = work / "ours_sod"
    s = ours("sod_1d", ["output.every=0.2"], out)
    from sph_mpi.io import read_snapshot

    snap = read_snapshot(sorted(out.glob("snapshot_*.h5"))[-1])
    ol1, on = sod_l1(snap.fields["position"][:, 0], snap.fields["density"], 0.5, snap.time, window)
    return {"window_about_x0": window, "pysph": {"l1_density": pl1, "particles_in_window": pn, "seconds": p["seconds"],
                                                  "steps": p["steps"], "particles": p["counts"]},
            "ours": {"l1_density": ol1, "particles_in_window": on, "seconds": s["wall_seconds"], "steps": s["steps"]}}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--install", action="store_true", help="install PySPH 1.0b2 into .venv-pysph and stop")
    ap.add_argument("--what", default="dam_break,taylor_green,sod")
    ap.add_argument("--tf", type=float, default=0.8, help="dam break end time (PySPH's crashes near 0.9)")
    ap.add_argument("--work", default="/tmp/sph_vs_pysph")
    ap.add_argument("--out", default=str(ROOT / "benchmarks" / "results"))
    a = ap.parse_args(argv)
    if a.install:
        install()
        return 0
    if not (PYSPH_VENV / "bin" / "python").exists():
        print("PySPH is not installed: run with --install first", file=sys.stderr)
        return 2
    work = Path(a.work)
    work.mkdir(parents=True, exist_ok=True)
    res, md = {}, ["# sph-mpi and PySPH 1.0b2 side by side (one core each, same machine, same run)", ""]
    what = a.what.split(",")
    if "dam_break" in what:
        d = res["dam_break"] = dam_break(work, a.tf)
        md += ["## Dam break, to t = %g s" % a.tf, "",
               "| code | fluid particles | all particles | steps | seconds | fluid particle-steps/s | all particle-steps/s |",
               "|---|---|---|---|---|---|---|",
               f"| PySPH WCSPH | {d['pysph']['counts']['fluid']} | {sum(d['pysph']['counts'].values())} | "
               f"{d['pysph']['steps']} | {d['pysph']['seconds']:.2f} | {d['pysph']['fluid_psps']:.3e} | {d['pysph']['all_psps']:.3e} |",
               f"| sph-mpi | {d['ours']['fluid']} | {d['ours']['particles']} | {d['ours']['steps']} | "
               f"{d['ours']['seconds']:.2f} | {d['ours']['fluid_psps']:.3e} | {d['ours']['all_psps']:.3e} |", "",
               f"Ratio of fluid particle-steps/s: {d['ratio_fluid_psps']:.2f}; of all particle-steps/s: "
               f"{d['ratio_all_psps']:.2f}; of wall time to the same end time: {d['ratio_wall_time_same_end']:.2f} "
               "(PySPH takes a fixed dt = 0.125 h / c0; ours is adaptive, CFL 0.25).", ""]
    if "taylor_green" in what:
        rows = res["taylor_green"] = taylor_green(work, [25, 50], [16, 20, 24, 25, 32])
        md += ["## Taylor-Green, Re 100, t = 0.5 (L1 of |u| as PySPH's post-processing computes it)", "",
               "| code | resolution | steps | seconds | L1 |", "|---|---|---|---|---|"]
        md += [f"| {r['code']} | {r['resolution']} | {r['steps']} | {r['seconds']:.2f} | {r['l1']:.4f} |" for r in rows]
        md.append("")
    if "sod" in what:
        s = res["sod"] = sod(work)
        md += ["## Sod shock tube, t = 0.2, one metric: mean |rho - rho_exact| over x0 - 0.45 .. x0 + 0.45", "",
               "| code | particles in the tube | compared | steps | seconds | L1(rho) |", "|---|---|---|---|---|---|",
               f"| PySPH ADKE | {s['pysph']['particles']['fluid']} | {s['pysph']['particles_in_window']} | "
               f"{s['pysph']['steps']} | {s['pysph']['seconds']:.2f} | {s['pysph']['l1_density']:.5f} |",
               f"| sph-mpi | 720 | {s['ours']['particles_in_window']} | {s['ours']['steps']} | {s['ours']['seconds']:.2f} | "
               f"{s['ours']['l1_density']:.5f} |", ""]
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "vs_pysph.md").write_text("\n".join(md) + "\n")
    (out / "vs_pysph.json").write_text(json.dumps(res, indent=2, default=str))
    print("\n".join(md))
    return 0


if __name__ == "__main__":
    sys.exit(main())
