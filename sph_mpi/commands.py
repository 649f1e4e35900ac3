"""The command line's shared parts: the argument parser and the subcommand registry.

A subcommand (``sph-mpi plot``, ``study``, ``stability``) registers its entry point here with
:func:`subcommand`; :mod:`sph_mpi.cli` imports those modules and dispatches on the first word.
Nothing here imports the CLI, so a subcommand never does either (no import circle).
"""

from __future__ import annotations

import argparse
import sys

from .errors import EXIT_CASE

SUBCOMMANDS: dict = {}  # name -> main(argv) -> exit status


def subcommand(name: str):
    """Register ``main(argv) -> int`` as ``sph-mpi NAME``."""
    def register(main):
        SUBCOMMANDS[name] = main
        return main
    return register


class Parser(argparse.ArgumentParser):
    """argparse with a one-line error and exit status 2."""

    def error(self, message):
        print(f"sph-mpi: error: {message} (see sph-mpi --help)", file=sys.stderr)
        sys.exit(EXIT_CASE)
