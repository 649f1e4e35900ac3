"""Diagnostics of a run's state: its energy and momentum budget."""

from __future__ import annotations

import numpy as np

from .fields import FLUID, SINK, SOLID

BUDGET_CHUNK = 1 << 13  # rows per chunk of the energy and momentum sums


def budget(comm, st, gravity, strain_energy=None) -> dict:
    """Total energy and momentum of the fluid, the free solid and the sinks (collective): kinetic sum m |v|^2 / 2,
    potential -sum m g . x in the body force, internal sum m u when the scheme carries u, a
    solid's strain energy (``strain_energy(st)``: this rank's owned rows') when it has one, and
    under self-gravity (a state with the potential phi) the gravitational energy sum m phi / 2
    (each pair once)."""
    g = np.asarray(gravity, float)
    local = np.zeros(4 + st.dim)
    for lo in range(0, st.n_owned, BUDGET_CHUNK):  # in chunks: no temporaries the size of the state
        rows = slice(lo, min(lo + BUDGET_CHUNK, st.n_owned))
        fl = np.isin(st["kind"][rows], (FLUID, SOLID, SINK))
        # summed in float64 under a float32 state too (a float32 sum keeps 7 digits of the total)
        m, v, x = (np.asarray(st[k][rows][fl], np.float64) for k in ("m", "v", "x"))
        local += np.concatenate([[0.5 * (m * (v * v).sum(axis=1)).sum(), -(m * (x @ g)).sum(),
                                  (m * st["u"][rows][fl]).sum() if "u" in st.names else 0.0,
                                  (m * np.linalg.norm(v, axis=1)).sum()], (m[:, None] * v).sum(axis=0)])
    n, self_gravity = st.n_owned, "phi" in st.names
    gravitational = 0.5 * float((st["m"][:n] * st["phi"][:n]).sum()) if self_gravity else 0.0
    local = np.append(local, [gravitational, strain_energy(st) if strain_energy is not None else 0.0])
    tot = comm.allreduce(local) if comm.size > 1 else local
    out = {"kinetic": float(tot[0]), "potential": float(tot[1]), "internal": float(tot[2]),
           "total": float(tot[0] + tot[1] + tot[2] + tot[-2] + tot[-1]), "momentum": tot[4:-2].tolist(),
           "momentum_magnitude_sum": float(tot[3])}
    if self_gravity:
        out["gravitational"] = float(tot[-2])
    if strain_energy is not None:
        out["strain"] = float(tot[-1])
    return out
