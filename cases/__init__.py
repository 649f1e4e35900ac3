"""The bundled cases (YAML), reachable by name: ``sph-mpi dam_break_2d``."""

from pathlib import Path

CASES_DIR = Path(__file__).resolve().parent


def bundled_cases() -> dict[str, Path]:
    """Name -> path of every bundled case."""
    return {p.stem: p for p in sorted(CASES_DIR.glob("*.yaml"))}
