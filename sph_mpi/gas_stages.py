"""The gas scheme's stages (:mod:`sph_mpi.physics.gas`): density and smoothing length together,
the equation of state (adiabatic, or barotropic of which isothermal is the limit), the viscosity
switch and the forces."""

from __future__ import annotations

import math

import numpy as np

from .physics import gas
from .stages import EMPTY, Stage, _KernelStage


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
        gas.density_and_h(st["x"], st["vp"], st["m"], st["h"], st["kind"], full.start, full.nbr, self.k.code,
                          self.k.dim, self.k.sigma, s.n, self.eta, self.reach, 1e-8, 50, st["rho"], st["omega"],
                          st["divv"], st["curlv"], self._flag)
        self._n = s.n

    def status(self):
        return int(self._flag[: self._n].max()) if self._n else 0


class IdealGas(Stage):
    """physics.gas.eos adiabatic: p from the integrated u."""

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


class BarotropicGas(Stage):
    """physics.gas.eos isothermal or barotropic: p of rho alone (:func:`~sph_mpi.physics.gas.barotropic_gas`);
    u (and up, which the forces read) its temperature's thermal energy, not integrated."""

    name = "barotropic_gas"
    reads = ("rho", "kind")
    writes = ("p", "cs", "u", "up")

    def __init__(self, gamma, sound_speed, rho_crit=None):
        self.gamma, self.c_iso = float(gamma), float(sound_speed)
        self.rho_crit = math.inf if rho_crit is None else float(rho_crit)

    def describe(self):
        if math.isinf(self.rho_crit):
            return f"barotropic_gas: isothermal, p = c_s^2 rho, c_s {self.c_iso:g}"
        return (f"barotropic_gas: p = c_s^2 rho sqrt(1 + (rho / rho_crit)^(2 (gamma - 1))), c_s {self.c_iso:g}, "
                f"rho_crit {self.rho_crit:g}, gamma {self.gamma:g}")

    def run(self, s):
        st, n = s.state, s.n
        gas.barotropic_gas(st["rho"], st["kind"], n, self.gamma, self.c_iso, self.rho_crit, st["p"], st["cs"], st["u"])
        st["up"][:n] = st["u"][:n]


class ViscositySwitch(Stage):
    name = "viscosity_switch"
    reads = ("divv", "curlv", "cs", "h", "kind")
    writes = ("alpha",)
    per_row = True

    def __init__(self, alpha, switch):
        self.alpha, self.switch = float(alpha), switch
        if switch == "cullen_dehnen":  # its alpha and the last div v are the particle's, carried step to step
            self.reads = self.reads + ("alpha_shock", "divv_prev")
            self.writes = self.writes + ("alpha_shock", "divv_prev")
            self.per_row = False  # it advances a state: owned rows once a step

    def describe(self):
        if self.switch == "cullen_dehnen":
            return (f"viscosity_switch: alpha up to {self.alpha:g} where the compression grows (Cullen & Dehnen "
                    "2010), x Balsara (1995) factor")
        return f"viscosity_switch: alpha {self.alpha:g}" + (" x Balsara (1995) factor" if self.switch == "balsara" else "")

    def run(self, s):
        st = s.state
        if self.switch == "cullen_dehnen":
            # once a step: a step's retries (a longer reach for h) stop at density_and_h, before this stage
            gas.cullen_dehnen(st["divv"], st["divv_prev"], st["curlv"], st["cs"], st["h"], st["kind"], s.n,
                              self.alpha, s.dt, st["alpha_shock"], st["alpha"])
            return
        gas.balsara(st["divv"], st["curlv"], st["cs"], st["h"], st["kind"], s.n, self.alpha, self.switch == "balsara",
                    st["alpha"])


class GasForces(Stage):
    name = "gas_forces"
    reads = ("kind",)
    writes = ("a", "du", "vsig")

    def __init__(self, kernel, alpha_u, self_gravity=False):
        self.k, self.alpha_u = kernel, float(alpha_u)
        self.self_gravity = bool(self_gravity)  # the softening's grad-h term gz rides on the pressure force
        self.gathers = ("x", "vp", "m", "rho", "p", "cs", "h", "omega", "up", "alpha", "kind") + (
            ("gz",) if self_gravity else ())

    def describe(self):
        return ("gas_forces: grad-h pressure force and p dV work, Monaghan viscosity, conductivity "
                f"(alpha_u {self.alpha_u:g}), signal speeds"
                + (", self-gravity's grad-h term (G / 2) zeta / Omega" if self.self_gravity else ""))

    def run(self, s):
        st = s.state
        gas.gas_forces(x=st["x"], v=st["vp"], m=st["m"], rho=st["rho"], p=st["p"], cs=st["cs"], h=st["h"],
                       omega=st["omega"], u=st["up"], alpha=st["alpha"], kind=st["kind"], half=s.nl.half,
                       code=self.k.code, dim=self.k.dim, sigma=self.k.sigma, n=s.n, alpha_u=self.alpha_u,
                       gz=st["gz"] if self.self_gravity else EMPTY, a=st["a"], du=st["du"], vsig=st["vsig"],
                       with_gz=self.self_gravity)
