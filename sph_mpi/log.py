"""Rank-aware logging.

Rank 0 logs at the chosen level (progress, summaries); every other rank logs warnings and
errors only, prefixed with its rank, so an N-rank run prints one progress stream and still
shows a problem that only one rank sees.
"""

from __future__ import annotations

import logging
import sys

class _RankFormatter(logging.Formatter):
    def __init__(self, rank: int, size: int):
        super().__init__()
        self.prefix = "" if size == 1 else f"[rank {rank}] "

    def format(self, record: logging.LogRecord) -> str:
        msg = record.getMessage()
        if record.levelno >= logging.WARNING:
            return f"sph-mpi: {self.prefix}{record.levelname.lower()}: {msg}"
        return msg


def setup_logging(rank: int = 0, size: int = 1, level: int = logging.INFO) -> None:
    """Route the ``sph_mpi`` loggers to stderr (warnings) and stdout (rank 0's progress)."""
    root = logging.getLogger("sph_mpi")
    for h in list(root.handlers):
        root.removeHandler(h)
    fmt = _RankFormatter(rank, size)
    err = logging.StreamHandler(sys.stderr)
    err.setLevel(logging.WARNING)
    err.setFormatter(fmt)
    root.addHandler(err)
    if rank == 0:
        out = logging.StreamHandler(sys.stdout)
        out.setLevel(level)
        out.addFilter(lambda r: r.levelno < logging.WARNING)
        out.setFormatter(fmt)
        root.addHandler(out)
    root.setLevel(level if rank == 0 else logging.WARNING)
    root.propagate = False


def get_logger(name: str) -> logging.Logger:
    return logging.getLogger(name if name.startswith("sph_mpi") else f"sph_mpi.{name}")
