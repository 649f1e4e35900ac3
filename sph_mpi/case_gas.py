"""The checks of a gas case (physics.scheme: gas), beside :mod:`sph_mpi.case`'s: its builders, its
equation of state, self-gravity and sinks."""

from __future__ import annotations

import math

from .errors import fail

GAS_BUILDERS = ("shock_tube", "sedov", "noh", "evrard_sphere", "polytrope_sphere", "singular_isothermal_sphere",
                "sink", "jeans_wave", "rotating_cloud")


def check_gas(c: dict) -> None:
    """Gas builders only, no liquid remedies; what each EOS, self-gravity, the sinks and the
    self-gravitating spheres need of one another."""
    ph, dim = c["physics"], c["dim"]
    g = ph["gas"]
    for k in ("delta_sph", "transport_velocity", "shifting"):
        if k in ph:
            fail(f"physics.{k}", "is a weakly compressible remedy; physics.scheme is gas")
    types = {b["type"] for b in c["particles"]}
    for i, b in enumerate(c["particles"]):
        if b["type"] not in GAS_BUILDERS:
            fail(f"particles[{i}].type", f"{b['type']} builds a liquid; physics.scheme gas takes "
                 + ", ".join(GAS_BUILDERS))
    if types <= {"sink"}:
        fail("particles", "the case has no gas (a sink alone has nothing to accrete)")
    if g["eos"] != "adiabatic" and g["sound_speed"] is None:
        fail("physics.gas.sound_speed", f"is required by the {g['eos']} EOS")
    if g["eos"] == "barotropic" and g["rho_crit"] is None:
        fail("physics.gas.rho_crit", "is required by the barotropic EOS (isothermal below it, adiabatic above)")
    if g["eos"] == "isothermal" and g["rho_crit"] is not None:
        fail("physics.gas.rho_crit", "applies to the barotropic EOS; physics.gas.eos is isothermal")
    if g["eos"] == "adiabatic":
        for k in ("sound_speed", "rho_crit"):
            if g[k] is not None:
                fail(f"physics.gas.{k}", "applies to the isothermal and barotropic EOS; physics.gas.eos is adiabatic")
    gravity, sinks = ph.get("self_gravity"), ph.get("sinks")
    if gravity is not None and gravity["solver"] == "tree" and gravity["mesh_cells"] is not None:
        fail("physics.self_gravity.mesh_cells", "applies to solver: mesh")
    if gravity is not None:
        if dim != 3:
            fail("physics.self_gravity", f"is three-dimensional (the tree is an octree); dim is {dim}")
        periodic = c["domain"]["periodic"]
        if gravity["solver"] == "tree" and any(periodic):
            fail("physics.self_gravity.solver", "the tree's gravity is that of open space, not of periodic images: "
                 "in a periodic box use solver: mesh")
        if gravity["solver"] == "mesh" and not all(periodic):
            fail("physics.self_gravity.solver", "a mesh's gravity is periodic: make every axis of domain.periodic true")
        if gravity["solver"] == "mesh" and sinks is not None:
            fail("physics.sinks", "sum their gravity directly, in open space: use the tree (solver: tree)")
    if sinks is not None:
        if gravity is None:
            fail("physics.sinks", "need physics.self_gravity (a sink is a point mass)")
        if sinks["create"] and sinks["rho_crit"] is None:
            fail("physics.sinks.rho_crit", "is required to create sinks (or set physics.sinks.create: false)")
    if "sink" in types and sinks is None:
        fail("particles", "a sink builder needs physics.sinks (its accretion radius)")
    if "polytrope_sphere" in types:
        if gravity is None:
            fail("particles", "a polytrope_sphere holds itself together by physics.self_gravity")
        if abs(g["gamma"] - 2.0) > 1e-12 or g["eos"] != "adiabatic":
            fail("physics.gas.gamma", "a polytrope of index 1 is an adiabatic gas of gamma 2")
    for i, b in enumerate(c["particles"]):
        if b["type"] == "singular_isothermal_sphere":
            _check_singular_isothermal_sphere(c, b, f"particles[{i}]")
        if b["type"] == "jeans_wave":
            _check_jeans_wave(c, b, f"particles[{i}]")
        if b["type"] == "rotating_cloud" and (ph["gas"]["eos"] == "adiabatic" or gravity is None):
            fail(f"particles[{i}]", "a rotating cloud is isothermal or barotropic gas under physics.self_gravity")


def _check_singular_isothermal_sphere(c: dict, b: dict, path: str) -> None:
    """Isothermal, self-gravitating, and with the mass inside r_in as a sink at its centre."""
    ph = c["physics"]
    if ph["gas"]["eos"] != "isothermal" or "self_gravity" not in ph:
        fail(path, "a singular isothermal sphere needs physics.gas.eos: isothermal and physics.self_gravity")
    if not b["inner_radius"] < b["radius"]:
        fail(f"{path}.inner_radius", f"must be < radius ({b['inner_radius']} >= {b['radius']})")
    mass = 2.0 * ph["gas"]["sound_speed"] ** 2 * b["inner_radius"] / ph["self_gravity"]["G"]
    central = [s for s in c["particles"] if s["type"] == "sink"
               and math.dist(s["position"], b["centre"]) <= 1e-12 * b["radius"]]
    if len(central) != 1 or abs(central[0]["mass"] - mass) > 1e-9 * mass:
        fail(path, f"needs one sink at its centre of the mass inside r_in, 2 c_s^2 r_in / G = {mass:.12g}")


def _check_jeans_wave(c: dict, b: dict, path: str) -> None:
    """Isothermal, in a box the mesh's gravity holds, with a whole number of waves along x."""
    ph = c["physics"]
    if ph["gas"]["eos"] != "isothermal":
        fail(path, "a Jeans wave is a wave of an isothermal gas: set physics.gas.eos: isothermal")
    if not all(c["domain"]["periodic"]):
        fail("domain.periodic", "a Jeans wave fills a box periodic along every axis")
    waves = (c["domain"]["hi"][0] - c["domain"]["lo"][0]) / b["wavelength"]
    if abs(waves - round(waves)) > 1e-9 or round(waves) < 1:
        fail(f"{path}.wavelength", f"the box holds {waves:g} waves along x: it must hold a whole number")
