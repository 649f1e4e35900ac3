"""Error metrics of a finished run against its case's reference."""

from __future__ import annotations

import glob
import os
from pathlib import Path

import numpy as np

from ..io import read_snapshot
from . import exact

DATA = Path(__file__).resolve().parent / "data"


def snapshots(run_dir) -> list[str]:
    return sorted(glob.glob(os.path.join(run_dir, "snapshot_*.h5")))


def _final(run_dir):
    files = snapshots(run_dir)
    if not files:
        raise FileNotFoundError(f"no snapshots in {run_dir}")
    return read_snapshot(files[-1])


def _fluid_block(case):
    for b in case["particles"]:
        if b["type"] == "fluid_block":
            return b
    raise ValueError("the case has no fluid_block")


def hydrostatic(case, run_dir) -> dict:
    """Pressure L2 error / (rho0 g H) and max |v| / sqrt(g H) in the last snapshot."""
    s = _final(run_dir)
    f = s.fields
    fluid = f["kind"] == 0
    g = float(np.linalg.norm(case["physics"]["gravity"]))
    H = _fluid_block(case)["hi"][-1] - _fluid_block(case)["lo"][-1]
    rho0 = case["physics"]["eos"]["rho0"]
    y = f["position"][fluid, -1] - _fluid_block(case)["lo"][-1]
    p = f["pressure"][fluid] - case["physics"]["eos"]["background_pressure"]
    err = np.sqrt(np.mean((p - exact.hydrostatic_pressure(y, rho0, g, H)) ** 2)) / (rho0 * g * H)
    vmax = np.linalg.norm(f["velocity"][fluid], axis=1).max() / np.sqrt(g * H)
    return {"error_pressure_l2": float(err), "error_velocity_max": float(vmax),
            "time_nondim": s.time * np.sqrt(g / H)}


def taylor_green(case, run_dir) -> dict:
    """At the last snapshot: decay error of max|u| and L1 of |u| (PySPH's L1: sum| |u| - |u_e| | / sum |u_e|)."""
    s = _final(run_dir)
    f = s.fields
    tg = next(b for b in case["particles"] if b["type"] == "taylor_green")
    U, L, nu = tg["velocity"], case["length"], case["physics"]["viscosity"]["nu"]
    Re = U * L / nu
    x = f["position"] - np.asarray(case["domain"]["lo"])
    ue = exact.taylor_green_velocity(x, s.time, U, Re, L)
    speed, speed_e = np.linalg.norm(f["velocity"], axis=1), np.linalg.norm(ue, axis=1)
    decay = speed.max() / (U * exact.taylor_green_decay(s.time, Re)) - 1.0
    l1 = np.abs(speed - speed_e).sum() / speed_e.sum()
    return {"error_decay": float(abs(decay)), "error_l1": float(l1), "time": s.time}


def poiseuille(case, run_dir) -> dict:
    """L2 of u(y) against the start-up series solution at the last snapshot, / u_max."""
    s = _final(run_dir)
    f = s.fields
    fluid = f["kind"] == 0
    F = case["physics"]["gravity"][0]
    nu = case["physics"]["viscosity"]["nu"]
    blk = _fluid_block(case)
    L = blk["hi"][1] - blk["lo"][1]
    y = f["position"][fluid, 1] - blk["lo"][1]
    ue = exact.poiseuille_velocity(y, s.time, F, L, nu)
    umax = F * L**2 / (8 * nu)
    err = np.sqrt(np.mean((f["velocity"][fluid, 0] - ue) ** 2)) / umax
    return {"error_velocity_l2": float(err), "time": s.time}


def load_table(name: str) -> np.ndarray:
    return np.loadtxt(DATA / name, delimiter=",", comments="#", skiprows=3 if "martin" in name else 2)


def surge_front(run_dir, a: float, g: float, x0: float = 0.0):
    """(T, Z/a) of every snapshot: Z = the largest x reached by fluid, from the wall at x0."""
    T, Z = [], []
    for fn in snapshots(run_dir):
        s = read_snapshot(fn, fields=["position", "kind"])
        fl = s.fields["kind"] == 0
        T.append(s.time * np.sqrt(2 * g / a))
        Z.append((s.fields["position"][fl, 0].max() - x0) / a)
    return np.array(T), np.array(Z)


def martin_moyce(case, run_dir, window=(1.0, 2.6)) -> dict:
    """Surge-front error against Martin & Moyce (1952) at their data points with T in ``window``."""
    blk = _fluid_block(case)
    a = blk["hi"][0] - blk["lo"][0]
    g = float(np.linalg.norm(case["physics"]["gravity"]))
    T, Z = surge_front(run_dir, a, g, blk["lo"][0])
    data = load_table("martin_moyce_1952_n2.csv")
    use = data[(data[:, 0] >= window[0]) & (data[:, 0] <= min(window[1], T.max()))]
    if not len(use):
        raise ValueError(f"the run ends at T = {T.max():.2f}, before the comparison window {window}")
    rel = np.interp(use[:, 0], T, Z) / use[:, 1] - 1.0
    return {"error_front_max": float(np.abs(rel).max()), "error_front_mean": float(np.abs(rel).mean()),
            "front_relative": rel.tolist(), "front_T": use[:, 0].tolist()}


METRICS = {"hydrostatic": hydrostatic, "taylor_green": taylor_green, "poiseuille": poiseuille,
           "martin_moyce": martin_moyce}


def evaluate(case: dict, run_dir) -> dict | None:
    """The case's error metrics, or None when the case names no reference."""
    ref = case.get("reference")
    if not ref:
        return None
    return METRICS[ref["type"]](case, run_dir)
