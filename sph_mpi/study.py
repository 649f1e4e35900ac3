"""``sph-mpi study``: what error each core-second buys, and which setting buys the most.

    sph-mpi study CASE --resolution 25,50,100 [--ranks 1,2] [--vary KEY=V1,V2]... [--set K=V]...
                  --output DIR

Runs the case at every resolution, rank count and combination of the varied keys (a kernel, a
remedy switched on or off with ``null``, a coefficient; ``--vary`` may be given for several
keys), each as its own ``mpirun`` process so that a run that fails is recorded rather than
ending the study. Each finished run is scored against the case's reference
(``sph_mpi.reference``): its primary error ``error_primary`` is a norm (``metrics.PRIMARY``
names it), the other error_* are reported beside it. Cost is counted as a machine-independent
reader wants it: ``stepping_seconds``, ``core_seconds`` (ranks x stepping seconds: runs on
different rank counts compare), ``setup_seconds`` and ``compile_seconds`` apart, and
``particle_steps``. Writes

    study.csv               one row per run: settings, cost, status, every error
    study.md                that table; per group of settings the order of convergence of the
                            primary error fitted by least squares over all resolutions, with
                            the spread of the pairwise orders and, where they agree, the
                            Richardson-extrapolated error at infinite resolution; the Pareto
                            front (no other run is both cheaper and more accurate) and, per
                            error level, the cheapest setting that reaches it
    error_vs_cost.png       the primary error against core-seconds, log-log, one line per
                            group, the Pareto front drawn through its runs

A peer's points are drawn with ours and listed in study.md where ``benchmarks/results/peers.csv``
(written by ``benchmarks/vs_pysph.py``; ``--peers FILE`` for another) holds results of the same
case scored by the same primary error at the same end time: each with the cost of our cheapest run
that is at least as accurate.

A case without a reference says so and reports no errors; nothing is invented.
"""

from __future__ import annotations

import csv
import itertools
import json
import math
from pathlib import Path

import numpy as np

from .case import load_case
from .commands import Parser, subcommand
from .errors import EXIT_CASE, CaseError, make_output_folder
from .reference import evaluate
from .runs import run_one

PEERS = Path(__file__).resolve().parents[1] / "benchmarks" / "results" / "peers.csv"  # in a clone, not a wheel
PEER_COLUMNS = ("case", "primary", "time_end", "code", "setting", "resolution", "particles", "steps",
                "core_seconds", "error_primary", "source")

LEVELS = (0.3, 0.1, 0.03, 0.01, 0.003, 0.001, 0.0003, 0.0001)  # error levels a recommendation is given for
STABLE_SPREAD = 0.5  # pairwise orders within this of the fit: the order is stable, Richardson applies


def _label(res, ranks, setting):
    v = "".join("_" + "".join(c if c.isalnum() or c in ".-" else "-" for c in str(val)) for _, val in setting)
    return f"r{res}_n{ranks}{v}"


def fitted_order(rows, metric="error_primary"):
    """The order p of e ~ C r^-p fitted by least squares over every resolution of one group, the
    pairwise orders between successive resolutions, their spread (largest minus smallest), and
    the Richardson-extrapolated error e_N - (e_{N-1} - e_N) / ((r_N / r_{N-1})^p - 1) where the
    pairwise orders all lie within STABLE_SPREAD of p (None otherwise). None: fewer than two
    resolutions with a positive error."""
    pts = sorted((r["resolution"], r[metric]) for r in rows if isinstance(r.get(metric), float) and r[metric] > 0)
    if len(pts) < 2 or len({p[0] for p in pts}) < 2:
        return None
    res, err = np.log([p[0] for p in pts]), np.log([p[1] for p in pts])
    p = -float(np.polyfit(res, err, 1)[0])
    pairs = [(r1, r2, math.log(e1 / e2) / math.log(r2 / r1)) for (r1, e1), (r2, e2) in zip(pts, pts[1:]) if r2 != r1]
    spread = max(q for *_, q in pairs) - min(q for *_, q in pairs)
    stable = len(pairs) >= 2 and all(abs(q - p) <= STABLE_SPREAD for *_, q in pairs) and p > 0
    (r1, e1), (r2, e2) = pts[-2], pts[-1]
    extrapolated = e2 - (e1 - e2) / ((r2 / r1) ** p - 1.0) if stable else None
    return {"order": p, "pairs": pairs, "spread": spread, "extrapolated": extrapolated}


def pareto_front(rows, cost="core_seconds", metric="error_primary"):
    """The runs no other run beats on both cost and error, cheapest first."""
    pts = sorted((r for r in rows if isinstance(r.get(metric), float) and isinstance(r.get(cost), float)),
                 key=lambda r: (r[cost], r[metric]))
    front, best = [], math.inf
    for r in pts:
        if r[metric] < best:
            front.append(r)
            best = r[metric]
    return front


def recommendations(front, metric="error_primary"):
    """(level, the cheapest run of the front within it) for each error level some run reaches."""
    out = []
    for level in LEVELS:
        ok = [r for r in front if r[metric] <= level]
        if ok:
            out.append((level, ok[0]))
    return out


def peer_points(path, case_name, primary, time_end):
    """The rows of a peers file (``PEER_COLUMNS``) for this case, scored by this primary error and,
    where the row names one, run to this end time (a blank ``time_end``: the metric does not
    depend on it, e.g. a front compared over a window of the experiment's clock)."""
    if path is None or not Path(path).is_file():
        return []
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if rows and set(PEER_COLUMNS) - set(rows[0]):
        raise CaseError(f"{path}: a peers file has the columns {', '.join(PEER_COLUMNS)}")
    out = []
    for r in rows:
        if r["case"] != case_name or r["primary"] != primary:
            continue
        if r["time_end"] and not math.isclose(float(r["time_end"]), float(time_end), rel_tol=1e-9):
            continue
        try:
            out.append({**r, "core_seconds": float(r["core_seconds"]), "error_primary": float(r["error_primary"])})
        except ValueError:
            raise CaseError(f"{path}: a row of {case_name} has a core_seconds or error_primary that is not a number: "
                            f"{r['core_seconds']!r}, {r['error_primary']!r}") from None
    return out


def peers_file(arg):
    """``--peers``: None for 'none'; the default file may be absent (an installed package), another must exist."""
    if arg == "none":
        return None
    if arg != str(PEERS) and not Path(arg).is_file():
        raise CaseError(f"--peers: no such file: {arg}")
    return arg


def matched_cost(peer, rows, cost="core_seconds", metric="error_primary"):
    """Our cheapest run at least as accurate as the peer's point, or None."""
    ok = [r for r in rows if isinstance(r.get(metric), float) and isinstance(r.get(cost), float)
          and r[metric] <= peer[metric]]
    return min(ok, key=lambda r: r[cost]) if ok else None


def study(case_name, resolutions, ranks_list, vary, sets, output, timeout=3600, log=print, peers=PEERS):
    """``vary``: a list of (key, values); every combination is run at every resolution and rank
    count. ``peers``: a peers file whose matching points are drawn and listed (None: none)."""
    output = make_output_folder(output)
    keys = [k for k, _ in vary]
    base = load_case(case_name, list(sets))  # validates the case and the overrides up front
    has_reference = base.get("reference") is not None
    if not has_reference:
        log(f"{case_name} has no reference (no exact solution or experiment): the study reports run "
            "times only, no errors")
    settings = [tuple(zip(keys, combo)) for combo in itertools.product(*[v for _, v in vary])]
    for setting in settings:  # a bad value is a case error before any run
        load_case(case_name, list(sets) + [f"{k}={v}" for k, v in setting])
    rows = []
    for setting, ranks, res in itertools.product(settings, ranks_list, resolutions):
        extra = list(sets) + [f"{k}={v}" for k, v in setting]
        out = output / "runs" / _label(res, ranks, setting)
        log(f"running {case_name} resolution {res} on {ranks} rank(s)" + "".join(f", {k}={v}" for k, v in setting))
        rc, wall, last = run_one(case_name, res, ranks, extra, out, timeout)
        row = {"case": case_name, "resolution": res, "ranks": ranks, "process_seconds": round(wall, 3), **dict(setting)}
        summary = out / "summary.json"
        if summary.exists():
            s = json.loads(summary.read_text())
            step = float(s["stepping_seconds"])
            row.update(particles=s["particles"], steps=s["steps"], status=s["status"],
                       stepping_seconds=round(step, 4), core_seconds=round(step * s["ranks"], 4),
                       setup_seconds=round(float(s["wall_seconds"]) - step, 4),
                       compile_seconds=round(float(s["compile_seconds"]), 4),
                       particle_steps=int(s["particles"]) * int(s["steps_this_run"]))
        else:
            row.update(status=f"failed (exit {rc}): {last}")
        if rc == 0 and has_reference:
            try:
                errs = evaluate(load_case(str(out / "case.yaml")), out)
                row.update({k: float(v) for k, v in errs.items()  # scalars: a per-material dict stays out
                            if k.startswith("error_") and isinstance(v, (int, float))})
                row["primary"] = errs["primary"]
            except (ValueError, FileNotFoundError) as e:  # the run cannot be scored: said, not hidden
                row["status"] = f"not scored: {e}"
        elif rc != 0:
            row["status"] = f"{'unstable' if rc == 3 else 'failed'} (exit {rc}): {last}"
        rows.append(row)
    metrics = sorted({k for r in rows for k in r if k.startswith("error_")}, key=lambda m: (m != "error_primary", m))
    cols = ["case", "resolution", "particles", "ranks"] + keys + \
        ["steps", "particle_steps", "stepping_seconds", "core_seconds", "setup_seconds", "compile_seconds",
         "process_seconds", "status"] + metrics
    with open(output / "study.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({c: r.get(c, "") for c in cols})
    primary = next((r["primary"] for r in rows if "primary" in r), None)
    others = peer_points(peers, base["name"], primary, base["time"]["end"]) if primary else []
    _write_markdown(output / "study.md", case_name, rows, cols, keys, settings, ranks_list, has_reference, primary,
                    others)
    if "error_primary" in metrics:
        _plot(output / "error_vs_cost.png", case_name, rows, keys, settings, ranks_list, primary, others)
    return rows


def _fmt(v):
    if isinstance(v, float):
        return f"{v:.4g}"
    return "" if v is None else str(v)


def _groups(rows, keys, settings, ranks_list):
    """(name, rows) per setting and rank count: the runs that differ by resolution only."""
    for setting in settings:
        for ranks in ranks_list:
            g = [r for r in rows if r["ranks"] == ranks and all(r.get(k) == v for k, v in setting)]
            parts = [f"{k}={v}" for k, v in setting] + ([f"{ranks} rank(s)"] if len(ranks_list) > 1 else [])
            yield ", ".join(parts) or "all", g


def _setting_text(r, keys):
    return ", ".join([f"resolution {r['resolution']}", f"{r['ranks']} rank(s)"] + [f"{k}={r.get(k)}" for k in keys])


def _write_markdown(path, case_name, rows, cols, keys, settings, ranks_list, has_reference, primary, others):
    lines = [f"# Study: {case_name}", ""]
    if not has_reference:
        lines += [f"{case_name} has no reference solution or experiment: run times only.", ""]
    lines += ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    lines += ["| " + " | ".join(_fmt(r.get(c)) for c in cols) + " |" for r in rows]
    if primary is not None:
        lines += ["", f"The primary error is `{primary}` in absolute value (`error_primary`); cost is core-seconds of "
                  "stepping (ranks x stepping seconds), set-up and compilation apart.", "",
                  "## Order of convergence of the primary error", "",
                  "p fitted by least squares to log e = log C - p log r over every resolution; the pairwise orders "
                  "between successive resolutions, their spread, and the Richardson-extrapolated error where "
                  f"every pairwise order lies within {STABLE_SPREAD} of p (a floor the method converges to, "
                  "when the reference is an experiment).", ""]
        for name, g in _groups(rows, keys, settings, ranks_list):
            o = fitted_order(g)
            if o is None:
                continue
            pairs = "; ".join(f"{r1} -> {r2}: {q:.2f}" for r1, r2, q in o["pairs"])
            ext = "" if o["extrapolated"] is None else f", extrapolated error {o['extrapolated']:.3g}"
            lines.append(f"- {name}: p = {o['order']:.2f} (pairwise {pairs}; spread {o['spread']:.2f}){ext}")
        front = pareto_front(rows)
        lines += ["", "## Pareto front: the least error for the cost", "",
                  "| core-seconds | error | setting |", "|---|---|---|"]
        lines += [f"| {r['core_seconds']:.4g} | {r['error_primary']:.4g} | {_setting_text(r, keys)} |" for r in front]
        rec = recommendations(front)
        if rec:
            lines += ["", "Recommended, per error level (the cheapest run of the front that reaches it):", ""]
            lines += [f"- error <= {level:g}: {_setting_text(r, keys)} ({r['core_seconds']:.3g} core-s)"
                      for level, r in rec]
        if others:
            lines += ["", "## Peers: the same case, the same primary error", "",
                      "Core-seconds of the peer's stepping loop on one core, measured where its source says (compare "
                      "costs only when this study ran on that machine); beside it our cheapest run of this study "
                      "at least as accurate.", "",
                      "| code | setting | resolution | core-seconds | error | ours at least as accurate | cost ratio | "
                      "source |", "|---|---|---|---|---|---|---|---|"]
            for o in others:
                m = matched_cost(o, rows)
                ours = "none of these runs" if m is None else f"{_setting_text(m, keys)}: {m['error_primary']:.4g} " \
                    f"in {m['core_seconds']:.4g} core-s"
                ratio = "" if m is None or m["core_seconds"] <= 0 else f"{o['core_seconds'] / m['core_seconds']:.3g}"
                lines.append(f"| {o['code']} | {o['setting']} | {o['resolution']} | {o['core_seconds']:.4g} | "
                             f"{o['error_primary']:.4g} | {ours} | {ratio} | {o['source']} |")
    path.write_text("\n".join(lines) + "\n")


def _plot(path, case_name, rows, keys, settings, ranks_list, primary, others):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 5))
    for name, g in _groups(rows, keys, settings, ranks_list):
        pts = sorted((r["core_seconds"], r["error_primary"], r["resolution"]) for r in g
                     if isinstance(r.get("error_primary"), float) and r["error_primary"] > 0)
        if not pts:
            continue
        ax.loglog([p[0] for p in pts], [p[1] for p in pts], "o-", label=name)
        for t, e, res in pts:
            ax.annotate(str(res), (t, e), textcoords="offset points", xytext=(4, 4), fontsize=8)
    for code in sorted({o["code"] for o in others}):
        pts = sorted((o["core_seconds"], o["error_primary"], o["resolution"]) for o in others
                     if o["code"] == code and o["error_primary"] > 0)
        ax.loglog([p[0] for p in pts], [p[1] for p in pts], "s:", color="0.4", mfc="none", label=f"{code} (peer)")
        for t, e, res in pts:
            ax.annotate(str(res), (t, e), textcoords="offset points", xytext=(4, -10), fontsize=8, color="0.4")
    front = [r for r in pareto_front(rows) if r["error_primary"] > 0]
    if front:
        ax.step([r["core_seconds"] for r in front], [r["error_primary"] for r in front], "k--", where="post",
                lw=1, label="Pareto front")
    ax.set_xlabel("core-seconds of stepping (ranks x s)")
    ax.set_ylabel(f"{primary} (absolute)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(f"{case_name}: error against cost (labels: resolution)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


@subcommand("study")
def study_main(argv) -> int:
    p = Parser(prog="sph-mpi study", description="Error against cost over resolutions and settings.")
    p.add_argument("case")
    p.add_argument("--resolution", required=True, help="comma-separated resolutions, e.g. 25,50,100")
    p.add_argument("--ranks", default="1", help="comma-separated rank counts (default 1)")
    p.add_argument("--vary", action="append", default=[], metavar="KEY=V1,V2",
                   help="a case key and the values to try, e.g. physics.kernel=wendland_c2,quintic_spline or "
                        "physics.shifting={},null; repeat for several keys (every combination runs)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    p.add_argument("--output", "-o", required=True)
    p.add_argument("--timeout", type=float, default=3600, help="seconds allowed to each run")
    p.add_argument("--peers", default=str(PEERS), metavar="FILE",
                   help="a peer's results to draw with ours (default benchmarks/results/peers.csv where present; "
                        "'none': no peers)")
    a = p.parse_args(argv)
    peers = peers_file(a.peers)
    try:
        res = [int(r) for r in a.resolution.split(",")]
        ranks = [int(r) for r in a.ranks.split(",")]
    except ValueError:
        raise CaseError(f"--resolution and --ranks take comma-separated integers, not {a.resolution!r}, "
                        f"{a.ranks!r}") from None
    vary = []
    for v in a.vary:
        if "=" not in v:
            raise CaseError(f"--vary {v}: expected KEY=V1,V2")
        k, vals = v.split("=", 1)
        if k in (key for key, _ in vary) or k == "resolution":
            raise CaseError(f"--vary {v}: {k} is varied already" + (" (--resolution)" if k == "resolution" else ""))
        vary.append((k, _split_values(vals)))
    rows = study(a.case, res, ranks, vary, a.set, a.output, a.timeout, peers=peers)
    print(f"wrote {a.output}/study.csv, study.md" + (", error_vs_cost.png" if any(
        "error_primary" in r for r in rows) else ""))
    return 0 if all(r["status"] == "completed" for r in rows) else EXIT_CASE


def _split_values(text):
    """Split V1,V2 at top-level commas (a value may be a list or mapping: [1, 2] or {a: 1})."""
    out, depth, cur = [], 0, ""
    for ch in text:
        if ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
        if ch == "," and depth == 0:
            out.append(cur)
            cur = ""
        else:
            cur += ch
    out.append(cur)
    return [v.strip() for v in out if v.strip()]
