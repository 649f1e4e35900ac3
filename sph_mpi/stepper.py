"""One kick-drift-kick step: the scheme's stages between two half-kicks, with every exchange.

    kick(dt/2) -> advection hook (v~ under the transport velocity) -> drift(dt) -> prescribed
    motion of moving walls -> predict ->
    exchange point: while the kept halo plan and neighbour list hold, the ghosts refreshed and
    the list pruned; else wrap periodic, [rebalance], migrate, [re-sort by cell], a new halo
    plan, cell list, neighbour list -> stages, with the halo refreshes the scheme planned ->
    kick(dt/2)

The stepper owns the per-step machinery (neighbour list, cell grid, scratch, halo keeper); the
scheme supplies what differs between schemes through its hooks (``advection``, ``reach``,
``moving``).
Physics never calls MPI: the only collectives here are the decomposition's (migration, halos, and
every rank's rows for a stage that ``gathers_all``, as the sinks do; the collectives a
``collective`` stage builds its structure with, as self-gravity's tree does) and the
agreements (a stage's status, the largest h) that every rank must share.
"""

from __future__ import annotations

import time

import numba
from mpi4py import MPI

from . import exchange_check
from .exchange_check import ExchangeCheck
from .fields import ACCRETED
from .halo_keeper import HALO_SKIN, HaloKeeper
from .integrator import kick_scalar, kick_vector
from .cells import cell_order
from .neighbours import NeighbourList
from .stages import StepData
from .scratch import Scratch

REORDER_EVERY = 25  # steps between re-sorting owned rows by cell (locality only: results do not depend on it)
RETRIES = 6         # exchanges a step may repeat while smoothing lengths outgrow the reach


def kick(st, pairs, n: int, dt: float) -> None:
    """quantity += rate dt on the fluid rows, for each (quantity, rate)."""
    for q, rate in pairs:
        (kick_vector if st[q].ndim == 2 else kick_scalar)(st[q], st[rate], st["kind"], n, dt)


class Stepper:
    def __init__(self, comm, scheme, domain, dec, state, balance, timers):
        self.comm, self.scheme, self.domain, self.dec, self.state = comm, scheme, domain, dec, state
        self.balance, self.timers = balance, timers
        self.halo = HaloKeeper(comm, dec)
        self.nl = NeighbourList()
        self.scratch = Scratch()  # the search's and the stages' per-row temporaries, one set for all
        self.grid = None          # the last step's cell grid: the next one reuses its arrays
        # SPH_MPI_CHECK_EXCHANGES=1: stale ghost fields poisoned, undeclared writes caught
        self.check = ExchangeCheck(state) if exchange_check.enabled() else None
        self._restricted_for, self._restricted = None, {}  # the kept plan's typed restrictions, by kind

    def _global_max(self, value: float) -> float:
        return self.comm.allreduce(value, op=MPI.MAX) if self.comm.size > 1 else value

    def predict(self, half_dt: float) -> None:
        """predicted = quantity + rate dt/2 (the quantity itself at t = 0)."""
        st, n = self.state, self.state.n_owned
        for pred, q, rate in self.scheme.predict:
            st.owned(pred)[:] = st.owned(q)
            kick(st, [(pred, rate)], n, half_dt)

    def start(self, t: float) -> None:
        """The state at the start, before the first evaluation of the rates: moving walls with
        their velocity and acceleration at t, the advection hook formed, predictions = quantities."""
        st, sch = self.state, self.scheme
        if sch.moving is not None:
            sch.moving.place(st, t)
        sch.advection.prepare(st, st.n_owned, 0.0)
        self.predict(0.0)

    def first_half(self, dt: float, t_new: float) -> None:
        """Kick, advect, drift, move the prescribed walls and predict: the particles at the new
        time ``t_new``, before any exchange."""
        st, sch = self.state, self.scheme
        kick(st, sch.kicks, st.n_owned, 0.5 * dt)
        sch.advection.prepare(st, st.n_owned, 0.5 * dt)
        moved = sch.advection.drift(st, st.n_owned, dt)
        if sch.moving is not None:  # the bound covers every row: the farthest fluid or wall move
            t0 = time.perf_counter()
            moved = max(moved, sch.moving.place(st, t_new))  # a coupled structure steps here
            self.timers["moving_walls"] += time.perf_counter() - t0
        self.halo.add_motion(moved)
        self.predict(0.5 * dt)

    def second_half(self, dt: float) -> None:
        """The closing kick; then the rows a sink took this step are removed."""
        kick(self.state, self.scheme.closes, self.state.n_owned, 0.5 * dt)
        if any(stage.changes_rows and stage.rows_changed() for stage in self.scheme.stages):
            st = self.state
            st.keep_owned(st.owned("kind") != ACCRETED)
            self.halo.forget()  # its rows are gone or changed kind: the next exchange plans afresh
            bal = self.balance
            bal.count(st.owned("kind"))
            bal.total = self.comm.allreduce(bal.load) if self.comm.size > 1 else bal.load

    def exchange(self, step: int, reorder: bool = False) -> None:
        """[Migrate, reorder], halo plan and exchange, cell list, neighbour list.

        Under one radius (``reach.moves`` false) the plan and the list are kept while they hold
        (:mod:`sph_mpi.halo_keeper`): the ghosts are refreshed by the kept plan and the list is
        pruned at the new positions; the rows migrate, wrap and rebalance only when the list
        is searched again. Under per-particle h the list is searched and the rows migrate
        every step."""
        st, sch, tm = self.state, self.scheme, self.timers
        t0 = time.perf_counter()
        radius = sch.reach.radius(st, self._global_max, self.domain)
        reordered = reorder or step % REORDER_EVERY == 0
        changed = False
        if sch.reach.moves:
            changed = self._migrate()
        kept = self.halo.holds(radius, fresh=changed or reordered)
        resumed = self.halo.resuming  # a restart's rows are where their owners' boxes hold them
        if not kept and not sch.reach.moves and not resumed:
            self._migrate()
        t1 = time.perf_counter()
        tm["migrate"] += t1 - t0
        if reordered:
            st.permute_owned(cell_order(st.owned("x"), st.owned("id"), st.n_owned, self.domain.lo, radius))
        plan = self.halo.plan if kept else self.halo.new_plan(st.owned("x"), st.n_owned, radius)
        st.set_ghost_count(plan.n_ghost)
        plan.exchange(st.capacity_arrays(sch.replayed_halo_fields if kept else sch.halo_fields), shifted="x")
        t2 = time.perf_counter()
        tm["halo"] += t2 - t1
        if kept and not sch.reach.moves:
            self.nl.prune(st["x"])
        else:
            at = "x"
            if resumed:  # the candidates where the interrupted run searched: the same list, in its order
                at = "x_searched"
                plan.exchange(st.capacity_arrays([at]), shifted=at)
            elif sch.reach.kept_fields:
                st.owned("x_searched")[:] = st.owned("x")
            inert = None if sch.inert_kind is None else st["kind"] == sch.inert_kind
            self.grid = sch.reach.index(self.domain, radius * (1.0 + self._skin), st[at], st["id"], self.grid, inert)
            # one slab of the pair sums per thread
            sch.reach.build(self.nl, self.grid, st, inert, numba.get_num_threads(), self.scratch, sch.stages,
                            self._skin, at)
        tm["neighbours"] += time.perf_counter() - t2

    def kept_state(self) -> dict:
        """What a checkpoint keeps beyond the rows: the scheme's (a structure's nodes) and, under a
        kept neighbour list, how far rows have moved since its search."""
        kept = self.scheme.kept_state()
        if self.scheme.reach.kept_fields:
            kept["search_moved"] = self.halo.moved
        return kept

    def restore_kept_state(self, saved: dict, source="the backup") -> None:
        self.scheme.restore_kept_state(saved, source)
        if self.scheme.reach.kept_fields and "search_moved" in saved:  # (an older checkpoint: searched afresh)
            self.halo.resume(float(saved["search_moved"]))

    @property
    def _skin(self) -> float:
        """The neighbour list's skin: the halo plan's under one radius, none when it follows h."""
        return 0.0 if self.scheme.reach.moves else HALO_SKIN

    def _migrate(self) -> bool:
        """Wrap periodic, [rebalance], migrate (collective); whether this rank's rows changed."""
        st, bal = self.state, self.balance
        x = st.owned("x")
        wrapped = self.domain.wrap(x)  # a wrapped row jumped by L: the halo plan must be rebuilt
        rebalanced = bal.due()
        if rebalanced:
            self.dec.partition(x, bal.weights(st.owned("kind")))
            bal.rebalanced()
        rows = None  # on one rank nothing migrates
        if self.comm.size > 1:
            # while the last plan holds, only the rows it sends can have left
            suspects = None if (wrapped or rebalanced or self.scheme.reach.moves) else self.halo.rows_that_can_leave()
            rows = self.dec.migrate(st.conserved_owned(), "x", suspects=suspects)
        if rows is not None:
            st.set_owned(rows)
            bal.count(st.owned("kind"))
        return rows is not None or rebalanced or wrapped > 0

    def _refresh(self, fields, kind) -> None:
        """A halo refresh of ``fields``: every ghost row, or (a typed exchange) the rows of one
        kind, with a restriction of the plan built once for as long as the plan is kept."""
        st, plan = self.state, self.halo.plan
        if kind is None:
            plan.exchange(st.capacity_arrays(fields), shifted="x")
            return
        if self._restricted_for is not plan:
            self._restricted_for, self._restricted = plan, {}
        sub = self._restricted.get(kind)
        if sub is None:
            sub = self._restricted[kind] = plan.restricted(st["kind"] == kind)
        sub.exchange(st.capacity_arrays(fields), shifted="x")

    def run_stages(self, dt: float, t: float, step: int, unstable) -> None:
        """The scheme's program; a reporting stage may ask for a longer reach (the step's
        exchange is then repeated) or declare the step unstable (``unstable(message)``)."""
        st, tm = self.state, self.timers
        for attempt in range(RETRIES):
            for item in self.scheme.program:
                t0 = time.perf_counter()
                if item[0] == "halo":
                    self._refresh(item[1], item[2])
                    tm["halo"] += time.perf_counter() - t0
                    continue
                stage, on_ghosts = item[1], item[2]
                if self.check is not None:
                    self.check.before(stage, item[3])
                data = StepData(st, self.nl, st.n_total if on_ghosts else st.n_owned, dt, t, self.scratch)
                if stage.gathers_all:
                    rows = stage.gathered_rows(st)  # None: every owned row
                    taken = {f: st.owned(f) if rows is None else st.owned(f)[rows] for f in stage.gathers_all}
                    data.everyone = self.dec.gather_all(taken)
                    count = len(taken[stage.gathers_all[0]])
                    data.first_owned = (self.comm.exscan(count) or 0) if self.comm.size > 1 else 0
                if stage.collective:
                    data.collectives = self.dec.collectives
                stage.run(data)
                if self.check is not None:
                    self.check.after(stage)
                tm[stage.name] += time.perf_counter() - t0
                if stage.reports:
                    code = stage.status()
                    if self.comm.size > 1:
                        code = self.comm.allreduce(code, op=MPI.MAX)
                    if code == 2:
                        unstable(f"the smoothing-length iteration did not converge at step {step}, t = {t:.6g} s")
                    if code == 1:
                        break  # some h needs a longer reach than the neighbour list has
            else:
                self.scheme.reach.settle(widened=attempt > 0)
                return
            self.scheme.reach.widen()
            self.exchange(step)
        unstable(self.scheme.reach.outgrown(step, t))
