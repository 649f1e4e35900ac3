"""Fluid-structure interaction against experiment and published computations: Antoci, Gallati &
Sibilla's (2007) elastic gate, and Walhorn et al.'s (2005) elastic obstacle hit by a dam break.

Antoci, C., Gallati, M. and Sibilla, S. (2007), "Numerical simulation of fluid-structure
interaction by SPH", Computers & Structures 85, 879-890: the displacement of the rubber gate's
free end, measured, digitised from their figures (``data/antoci_2007_gate_x.csv``,
``data/antoci_2007_gate_y.csv``; read to about +-0.5 mm). The horizontal peak is 0.0464 m at
0.16 s, the vertical one 0.0171 m.

Walhorn, Koelke, Huebner & Dinkler (2005), "Fluid-structure coupling within a monolithic model
involving free surface flows", Computers & Structures 83, 2100-2111: a dam break hits an elastic
obstacle. No experiment; two later computations of the obstacle's top corner, by Meduri et al.
(2018, Int. J. Numer. Methods Eng. 113, 43-64: partitioned PFEM) and by Ryzhakov et al. (2010,
Comput. Mech. 46, 883-899: monolithic), digitised by the solids4foam project
(``data/walhorn_2005_obstacle.csv``). Their first peaks, 0.0491 and 0.0410 m near 0.235 s, differ
by 18 %: the spread of the reference itself.
"""

from __future__ import annotations

import numpy as np

from .liquids import load_table, probe_columns

GATE_PEAK_X, GATE_PEAK_Y = 0.0464, 0.0171


def elastic_gate(case, run_dir) -> dict:
    """The gate's free end (the case's ``displacement`` probe, its dx and dy) against the
    experiment: the horizontal peak over the run relative to 0.0464 m, and the RMS difference of
    each curve at the experiment's times within the run (the run interpolated linearly between
    its samples) relative to that curve's measured peak."""
    t, (dx, dy) = probe_columns(case, run_dir, "displacement", ("dx", "dy"), "elastic_gate")
    out = {"peak_x": float(np.nanmax(dx)), "peak_x_time": float(t[int(np.nanargmax(dx))]),
           "error_peak_x": float(np.nanmax(dx)) / GATE_PEAK_X - 1.0}
    for axis, values, peak in (("x", dx, GATE_PEAK_X), ("y", dy, GATE_PEAK_Y)):
        table = load_table(f"antoci_2007_gate_{axis}.csv")
        inside = (table[:, 0] >= t[0]) & (table[:, 0] <= t[-1])
        if inside.sum() < 3:
            raise ValueError(f"elastic_gate: the run to {t[-1]:g} s holds fewer than three of the experiment's times")
        run = np.interp(table[inside, 0], t, values)
        out[f"error_rms_{axis}"] = float(np.sqrt(np.mean((run - table[inside, 1]) ** 2)) / peak)
        out[f"compared_{axis}"] = int(inside.sum())
    out["time"] = float(t[-1])
    return out


def elastic_obstacle(case, run_dir) -> dict:
    """The obstacle's top corner (the case's ``displacement`` probe, its dx) against both published
    curves: the first peak (the largest dx before 0.4 s) relative to each curve's and to their
    mean, and the RMS difference at each curve's times within the run relative to its peak."""
    t, (dx,) = probe_columns(case, run_dir, "displacement", ("dx",), "elastic_obstacle")
    table = load_table("walhorn_2005_obstacle.csv")
    first = t <= 0.4
    if first.sum() < 3 or t[-1] < 0.3:
        raise ValueError(f"elastic_obstacle: the run to {t[-1]:g} s does not hold the first swing (0..0.3 s)")
    peak = float(np.nanmax(dx[first]))
    out = {"peak_x": peak, "peak_x_time": float(t[first][int(np.nanargmax(dx[first]))]), "time": float(t[-1])}
    peaks = []
    for k, name in ((1, "meduri"), (2, "ryzhakov")):
        ref_peak = float(table[table[:, 0] <= 0.4, k].max())
        peaks.append(ref_peak)
        inside = (table[:, 0] >= t[0]) & (table[:, 0] <= t[-1])
        run = np.interp(table[inside, 0], t, dx)
        out[f"error_peak_{name}"] = peak / ref_peak - 1.0
        out[f"error_rms_{name}"] = float(np.sqrt(np.mean((run - table[inside, k]) ** 2)) / ref_peak)
    out["error_peak"] = peak / float(np.mean(peaks)) - 1.0
    return out
