"""Case files: YAML, read with a safe loader, validated against a schema before anything runs.

A case has these sections (SI units throughout; lengths in m, densities in kg/m^d):

    name, description, dim        identity and dimension (1, 2, 3)
    length, resolution            dx = length / resolution: particles across the characteristic
                                  length (the column width of a dam break, the box side of a
                                  Taylor-Green vortex, the channel width, the water depth)
    domain                        lo, hi, periodic: the global box
    particles                     a list of named initial-condition builders (sph_mpi.builders)
    physics                       kernel, density, eos, viscosity, gravity, walls, remedies
    time                          end, cfl, dt (fixed step) or adaptive
    output                        every (time) or every_steps, fields, checkpoints
    parallel                      load-balance threshold and weights
    reference                     what the case is validated against (sph_mpi.reference)

Every error names its key path and, for an unknown key, the closest valid one:
``case error: physics.viscosity.alpah: unknown key (did you mean 'alpha'?)``.
Optional sections switch stages on by their presence (``physics.delta_sph``, ...): a case that
does not name one does not build, compile or run it; ``--set physics.delta_sph=null`` switches
one off.
"""

from __future__ import annotations

import copy
import difflib
import math
import re
from pathlib import Path
from typing import Any

import yaml

from .errors import CaseError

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


VELOCITY = Spec("vector", None, "uniform initial velocity (m/s); default at rest", length="dim", nullable=True)

BUILDERS = {
    "fluid_block": Section({
        "type": Spec("str"),
        "lo": Spec("vector", doc="lower corner of the block (m)", length="dim"),
        "hi": Spec("vector", doc="upper corner of the block (m)", length="dim"),
        "velocity": VELOCITY,
        "hydrostatic": Spec("bool", False, "start in hydrostatic equilibrium with gravity: "
                            "p = rho0 |g| (depth below the block's top), density from the EOS"),
        "surface_wave": Section({
            "amplitude": Spec("float", doc="A: the top face is at hi + A cos(k (x - lo)) (m)"),
            "wavenumber": Spec("float", doc="k (rad/m); pi / (tank length) is the first sloshing mode",
                               check=positive),
        }, "a displaced free surface (the block's top along the last axis), at rest", optional=True),
    }, "a lattice of fluid particles filling a box, spacing dx"),
    "walls": Section({
        "type": Spec("str"),
        "lo": Spec("vector", doc="inner lower corner of the container (m)", length="dim"),
        "hi": Spec("vector", doc="inner upper corner of the container (m)", length="dim"),
        "sides": Spec("strs", None, "which faces carry a wall: x-, x+, y-, y+, z-, z+ (default all)",
                      nullable=True),
        "layers": Spec("int", None, "dummy-particle layers (default: enough to fill the kernel support)",
                       check=at_least(1), nullable=True),
        "velocity": Spec("vector", None, "velocity of the wall (m/s), which slides along itself: the particles "
                         "stay put (a plate in a periodic direction); default at rest", length="dim", nullable=True),
        "moving_sides": Spec("strs", None, "the sides that move with that velocity (default: all)", nullable=True),
    }, "dummy wall particles outside the faces of a box"),
    "shock_tube": Section({
        "type": Spec("str"),
        "lo": Spec("vector", doc="lower corner of the tube (m)", length="dim"),
        "hi": Spec("vector", doc="upper corner of the tube (m)", length="dim"),
        "x0": Spec("float", doc="position of the initial discontinuity along x (m)"),
        "left": Section({"rho": Spec("float", check=positive), "p": Spec("float", check=positive),
                         "v": Spec("float", 0.0)}),
        "right": Section({"rho": Spec("float", check=positive), "p": Spec("float", check=positive),
                          "v": Spec("float", 0.0)}),
    }, "two uniform gas states with equal-mass particles (the left state sets the spacing dx)"),
    "sedov": Section({
        "type": Spec("str"),
        "rho0": Spec("float", 1.0, "ambient density", check=positive),
        "energy": Spec("float", 1.0, "blast energy E (J, per unit length^(3-d))", check=positive),
        "p_ambient": Spec("float", 1e-6, "ambient pressure", check=positive),
        "radius": Spec("float", 2.0, "injection radius in particle spacings", check=positive),
        "centre": Spec("vector", None, "blast centre (default: the domain's centre)", length="dim", nullable=True),
    }, "a point explosion in uniform gas filling the domain (Sedov-Taylor)"),
    "noh": Section({
        "type": Spec("str"),
        "rho0": Spec("float", 1.0, "density of the inflowing gas", check=positive),
        "speed": Spec("float", 1.0, "inflow speed towards the centre (m/s)", check=positive),
        "p_ambient": Spec("float", 1e-6, "pressure of the cold inflow", check=positive),
        "centre": Spec("vector", None, "implosion centre (default: the domain's centre)", length="dim",
                       nullable=True),
    }, "uniform cold gas streaming radially inwards everywhere (Noh 1987)"),
    "taylor_green": Section({
        "type": Spec("str"),
        "velocity": Spec("float", 1.0, "U, the vortex's peak initial speed (m/s)", check=positive),
        "perturbation": Spec("float", 0.0, "random displacement of the lattice, in units of dx",
                             check=non_negative),
        "seed": Spec("int", 1, "seed of that displacement"),
    }, "the 2D Taylor-Green vortex u = -U cos(2 pi x) sin(2 pi y), v = U sin(2 pi x) cos(2 pi y) "
       "filling the periodic unit domain"),
}

PHYSICS = Section({
    "scheme": Spec("str", "wcsph", "wcsph: weakly compressible liquid; gas: compressible ideal gas with "
                   "an energy equation and adaptive smoothing lengths", choices=["wcsph", "gas"]),
    "kernel": Spec("str", "wendland_c2", "smoothing kernel",
                   choices=["cubic_spline", "quintic_spline", "wendland_c2", "wendland_c4"]),
    "h_factor": Spec("float", 1.3, "h = h_factor dx", check=positive),
    "density": Spec("str", "continuity", "summation (rho = sum m W) or continuity (d rho/dt)",
                    choices=["summation", "continuity"]),
    "eos": Section({
        "type": Spec("str", "tait", "linear: p = c0^2 (rho - rho0); tait: p = B((rho/rho0)^gamma - 1)",
                     choices=["linear", "tait"]),
        "rho0": Spec("float", 1000.0, "reference density (kg/m^d)", check=positive),
        "c0": Spec("float", None, "artificial sound speed (m/s): ~10x the largest flow speed (wcsph)",
                   check=positive, nullable=True),
        "gamma": Spec("float", 7.0, "Tait exponent", check=positive),
        "background_pressure": Spec("float", 0.0, "added to every pressure (Pa)"),
    }),
    "viscosity": Section({
        "alpha": Spec("float", 0.0, "Monaghan artificial viscosity alpha", check=non_negative),
        "beta": Spec("float", 0.0, "Monaghan artificial viscosity beta", check=non_negative),
        "nu": Spec("float", 0.0, "kinematic viscosity (m^2/s), Morris et al. (1997) laminar term",
                   check=non_negative),
    }),
    "gravity": Spec("vector", None, "uniform body acceleration (m/s^2): gravity or a driving force",
                    length="dim", nullable=True),
    "walls": Section({
        "slip": Spec("str", "no_slip", "no_slip or free_slip (Adami, Hu & Adams 2012)",
                     choices=["no_slip", "free_slip"]),
    }),
    "delta_sph": Section({
        "delta": Spec("float", 0.1, "density diffusion coefficient", check=positive),
        "hydrostatic_correction": Spec("bool", True, "Fourtakas et al. (2019) correction under gravity"),
    }, "delta-SPH density diffusion (Molteni & Colagrossi 2009); needs density: continuity",
        optional=True),
    "gas": Section({
        "gamma": Spec("float", 5.0 / 3.0, "adiabatic index of the ideal gas", check=positive),
        "eta": Spec("float", 1.2, "h = eta (m / rho)^(1/d)", check=positive),
        "alpha": Spec("float", 1.0, "artificial viscosity coefficient", check=non_negative),
        "switch": Spec("str", "balsara", "viscosity switch: balsara (1995) or none", choices=["balsara", "none"]),
        "conductivity": Spec("float", 1.0, "artificial conductivity alpha_u (Price 2008)", check=non_negative),
        "h_max_factor": Spec("float", 10.0, "no h grows beyond this many times the largest initial h",
                             check=at_least(1.0)),
    }, "compressible SPH for an ideal gas (physics.scheme: gas)", optional=True),
    "shifting": Section({
        "coefficient": Spec("float", 2.0, "A in D = A h |v| dt (Skillen et al. 2013)", check=positive),
        "anti_clumping": Spec("float", 0.2, "R of the anti-clumping term R (W / W(dx))^4 (Lind 2012)",
                              check=non_negative),
        "surface_threshold": Spec("float", 0.75, "a particle whose div r is below this fraction of d is "
                                  "at a free surface and is shifted only along it", check=fraction),
    }, "particle shifting (Lind et al. 2012), free-surface aware", optional=True),
    "transport_velocity": Section({
        "background_pressure": Spec("float", doc="p_b of the transport velocity (Pa); Adami 2013 use "
                                    "rho0 c0^2", check=positive),
        "subtract_average_pressure": Spec("bool", False, "subtract each particle's neighbour-average "
                                          "pressure in the pressure force (Basa, Quinlan & Lastiwka 2009)"),
    }, "transport-velocity formulation (Adami, Hu & Adams 2013). With density: summation the "
       "pressure follows the number density (their scheme); with density: continuity it follows an "
       "integrated density, so it can start from a given pressure field (as EDAC does), while the "
       "volumes still come from the number density", optional=True),
}, "the physics of the scheme")

TIME = Section({
    "end": Spec("float", doc="end time (s)", check=positive),
    "cfl": Spec("float", 0.25, "C in dt = C h / (c0 + |v|max)", check=fraction),
    "dt": Spec("float", None, "fixed time step (s); default adaptive", check=positive, nullable=True),
})

OUTPUT = Section({
    "every": Spec("float", None, "snapshot interval in simulated time (s)", check=positive, nullable=True),
    "every_steps": Spec("int", None, "snapshot interval in steps", check=at_least(1), nullable=True),
    "fields": Spec("strs", None, "snapshot fields (default: every field the scene has)", nullable=True),
    "checkpoint_every": Spec("int", None, "also write a checkpoint every this many steps (a checkpoint is "
                             "always written when a run ends or is stopped)", check=at_least(1), nullable=True),
    "checkpoints_kept": Spec("int", 2, "keep this many of the newest checkpoints; older ones are deleted",
                             check=at_least(1)),
})

PARALLEL = Section({
    "rebalance_threshold": Spec("float", 1.1, "repartition when max/mean load exceeds this",
                                check=at_least(1.0)),
    "wall_weight": Spec("float", 0.3, "cost of a wall particle relative to a fluid particle",
                        check=non_negative),
})

WATCHDOG = Section({
    "density_bounds": Spec("floats", [0.5, 2.0], "allowed rho / rho0 of liquid particles (physics.scheme "
                           "wcsph; null: no bounds)",
                           length=2, nullable=True),
    "dt_floor": Spec("float", 1e-3, "stop when dt falls below this fraction of the first step's dt",
                     check=positive),
    "max_dt_ratio": Spec("float", 4.0, "stop when a fixed time.dt exceeds the stable limit this many times",
                         check=positive),
    "backup_every": Spec("int", 20, "keep a copy of the state every this many steps, to checkpoint the last "
                         "good one (null: no copy, ~80 bytes per particle less in 2D; then only periodic "
                         "checkpoints on disk are left)", check=at_least(1), nullable=True),
}, "the instability watchdog (sph_mpi.watchdog)")

REFERENCE = Section({
    "type": Spec("str", doc="the exact solution or experiment the case is compared with",
                 choices=["hydrostatic", "taylor_green", "martin_moyce", "poiseuille", "couette", "standing_wave",
                          "riemann", "sedov", "noh"]),
    "time": Spec("float", None, "compare at this time (default: the last snapshot)", check=positive, nullable=True),
    "window": Spec("floats", None, "the part of the domain along x compared (riemann: the tube between the "
                   "two discontinuities)", length=2, nullable=True),
}, optional=True)

CASE = Section({
    "name": Spec("str"),
    "description": Spec("str", ""),
    "dim": Spec("int", doc="1, 2 or 3", choices=[1, 2, 3]),
    "length": Spec("float", doc="characteristic length (m)", check=positive),
    "resolution": Spec("int", doc="particles across the characteristic length", check=at_least(2)),
    "domain": Section({
        "lo": Spec("vector", length="dim"),
        "hi": Spec("vector", length="dim"),
        "periodic": Spec("bools", None, "periodic axes (default none)", length="dim", nullable=True),
    }),
    "particles": Builders(BUILDERS),
    "physics": PHYSICS,
    "time": TIME,
    "output": OUTPUT,
    "parallel": PARALLEL,
    "watchdog": WATCHDOG,
    "reference": REFERENCE,
})


def _fail(path: str, msg: str):
    raise CaseError(f"{path}: {msg}" if path else msg)


def _unknown(path: str, key: str, valid):
    close = difflib.get_close_matches(str(key), list(valid), n=1, cutoff=0.5)
    hint = f" (did you mean '{close[0]}'?)" if close else f" (valid keys: {', '.join(valid)})"
    _fail(f"{path}.{key}" if path else str(key), f"unknown key{hint}")


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _check_value(spec: Spec, v, path: str, dim: int | None):
    if v is None:
        if spec.nullable:
            return None
        _fail(path, f"must be a {spec.kind}, not null")
    k = spec.kind
    if k == "float":
        if not _is_number(v) or not math.isfinite(v):
            _fail(path, f"must be a finite number, not {v!r}")
        v = float(v)
    elif k == "int":
        if isinstance(v, bool) or not (isinstance(v, int) or (isinstance(v, float) and v.is_integer())):
            _fail(path, f"must be an integer, not {v!r}")
        v = int(v)
    elif k == "bool":
        if not isinstance(v, bool):
            _fail(path, f"must be true or false, not {v!r}")
    elif k == "str":
        if not isinstance(v, str):
            _fail(path, f"must be a string, not {v!r}")
    elif k in ("vector", "floats", "bools", "strs"):
        if not isinstance(v, list):
            _fail(path, f"must be a list, not {v!r}")
        item = {"vector": "float", "floats": "float", "bools": "bool", "strs": "str"}[k]
        v = [_check_value(Spec(item), c, f"{path}[{i}]", dim) for i, c in enumerate(v)]
        want = dim if spec.length == "dim" else spec.length
        if want is not None and len(v) != want:
            _fail(path, f"must have {want} entries (one per dimension), not {len(v)}")
    else:  # pragma: no cover - a schema error, not a user error
        raise AssertionError(k)
    if spec.choices is not None and v not in spec.choices:
        close = difflib.get_close_matches(str(v), [str(c) for c in spec.choices], n=1, cutoff=0.5)
        hint = f" (did you mean '{close[0]}'?)" if close else ""
        _fail(path, f"{v!r} is not one of {', '.join(map(str, spec.choices))}{hint}")
    if spec.check is not None:
        msg = spec.check(v)
        if msg:
            _fail(path, f"{msg} (got {v!r})")
    return v


def _validate(schema, data, path: str, dim: int | None):
    if isinstance(schema, Spec):
        return _check_value(schema, data, path, dim)
    if isinstance(schema, Builders):
        if not isinstance(data, list) or not data:
            _fail(path, "must be a non-empty list of builders, each with a 'type'")
        out = []
        for i, item in enumerate(data):
            p = f"{path}[{i}]"
            if not isinstance(item, dict) or "type" not in item:
                _fail(p, f"must be a mapping with a 'type' ({', '.join(schema.types)})")
            t = item["type"]
            if t not in schema.types:
                close = difflib.get_close_matches(str(t), list(schema.types), n=1, cutoff=0.5)
                hint = f" (did you mean '{close[0]}'?)" if close else f" (known: {', '.join(schema.types)})"
                _fail(f"{p}.type", f"unknown builder {t!r}{hint}")
            out.append(_validate(schema.types[t], item, p, dim))
        return out
    # Section
    if data is None:
        data = {}
    if not isinstance(data, dict):
        _fail(path, f"must be a mapping, not {data!r}")
    for k in data:
        if k not in schema.keys:
            _unknown(path, k, schema.keys)
    out = {}
    for k, sub in schema.keys.items():
        p = f"{path}.{k}" if path else k
        if isinstance(sub, Section) and sub.optional:
            if data.get(k) is not None:  # absent or null: the feature is off
                out[k] = _validate(sub, data[k], p, dim)
            continue
        if isinstance(sub, Spec) and k not in data:
            if sub.default is REQUIRED:
                _fail(p, "is required")
            out[k] = copy.deepcopy(sub.default)
            continue
        out[k] = _validate(sub, data.get(k), p, dim)
        if k == "dim":
            dim = out[k]
    return out


def _cross_checks(c: dict) -> None:
    """Constraints between keys that the schema cannot express."""
    dim = c["dim"]
    lo, hi = c["domain"]["lo"], c["domain"]["hi"]
    for d in range(dim):
        if not hi[d] > lo[d]:
            _fail(f"domain.hi[{d}]", f"must be > domain.lo[{d}] ({hi[d]} <= {lo[d]})")
    if c["domain"]["periodic"] is None:
        c["domain"]["periodic"] = [False] * dim
    ph = c["physics"]
    if ph["gravity"] is None:
        ph["gravity"] = [0.0] * dim
    if ph["scheme"] == "gas":
        if "gas" not in ph:
            ph["gas"] = _validate(PHYSICS.keys["gas"], {}, "physics.gas", dim)
        for k in ("delta_sph", "transport_velocity", "shifting"):
            if k in ph:
                _fail(f"physics.{k}", "is a weakly compressible remedy; physics.scheme is gas")
        for i, b in enumerate(c["particles"]):
            if b["type"] not in ("shock_tube", "sedov", "noh"):
                _fail(f"particles[{i}].type", f"{b['type']} builds a liquid; physics.scheme gas takes shock_tube, "
                      "sedov or noh")
    else:
        if ph["eos"]["c0"] is None:
            _fail("physics.eos.c0", "is required (the artificial sound speed of the liquid, m/s)")
        for i, b in enumerate(c["particles"]):
            if b["type"] in ("shock_tube", "sedov", "noh"):
                _fail(f"particles[{i}].type", f"{b['type']} builds a gas: set physics.scheme: gas")
        if "gas" in ph:
            _fail("physics.gas", "applies to physics.scheme: gas")
    if "delta_sph" in ph and ph["density"] != "continuity":
        _fail("physics.delta_sph", "density diffusion needs physics.density: continuity")
    out = c["output"]
    if out["every"] is not None and out["every_steps"] is not None:
        _fail("output.every_steps", "give output.every (time) or output.every_steps, not both")
    kinds = {b["type"] for b in c["particles"]}
    for i, b in enumerate(c["particles"]):
        for key in ("lo", "hi"):
            if key in b:
                for d in range(dim):  # (a particle outside the domain would stop the run at step 0)
                    if not lo[d] <= b[key][d] <= hi[d]:
                        _fail(f"particles[{i}].{key}[{d}]", f"{b[key][d]} lies outside the "
                              f"{'periodic ' if c['domain']['periodic'][d] else ''}domain [{lo[d]}, {hi[d]}]")
        if "lo" in b and "hi" in b:
            for d in range(dim):
                if not b["hi"][d] > b["lo"][d]:
                    _fail(f"particles[{i}].hi[{d}]", f"must be > particles[{i}].lo[{d}]")
        if b["type"] == "walls" and b["sides"] is not None:
            valid = [f"{ax}{s}" for ax in "xyz"[:dim] for s in "-+"]
            for s in b["sides"]:
                if s not in valid:
                    _fail(f"particles[{i}].sides", f"{s!r} is not a side of a {dim}D box ({', '.join(valid)})")
        if b["type"] == "taylor_green":
            if dim != 2:
                _fail(f"particles[{i}].type", "taylor_green is a 2D vortex (dim: 2)")
            if not all(c["domain"]["periodic"]):
                _fail("domain.periodic", "the Taylor-Green vortex needs a fully periodic domain")
    if not kinds & {"fluid_block", "taylor_green", "shock_tube", "sedov", "noh"}:
        _fail("particles", "the case has no fluid (add a fluid_block or another fluid builder)")
    kappa = {"cubic_spline": 2.0, "quintic_spline": 3.0}.get(ph["kernel"], 2.0)
    h_factor = ph["gas"]["eta"] if ph["scheme"] == "gas" else ph["h_factor"]
    radius = kappa * h_factor * c["length"] / c["resolution"]
    for d in range(dim):
        if c["domain"]["periodic"][d] and hi[d] - lo[d] < 2.0 * radius:
            _fail("resolution", f"too coarse: the kernel support {radius:g} m is more than half the "
                  f"periodic length {hi[d] - lo[d]:g} m along axis {d}")
    if out["fields"] is not None:
        out["fields"] = list(dict.fromkeys(out["fields"]))


def validate(data: Any) -> dict:
    """A resolved case (defaults filled in) or a CaseError naming the first bad key."""
    if not isinstance(data, dict):
        raise CaseError("a case must be a YAML mapping of sections (name, dim, domain, particles, ...)")
    case = _validate(CASE, data, "", None)
    _cross_checks(case)
    return case


class _SafeLoader(yaml.SafeLoader):
    """yaml's safe loader (no object construction, no code); duplicate keys are errors."""


def _no_duplicates(loader, node, deep=False):
    seen = set()
    for k, _ in node.value:
        key = loader.construct_object(k, deep=deep)
        if key in seen:
            raise CaseError(f"duplicate key {key!r} (line {k.start_mark.line + 1})")
        seen.add(key)
    return loader.construct_mapping(node, deep)


_SafeLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _no_duplicates)
# YAML 1.1 reads 1e-4 (no dot) as a string; a case file means a number.
_SafeLoader.add_implicit_resolver("tag:yaml.org,2002:float", re.compile(
    r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"), list("-+0123456789"))


def parse_yaml(text: str, source: str = "case"):
    try:
        return yaml.load(text, Loader=_SafeLoader)  # noqa: S506 - a SafeLoader subclass
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise CaseError(f"{source}: not valid YAML{where}: {problem}") from None


def find_case(name_or_path: str) -> Path:
    """A path to a case file, or the name of a bundled case."""
    from sph_mpi.cases import bundled_cases

    p = Path(name_or_path)
    if p.is_file():
        return p
    bundled = bundled_cases()
    if name_or_path in bundled:
        return bundled[name_or_path]
    if p.suffix in (".yaml", ".yml") or "/" in name_or_path:
        raise CaseError(f"no such case file: {name_or_path}")
    close = difflib.get_close_matches(name_or_path, list(bundled), n=1, cutoff=0.5)
    hint = f" (did you mean '{close[0]}'?)" if close else f" (bundled: {', '.join(bundled)})"
    raise CaseError(f"no case file or bundled case named {name_or_path!r}{hint}")


def apply_overrides(data: dict, overrides: list[str]) -> dict:
    """``--set a.b=v`` overrides: v is read as YAML (numbers, lists, true/false, null)."""
    data = copy.deepcopy(data)
    for item in overrides:
        if "=" not in item:
            raise CaseError(f"--set {item}: expected KEY=VALUE, e.g. --set resolution=40")
        key, raw = item.split("=", 1)
        value = parse_yaml(raw, f"--set {key}") if raw.strip() else None
        parts = key.strip().split(".")
        node, schema, path = data, CASE, ""
        for depth, part in enumerate(parts):
            last = depth == len(parts) - 1
            parent, path = path, (f"{path}.{part}" if path else part)
            if isinstance(node, list):
                if not part.isdigit() or int(part) >= len(node):
                    raise CaseError(f"--set {key}: {path}: no list entry {part} (there are {len(node)})")
                idx = int(part)
                if last:
                    node[idx] = value
                else:
                    node = node[idx]
                    schema = schema.types.get(node.get("type"), Section({})) if isinstance(schema, Builders) else schema
                continue
            keys = schema.keys if isinstance(schema, Section) else {}
            if part not in keys:
                _unknown(parent, part, keys)
            if last:
                node[part] = value
            else:
                if part not in node or node[part] is None:
                    node[part] = {}
                node, schema = node[part], keys[part]
    return data


def load_case(name_or_path: str, overrides: list[str] | None = None) -> dict:
    """Read, override and validate a case; returns the resolved case."""
    path = find_case(name_or_path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise CaseError(f"cannot read case {path}: {exc.strerror}") from None
    data = parse_yaml(text, str(path))
    if isinstance(data, dict):
        data = apply_overrides(data, overrides or [])
    return validate(data)


def dump_case(case: dict) -> str:
    """The resolved case as YAML (saved next to every run's output, and in each snapshot)."""
    return yaml.safe_dump(case, sort_keys=False, default_flow_style=None)


def dx_of(case: dict) -> float:
    return case["length"] / case["resolution"]


# A restart continues the same trajectory: only these may differ from the checkpoint's case.
RESTART_MAY_CHANGE = ("description", "output", "time.end", "parallel", "watchdog")


def _drop(case: dict, path: str) -> None:
    node = case
    parts = path.split(".")
    for p in parts[:-1]:
        node = node.get(p, {})
    node.pop(parts[-1], None)


def _first_difference(a, b, path=""):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in list(a) + [k for k in b if k not in a]:
            d = _first_difference(a.get(k), b.get(k), f"{path}.{k}" if path else str(k))
            if d:
                return d
        return None
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        for i, (x, y) in enumerate(zip(a, b)):
            d = _first_difference(x, y, f"{path}[{i}]")
            if d:
                return d
        return None
    return None if a == b else (path, a, b)


def check_restart_compatible(saved: dict, given: dict) -> None:
    """CaseError naming the first key, other than output, end time or parallel settings, that differs."""
    a, b = copy.deepcopy(saved), copy.deepcopy(given)
    for p in RESTART_MAY_CHANGE:
        _drop(a, p)
        _drop(b, p)
    d = _first_difference(a, b)
    if d:
        key, old, new = d
        raise CaseError(f"--restart: {key} is {new!r} here but {old!r} in the checkpoint; a restart continues "
                        f"the same run, so only {', '.join(RESTART_MAY_CHANGE)} may change")
