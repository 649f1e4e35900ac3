"""The gas cases against exact solutions (issue thresholds stated here), on 2 ranks."""

import pytest
from test_bundled_cases import run_case

from sph_mpi.reference import evaluate

pytestmark = pytest.mark.mpi


def test_sod_shock_tube_against_the_exact_riemann_solution(tmp_path):
    """L1 of rho <= 0.005 with 720 particles in the tube (PySPH's shock tube count)."""
    case, out = run_case(tmp_path, "sod_1d")
    err = evaluate(case, out)
    assert err["particles_compared"] == 720 and abs(err["time"] - 0.2) < 1e-12
    assert err["error_l1_density"] <= 0.005, err
    # measured 0.0026, 0.0031, 0.0025
    assert err["error_l1_velocity"] <= 0.0065 and err["error_l1_pressure"] <= 0.005, err


def test_sedov_2d_shock_radius_and_energy(tmp_path):
    """R = 1.1538 (E t^2 / rho0)^(1/4) within 2 %; total energy conserved to 1e-3."""
    case, out = run_case(tmp_path, "sedov_2d")
    err = evaluate(case, out)
    assert err["error_radius"] <= 0.02, err
    assert err["error_energy"] <= 1e-3, err
    assert err["peak_density_ratio"] > 2.5, err   # the 4 rho0 jump, smoothed over ~2h


def test_sedov_3d_shock_radius_and_energy(tmp_path):
    case, out = run_case(tmp_path, "sedov_3d", "resolution=24", timeout=900)
    err = evaluate(case, out)
    assert err["error_radius"] <= 0.02, err     # measured 1.0 % (24 particles across: one h is 5 % of R)
    assert err["error_energy"] <= 1e-3, err


def test_noh_plateau_and_shock_position(tmp_path):
    """Behind the shock rho = 16 rho0; the shock at (gamma - 1) t / 2; both within 10 %."""
    case, out = run_case(tmp_path, "noh_2d")
    err = evaluate(case, out)
    assert err["error_plateau"] <= 0.10, err
    assert err["error_shock_radius"] <= 0.10, err


def test_3d_shock_tube_split_across_ranks(tmp_path):
    """The interface lies across the decomposition; 60 particles per unit length."""
    case, out = run_case(tmp_path, "sod_3d", ranks=3)
    err = evaluate(case, out)
    assert err["error_l1_density"] <= 0.03, err
