"""Collect the summary.json of runs on different rank counts into one scaling table (markdown).

    python jobs/collect_scaling.py RUN_DIR... [--kind strong|weak]

Speedup is relative to the run with the fewest ranks; for weak scaling it is scaled by the
particle count, so ideal is the rank ratio in both cases.
"""

import argparse
import json
import sys
from pathlib import Path


def main(argv=None):
    p = argparse.ArgumentParser()
    p.add_argument("runs", nargs="+")
    p.add_argument("--kind", default="strong", choices=["strong", "weak"])
    a = p.parse_args(argv)
    rows = sorted((json.loads((Path(r) / "summary.json").read_text()) for r in a.runs), key=lambda s: s["ranks"])
    base = rows[0]
    print(f"{a.kind} scaling: {base['case']}\n")
    print("| ranks | particles | steps | stepping s | particle-steps/s | per rank | speedup | efficiency | "
          "imbalance | ghosts/particles |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for s in rows:
        rate = s["particles"] * s["steps_this_run"] / s["stepping_seconds"]
        base_rate = base["particles"] * base["steps_this_run"] / base["stepping_seconds"]
        speedup = rate / base_rate
        eff = speedup / (s["ranks"] / base["ranks"])
        print(f"| {s['ranks']} | {s['particles']} | {s['steps_this_run']} | {s['stepping_seconds']:.2f} | {rate:.3e} | "
              f"{rate / s['ranks']:.3e} | {speedup:.2f} | {eff:.2f} | {s['load_imbalance']:.3f} | "
              f"{s['ghost_fraction']:.3f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
