"""This tree against another revision, side by side in one run: bitwise results and throughput.

    .venv/bin/python benchmarks/against.py REV --bitwise [--steps 120] [--cases a,b,...]
    .venv/bin/python benchmarks/against.py REV --throughput [--rounds 3] [--this-script] [-- throughput.py args]

REV (a commit, a branch: ``main``, ``HEAD~1``) is exported with ``git archive`` and installed
apart (``pip install --no-deps --no-build-isolation -t``) into a temporary folder; each measured
process then imports either this tree's ``sph_mpi`` (the editable install) or REV's, never both.

``--bitwise`` runs every bundled case (``--steps`` steps on one rank, default resolution) under
both and compares every field of the final state, rows sorted by id: equal means equal bits.
``--throughput`` alternates each tree's own ``benchmarks/throughput.py`` ``--rounds`` times (so
both see the same machine load) and prints each best figure and their ratio.
Not a test: it reports, it asserts nothing on time.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

# Run a script with sph_mpi imported from SITE instead of the editable install.
RUNNER = """
import runpy, sys
site, script = sys.argv[1], sys.argv[2]
if site:
    sys.meta_path[:] = [f for f in sys.meta_path if 'editable' not in type(f).__module__.lower()
                        and 'editable' not in getattr(f, '__name__', '').lower()]
    sys.path.insert(0, site)
sys.argv = [script] + sys.argv[3:]
runpy.run_path(script, run_name='__main__')
"""

FINAL_STATE = """
import sys, numpy as np
from mpi4py import MPI
import sph_mpi
from sph_mpi.case import load_case
from sph_mpi.driver import Simulation
name, steps, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
sim = Simulation(load_case(name, ['output.every=null']), MPI.COMM_SELF, None)
sim.initialise()
sim.run(max_steps=steps)
st = sim.state
order = np.argsort(st.owned('id'), kind='stable')
np.savez(out, where=np.array(sph_mpi.__file__), **{f: st.owned(f)[order] for f in st.conserved})
"""


def install(rev: str, into: Path) -> Path:
    src, site = into / "src", into / "site"
    src.mkdir(parents=True)
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", rev], check=True, capture_output=True).stdout
    subprocess.run(["tar", "-x", "-C", str(src)], input=archive, check=True)
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--no-build-isolation",
                    "-t", str(site), str(src)], check=True)
    return site


def run_under(site: str, script: str, *args: str, cache: str) -> str:
    env = dict(os.environ, NUMBA_CACHE_DIR=cache)
    res = subprocess.run([sys.executable, "-c", RUNNER, site, script, *args], env=env, capture_output=True,
                         text=True, cwd=ROOT)
    if res.returncode:
        raise SystemExit(f"{script} {' '.join(args)} under {site or 'this tree'} failed:\n{res.stderr[-2000:]}")
    return res.stdout


def bitwise(site: Path, tmp: Path, steps: int, cases: list[str]) -> int:
    import numpy as np

    script = tmp / "final_state.py"
    script.write_text(FINAL_STATE)
    same = 0
    for name in cases:
        files = []
        for label, where, cache in (("this", "", ROOT / ".numba_cache"), ("rev", str(site), tmp / "cache")):
            out = tmp / f"{name}_{label}.npz"
            run_under(where, str(script), name, str(steps), str(out), cache=str(cache))
            files.append(np.load(out))
        a, b = files
        assert str(a["where"]) != str(b["where"]), "both runs imported the same sph_mpi"
        fields = [f for f in a.files if f != "where"]
        differ = [f for f in fields if f not in b.files or a[f].shape != b[f].shape
                  or a[f].tobytes() != b[f].tobytes()]
        same += not differ
        print(f"{name:28s} {'bitwise equal' if not differ else 'DIFFERS in ' + ', '.join(differ)}"
              f"  ({len(fields)} fields, {len(a['id'])} rows)")
    print(f"{same} of {len(cases)} the same after {steps} steps")
    return 0 if same == len(cases) else 1


def throughput(site: Path, tmp: Path, rounds: int, extra: list[str], this_script: bool = False) -> int:
    best = {"this": 0.0, "rev": 0.0}
    stages = {"this": {}, "rev": {}}  # each stage's least time per step over the rounds
    for r in range(rounds):
        for label, where, cache in (("this", "", ROOT / ".numba_cache"), ("rev", str(site), tmp / "cache")):
            out = tmp / f"tp_{label}_{r}.json"
            # each tree's own benchmark script: it may use what only its own package has (or
            # this tree's for both, --this-script, for options the revision's script lacks)
            tree = ROOT if label == "this" or this_script else site.parent / "src"
            run_under(where, str(tree / "benchmarks" / "throughput.py"), *extra, "--json", str(out),
                      cache=str(cache))
            rows = json.loads(out.read_text())
            row = rows[0] if isinstance(rows, list) else rows
            rate = row["particle_steps_per_second"]
            best[label] = max(best[label], rate)
            for k, v in row["stage_seconds_per_step"].items():
                stages[label][k] = min(stages[label].get(k, v), v)
            print(f"round {r + 1} {label:4s} {rate:.4g} particle-steps/s")
    print(f"best: this tree {best['this']:.4g}, revision {best['rev']:.4g}; ratio {best['this'] / best['rev']:.3f}")
    print("least ms per step by stage:      this      rev")
    for k in sorted(set(stages["this"]) | set(stages["rev"]), key=lambda k: -stages["rev"].get(k, 0.0)):
        if k != "setup":
            a, b = stages["this"].get(k, float("nan")), stages["rev"].get(k, float("nan"))
            print(f"  {k:28s} {1e3 * a:8.3f} {1e3 * b:8.3f}")
    return 0


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("rev")
    p.add_argument("--bitwise", action="store_true")
    p.add_argument("--throughput", action="store_true")
    p.add_argument("--steps", type=int, default=120)
    p.add_argument("--cases", help="comma-separated bundled cases (default: all)")
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--this-script", action="store_true", help="this tree's throughput.py under both packages")
    a, extra = p.parse_known_args(argv)
    extra = [e for e in extra if e != "--"]
    from sph_mpi.cases import bundled_cases

    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        site = install(a.rev, tmp / "install")
        rc = 0
        if a.bitwise:
            rc |= bitwise(site, tmp, a.steps, a.cases.split(",") if a.cases else bundled_cases())
        if a.throughput:
            rc |= throughput(site, tmp, a.rounds, extra, a.this_script)
        return rc


if __name__ == "__main__":
    sys.exit(main())
