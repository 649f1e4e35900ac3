"""Numba's compilation, made visible: a first run on a machine compiles every kernel it uses.

numba signals ``numba:compile`` only when it must compile (a kernel missing from its on-disk
cache), so a listener on that event knows the difference between a first run, which sits
compiling for about a minute, and a later one, which loads the kernels in a second.
:func:`announce` makes rank 0 say so once, with the cache's location, and :func:`seconds` gives
the time spent compiling (``compile_seconds`` in summary.json).
"""

from __future__ import annotations

import os
import time

from numba.core import event

# measured here (2 cores): 45-60 s for the first WCSPH run of a dimension, 30-40 s for the gas
FIRST_RUN = "about a minute on 2 cores"


class _Compiling(event.Listener):
    def __init__(self):
        self.depth = 0
        self.started = 0.0
        self.total = 0.0
        self.say = None  # what announces the first compilation (rank 0's logger), or nothing

    def on_start(self, ev):
        if self.depth == 0:
            self.started = time.perf_counter()
            if self.say is not None:
                self.say(f"compiling the numba kernels for this machine ({FIRST_RUN}, once: they are kept "
                         f"in {cache_location()} for later runs)")
                self.say = None
        self.depth += 1

    def on_end(self, ev):
        self.depth -= 1
        if self.depth == 0:
            self.total += time.perf_counter() - self.started


_LISTENER = _Compiling()
event.register("numba:compile", _LISTENER)


def announce(say) -> None:
    """Call ``say(message)`` at the next compilation numba starts (once)."""
    _LISTENER.say = say


def seconds() -> float:
    """Seconds this process has spent compiling kernels."""
    return _LISTENER.total


def cache_location() -> str:
    where = os.environ.get("NUMBA_CACHE_DIR")
    return where if where else "numba's __pycache__ folders beside the sph_mpi sources"
