"""The vocabulary of the case schema: a value (``Spec``), a mapping of them (``Section``), a mapping
of names the case chooses (``Named``), a list of builders chosen by type (``Builders``) and the
common checks. :mod:`sph_mpi.case_schema` and :mod:`sph_mpi.case_schema_gas` are written in it.
"""

from __future__ import annotations

REQUIRED = object()


class Spec:
    """One value: its kind, default, allowed values and a check."""

    def __init__(self, kind: str, default=REQUIRED, doc: str = "", choices=None, check=None,
                 length: str | int | None = None, nullable: bool = False):
        self.kind, self.default, self.doc = kind, default, doc
        self.choices, self.check, self.length, self.nullable = choices, check, length, nullable


class Section:
    """A mapping of keys to Specs or Sections. ``optional``: absent means the feature is off."""

    def __init__(self, keys: dict, doc: str = "", optional: bool = False):
        self.keys, self.doc, self.optional = keys, doc, optional


class Named:
    """A mapping of names the case chooses to Sections of one shape (``materials:``)."""

    def __init__(self, section: Section, doc: str = ""):
        self.section, self.doc = section, doc


class Builders:
    """A list of initial-condition builders, each a Section chosen by its ``type`` key."""

    def __init__(self, types: dict[str, Section]):
        self.types = types


def positive(v):
    return None if v > 0 else "must be > 0"


def non_negative(v):
    return None if v >= 0 else "must be >= 0"


def fraction(v):
    return None if 0 < v <= 1 else "must be in (0, 1]"


def at_least(lo):
    return lambda v: None if v >= lo else f"must be >= {lo}"


def _positive_vector(v):
    return None if all(c > 0 for c in v) else "every component must be > 0"
