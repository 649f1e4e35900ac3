"""Kept halo plans (halo_keeper.HaloKeeper): a plan reaching radius (1 + HALO_SKIN) stays complete
while no row has moved HALO_SKIN radius / 2 (the rows stay with their ranks between searches, so
both rows of a pair move), and the driver's bound on that motion holds."""

import numpy as np
import pytest
from mpi4py import MPI

from sph_mpi.case import load_case
from sph_mpi.decomposition import Decomposition, Domain
from sph_mpi.driver import Simulation
from sph_mpi.halo_keeper import HALO_SKIN


def test_a_plan_with_a_skin_covers_rows_moved_less_than_the_skin():
    """Periodic images on one rank: every row within the radius of an image after moving up to
    HALO_SKIN radius was already selected by the plan built before the move."""
    rng = np.random.default_rng(5)
    radius, n = 0.1, 4000
    dom = Domain([0.0, 0.0], [1.0, 1.0], [True, True])
    dec = Decomposition(MPI.COMM_SELF, dom)
    x = rng.random((n, 2))
    plan = dec.halo_plan(x, n, radius * (1.0 + HALO_SKIN))
    kept = {(int(r), tuple(s)) for r, s in zip(plan.self_rows, plan.self_shift)}
    step = rng.normal(size=(n, 2))
    moved = x + step / np.linalg.norm(step, axis=1)[:, None] * HALO_SKIN * radius * rng.random((n, 1))
    inside = (moved >= 0.0).all(axis=1) & (moved < 1.0).all(axis=1)  # a row that wraps forces a new plan
    fresh = dec.halo_plan(np.ascontiguousarray(moved[inside]), int(inside.sum()), radius)
    rows = np.flatnonzero(inside)
    needed = {(int(rows[r]), tuple(s)) for r, s in zip(fresh.self_rows, fresh.self_shift)}
    assert len(needed) > 100 and needed <= kept
    assert len(kept) > len(needed)  # the skin does select more


BOUND_CASES = {
    "shifting": ("dam_break_2d", ["resolution=12", "physics.shifting.coefficient=2.0"]),
    # a piston moved by its prescribed motion: its rows count in the bound like the fluid's
    "moving_walls": ("wave_maker_2d", ["resolution=8", "particles.2.motion.period=0.2",
                                       "particles.2.motion.ramp=0", "particles.2.motion.amplitude=[0.05, 0.0]"]),
}


@pytest.mark.parametrize("name", list(BOUND_CASES))
def test_the_motion_bound_covers_every_row_between_plans(name):
    """The sum of each step's max |v| dt (shifting's too, and the farthest a prescribed motion
    moved a wall) bounds how far any row has moved since the plan in use was built; a kept plan
    was built within HALO_SKIN radius of motion."""
    case_name, sets = BOUND_CASES[name]
    case = load_case(case_name, sets + ["output.every=null"])
    sim = Simulation(case, MPI.COMM_WORLD, None)
    sim.initialise()  # its plan sees the initial positions
    at_plan = dict(zip(sim.state.owned("id").tolist(), sim.state.owned("x").copy()))
    built = sim.stepper.halo.plans
    kept = 0
    for _ in range(120):
        sim.run(max_steps=1)
        st = sim.state
        ids, x = st.owned("id"), st.owned("x")
        if sim.stepper.halo.plans != built:  # a new plan this step: positions as it saw them
            built = sim.stepper.halo.plans
            at_plan = dict(zip(ids.tolist(), x.copy()))
            continue
        kept += 1
        moved = max(np.linalg.norm(x[k] - at_plan[i]) for k, i in enumerate(ids.tolist()))
        assert moved <= sim.stepper.halo.moved * (1 + 1e-12), (sim.step, moved, sim.stepper.halo.moved)
        assert sim.stepper.halo.moved <= 0.5 * HALO_SKIN * sim.stepper.halo.radius
    assert kept > 60
    if name == "moving_walls":  # and the piston did move: by up to its amplitude, every step a little
        st = sim.state
        piston = st.owned("body") == 1
        shift = np.abs(st.owned("x")[piston] - st.owned("x0")[piston]).max()
        assert piston.any() and 0.0 < shift <= 0.05 + 1e-12, shift
