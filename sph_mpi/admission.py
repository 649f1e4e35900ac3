"""Memory admission: a run that cannot fit is refused before anything is built.

A resolution mistyped by a factor of ten would otherwise end minutes into the set-up in the
kernel's OOM killer, without a word. The bound is a floor of what a run holds per particle,
set against what the node, or the batch job's control group, has available.
"""

from __future__ import annotations

import ctypes
from pathlib import Path

from mpi4py import MPI

from .errors import CaseError


def return_freed_heap() -> None:
    """Give the heap that set-up freed back to the system (glibc's malloc_trim; elsewhere nothing).

    Building the particles frees many temporaries the size of the state; glibc keeps that heap
    mapped, and a rank would otherwise carry a fifth more resident memory for the whole run.
    """
    try:
        ctypes.CDLL(None).malloc_trim(0)
    except (OSError, AttributeError):
        pass


def available_memory() -> int | None:
    """Bytes this process may still take (Linux): the node's MemAvailable, or less where its
    control group has a limit (a batch job's --mem); None where neither can be read."""
    found = []
    try:
        with open("/proc/meminfo") as f:
            found += [int(line.split()[1]) * 1024 for line in f if line.startswith("MemAvailable:")]
    except (OSError, ValueError, IndexError):
        pass
    headroom = _cgroup_headroom()
    if headroom is not None:
        found.append(headroom)
    return min(found) if found else None


def _cgroup_headroom() -> int | None:
    """limit - usage of this process's memory control group (v2 or v1), None without a limit."""
    root = Path("/sys/fs/cgroup")
    try:
        lines = Path("/proc/self/cgroup").read_text().splitlines()
    except OSError:
        return None
    for line in lines:
        if line.count(":") < 2:
            continue
        _, controllers, path = line.split(":", 2)
        if controllers == "":  # v2: one hierarchy
            files, bases = ("memory.max", "memory.current"), (root / path.lstrip("/"), root)
        elif "memory" in controllers.split(","):
            files, bases = ("memory.limit_in_bytes", "memory.usage_in_bytes"), (
                root / "memory" / path.lstrip("/"), root / "memory")
        else:
            continue
        for base in bases:  # inside a container its own group is mounted as the root
            try:
                limit, usage = ((base / f).read_text().strip() for f in files)
                if limit == "max" or int(limit) >= 1 << 60:
                    break  # no limit here
                return max(int(limit) - int(usage), 0)
            except (OSError, ValueError):
                continue
    return None


# A lower bound of what a run holds per particle, in multiples of the state's row: the state,
# the watchdog's copy, the cell grid and the neighbour list (measured: 3.0-3.4 in 2D, 2.9-3.3 in
# 3D, held to peak, benchmarks/results/memory*.md).
MEMORY_ROWS_AT_LEAST = 2.0


def check_memory(comm, rows: int, row_bytes: int, resolution) -> None:
    """Refuse, before anything is built, a run that cannot fit in memory (collective).

    A resolution mistyped by a factor of ten would otherwise end minutes into the set-up in
    the kernel's OOM killer, without a word. The bound is a floor (the state's row times
    MEMORY_ROWS_AT_LEAST), so a run it refuses could never have fitted.
    """
    per_rank = -(-rows // comm.size)
    if comm.size > 1:
        node = comm.Split_type(MPI.COMM_TYPE_SHARED)
        here = node.size
        node.Free()
    else:
        here = 1
    need = per_rank * here * MEMORY_ROWS_AT_LEAST * row_bytes
    avail = available_memory()
    mine = (need / avail if avail else 0.0, need, avail or 0, here)
    worst = max(comm.allgather(mine)) if comm.size > 1 else mine
    if worst[0] > 1.0:
        _, need, avail, here = worst
        gib = 1024.0**3
        raise CaseError(f"resolution {resolution} gives {rows:.3g} particles: at least "
                        f"{need / gib:.3g} GiB on a node running {here} of {comm.size} rank(s), which has "
                        f"{avail / gib:.3g} GiB available; use more nodes or a lower resolution")
