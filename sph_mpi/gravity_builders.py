"""Self-gravitating gas spheres: a lattice ball stretched along its radii to a mass profile.

A cubic lattice of spacing dx centred on the sphere and cut to r < R holds the enclosed fraction
f = (r / R)^3 of its points within r. Moving each point along its radius to the r' where the
profile's enclosed mass M(r') / M equals f gives that profile with equal masses M / N, and keeps
the lattice's local order (Evrard 1988; the usual set-up of SPH stars, e.g. Price & Monaghan 2007).
"""

from __future__ import annotations

import math

import numpy as np

from .fields import SINK
from .lattice import Builder, _counts, _lattice, _product, count_kept
from .solid_builders import ball_volume


class StretchedSphere(Builder):
    """The lattice ball stretched to ``radius_of(f)``, at rest, with the profile's ``density``
    and the specific internal energy ``internal_energy(rho)``."""

    def __init__(self, spec, dx, physics):
        self.centre, self.dx = np.array(spec["centre"], float), dx
        self.R = float(spec["radius"])
        self.M = float(spec["mass"]) if "mass" in spec else None  # a profile that sets its own mass says so
        n = int(math.ceil(2.0 * self.R / dx - 1e-9))
        self.counts = np.full(3, n, np.int64)
        self.lo = self.centre - 0.5 * n * dx
        self.gamma = physics["gas"]["gamma"]
        self._kept = None
        self.density_floor = 0.0

    def radius_of(self, f: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def density(self, r: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def internal_energy(self, rho: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def gas_mass(self) -> float:
        """The mass the particles share (M; less a central hole's)."""
        return self.M

    def size(self):
        return _product(self.counts)

    def _inside(self, x):
        return ((x - self.centre) ** 2).sum(axis=1) < self.R ** 2

    def kept(self):
        """Counted once (the mass of a particle is M over it)."""
        if self._kept is None:
            self._kept = count_kept(self.lo, self.counts, self.dx, self._inside)
        return self._kept

    def at_least(self):
        """The ball narrowed by sqrt(3) dx / 2, in cells (every cell centre in it is kept)."""
        return int(ball_volume(max(self.R - 0.5 * math.sqrt(3.0) * self.dx, 0.0), 3) / self.dx ** 3)

    def points(self, start, stop):
        x = _lattice(self.lo, self.counts, self.dx, start, stop, keep=self._inside)
        d = x - self.centre
        r = np.linalg.norm(d, axis=1)
        stretched = self.radius_of((r / self.R) ** 3)
        x = self.centre + d * (stretched / r)[:, None]
        rho = self.density(stretched)
        u = self.internal_energy(rho)
        # the density the first h is guessed from (the run's own follows at once): never below the
        # floor, so a surface of vanishing density does not start with an h as wide as the star
        rho = np.maximum(rho, self.density_floor)
        return {"x": x, "v": np.zeros_like(x), "rho": rho, "p": (self.gamma - 1.0) * rho * u,
                "m": np.full(len(x), self.gas_mass() / self.kept())}


class EvrardSphere(StretchedSphere):
    """Evrard's (1988, MNRAS 235, 911) cold sphere: rho = M / (2 pi R^2 r), so M(r) / M = (r / R)^2,
    and the same u everywhere (0.05 G M / R in his test)."""

    def __init__(self, spec, dx, physics):
        super().__init__(spec, dx, physics)
        self.u = float(spec["u"])

    def radius_of(self, f):
        return self.R * np.sqrt(f)

    def density(self, r):
        return self.M / (2.0 * math.pi * self.R ** 2 * r)

    def internal_energy(self, rho):
        return np.full(len(rho), self.u)


class PolytropeSphere(StretchedSphere):
    """A polytrope of index 1 in equilibrium: p = K rho^2 with rho = rho_c sin(xi) / xi, xi = pi r / R,
    R = sqrt(pi K / (2 G)) (Chandrasekhar 1939), so K = 2 G R^2 / pi, rho_c = pi M / (4 R^3) and
    M(r) / M = (sin xi - xi cos xi) / pi. An ideal gas of gamma 2 with u = K rho is that polytrope
    and stays it while no shock heats it (p = (gamma - 1) rho u = K rho^2)."""

    def __init__(self, spec, dx, physics):
        super().__init__(spec, dx, physics)
        self.K = 2.0 * physics["self_gravity"]["G"] * self.R ** 2 / math.pi
        self.rho_c = math.pi * self.M / (4.0 * self.R ** 3)
        self.density_floor = 0.1 * self.rho_c

    def radius_of(self, f):
        """r' with (sin xi - xi cos xi) / pi = f, by bisection on xi in [0, pi] (monotone; 60 halvings
        reach round-off, the same bits on every rank)."""
        lo, hi = np.zeros_like(f), np.full_like(f, math.pi)
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            below = (np.sin(mid) - mid * np.cos(mid)) / math.pi < f
            lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
        return 0.5 * (lo + hi) * self.R / math.pi

    def density(self, r):
        xi = math.pi * r / self.R
        return self.rho_c * np.sin(xi) / xi

    def internal_energy(self, rho):
        return self.K * rho


class SingularIsothermalSphere(StretchedSphere):
    """Shu's (1977, ApJ 214, 488) singular isothermal sphere, rho = c_s^2 / (2 pi G r^2), the
    hydrostatic isothermal sphere that collapses from the inside out. M(r) = 2 c_s^2 r / G grows
    linearly, so the gas between r_in and R is laid at r' = r_in + (R - r_in) f; the mass inside
    r_in, 2 c_s^2 r_in / G, is a sink at the centre (another builder, the case checks it)."""

    def __init__(self, spec, dx, physics):
        super().__init__(spec, dx, physics)
        self.c_s, self.G = float(physics["gas"]["sound_speed"]), float(physics["self_gravity"]["G"])
        self.r_in = float(spec["inner_radius"])
        self.M = 2.0 * self.c_s ** 2 * self.R / self.G

    def gas_mass(self):
        return 2.0 * self.c_s ** 2 * (self.R - self.r_in) / self.G

    def radius_of(self, f):
        return self.r_in + (self.R - self.r_in) * f

    def density(self, r):
        return self.c_s ** 2 / (2.0 * math.pi * self.G * r ** 2)

    def internal_energy(self, rho):
        return np.full(len(rho), self.c_s ** 2 / (self.gamma - 1.0))  # p = c_s^2 rho


class Sink(Builder):
    """One sink particle (kind 4) of the given mass at a point, its gravity softened by
    physics.sinks.softening (default r_acc / kappa)."""

    kind = SINK

    def __init__(self, spec, physics):
        from .physics.softening import Softening

        sk = physics["sinks"]
        self.x = np.array(spec["position"], float)[None, :]
        self.v = np.zeros_like(self.x) if spec["velocity"] is None else np.array(spec["velocity"], float)[None, :]
        self.m = float(spec["mass"])
        kappa = Softening.of(physics["kernel"]).kappa
        self.h = sk["softening"] if sk["softening"] is not None else sk["radius"] / kappa

    def size(self):
        return 1

    def points(self, start, stop):
        n = max(0, min(stop, 1) - start)
        # a point mass has no gas state: rho and p 0 (the initial state gives it u = 0)
        return {"x": self.x[:n].copy(), "v": self.v[:n].copy(), "rho": np.zeros(n), "p": np.zeros(n),
                "m": np.full(n, self.m), "h": np.full(n, float(self.h))}


class JeansWave(Builder):
    """Isothermal gas of density rho0 at rest filling a periodic box, with a density wave along x:
    each lattice point moved by xi = (A / k) sin(k (x - lo)), so that rho = rho0 / (1 + A cos k (x - lo))
    ~ rho0 (1 - A cos k (x - lo)), k = 2 pi / wavelength. Under self-gravity the wave grows or
    oscillates by omega^2 = c_s^2 k^2 - 4 pi G rho0 (Jeans 1902)."""

    def __init__(self, spec, dx, physics, domain):
        self.lo, self.hi = np.array(domain["lo"], float), np.array(domain["hi"], float)
        self.dx, self.counts = dx, _counts(self.lo, self.hi, dx)
        self.rho0, self.A = float(spec["rho0"]), float(spec["amplitude"])
        self.k = 2.0 * math.pi / float(spec["wavelength"])
        self.c_s = float(physics["gas"]["sound_speed"])

    def size(self):
        return _product(self.counts)

    def points(self, start, stop):
        x = _lattice(self.lo, self.counts, self.dx, start, stop)
        phase = self.k * (x[:, 0] - self.lo[0])
        x[:, 0] += self.A / self.k * np.sin(phase)
        rho = self.rho0 / (1.0 + self.A * np.cos(phase))
        return {"x": x, "v": np.zeros_like(x), "rho": rho, "p": self.c_s ** 2 * rho,
                "m": np.full(len(x), self.rho0 * self.dx ** 3)}


class RotatingCloud(StretchedSphere):
    """A uniform cloud of mass M and radius R in solid rotation Omega about z, with an azimuthal
    density perturbation rho = rho0 (1 + A cos(m phi)) (Boss & Bodenheimer 1979): each lattice
    point keeps its r and z and moves in phi to where the perturbed cloud holds the same fraction of
    the mass, phi + (A / m) sin(m phi) = phi_0 (a fixed point, 40 sweeps to round-off for A <= 1/2).
    Isothermal (or barotropic, below rho_crit) at physics.gas.sound_speed."""

    def __init__(self, spec, dx, physics):
        super().__init__(spec, dx, physics)
        self.omega, self.A, self.m = float(spec["omega"]), float(spec["perturbation"]), int(spec["mode"])
        self.rho0 = 3.0 * self.M / (4.0 * math.pi * self.R ** 3)
        self.c_s = float(physics["gas"]["sound_speed"])

    def radius_of(self, f):
        return self.R * np.cbrt(f)  # uniform: the lattice's own radii

    def density(self, r):
        return np.full(len(r), self.rho0)

    def internal_energy(self, rho):
        return self.c_s ** 2 / (self.gamma - 1.0) * np.ones(len(rho))

    def points(self, start, stop):
        pts = super().points(start, stop)
        d = pts["x"] - self.centre
        rc, phi0 = np.hypot(d[:, 0], d[:, 1]), np.arctan2(d[:, 1], d[:, 0])
        phi = phi0.copy()
        for _ in range(40):
            phi = phi0 - self.A / self.m * np.sin(self.m * phi)
        d[:, 0], d[:, 1] = rc * np.cos(phi), rc * np.sin(phi)
        pts["x"] = self.centre + d
        pts["v"] = self.omega * np.stack([-d[:, 1], d[:, 0], np.zeros(len(d))], axis=1)
        pts["rho"] = self.rho0 * (1.0 + self.A * np.cos(self.m * phi))
        pts["p"] = self.c_s ** 2 * pts["rho"]
        return pts


# the self-gravitating spheres by builder type
SPHERES = {"evrard_sphere": EvrardSphere, "polytrope_sphere": PolytropeSphere,
           "singular_isothermal_sphere": SingularIsothermalSphere, "rotating_cloud": RotatingCloud}
