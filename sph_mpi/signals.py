"""A batch system's stop signals, handled in one place for the command line and the run loop.

SIGTERM, SIGUSR1 (Slurm's --signal) and SIGINT only set a flag: the ranks agree on it in the
next step's Allreduce and stop together after that step, each writing its part of a checkpoint.
Acting on a signal where it lands would strand the ranks it has not reached yet.
"""

from __future__ import annotations

import signal

STOP_SIGNALS = (signal.SIGTERM, signal.SIGUSR1, signal.SIGINT)


def catch(handler) -> dict:
    """Route every stop signal to ``handler(signum, frame)``; returns the handlers it replaced."""
    return {sig: signal.signal(sig, handler) for sig in STOP_SIGNALS}


def restore(previous: dict) -> None:
    for sig, handler in previous.items():
        signal.signal(sig, handler)


def ignore() -> None:
    """After the last checkpoint: a copy of the signal still on its way has nothing left to stop
    (and Python's own exit would restore the fatal default)."""
    for sig in STOP_SIGNALS:
        signal.signal(sig, signal.SIG_IGN)


def name(signum: int) -> str:
    return signal.Signals(signum).name
