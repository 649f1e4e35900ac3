"""sph-mpi side by side with PySPH 1.0b2 on this machine: throughput and errors, same run.

    .venv/bin/python benchmarks/vs_pysph.py --install          # PySPH into .venv-pysph (~3 min, once)
    .venv/bin/python benchmarks/vs_pysph.py [--what dam_break,front,taylor_green,sod] [--out benchmarks/results]

PySPH is run serially as in shared/PEERS.md (``--no-openmp``, OMP_NUM_THREADS=1, its cache in a
separate HOME) after a warm-up run that compiles its equations; its time is its own "Run took"
(the solver loop, without set-up or compilation). Ours is run after a warm-up too (numba's cache
loaded): on the dam break its time is the same loop, stepping_seconds from summary.json (with the
set-up, wall_seconds, beside it); on Taylor-Green and Sod it is wall_seconds (set-up and stepping,
without the Python start-up). Output is reduced to the first and last states on both sides.

    dam_break     PySPH's dam_break_2d (WCSPH, Wendland C2, h = 1.3 dx, dx = 0.03) against our
                  dam_break_2d at resolution 34 (dx = 0.0294: 2312 fluid particles against 2278),
                  same kernel, c0 and end time; ratio of particle-steps/s, over alternated rounds
    front         the surge front of both dam breaks against Martin & Moyce (1952), one metric
    taylor_green  PySPH's taylor_green (EDAC, quintic spline, h = dx, Re 100) at nx 16, 25, 32, 50
                  to t = 0.5 and nx 16, 25, 32 to t = 2, against ours at several resolutions: its L1
                  velocity error and wall time
    sod           PySPH's sod_shocktube (ADKE, 640 + 80 particles) and our sod_1d at the same count,
                  both to t = 0.2, both scored by one function over the same interior window, and
                  over the bundled case's window

Besides vs_pysph.md and .json it writes peers.csv: PySPH's points scored exactly as ``sph-mpi study``
scores the bundled case (its primary error, ``sph_mpi.reference.metrics.PRIMARY``), with the cost of
its stepping loop on one core, which the study draws beside ours.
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


def pysph(example, args, out, pfreq=10_000_000):
    env = dict(os.environ, HOME=str(PYSPH_HOME), OMP_NUM_THREADS="1")
    PYSPH_HOME.mkdir(exist_ok=True)
    cmd = [str(PYSPH_VENV / "bin" / "python"), "-m", f"pysph.examples.{example}", "--no-openmp", "--pfreq",
           str(pfreq), "-d", str(out), *args]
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


def dam_break(work, tf, rounds):
    """``rounds`` runs of each code, alternated (the machine's load drifts: each round's two runs
    share it). Ours is timed like PySPH's "Run took", the stepping loop without set-up
    (``stepping_seconds``); ``wall_seconds`` (set-up included) is reported beside it."""
    pysph("dam_break_2d", ["--tf", "0.02"], work / "pysph_db_warm")
    sets = ["resolution=34", f"time.end={tf}", "output.every=null", "physics.viscosity.alpha=0.1"]
    ours("dam_break_2d", sets + ["time.end=0.01"], work / "ours_db")  # warm-up
    runs = []
    for _ in range(rounds):
        p = pysph("dam_break_2d", ["--tf", str(tf)], work / "pysph_db")
        s = ours("dam_break_2d", sets, work / "ours_db")
        pf = p["counts"]["fluid"] * p["steps"] / p["seconds"]
        of = s["fluid_particles"] * s["steps"] / s["stepping_seconds"]
        runs.append({"pysph": {**p, "fluid_psps": pf, "all_psps": sum(p["counts"].values()) * p["steps"] / p["seconds"]},
                     "ours": {"seconds": s["stepping_seconds"], "wall_seconds": s["wall_seconds"], "steps": s["steps"],
                              "fluid": s["fluid_particles"], "particles": s["particles"], "fluid_psps": of,
                              "all_psps": s["particles"] * s["steps"] / s["stepping_seconds"]},
                     "ratio_fluid_psps": of / pf,
                     "ratio_fluid_psps_with_setup": s["fluid_particles"] * s["steps"] / s["wall_seconds"] / pf})
    ratios = sorted(r["ratio_fluid_psps"] for r in runs)
    return {"rounds": runs, "median_ratio_fluid_psps": ratios[len(ratios) // 2],
            "min_ratio_fluid_psps": ratios[0], "max_ratio_fluid_psps": ratios[-1]}


def pysph_front(out, g=9.81):
    """(T, Z/a) of PySPH's dam break output, measured as ours is (sph_mpi.reference.liquids): the
    largest x of the fluid within 2 dx of the floor (sph_mpi.probes.front_position), from the wall
    face, over the column width, T = t sqrt(2 g / a). A face lies halfway between the innermost
    wall particles and the first fluid row; a is the column's width from the back wall's face, half
    a spacing beyond its last particles."""
    from sph_mpi.probes import front_position

    import h5py

    files = sorted(glob.glob(str(out / "*.hdf5")), key=lambda f: int(re.findall(r"_(\d+)\.hdf5$", f)[0]))
    with h5py.File(files[0], "r") as f:
        xf = f["particles/fluid/arrays/x"][:]
        xb = f["particles/boundary/arrays/x"][:]
        yf = f["particles/fluid/arrays/y"][:]
        yb = f["particles/boundary/arrays/y"][:]
    dx = float(np.diff(np.unique(np.round(xf, 9))).min())
    face = 0.5 * (xb[xb < xf.min()].max() + xf.min())
    floor = 0.5 * (yb[yb < yf.min()].max() + yf.min())
    a = xf.max() + 0.5 * dx - face
    T, Z = [], []
    for fn in files:
        with h5py.File(fn, "r") as f:
            T.append(float(f["solver_data"].attrs["t"]) * np.sqrt(2 * g / a))
            x = np.stack([f["particles/fluid/arrays/x"][:], f["particles/fluid/arrays/y"][:]], axis=1)
            Z.append((front_position(x, np.zeros(len(x), np.int8), floor, dx) - face) / a)
    return np.array(T), np.array(Z), a


def dam_break_front(work, tf=0.75):
    """The surge front against Martin & Moyce (1952), Table 2 on their clock, on both codes:
    PySPH's dam break as run for the throughput and ours at the same resolution and viscosity,
    both with output every ~0.008 s, scored by one function
    (sph_mpi.reference.liquids.front_comparison)."""
    from sph_mpi.case import load_case
    from sph_mpi.reference.liquids import front_comparison, martin_moyce

    out = work / "pysph_db_front"
    p = pysph("dam_break_2d", ["--tf", str(tf)], out, pfreq=100)  # dt 7.8e-5 s: a file every 0.0078 s
    T, Z, a = pysph_front(out)
    theirs = front_comparison(T, Z)
    coarser = []  # PySPH's other resolutions, for the study's picture: its dt = 0.125 h / c0, a file every ~0.008 s
    for dx in (0.05, 0.04):
        q = pysph("dam_break_2d", ["--tf", str(tf), "--dx", str(dx)], work / f"pysph_db_front_{dx:g}",
                  pfreq=round(100 * 0.03 / dx))
        Tq, Zq, aq = pysph_front(work / f"pysph_db_front_{dx:g}")
        e = front_comparison(Tq, Zq)
        coarser.append({"dx": dx, "resolution": round(aq / dx), "seconds": q["seconds"], "steps": q["steps"],
                        "fluid": q["counts"]["fluid"], "error_front_shifted_max": e["error_front_shifted_max"]})
    mine = work / "ours_db_front"
    ours("dam_break_2d", ["resolution=34", f"time.end={tf}", "output.every=0.0078", "physics.viscosity.alpha=0.1"],
         mine)
    return {"pysph": {**theirs, "column_width": a, "seconds": p["seconds"], "steps": p["steps"],
                      "fluid": p["counts"]["fluid"]}, "pysph_coarser": coarser,
            "ours": martin_moyce(load_case(str(mine / "case.yaml")), mine)}


def taylor_green(work, nxs_pysph, res_ours, nxs_pysph_t2=()):
    """PySPH at ``nxs_pysph`` to t = 0.5 (and ``nxs_pysph_t2`` to t = 2), ours at ``res_ours`` to t = 0.5."""
    pysph("taylor_green", ["--scheme", "edac", "--nx", "10", "--tf", "0.01"], work / "pysph_tg_warm")
    rows = []
    for tf, nxs in ((0.5, nxs_pysph), (2.0, nxs_pysph_t2)):
        for nx in nxs:
            out = work / f"pysph_tg_{nx}_{tf:g}"
            p = pysph("taylor_green", ["--scheme", "edac", "--nx", str(nx), "--tf", str(tf)], out)
            l1 = float(np.load(out / "results.npz")["l1"][-1])
            rows.append({"code": "PySPH EDAC", "resolution": nx, "seconds": p["seconds"], "l1": l1, "steps": p["steps"],
                         "tf": tf, "particles": nx * nx})
    from sph_mpi.case import load_case
    from sph_mpi.reference import evaluate

    ours("taylor_green_2d", ["resolution=16", "time.end=0.01"], work / "ours_tg_warm")
    for r in res_ours:
        out = work / f"ours_tg_{r}"
        s = ours("taylor_green_2d", [f"resolution={r}", "time.end=0.5", "output.every=0.5"], out)
        e = evaluate(load_case(str(out / "case.yaml")), out)
        rows.append({"code": "sph-mpi", "resolution": r, "seconds": s["wall_seconds"], "l1": e["error_l1"],
                     "steps": s["steps"], "tf": 0.5, "particles": s["particles"]})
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
    from sph_mpi.case import load_case

    case = load_case("sod_1d")  # the bundled case's window, about its x0, as the study scores it
    x0 = case["particles"][0]["x0"]
    case_window = tuple(w - x0 for w in case["reference"]["window"])
    pl1_case, _ = sod_l1(px, prho, 0.0, 0.2, case_window)
    coarser = []  # PySPH at nl 160 and 320 (our resolutions 320 and 640), for the study's picture
    for nl in (160, 320):
        q = pysph("gas_dynamics.sod_shocktube", ["--tf", "0.2", "--nl", str(nl)], work / f"pysph_sod_{nl}")
        with h5py.File(q["last"], "r") as f:
            a = f["particles/fluid/arrays"]
            real = a["tag"][:] == 0
            l1, _ = sod_l1(a["x"][:][real], a["rho"][:][real], 0.0, 0.2, case_window)
        coarser.append({"nl": nl, "resolution": 2 * nl, "seconds": q["seconds"], "steps": q["steps"],
                        "particles": q["counts"]["fluid"], "l1_density_case_window": l1})
    ours("sod_1d", ["time.end=0.01"], work / "ours_sod_warm")
    out = work / "ours_sod"
    s = ours("sod_1d", ["output.every=0.2"], out)
    from sph_mpi.io import read_snapshot

    snap = read_snapshot(sorted(out.glob("snapshot_*.h5"))[-1])
    ol1, on = sod_l1(snap.fields["position"][:, 0], snap.fields["density"], 0.5, snap.time, window)
    return {"window_about_x0": window, "case_window_about_x0": case_window,
            "pysph": {"l1_density": pl1, "l1_density_case_window": pl1_case, "particles_in_window": pn,
                      "seconds": p["seconds"], "steps": p["steps"], "particles": p["counts"]}, "pysph_coarser": coarser,
            "ours": {"l1_density": ol1, "particles_in_window": on, "seconds": s["wall_seconds"], "steps": s["steps"]}}


def peer_rows(res):
    """peers.csv's rows (sph_mpi.study.PEER_COLUMNS): PySPH's points under the bundled cases' primary errors."""
    import datetime

    from sph_mpi.validation_report import machine_description

    src = f"benchmarks/vs_pysph.py, {datetime.date.today()}, {machine_description()}"
    rows = []
    for r in res.get("taylor_green", []):
        if r["code"].startswith("PySPH"):
            rows.append({"case": "taylor_green_2d", "primary": "error_l1", "time_end": r["tf"], "code": r["code"],
                         "setting": "quintic spline, h = dx, EDAC", "resolution": r["resolution"],
                         "particles": r["particles"], "steps": r["steps"], "core_seconds": r["seconds"],
                         "error_primary": r["l1"], "source": src})
    if "sod" in res:
        p = res["sod"]["pysph"]
        for q in res["sod"]["pysph_coarser"] + [{"nl": 640, "resolution": 1280, "seconds": p["seconds"], "steps": p["steps"],
                                        "particles": p["particles"]["fluid"],
                                        "l1_density_case_window": p["l1_density_case_window"]}]:
            rows.append({"case": "sod_1d", "primary": "error_l1_density", "time_end": 0.2, "code": "PySPH ADKE",
                         "setting": f"sod_shocktube, nl = {q['nl']}", "resolution": q["resolution"],
                         "particles": q["particles"], "steps": q["steps"], "core_seconds": q["seconds"],
                         "error_primary": q["l1_density_case_window"], "source": src})
    if "dam_break_front" in res:
        d = res["dam_break_front"]
        p = d["pysph"]
        # resolution: particles across the column, as ours counts it
        full = {"dx": 0.03, "resolution": round(p["column_width"] / 0.03), "seconds": p["seconds"],
                "steps": p["steps"], "fluid": p["fluid"], "error_front_shifted_max": p["error_front_shifted_max"]}
        for q in d["pysph_coarser"] + [full]:
            rows.append({"case": "dam_break_2d", "primary": "error_front_shifted_max", "time_end": "",
                         "code": "PySPH WCSPH", "setting": f"dam_break_2d, dx = {q['dx']:g}, alpha 0.1",
                         "resolution": q["resolution"], "particles": q["fluid"], "steps": q["steps"],
                         "core_seconds": q["seconds"], "error_primary": q["error_front_shifted_max"], "source": src})
    return rows


def write_peers(path, rows):
    """Write ``rows``, keeping the rows of an earlier peers.csv for the cases this run did not redo."""
    import csv

    from sph_mpi.study import PEER_COLUMNS

    redone = {(r["case"], r["primary"]) for r in rows}
    if path.exists():
        with open(path, newline="") as f:
            rows = [r for r in csv.DictReader(f) if (r["case"], r["primary"]) not in redone] + rows
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=PEER_COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--install", action="store_true", help="install PySPH 1.0b2 into .venv-pysph and stop")
    ap.add_argument("--what", default="dam_break,front,taylor_green,sod")
    ap.add_argument("--tf", type=float, default=0.8, help="dam break end time (PySPH's crashes near 0.9)")
    ap.add_argument("--rounds", type=int, default=3, help="dam break: alternated runs of each code")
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
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)

    def keep(name, result):  # each part's result on disk as soon as it is measured
        res[name] = result
        (work / "vs_pysph_partial.json").write_text(json.dumps(res, indent=2, default=str))
        return result

    if "dam_break" in what:
        d = keep("dam_break", dam_break(work, a.tf, a.rounds))
        r0 = d["rounds"][0]
        md += ["## Dam break, to t = %g s" % a.tf, "",
               f"PySPH WCSPH: {r0['pysph']['counts']['fluid']} fluid particles "
               f"({sum(r0['pysph']['counts'].values())} in all), {r0['pysph']['steps']} steps; sph-mpi: "
               f"{r0['ours']['fluid']} fluid ({r0['ours']['particles']} in all), {r0['ours']['steps']} steps "
               "(PySPH takes a fixed dt = 0.125 h / c0; ours is adaptive, CFL 0.25). Seconds are the stepping "
               "loop on both sides (PySPH's \"Run took\", our stepping_seconds); ours with its set-up beside it.",
               "", "| round | PySPH s | PySPH fluid p-steps/s | sph-mpi s | with set-up s | sph-mpi fluid p-steps/s "
               "| ratio | ratio with our set-up |", "|---|---|---|---|---|---|---|---|"]
        md += [f"| {k + 1} | {r['pysph']['seconds']:.2f} | {r['pysph']['fluid_psps']:.3e} | {r['ours']['seconds']:.2f} | "
               f"{r['ours']['wall_seconds']:.2f} | {r['ours']['fluid_psps']:.3e} | {r['ratio_fluid_psps']:.2f} | "
               f"{r['ratio_fluid_psps_with_setup']:.2f} |" for k, r in enumerate(d["rounds"])]
        md += ["", f"Ratio of fluid particle-steps/s: median {d['median_ratio_fluid_psps']:.2f} "
               f"(range {d['min_ratio_fluid_psps']:.2f}-{d['max_ratio_fluid_psps']:.2f} over {a.rounds} rounds).", ""]
    if "front" in what:
        f = keep("dam_break_front", dam_break_front(work))
        md += ["## Dam break surge front against Martin & Moyce (1952), Table 2 on their clock", "",
               "Both runs as in the throughput comparison (PySPH's dx = 0.03, ours resolution 34, artificial "
               "viscosity alpha 0.1 on both; our walls those of the bundled case), scored by one function "
               "(sph_mpi.reference.liquids.front_comparison): Z = the largest x of the fluid within 2 dx of the "
               "floor, from the wall face, over the column width; each clock shifted so that T = 1.19 where "
               "Z = 1.44, then the relative error at Table 2's points with T in 1.43..3.0.", "",
               "| code | " + " | ".join(f"T = {t:.2f}" for t in f["ours"]["front_T"])
               + " | shifted max | unshifted max | shift | dZ/dT |",
               "|---|" + "---|" * (len(f["ours"]["front_T"]) + 4)]
        for name, key in (("PySPH WCSPH", "pysph"), ("sph-mpi", "ours")):
            e = f[key]
            md.append(f"| {name} | " + " | ".join(f"{100 * x:+.2f} %" for x in e["front_shifted_relative"])
                      + f" | {100 * e['error_front_shifted_max']:.2f} % | {100 * e['error_front_unshifted_max']:.2f} % "
                      f"| {e['clock_shift']:+.3f} | {e['front_speed']:.3f} |")
        md += ["", "PySPH at coarser spacings (the points `sph-mpi study dam_break_2d` draws beside ours): "
               + "; ".join(f"dx = {q['dx']:g}: shifted max {100 * q['error_front_shifted_max']:.2f} % in "
                           f"{q['seconds']:.2f} s" for q in f["pysph_coarser"]) + ".", ""]
    if "taylor_green" in what:
        rows = keep("taylor_green", taylor_green(work, [16, 25, 32, 50], [16, 20, 24, 25, 32], [16, 25, 32]))
        md += ["## Taylor-Green, Re 100 (L1 of |u| as PySPH's post-processing computes it)", "",
               "| code | t | resolution | steps | seconds | L1 |", "|---|---|---|---|---|---|"]
        md += [f"| {r['code']} | {r['tf']:g} | {r['resolution']} | {r['steps']} | {r['seconds']:.2f} | {r['l1']:.4f} |"
               for r in rows]
        md.append("")
    if "sod" in what:
        s = keep("sod", sod(work))
        md += ["## Sod shock tube, t = 0.2, one metric: mean |rho - rho_exact| over x0 - 0.45 .. x0 + 0.45", "",
               "| code | particles in the tube | compared | steps | seconds | L1(rho) |", "|---|---|---|---|---|---|",
               f"| PySPH ADKE | {s['pysph']['particles']['fluid']} | {s['pysph']['particles_in_window']} | "
               f"{s['pysph']['steps']} | {s['pysph']['seconds']:.2f} | {s['pysph']['l1_density']:.5f} |",
               f"| sph-mpi | 720 | {s['ours']['particles_in_window']} | {s['ours']['steps']} | {s['ours']['seconds']:.2f} | "
               f"{s['ours']['l1_density']:.5f} |", "",
               f"Over the bundled case's window (the whole tube, as `sph-mpi study sod_1d` scores it) PySPH's "
               f"L1(rho) is {s['pysph']['l1_density_case_window']:.5f}: that is its point in peers.csv; at nl = "
               + ", ".join(f"{q['nl']}: {q['l1_density_case_window']:.5f} in {q['seconds']:.2f} s"
                           for q in s["pysph_coarser"]) + ".", ""]
    (out / "vs_pysph.md").write_text("\n".join(md) + "\n")
    (out / "vs_pysph.json").write_text(json.dumps(res, indent=2, default=str))
    write_peers(out / "peers.csv", peer_rows(res))
    print("\n".join(md))
    return 0


if __name__ == "__main__":
    sys.exit(main())
