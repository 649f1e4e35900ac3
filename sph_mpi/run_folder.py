"""A run's output folder: its claim, case.yaml, the snapshots and their XDMF series, rotated
checkpoints and summary.json; when to write them, and which fields. Knows files and a
communicator, not the physics."""

from __future__ import annotations

import json
import math
import os
import re
from pathlib import Path

import numpy as np

from .case import check_restart_compatible, dump_case, parse_yaml, validate
from .errors import CaseError, make_output_folder, unwritable
from .fields import CLAMPED, COUNTED, FIELDS, SOLID
from .io import SnapshotError, read_snapshot, write_snapshot
from .io.xdmf import SnapshotEntry, write_xdmf
from .probes import BudgetProbe, build_probes


def _shapes(meshes: dict) -> dict:
    """What the XDMF needs of a snapshot's meshes: group -> name -> (shape, dtype)."""
    return {g: {k: (a.shape, a.dtype.str) for k, a in d.items()} for g, d in meshes.items()}


class RunFolder:
    """The files of one run in ``path``; every method is collective over ``comm``."""

    RUN_FILES = ("snapshot_*.h5", "checkpoint_*.h5", "snapshots.xdmf", "summary.json", "case.yaml", "probes.csv")

    def __init__(self, comm, path, case: dict, overwrite: bool = False):
        self.comm, self.path, self.case, self.overwrite = comm, Path(path), case, overwrite
        self.snapshots: list[str] = []
        self.series: list[SnapshotEntry] = []  # what snapshots.xdmf describes
        self.checkpoints: list[str] = []

    def claim(self) -> None:
        """A fresh run never mixes its files with another run's: refuse, or with --overwrite remove
        that run's files (and nothing else) first."""
        old = []
        if self.comm.rank == 0 and self.path.is_dir():
            old = sorted(str(p) for pat in self.RUN_FILES[:2] for p in self.path.glob(pat))
        old = self.comm.bcast(old)
        if old and not self.overwrite:
            raise CaseError(f"output folder {self.path} already holds a run ({os.path.basename(old[0])}, ...): "
                            "choose another --output, continue it with --restart, or replace it with --overwrite")
        if old and self.comm.rank == 0:
            for pat in self.RUN_FILES:
                for p in self.path.glob(pat):
                    p.unlink()
        self.comm.Barrier()

    def prepare(self) -> None:
        """Rank 0 creates the folder and writes case.yaml; its verdict is every rank's, so a folder
        that cannot be made (a file in the way, no permission) stops all ranks with one line
        instead of leaving the others waiting for rank 0."""
        problem = None
        if self.comm.rank == 0:
            try:
                make_output_folder(self.path)
                (self.path / "case.yaml").write_text(dump_case(self.case))
            except CaseError as exc:
                problem = str(exc)
            except OSError as exc:
                problem = str(unwritable(self.path, exc))
        problem = self.comm.bcast(problem)
        if problem is not None:
            raise CaseError(problem)

    def write_snapshot(self, fields: dict, step: int, t: float, rows: int, meshes: dict | None = None) -> str:
        """snapshot_NNNNNN.h5 of ``fields`` (this rank's rows; ``rows`` in all) and ``meshes`` (group ->
        whole datasets, the same on every rank: a coupled structure), and the series."""
        path = self.path / f"snapshot_{step:06d}.h5"
        write_snapshot(self.comm, path, fields, step=step, time=t, dim=self.case["dim"],
                       attrs={"case": dump_case(self.case)}, whole=meshes)
        self.snapshots.append(str(path))
        entry = SnapshotEntry(os.path.basename(path), t, step, rows,
                              {k: (a.shape[1:], a.dtype.str) for k, a in fields.items()}, _shapes(meshes or {}))
        self.series = [e for e in self.series if e.step != step] + [entry]
        if self.comm.rank == 0:
            write_xdmf(self.path / "snapshots.xdmf", self.series, self.case["dim"])
        return str(path)

    def rebuild_series(self, step: int) -> None:
        """After a restart: the snapshots already in the folder up to the restart step."""
        entries = []
        if self.comm.rank == 0:
            for fn in sorted(self.path.glob("snapshot_*.h5")):
                if int(re.findall(r"(\d+)", fn.name)[0]) > step:
                    continue  # written after the checkpoint: the continued run writes it again
                s = read_snapshot(fn)
                entries.append(SnapshotEntry(fn.name, s.time, s.step, s.total,
                                             {k: (a.shape[1:], a.dtype.str) for k, a in s.fields.items()},
                                             _shapes(s.whole)))
        self.series = self.comm.bcast(entries)
        self.snapshots = [str(self.path / e.file) for e in self.series]
        if self.comm.rank == 0 and self.series:
            write_xdmf(self.path / "snapshots.xdmf", self.series, self.case["dim"])

    def write_checkpoint(self, fields: dict, step: int, t: float, dt: float, kept: dict | None = None) -> str:
        """checkpoint_NNNNNN.h5: every conserved field, the next dt and what the scheme keeps beyond
        the rows (``kept``: a coupled structure's nodes, as attributes); the oldest beyond
        ``output.checkpoints_kept`` go."""
        path = self.path / f"checkpoint_{step:06d}.h5"
        write_snapshot(self.comm, path, fields, step=step, time=t, dim=self.case["dim"],
                       attrs={"case": dump_case(self.case), "checkpoint": 1, "dt": dt, **(kept or {})})
        self.checkpoints = [c for c in self.checkpoints if c != str(path)] + [str(path)]
        keep = self.case["output"]["checkpoints_kept"]
        if self.comm.rank == 0:
            for old in self.checkpoints[:-keep]:
                if os.path.exists(old):
                    os.remove(old)
        self.checkpoints = self.checkpoints[-keep:]
        return str(path)

    def write_summary(self, summary: dict) -> None:
        if self.comm.rank == 0:
            (self.path / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")


class ProbeLog:
    """probes.csv: a header of the probes' columns with their units, ``time`` first, then a row
    per sample, every value as the shortest decimal that reads back to the same float. Each
    sample gathers every rank's contributions on rank 0, orders them by particle id and lets each
    probe combine them (:mod:`sph_mpi.probes`): the file is bitwise the same on any number of
    ranks. A row is flushed as it is written, so a run that dies keeps every sample it took."""

    def __init__(self, comm, path, probes: list, every: float | None, filename: str = "probes.csv"):
        self.comm, self.path, self.probes, self.every = comm, Path(path) / filename, probes, every
        self.header = ",".join(["time [s]"] + [f"{label} [{unit}]" for pr in probes for label, unit in pr.columns])
        self.fields = sorted({f for pr in probes for f in pr.fields})
        self.next_time, self.file = 0.0, None

    def open(self, t: float, restart: bool) -> None:
        """A fresh run: a new file (then a sample at ``t``). After a restart at t: the rows up to t
        are kept (what the interrupted run wrote after its checkpoint is taken again), and
        sampling goes on after t."""
        problem = None
        if self.comm.rank == 0:
            kept = []
            if restart and self.path.exists():
                lines = self.path.read_text().splitlines()
                if lines and lines[0] != self.header:
                    problem = (f"{self.path} has other columns than this run's probes: move it away to "
                               "start a new one")
                kept = [ln for ln in lines[1:] if ln and float(ln.split(",", 1)[0]) <= t]
            if problem is None and kept:  # what probes chose before (the tracer's particle)
                row, at = [float(v) for v in kept[-1].split(",")[1:]], 0
                for pr in self.probes:
                    pr.adopt_row(row[at: at + len(pr.columns)])
                    at += len(pr.columns)
            if problem is None:
                self.file = open(self.path, "w", encoding="ascii")
                self.file.write("\n".join([self.header] + kept) + "\n")
                self.file.flush()
        problem = self.comm.bcast(problem)
        if problem is not None:
            raise CaseError(problem)
        self._share_choices()
        self.next_time = next_time(t, self.every) if restart else t

    def _share_choices(self) -> None:
        """Rank 0's probe choices to every rank (collective; pending is the same on every rank)."""
        if self.comm.size > 1:
            for pr, c in zip(self.probes, self.comm.bcast([pr.choice() for pr in self.probes])):
                pr.adopt(c)

    @classmethod
    def for_case(cls, comm, path, case: dict, state_fields) -> TimeSeries:
        """The case's time series in ``path``: its probes' log, and under self-gravity
        diagnostics.csv, the energy budget with the gravitational potential's (kinetic, potential
        of the body force, internal, gravitational, total energy, momentum, angular momentum: the
        ``budget`` probe's columns without a name), both every ``output.probes_every``. Logs that
        do nothing where there is nothing to write or the run writes no files."""
        every = case["output"]["probes_every"]
        probes = build_probes(case, state_fields) if path is not None else []
        logs = [cls(comm, path or ".", probes, every)]
        if path is not None and "self_gravity" in case["physics"]:
            budget = BudgetProbe("", case["dim"], case["physics"]["gravity"], state_fields)
            logs.append(cls(comm, path, [budget], every, "diagnostics.csv"))
        return TimeSeries(logs)

    def start(self, t: float, state) -> None:
        """A fresh run: a new file and its first row."""
        if self.probes:
            self.open(t, restart=False)
            self.sample(t, state)

    def resume(self, t: float) -> None:
        """After a restart at t (:meth:`open`)."""
        if self.probes:
            self.open(t, restart=True)

    def after_step(self, t: float, state) -> None:
        """A row if one is due at t."""
        if self.probes and (self.every is None or t >= self.next_time * (1 - 1e-12)):
            self.sample(t, state)

    def sample(self, t: float, state) -> None:
        """One row at time t from the owned rows of ``state`` (collective)."""
        rows = {f: state.owned(f) for f in self.fields}
        choosing = any(pr.pending for pr in self.probes)
        parts = [pr.contributions(rows) for pr in self.probes]
        gathered = self.comm.gather(parts) if self.comm.size > 1 else [parts]
        if self.comm.rank == 0:
            if self.file is None:  # a later run() of the same simulation (the Python API): append
                self.file = open(self.path, "a", encoding="ascii")
            values = [repr(float(t))]
            for k, pr in enumerate(self.probes):
                ids = np.concatenate([g[k][0] for g in gathered])
                vals = np.concatenate([g[k][1] for g in gathered])
                values += [repr(float(v)) for v in pr.combine(vals[np.argsort(ids, kind="stable")])]
            self.file.write(",".join(values) + "\n")
            self.file.flush()
        if choosing:
            self._share_choices()
        self.next_time = next_time(t, self.every)

    def close(self) -> None:
        """At the end of a run(); a later run() of the same simulation reopens the file to append."""
        if self.file is not None:
            self.file.close()
            self.file = None


class TimeSeries:
    """The run's time-series logs (probes.csv, diagnostics.csv), driven together: each call goes
    to every log in turn (each is collective)."""

    def __init__(self, logs: list[ProbeLog]):
        self.logs = logs

    @property
    def probes(self) -> list:
        return [pr for log in self.logs for pr in log.probes]

    def start(self, t: float, state) -> None:
        for log in self.logs:
            log.start(t, state)

    def resume(self, t: float) -> None:
        for log in self.logs:
            log.resume(t)

    def after_step(self, t: float, state) -> None:
        for log in self.logs:
            log.after_step(t, state)

    def close(self) -> None:
        for log in self.logs:
            log.close()


def next_time(t: float, every: float | None, start: float = 0.0) -> float:
    """The first multiple of ``every`` after t (and not before ``start - every``): when the next
    snapshot or probe sample is due (inf: never)."""
    if every is None:
        return math.inf
    t = max(t, start - every)
    return (math.floor(t / every * (1 + 1e-12)) + 1) * every


class OutputSchedule:
    """When a run writes: a snapshot every ``output.every`` seconds of simulated time (or every
    ``output.every_steps`` steps) from ``output.start`` on, and a checkpoint every
    ``output.checkpoint_every`` steps."""

    def __init__(self, output: dict, t: float):
        self.out = output
        self.next_time = self._after(t)

    def _after(self, t: float) -> float:
        return next_time(t, self.out["every"], self.out["start"])  # the first one at (or just after) start

    def due(self, step: int, t: float) -> tuple[bool, bool]:
        """(write a snapshot, write a checkpoint) after the step that ended at ``t``."""
        out, snapshot = self.out, False
        if out["every_steps"] is not None:
            snapshot = step % out["every_steps"] == 0 and t >= out["start"] * (1 - 1e-12)
        elif out["every"] is not None and t >= self.next_time * (1 - 1e-12):
            snapshot = True
            self.next_time = self._after(t)
        return snapshot, bool(out["checkpoint_every"] and step % out["checkpoint_every"] == 0)


def output_fields(case: dict, scheme) -> list[str]:
    """The fields a run writes into its snapshots (``output.fields``, or the scene's default);
    the ids and positions always."""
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
    return list(dict.fromkeys(["id", "x"] + out))  # every snapshot can be read, placed and plotted


def read_checkpoint(path, comm, conserved: list[str], case: dict) -> tuple[dict, dict, dict]:
    """This rank's balanced slab of a checkpoint's conserved fields, its attributes and the
    run's fluid and wall counts (collective); a snapshot, a checkpoint of another case or one
    lacking a field is refused."""
    try:
        snap = read_snapshot(path, comm=comm)
    except SnapshotError as exc:
        raise CaseError(f"--restart: {exc}") from None
    if not snap.attrs.get("checkpoint"):
        raise CaseError(f"--restart: {path} is a snapshot, not a checkpoint (use checkpoint_*.h5)")
    check_restart_compatible(validate(parse_yaml(snap.attrs["case"], str(path))), case)
    by_dataset = {FIELDS[f].dataset: f for f in conserved}
    rows = {by_dataset[k]: v for k, v in snap.fields.items() if k in by_dataset}
    missing = set(conserved) - set(rows)
    if "x_searched" in missing and "x" in rows:  # from before kept neighbour lists: searched afresh
        rows["x_searched"] = rows["x"].copy()
        missing.discard("x_searched")
    if missing:
        raise CaseError(f"--restart: {path} lacks {', '.join(FIELDS[f].dataset for f in sorted(missing))}")
    # a clamp's rows count with their solid
    kinds = np.where(rows["kind"] == CLAMPED, SOLID, rows["kind"])
    mine = np.array([int((kinds == k).sum()) for k in COUNTED])
    every = comm.allreduce(mine) if comm.size > 1 else mine
    return rows, snap.attrs, {name: int(c) for name, c in zip(COUNTED.values(), every)}
