"""``sph-mpi plot OUTPUT_DIR [--field F] [--step N] [--out FILE.png]``: a snapshot as a picture;
``sph-mpi plot OUTPUT_DIR --probes [NAME ...]``: the run's probes.csv against time, a panel each.

Particles are drawn as dots coloured by a field (its magnitude for a vector field), with the
time in the title and a colour bar; wall particles are grey. A 3D snapshot is shown as the
slab of particles within one particle spacing of the middle plane (``--slice z``), or as a
projection of every particle onto that plane (``--slice none``).
"""

from __future__ import annotations

import glob
import os
import re
import sys

import numpy as np

from .commands import Parser, subcommand
from .errors import EXIT_CASE


def _snapshot_path(out_dir: str, step: int | None) -> str:
    files = sorted(glob.glob(os.path.join(out_dir, "snapshot_*.h5")))
    if not files:
        raise FileNotFoundError(f"no snapshots in {out_dir}")
    if step is None:
        return files[-1]
    by_step = {int(re.findall(r"(\d+)\.h5$", f)[0]): f for f in files}
    if step not in by_step:
        near = min(by_step, key=lambda s: abs(s - step))
        raise FileNotFoundError(f"no snapshot at step {step} in {out_dir} (nearest: step {near})")
    return by_step[step]


def plot_snapshot(path: str, field: str = "pressure", out: str | None = None, slice_axis: str = "z",
                  size: float = 0.0) -> str:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .io import read_snapshot

    s = read_snapshot(path)
    f = s.fields
    if field not in f:
        raise KeyError(f"{path} has no field {field!r} (it has {', '.join(sorted(f))})")
    x = f["position"]
    val = f[field].astype(float)
    if val.ndim == 2:
        val = np.linalg.norm(val, axis=1)
    kind = f.get("kind", np.zeros(len(x), np.int8))
    dim = s.dim
    if dim == 1:
        x = np.stack([x[:, 0], np.zeros(len(x))], axis=1)
    elif dim == 3:
        if slice_axis != "none":
            ax = "xyz".index(slice_axis)
            mid = 0.5 * (x[:, ax].min() + x[:, ax].max())
            spacing = np.cbrt(np.ptp(x, axis=0).prod() / max(len(x), 1))
            keep = np.abs(x[:, ax] - mid) < spacing
            x, val, kind = x[keep], val[keep], kind[keep]
        else:
            ax = 2
        x = np.delete(x, ax, axis=1)
    fig, axis = plt.subplots(figsize=(7, 6))
    marker = size or max(0.5, min(20.0, 3e4 / max(len(x), 1)))
    wall = kind == 1
    if wall.any():
        axis.scatter(x[wall, 0], x[wall, 1], s=marker, c="0.6", linewidths=0)
    sc = axis.scatter(x[~wall, 0], x[~wall, 1], s=marker, c=val[~wall], cmap="viridis", linewidths=0)
    fig.colorbar(sc, ax=axis, label=field)
    axis.set_aspect("equal" if dim > 1 else "auto")
    axis.set_xlabel("x (m)")
    axis.set_ylabel("y (m)" if dim > 1 else "")
    name = s.attrs.get("case", "").split("\n")[0].replace("name: ", "")
    axis.set_title(f"{name}  t = {s.time:.4g} s  (step {s.step})")
    out = out or os.path.splitext(path)[0] + f"_{field}.png"
    fig.savefig(out, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return out


def read_probes(path) -> tuple[list[str], np.ndarray]:
    """probes.csv: its column headers and values (rows: samples; column 0 the time)."""
    with open(path, encoding="ascii") as f:
        header = f.readline().rstrip("\n").split(",")
    return header, np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


def plot_probes(run_dir, names=None, out=None) -> str:
    """One panel per probe of ``run_dir``/probes.csv (``names``: only these), against time."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = os.path.join(run_dir, "probes.csv")
    if not os.path.exists(path):
        raise FileNotFoundError(f"{path}: no such file (the case has no probes:, or the run has not started)")
    header, data = read_probes(path)
    groups: dict[str, list[int]] = {}
    for k, label in enumerate(header[1:], start=1):
        groups.setdefault(label.split(" [")[0].split(".")[0], []).append(k)
    chosen = list(groups) if not names else names
    unknown = [n for n in chosen if n not in groups]
    if unknown:
        raise KeyError(f"no probe named {', '.join(unknown)} in {path} (it has {', '.join(groups)})")
    fig, axes = plt.subplots(len(chosen), 1, figsize=(7, 2.2 * len(chosen)), sharex=True, squeeze=False)
    for ax, name in zip(axes[:, 0], chosen):
        for k in groups[name]:
            ax.plot(data[:, 0], data[:, k], label=header[k])
        ax.legend(loc="best", fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel(header[0])
    out = out or os.path.join(run_dir, "probes.png")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


@subcommand("plot")
def plot_main(argv) -> int:
    p = Parser(prog="sph-mpi plot", description="Draw a snapshot's particles coloured by a field.")
    p.add_argument("output_dir", help="a run's output folder")
    p.add_argument("--field", default="pressure", help="dataset to colour by (default pressure)")
    p.add_argument("--step", type=int, help="the snapshot at this step (default: the last)")
    p.add_argument("--out", help="PNG file to write (default: next to the snapshot)")
    p.add_argument("--slice", default="z", choices=["x", "y", "z", "none"],
                   help="3D: the axis normal to the middle slab shown, or none for a projection")
    p.add_argument("--probes", nargs="*", metavar="NAME",
                   help="draw probes.csv instead, every probe or the ones named, against time")
    args = p.parse_args(argv)
    try:
        if args.probes is not None:
            out = plot_probes(args.output_dir, args.probes, args.out)
        else:
            path = _snapshot_path(args.output_dir, args.step)
            out = plot_snapshot(path, args.field, args.out, args.slice)
    except (FileNotFoundError, KeyError) as exc:
        print(f"sph-mpi plot: error: {exc.args[0]}", file=sys.stderr)
        return EXIT_CASE
    print(f"wrote {out}")
    return 0
