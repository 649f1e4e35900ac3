"""``sph-mpi study``: what error each second of run time buys.

    sph-mpi study CASE --resolution 25,50,100 [--ranks 1,2] [--vary KEY=V1,V2] [--set K=V]...
                  --output DIR

Runs the case at every resolution, rank count and value of the varied key (a kernel, a remedy
switched on or off with ``null``, a coefficient), each as its own ``mpirun`` process so that a
run that fails is recorded rather than ending the study. Each finished run is scored against
the case's reference (``sph_mpi.reference``: an exact solution or an experiment). Writes

    study.csv               case, resolution, particles, ranks, the varied key, steps,
                            wall_seconds (the whole process), status, one error_* per metric
    study.md                that table, and the observed order of convergence of each error
                            between successive resolutions: p = log(e1 / e2) / log(r2 / r1)
    error_vs_runtime.png    error against wall time, log-log, one line per varied value

A case without a reference says so and reports no errors; nothing is invented.
"""

from __future__ import annotations

import csv
import itertools
import json
import math

from .case import load_case
from .commands import Parser, subcommand
from .errors import EXIT_CASE, CaseError, make_output_folder
from .reference import evaluate
from .runs import run_one


def _label(res, ranks, key, value):
    v = "" if key is None else "_" + "".join(c if c.isalnum() or c in ".-" else "-" for c in str(value))
    return f"r{res}_n{ranks}{v}"


def orders(rows, metric):
    """(r1, r2, p) between successive resolutions of one group of rows."""
    pts = sorted((r["resolution"], r[metric]) for r in rows if r.get(metric) not in (None, ""))
    out = []
    for (r1, e1), (r2, e2) in zip(pts, pts[1:]):
        if e1 > 0 and e2 > 0 and r2 != r1:
            out.append((r1, r2, math.log(e1 / e2) / math.log(r2 / r1)))
    return out


def study(case_name, resolutions, ranks_list, vary, sets, output, timeout=3600, log=print):
    output = make_output_folder(output)
    key, values = (None, [None]) if vary is None else vary
    base = load_case(case_name, list(sets))  # validates the case and the overrides up front
    has_reference = base.get("reference") is not None
    if not has_reference:
        log(f"{case_name} has no reference (no exact solution or experiment): the study reports run "
            "times only, no errors")
    rows = []
    for value, ranks, res in itertools.product(values, ranks_list, resolutions):
        extra = list(sets) + ([] if key is None else [f"{key}={value}"])
        load_case(case_name, extra + [f"resolution={res}"])  # a bad value is a case error before any run
        out = output / "runs" / _label(res, ranks, key, value)
        log(f"running {case_name} resolution {res} on {ranks} rank(s)" + ("" if key is None else f", {key}={value}"))
        rc, wall, last = run_one(case_name, res, ranks, extra, out, timeout)
        row = {"case": case_name, "resolution": res, "ranks": ranks, "wall_seconds": round(wall, 3)}
        if key is not None:
            row[key] = value
        summary = out / "summary.json"
        if summary.exists():
            s = json.loads(summary.read_text())
            row.update(particles=s["particles"], steps=s["steps"], status=s["status"],
                       stepping_seconds=round(s["stepping_seconds"], 3))
        else:
            row.update(particles="", steps="", status=f"failed (exit {rc}): {last}")
        if rc == 0 and has_reference:
            errs = evaluate(load_case(str(out / "case.yaml")), out)
            row.update({k: v for k, v in errs.items() if k.startswith("error_")})
        elif rc != 0:
            row["status"] = f"{'unstable' if rc == 3 else 'failed'} (exit {rc}): {last}"
        rows.append(row)
    metrics = sorted({k for r in rows for k in r if k.startswith("error_")})
    cols = ["case", "resolution", "particles", "ranks"] + ([key] if key else []) + \
        ["steps", "wall_seconds", "status"] + metrics
    with open(output / "study.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({c: r.get(c, "") for c in cols})
    _write_markdown(output / "study.md", case_name, rows, cols, metrics, key, values, ranks_list, has_reference)
    if metrics:
        _plot(output / "error_vs_runtime.png", case_name, rows, metrics, key, values, ranks_list)
    return rows


def _fmt(v):
    if isinstance(v, float):
        return f"{v:.4g}"
    return "" if v is None else str(v)


def _groups(rows, key, values, ranks_list):
    for value in values:
        for ranks in ranks_list:
            g = [r for r in rows if r["ranks"] == ranks and (key is None or r.get(key) == value)]
            name = ", ".join(x for x in ([f"{key}={value}"] if key else []) + ([f"{ranks} rank(s)"]
                                                                                if len(ranks_list) > 1 else []))
            yield name or "all", g


def _write_markdown(path, case_name, rows, cols, metrics, key, values, ranks_list, has_reference):
    lines = [f"# Study: {case_name}", ""]
    if not has_reference:
        lines += [f"{case_name} has no reference solution or experiment: run times only.", ""]
    lines += ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    lines += ["| " + " | ".join(_fmt(r.get(c)) for c in cols) + " |" for r in rows]
    if metrics:
        lines += ["", "## Observed order of convergence", "",
                  "p = log(e1 / e2) / log(r2 / r1) between successive resolutions r1 < r2.", ""]
        for name, g in _groups(rows, key, values, ranks_list):
            for m in metrics:
                o = orders(g, m)
                if o:
                    lines.append(f"- {name}, {m}: " + "; ".join(f"{r1} -> {r2}: p = {p:.2f}" for r1, r2, p in o))
    path.write_text("\n".join(lines) + "\n")


def _plot(path, case_name, rows, metrics, key, values, ranks_list):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(metrics), figsize=(5.5 * len(metrics), 4.5), squeeze=False)
    for ax, m in zip(axes[0], metrics):
        for name, g in _groups(rows, key, values, ranks_list):
            pts = sorted((r["wall_seconds"], r[m], r["resolution"]) for r in g if r.get(m) not in (None, "")
                         and r[m] > 0)
            if not pts:
                continue
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], "o-", label=name)
            for t, e, res in pts:
                ax.annotate(str(res), (t, e), textcoords="offset points", xytext=(4, 4), fontsize=8)
        ax.set_xlabel("wall time (s)")
        ax.set_ylabel(m)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"{case_name}: error against run time (labels: resolution)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


@subcommand("study")
def study_main(argv) -> int:
    p = Parser(prog="sph-mpi study", description="Error against run time over resolutions (and more).")
    p.add_argument("case")
    p.add_argument("--resolution", required=True, help="comma-separated resolutions, e.g. 25,50,100")
    p.add_argument("--ranks", default="1", help="comma-separated rank counts (default 1)")
    p.add_argument("--vary", metavar="KEY=V1,V2", help="a case key and the values to try, e.g. "
                   "physics.kernel=wendland_c2,quintic_spline or physics.shifting={},null")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    p.add_argument("--output", "-o", required=True)
    p.add_argument("--timeout", type=float, default=3600, help="seconds allowed to each run")
    a = p.parse_args(argv)
    try:
        res = [int(r) for r in a.resolution.split(",")]
        ranks = [int(r) for r in a.ranks.split(",")]
    except ValueError:
        raise CaseError(f"--resolution and --ranks take comma-separated integers, not {a.resolution!r}, "
                        f"{a.ranks!r}") from None
    vary = None
    if a.vary:
        if "=" not in a.vary:
            raise CaseError(f"--vary {a.vary}: expected KEY=V1,V2")
        k, vals = a.vary.split("=", 1)
        vary = (k, _split_values(vals))
    rows = study(a.case, res, ranks, vary, a.set, a.output, a.timeout)
    print(f"wrote {a.output}/study.csv, study.md" + (", error_vs_runtime.png" if any(
        k.startswith("error_") for r in rows for k in r) else ""))
    return 0 if all(r["status"] in ("completed",) for r in rows) else EXIT_CASE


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
