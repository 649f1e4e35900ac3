"""Sink particles and the barotropic gas (sph_mpi.physics.sinks, sph_mpi.sink_stages, gas.barotropic_gas)."""

from __future__ import annotations

import numpy as np
import pytest

from sph_mpi.case import load_case
from sph_mpi.errors import CaseError
from sph_mpi.fields import ACCRETED, FLUID, SINK, ParticleState
from sph_mpi.physics.gas import barotropic_gas
from sph_mpi.physics.sinks import accretion_targets, group_energies, merged, sink_gravity
from sph_mpi.physics.softening import Softening
from sph_mpi.sink_stages import Sinks
from sph_mpi.stages import StepData

FIELDS = ["id", "kind", "x", "v", "m", "u", "h", "rho", "divv", "a", "phi", "agrav", "spin", "up", "p", "cs"]
SPEC = {"radius": 0.1, "softening": None, "create": True, "rho_crit": 50.0}


def test_sink_gravity_is_newtons_beyond_the_softening_and_keeps_momentum():
    rng = np.random.default_rng(1)
    s = Softening.of("cubic_spline")
    xs, ms = np.array([[0.0, 0.0, 0.0], [1.0, 0.2, -0.1]]), np.array([2.0, 0.5])
    xg, mg = rng.uniform(-2, 2, (50, 3)), rng.uniform(0.1, 0.2, 50)
    eps = 0.05
    ag, pg, as_, ps = np.zeros_like(xg), np.zeros(50), np.zeros_like(xs), np.zeros(2)
    sink_gravity(xs, ms, xg, mg, eps, 1.5, s.kappa, s.bounds, s.field, s.potential, ag, pg, as_, ps)
    far = np.all(np.linalg.norm(xg[:, None] - xs[None], axis=2) > s.kappa * eps, axis=1)
    d = xg[far, None] - xs[None]
    r = np.linalg.norm(d, axis=2)
    newton = -(1.5 * ms[None, :, None] * d / r[..., None] ** 3).sum(axis=1)
    assert np.allclose(ag[far], newton, rtol=1e-12)
    assert np.allclose(pg[far], -(1.5 * ms[None] / r).sum(axis=1), rtol=1e-12)
    total = (mg[:, None] * ag).sum(axis=0) + (ms[:, None] * as_).sum(axis=0)  # pair forces equal and opposite
    assert np.abs(total).max() < 1e-12 * (mg[:, None] * np.abs(ag)).sum()


def test_accretion_takes_bound_slow_near_gas_into_the_sink_it_is_most_bound_to():
    xs, vs, ms = np.array([[0.0, 0, 0], [0.15, 0, 0]]), np.zeros((2, 3)), np.array([1.0, 0.01])
    xg = np.array([[0.05, 0, 0],      # near the heavy sink, at rest: taken by it
                   [0.0, 0.05, 0],    # near, but faster than escape: stays
                   [0.0, 0, -0.09],   # near, bound, but orbiting faster than circular at r_acc: stays
                   [0.3, 0, 0],       # far from both
                   [0.12, 0, 0]])     # within r_acc of both: the heavy sink binds it more
    vg = np.zeros_like(xg)
    vg[1, 1] = 1.1 * np.sqrt(2 / 0.05)
    vg[2, 0] = 4.0  # below escape, sqrt(2 / 0.09) = 4.71, but |r x v| = 0.36 > sqrt(G m r_acc) = 0.316
    target = np.empty(5, np.int64)
    accretion_targets(xs, vs, ms, xg, vg, 1.0, 0.1, target)
    assert target[0] == 0 and target[1] == -1 and target[2] == -1 and target[3] == -1
    assert target[4] == -1  # 0.12 from the heavy sink is outside its r_acc; it is bound more to it than to the light
    xg[4] = [0.09, 0, 0]
    accretion_targets(xs, vs, ms, xg, vg, 1.0, 0.1, target)
    assert target[4] == 0


def test_a_merged_body_keeps_mass_momentum_force_and_angular_momentum():
    rng = np.random.default_rng(4)
    m, x, v, a = rng.uniform(0.5, 1, 6), rng.normal(size=(6, 3)), rng.normal(size=(6, 3)), rng.normal(size=(6, 3))
    spin = rng.normal(size=(6, 3))
    M, X, V, A, S = merged(m, x, v, a, spin)
    assert M == pytest.approx(m.sum())
    assert np.allclose(M * V, (m[:, None] * v).sum(axis=0)) and np.allclose(M * A, (m[:, None] * a).sum(axis=0))
    L = (m[:, None] * np.cross(x, v)).sum(axis=0) + spin.sum(axis=0)
    assert np.allclose(M * np.cross(X, V) + S, L, rtol=1e-12)


def test_group_energies_of_a_rotating_ball():
    """A uniform ball of points in solid rotation about z: its kinetic energy is all rotation; its
    self-energy approaches -3/5 G M^2 / R as the softening shrinks."""
    rng = np.random.default_rng(2)
    x = rng.uniform(-1, 1, (6000, 3))
    x = x[np.linalg.norm(x, axis=1) < 1][:2000]
    m, omega = np.full(len(x), 1.0 / len(x)), 0.3
    v = np.cross([0, 0, omega], x)
    s = Softening.of("cubic_spline")
    e_grav, e_kin, e_th, e_rot = group_energies(x, v, m, np.full(len(x), 2.0), np.full(len(x), 1e-3), 1.0,
                                                s.kappa, s.bounds, s.potential)
    assert e_grav == pytest.approx(-0.6, rel=0.03)
    assert e_kin == pytest.approx(e_rot, rel=1e-12) and e_th == pytest.approx(2.0)
    assert e_kin == pytest.approx(0.5 * 0.4 * omega ** 2, rel=0.05)  # I = 2/5 M R^2


def test_the_barotropic_gas_is_isothermal_below_rho_crit_and_adiabatic_above():
    rho = np.array([1e-3, 1.0, 1e4, 1e7])
    kind = np.zeros(4, np.int8)
    p, cs, u = np.zeros(4), np.zeros(4), np.zeros(4)
    gamma, c, rc = 5 / 3, 0.2, 10.0
    barotropic_gas(rho, kind, 4, gamma, c, rc, p, cs, u)
    assert p[0] == pytest.approx(c * c * rho[0], rel=1e-3)
    assert p[3] / p[2] == pytest.approx((rho[3] / rho[2]) ** gamma, rel=1e-3)
    d = 1e-6
    for k, r in enumerate(rho):
        pp, pm = (np.zeros(1) for _ in range(2))
        barotropic_gas(np.array([r * (1 + d)]), kind[:1], 1, gamma, c, rc, pp, np.zeros(1), np.zeros(1))
        barotropic_gas(np.array([r * (1 - d)]), kind[:1], 1, gamma, c, rc, pm, np.zeros(1), np.zeros(1))
        assert cs[k] ** 2 == pytest.approx((pp[0] - pm[0]) / (2 * d * r), rel=1e-6)  # c^2 = dp/drho
    assert np.allclose(u, p / ((gamma - 1) * rho))
    barotropic_gas(rho, kind, 4, gamma, c, np.inf, p, cs, u)
    assert np.allclose(p, c * c * rho) and np.allclose(cs, c)


def _scene():
    """A sink of mass 1 at the origin with gas falling in, gas that escapes, and a dense cold
    contracting clump at (1, 0, 0) that passes every creation criterion."""
    rng = np.random.default_rng(7)
    near = rng.uniform(-0.06, 0.06, (12, 3))
    far = rng.uniform(0.3, 0.6, (10, 3)) * rng.choice([-1, 1], (10, 3))
    clump = rng.normal(scale=0.03, size=(25, 3))
    clump = np.array([1.0, 0, 0]) + clump[np.linalg.norm(clump, axis=1) < 0.08][:20]
    x = np.concatenate([[[0.0, 0, 0]], near, far, clump])
    n = len(x)
    rows = {f: np.zeros((n, 3)) if f in ("x", "v", "a", "agrav", "spin") else np.zeros(n) for f in FIELDS}
    rows["x"], rows["id"] = x, np.arange(n, dtype=np.int64) + 100  # the runs hand the rows over in other orders
    rows["kind"] = np.full(n, FLUID, np.int8)
    rows["kind"][0] = SINK
    rows["m"] = np.concatenate([[1.0], np.full(n - 1, 0.05)])
    rows["v"] = rng.normal(scale=0.05, size=(n, 3))
    rows["v"][1:13] *= 0.1
    rows["v"][1:4] = 20.0  # unbound
    cl = slice(23, n)
    rows["v"][cl] = -0.2 * (x[cl] - [1.0, 0, 0])  # contracting
    rows["a"], rows["spin"][0] = rng.normal(size=(n, 3)), [0.01, 0.02, -0.03]
    rows["u"] = np.full(n, 0.01)
    rows["h"], rows["rho"] = np.full(n, 0.04), np.full(n, 10.0)
    rows["rho"][cl], rows["divv"][cl] = 100.0 + np.arange(n - 23), -0.6
    return rows


def _state(rows, sel):
    st = ParticleState(3, FIELDS, FIELDS)
    st.set_owned({f: np.array(a[sel]) for f, a in rows.items()})
    return st


def _run(rows, parts, spec=SPEC):
    """The stage on each 'rank' of ``parts`` (row selections), every rank handed all rows in rank order
    (on one rank, as ``Decomposition.gather_all`` hands them: the state's own arrays)."""
    states = [_state(rows, p) for p in parts]
    everyone = {f: np.concatenate([st.owned(f) for st in states]) if len(states) > 1 else states[0].owned(f)
                for f in Sinks.gathers_all}
    first, stage = 0, Sinks(spec, 1.0, "cubic_spline")
    for st in states:
        stage.run(StepData(st, None, st.n_owned, 0.01, 0.0, everyone=everyone, first_owned=first))
        first += st.n_owned
    out = {f: np.concatenate([st.owned(f) for st in states]) for f in FIELDS}
    order = np.argsort(out["id"])
    return {f: a[order] for f, a in out.items()}, stage


def test_accretion_and_creation_conserve_and_do_not_depend_on_the_ranks():
    rows = _scene()
    n = len(rows["id"])
    before, _ = _run(rows, [np.arange(n)], dict(SPEC, radius=1e-9, create=False))  # gravity alone: the forces
    one, stage = _run(rows, [np.arange(n)[::-1]])
    assert stage.created == 1 and stage.rows_changed()
    assert np.count_nonzero(one["kind"] == SINK) == 2
    kept = one["kind"] != ACCRETED
    assert np.count_nonzero(one["kind"][1:13] == ACCRETED) >= 5 and not np.any(one["kind"][1:4] == ACCRETED)
    b, k = before, kept

    def totals(r, keep):
        m, x, v = r["m"][keep], r["x"][keep], r["v"][keep]
        return (m.sum(), (m[:, None] * v).sum(axis=0), (m[:, None] * r["a"][keep]).sum(axis=0),
                (m[:, None] * np.cross(x, v)).sum(axis=0) + r["spin"][keep].sum(axis=0),
                (m[:, None] * x).sum(axis=0))

    for t0, t1 in zip(totals(b, np.ones(n, bool)), totals(one, k)):
        assert np.allclose(t0, t1, rtol=1e-12, atol=1e-14)
    for parts in ([np.arange(0, n, 2), np.arange(1, n, 2)], [np.arange(20), np.arange(20, 30), np.arange(30, n)]):
        split, _ = _run(rows, parts)
        for f in FIELDS:
            assert np.array_equal(one[f], split[f]), f"{f} differs with {len(parts)} ranks"


@pytest.mark.parametrize("sets, message", [
    (["physics.gas.sound_speed=null"], "sound_speed: is required by the isothermal EOS"),
    (["particles.1.mass=0.2"], "needs one sink at its centre"),
    (["physics.sinks=null"], "a sink builder needs physics.sinks"),
    (["physics.self_gravity=null"], "physics.self_gravity"),
    (["physics.sinks.rho_crit=null", "physics.sinks.create=true"], "rho_crit: is required to create sinks"),
    (["physics.gas.eos=barotropic"], "rho_crit: is required by the barotropic EOS"),
    (["particles.0.inner_radius=2"], "must be < radius"),
])
def test_sink_cases_are_refused_with_a_reason(sets, message):
    with pytest.raises(CaseError, match=message):
        load_case("shu_collapse_3d", sets)

