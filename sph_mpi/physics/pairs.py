"""The walk over pairs, written once, and the small pieces every pair kernel shares.

The pair kernels of :mod:`sph_mpi.physics` walk the half neighbour list of
:class:`sph_mpi.neighbours.NeighbourList` in two phases over its slabs of canonical positions,
one slab per numba thread:

1. each slab adds its pairs' terms to the rows of the *next* slab (the only other slab its
   pairs reach);
2. each slab walks its own rows in canonical order, keeping a row's sum in registers and adding
   the pair terms to its later partners in the same slab.

Every row thus receives its terms in canonical order of the partner, on any number of ranks or
threads, so the results are bitwise identical; and a pair's distance, kernel value and shared
factors are computed once for both rows.

That walk exists once, as the template of :func:`pair_walk`: a kernel supplies its pair
function (the terms one pair adds to each of its rows) and where the terms go (:func:`scalar`,
:func:`columns`, :func:`vector`), and gets the walk as straight-line code, the same code a
hand-written loop would be (measured: ``benchmarks/against.py``). Every walk made is in
:data:`PAIR_WALKS`, which the row-order and slab test walks.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit, prange

from ..kernels import shape
from ..neighbours import later_split

__all__ = ["later_split", "separation", "shape_of_pair", "pair_walk", "scalar", "columns", "vector",
           "Slot", "PAIR_WALKS", "contracted"]


def contracted() -> set[str]:
    """LLVM's fast-math flags for the kernels around the walks where they pay: ``contract`` only,
    which fuses a multiply into the add that takes its product (a b + c rounded once, an FMA).

    It reorders nothing: every row still gets its terms in canonical order of the partner, and the
    copies of one pair function in the two phases hold the same multiply-add chains, so a pair's
    terms round alike on every path (the rank and thread tests check it). ``reassoc``, which would
    let the compiler regroup a row's sum, is never set. Measured (``benchmarks/pair_walk.py``,
    dam break at 45k particles, four runs): momentum 1.02-1.16x, continuity 0.99-1.12x;
    ``arcp``, ``nsz``, ``nnan`` and ``ninf`` beside it add nothing measurable. A new set each
    call: numba takes a set only."""
    return {"contract"}


@njit(inline="always")
def separation(x, i, j, dim):
    """r_ij = r_i - r_j as (d0, d1, d2) (zero beyond dim) and |r_ij|^2."""
    d0 = x[i, 0] - x[j, 0]
    r2 = d0 * d0
    d1 = 0.0
    d2 = 0.0
    if dim > 1:
        d1 = x[i, 1] - x[j, 1]
        r2 += d1 * d1
    if dim > 2:
        d2 = x[i, 2] - x[j, 2]
        r2 += d2 * d2
    return d0, d1, d2, r2


@njit(inline="always")
def shape_of_pair(x, i, j, code, dim, inv_h):
    """f(|r_i - r_j| / h): the kernel's shape at a pair's distance (W_ij = sigma_d h^-d f)."""
    r2 = separation(x, i, j, dim)[3]
    return shape(code, dim, np.sqrt(r2) * inv_h)


# ---------------------------------------------------------------------------- the walk, written once
class Slot(NamedTuple):
    """Where one value of a pair function's terms goes: ``array[row]`` (``column`` None) or
    ``array[row, column]``, combined into the row's sum by ``+`` or by ``max``; a vector's
    ``component`` not below the dimension is left out."""

    array: str
    column: int | None = None
    combine: str = "sum"
    component: int = 0


def scalar(name: str, combine: str = "sum") -> tuple[Slot, ...]:
    """One value into a 1-D array."""
    return (Slot(name, None, combine),)


def columns(name: str, *cols: int) -> tuple[Slot, ...]:
    """Values into the given columns of a 2-D array."""
    return tuple(Slot(name, c) for c in cols)


def vector(name: str, offset: int = 0) -> tuple[Slot, ...]:
    """Three values, (x, y, z), into columns offset.. of a 2-D array; those beyond the dimension
    are dropped (the pair function computes zeros there, which the compiler removes)."""
    return tuple(Slot(name, offset + c, "sum", c) for c in range(3))


PAIR_WALKS: dict[str, dict] = {}  # every walk made, by name: what the row-order and slab test walks


def _inputs(f, skip: int) -> list[str]:
    import inspect

    return list(inspect.signature(getattr(f, "py_func", f)).parameters)[skip:]


def pair_walk(name: str, slots: tuple, pair=None, term=None, receives=None, gives=None):
    """The two-phase walk of the module docstring for one pair kernel: a numba function
    ``walk(half, <the slots' arrays>, <the pair function's inputs>)``, to be called by keyword
    (a misnamed or missing input is a typing error, not a silent swap).

    The kernel supplies its pair function only, in one of two forms:

    - ``pair(i, j, <inputs>)``: the terms of row i, then those of row j, one flat tuple of
      2 len(slots) floats, for the work both rows share (distance, kernel, common factors);
    - ``term(row, partner, <inputs>)``: one row's terms from one partner (len(slots) floats),
      where the two rows share nothing.

    ``receives(row, <inputs>)`` says whether a row takes terms (default: every row), ``gives(row,
    <inputs>)`` whether its pairs give terms to partners (default: every row); a pair is
    evaluated only where some row takes its terms. Each slot's array holds a row's starting
    value on entry and its sum on return. The walk takes ``dim`` and tests it for a vector's
    y and z: inlined where ``dim`` is a constant (a ``by_dimension`` variant), those tests fold
    away. The source, generated from the one template here, is ``walk.source``; the walk is
    registered in :data:`PAIR_WALKS`.
    """
    if (pair is None) == (term is None):
        raise TypeError(f"{name}: give a pair function or a term function, not both")
    fn = pair if pair is not None else term
    inputs = _inputs(fn, 2)
    for pred in (receives, gives):
        if pred is not None:
            inputs += [a for a in _inputs(pred, 1) if a not in inputs]
    arrays = list(dict.fromkeys(s.array for s in slots))
    live = list(enumerate(slots))
    width = len(slots)

    def call(f, fname, first):
        return f"{fname}({', '.join(first + _inputs(f, len(first)))})"

    def add(row, src, offset, ind):
        """The terms src[offset + k] into the row's slots."""
        out = []
        for k, s in live:
            target = f"{s.array}[{row}]" if s.column is None else f"{s.array}[{row}, {s.column}]"
            value = f"{src}[{offset + k}]"
            body = [f"if {target} < {value}:", f"    {target} = {value}"] if s.combine == "max" \
                else [f"{target} += {value}"]
            if s.component > 0:
                body = [f"if dim > {s.component}:"] + ["    " + b for b in body]
            out += [ind + b for b in body]
        return out

    def register_sums(ind):  # the row's running sums, in registers: s0 = array[i, c], ...
        out = []
        for k, s in live:
            target = f"{s.array}[i]" if s.column is None else f"{s.array}[i, {s.column}]"
            if s.component > 0:
                out.append(ind + f"s{k} = {target} if dim > {s.component} else 0.0")
            else:
                out.append(ind + f"s{k} = {target}")
        return out

    def into_sums(src, offset, ind):
        out = []
        for k, s in live:
            v = f"{src}[{offset + k}]"
            out += [ind + f"s{k} = max(s{k}, {v})" if s.combine == "max" else ind + f"s{k} += {v}"]
        return out

    def store_sums(ind):
        out = []
        for k, s in live:
            target = f"{s.array}[i]" if s.column is None else f"{s.array}[i, {s.column}]"
            line = f"{target} = s{k}"
            out += [ind + f"if dim > {s.component}:", ind + "    " + line] if s.component > 0 else [ind + line]
        return out

    both = call(pair, "pair", ["i", "j"]) if pair is not None else None
    one = (lambda r, p: call(term, "term", [r, p])) if term is not None else None
    rec = (lambda r: call(receives, "receives", [r])) if receives is not None else None
    giv = (lambda r: call(gives, "gives", [r])) if gives is not None else None

    def j_terms(ind):  # the j row's terms of pair (i, j), into j
        if both is not None:
            return [ind + f"T = {both}"] + add("j", "T", width, ind)
        return [ind + f"T = {one('j', 'i')}"] + add("j", "T", 0, ind)

    L = [f"def walk(half, {', '.join(dict.fromkeys(arrays + inputs))}):",
         "    order, pos, bounds, start, nbr = half",
         "    for t in prange(bounds.shape[0] - 1):  # phase 1: into the next slab",
         "        b = bounds[t + 1]",
         "        for q in range(bounds[t], b):",
         "            i = order[q]"]
    if giv:
        L += [f"            if not {giv('i')}:", "                continue"]
    L += ["            for k in range(later_split(start, nbr, pos, q, b), start[q + 1]):",
          "                j = nbr[k]"]
    if rec:
        L += [f"                if {rec('j')}:"] + j_terms(" " * 20)
    else:
        L += j_terms(" " * 16)
    L += ["    for t in prange(bounds.shape[0] - 1):  # phase 2: the slab's own rows",
          "        b = bounds[t + 1]",
          "        for q in range(bounds[t], b):",
          "            i = order[q]",
          "            split = later_split(start, nbr, pos, q, b)"]
    ind = " " * 12
    if rec:
        L += [ind + f"if {rec('i')}:"]
        ind += "    "
    L += register_sums(ind)
    L += [ind + "for k in range(start[q], start[q + 1]):", ind + "    j = nbr[k]"]
    inner = ind + "    "
    if not rec and not giv:  # every row takes from every partner: the plain walk
        if both is not None:
            L += [inner + f"T = {both}"] + into_sums("T", 0, inner)
            L += [inner + "if k < split:  # a partner in the next slab got its terms in phase 1"]
            L += add("j", "T", width, inner + "    ")
        else:
            L += [inner + f"T = {one('i', 'j')}"] + into_sums("T", 0, inner)
            L += [inner + "if k < split:"] + [inner + f"    U = {one('j', 'i')}"] + add("j", "U", 0, inner + "    ")
    else:
        takes = giv("j") if giv else "True"
        gives_j = f"k < split and {giv('i') if giv else 'True'} and {rec('j') if rec else 'True'}"
        L += [inner + f"from_j = {takes}", inner + f"to_j = {gives_j}"]
        if both is not None:
            L += [inner + "if from_j or to_j:", inner + f"    T = {both}",
                  inner + "    if from_j:"] + into_sums("T", 0, inner + "        ")
            L += [inner + "    if to_j:"] + add("j", "T", width, inner + "        ")
        else:
            L += [inner + "if from_j:", inner + f"    T = {one('i', 'j')}"] + into_sums("T", 0, inner + "    ")
            L += [inner + "if to_j:", inner + f"    U = {one('j', 'i')}"] + add("j", "U", 0, inner + "    ")
    L += store_sums(ind)
    if rec:  # a row that takes nothing still gives to its later partners in this slab
        L += ["            elif " + (giv("i") if giv else "True") + ":",
              "                for k in range(start[q], split):",
              "                    j = nbr[k]",
              f"                    if {rec('j')}:"] + j_terms(" " * 24)
    source = "\n".join(L) + "\n"
    ns = {"prange": prange, "later_split": later_split, "max": max, "pair": pair, "term": term,
          "receives": receives, "gives": gives}
    exec(compile(source, f"<pair walk {name}>", "exec"), ns)  # noqa: S102 - our own template
    walk = njit(inline="always")(ns["walk"])
    walk.source = source
    PAIR_WALKS[name] = {"walk": walk, "slots": slots, "inputs": inputs, "arrays": arrays}
    return walk
