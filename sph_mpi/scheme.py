"""A scheme: the ordered stages of one time step, built from a case.

A stage is a small object around one numba kernel. It declares the fields it ``reads`` on its
own rows, the fields it ``gathers`` from neighbour rows (ghosts must hold current values), and
the fields it ``writes`` (owned rows). From these declarations alone :func:`plan_exchanges`
derives where the driver must refresh ghosts, and which per-row stages can simply run on the
ghost rows as well (their inputs being current there) instead of costing an exchange.

Stages a case does not ask for are never constructed, so their kernels are never compiled and
their fields never allocated ("compute only what the scene needs").
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from .builders import make_builders
from .fields import WALL
from .scratch import Scratch
from .integrator import kick_scalar, max_speed_and_acceleration, stable_dt
from .kernels import get_kernel
from .physics import gas, shifting, tvf, wcsph

EOS_CODES = {"linear": wcsph.EOS_LINEAR, "tait": wcsph.EOS_TAIT}


EMPTY = np.zeros(0)  # what a kernel gets for a scratch array it will not read
# a particle's identity, kind and mass: fixed for its life (SPH particles carry constant mass)
PARTICLE_CONSTANTS = ("id", "kind", "m")


@dataclass
class StepData:
    """What a stage sees: the state, the neighbour list (its half list, and the gather view of
    the owned rows on demand), the step, and the scheme's scratch."""

    state: object
    nl: object
    n: int          # rows to compute: n_owned, or n_total for a per-row stage run on ghosts too
    dt: float
    t: float
    scratch: Scratch = field(default_factory=Scratch)


class Stage:
    name = "stage"
    reads: tuple = ()
    gathers: tuple = ()
    writes: tuple = ()
    per_row = False  # a pure per-row map: may run on ghost rows when its reads are current there
    reports = False  # run() leaves a status (status()) that the driver must agree on over all ranks

    def describe(self) -> str:
        return self.name

    def status(self) -> int:
        return 0

    def run(self, s: StepData) -> None:  # pragma: no cover - every stage overrides it
        raise NotImplementedError


class _KernelStage(Stage):
    def __init__(self, kernel, h):
        self.k, self.h = kernel, float(h)

    @property
    def kargs(self):
        return (self.k.code, self.k.dim, self.k.sigma, self.h)


class DensitySummation(_KernelStage):
    name = "density_summation"
    reads = ("kind",)
    gathers = ("x", "m")
    writes = ("rho",)

    def run(self, s):
        st = s.state
        wcsph.density_summation(st["x"], st["m"], st["kind"], s.nl.half, *self.kargs, s.n, st["rho"])


class Continuity(_KernelStage):
    name = "continuity"
    reads = ("kind", "m")
    gathers = ("x", "v", "m", "rho", "kind")

    def __init__(self, kernel, h, eos, gravity, delta=0.0, hydrostatic=True, number_density=False):
        super().__init__(kernel, h)
        self.delta = float(delta)
        self.c0, self.rho0 = eos["c0"], eos["rho0"]
        self.g = np.asarray(gravity, float) if hydrostatic else np.zeros(len(gravity))
        self.number_density = bool(number_density)  # fused: rhon from the same pair loop
        self.writes = ("drho", "rhon") if number_density else ("drho",)

    def describe(self):
        text = f"continuity + delta-SPH (delta {self.delta:g})" if self.delta else "continuity"
        return text + (", and number_density (rhon_i = m_i sum_j W_ij) in the same pass" if self.number_density
                       else "")

    def run(self, s):
        st = s.state
        rhon = st["rhon"] if self.number_density else st["drho"]  # unused without the flag
        vol = s.scratch.rows(0, st.n_total) if self.delta else EMPTY
        wcsph.continuity(st["x"], st["v"], st["m"], st["rho"], st["kind"], s.nl.half, *self.kargs, s.n,
                         self.delta, self.c0, self.rho0, self.g, st["drho"], self.number_density, rhon, vol)


class CloseDensity(Stage):
    """rho += drho dt/2: the second half-kick of the density, before the EOS needs it."""

    name = "close_density"
    reads = ("rho", "drho", "kind")
    writes = ("rho",)

    def run(self, s):
        st = s.state
        kick_scalar(st["rho"], st["drho"], st["kind"], s.n, 0.5 * s.dt)


class EquationOfState(Stage):
    name = "equation_of_state"
    reads = ("rho", "kind")
    writes = ("p",)
    per_row = True

    def __init__(self, eos):
        self.code = EOS_CODES[eos["type"]]
        self.rho0, self.c0, self.gamma, self.pb = eos["rho0"], eos["c0"], eos["gamma"], eos["background_pressure"]
        self.label = "linear" if self.code == wcsph.EOS_LINEAR else f"Tait, gamma {self.gamma:g}"

    def describe(self):
        return f"equation_of_state ({self.label}, c0 {self.c0:g} m/s)"

    def run(self, s):
        st = s.state
        wcsph.equation_of_state(st["rho"], st["kind"], s.n, self.code, self.rho0, self.c0, self.gamma, self.pb, st["p"])


class WallState(_KernelStage):
    name = "wall_state"
    reads = ("kind",)
    gathers = ("x", "v", "rho", "p", "kind")
    writes = ("p", "rho", "vw")

    def __init__(self, kernel, h, eos, gravity, no_slip):
        super().__init__(kernel, h)
        self.code = EOS_CODES[eos["type"]]
        self.rho0, self.c0, self.gamma, self.pb = eos["rho0"], eos["c0"], eos["gamma"], eos["background_pressure"]
        self.g = np.asarray(gravity, float)
        self.no_slip = bool(no_slip)

    def describe(self):
        return f"wall_state (Adami 2012, {'no-slip' if self.no_slip else 'free-slip'})"

    def run(self, s):
        st = s.state
        wcsph.wall_state(st["x"], st["v"], st["rho"], st["p"], st["kind"], s.nl.half, *self.kargs, s.n,
                         self.g, self.code, self.rho0, self.c0, self.gamma, self.pb, self.no_slip, st["vw"])


class Momentum(_KernelStage):
    name = "momentum"
    reads = ("kind",)
    writes = ("a",)

    def __init__(self, kernel, h, c0, alpha, beta, nu, gravity, walls, no_slip):
        super().__init__(kernel, h)
        self.c0, self.alpha, self.beta, self.nu = float(c0), float(alpha), float(beta), float(nu)
        self.g = np.asarray(gravity, float)
        self.walls, self.wall_viscous = walls, bool(walls and no_slip)
        self.gathers = ("x", "v", "m", "rho", "p", "kind") + (("vw",) if walls else ())

    def describe(self):
        parts = ["pressure"]
        if self.alpha or self.beta:
            parts.append(f"artificial viscosity (alpha {self.alpha:g}, beta {self.beta:g})")
        if self.nu:
            parts.append(f"laminar viscosity (nu {self.nu:g} m^2/s)")
        if np.any(self.g):
            parts.append(f"body force {self.g.tolist()} m/s^2")
        return "momentum: " + ", ".join(parts)

    def run(self, s):
        st = s.state
        rows = st.n_total
        prho2 = s.scratch.rows(0, rows)
        irho = s.scratch.rows(1, rows) if self.nu else EMPTY  # 1 / rho: the laminar viscosity's only
        wcsph.pressure_over_density2(st["rho"], st["p"], rows, prho2, irho)
        vw = st["vw"] if self.walls else st["v"]  # no walls: the kernel never reads it
        wcsph.momentum(st["x"], st["v"], vw, st["m"], st["rho"], prho2, irho, st["kind"], s.nl.half,
                       *self.kargs, s.n, self.alpha, self.beta, self.c0, self.nu, self.wall_viscous,
                       self.g, st["a"])


class NumberDensity(_KernelStage):
    name = "number_density"
    reads = ("kind", "m")
    gathers = ("x",)
    writes = ("rho",)

    def describe(self):
        return "number_density (rho_i = m_i sum_j W_ij, Adami 2013)"

    def run(self, s):
        st = s.state
        tvf.number_density(st["x"], st["m"], st["kind"], s.nl.half, *self.kargs, s.n, st["rho"])


class MomentumTVF(_KernelStage):
    name = "momentum_tvf"
    reads = ("kind", "m")
    writes = ("a", "at")

    def __init__(self, kernel, h, nu, p_background, gravity, walls, no_slip, volume="rho",
                 subtract_average=False):
        super().__init__(kernel, h)
        self.nu, self.pb = float(nu), float(p_background)
        self.subtract_average = bool(subtract_average)
        self.g = np.asarray(gravity, float)
        self.walls, self.wall_viscous = walls, bool(walls and no_slip)
        self.volume = volume  # the density that gives particle volumes V = m / rho
        self.gathers = ("x", "v", "vt", "m", volume, "p", "kind") + (("vw",) if walls else ())

    def describe(self):
        return (f"momentum_tvf: pressure{' - neighbour average (BQL 2009)' if self.subtract_average else ''}, "
                f"extra stress A, laminar viscosity (nu {self.nu:g} m^2/s), background pressure {self.pb:g} Pa "
                "(Adami 2013)")

    def run(self, s):
        st = s.state
        vw = st["vw"] if self.walls else st["v"]
        v2 = s.scratch.rows(0, st.n_total)  # V^2 per row
        tvf.volume_squared(st["m"], st[self.volume], st.n_total, v2)
        pavg = EMPTY.reshape(0, 2)
        if self.subtract_average:  # the neighbour-mean pressure of each row, and its count
            pavg = s.scratch.rows(1, st.n_total, 2)
            # on every row: a pair's term for row j uses j's own average
            tvf.neighbour_mean_pressure(st["p"], s.nl.half, st.n_total, pavg)
        tvf.momentum_tvf(st["x"], st["v"], st["vt"], vw, st["m"], st[self.volume], v2, st["p"], pavg,
                         st["kind"], s.nl.half, *self.kargs, s.n, self.nu, self.pb, self.wall_viscous,
                         self.subtract_average, self.g, st["a"], st["at"])


class ParticleShifting(_KernelStage):
    name = "particle_shifting"
    reads = ("kind", "v")
    gathers = ("x", "m", "rho", "kind")
    writes = ("vs",)

    def __init__(self, kernel, h, dx, spec):
        super().__init__(kernel, h)
        self.dx, self.A, self.R, self.surface = float(dx), spec["coefficient"], spec["anti_clumping"], \
            spec["surface_threshold"]

    def describe(self):
        return (f"particle_shifting (Lind 2012; A {self.A:g}, R {self.R:g}, free surface below "
                f"{self.surface:g} d): v_s for the next drift")

    def run(self, s):
        st = s.state
        acc = s.scratch.rows(0, st.n_total, 7)  # per-row sums
        shifting.shifting_velocity(st["x"], st["v"], st["m"], st["rho"], st["kind"], s.nl.half, *self.kargs, s.n,
                                   self.dx, self.A, self.R, self.surface, acc, st["vs"])


class DensityAndSmoothingLength(_KernelStage):
    """Solve h and rho together per particle (Newton); Omega, div v and curl v at the solution
    (of the predicted velocity vp).

    status(): 1 if some h reached the neighbour list's reach (the driver widens it and repeats
    the step's exchange), 2 if an iteration did not converge.
    """

    name = "density_and_h"
    reads = ("kind", "m")
    gathers = ("x", "vp", "m", "kind")
    writes = ("h", "rho", "omega", "divv", "curlv")
    reports = True

    def __init__(self, kernel, eta):
        self.k, self.eta = kernel, float(eta)
        self.reach = None  # the h each row may grow to: set by the driver with the neighbour list
        self._flag = np.zeros(0, np.int8)

    def describe(self):
        return f"density_and_h: rho = sum m W(h_i), h = {self.eta:g} (m / rho)^(1/d), grad-h Omega, div v, curl v"

    def run(self, s):
        st = s.state
        if self._flag.shape[0] < s.n:
            self._flag = np.zeros(2 * s.n, np.int8)
        # a per-particle Newton iteration: it needs each row's neighbours in one place (the gather view)
        full = s.nl.full()
        gas.density_and_h(st["x"], st["vp"], st["m"], st["h"], st["kind"], full.start, full.nbr, self.k.code, self.k.dim, self.k.sigma, s.n, self.eta, self.reach, 1e-8, 50, st["rho"], st["omega"],
                          st["divv"], st["curlv"], self._flag)
        self._n = s.n

    def status(self):
        return int(self._flag[: self._n].max()) if self._n else 0


class IdealGas(Stage):
    name = "ideal_gas"
    reads = ("rho", "up", "kind")
    writes = ("p", "cs")
    per_row = True

    def __init__(self, gamma):
        self.gamma = float(gamma)

    def describe(self):
        return f"ideal_gas: p = (gamma - 1) rho u, gamma {self.gamma:g}"

    def run(self, s):
        st = s.state
        gas.ideal_gas(st["rho"], st["up"], st["kind"], s.n, self.gamma, st["p"], st["cs"])


class ViscositySwitch(Stage):
    name = "viscosity_switch"
    reads = ("divv", "curlv", "cs", "h", "kind")
    writes = ("alpha",)
    per_row = True

    def __init__(self, alpha, switch):
        self.alpha, self.switch = float(alpha), switch == "balsara"

    def describe(self):
        return f"viscosity_switch: alpha {self.alpha:g}" + (" x Balsara (1995) factor" if self.switch else "")

    def run(self, s):
        st = s.state
        gas.balsara(st["divv"], st["curlv"], st["cs"], st["h"], st["kind"], s.n, self.alpha, self.switch, st["alpha"])


class GasForces(Stage):
    name = "gas_forces"
    reads = ("kind",)
    gathers = ("x", "vp", "m", "rho", "p", "cs", "h", "omega", "up", "alpha", "kind")
    writes = ("a", "du", "vsig")

    def __init__(self, kernel, alpha_u):
        self.k, self.alpha_u = kernel, float(alpha_u)

    def describe(self):
        return ("gas_forces: grad-h pressure force and p dV work, Monaghan viscosity, conductivity "
                f"(alpha_u {self.alpha_u:g}), signal speeds")

    def run(self, s):
        st = s.state
        gas.gas_forces(st["x"], st["vp"], st["m"], st["rho"], st["p"], st["cs"], st["h"], st["omega"], st["up"],
                       st["alpha"], st["kind"], s.nl.half, self.k.code, self.k.dim, self.k.sigma, s.n, self.alpha_u, st["a"], st["du"], st["vsig"])


@dataclass
class Scheme:
    """The stages of a case and everything the driver needs to step them."""

    dim: int
    kernel: object
    h: float
    dx: float
    radius: float                   # interaction radius kappa h: halo width and cell size
    c0: float
    nu: float
    cfl: float
    dt_fixed: float | None
    fields: list[str]               # allocated fields
    conserved: list[str]            # migrated and checkpointed
    kicks: list[tuple[str, str]]    # (quantity, rate) kicked by dt/2 before the drift
    closes: list[tuple[str, str]]   # (quantity, rate) kicked by dt/2 after the stages
    stages: list[Stage]
    has_walls: bool
    transport: bool = False         # advect with v~ = v + a_b dt/2 (Adami 2013) instead of v
    shifting: bool = False          # add the shifting velocity v_s at the drift (Lind 2012)
    variable_h: bool = False        # per-particle h: the neighbour reach follows max h
    # rows of this kind never interact with each other (dummy wall particles): the neighbour
    # list leaves their pairs out
    inert_kind: int | None = None
    gamma: float = 0.0
    # (predicted, quantity, rate): after the drift, predicted = quantity + rate dt/2, so that the
    # stages see v and u at the new time (Springel 2005): the gas's p dV work and viscous
    # heating are then second order and total energy is conserved to O(dt^2)
    predict: list = field(default_factory=list)
    builders: list = field(default_factory=list)
    halo_fields: list[str] = field(default_factory=list)   # sent at the exchange point
    program: list = field(default_factory=list)            # ("halo", fields) | ("stage", Stage, on_ghosts)
    output_fields: list[str] = field(default_factory=list)

    @cached_property
    def replayed_halo_fields(self) -> list[str]:
        """The exchange point's fields for a replayed halo plan: the same particles sit in the
        same ghost rows as last step, so the particle constants nothing writes are already
        there (on 2 ranks at 45k particles: 3 of the dam break's 6 fields)."""
        changing = {f for s in self.stages for f in s.writes}
        changing |= {q for q, _ in self.kicks + self.closes} | {p for p, _, _ in self.predict}
        return [f for f in self.halo_fields if f not in PARTICLE_CONSTANTS or f in changing]

    def dt_limits(self, st) -> dict[str, float]:
        """This rank's stable time step limits, by name."""
        n = st.n_owned
        if self.variable_h:
            return {"courant": gas.courant_dt(st["h"], st["vsig"], st["a"], st["kind"], n, self.cfl)}
        vmax, amax = max_speed_and_acceleration(st["v"], st["a"], st["kind"], n)
        return stable_dt(self.h, self.c0, vmax, amax, self.nu, self.cfl)

    def describe(self) -> list[str]:
        lines = [f"kick: {', '.join(q for q, _ in self.kicks)} += dt/2 rate"]
        if self.transport:
            lines.append("transport velocity: v~ = v + a_b dt/2")
        lines += [f"drift: x += ({'v~' if self.transport else 'v'}{' + v_s' if self.shifting else ''}) dt"]
        lines += [f"predict: {p} = {q} + dt/2 {r}" for p, q, r in self.predict]
        lines += [
                 f"exchange: migrate, halo of {', '.join(self.halo_fields)}, cell list, neighbour list"]
        for item in self.program:
            if item[0] == "halo":
                lines.append(f"halo refresh: {', '.join(item[1])}")
            else:
                lines.append(item[1].describe() + (" [owned and ghost rows]" if item[2] else ""))
        lines.append(f"kick: {', '.join(q for q, _ in self.closes)} += dt/2 rate")
        if self.dt_fixed is not None:
            lines.append(f"dt = {self.dt_fixed:g} s (fixed)")
        elif self.variable_h:
            lines.append(f"dt = min over particles of {self.cfl:g} h / v_sig and 0.25 sqrt(h / |a|), all ranks")
        else:
            lines.append("dt = min(CFL, viscous, force limits) over all ranks")
        return lines


def plan_exchanges(stages: list[Stage], always: tuple = ("x", "id", "kind")):
    """From the stages' declarations: the fields the exchange point must send, and the program.

    A field is current on ghost rows from the exchange point until a stage writes it (stages
    write owned rows only). Before a stage that gathers a stale field, a refresh is inserted;
    a per-row stage whose reads are all current on ghosts runs on ghost rows too, so its
    outputs stay current without an exchange.
    """
    written, initial = set(), list(always)
    for st in stages:
        wanted = st.gathers + (st.reads if st.per_row else ())
        for f in wanted:
            if f not in written and f not in initial:
                initial.append(f)
        written |= set(st.writes)
    fresh = set(initial)
    program = []
    for st in stages:
        stale = [f for f in st.gathers if f not in fresh]
        if stale:
            program.append(("halo", stale))
            fresh |= set(stale)
        on_ghosts = st.per_row and all(f in fresh for f in st.reads)
        program.append(("stage", st, on_ghosts, frozenset(fresh)))  # what ghosts hold current values of
        if on_ghosts:
            fresh |= set(st.writes)
        else:
            fresh -= set(st.writes)
    return initial, program


def build_gas_scheme(case: dict) -> Scheme:
    """Compressible SPH: density and h, EOS, viscosity switch, forces; u integrated like v."""
    dim, ph, g = case["dim"], case["physics"], case["physics"]["gas"]
    dx = case["length"] / case["resolution"]
    kernel = get_kernel(ph["kernel"], dim)
    stages = [DensityAndSmoothingLength(kernel, g["eta"]), IdealGas(g["gamma"]),
              ViscositySwitch(g["alpha"], g["switch"]), GasForces(kernel, g["conductivity"])]
    fields = ["id", "kind", "x", "v", "m", "u", "h", "rho", "p", "cs", "omega", "divv", "curlv", "alpha",
              "a", "du", "vsig", "vp", "up"]
    # vp and up are formed before the exchange point and read after it: they travel with the particles
    conserved = ["id", "kind", "x", "v", "m", "u", "h", "a", "du", "vp", "up"]
    h = g["eta"] * dx
    scheme = Scheme(dim=dim, kernel=kernel, h=h, dx=dx, radius=kernel.support(h), c0=0.0, nu=0.0,
                    cfl=case["time"]["cfl"], dt_fixed=case["time"]["dt"], fields=fields, conserved=conserved,
                    kicks=[("v", "a"), ("u", "du")], closes=[("v", "a"), ("u", "du")], stages=stages,
                    has_walls=False, variable_h=True, gamma=g["gamma"], builders=make_builders(case),
                    predict=[("vp", "v", "a"), ("up", "u", "du")])
    # h must reach the ghosts before the neighbour list is built (the pair reach is max(h_i, h_j))
    scheme.halo_fields, scheme.program = plan_exchanges(stages, always=("x", "id", "kind", "h"))
    scheme.output_fields = ["id", "kind", "x", "v", "rho", "p", "m", "u", "h"]
    return scheme


def build_scheme(case: dict) -> Scheme:
    """The stages a case asks for, in the order of a weakly compressible (or gas) step."""
    if case["physics"]["scheme"] == "gas":
        return build_gas_scheme(case)
    dim, ph = case["dim"], case["physics"]
    dx = case["length"] / case["resolution"]
    kernel = get_kernel(ph["kernel"], dim)
    h = ph["h_factor"] * dx
    eos, visc = ph["eos"], ph["viscosity"]
    gravity = ph["gravity"]
    builders = make_builders(case)
    has_walls = any(b.kind == WALL for b in builders)
    no_slip = ph["walls"]["slip"] == "no_slip"

    stages: list[Stage] = []
    conserved = ["id", "kind", "x", "v", "m", "a"]
    kicks, closes = [("v", "a")], [("v", "a")]
    fields = ["id", "kind", "x", "v", "m", "rho", "p", "a"]
    transport = "transport_velocity" in ph
    if transport:
        fields += ["vt", "at"]
        # v~ is formed before the exchange point and read after it, so it must move with its
        # particle; a_b is needed by the next step's v~.
        conserved += ["vt", "at"]
    if transport and ph["density"] == "summation":
        stages.append(NumberDensity(kernel, h))
    elif ph["density"] == "summation":
        stages.append(DensitySummation(kernel, h))
    else:
        delta = ph["delta_sph"] if "delta_sph" in ph else None
        stages.append(Continuity(kernel, h, eos, gravity, delta["delta"] if delta else 0.0,
                                 delta["hydrostatic_correction"] if delta else True,
                                 number_density=transport))
        stages.append(CloseDensity())
        conserved += ["rho", "drho"]
        fields += ["drho"]
        kicks.insert(1, ("rho", "drho"))
    stages.append(EquationOfState(eos))
    if has_walls:
        stages.append(WallState(kernel, h, eos, gravity, no_slip))
        fields.append("vw")
    if transport:
        volume = "rho"
        if ph["density"] == "continuity":
            # pressure from the integrated rho; volumes from the particles (rhon, computed by the
            # continuity stage in the same pass)
            fields.append("rhon")
            volume = "rhon"
        tv = ph["transport_velocity"]
        stages.append(MomentumTVF(kernel, h, visc["nu"], tv["background_pressure"], gravity, has_walls,
                                  no_slip, volume, tv["subtract_average_pressure"]))
    else:
        stages.append(Momentum(kernel, h, eos["c0"], visc["alpha"], visc["beta"], visc["nu"], gravity,
                               has_walls, no_slip))
    if "shifting" in ph:
        stages.append(ParticleShifting(kernel, h, dx, ph["shifting"]))
        fields.append("vs")
        conserved.append("vs")  # computed after the forces, used by the next step's drift
    scheme = Scheme(dim=dim, kernel=kernel, h=h, dx=dx, radius=kernel.support(h), c0=eos["c0"],
                    nu=visc["nu"], cfl=case["time"]["cfl"], dt_fixed=case["time"]["dt"], fields=fields,
                    conserved=conserved, kicks=kicks, closes=closes, stages=stages, has_walls=has_walls,
                    transport=transport, shifting="shifting" in ph, builders=builders,
                    inert_kind=WALL if has_walls else None)
    # Whatever the step writes before the exchange point and reads after it must travel with
    # the particles through migration and re-sorting, or it would be read from the wrong rows.
    before = {q for q, _ in kicks} | ({"vt"} if transport else set()) | {"x"}
    after = {f for st in stages for f in st.reads + st.gathers}
    stray = (before & after) - set(conserved)
    assert not stray, f"fields {sorted(stray)} cross the exchange point but are not conserved"
    scheme.halo_fields, scheme.program = plan_exchanges(stages)
    scheme.output_fields = [f for f in ("id", "kind", "x", "v", "rho", "p", "m") if f in fields]
    return scheme
