"""Each bundled case against its reference, with the thresholds stated here (issue targets).

Runs on 2 ranks: the validation also exercises the decomposition, and the 2 cores of CI share
the work.
"""

import json

import numpy as np
import pytest
from conftest import run_cli

from sph_mpi.case import load_case
from sph_mpi.io import read_snapshot
from sph_mpi.reference import evaluate
from sph_mpi.reference.metrics import snapshots

pytestmark = pytest.mark.mpi


def run_case(tmp_path, name, *sets, ranks=2, timeout=600):
    out = tmp_path / name
    args = [name, "--output", out, "-q"]
    for s in sets:
        args += ["--set", s]
    run_cli(ranks, *args, timeout=timeout)
    case = load_case(str(out / "case.yaml"))
    return case, out


@pytest.fixture(scope="module")
def shared_run(tmp_path_factory):
    """run_case for the runs several tests score (a case in float64 here and beside float32):
    each (case, overrides) runs once in this module."""
    done = {}

    def run(name, *sets):
        if (name, sets) not in done:
            done[name, sets] = run_case(tmp_path_factory.mktemp(name), name, *sets)
        return done[name, sets]
    return run


def fluid_positions(out):
    for f in snapshots(out):
        s = read_snapshot(f, fields=["position", "kind"])
        yield s, s.fields["position"][s.fields["kind"] == 0]


def test_hydrostatic_tank_settles_to_the_exact_pressure(shared_run):
    """p = rho0 g (H - y) at t sqrt(g/H) = 20, each particle's pressure averaged over the last
    0.64 s (the tank keeps ringing acoustically, +-2.2 % of rho0 g H at the bottom: one snapshot
    alone sees a phase of it): L2 <= 0.8 % of rho0 g H (measured 0.41 %; 1.14 % with Wendland C2
    at 1.3 dx), |v|max <= 0.007 sqrt(gH) (measured 0.0034)."""
    case, out = shared_run("hydrostatic_tank_2d")
    err = evaluate(case, out)
    assert err["time_nondim"] >= 20 - 1e-9 and err["snapshots_averaged"] >= 60, err
    assert err["error_pressure_l2"] <= 0.008, err
    assert err["error_velocity_max"] <= 0.007, err
    first, last = read_snapshot(snapshots(out)[0]), read_snapshot(snapshots(out)[-1])
    m0 = first.fields["mass"][np.argsort(first.fields["id"])]
    m1 = last.fields["mass"][np.argsort(last.fields["id"])]
    assert np.array_equal(m0, m1)  # mass is carried by the particles: exact
    for s, x in fluid_positions(out):  # nobody passes through the walls (inner faces 0 and 2 m)
        assert x[:, 0].min() > 0.0 and x[:, 0].max() < 2.0 and x[:, 1].min() > 0.0, s.time


def test_two_layer_tank_holds_the_pressure_of_its_layers(tmp_path):
    """A light liquid (rho0 500) on water, each its own material, to t sqrt(g/H) = 20, averaged as
    above: pressure L2 <= 0.6 % of the bottom pressure (measured 0.29 %; water 0.40 %, the light
    layer 0.11 %; the issue's target is 1 %), |v|max <= 0.009 sqrt(gH) (measured 0.0046), and the
    layers stay put: each layer's mean height within 0.02 dx of its start (measured 0.004 dx
    both). Every particle keeps its material."""
    case, out = run_case(tmp_path, "two_layer_tank_2d")
    err = evaluate(case, out)
    assert err["time_nondim"] >= 20 - 1e-9 and err["snapshots_averaged"] >= 60, err
    assert err["error_pressure_l2"] <= 0.006, err
    assert max(err["error_pressure_l2_by_material"].values()) <= 0.008, err
    assert err["error_velocity_max"] <= 0.009, err
    assert max(abs(d) for d in err["layer_height_change_dx"].values()) <= 0.02, err
    first, last = read_snapshot(snapshots(out)[0]), read_snapshot(snapshots(out)[-1])
    start, end = (s.fields["material"][np.argsort(s.fields["id"])] for s in (first, last))
    assert np.array_equal(start, end) and set(np.unique(start)) == {0, 1}


@pytest.mark.slow
def test_two_layer_tank_at_resolution_40(tmp_path):
    """The same at twice the resolution: pressure L2 <= 0.5 % (measured 0.25 %; the single-liquid
    tank 0.33 % there, 0.41 % at 20)."""
    case, out = run_case(tmp_path, "two_layer_tank_2d", "resolution=40")
    err = evaluate(case, out)
    assert err["error_pressure_l2"] <= 0.005, err


def test_dam_break_front_in_martin_and_moyces_convention(shared_run):
    """Martin & Moyce (1952), Table 2, their clock (T = 1.19 where Z = 1.44), T in 1.43..3.0, at
    the default resolution: shifted front error <= 5 % at every point (measured 1.7 %), front
    speed within 5 % of the table's (measured -1.5 %); every particle inside the tank."""
    case, out = shared_run("dam_break_2d")
    err = evaluate(case, out)
    assert len(err["front_T"]) == 10, err  # Table 2's points with T in 1.43..3.0
    assert err["error_front_shifted_max"] <= 0.05, err
    assert abs(err["error_front_speed"]) <= 0.05, err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "completed"
    for s, x in fluid_positions(out):
        assert np.isfinite(x).all(), s.time
        assert x[:, 0].min() > 0.0 and x[:, 0].max() < 4.0 and x[:, 1].min() > 0.0, s.time


@pytest.mark.slow
def test_dam_break_front_converges_and_holds_at_twice_the_resolution(tmp_path):
    """Resolutions 25, 50, 100: the front Z(T) over T in 1.43..3.0 converges (max difference
    0.059 a between 25 and 50, 0.017 a between 50 and 100: order 1.8), and at 50 the shifted
    error <= 5 % (measured 3.7 %) and the speed within 5 % (measured -4.3 %)."""
    from sph_mpi.reference.liquids import surge_front

    fronts = {}
    for res in (25, 50, 100):
        (tmp_path / str(res)).mkdir()
        case, out = run_case(tmp_path / str(res), "dam_break_2d", f"resolution={res}", timeout=1800)
        fronts[res] = surge_front(case, out)
        if res == 50:
            err = evaluate(case, out)
            assert err["error_front_shifted_max"] <= 0.05 and abs(err["error_front_speed"]) <= 0.05, err
    T = np.linspace(1.43, 3.0, 158)
    Z = {r: np.interp(T, *fronts[r]) for r in fronts}
    d1, d2 = np.abs(Z[50] - Z[25]).max(), np.abs(Z[100] - Z[50]).max()
    assert d2 < 0.5 * d1, (d1, d2)


def test_lobovsky_dam_break_front_speed_and_sensor_1(tmp_path):
    """Lobovsky et al. (2014), H = 0.3 m, resolution 40, released at once (no gate). Front speed for
    t sqrt(g/H) >= 1: measured 1.71 sqrt(gH) against the experiment's 1.56 (+9.7 %; README "Dam
    breaks": the experiment's gate and its tank's side walls slow it); within 15 % here. Sensor 1
    (face 0-6 mm on the far wall, sampled at 5 kHz): the impact reaches it at t = 0.41-0.44 s and
    its peak is above 2 rho g H; the peak itself (355 mbar against the experiment's 75-131) is
    reported, not asserted: it is the weakly compressible liquid's acoustic ringing."""
    case, out = run_case(tmp_path, "dam_break_lobovsky_2d")
    err = evaluate(case, out)
    assert abs(err["error_front_speed"]) <= 0.15, err
    assert 0.40 <= err["sensor1_peak_time"] <= 0.45, err
    assert err["sensor1_peak_pa"] > 2 * 1000.0 * 9.81 * 0.3, err


def test_sloshing_tank_follows_linear_sloshing_theory(tmp_path):
    """A tank shaken at 0.8 omega_1 with A = 0.01 m, four periods: the surface 0.05 m inside
    either wall against linear theory from rest (every odd mode driven by the tank's acceleration).
    Measured: RMS difference 4.8 % / 5.0 % of the theory's largest elevation (48.6 mm), peaks
    +6.6 % / +9.2 % (crests above the linear ones, troughs above too: the second-order wave; at
    A = 0.005 m the peaks are within 0.7 %, the RMS 4.4 %)."""
    case, out = run_case(tmp_path, "sloshing_tank_2d")
    err = evaluate(case, out)
    for gauge in ("level_right", "level_left"):
        assert err[f"error_{gauge}_rms"] <= 0.08, err
        assert 0.0 <= err[f"error_{gauge}_peak"] <= 0.15, err


def test_taylor_green_decay_at_resolution_50(shared_run):
    """At t = 2, resolution 50: decay error of max|u| <= 1 % (measured 0.53 %), L1 velocity error
    <= 1.3 % (measured 0.67 %)."""
    case, out = shared_run("taylor_green_2d")
    assert case["resolution"] == 50
    err = evaluate(case, out)
    assert abs(err["time"] - 2.0) < 1e-12
    assert err["error_decay"] <= 0.01, err
    assert err["error_l1"] <= 0.013, err


@pytest.mark.parametrize("name,errors", [
    ("hydrostatic_tank_2d", ["error_pressure_l2", "error_velocity_max"]),
    ("taylor_green_2d", ["error_decay", "error_l1"]),
    ("dam_break_2d", ["error_front_shifted_max", "error_front_speed"]),
])
def test_float32_errors_stay_within_twice_the_float64_ones(shared_run, name, errors):
    """The issue's target for ``precision: float32``: each error against the reference within twice
    float64's on the same case (measured: the ratios are 0.89-1.00, benchmarks/precision.py), and the
    run is single precision where it says so: the density float32, the positions float64."""
    err = {}
    for precision, sets in (("float64", ()), ("float32", ("precision=float32",))):
        case, out = shared_run(name, *sets)  # float64: the bundled case as its own test above runs it
        err[precision] = evaluate(case, out)
        assert json.loads((out / "summary.json").read_text())["precision"] == precision
        s = read_snapshot(snapshots(out)[-1], fields=["position", "density"])
        assert s.fields["position"].dtype == np.float64
        assert s.fields["density"].dtype == np.dtype(precision)
    for e in errors:
        assert abs(err["float32"][e]) <= 2.0 * abs(err["float64"][e]), (e, err)
    assert err["float32"]["error_primary"] != err["float64"]["error_primary"]  # not the same bits: it ran single


def test_poiseuille_steady_profile(tmp_path):
    """L2 of u(y) against the series solution <= 1 % of u_max."""
    case, out = run_case(tmp_path, "poiseuille_2d")
    err = evaluate(case, out)
    assert err["error_velocity_l2"] <= 0.01, err


def test_couette_start_up(tmp_path):
    """L2 of u(y) against the start-up series solution <= 0.04 % of the plate speed (measured 0.018 %)."""
    case, out = run_case(tmp_path, "couette_2d")
    err = evaluate(case, out)
    assert err["error_velocity_l2"] <= 0.0004, err


@pytest.mark.slow  # minutes on 2 cores: `make test-slow`
def test_standing_wave_period_against_the_dispersion_relation(tmp_path):
    """The first sloshing mode against omega^2 = g k tanh(k d). Measured: 0.12 % long at resolution
    25 (0.13 % long at 16, 0.04 % short at 20). With Wendland C2 at 1.3 dx it was 5.2 % short,
    and 4.7 % at 40: that kernel's lattice error, not the scheme's (README)."""
    case, out = run_case(tmp_path, "standing_wave_2d")
    err = evaluate(case, out)
    assert err["modal_amplitude"] > 0.5 * case["particles"][0]["surface_wave"]["amplitude"], err  # it sloshes
    assert err["error_period"] <= 0.003, err


@pytest.mark.slow  # minutes on 2 cores: `make test-slow`
def test_wave_maker_against_linear_wavemaker_theory(tmp_path):
    """A piston wavemaker (kd = 1.53, stroke 0.04 m in 0.5 m of water), the wave height 1.5 m from
    the piston against Biesel's H / S = 1.417: measured 1.386, -2.1 %. The simulated wave's k
    is 1.002 of linear theory's, and the height -2.3 % from Biesel at that k. (With Wendland C2
    at 1.3 dx the waves ran long, k 0.889, and the height fell 11.9 % short: README.)
    Thresholds at about twice those."""
    case, out = run_case(tmp_path, "wave_maker_2d", timeout=900)
    err = evaluate(case, out)
    assert abs(err["error_height"]) <= 0.045, err
    assert abs(err["error_height_at_measured_k"]) <= 0.05, err
    assert 0.98 <= err["k_measured_over_k"] <= 1.02, err
    assert err["fit_residual_over_height"] <= 0.05, err  # a clean sinusoid at the piston's period


@pytest.mark.slow  # minutes on 2 cores: `make test-slow`
def test_lid_driven_cavity_against_ghia_at_re_100(tmp_path):
    """Centreline velocities at Ghia, Ghia & Shin's 30 interior points, t U / L = 18..20 averaged:
    largest difference <= 2.5 % of U (measured 1.26 %), RMS <= 0.8 % (measured 0.40 %)."""
    case, out = run_case(tmp_path, "lid_driven_cavity_2d", timeout=900)
    err = evaluate(case, out)
    assert err["points"] == 30 and err["snapshots_averaged"] >= 20, err
    assert err["error_max"] <= 0.025, err
    assert err["error_rms"] <= 0.008, err
