"""The coupled gate's structure two ways, side by side on one core: Q9 finite elements (the
bundled ``elastic_gate_2d``'s 16 x 2, in Newmark-Newton steps, one a fluid step, or in explicit
sub-steps) and total-Lagrangian SPH particles (``formulation: total_lagrangian_sph``: its 5 x 79
markers and 15 clamped, explicit sub-steps).

    .venv/bin/python benchmarks/structure_formulations.py [--steps 400] [--across 4,8]
        [--gate-dx 0.001,0.0005] [--out benchmarks/results]

1. Cost: the gate alone, from rest, under a load like the water's (a horizontal body force of
   the hydrostatic push's mean, 77.9 N/m over its 0.4345 kg/m, beside gravity), stepped through
   ``--steps`` fluid steps of 15 us (the 1 mm gate's): milliseconds a fluid step, sub-steps, points.
2. Bending: a plate 4 x 20 mm clamped at its foot, under its weight across it (20 m/s^2), damped
   to rest, at ``--across`` particles through it and in 2 x 10 elements, against Euler-Bernoulli's
   w(s) = q s^2 (6 L^2 - 4 L s + s^2) / (24 E' I), E' = E / (1 - nu^2) (plane strain), at the
   height of each one's tip point (a node at L; a particle dx / 2 below it); then the gate itself
   at rest under the push of part 1, both ways: what of the gate's figures is the structure's own.
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from pathlib import Path

os.environ["NUMBA_NUM_THREADS"] = "1"

import numpy as np  # noqa: E402

from sph_mpi.kernels import get_kernel  # noqa: E402
from sph_mpi.particle_structure import ParticleStructure, structure_particles  # noqa: E402
from sph_mpi.structure.mesh import rectangle  # noqa: E402
from sph_mpi.structure.newmark import static_equilibrium  # noqa: E402
from sph_mpi.structure.solver import Structure  # noqa: E402

RUBBER = dict(rho0=1100.0, youngs_modulus=1.2e7, poisson_ratio=0.4, model="st_venant_kirchhoff")
KERNEL = get_kernel("wendland_c2", 2)
GATE_LO, GATE_HI, DX, FLUID_DT = (0.1, 0.0), (0.105, 0.079), 0.001, 1.5e-5
PUSH = 1000.0 * 9.81 * (0.14 * 0.079 - 0.079 ** 2 / 2) / (1100.0 * 0.005 * 0.079)  # m/s^2: the hydrostatic load / mass


def gate(formulation: str, integrator: str = "central_difference", dx: float = DX):
    gravity = (PUSH, -9.81)
    if formulation == "finite_element":
        mesh = rectangle(GATE_LO, GATE_HI, 16, 2)
        return Structure(mesh, **RUBBER, clamped=mesh.sets["top"], gravity=gravity, integrator=integrator)
    counts = (round(0.005 / dx), round(0.079 / dx))
    X, clamped = structure_particles(GATE_LO, counts, dx, 3, ("top",))
    return ParticleStructure(X, clamped, dx, KERNEL, 1.3 * dx, **RUBBER, gravity=gravity)


def cost(formulation: str, integrator: str, steps: int) -> str:
    s = gate(formulation, integrator)
    s.advance(FLUID_DT)  # numba's compilation and the stable step outside the timing
    start, sub = time.perf_counter(), 0
    for _ in range(steps):
        sub += s.advance(FLUID_DT)
    seconds = time.perf_counter() - start
    tip = np.argmin(np.abs(s.X[:, 0] - 0.1025) + np.abs(s.X[:, 1]))
    label = "Q9, 16 x 2" if formulation == "finite_element" else "SPH, 5 x 79 + 15 clamped"
    return (f"| {label} | {integrator} | {len(s.x)} | {sub / steps:.1f} | {1e6 * seconds / sub:.0f} | "
            f"{1e3 * seconds / steps:.2f} | {1e3 * (s.x[tip, 0] - s.X[tip, 0]):.3f} |")


def euler_bernoulli(s: float, L: float, T: float, g: float) -> float:
    E = RUBBER["youngs_modulus"] / (1.0 - RUBBER["poisson_ratio"] ** 2)
    q, inertia = RUBBER["rho0"] * T * g, T ** 3 / 12.0
    return q * s * s * (6 * L * L - 4 * L * s + s * s) / (24.0 * E * inertia)


def bending(across: list[int]) -> list[str]:
    T, L, g = 0.004, 0.02, 20.0
    mesh = rectangle([0.0, 0.0], [T, L], 2, 10)
    fe = Structure(mesh, **RUBBER, clamped=mesh.sets["bottom"], gravity=(-g, 0.0))
    static_equilibrium(fe)
    node = np.argmin(np.abs(fe.X[:, 0] - T / 2) + np.abs(fe.X[:, 1] - L))
    rows = [f"| Q9, 2 x 10 | {L * 1e3:.2f} | {-1e6 * (fe.x[node, 0] - fe.X[node, 0]):.3f} | "
            f"{1e6 * euler_bernoulli(L, L, T, g):.3f} | "
            f"{100 * (-(fe.x[node, 0] - fe.X[node, 0]) / euler_bernoulli(L, L, T, g) - 1):+.1f} % |"]
    for n in across:
        dx = T / n
        X, clamped = structure_particles([0.0, 0.0], [n, 5 * n], dx, 3, ("bottom",))
        s = ParticleStructure(X, clamped, dx, KERNEL, 1.3 * dx, **RUBBER, gravity=(-g, 0.0), damping=1600.0)
        dt = s.stable_dt()
        for _ in range(int(0.015 / dt)):
            s.step(dt)
        tip = np.argmin(np.abs(s.X[:, 0] - (T - dx) / 2) + np.abs(s.X[:, 1] - (L - dx / 2)))
        w, theory = -(s.x[tip, 0] - s.X[tip, 0]), euler_bernoulli(L - dx / 2, L, T, g)
        rows.append(f"| SPH, {n} through it | {(L - dx / 2) * 1e3:.2f} | {1e6 * w:.3f} | {1e6 * theory:.3f} | "
                    f"{100 * (w / theory - 1):+.1f} % |")
        print(rows[-1], flush=True)
    return rows


def gate_at_rest(dx: float) -> str:
    """The gate's free end at rest under the push (the particle beside its mid-thickness, dx / 2
    above the end, against the elements' displacement at that point)."""
    from sph_mpi.structure.elements import locate

    fe = gate("finite_element")
    static_equilibrium(fe)
    s = gate("total_lagrangian_sph", dx=dx)
    s.damping = 200.0
    dt = s.stable_dt()
    for _ in range(int(0.1 / dt)):
        s.step(dt)
    tip = np.argmin(np.abs(s.X[:, 0] - (0.1025 - dx / 2)) + np.abs(s.X[:, 1] - dx / 2))
    element, _, N = locate(fe.mesh.nodes, fe.mesh.elements, s.X[tip][None])
    u_fe = N[0] @ (fe.x - fe.X)[fe.mesh.elements[element[0]]]
    u = s.x[tip] - s.X[tip]
    return (f"| {round(0.005 / dx)} | {s.kinetic_energy():.1e} | {1e3 * u[0]:.3f} | {1e3 * u_fe[0]:.3f} | "
            f"{100 * (u[0] / u_fe[0] - 1):+.1f} % |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=400, help="fluid steps of 15 us for the cost")
    ap.add_argument("--across", default="4,8", help="particles through the plate for the bending")
    ap.add_argument("--gate-dx", default="0.001,0.0005", help="the SPH gate's spacings at rest (m)")
    ap.add_argument("--out", type=Path, default=None, help="write structure_formulations.md there")
    args = ap.parse_args()
    lines = [f"# The gate's structure as finite elements and as SPH particles "
             f"({platform.processor() or platform.machine()}, one core)", "",
             f"Cost: the gate alone under a load like the water's, {args.steps} fluid steps of 15 us.", "",
             "| structure | integrator | points | sub-steps / fluid step | us / sub-step | ms / fluid step |"
             " tip dx at the end, mm |", "|---|---|---|---|---|---|---|"]
    for formulation, integrator in (("finite_element", "newmark"), ("finite_element", "central_difference"),
                                    ("total_lagrangian_sph", "central_difference")):
        lines.append(cost(formulation, integrator, args.steps))
        print(lines[-1], flush=True)
    lines += ["", "Bending: the plate 4 x 20 mm under its weight across it (20 m/s^2), at rest, against "
              "Euler-Bernoulli at the tip point's height.", "",
              "| structure | tip point's height, mm | deflection, um | Euler-Bernoulli, um | error |",
              "|---|---|---|---|---|"]
    lines += bending([int(n) for n in args.across.split(",")])
    lines += ["", "The gate itself at rest under the push (damped), SPH at dx against the elements (16 x 2) at "
              "the particle's point:", "", "| particles through it | kinetic energy left, J/m | SPH free end dx, mm "
              "| elements there, mm | SPH against elements |", "|---|---|---|---|---|"]
    for dx in args.gate_dx.split(","):
        lines.append(gate_at_rest(float(dx)))
        print(lines[-1], flush=True)
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out:
        args.out.mkdir(parents=True, exist_ok=True)
        (args.out / "structure_formulations.md").write_text(text)


if __name__ == "__main__":
    main()
