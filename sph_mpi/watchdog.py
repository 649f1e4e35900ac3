"""The instability watchdog: a run stops at the step it goes wrong, with a diagnosis.

Every step the owned rows are scanned (one numba pass) for

    non-finite values      of position, velocity, acceleration or density
    density out of bounds  rho / rho0 outside ``watchdog.density_bounds`` (fluid rows, WCSPH)
    leaving the domain     a fluid, solid or sink particle outside the domain box along an open axis
    passing through a wall a fluid particle inside a wall's dummy-particle layers: past the
                           centres of the first layer, half a particle spacing beyond the face
                           (under an impact the fluid may be pressed right up to the face); a
                           wall that translates is checked where its motion has it

and the step's dt against ``watchdog.dt_floor`` (relative to the first dt) and, for a fixed
``time.dt``, against the stable limit it may exceed at most ``watchdog.max_dt_ratio`` times.
The verdict travels in the per-step Allreduce (no extra collective); only when some rank
reports a problem are the particulars gathered, so every rank stops at the same step. The
driver then writes the last good state it kept (every ``watchdog.backup_every`` steps, finite
values only) as a checkpoint and the command exits with status 3, printing

    sph-mpi: unstable: <cause> at step S, t = T (<n> particles, ids ..., near (x, y))
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from .fields import FLUID, SINK, SOLID
from .materials import material_table
from .motion import PrescribedMotion
from .specialise import by_dimension

# Causes by severity: the most severe one found anywhere is reported.
NON_FINITE, THROUGH_WALL, LEFT_DOMAIN, DENSITY = 4, 3, 2, 1
CAUSE = {NON_FINITE: "non-finite values", THROUGH_WALL: "a particle passed through a wall",
         LEFT_DOMAIN: "a particle left the domain", DENSITY: "density outside the bounds"}


@njit(inline="always")
def _scan_body(x, dim, v, a, rho, kind, n, rho_lo, rho_hi, dom_lo, dom_hi, wall_in_lo, wall_in_hi,
               wall_out_lo, wall_out_hi, flag):
    """flag[i] = the most severe cause row i shows (0: fine); returns the most severe overall.

    Written for a constant ``dim`` and with the tests of a row combined by & rather than
    short-circuited: 338 against 614 us for 45k rows here. Rows split over the threads (the
    most severe cause, a max, is the same however they split).
    """
    nw = wall_in_lo.shape[0]
    worst = 0
    for i in prange(n):
        # q * 0 is 0 for a finite q and NaN for NaN or +-inf: one sum tests the whole row
        z = rho[i] * 0.0
        for d in range(dim):
            z += x[i, d] * 0.0 + v[i, d] * 0.0 + a[i, d] * 0.0
        f = 0
        if z != 0.0:
            f = NON_FINITE
        elif kind[i] == FLUID or kind[i] == SOLID or kind[i] == SINK:  # (a solid's and a sink's bounds are +-inf)
            through = False
            for w in range(nw):
                outer = True
                inner = True
                for d in range(dim):
                    xd = x[i, d]
                    outer &= (xd > wall_out_lo[w, d]) & (xd < wall_out_hi[w, d])
                    inner &= (xd > wall_in_lo[w, d]) & (xd < wall_in_hi[w, d])
                through |= outer & (not inner)
            out = False
            for d in range(dim):
                out |= (x[i, d] < dom_lo[d]) | (x[i, d] > dom_hi[d])
            if through:
                f = THROUGH_WALL
            elif out:
                f = LEFT_DOMAIN
            elif (rho[i] < rho_lo) | (rho[i] > rho_hi):
                f = DENSITY
        flag[i] = f
        worst = max(worst, f)
    return worst


def _scan_variant(dim):
    @njit(cache=True, parallel=True)
    def scan_d(x, v, a, rho, kind, n, rho_lo, rho_hi, dom_lo, dom_hi, wall_in_lo, wall_in_hi, wall_out_lo,
               wall_out_hi, flag):
        return _scan_body(x, dim, v, a, rho, kind, n, rho_lo, rho_hi, dom_lo, dom_hi, wall_in_lo, wall_in_hi,
                          wall_out_lo, wall_out_hi, flag)
    return scan_d


scan = by_dimension(_scan_body, _scan_variant, 1)


class LastGoodState:
    """The owned rows of the last state the watchdog passed, with its t, step and dt.

    Each copy goes into the arrays of the one before (grown by a 32nd when a rank's rows
    outgrow them), so keeping it costs one copy of the rows and never two.
    """

    def __init__(self):
        self._arrays: dict[str, np.ndarray] = {}
        self.extra: dict[str, np.ndarray] = {}
        self.n = 0
        self.t = self.step = self.dt = None

    @property
    def held(self) -> bool:
        return self.t is not None

    def take(self, t: float, step: int, dt: float, rows: dict, extra: dict | None = None) -> None:
        """Copy the rows, and ``extra`` (what a checkpoint keeps beyond them: a structure's nodes)."""
        self.extra = {name: np.array(v, copy=True) for name, v in (extra or {}).items()}
        for name, v in rows.items():
            buf = self._arrays.get(name)
            if buf is None or buf.shape[0] < v.shape[0]:
                grow = v.shape[0] // 32 if buf is not None else 0
                buf = self._arrays[name] = np.empty((v.shape[0] + grow,) + v.shape[1:], v.dtype)
            buf[: v.shape[0]] = v
            self.n = v.shape[0]
        self.t, self.step, self.dt = t, step, dt

    def rows(self) -> dict:
        return {name: a[: self.n] for name, a in self._arrays.items()}

    @property
    def nbytes(self) -> int:
        return sum(a.nbytes for a in self._arrays.values())


def _translates(motion: dict) -> bool:
    """A prescribed motion without rotation (sph_mpi.motion)."""
    if motion["type"] == "table":
        return all(row[-1] == 0.0 for row in motion["table"])
    return float(motion.get("rotation") or 0.0) == 0.0


class Watchdog:
    """The checks a case asks for, with their bounds resolved."""

    def __init__(self, case, scheme, domain):
        w = case["watchdog"]
        rho0 = material_table(case).rho0
        # bounds relative to a liquid's rest density (several liquids: below the lightest's lower
        # bound, above the heaviest's upper one); a gas is compressed many times by design
        b = w["density_bounds"] if case["physics"]["scheme"] == "wcsph" else None
        self.rho_lo, self.rho_hi = (-np.inf, np.inf) if b is None else (b[0] * rho0.min(), b[1] * rho0.max())
        self.dom_lo = np.where(domain.periodic, -np.inf, domain.lo)
        self.dom_hi = np.where(domain.periodic, np.inf, domain.hi)
        # the boxes of walls at rest, and of walls that translate (their box moves with them, by
        # the motion's d(t)); a rotating wall's box is not a box any more: it is not checked
        boxes = [bld for bld in scheme.builders if hasattr(bld, "outer_lo")]
        self.translating = [PrescribedMotion(bld.motion, case["dim"], bld.lo) for bld in boxes
                            if bld.motion is not None and _translates(bld.motion)]
        walls = [bld for bld in boxes if bld.motion is None] + \
                [bld for bld in boxes if bld.motion is not None and _translates(bld.motion)]
        dim = case["dim"]
        half = 0.5 * scheme.dx
        self.wall_in = (np.array([np.where(bld.outer_lo < bld.lo, bld.lo - half, bld.lo) for bld in walls]).reshape(-1, dim),
                        np.array([np.where(bld.outer_hi > bld.hi, bld.hi + half, bld.hi) for bld in walls]).reshape(-1, dim))
        self.wall_out = (np.array([bld.outer_lo for bld in walls]).reshape(-1, dim),
                         np.array([bld.outer_hi for bld in walls]).reshape(-1, dim))
        self._at_rest = self.wall_in + self.wall_out
        # a liquid with tension and walls, under gravity: a free surface that stretches or splashes
        # (the cause of both failures below, physics.eos.tension's docstring says how)
        ph = case["physics"]
        free_surface = b is not None and bool(walls) and ph.get("gravity") is not None and ph["eos"]["tension"]
        self.hints = {c: "; a free surface that thins, jets or splashes needs physics.eos.tension: false"
                      for c in (DENSITY, THROUGH_WALL)} if free_surface else {}
        self.dt_floor = w["dt_floor"]
        self.max_dt_ratio = w["max_dt_ratio"]
        self.backup_every = w["backup_every"]
        self._flag = np.zeros(0, np.int8)

    def scan(self, state, t: float = 0.0) -> int:
        """The most severe cause among the owned rows at time t (the translating walls' boxes where
        their motion has them then)."""
        n = state.n_owned
        if self._flag.shape[0] < n:
            self._flag = np.zeros(n + n // 32 + 16, np.int8)
        boxes = self._at_rest
        if self.translating:
            k = len(self.translating)
            shift = np.zeros_like(boxes[0])
            shift[-k:] = [m.state(t)[0][0] for m in self.translating]
            boxes = tuple(b + shift for b in boxes)
        x = state["x"]
        return int(scan(x, x.shape[1], state["v"], state["a"], state["rho"], state["kind"], n, self.rho_lo,
                        self.rho_hi, self.dom_lo, self.dom_hi, *boxes, self._flag))

    def offenders(self, state, cause):
        """(count, first ids, sum of finite positions, number of finite positions) for this rank."""
        n = state.n_owned
        bad = np.flatnonzero(self._flag[:n] == cause)
        ids = state.owned("id")[bad]
        order = np.argsort(ids)
        x = state.owned("x")[bad]
        fin = np.all(np.isfinite(x), axis=1)
        return len(bad), ids[order][:8].tolist(), x[fin].sum(axis=0).tolist(), int(fin.sum())


def diagnosis(cause_text, step, t, reports) -> str:
    """The one-line message from every rank's offenders()."""
    count = sum(r[0] for r in reports)
    ids = sorted(i for r in reports for i in r[1])[:8]
    nfin = sum(r[3] for r in reports)
    where = ""
    if nfin:
        centre = np.sum([r[2] for r in reports if r[3]], axis=0) / nfin
        where = ", near (" + ", ".join(f"{c:.4g}" for c in centre) + ")"
    id_txt = ", ".join(map(str, ids)) + (", ..." if count > len(ids) else "")
    return f"{cause_text} at step {step}, t = {t:.6g} s ({count} particles, ids {id_txt}{where})"
