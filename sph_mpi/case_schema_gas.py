"""The gas scheme's part of the case schema: its builders (shock tubes, blasts, self-gravitating
spheres, sinks) and its physics (the gas, self-gravity, sinks). :mod:`sph_mpi.case_schema` merges
them into the whole.
"""

from __future__ import annotations

from .schema_types import Section, Spec, at_least, non_negative, positive

# the self-gravitating spheres' radius and centre
SPHERE_RADIUS = Spec("float", 1.0, "R, its radius; the case's length is its diameter 2 R", check=positive)
SPHERE_CENTRE = Spec("vector", doc="its centre", length="dim")

GAS_BUILDERS_SCHEMA = {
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
    "evrard_sphere": Section({
        "type": Spec("str"),
        "mass": Spec("float", 1.0, "M, the sphere's mass", check=positive),
        "radius": SPHERE_RADIUS,
        "u": Spec("float", 0.05, "the specific internal energy everywhere (Evrard: 0.05 G M / R)", check=positive),
        "centre": SPHERE_CENTRE,
    }, "a cold gas sphere at rest with rho = M / (2 pi R^2 r) (Evrard 1988), for physics.self_gravity"),
    "polytrope_sphere": Section({
        "type": Spec("str"),
        "mass": Spec("float", 1.0, "M, the star's mass", check=positive),
        "radius": Spec("float", 1.0, "R, its radius (K = 2 G R^2 / pi); the case's length is its diameter 2 R",
                       check=positive),
        "centre": SPHERE_CENTRE,
    }, "a polytrope of index 1 in equilibrium, rho = rho_c sin(xi) / xi (gamma 2, physics.self_gravity)"),
    "singular_isothermal_sphere": Section({
        "type": Spec("str"),
        "radius": SPHERE_RADIUS,
        "inner_radius": Spec("float", doc="r_in: the gas begins here; inside is the central sink's mass "
                             "2 c_s^2 r_in / G (give a sink builder of that mass at the centre)", check=positive),
        "centre": SPHERE_CENTRE,
    }, "Shu's (1977) singular isothermal sphere at rest, rho = c_s^2 / (2 pi G r^2) for r_in < r < R "
       "(physics.gas.eos isothermal, physics.self_gravity)"),
    "noh": Section({
        "type": Spec("str"),
        "rho0": Spec("float", 1.0, "density of the inflowing gas", check=positive),
        "speed": Spec("float", 1.0, "inflow speed towards the centre (m/s)", check=positive),
        "p_ambient": Spec("float", 1e-6, "pressure of the cold inflow", check=positive),
        "centre": Spec("vector", None, "implosion centre (default: the domain's centre)", length="dim",
                       nullable=True),
    }, "uniform cold gas streaming radially inwards everywhere (Noh 1987)"),
    "rotating_cloud": Section({
        "type": Spec("str"),
        "mass": Spec("float", 1.0, "M, the cloud's mass", check=positive),
        "radius": SPHERE_RADIUS,
        "omega": Spec("float", 0.0, "its angular speed about z (solid rotation)"),
        "perturbation": Spec("float", 0.1, "A: rho = rho0 (1 + A cos(m phi))",
                             check=lambda v: None if 0 <= v <= 0.5 else "must be in [0, 0.5]"),
        "mode": Spec("int", 2, "m, the perturbation's azimuthal mode", check=at_least(1)),
        "centre": SPHERE_CENTRE,
    }, "a uniform cloud in solid rotation with an azimuthal density perturbation (Boss & Bodenheimer 1979; "
       "isothermal or barotropic, physics.self_gravity)"),
    "jeans_wave": Section({
        "type": Spec("str"),
        "rho0": Spec("float", 1.0, "the mean density", check=positive),
        "amplitude": Spec("float", 1e-3, "A: rho = rho0 (1 - A cos k x), by moving the lattice", check=positive),
        "wavelength": Spec("float", doc="2 pi / k; the box holds a whole number of them along x", check=positive),
    }, "isothermal gas at rest filling a periodic box with a density wave along x (Jeans 1902; "
       "physics.self_gravity solver: mesh)"),
    "sink": Section({
        "type": Spec("str"),
        "mass": Spec("float", doc="its mass", check=positive),
        "position": Spec("vector", doc="where it is", length="dim"),
        "velocity": Spec("vector", None, "its velocity (default at rest)", length="dim", nullable=True),
    }, "a sink particle (kind 4: a point mass that accretes gas, physics.sinks)"),
}

GAS_PHYSICS = {
    "gas": Section({
        "eos": Spec("str", "adiabatic", "adiabatic: p = (gamma - 1) rho u, u integrated; isothermal: p = c_s^2 "
                    "rho; barotropic: p = c_s^2 rho sqrt(1 + (rho / rho_crit)^(2 (gamma - 1))), isothermal below "
                    "rho_crit and adiabatic above (Bate, Bonnell & Bromm 2003)",
                    choices=["adiabatic", "isothermal", "barotropic"]),
        "sound_speed": Spec("float", None, "c_s of the isothermal and barotropic EOS", check=positive, nullable=True),
        "rho_crit": Spec("float", None, "the barotropic EOS's critical density", check=positive, nullable=True),
        "gamma": Spec("float", 5.0 / 3.0, "adiabatic index of the ideal gas (the barotropic EOS's stiff part)",
                      check=positive),
        "eta": Spec("float", 1.2, "h = eta (m / rho)^(1/d)", check=positive),
        "alpha": Spec("float", 1.0, "artificial viscosity coefficient", check=non_negative),
        "switch": Spec("str", "balsara", "viscosity switch: balsara (1995); cullen_dehnen (2010): alpha where the "
                       "compression grows (shocks), not where it is steady (a smooth collapse), times Balsara's; none",
                       choices=["balsara", "cullen_dehnen", "none"]),
        "conductivity": Spec("float", 1.0, "artificial conductivity alpha_u (Price 2008)", check=non_negative),
        "h_max_factor": Spec("float", 10.0, "no h grows beyond this many times the largest initial h",
                             check=at_least(1.0)),
    }, "compressible SPH for an ideal gas (physics.scheme: gas)", optional=True),
    "self_gravity": Section({
        "G": Spec("float", 1.0, "the gravitational constant in the case's units", check=positive),
        "solver": Spec("str", "tree", "tree: Barnes-Hut, softened by the kernel, in open space; mesh: a particle mesh "
                       "in a box periodic along every axis (del^2 phi = 4 pi G (rho - mean rho): Jeans's swindle)",
                       choices=["tree", "mesh"]),
        "mesh_cells": Spec("int", None, "mesh: cells along each axis (default: half the particles across it)",
                           check=at_least(2), nullable=True),
        "criterion": Spec("str", "geometric", "when a tree node acts whole: geometric (Barnes & Hut: its side l < "
                          "theta r) or relative (GADGET-2: G M l^2 / r^4 <= alpha |a_old|)",
                          choices=["geometric", "relative"]),
        "theta": Spec("float", 0.6, "the geometric opening angle (also the relative criterion's first field)",
                      check=positive),
        "alpha": Spec("float", 0.005, "the relative criterion's tolerance", check=positive),
        "quadrupole": Spec("bool", True, "nodes act with their quadrupoles (false: monopoles)"),
        "leaf_size": Spec("int", 8, "most particles in a tree leaf", check=at_least(1)),
        "group_size": Spec("int", 64, "most particles that walk the tree together", check=at_least(1)),
        "relax_until": Spec("float", 0.0, "damp the gas's velocities (a -= v / relax_timescale) until this time, "
                            "so that a star settles into SPH's equilibrium first (0: never)", check=non_negative),
        "relax_timescale": Spec("float", 0.1, "the damping's time scale", check=positive),
    }, "self-gravity by a Barnes-Hut tree softened by the kernel (sph_mpi.physics.gravity_tree); gas, 3D",
       optional=True),
    "sinks": Section({
        "radius": Spec("float", doc="the accretion radius r_acc", check=positive),
        "softening": Spec("float", None, "the sinks' gravity is softened by the kernel with this h (default: "
                          "r_acc / kappa, so that it is Newtonian beyond r_acc)", check=positive, nullable=True),
        "create": Spec("bool", True, "form sinks where the gas meets Bate, Bonnell & Price's (1995) criteria"),
        "rho_crit": Spec("float", None, "create: the density a gas particle must exceed to become a sink",
                         check=positive, nullable=True),
    }, "sink particles (Bate, Bonnell & Price 1995): creation, accretion, gravity by direct summation "
       "(sph_mpi.sinks); needs physics.self_gravity", optional=True),
}
