"""The coupled structure as a total-Lagrangian SPH solid (sph_mpi.particle_structure): its
particles are the interface markers, then the clamped layers; its load and motion are its own
particles'; it bends as the elements do; it keeps its energy; a checkpoint restores it bitwise."""

import numpy as np
import pytest

from sph_mpi.case import CaseError, load_case
from sph_mpi.coupling import CoupledStructure, ParticleMarkers
from sph_mpi.kernels import get_kernel
from sph_mpi.particle_structure import ParticleStructure, structure_particles
from sph_mpi.structure.elements import locate
from sph_mpi.structure.mesh import rectangle
from sph_mpi.structure.newmark import static_equilibrium
from sph_mpi.structure.solver import Structure

DX = 0.001
KERNEL = get_kernel("wendland_c2", 2)
H = 1.3 * DX
RUBBER = dict(rho0=1100.0, youngs_modulus=1.2e7, poisson_ratio=0.4, model="st_venant_kirchhoff")


def gate(clamp=("top",), **kw):
    """Antoci's gate: 5 x 79 particles, clamped along its top by three layers."""
    mesh = rectangle([0.1, 0.0], [0.105, 0.079], 16, 2)
    markers = ParticleMarkers(mesh, DX)
    X, clamped = structure_particles(markers.lo, markers.counts, DX, 3, clamp)
    return markers, ParticleStructure(X, clamped, DX, KERNEL, H, **{**RUBBER, **kw})


def test_the_particles_are_the_markers_then_the_clamped_layers():
    markers, s = gate()
    assert len(markers) == 395 and len(s.x) == 395 + 5 * 3
    assert np.array_equal(s.X[:395], markers.x0) and s.free[:395].all() and not s.free[395:].any()
    assert np.all(s.X[395:, 1] > 0.079) and np.allclose(s.mass, 1100.0 * DX * DX)
    # two clamped sides that meet: their corner too
    X, clamped = structure_particles(markers.lo, markers.counts, DX, 3, ("top", "left"))
    assert clamped.sum() == 5 * 3 + 79 * 3 + 3 * 3
    with pytest.raises(ValueError, match="sides"):
        structure_particles(markers.lo, markers.counts, DX, 3, ("tip",))


def test_each_marker_moves_as_its_particle_and_loads_it_alone():
    """place() gives the particles' x, v, a at the markers' reference positions; load() puts
    every marker's force on its own particle, whatever order the markers come in, and none on
    the clamp."""
    markers, s = gate()
    coupled = CoupledStructure(s, markers)
    rng = np.random.default_rng(4)
    force = rng.normal(size=(395, 2))
    perm = rng.permutation(395)
    coupled.load(markers.x0[perm], force[perm])
    assert np.array_equal(s.f_ext[:395], force) and not s.f_ext[395:].any()
    x, v, a = coupled.place(markers.x0[perm], 1e-4)
    assert np.array_equal(x, s.x[perm]) and np.array_equal(v, s.v[perm])
    assert np.abs(x - markers.x0[perm]).max() > 0  # it moved under the load


def test_a_cantilever_bends_towards_the_elements_as_its_particles_refine():
    """A plate 4 mm x 20 mm clamped at its foot, its weight across it (20 m/s^2), damped to rest,
    at 4 and 8 particles through it: the SPH particle at the tip beside mid-thickness against the Q9
    structure's static equilibrium at the same reference point (2 x 10 elements; the elements'
    bending is within 1.4 % of Euler-Bernoulli's). The particles bend too far, less as they
    refine, at first order or better. Measured: +42.5 % and +17.9 % (order 1.25): the soft
    bending of a total-Lagrangian plate a few particles thick, which the gate's five share."""
    gravity, (T, L) = (-20.0, 0.0), (0.004, 0.02)
    mesh = rectangle([0.0, 0.0], [T, L], 2, 10)
    fe = Structure(mesh, RUBBER["rho0"], RUBBER["youngs_modulus"], RUBBER["poisson_ratio"], clamped=mesh.sets["bottom"],
                   gravity=gravity)
    static_equilibrium(fe)
    errors = []
    for across in (4, 8):
        dx = T / across
        X, clamped = structure_particles([0.0, 0.0], [across, 5 * across], dx, 3, ("bottom",))
        s = ParticleStructure(X, clamped, dx, KERNEL, 1.3 * dx, **RUBBER, gravity=gravity, damping=1600.0)
        dt = s.stable_dt()
        for _ in range(int(0.015 / dt)):
            s.step(dt)
        assert s.kinetic_energy() < 1e-12  # at rest
        tip = np.argmin(np.abs(s.X[:, 0] - (T - dx) / 2) + np.abs(s.X[:, 1] - (L - dx / 2)))
        element, _, N = locate(mesh.nodes, mesh.elements, s.X[tip][None])
        u_fe = N[0] @ (fe.x - fe.X)[mesh.elements[element[0]]]
        errors.append((s.x[tip, 0] - s.X[tip, 0]) / u_fe[0] - 1.0)
    assert errors[0] > errors[1] > 0.0 and errors[0] / errors[1] > 2.0, errors


def test_the_leapfrog_keeps_kinetic_strain_and_hourglass_energy():
    """Without the artificial viscosity, a gate set swinging keeps kinetic + V psi(F) + E_HG to
    1e-3 of its energy over 3000 stable steps; with it (alpha = beta = 1) the energy only falls."""
    for alpha, bound in ((0.0, 1e-3), (1.0, None)):
        _, s = gate(alpha=alpha, beta=alpha)
        s.v[:395, 0] = 0.5 * ((0.079 - s.X[:395, 1]) / 0.079) ** 2  # its free end the fastest
        s.accelerations()
        start = s.kinetic_energy() + s.strain_energy
        dt = s.stable_dt()
        energies = []
        for _ in range(3000):
            s.step(dt)
            energies.append(s.kinetic_energy() + s.strain_energy)
        energies = np.array(energies)
        assert s.strain_energy > 0.1 * start  # it bent
        if bound is not None:
            assert np.abs(energies / start - 1.0).max() < bound, np.abs(energies / start - 1.0).max()
        else:
            assert energies[-1] < start and np.all(np.diff(energies) < 1e-9 * start)


def test_a_checkpoint_restores_the_particle_structure_bitwise():
    markers, s = gate(gravity=(0.0, -9.81))
    coupled = CoupledStructure(s, markers)
    coupled.load(markers.x0, np.full((395, 2), [2e-3, 0.0]))
    coupled.advance_to(2e-4)
    saved = {k: v.copy() for k, v in coupled.checkpoint_state().items()}
    coupled.advance_to(4e-4)
    _, fresh = gate(gravity=(0.0, -9.81))
    other = CoupledStructure(fresh, markers)
    other.restore_checkpoint(saved)
    other.advance_to(4e-4)
    assert np.array_equal(fresh.x, s.x) and np.array_equal(fresh.v, s.v) and fresh.stable_dt() == s.stable_dt()


def test_a_case_refuses_what_a_particle_structure_cannot_do():
    base = ["particles.3.formulation=total_lagrangian_sph"]
    case = load_case("elastic_gate_2d", overrides=base + ["particles.3.integrator=central_difference"])
    assert case["particles"][3]["sph"]["hourglass"] == 10.0
    with pytest.raises(CaseError, match="formulation"):
        load_case("elastic_gate_2d", overrides=base)  # the bundled gate's newmark
