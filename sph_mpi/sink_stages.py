"""Sink particles as a stage of the gas step (``physics.sinks``; the physics in
:mod:`sph_mpi.physics.sinks`).

A sink is a row of kind 4 in the particle state, so it migrates, is written to snapshots and
checkpoints and restarts on any number of ranks like any particle. The stage runs after
self-gravity has set the gas's accelerations. It declares ``gathers_all``: every rank gets every
rank's gas and sinks (a collective of the decomposition, handed to it by the stepper), sorts them
by id and computes the same things from the same bits:

1. gravity between the sinks and the gas, by direct summation in id order (a sink's row gets its
   whole acceleration here; the tree holds the gas alone);
2. accretion: each gas particle that falls into a sink this step (its criteria in the physics
   module); the sink becomes one body with what it takes (mass, centre of mass, momentum, force,
   and the angular momentum about the new centre as its spin);
3. creation: the densest gas particle that meets Bate, Bonnell & Price's criteria (one a step,
   the densest first, ties by id) becomes a sink of itself and its neighbours within r_acc; the
   sink keeps the particle's id.

Each rank then writes what concerns its own rows: the sinks it owns are updated, the gas it owns
that was taken is marked ``ACCRETED`` and the stepper removes those rows when the step ends (and
plans the halo afresh). Linear momentum is conserved to round-off through creation and accretion,
and angular momentum counting the sinks' spins.
"""

from __future__ import annotations

import numpy as np

from .fields import ACCRETED, FLUID, SINK
from .physics.sinks import accretion_targets, group_energies, merged, sink_gravity
from .physics.softening import Softening
from .stages import Stage

CANDIDATES_TRIED = 16  # the densest candidates tested for creation in one step


class Sinks(Stage):
    name = "sinks"
    reads = ("kind", "id", "a", "phi")
    writes = ("a", "phi", "agrav", "kind", "m", "x", "v", "spin", "h", "u", "up", "rho", "p", "cs")
    gathers_all = ("id", "kind", "x", "v", "m", "u", "h", "rho", "divv", "a", "spin")
    changes_rows = True

    def __init__(self, spec: dict, G: float, kernel_name: str):
        self.softening = Softening.of(kernel_name)
        self.G, self.r_acc = float(G), float(spec["radius"])
        self.eps = float(spec["softening"]) if spec["softening"] is not None else self.r_acc / self.softening.kappa
        self.create = bool(spec["create"])
        self.rho_crit = float(spec["rho_crit"]) if spec["rho_crit"] is not None else np.inf
        self.changed = False
        self.created = 0          # sinks created since the start (or the restart)

    def describe(self):
        made = (f"created above rho {self.rho_crit:g} by Bate et al.'s (1995) criteria" if self.create
                else "none created")
        return (f"sinks: gravity with the gas by direct summation (softening {self.eps:g}), accretion within "
                f"r_acc {self.r_acc:g}, {made}")

    def rows_changed(self) -> bool:
        """Whether this step's accretion or creation changed any row (the same answer on every rank)."""
        return self.changed

    def run(self, s):
        st, ev, n, sf = s.state, s.everyone, s.n, self.softening
        order = np.argsort(ev["id"], kind="stable")
        kinds = ev["kind"][order]
        gas, sinks = order[kinds == FLUID], order[kinds == SINK]
        position = np.full(len(order), -1, np.int64)  # index in ``gas`` or ``sinks`` of an everyone row
        position[gas], position[sinks] = np.arange(len(gas)), np.arange(len(sinks))
        xg, mg = np.ascontiguousarray(ev["x"][gas]), np.ascontiguousarray(ev["m"][gas])
        xs, vs, ms = (np.ascontiguousarray(ev[f][sinks]) for f in ("x", "v", "m"))
        a_gas, phi_gas = np.zeros_like(xg), np.zeros(len(gas))
        a_sink, phi_sink = np.zeros_like(xs), np.zeros(len(sinks))
        if len(sinks):
            sink_gravity(xs, ms, xg, mg, self.eps, self.G, sf.kappa, sf.bounds, sf.field, sf.potential,
                         a_gas, phi_gas, a_sink, phi_sink)
        # every row's whole acceleration, for the bodies accretion and creation make (taken before this
        # rank's rows are written: on one rank ``everyone`` holds the state's own arrays)
        a_all = ev["a"].copy()
        a_all[gas] += a_gas
        a_all[sinks] = a_sink
        mine = s.first_owned + np.arange(n)
        own_gas = np.flatnonzero(st["kind"][:n] == FLUID)
        own_sinks = np.flatnonzero(st["kind"][:n] == SINK)
        st["a"][own_gas] += a_gas[position[mine[own_gas]]]
        st["phi"][own_gas] += phi_gas[position[mine[own_gas]]]
        st["a"][own_sinks] = a_sink[position[mine[own_sinks]]]
        st["phi"][own_sinks] = phi_sink[position[mine[own_sinks]]]
        bodies = self._accretion(ev, gas, sinks, xs, vs, ms)
        if self.create:
            new = self._creation(ev, gas, sinks, xs, taken={int(j) for b in bodies for j in b[1]})
            self.created += len(new)
            bodies += new
        self.changed = bool(bodies)
        self._apply(st, ev, n, s.first_owned, bodies, a_all)
        sink_rows = np.flatnonzero(st["kind"][:n] == SINK)
        st["agrav"][sink_rows] = st["a"][sink_rows]
        for f in ("rho", "p", "cs", "u", "up"):  # a point mass has no gas state: zeros, not a freed row's values
            st[f][sink_rows] = 0.0

    def _accretion(self, ev, gas, sinks, xs, vs, ms):
        """[(sink row, gas rows taken)] in everyone's indices, sinks by id, the gas of each by id."""
        if not len(sinks):
            return []
        target = np.empty(len(gas), np.int64)
        accretion_targets(xs, vs, ms, np.ascontiguousarray(ev["x"][gas]), np.ascontiguousarray(ev["v"][gas]),
                          self.G, self.r_acc, target)
        return [(int(sinks[k]), gas[target == k]) for k in range(len(sinks)) if np.any(target == k)]

    def _creation(self, ev, gas, sinks, xs, taken):
        """[(candidate row, its group)]: at most one new sink, the densest candidate that passes."""
        rho, x = ev["rho"][gas], ev["x"][gas]
        ok = (rho > self.rho_crit) & (ev["divv"][gas] < 0.0)
        if len(sinks):
            d2 = ((x[:, None, :] - xs[None, :, :]) ** 2).sum(axis=2).min(axis=1)
            ok &= d2 >= (2.0 * self.r_acc) ** 2
        cand = np.flatnonzero(ok)
        # the densest first, ties by id (gas is in id order, so a stable sort on -rho keeps them)
        cand = cand[np.argsort(-rho[cand], kind="stable")][:CANDIDATES_TRIED]
        sf = self.softening
        for c in cand:
            near = np.flatnonzero(((x - x[c]) ** 2).sum(axis=1) < self.r_acc ** 2)  # in id order, c among them
            group = gas[near]
            if len(group) < 2 or taken & set(group.tolist()):
                continue
            e_grav, e_kin, e_th, e_rot = group_energies(
                np.ascontiguousarray(ev["x"][group]), np.ascontiguousarray(ev["v"][group]), ev["m"][group],
                ev["u"][group], ev["h"][group], self.G, sf.kappa, sf.bounds, sf.potential)
            alpha, beta = e_th / abs(e_grav), e_rot / abs(e_grav)
            if alpha <= 0.5 and alpha + beta <= 1.0 and e_kin + e_th + e_grav < 0.0:
                return [(int(gas[c]), group[group != gas[c]])]
        return []

    def _apply(self, st, ev, n, first, bodies, a_all):
        """Each body written into the row its owner holds; the gas taken marked for removal."""
        for head, taken in bodies:
            rows = np.concatenate([[head], taken])
            M, X, V, A, S = merged(ev["m"][rows], ev["x"][rows], ev["v"][rows], a_all[rows], ev["spin"][rows])
            if 0 <= head - first < n:  # everyone's rows [first, first + n) are this rank's
                r = head - first
                st["kind"][r], st["m"][r], st["x"][r], st["v"][r], st["a"][r], st["spin"][r] = SINK, M, X, V, A, S
                st["h"][r] = self.eps
            mine = taken[(taken >= first) & (taken < first + n)] - first
            st["kind"][mine] = ACCRETED
