"""Compile a hot kernel once per dimension, so that ``dim`` is a constant inside it.

A pair loop written for any ``dim`` branches on it for every component of every pair; with
``dim`` fixed at compile time those branches fold away (about 15 % of a pair loop here).
``by_dimension(body, wrapper_for)`` returns a function with the body's own signature that
calls the variant for the ``dim`` it is given; each variant is compiled (and cached, numba
keys closures on their constants) the first time a run of that dimension calls it.
"""

from __future__ import annotations

import inspect
from functools import wraps

import numpy as np


def by_dimension(body, make_variant, dim_position: int, flag=None, name: str | None = None, doc: str | None = None,
                 params: str | None = None):
    """``make_variant(dim)`` builds the jitted wrapper that calls ``body`` with that constant dim;
    the returned dispatcher takes ``body``'s arguments, ``dim`` at ``dim_position``. ``body`` None:
    the variants hold the whole kernel, and ``name``, ``doc`` and ``params`` (its arguments'
    names, ``dim`` among them) describe it.

    ``flag(args)``, when given, is more constants: a bool, ``make_variant(dim, flag)``, or a tuple
    of bools, ``make_variant(dim, *flags)``. A kernel with a rarely used path (several materials,
    a multiphase pressure term) is then compiled without it for the common case, instead of
    testing for it at every pair."""
    variants = {}

    names: list[str] = []  # the parameters, in order: read once (a signature per call costs 17 us)

    def dispatch(*args, **named):
        if named:  # by name, as the stages call: a missing, unknown or repeated name is a TypeError
            if not names:
                names.extend(inspect.signature(dispatch).parameters)
            rest = names[len(args):]
            if set(named) != set(rest) or len(named) != len(rest):
                missing, unknown = sorted(set(rest) - set(named)), sorted(set(named) - set(rest))
                raise TypeError(f"{dispatch.__name__}: missing {missing}, unknown or repeated {unknown}")
            args = args + tuple(named[a] for a in rest)
        dim = args[dim_position]
        if not isinstance(dim, (int, np.integer)) or dim not in (1, 2, 3):
            raise TypeError(f"{dispatch.__name__}: argument {dim_position} must be the dimension 1, 2 or 3, "
                            f"not {dim!r}")
        if flag is None:
            key = dim
        else:
            f = flag(args)
            key = (dim, *map(bool, f)) if isinstance(f, tuple) else (dim, bool(f))
        k = variants.get(key)
        if k is None:
            k = variants[key] = make_variant(dim) if flag is None else make_variant(*key)
        return k(*args[:dim_position], *args[dim_position + 1:])

    if body is not None:
        dispatch = wraps(body.py_func if hasattr(body, "py_func") else body)(dispatch)
    else:
        dispatch.__name__ = dispatch.__qualname__ = name
        dispatch.__doc__ = doc
        dispatch.__signature__ = inspect.Signature(
            [inspect.Parameter(a, inspect.Parameter.POSITIONAL_OR_KEYWORD) for a in params.split()])
    dispatch.variants = variants
    return dispatch
