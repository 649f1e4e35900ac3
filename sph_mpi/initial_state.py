"""The initial particles: each rank builds its own slab of every builder (no rank ever holds the
whole initial state), and global ids follow from an exclusive scan of the kept counts."""

from __future__ import annotations

import numpy as np

from .fields import COUNTED, FIELDS, FLUID
from .io import slab


def initial_rows(comm, scheme, case) -> tuple[dict[str, np.ndarray], dict[str, int]]:
    """This rank's slab of every builder, with ids from an exclusive scan of kept counts; and the
    global counts of fluid, wall, solid and sink particles."""
    sch = scheme
    counts = dict.fromkeys(COUNTED.values(), 0)
    parts = []
    id_base = 0
    for b in sch.builders:
        start, stop = slab(b.size(), comm.rank, comm.size)
        pts = b.points(start, stop)
        n = len(pts["x"])
        offset = comm.exscan(n) if comm.size > 1 else 0
        offset = offset or 0
        total = comm.allreduce(n) if comm.size > 1 else n
        pts["id"] = id_base + offset + np.arange(n, dtype=np.int64)
        if "kind" not in pts:  # a builder of several kinds (a solid and its clamp) says which row is which
            pts["kind"] = np.full(n, b.kind, np.int8)
        if "material" in sch.conserved:  # walls and gases: code 0
            pts["material"] = np.full(n, getattr(b, "material", 0), np.int8)
        if "body" in sch.conserved:  # moving walls: their body code
            pts["body"] = np.full(n, getattr(b, "body", 0), np.int8)
        if "x0" in sch.conserved:  # positions at t = 0: a moving wall's, a total-Lagrangian solid's reference
            pts["x0"] = pts["x"].copy()
        parts.append(pts)
        id_base += total
        counts[COUNTED[b.kind]] += total
    dim = case["dim"]

    def cat(f):
        return np.concatenate([p[f] for p in parts])

    rho = cat("rho")
    # equal-mass gas states give their masses; lattices of spacing dx have m = rho dx^d
    m = cat("m") if all("m" in p for p in parts) else rho * sch.dx**dim
    rows = {"id": cat("id"), "kind": cat("kind"), "x": cat("x"), "v": cat("v"), "m": m}
    for f in ("material", "body", "x0"):
        if f in sch.conserved:
            rows[f] = cat(f)
    for f in sch.reach.kept_fields:  # where the kept neighbour list was searched: the first search sets it
        rows[f] = rows["x"].copy()
    if "rho" in sch.conserved:  # integrated (continuity); under summation it is recomputed
        rows["rho"] = rho
    if sch.variable_h:  # gas: u from the EOS, and a first h from the lattice density (a sink brings its own)
        gas = rows["kind"] == FLUID
        rows["u"] = np.where(gas, cat("p") / ((sch.gamma - 1.0) * np.where(gas, rho, 1.0)), 0.0)
        rows["h"] = case["physics"]["gas"]["eta"] * (m / np.where(gas, rho, 1.0)) ** (1.0 / dim)
        if any("h" in p for p in parts):
            given = np.concatenate([p.get("h", np.full(len(p["x"]), np.nan)) for p in parts])
            rows["h"] = np.where(np.isnan(given), rows["h"], given)
    for f in sch.conserved:  # rates (a, drho, ...) are zero until the first evaluation at t = 0
        if f not in rows:
            k = FIELDS[f].components(dim)
            rows[f] = np.zeros((len(rho), k) if k else len(rho), dtype=FIELDS[f].dtype)
    return rows, counts
