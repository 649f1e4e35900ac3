"""Kernel-softened gravity and the Barnes-Hut tree (sph_mpi.physics.softening, gravity_tree)."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.polynomial import polynomial as P

from sph_mpi.case import load_case
from sph_mpi.errors import CaseError
from sph_mpi.kernels import KERNELS, get_kernel, shape
from sph_mpi.physics.gravity_tree import GravityTree, direct_field
from sph_mpi.physics.softening import (Softening, field_over_r, pair_field, pair_potential, potential, potential_h_slope,
                                      shape_pieces)
from sph_mpi.reference.gravity import plummer_potential, plummer_sphere, relative_force_error


@pytest.mark.parametrize("name", list(KERNELS))
def test_softening_tables_are_the_kernels_cloud(name):
    """The tables are built from the kernel's own shape; the cloud holds unit mass at kappa, its
    field is minus the potential's slope, the potential is continuous and Newton's outside, and
    the grad-h term is the potential's slope in h."""
    s, k = Softening.of(name), get_kernel(name, 3)
    for lower, upper, f in shape_pieces(k.code):
        q = np.linspace(lower, upper, 7)[1:-1]
        assert np.allclose(P.polyval(q, f), [shape(k.code, 3, v) for v in q], rtol=0, atol=1e-12)
    h, eps = 0.7, 1e-6
    r = np.linspace(0.01, 1.3 * s.kappa * h, 41)
    field = np.array([field_over_r(v, h, s.kappa, s.bounds, s.field) * v for v in r])
    slope = np.array([(potential(v + eps, h, s.kappa, s.bounds, s.potential)
                       - potential(v - eps, h, s.kappa, s.bounds, s.potential)) / (2 * eps) for v in r])
    assert np.allclose(field, slope, rtol=1e-6, atol=1e-6)
    outside = r > s.kappa * h
    assert np.allclose(field[outside], 1 / r[outside] ** 2, rtol=1e-14)
    for b in s.bounds:  # no jump where the pieces meet, nor at the support's edge
        below, above = (potential(b * h * (1 + d), h, s.kappa, s.bounds, s.potential) for d in (-1e-12, 1e-12))
        assert below == pytest.approx(above, rel=1e-9)
    for v in (0.2, 0.9, 1.6):
        dh = (potential(v, h + eps, s.kappa, s.bounds, s.potential)
              - potential(v, h - eps, s.kappa, s.bounds, s.potential)) / (2 * eps)
        assert potential_h_slope(v, h, s.kappa, s.bounds, s.potential, s.enclosed) == pytest.approx(dh, rel=1e-6)
    assert field_over_r(0.0, h, s.kappa, s.bounds, s.field) == 0.0
    assert np.isfinite(potential(0.0, h, s.kappa, s.bounds, s.potential))


def test_cubic_spline_softening_is_price_and_monaghans():
    """The M4 spline's field and potential as Price & Monaghan (2007, appendix A) write them
    (h = 1): inside q < 1 and 1 <= q < 2."""
    s = Softening.of("cubic_spline")
    for q in (0.05, 0.3, 0.9, 1.2, 1.5, 1.95):
        if q < 1:
            fp, phi = 4 / 3 * q - 6 / 5 * q ** 3 + q ** 4 / 2, 2 / 3 * q ** 2 - 3 / 10 * q ** 4 + q ** 5 / 10 - 7 / 5
        else:
            fp = 8 / 3 * q - 3 * q ** 2 + 6 / 5 * q ** 3 - q ** 4 / 6 - 1 / (15 * q ** 2)
            phi = 4 / 3 * q ** 2 - q ** 3 + 3 / 10 * q ** 4 - q ** 5 / 30 - 8 / 5 + 1 / (15 * q)
        assert field_over_r(q, 1.0, s.kappa, s.bounds, s.field) * q == pytest.approx(fp, rel=1e-12)
        assert potential(q, 1.0, s.kappa, s.bounds, s.potential) == pytest.approx(phi, rel=1e-12)


def test_a_pair_potential_alone_is_the_pair_fields_to_the_bit():
    """A sink candidate's self-energy sums pair_potential; the tree's direct sums, pair_field's."""
    s = Softening.of("cubic_spline")
    for r in np.linspace(1e-4, 0.3, 97):
        for hi, hj in ((0.01, 0.01), (0.004, 0.09), (0.05, 0.002)):
            assert pair_potential(r, hi, hj, s.kappa, s.bounds, s.potential) == \
                pair_field(r, hi, hj, s.kappa, s.bounds, s.field, s.potential)[1]


def _plummer(n, seed=3, h=0.05):
    x, m = plummer_sphere(n, seed=seed)
    return x, m, np.full(n, h) * (1 + 0.5 * np.random.default_rng(seed).random(n))


def test_a_tree_that_opens_every_node_is_the_direct_sum_bitwise():
    """theta = 0 accepts no node: the walk visits every particle in key order, so it is the direct
    sum over the key-sorted particles to the last bit; any other sum order would show."""
    x, m, h = _plummer(700)
    tree = GravityTree.build(x, m, h, leaf_size=5)
    acc, phi = tree.field(theta=0.0)
    o = tree.order
    ref_acc, ref_phi = direct_field(x[o], m[o], h[o])
    assert np.array_equal(acc[o], ref_acc) and np.array_equal(phi[o], ref_phi)
    unsorted, _ = direct_field(x, m, h)
    assert np.allclose(acc, unsorted, rtol=1e-12, atol=1e-12 * np.abs(unsorted).max())


def test_the_field_of_a_particle_does_not_depend_on_the_order_of_the_rows():
    """The tree is built from the set (keys, ties by id): shuffled rows give each particle the same
    bits, which is what makes the field the same on any number of ranks once they share a tree."""
    x, m, h = _plummer(3000)
    acc, phi = GravityTree.build(x, m, h).field()
    perm = np.random.default_rng(9).permutation(len(m))
    acc2, phi2 = GravityTree.build(x[perm], m[perm], h[perm], ids=perm).field()
    assert np.array_equal(acc2, acc[perm]) and np.array_equal(phi2, phi[perm])
    x[perm[:2]] = x[perm[2]]  # coincident particles: ties broken by id, forces finite
    acc3, _ = GravityTree.build(x, m, h).field()
    assert np.all(np.isfinite(acc3))


def test_the_default_tree_is_within_the_accuracy_target_and_the_quadrupole_pays():
    """RMS force error relative to the RMS field <= 1e-3 at the default opening (the issue's
    target, measured on a Plummer sphere against direct summation with the same softening); at
    the same theta the quadrupole halves the monopole's error or better, and the relative
    criterion, fed the field itself, meets the target too."""
    x, m, h = _plummer(6000)
    exact, exact_phi = direct_field(x, m, h)
    tree = GravityTree.build(x, m, h)
    acc, phi = tree.field()
    rms, worst = relative_force_error(acc, exact)
    assert rms <= 1e-3 and worst < 0.05
    assert np.abs(phi - exact_phi).max() < 1e-3 * np.abs(exact_phi).max()
    mono, _ = relative_force_error(tree.field(quadrupole=False)[0], exact)
    assert rms < 0.5 * mono
    rel, _ = relative_force_error(tree.field(criterion="relative", a_old=np.linalg.norm(exact, axis=1))[0], exact)
    assert rel <= 1e-3
    coarse, _ = relative_force_error(tree.field(theta=1.0)[0], exact)
    assert coarse > 2 * rms  # the criterion is what sets the error


def test_the_tree_field_is_the_plummer_spheres():
    """Far from the softening the sampled sphere's potential is Plummer's own within the sampling
    noise (a few per cent at 6000 particles): the units and signs are right."""
    x, m, h = _plummer(6000, h=0.01)
    _, phi = GravityTree.build(x, m, h).field(G=2.0)
    r = np.linalg.norm(x, axis=1)
    inner = r < 3
    assert np.allclose(phi[inner], plummer_potential(r[inner], G=2.0), rtol=0.05)


def test_bad_input_is_refused_with_a_reason():
    x, m, h = _plummer(50)
    with pytest.raises(ValueError, match="positive masses"):
        GravityTree.build(x, -m, h)
    with pytest.raises(ValueError, match="shape"):
        GravityTree.build(x[:, :2], m, h)
    tree = GravityTree.build(x, m, h)
    with pytest.raises(ValueError, match="previous acceleration"):
        tree.field(criterion="relative")
    with pytest.raises(ValueError, match="opening criterion"):
        tree.field(criterion="nearest")


def test_the_field_of_some_rows_is_their_field_in_the_whole_walk():
    """A rank asks for its own rows only: the groups that hold them walk, and each row's field is
    bitwise what the walk of every group gives it (with either criterion)."""
    x, m, h = _plummer(4000)
    tree = GravityTree.build(x, m, h, leaf_size=4, group_size=16)
    rows = np.random.default_rng(4).choice(len(m), 300, replace=False)
    for kw in ({}, {"criterion": "relative", "a_old": np.linalg.norm(tree.field()[0], axis=1)}):
        acc, phi = tree.field(**kw)
        some_acc, some_phi = tree.field(rows=rows, **kw)
        assert np.array_equal(some_acc, acc[rows]) and np.array_equal(some_phi, phi[rows])


def test_a_polytrope_is_laid_out_with_its_mass_profile():
    """The stretched lattice holds the n = 1 polytrope's enclosed mass (sin xi - xi cos xi) / pi
    as closely as the lattice ball held (r / R)^3 (the map keeps every point's rank in radius), its
    u is K rho, and the radius map is exact."""
    from sph_mpi.builders import make_builders
    from sph_mpi.lattice import _lattice

    case = load_case("polytrope_3d", ["resolution=14"])
    (star,) = make_builders(case)
    f = np.linspace(0.0, 1.0, 9)[1:]
    xi = np.pi * star.radius_of(f) / star.R
    assert np.allclose((np.sin(xi) - xi * np.cos(xi)) / np.pi, f, rtol=0, atol=1e-14)
    pts = star.points(0, star.size())
    assert len(pts["m"]) == star.kept() and pts["m"].sum() == pytest.approx(1.0)
    r = np.sort(np.linalg.norm(pts["x"], axis=1))
    inside = np.arange(1, len(r) + 1) / len(r)
    xi = np.pi * r
    lattice = np.sort(np.linalg.norm(_lattice(star.lo, star.counts, star.dx, 0, star.size(), keep=star._inside),
                                     axis=1))
    graininess = np.abs(inside - lattice ** 3)
    assert np.allclose(np.abs(inside - (np.sin(xi) - xi * np.cos(xi)) / np.pi), graininess, rtol=0, atol=1e-12)
    assert graininess.max() < 0.1
    u = pts["p"] / pts["rho"]  # (gamma - 1) = 1
    exact = star.density(np.linalg.norm(pts["x"], axis=1))
    assert np.allclose(u, star.K * exact)


@pytest.mark.parametrize("sets, message", [
    (["physics.gas.gamma=1.4"], "gamma 2"),
    (["physics.self_gravity=null"], "holds itself together"),
    (["dim=2"], None),
])
def test_self_gravity_cases_are_refused_where_they_cannot_run(sets, message):
    with pytest.raises(CaseError) as err:
        load_case("polytrope_3d", sets)
    if message:
        assert message in str(err.value)
    with pytest.raises(CaseError, match="applies to physics.scheme: gas"):
        load_case("dam_break_2d", ["physics.self_gravity={}"])


def test_the_mesh_field_of_a_wave_is_poissons_and_keeps_momentum():
    """A lattice moved into a density wave rho = rho0 (1 - A cos k x): the mesh's field is
    4 pi G rho0 A sin(k x) / k (exact for a mode the mesh holds, its window divided out), and the
    forces sum to zero."""
    from sph_mpi.physics.gravity_mesh import mesh_field

    n, A, k, G = 32, 1e-2, 2 * np.pi, 1.5
    g = (np.arange(n) + 0.5) / n
    x = np.stack(np.meshgrid(g, g[:8], g[:8], indexing="ij"), -1).reshape(-1, 3)  # the box 1 x 1/4 x 1/4
    x[:, 0] += A / k * np.sin(k * x[:, 0])
    hi = [1.0, 8 / n, 8 / n]
    m = np.full(len(x), 1.0 * (1.0 / n) ** 3)
    acc, phi = mesh_field(x, m, [0, 0, 0], hi, [16, 4, 4], G)
    exact = 4 * np.pi * G * A * np.sin(k * x[:, 0]) / k
    assert np.abs(acc[:, 0] - exact).max() < 5e-3 * np.abs(exact).max()
    assert np.abs(acc[:, 1:]).max() < 1e-12 * np.abs(exact).max()
    assert abs((m[:, None] * acc).sum(axis=0)).max() < 1e-12 * (m * np.abs(exact)).sum()
    assert np.abs(phi - 4 * np.pi * G * A * np.cos(k * x[:, 0]) / k ** 2).max() < 5e-3 * 4 * np.pi * G * A / k ** 2
    with pytest.raises(ValueError, match="at least 2 cells"):
        mesh_field(x, m, [0, 0, 0], hi, [16, 1, 4], G)


@pytest.mark.parametrize("case, sets, message", [
    ("evrard_3d", ["domain.periodic=[true,true,true]"], "in a periodic box use solver: mesh"),
    ("jeans_3d", ["domain.periodic=[true,false,true]"], "make every axis of domain.periodic true"),
    ("jeans_3d", ["physics.self_gravity.solver=tree"], "in a periodic box use solver: mesh"),
    ("jeans_3d", ["particles.0.wavelength=0.3"], "must hold a whole number"),
    ("jeans_3d", ["physics.gas.eos=adiabatic", "physics.gas.sound_speed=null"], "isothermal"),
    ("evrard_3d", ["physics.self_gravity.mesh_cells=8"], "applies to solver: mesh"),
    ("shu_collapse_3d", ["physics.self_gravity.solver=mesh"], "make every axis"),
])
def test_gravity_solvers_are_refused_where_their_space_is_not_the_boxs(case, sets, message):
    with pytest.raises(CaseError, match=message):
        load_case(case, sets)


def test_the_rotating_cloud_has_boss_and_bodenheimers_energies_and_mode():
    """The bundled cloud: thermal and rotational energy 0.26 and 0.16 of the uniform sphere's
    3/5 G M^2 / R, and a cos(2 phi) density mode of amplitude 0.1 in its equal masses."""
    from sph_mpi.builders import make_builders

    case = load_case("boss_bodenheimer_3d", ["resolution=20"])
    b = make_builders(case)[0]
    p = b.points(0, b.size())
    x, v, m = p["x"], p["v"], p["m"]
    assert m.sum() == pytest.approx(1.0, rel=1e-12) and np.ptp(m) == 0.0
    e_th = (m * p["p"] / ((5 / 3 - 1) * p["rho"])).sum()  # u = c_s^2 / (gamma - 1): 1.5 c_s^2
    assert e_th / 0.6 == pytest.approx(0.26, rel=1e-3)
    assert 0.5 * (m * (v * v).sum(axis=1)).sum() / 0.6 == pytest.approx(0.16, rel=0.02)  # the lattice's I
    phi = np.arctan2(x[:, 1], x[:, 0])
    assert 2 * np.mean(np.cos(2 * phi)) == pytest.approx(0.1, rel=0.03)
    still = make_builders(load_case("boss_bodenheimer_3d", ["resolution=20", "particles.0.perturbation=0"]))[0]
    x0 = still.points(0, still.size())["x"]  # the perturbation moves points in phi alone
    assert np.allclose(np.linalg.norm(x[:, :2], axis=1), np.linalg.norm(x0[:, :2], axis=1), rtol=0, atol=1e-12)
    assert np.array_equal(x[:, 2], x0[:, 2])
