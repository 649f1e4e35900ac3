"""Self-gravity as a stage of the gas step (``physics.self_gravity``; :mod:`sph_mpi.physics.gravity_tree`).

The stage declares ``gathers_all``: the stepper hands it every rank's owned rows of those fields
(``StepData.everyone``, a collective of the decomposition; the stage itself calls no MPI) and
where this rank's rows start among them (``StepData.first_owned``). Every rank builds the same
tree from the same set of particles (sorted by Morton key and id, whatever order they arrived
in) and walks the groups that hold its own rows: each particle's field is therefore bitwise the
same on any number of ranks.

This is a replicated tree: every rank holds all positions, masses and smoothing lengths (40 bytes
a particle) and builds the whole tree each step, O(N log N), against an SPH step of O(N / ranks).
It serves the bundled cases (1e4..1e6 particles) on a node or a few; a locally essential tree
(only the nodes another rank's walk opens are sent) is what scales beyond, and the walk would not
change: it reads nodes, not ranks.
"""

from __future__ import annotations

import numpy as np

from .fields import FLUID
from .physics.gravity_mesh import mesh_field
from .physics.gravity_tree import GravityTree
from .physics.softening import LOW, Softening, softening_grad_h
from .stages import Stage


class SofteningGradH(Stage):
    """gz = (G / 2) zeta per row at the step's h (:func:`~sph_mpi.physics.softening.softening_grad_h`),
    for the gas forces' pair terms (ghosts refreshed by the plan)."""

    name = "softening_grad_h"
    reads = ("kind", "h", "rho", "m")
    gathers = ("x", "m")
    writes = ("gz",)

    def __init__(self, G: float, kernel_name: str):
        self.G, self.softening = float(G), Softening.of(kernel_name)

    def describe(self):
        return "softening_grad_h: gz = (G / 2) (dh/drho) sum_j m_j d phi_ij / dh_i, the softening's grad-h term"

    def run(self, s):
        st, sf, full = s.state, self.softening, s.nl.full()
        softening_grad_h(st["x"], st["m"], st["h"], st["rho"], st["kind"], full.start, full.nbr, s.n, sf.kappa,
                         sf.bounds, sf.potential, sf.enclosed, self.G, st["gz"])


class SelfGravity(Stage):
    """a += the self-gravity of every particle; agrav and phi kept for the opening criterion and
    the energy budget (sum m phi / 2). phi includes the particle's own cloud, G m phi(0, h): the
    energy the grad-h term conserves is (G / 2) sum_i sum_j m_i m_j phi_ij over every i, j."""

    name = "self_gravity"
    reads = ("a",)
    writes = ("a", "agrav", "phi")
    gathers_all = ("x", "m", "h", "id", "kind", "agrav")

    def __init__(self, spec: dict, kernel_name: str, domain=None, dx=None):
        self.solver = spec["solver"]
        if self.solver == "mesh":  # the periodic box and its mesh (default: half the particles across each axis)
            self.lo, self.hi = np.array(domain["lo"], float), np.array(domain["hi"], float)
            self.cells = ([int(spec["mesh_cells"])] * 3 if spec["mesh_cells"] is not None
                          else [max(2, int(round((b - a) / (2.0 * dx)))) for a, b in zip(self.lo, self.hi)])
        self.G, self.theta, self.alpha = float(spec["G"]), float(spec["theta"]), float(spec["alpha"])
        self.criterion, self.quadrupole = spec["criterion"], bool(spec["quadrupole"])
        self.leaf_size, self.group_size = int(spec["leaf_size"]), int(spec["group_size"])
        self.kernel_name = kernel_name
        self.psi0 = Softening.of(kernel_name).potential[0, -LOW]  # psi(0): phi(0, h) = -psi(0) / h

    def describe(self):
        if self.solver == "mesh":
            return (f"self-gravity: particle mesh of {' x '.join(map(str, self.cells))} cells in the periodic box, "
                    f"del^2 phi = 4 pi G (rho - mean rho) (G {self.G:g}); a += agrav")
        opening = (f"relative opening, alpha {self.alpha:g} (geometric, theta {self.theta:g}, before the first field)"
                   if self.criterion == "relative" else f"geometric opening, theta {self.theta:g}")
        return (f"self-gravity: Barnes-Hut tree of every rank's particles, {opening}, "
                f"{'quadrupoles' if self.quadrupole else 'monopoles'}, softened by the {self.kernel_name} kernel "
                f"(G {self.G:g}); a += agrav")

    def run(self, s):
        if self.solver == "mesh":
            return self._mesh(s)
        st, everyone, n = s.state, s.everyone, s.n
        gas = everyone["kind"] == FLUID  # the tree holds the gas; sinks pull by direct summation (sph_mpi.sinks)
        every = everyone if gas.all() else {f: a[gas] for f, a in everyone.items()}
        tree = GravityTree.build(every["x"], every["m"], every["h"], ids=every["id"],
                                 kernel=self.kernel_name, leaf_size=self.leaf_size, group_size=self.group_size)
        a_old = np.linalg.norm(every["agrav"], axis=1)
        # the relative criterion needs a field to be relative to: the first evaluation is geometric
        criterion = self.criterion if a_old.any() else "geometric"
        mine = np.flatnonzero(st["kind"][:n] == FLUID)  # this rank's gas rows, and where they are in the tree's set
        rows = np.cumsum(gas)[s.first_owned + mine] - 1
        acc, phi = tree.field(G=self.G, theta=self.theta, criterion=criterion, alpha=self.alpha,
                              a_old=a_old if criterion == "relative" else None, quadrupole=self.quadrupole,
                              rows=rows)
        st["agrav"][mine] = acc
        st["phi"][mine] = phi - self.G * st["m"][mine] * self.psi0 / st["h"][mine]
        st["a"][mine] += acc

    def _mesh(self, s):
        """The mesh's field at this rank's gas, every rank's gas assigned in id order."""
        st, everyone, n = s.state, s.everyone, s.n
        order = np.argsort(everyone["id"], kind="stable")
        order = order[everyone["kind"][order] == FLUID]
        mine = np.flatnonzero(st["kind"][:n] == FLUID)
        acc, phi = mesh_field(everyone["x"][order], everyone["m"][order], self.lo, self.hi, self.cells, self.G,
                              at=st["x"][mine])
        st["agrav"][mine] = acc
        st["phi"][mine] = phi
        st["a"][mine] += acc


class Relaxation(Stage):
    """Until ``until``: a -= vp / tau on the gas. A star laid on a stretched lattice is in the
    continuum's equilibrium, not in SPH's (its central density starts 7 % under rho_c at 912
    particles and rings by as much); the damping lets it settle before it is watched. The energy
    is not kept while it acts."""

    name = "relaxation"
    reads = ("vp", "a", "kind")
    writes = ("a",)

    def __init__(self, until: float, timescale: float):
        self.until, self.tau = float(until), float(timescale)

    def describe(self):
        return f"relaxation: a -= v / {self.tau:g} until t = {self.until:g}"

    def run(self, s):
        if s.t >= self.until:
            return
        st, n = s.state, s.n
        gas = st["kind"][:n] == FLUID
        st["a"][:n][gas] -= st["vp"][:n][gas] / self.tau
