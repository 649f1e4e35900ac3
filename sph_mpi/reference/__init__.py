"""Exact solutions and published experimental data the bundled cases are validated against.

Each reference type (a case's ``reference.type``) has a metric: a function of the resolved
case and its output folder that returns named errors (``error_*``), read from the snapshots
the run wrote. They serve the validation tests and ``sph-mpi study`` alike.
"""

from __future__ import annotations

from .metrics import METRICS, evaluate

__all__ = ["METRICS", "evaluate"]
