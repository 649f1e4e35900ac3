"""Turek & Hron's (2006) structure-alone test CSM3 for the finite-element structure: the elastic
bar of their FSI benchmark (0.35 x 0.02 m, rho 1000 kg/m^3, nu 0.4, mu 0.5 MPa: E 1.4 MPa,
St Venant-Kirchhoff) held by the cylinder of radius 0.05 m centred at (0.2, 0.2) and falling from
straight under gravity 2 m/s^2. The bar's free part runs from the circle to its tip at point A,
(0.6, 0.2): its faces meet the circle at x = 0.24899 m, its middle at 0.25 m, and the mesh's left
edge lies on that arc (a straight clamp at 0.24899 makes the bar up to 1 mm longer: +0.4 % in the
tip's mean). The same test as the SPH bar's (``cases/turek_hron_csm3_2d.yaml``), compared with the
paper by :func:`sph_mpi.reference.solids.csm3_errors`.
"""

from __future__ import annotations

import math
import time
from typing import NamedTuple

import numpy as np

from .mesh import rectangle
from .solver import Structure

LO, HI, TIP = (0.24899, 0.19), (0.6, 0.21), (0.6, 0.2)
CYLINDER_CENTRE, CYLINDER_RADIUS = (0.2, 0.2), 0.05
RHO, YOUNGS, POISSON, GRAVITY = 1000.0, 1.4e6, 0.4, (0.0, -2.0)


def bar_mesh(nx: int, ny: int):
    """The bar in nx x ny Q9 elements, its left edge (node set ``left``, the clamp) on the
    cylinder: each row of nodes keeps its y and its fraction of the way from the arc to the tip."""
    mesh = rectangle(LO, HI, nx, ny)
    x, y = mesh.nodes[:, 0], mesh.nodes[:, 1]
    arc = CYLINDER_CENTRE[0] + np.sqrt(CYLINDER_RADIUS ** 2 - (y - CYLINDER_CENTRE[1]) ** 2)
    mesh.nodes[:, 0] = arc + (x - LO[0]) * (HI[0] - arc) / (HI[0] - LO[0])
    return mesh


class Csm3Run(NamedTuple):
    """A CSM3 run: the tip's displacement (ux, uy) at times t, the stepping's wall seconds, its
    steps, and the structure as it ended (its Newton counts, if implicit)."""

    t: np.ndarray
    ux: np.ndarray
    uy: np.ndarray
    seconds: float
    steps: int
    structure: Structure


def run_csm3(nx: int, ny: int, model: str = "st_venant_kirchhoff", end: float = 2.0, samples: float = 0.002,
             integrator: str = "central_difference", dt: float | None = None, youngs_modulus: float = YOUNGS,
             spectral_radius: float | None = None):
    """The bar in nx x ny Q9 elements from rest to ``end`` (s), the tip's displacement sampled every
    ``samples`` seconds (:class:`Csm3Run`). Central differences step at the stable step, Newmark
    (or generalized-alpha, with ``spectral_radius``) at ``dt`` (or shorter, to divide ``samples``)."""
    mesh = bar_mesh(nx, ny)
    bar = Structure(mesh, RHO, youngs_modulus, POISSON, model=model, clamped=mesh.sets["left"], gravity=GRAVITY,
                    integrator=integrator, spectral_radius=spectral_radius)
    tip = mesh.nearest_node(TIP)
    per_sample = max(1, math.ceil(samples / (dt if integrator == "newmark" else bar.stable_dt()) * (1 - 1e-12)))
    dt = samples / per_sample
    t, u = [0.0], [np.zeros(2)]
    start = time.perf_counter()
    for _ in range(round(end / samples)):
        for _ in range(per_sample):
            bar.step(dt)
        t.append(bar.t)
        u.append(bar.displacement(tip))
    seconds = time.perf_counter() - start
    u = np.array(u)
    return Csm3Run(np.array(t), u[:, 0], u[:, 1], seconds, round(end / samples) * per_sample, bar)
