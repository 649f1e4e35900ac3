"""``sph-mpi plot OUTPUT_DIR [--field F] [--step N] [--out FILE.png]``: a snapshot as a picture;
``sph-mpi plot OUTPUT_DIR --probes [NAME ...]``: the run's probes.csv against time, a panel each.

Particles are drawn as dots coloured by a field (its magnitude for a vector field), with the
time in the title and a colour bar; wall particles are grey. A 3D snapshot is shown as the
slab of particles within one particle spacing of the middle plane (``--slice z``), or as a
projection of every particle onto that plane (``--slice none``). ``--column`` draws a 3D
snapshot's column density instead: each gas particle's mass spread over the plane normal to the
slice axis by the 2D kernel of its own h (so a dense clump is as sharp as the run resolved it),
on a log scale, with sinks (kind 4) as white circles sized by their mass; ``--extent L`` frames
the square [-L, L]^2 about the centre of mass.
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


def column_density(x, m, h, lo, pixel, bins, code, sigma):
    """sum_j m_j W_2D(X - x_j, h_j) on the pixel centres lo + (i + 1/2) pixel of a bins x bins grid
    (a particle smaller than a pixel puts its mass in the pixel it falls in)."""
    from numba import njit

    from .kernels import shape

    @njit  # compiled once a call (a picture a process): plot imports no numba until it draws one
    def splat(x, m, h, lo, pixel, bins, code, sigma, out):
        for p in range(x.shape[0]):
            r = 2.0 * h[p]  # the cubic spline's support
            if r < pixel:
                i, j = int((x[p, 0] - lo[0]) / pixel), int((x[p, 1] - lo[1]) / pixel)
                if 0 <= i < bins and 0 <= j < bins:
                    out[i, j] += m[p] / (pixel * pixel)
                continue
            i0, i1 = max(int((x[p, 0] - r - lo[0]) / pixel), 0), min(int((x[p, 0] + r - lo[0]) / pixel) + 1, bins)
            j0, j1 = max(int((x[p, 1] - r - lo[1]) / pixel), 0), min(int((x[p, 1] + r - lo[1]) / pixel) + 1, bins)
            for i in range(i0, i1):
                for j in range(j0, j1):
                    dx = lo[0] + (i + 0.5) * pixel - x[p, 0]
                    dy = lo[1] + (j + 0.5) * pixel - x[p, 1]
                    q = np.sqrt(dx * dx + dy * dy) / h[p]
                    out[i, j] += m[p] * sigma / (h[p] * h[p]) * shape(code, 2, q)

    out = np.zeros((bins, bins))
    splat(np.ascontiguousarray(x), m, h, np.asarray(lo, float), float(pixel), int(bins), code, sigma, out)
    return out


def plot_column_density(path: str, out: str | None = None, axis: str = "z", extent: float | None = None,
                        bins: int = 256) -> str:
    """A 3D snapshot's column density (the module docstring's ``--column``); returns the file written."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    from .io import read_snapshot

    from .kernels import get_kernel

    s = read_snapshot(path, fields=["position", "mass", "kind", "smoothing_length"])
    if s.dim != 3:
        raise KeyError(f"{path} is {s.dim}D: a column density is a 3D snapshot's")
    x, m, kind = s.fields["position"], s.fields["mass"], s.fields["kind"]
    ax = "xyz".index(axis if axis != "none" else "z")
    plane = [d for d in range(3) if d != ax]
    centre = (m[:, None] * x).sum(axis=0) / m.sum()
    L = extent or float(np.abs(x[kind == 0] - centre).max())
    edges = [np.linspace(centre[d] - L, centre[d] + L, bins + 1) for d in plane]
    gas = kind == 0
    k2 = get_kernel("cubic_spline", 2)
    sigma = column_density(x[gas][:, plane], m[gas], s.fields["smoothing_length"][gas],
                           [edges[0][0], edges[1][0]], 2.0 * L / bins, bins, k2.code, k2.sigma)
    fig, axis_ = plt.subplots(figsize=(7, 6))
    floor = sigma[sigma > 0].min() if np.any(sigma > 0) else 1.0
    im = axis_.imshow(np.maximum(sigma, floor).T, origin="lower", cmap="inferno", norm=LogNorm(),
                      extent=[edges[0][0], edges[0][-1], edges[1][0], edges[1][-1]])
    fig.colorbar(im, ax=axis_, label="column density (kg/m^2)")
    sink = kind == 4
    if sink.any():
        axis_.scatter(x[sink, plane[0]], x[sink, plane[1]], s=30 + 300 * m[sink] / m.sum(), facecolors="none",
                      edgecolors="white", linewidths=1.2)
    names = "xyz"
    axis_.set_xlabel(f"{names[plane[0]]} (m)")
    axis_.set_ylabel(f"{names[plane[1]]} (m)")
    name = s.attrs.get("case", "").split("\n")[0].replace("name: ", "")
    axis_.set_title(f"{name}  t = {s.time:.4g} s  {int(sink.sum())} sink(s)")
    out = out or os.path.splitext(path)[0] + "_column.png"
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
    p.add_argument("--column", action="store_true",
                   help="3D: the column density along the slice axis (log scale; sinks as circles)")
    p.add_argument("--extent", type=float, help="--column: frame the square [-L, L]^2 about the centre of mass")
    p.add_argument("--probes", nargs="*", metavar="NAME",
                   help="draw probes.csv instead, every probe or the ones named, against time")
    args = p.parse_args(argv)
    try:
        if args.probes is not None:
            out = plot_probes(args.output_dir, args.probes, args.out)
        elif args.column:
            out = plot_column_density(_snapshot_path(args.output_dir, args.step), args.out, args.slice, args.extent)
        else:
            path = _snapshot_path(args.output_dir, args.step)
            out = plot_snapshot(path, args.field, args.out, args.slice)
    except (FileNotFoundError, KeyError) as exc:
        print(f"sph-mpi plot: error: {exc.args[0]}", file=sys.stderr)
        return EXIT_CASE
    print(f"wrote {out}")
    return 0
