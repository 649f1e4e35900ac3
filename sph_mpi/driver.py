"""The driver: runs a scheme's stages on N ranks and inserts every exchange.

Physics never calls MPI; the driver is the one place where the scheme (``sph_mpi.scheme``),
the decomposition (``sph_mpi.decomposition``) and the snapshot writer (``sph_mpi.io``) meet.

One step (DESIGN.md section 3):

    kick(dt/2) -> drift(dt) -> wrap periodic -> [rebalance] -> migrate -> halo plan (the last
    one, while it holds) -> halo -> cell list -> neighbour list -> stages, with the halo
    refreshes the scheme planned
    -> kick(dt/2) -> dt for the next step (one Allreduce MIN, which also carries the max load
    and whether any rank has been asked to stop)

A run ends at the case's end time, after ``--steps``, or on SIGTERM / SIGUSR1 / SIGINT (a batch
system's time limit); every way writes a checkpoint: every conserved field plus t, step and the
next dt. :meth:`Simulation.restore` continues from one on any number of ranks, bit for bit.
"""

from __future__ import annotations

import gc
import math
import os
import time
from collections import defaultdict

import numba
import numpy as np
from mpi4py import MPI

from . import compilation, exchange_check, signals
from .admission import check_memory, return_freed_heap
from .case import check_restart_compatible, parse_yaml, validate
from .decomposition import Decomposition, Domain
from .errors import CaseError, UnstableError
from .exchange_check import ExchangeCheck
from .diagnostics import budget
from .fields import FIELDS, WALL, ParticleState
from .initial_state import initial_rows
from .integrator import drift, kick_scalar, kick_vector
from .io import SnapshotError, read_snapshot
from .log import get_logger
from .run_folder import RunFolder
from .neighbours import CellGrid, NeighbourList, cell_order
from .physics.tvf import transport_velocity
from .scheme import StepData, build_scheme
from .scratch import Scratch
from .watchdog import CAUSE, LastGoodState, Watchdog, diagnosis

log = get_logger("driver")

HALO_SKIN = 0.1  # halo plans reach this fraction of the radius further, to outlive a few steps
REORDER_EVERY = 25  # steps between re-sorting owned rows by cell (locality only: results do not depend on it)


def _freeze_long_lived() -> None:
    """Move every object alive now out of the cyclic garbage collector's sight (gc.freeze).

    A full collection visits every tracked object, and numba's dispatchers and types make
    about 120k of them: one pause took 16 ms alone and 30 ms inside a 2-rank run (45k
    particles, about once in 200 steps), where a pause on one rank stalls the others at the
    next exchange. No collection first (it would cost that same pause): garbage frozen now
    waits for the unfreeze at the end of the run. The stepping loop itself makes few container
    objects, and what it drops is still collected.
    """
    gc.freeze()


class Simulation:
    """One run of one case on a communicator."""

    def __init__(self, case: dict, comm=None, output_dir: str | os.PathLike | None = None, overwrite: bool = False):
        self.comm = comm if comm is not None else MPI.COMM_WORLD
        self.case = case
        self.scheme = build_scheme(case)
        d = case["domain"]
        self.domain = Domain(d["lo"], d["hi"], d["periodic"])
        self.domain.check_radius(self.scheme.radius)
        self.dec = Decomposition(self.comm, self.domain)
        self.state = ParticleState(case["dim"], self.scheme.fields, self.scheme.conserved)
        self.nl = NeighbourList()
        # SPH_MPI_CHECK_EXCHANGES=1: stale ghost fields poisoned, undeclared writes caught
        self.exchange_check = ExchangeCheck(self.state) if exchange_check.enabled() else None
        self.scratch = Scratch()  # the search's and the stages' per-row temporaries, one set for all
        self.grid = None  # the last step's cell grid: the next one reuses its arrays
        self.halo = None  # the halo plan, kept from step to step while it holds (_halo_plan)
        self._plan_radius, self._moved = 0.0, 0.0
        self.halo_plans = 0  # plans built (a kept one is replayed)
        # the run's files (None: a run that writes nothing, as in the benchmarks)
        self.folder = RunFolder(self.comm, output_dir, case, overwrite) if output_dir is not None else None
        self.t = 0.0
        self.step = 0
        self.dt = 0.0
        self.timers: dict[str, float] = defaultdict(float)
        self.counts = {"fluid": 0, "wall": 0}
        self.rebalances = 0
        self.imbalance = 1.0
        self.max_imbalance_after_rebalance = 1.0
        self.ghost_fraction = 0.0
        self.dt_limits: dict[str, int] = defaultdict(int)
        self._signal_seen = 0   # set by the signal handler, on this rank only
        self.stop_signal = 0    # the signal every rank has agreed on (in _next_dt's Allreduce)
        self.status = "running"
        self._total_weight = 0.0
        par = case["parallel"]
        self.rebalance_threshold = par["rebalance_threshold"]
        self.wall_weight = par["wall_weight"]
        self.output_fields = self._output_fields()
        self.watchdog = Watchdog(case, self.scheme, self.domain)
        self._backup = LastGoodState()  # what an unstable run writes as its checkpoint
        self._dt_first = None
        self._budget0 = None    # energy and momentum when this run started
        self.h_reach = 1.2      # variable h: the neighbour list reaches kappa h_reach max(h_i, h_j)
        self._h_cap = None      # variable h: no h grows beyond h_max_factor x the largest initial h

    # ------------------------------------------------------------------ set-up
    def _output_fields(self) -> list[str]:
        return output_fields(self.case, self.scheme)

    def _weights(self, kind: np.ndarray) -> np.ndarray:
        return np.where(kind == WALL, self.wall_weight, 1.0)

    def _admit(self, rows: int) -> None:
        """Refuse a run of ``rows`` particles that cannot fit in memory (collective; admission.py)."""
        check_memory(self.comm, rows, self.state.row_bytes(), self.case["resolution"])

    def _distribute(self, rows: dict[str, np.ndarray]) -> None:
        """Partition the given rows (any rows on any rank) and move each to its owner."""
        self._total_weight = float(self.counts["fluid"] + self.wall_weight * self.counts["wall"])
        if self.comm.size > 1:  # the initial partition (not counted as a rebalance)
            self.dec.partition(rows["x"], self._weights(rows["kind"]))
        rows = self.dec.migrate(rows, "x") or rows
        self.state.set_owned(rows)
        self._count_load()
        self.halo = None  # new rows: the next exchange plans afresh

    def _count_load(self) -> None:
        """This rank's weighted particle count (what _weights sums to), kept from one migration
        that changes the owned rows to the next (most steps none does)."""
        walls = int(np.count_nonzero(self.state.owned("kind") == WALL))
        self._load = float(self.state.n_owned - walls) + self.wall_weight * walls

    def initialise(self) -> None:
        """Build the initial particles, partition them, and evaluate the rates at t = 0."""
        t0 = time.perf_counter()
        # a floor by arithmetic first: an absurd resolution is refused before any count is made
        self._admit(sum(b.at_least() for b in self.scheme.builders))
        self._admit(sum(b.kept() for b in self.scheme.builders))
        if self.folder is not None:
            self.folder.claim()
            self.folder.prepare()
        rows, self.counts = initial_rows(self.comm, self.scheme, self.case)
        self._distribute(rows)
        if self.scheme.transport:
            transport_velocity(self.state["vt"], self.state["v"], self.state["at"], self.state["kind"],
                               self.state.n_owned, 0.0)
        self._predict(0.0)
        self._exchange(reorder=True)
        self._run_stages(0.0)
        self.dt = self._next_dt()
        self._budget0 = self.budget()
        return_freed_heap()
        self.timers["setup"] += time.perf_counter() - t0
        if self.folder is not None:
            self.write_snapshot()

    def restore(self, path) -> None:
        """Continue from a checkpoint, on however many ranks this run has.

        Every rank reads a balanced slab of the file; the rows then go to their owners as at
        start-up. The rates saved with the state (a, d rho/dt, ...) are used as they are, so
        the next step is the step the interrupted run would have taken.
        """
        t0 = time.perf_counter()
        if self.folder is not None:
            self.folder.prepare()
        try:
            snap = read_snapshot(path, comm=self.comm)
        except SnapshotError as exc:
            raise CaseError(f"--restart: {exc}") from None
        if not snap.attrs.get("checkpoint"):
            raise CaseError(f"--restart: {path} is a snapshot, not a checkpoint (use checkpoint_*.h5)")
        check_restart_compatible(validate(parse_yaml(snap.attrs["case"], str(path))), self.case)
        self._admit(snap.total)  # on fewer ranks than wrote it, a run may no longer fit
        by_dataset = {FIELDS[f].dataset: f for f in self.state.conserved}
        rows = {by_dataset[k]: v for k, v in snap.fields.items() if k in by_dataset}
        missing = set(self.state.conserved) - set(rows)
        if missing:
            raise CaseError(f"--restart: {path} lacks {', '.join(FIELDS[f].dataset for f in sorted(missing))}")
        nwall = int((rows["kind"] == WALL).sum())
        self.counts = {"fluid": self.comm.allreduce(len(rows["kind"]) - nwall), "wall": self.comm.allreduce(nwall)}
        self.t, self.step, self.dt = float(snap.attrs["time"]), int(snap.attrs["step"]), float(snap.attrs["dt"])
        self._distribute(rows)
        self._budget0 = self.budget()
        del snap, rows
        return_freed_heap()
        self.timers["setup"] += time.perf_counter() - t0
        if self.folder is not None:
            self.folder.rebuild_series(self.step)

    # ------------------------------------------------------------------ stepping
    def _reach(self) -> float:
        """The interaction radius the halo, the cells and the neighbour list must cover."""
        sch, st = self.scheme, self.state
        if not sch.variable_h:
            return sch.radius
        hmax = float(st.owned("h").max()) if st.n_owned else 0.0
        if self.comm.size > 1:
            hmax = self.comm.allreduce(hmax, op=MPI.MAX)
        if self._h_cap is None:
            self._h_cap = self.case["physics"]["gas"]["h_max_factor"] * hmax
        radius = sch.kernel.kappa * self.h_reach * hmax
        try:
            self.domain.check_radius(radius)
        except ValueError as exc:
            raise CaseError(f"smoothing lengths grew too large for the periodic box: {exc}") from None
        return radius

    def _predict(self, half_dt: float) -> None:
        """predicted = quantity + rate dt/2 (the quantity itself at t = 0)."""
        st, n = self.state, self.state.n_owned
        for pred, q, rate in self.scheme.predict:
            st.owned(pred)[:] = st.owned(q)
            (kick_vector if st[q].ndim == 2 else kick_scalar)(st[pred], st[rate], st["kind"], n, half_dt)

    def _exchange(self, reorder: bool = False) -> None:
        """Migrate, [reorder], halo plan and exchange, cell list, neighbour list."""
        st, sch, tm = self.state, self.scheme, self.timers
        t0 = time.perf_counter()
        x = st.owned("x")
        wrapped = self.domain.wrap(x)  # a wrapped row jumped by L: the halo plan must be rebuilt
        rebalanced = self.comm.size > 1 and self.imbalance > self.rebalance_threshold
        if rebalanced:
            self.dec.partition(x, self._weights(st.owned("kind")))
            self.rebalances += 1
            self._after_rebalance = True
        rows = None  # on one rank nothing migrates
        if self.comm.size > 1:
            suspects = None  # while the last plan holds, only the rows it sends can have left
            if self.halo is not None and not (wrapped or rebalanced or sch.variable_h):
                suspects = self.halo.rows_that_can_leave(self._moved)
            rows = self.dec.migrate(st.conserved_owned(), "x", suspects=suspects)
        if rows is not None:
            st.set_owned(rows)
            self._count_load()
        t1 = time.perf_counter()
        tm["migrate"] += t1 - t0
        radius = self._reach()
        reordered = reorder or self.step % REORDER_EVERY == 0
        if reordered:
            order = cell_order(st.owned("x"), st.owned("id"), st.n_owned, self.domain.lo, radius)
            st.permute_owned(order)
        plan = self._halo_plan(radius, fresh=rows is not None or reordered or rebalanced or wrapped > 0)
        st.set_ghost_count(plan.n_ghost)
        fields = sch.replayed_halo_fields if plan is self.halo else sch.halo_fields
        plan.exchange(st.capacity_arrays(fields), shifted="x")
        self.halo = plan
        t2 = time.perf_counter()
        tm["halo"] += t2 - t1
        inert = None if sch.inert_kind is None else st["kind"] == sch.inert_kind
        grid = self.grid = CellGrid(self.domain.lo, radius, st["x"], st["id"], reuse=self.grid, inert=inert)
        slabs = numba.get_num_threads()  # one slab of the pair sums per thread
        if sch.variable_h:
            reach = self.h_reach * st["h"]
            self.nl.build(grid, st["x"], st.n_owned, h=reach, kappa=sch.kernel.kappa, inert=inert, slabs=slabs,
                          scratch=self.scratch)
            for stage in sch.stages:
                if stage.reports:  # how far each h may grow: the list holds everyone within that
                    stage.reach = np.minimum(reach[: st.n_owned], self._h_cap)
        else:
            self.nl.build(grid, st["x"], st.n_owned, radius=radius, inert=inert, slabs=slabs, scratch=self.scratch)
        tm["neighbours"] += time.perf_counter() - t2

    def _halo_plan(self, radius: float, fresh: bool):
        """The last step's halo plan while it still holds, else a new one (collective).

        A plan selects the rows within radius (1 + HALO_SKIN) of each peer's box, so it stays
        complete until some owned row has moved HALO_SKIN radius (bounded by the sum of every
        step's max |v| dt), or the rows, their order, the boxes or the radius change: a rank
        whose rows are the same replays it (the ghosts' values are exchanged every step all
        the same). Every rank must agree, since a new plan is collective.
        """
        st = self.state
        keep = (self.halo is not None and not fresh and radius == self._plan_radius
                and self._moved <= HALO_SKIN * radius)
        if self.comm.size > 1:
            flag = np.array([int(keep)])
            self.comm.Allreduce(MPI.IN_PLACE, flag, op=MPI.MIN)
            keep = bool(flag[0])
        if keep:
            return self.halo
        self._plan_radius, self._moved = radius, 0.0
        self.halo_plans += 1
        return self.dec.halo_plan(st.owned("x"), st.n_owned, radius * (1.0 + HALO_SKIN))

    def _run_stages(self, dt: float) -> None:
        st, tm = self.state, self.timers
        for attempt in range(6):
            for item in self.scheme.program:
                t0 = time.perf_counter()
                if item[0] == "halo":
                    self.halo.exchange(st.capacity_arrays(item[1]), shifted="x")
                    tm["halo"] += time.perf_counter() - t0
                    continue
                stage, on_ghosts = item[1], item[2]
                if self.exchange_check is not None:
                    self.exchange_check.before(stage, item[3])
                stage.run(StepData(st, self.nl, st.n_total if on_ghosts else st.n_owned, dt, self.t, self.scratch))
                if self.exchange_check is not None:
                    self.exchange_check.after(stage)
                tm[stage.name] += time.perf_counter() - t0
                if stage.reports:
                    code = stage.status()
                    if self.comm.size > 1:
                        code = self.comm.allreduce(code, op=MPI.MAX)
                    if code == 2:
                        self._unstable(f"the smoothing-length iteration did not converge at step {self.step}, "
                                       f"t = {self.t:.6g} s")
                    if code == 1:
                        break  # some h needs a longer reach than the neighbour list has
            else:
                if attempt:
                    self.h_reach = max(1.2, self.h_reach / 1.25)  # ease back once it fits again
                return
            self.h_reach *= 1.25
            self._exchange()
        self._unstable(f"smoothing lengths kept outgrowing the neighbour search at step {self.step}, "
                       f"t = {self.t:.6g} s (h reached h_max_factor times the initial h?)")

    def _next_dt(self) -> float:
        """Global dt, from one Allreduce MIN that also carries the max load, a stop signal seen
        by any rank, and the watchdog's verdict; stops the run if the watchdog objects."""
        st, sch = self.state, self.scheme
        limits = sch.dt_limits(st)
        stable = min(limits.values())
        local_dt = stable if sch.dt_fixed is None else sch.dt_fixed
        cause = self.watchdog.scan(st)
        buf = np.array([local_dt, stable, -self._load, -float(self._signal_seen), -float(cause)])
        if self.comm.size > 1:
            self.comm.Allreduce(MPI.IN_PLACE, buf, op=MPI.MIN)
        dt, stable, max_load = float(buf[0]), float(buf[1]), -float(buf[2])
        self.stop_signal = int(-buf[3])  # a signal seen by any rank stops every rank at this step
        cause = int(-buf[4])
        self.imbalance = max_load / (self._total_weight / self.comm.size) if self._total_weight else 1.0
        if getattr(self, "_after_rebalance", False):
            self.max_imbalance_after_rebalance = max(self.max_imbalance_after_rebalance, self.imbalance)
            self._after_rebalance = False
        if sch.dt_fixed is None:
            self.dt_limits[min(limits, key=limits.get)] += 1
        if cause:
            self._unstable(diagnosis(CAUSE[cause], self.step, self.t,
                                     self.comm.allgather(self.watchdog.offenders(st, cause))))
        if self._dt_first is None:
            self._dt_first = dt
        wd = self.watchdog
        if sch.dt_fixed is not None and dt > wd.max_dt_ratio * stable:
            self._unstable(f"fixed time step {dt:.4g} s is {dt / stable:.3g} times the stable limit "
                           f"{stable:.4g} s at step {self.step}, t = {self.t:.6g} s")
        if sch.dt_fixed is None and dt < wd.dt_floor * self._dt_first:
            self._unstable(f"time step {dt:.4g} s fell below {wd.dt_floor:g} of the first step's "
                           f"{self._dt_first:.4g} s at step {self.step}, t = {self.t:.6g} s")
        if wd.backup_every is not None and self.step % wd.backup_every == 0:
            self._backup.take(self.t, self.step, dt, st.conserved_owned())
        return dt

    def budget(self) -> dict:
        """Total energy and momentum of the fluid (collective; :func:`diagnostics.budget`)."""
        return budget(self.comm, self.state, self.case["physics"]["gravity"])

    def _unstable(self, message: str) -> None:
        """Every rank got here at the same step: checkpoint the last good state and stop."""
        self.status = "unstable: " + message
        if self.folder is not None:
            self.write_snapshot()  # what went wrong, for a look in ParaView
            if self._backup.held:
                b = self._backup
                self.t, self.step, self.dt = b.t, b.step, b.dt
                self.state.set_owned(b.rows())
                self.write_checkpoint()
            self.summary(self.step, self.timers.get("stepping", 0.0), self.status)
        raise UnstableError(message)

    def advance(self, dt: float) -> None:
        """One kick-drift-kick step of length dt."""
        st, sch, tm = self.state, self.scheme, self.timers
        t0 = time.perf_counter()
        n = st.n_owned
        kind = st["kind"]
        for q, rate in sch.kicks:
            (kick_vector if st[q].ndim == 2 else kick_scalar)(st[q], st[rate], kind, n, 0.5 * dt)
        if sch.transport:
            transport_velocity(st["vt"], st["v"], st["at"], kind, n, 0.5 * dt)
        self._moved += drift(st["x"], st["vt"] if sch.transport else st["v"], kind, n, dt)
        if sch.shifting:
            self._moved += drift(st["x"], st["vs"], kind, n, dt)  # x += v_s dt
        self._predict(0.5 * dt)
        tm["integrate"] += time.perf_counter() - t0
        self.step += 1
        self.t += dt
        self._exchange()
        self._run_stages(dt)
        t1 = time.perf_counter()
        n = st.n_owned
        kind = st["kind"]
        for q, rate in sch.closes:
            (kick_vector if st[q].ndim == 2 else kick_scalar)(st[q], st[rate], kind, n, 0.5 * dt)
        tm["integrate"] += time.perf_counter() - t1
        t2 = time.perf_counter()
        self.dt = self._next_dt()
        tm["dt"] += time.perf_counter() - t2
        self.ghost_fraction = st.n_ghost / max(st.n_owned, 1)

    # ------------------------------------------------------------------ the run
    def run(self, max_steps: int | None = None) -> dict:
        """Step to the case's end time (or ``max_steps`` more steps, or a stop signal); returns
        the summary. Call :meth:`initialise` or :meth:`restore` first."""
        t_end = self.case["time"]["end"]
        out = self.case["output"]
        start_step, t_start = self.step, time.perf_counter()
        next_out = self._next_output_time()
        last_report = t_start
        stop_step = None if max_steps is None else self.step + max_steps
        previous = signals.catch(self._on_signal)
        frozen = False
        try:
            while self.t < t_end * (1 - 1e-12) and (stop_step is None or self.step < stop_step):
                if self.stop_signal:
                    break
                dt = min(self.dt, t_end - self.t) if self.scheme.dt_fixed is None else self.dt
                self.advance(dt)
                if not frozen:  # after the first step: every numba function is loaded by now
                    _freeze_long_lived()
                    frozen = True
                if self.folder is not None:
                    write = False
                    if out["every_steps"] is not None:
                        write = self.step % out["every_steps"] == 0
                    elif out["every"] is not None and self.t >= next_out * (1 - 1e-12):
                        write = True
                        next_out = self._next_output_time()
                    if write:
                        self.write_snapshot()
                    if out["checkpoint_every"] and self.step % out["checkpoint_every"] == 0:
                        self.write_checkpoint()
                now = time.perf_counter()
                if now - last_report > 5.0:
                    last_report = now
                    self._progress(start_step, t_start, t_end, stop_step)
            stepping = time.perf_counter() - t_start
            self.timers["stepping"] += stepping
            if self.stop_signal:
                self.status = f"interrupted by {signals.name(self.stop_signal)}"
                log.warning(f"{self.status} at step {self.step}, t = {self.t:.6g} s: writing a checkpoint")
            else:
                self.status = "completed" if self.t >= t_end * (1 - 1e-12) else "stopped after --steps"
            if self.folder is not None:
                if not self.snapshots or not self.snapshots[-1].endswith(f"{self.step:06d}.h5"):
                    self.write_snapshot()
                self.write_checkpoint()
            return self.summary(self.step - start_step, stepping, self.status)
        finally:
            if frozen:
                gc.unfreeze()  # back to the collector's care: a later run or a test may drop them
            # Only now: the same signal reaches every rank, some after the others have stopped.
            signals.restore(previous)

    def _on_signal(self, signum, frame) -> None:
        # Only a flag: the ranks agree on it in the next step's Allreduce and stop together
        # after that step. Acting on it here, on one rank, would strand the others.
        self._signal_seen = int(signum)

    def _next_output_time(self) -> float:
        every = self.case["output"]["every"]
        if every is None:
            return math.inf
        return (math.floor(self.t / every * (1 + 1e-12)) + 1) * every

    def _progress(self, start_step, t_start, t_end, stop_step):
        elapsed = time.perf_counter() - t_start
        done = self.step - start_step
        rate = done / elapsed if elapsed > 0 else 0.0
        if stop_step is not None:
            eta = (stop_step - self.step) / rate if rate else math.inf
        else:
            eta = (t_end - self.t) / self.dt / rate if rate and self.dt else math.inf
        log.info(f"step {self.step:7d}  t = {self.t:.5g} s  dt = {self.dt:.3e} s  "
                 f"{rate:.0f} steps/s  ETA {eta:.0f} s")

    # ------------------------------------------------------------------ output
    def snapshot_fields(self) -> dict[str, np.ndarray]:
        return {FIELDS[f].dataset: self.state.owned(f) for f in self.output_fields}

    def write_snapshot(self) -> str:
        t0 = time.perf_counter()
        path = self.folder.write_snapshot(self.snapshot_fields(), self.step, self.t,
                                          self.counts["fluid"] + self.counts["wall"])
        self.timers["output"] += time.perf_counter() - t0
        return path

    def write_checkpoint(self) -> str:
        """Every conserved field and the integrator state; the oldest beyond ``checkpoints_kept`` go."""
        t0 = time.perf_counter()
        fields = {FIELDS[f].dataset: self.state.owned(f) for f in self.state.conserved}
        path = self.folder.write_checkpoint(fields, self.step, self.t, self.dt)
        self.timers["output"] += time.perf_counter() - t0
        return path

    @property
    def snapshots(self) -> list[str]:
        return self.folder.snapshots if self.folder is not None else []

    @property
    def checkpoints(self) -> list[str]:
        return self.folder.checkpoints if self.folder is not None else []

    def summary(self, steps: int, stepping_seconds: float, status: str) -> dict:
        n = self.counts["fluid"] + self.counts["wall"]
        timers = {k: self.comm.allreduce(v, op=MPI.MAX) if self.comm.size > 1 else v
                  for k, v in sorted(self.timers.items())}
        ghosts = self.comm.allreduce(self.state.n_ghost) if self.comm.size > 1 else self.state.n_ghost
        b0, b1 = self._budget0, self.budget()
        s = {
            "case": self.case["name"],
            "status": status,
            "steps": self.step,
            "steps_this_run": steps,
            "time": self.t,
            "wall_seconds": timers.get("setup", 0.0) + stepping_seconds,
            "stepping_seconds": stepping_seconds,
            "particles": n,
            "fluid_particles": self.counts["fluid"],
            "wall_particles": self.counts["wall"],
            "ranks": self.comm.size,
            "particle_steps_per_second": n * steps / stepping_seconds if stepping_seconds > 0 else None,
            "fluid_particle_steps_per_second": self.counts["fluid"] * steps / stepping_seconds
            if stepping_seconds > 0 else None,
            "resolution": self.case["resolution"],
            "dx": self.scheme.dx,
            "h": self.scheme.h,
            "load_imbalance": self.imbalance,
            "load_imbalance_after_rebalance": self.max_imbalance_after_rebalance,
            "rebalances": self.rebalances,  # repartitions during the run, after the initial one
            "halo_plans": self.halo_plans,  # built over the whole run, set-up included (kept ones are replayed)
            "ghost_fraction": ghosts / max(n, 1),
            "dt_limited_by": dict(self.dt_limits),
            "stage_seconds": timers,
            "compile_seconds": compilation.seconds(),  # numba compiling kernels (a first run), within setup
            "snapshots": [os.path.basename(p) for p in self.snapshots],
            "checkpoints": [os.path.basename(p) for p in self.checkpoints],
            "budget_start": b0,
            "budget_end": b1,
        }
        if self.folder is not None:
            self.folder.write_summary(s)
        return s


def output_fields(case: dict, scheme) -> list[str]:
    """The fields a run writes into its snapshots (``output.fields``, or the scene's default)."""
    asked = case["output"]["fields"]
    if asked is None:
        return scheme.output_fields
    by_dataset = {FIELDS[f].dataset: f for f in scheme.fields}
    out = []
    for name in asked:
        f = by_dataset.get(name, name if name in scheme.fields else None)
        if f is None:
            raise CaseError(f"output.fields: this scene has no field {name!r} "
                            f"(it has {', '.join(FIELDS[f].dataset for f in scheme.fields)})")
        out.append(f)
    return list(dict.fromkeys(["id"] + out))
