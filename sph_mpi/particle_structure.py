"""The coupled structure as a total-Lagrangian SPH solid, in place of the finite elements: the
same body of :mod:`sph_mpi.coupling`, its markers, its load and its steps, discretised by the
particles of :mod:`sph_mpi.physics.hyperelastic` instead of Q9 elements.

Particles. The structure's particles *are* its interface markers: the fluid lattice's points
(spacing dx) inside its rectangle, each of volume V = dx^2 (per unit depth) and mass rho0 V.
A clamped side gets layers of clamped particles beyond it on the same lattice, as deep as the
kernel reaches (ceil(kappa h / dx) layers; corners where two clamped sides meet): a clamped
edge whose particles have all their reference neighbours, held at X, as the total-Lagrangian
solid's clamps are (``cantilever_plate``). So the fluid sees the SPH structure where it would
see the finite-element one, marker for marker, and each marker's force loads its own particle:

    f_ext,p = F_m(p)   (no interpolation: N_a(xi_m) is the identity)

Forces. The internal force is the total-Lagrangian solid's (physics/hyperelastic.py, 1-3):
F and M over the reference neighbours, P of the hyperelastic law, the hourglass springs, and
Monaghan's artificial viscosity,

    f_int,i = -m_i dv_i/dt = -sum_j V_i V_j (P_i M_i^-1 + P_j M_j^-1) grad_X W_ij - f_i^HG - f_i^AV

The reference neighbours are found once, at X, within kappa h, and kept for the particles' life
(the list of a replica that never migrates); the artificial viscosity acts on those pairs, as
the pairs that were not reference neighbours meet only in self-contact, which one plate does
not make.

Steps. The finite-element structure's leapfrog (:class:`sph_mpi.structure.solver.Structure`:
kick, drift, forces, kick, sub-cycled), at the shorter of its stable step 2 / omega_max (power
iteration on the internal force at rest, hourglass springs included) and the particles' Courant
limit cfl h / c_L (:func:`sph_mpi.integrator.stable_dt`, the case's cfl): the artificial
viscosity, which the power iteration at rest does not see, makes the leapfrog unstable short of
2 / omega_max (measured on the gate at alpha = beta = 1: stable at 0.7 h / c_L, not at
0.9 x 2 / omega_max = 0.8 h / c_L). Its energy is kinetic + V psi(F) + the springs' E_HG +
gravity's. It is replicated on every rank like the elements: the kernels
walk one slab of the list on one thread, every sum in the list's canonical order, so a replica
steps bitwise the same anywhere, and a checkpoint keeps x, v, a and the load as the elements'.
"""

from __future__ import annotations

import math

import numpy as np

from .cells import CellGrid
from .fields import CLAMPED, SOLID
from .integrator import stable_dt as courant_limits
from .neighbours import NeighbourList
from .physics import hyperelastic as tl
from .structure.solver import Structure

SIDES = ("left", "right", "bottom", "top")


def structure_particles(lo, counts, dx: float, layers: int, clamp=()) -> tuple[np.ndarray, np.ndarray]:
    """The lattice points of the rectangle (cell centres of spacing dx from ``lo``, ``counts``
    per axis, row by row: the markers' order), then those of the clamped layers beyond the sides
    named in ``clamp`` (row by row over the extended lattice); returns X and the clamped mask."""
    lo, counts = np.asarray(lo, float), np.asarray(counts, np.int64)
    unknown = sorted(set(clamp) - set(SIDES))
    if unknown:
        raise ValueError(f"a particle structure is clamped by its sides ({', '.join(SIDES)}), not {unknown}")
    before = [layers if "left" in clamp else 0, layers if "bottom" in clamp else 0]
    after = [layers if "right" in clamp else 0, layers if "top" in clamp else 0]
    i, j = np.meshgrid(np.arange(-before[0], counts[0] + after[0]), np.arange(-before[1], counts[1] + after[1]),
                       indexing="xy")
    cells = np.column_stack([i.ravel(), j.ravel()])
    inside = np.all((cells >= 0) & (cells < counts), axis=1)
    X = lo + (cells + 0.5) * dx
    return np.concatenate([X[inside], X[~inside]]), np.concatenate([np.zeros(inside.sum(), bool),
                                                                    np.ones((~inside).sum(), bool)])


class ParticleStructure(Structure):
    """A total-Lagrangian SPH solid stepped as a :class:`Structure` (module docstring): ``X`` the
    particles (markers first), ``clamped_mask`` those held at rest."""

    formulation = "total_lagrangian_sph"

    def __init__(self, X: np.ndarray, clamped_mask: np.ndarray, dx: float, kernel, h: float, rho0: float,
                 youngs_modulus: float, poisson_ratio: float, model: str = "neo_hookean", hourglass: float = 10.0,
                 alpha: float = 1.0, beta: float = 1.0, gravity=(0.0, 0.0), damping: float = 0.0,
                 safety: float = 0.9, cfl: float = 0.25):
        self._check_material(model, rho0, youngs_modulus, poisson_ratio)
        if kernel.dim != 2:
            raise ValueError("a particle structure is 2D (plane strain)")
        self.mesh = None  # no elements: a snapshot has its particles as the markers
        self.rho0, self.model, self.kernel, self.h = float(rho0), tl.MODELS[model], kernel, float(h)
        self.lam, self.mu = tl.lame(youngs_modulus, poisson_ratio)
        self.alpha, self.beta, self.cfl = float(alpha), float(beta), float(cfl)
        self.c0 = math.sqrt((self.lam + 2.0 * self.mu) / self.rho0)  # c_L in plane strain: the viscosity's signal
        self.stiffness = float(hourglass) * float(youngs_modulus)  # alpha_HG E_Y
        n = len(X)
        self.kind = np.where(clamped_mask, CLAMPED, SOLID).astype(np.int8)
        self.half = self._reference_list(np.asarray(X, float), kernel.support(h))
        self._sums, self._sums_hg = np.zeros((n, tl.COLUMNS)), np.zeros((n, 10))
        self.correction, self.F, self.P = np.zeros((n, 3)), np.zeros((n, 4)), np.zeros((n, 4))
        self.stress, self.p, self.rho = np.zeros((n, 3)), np.zeros(n), np.zeros(n)
        self.H, self.hourglass_energy = np.zeros((n, 4)), np.zeros(n)
        self._acc, self._at_rest = np.zeros((n, 2)), np.zeros((n, 2))
        self._start(X, np.full(n, self.rho0 * dx * dx), np.flatnonzero(clamped_mask), None, gravity, damping, safety)
        self.impose(0.0)
        self.accelerations()

    def sizes(self) -> dict:
        return {"particles": len(self.x), "clamped_particles": int((~self.free).sum())}

    def describe(self) -> str:
        n = self.sizes()
        return (f"a total-Lagrangian SPH structure of {n['particles']} particles, {n['clamped_particles']} of them "
                "clamped")

    def stable_dt(self) -> float:
        """The shorter of the elastic limit and the Courant limit (module docstring), found once."""
        return min(super().stable_dt(), courant_limits(self.h, self.c0, 0.0, 0.0, 0.0, self.cfl)["cfl"])

    @staticmethod
    def _reference_list(X: np.ndarray, reach: float):
        """The half list of the pairs within the kernel's reach at X, in canonical order, one slab."""
        grid = CellGrid(X.min(axis=0) - reach, reach, X, np.arange(len(X), dtype=np.int64))
        return NeighbourList().build(grid, X, len(X), radius=reach, inert=None, slabs=1).half

    def internal_force_at(self, x, out, v=None) -> float:
        """f_int(x) into ``out`` (module docstring), the artificial viscosity that of ``v`` (None:
        at rest); returns V psi(F) summed with the hourglass springs' energy."""
        k, n, X, m = self.kernel, len(self.X), self.X, self.mass
        tl.deformation_sums(X, x, m, self.kind, self.half, k.code, 2, k.sigma, self.h, k.kappa, self.rho0, self._sums)
        tl.hyperelastic_stress(self._sums, self.kind, n, 2, self.model, self.lam, self.mu, self.rho0, self.correction,
                               self.F, self.P, self.stress, self.p, self.rho)
        energy = tl.hyperelastic_energy(self.F, m, self.kind, n, 2, self.model, self.lam, self.mu, self.rho0)
        if self.stiffness > 0:
            tl.hourglass_stress(X, x, m, self.F, self.kind, self.half, k.code, 2, k.sigma, self.h, k.kappa, n,
                                self.rho0, self.stiffness, self._sums_hg, self.H, self.hourglass_energy)
            energy += float(self.hourglass_energy.sum())
        tl.total_lagrangian_momentum(X, x, self._at_rest if v is None else v, m, self.rho, self.P, self.H,
                                     self.correction, self.F, self.kind, self.half, k.code, 2, k.sigma, self.h,
                                     k.kappa, n, self.rho0, self.alpha, self.beta, self.c0, self.stiffness, 0.0, 0.0,
                                     np.zeros(2), self._acc)
        np.multiply(self._acc, -m[:, None], out=out)
        return energy
