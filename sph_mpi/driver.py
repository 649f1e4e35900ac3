"""The driver: one run of one case on a communicator, a facade over the modules that do the work.

Physics never calls MPI; the driver is where the scheme (:mod:`sph_mpi.scheme`), the
decomposition (:mod:`sph_mpi.decomposition`) and the run's files (:mod:`sph_mpi.run_folder`) meet:

    admission        refuse a run that cannot fit, before anything large is allocated
    initial_state    each rank builds its slab of the initial particles
    stepper          one kick-drift-kick step with every exchange (halo_keeper, the scheme hooks)
    timestep         the next dt, the largest load, a stop signal and the watchdog, in one Allreduce
    balance          weights, load, when to repartition
    run_folder       snapshots, XDMF, checkpoints, summary.json, probes.csv, diagnostics.csv, when to write them
    report           the progress line and the summary
    signals          SIGTERM / SIGUSR1 / SIGINT caught for the run (a batch system's time limit)

A run ends at the case's end time, after ``--steps``, or on a signal; every way writes a checkpoint (every
conserved field, t, step, the next dt): :meth:`Simulation.restore` continues it on any number of ranks, bit for bit.
"""

from __future__ import annotations

import gc
import os
import time
from collections import defaultdict

from mpi4py import MPI

from . import report, signals
from .admission import check_memory, return_freed_heap
from .balance import Balance
from .decomposition import Decomposition, Domain
from .diagnostics import budget
from .errors import UnstableError
from .fields import COUNTED, FIELDS, ParticleState
from .initial_state import initial_rows
from .log import get_logger
from .run_folder import OutputSchedule, ProbeLog, RunFolder, output_fields, read_checkpoint
from .scheme import build_scheme
from .stepper import Stepper
from .timestep import TimeStep
from .watchdog import LastGoodState, Watchdog

log = get_logger("driver")


class Simulation:
    """One run of one case on a communicator (``output_dir`` None: a run that writes no files)."""

    def __init__(self, case: dict, comm=None, output_dir: str | os.PathLike | None = None, overwrite: bool = False):
        self.comm = comm if comm is not None else MPI.COMM_WORLD
        self.case, self.scheme = case, build_scheme(case)
        self.domain = Domain(*(case["domain"][k] for k in ("lo", "hi", "periodic")))
        self.domain.check_radius(self.scheme.radius)
        self.dec = Decomposition(self.comm, self.domain)
        kept = list(self.scheme.reach.kept_fields)  # the positions of the last search, under a kept list
        fields, conserved = self.scheme.fields + kept, self.scheme.conserved + kept
        self.state = ParticleState(case["dim"], fields, conserved, case["precision"])
        self.timers: dict[str, float] = defaultdict(float)
        self.balance = Balance(self.comm.size, case["parallel"]["wall_weight"], case["parallel"]["rebalance_threshold"])
        self.stepper = Stepper(self.comm, self.scheme, self.domain, self.dec, self.state, self.balance, self.timers)
        self.watchdog = Watchdog(case, self.scheme, self.domain)
        self.timestep = TimeStep(self.comm, self.scheme, self.watchdog)
        self._backup = LastGoodState()  # what an unstable run writes as its checkpoint
        self.folder = RunFolder(self.comm, output_dir, case, overwrite) if output_dir is not None else None
        self.output_fields = output_fields(case, self.scheme)
        self.probes = ProbeLog.for_case(self.comm, output_dir, case, self.scheme.fields)  # probes.csv, diagnostics.csv
        self.t, self.step, self.dt, self.counts = 0.0, 0, 0.0, dict.fromkeys(COUNTED.values(), 0)
        self._signal_seen = 0   # set by the signal handler, on this rank only
        self.stop_signal = 0    # the signal every rank has agreed on (in the time step's Allreduce)
        self.status, self.budget0 = "running", None  # budget0: energy and momentum when this run started

    # ------------------------------------------------------------------ set-up
    def _admit(self, rows: int) -> None:
        """Refuse a run of ``rows`` particles that cannot fit in memory (collective; admission.py)."""
        check_memory(self.comm, rows, self.state.row_bytes(), self.case["resolution"])

    def _distribute(self, rows: dict) -> None:
        """Partition the given rows (any rows on any rank) and move each to its owner."""
        self.balance.start(self.counts)
        if self.comm.size > 1:  # the initial partition (not counted as a rebalance)
            self.dec.partition(rows["x"], self.balance.weights(rows["kind"]))
        rows = self.dec.migrate(rows, "x") or rows
        self.state.set_owned(rows)
        self.balance.count(self.state.owned("kind"))
        self.stepper.halo.forget()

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
        self.stepper.start(self.t)
        self.stepper.exchange(self.step, reorder=True)
        self.stepper.run_stages(0.0, self.t, self.step, self._unstable)
        self.dt = self._next_dt()
        self.budget0 = self.budget()
        return_freed_heap()
        self.timers["setup"] += time.perf_counter() - t0
        if self.folder is not None:
            self.write_snapshot()
        self.probes.start(self.t, self.state)

    def restore(self, path) -> None:
        """Continue from a checkpoint on any number of ranks: each reads a balanced slab, the rows go to
        their owners, and the saved rates are used as they are (the step the interrupted run would take)."""
        t0 = time.perf_counter()
        if self.folder is not None:
            self.folder.prepare()
        rows, attrs, self.counts = read_checkpoint(path, self.comm, self.state.conserved, self.case)
        self._admit(sum(self.counts.values()))  # on fewer ranks, a run may no longer fit
        self.t, self.step, self.dt = float(attrs["time"]), int(attrs["step"]), float(attrs["dt"])
        self._distribute(rows)
        self.stepper.restore_kept_state(attrs, path)
        self.budget0 = self.budget()
        del rows
        return_freed_heap()
        self.timers["setup"] += time.perf_counter() - t0
        if self.folder is not None:
            self.folder.rebuild_series(self.step)
        self.probes.resume(self.t)

    # ------------------------------------------------------------------ stepping
    def advance(self, dt: float) -> None:
        """One kick-drift-kick step of length dt (:class:`sph_mpi.stepper.Stepper`)."""
        tm, stepper = self.timers, self.stepper
        t0 = time.perf_counter()
        stepper.first_half(dt, self.t + dt)
        tm["integrate"] += time.perf_counter() - t0
        self.step += 1
        self.t += dt
        stepper.exchange(self.step)
        stepper.run_stages(dt, self.t, self.step, self._unstable)
        t1 = time.perf_counter()
        stepper.second_half(dt)
        t2 = time.perf_counter()
        tm["integrate"] += t2 - t1
        self.dt = self._next_dt()
        tm["dt"] += time.perf_counter() - t2

    def _next_dt(self) -> float:
        """The agreed dt (:mod:`sph_mpi.timestep`); the last good state kept for the watchdog."""
        dt, self.stop_signal = self.timestep.agree(self.state, self.step, self.t, self.balance,
                                                   self._signal_seen, self._unstable)
        every = self.watchdog.backup_every
        if every is not None and self.step % every == 0:
            self._backup.take(self.t, self.step, dt, self.state.conserved_owned(), self.stepper.kept_state())
        return dt

    def budget(self) -> dict:
        """Total energy and momentum of the fluid (collective; :func:`diagnostics.budget`)."""
        return budget(self.comm, self.state, self.case["physics"]["gravity"], self.scheme.strain_energy)

    def _unstable(self, message: str) -> None:
        """Every rank got here at the same step: checkpoint the last good state and stop."""
        self.status = "unstable: " + message
        if self.folder is not None:
            self.write_snapshot()  # what went wrong, for a look in ParaView
            if self._backup.held:
                b = self._backup
                self.t, self.step, self.dt = b.t, b.step, b.dt
                self.state.set_owned(b.rows())
                self.stepper.restore_kept_state(b.extra)
                self.write_checkpoint()
            self.summary(self.step, self.timers.get("stepping", 0.0), self.status)
        raise UnstableError(message)

    # ------------------------------------------------------------------ the run
    def run(self, max_steps: int | None = None) -> dict:
        """Step to the case's end time (or ``max_steps`` more steps, or a stop signal); returns
        the summary. Call :meth:`initialise` or :meth:`restore` first."""
        t_end = self.case["time"]["end"]
        start_step = self.step
        stop_step = None if max_steps is None else self.step + max_steps
        schedule, progress = OutputSchedule(self.case["output"], self.t), report.Progress(self.step, t_end, stop_step)
        previous = signals.catch(self._on_signal)
        frozen = False
        try:
            while self.t < t_end * (1 - 1e-12) and (stop_step is None or self.step < stop_step):
                if self.stop_signal:
                    break
                self.advance(min(self.dt, t_end - self.t) if self.scheme.dt_fixed is None else self.dt)
                if not frozen:  # after the first step every numba function is loaded: out of the
                    gc.freeze()  # collector's sight (a full pass over their ~120k objects stalls every rank)
                    frozen = True
                if self.folder is not None:
                    snapshot, checkpoint = schedule.due(self.step, self.t)
                    if snapshot:
                        self.write_snapshot()
                    if checkpoint:
                        self.write_checkpoint()
                self.probes.after_step(self.t, self.state)
                progress.tick(self.step, self.t, self.dt)
            stepping = progress.elapsed()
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
            self.probes.close()
            if frozen:
                gc.unfreeze()  # back to the collector's care: a later run or a test may drop them
            # Only now: the same signal reaches every rank, some after the others have stopped.
            signals.restore(previous)

    def _on_signal(self, signum, frame) -> None:
        # only a flag: the ranks agree on it in the next step's Allreduce (acting here would strand them)
        self._signal_seen = int(signum)

    # ------------------------------------------------------------------ output
    def _datasets(self, names) -> dict:
        return {FIELDS[f].dataset: self.state.owned(f) for f in names}

    def _timed_output(self, write, *args) -> str:
        t0 = time.perf_counter()
        path = write(*args)
        self.timers["output"] += time.perf_counter() - t0
        return path

    def write_snapshot(self) -> str:
        moving = self.scheme.moving  # a coupled structure's mesh goes with the particles
        return self._timed_output(self.folder.write_snapshot, self._datasets(self.output_fields), self.step, self.t,
                                  sum(self.counts.values()), moving.mesh_state() if moving is not None else {})

    def write_checkpoint(self) -> str:
        """Every conserved field and the integrator state; the oldest beyond ``checkpoints_kept`` go."""
        return self._timed_output(self.folder.write_checkpoint, self._datasets(self.state.conserved), self.step,
                                  self.t, self.dt, self.stepper.kept_state())

    snapshots = property(lambda self: self.folder.snapshots if self.folder is not None else [])
    checkpoints = property(lambda self: self.folder.checkpoints if self.folder is not None else [])

    def summary(self, steps: int, stepping_seconds: float, status: str) -> dict:
        s = report.summary(self, steps, stepping_seconds, status)
        if self.folder is not None:
            self.folder.write_summary(s)
        return s
