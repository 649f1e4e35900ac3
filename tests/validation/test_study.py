"""sph-mpi study: error against cost, fitted orders, several varied keys and the Pareto front."""

import csv
import subprocess
import sys

import pytest

from conftest import ROOT

from sph_mpi.errors import CaseError
from sph_mpi.study import PEER_COLUMNS, fitted_order, matched_cost, pareto_front, peer_points, recommendations


def _peers(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=PEER_COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow({c: r.get(c, "") for c in PEER_COLUMNS})
    return path


PEER = {"case": "taylor_green_2d", "primary": "error_l1", "code": "Peer", "setting": "s", "particles": 1,
        "steps": 1, "source": "test"}


def _study(tmp_path, *args, timeout=900):
    out = tmp_path / "study"
    r = subprocess.run([sys.executable, "-m", "sph_mpi", "study", *args, "--output", str(out)],
                       capture_output=True, text=True, cwd=ROOT, timeout=timeout)
    return r, out


@pytest.mark.mpi
def test_taylor_green_error_falls_with_resolution_at_a_fitted_order(tmp_path):
    peers = _peers(tmp_path / "peers.csv", [  # a peer's point at t = 0.5 is drawn; one at t = 2 is not
        {**PEER, "time_end": 0.5, "resolution": 25, "core_seconds": 40.0, "error_primary": 0.05},
        {**PEER, "time_end": 2.0, "resolution": 26, "core_seconds": 40.0, "error_primary": 0.05}])
    r, out = _study(tmp_path, "taylor_green_2d", "--resolution", "16,24,32", "--set", "time.end=0.5",
                    "--set", "output.every=0.25", "--peers", str(peers))
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader(open(out / "study.csv")))
    assert [int(x["resolution"]) for x in rows] == [16, 24, 32]
    assert all(x["status"] == "completed" for x in rows)
    e = [float(x["error_primary"]) for x in rows]
    assert e == [float(x["error_l1"]) for x in rows]  # Taylor-Green's primary error: the L1 of |u|
    assert e[0] > e[1] > e[2] and e[2] < 0.02, e
    for x in rows:  # cost in core-seconds of stepping, set-up and compilation apart
        assert float(x["core_seconds"]) == pytest.approx(float(x["stepping_seconds"]) * int(x["ranks"]), rel=1e-3)
        assert float(x["setup_seconds"]) >= 0 and int(x["particle_steps"]) == int(x["particles"]) * int(x["steps"])
    md = (out / "study.md").read_text()
    assert "primary error is `error_l1`" in md and "- all: p = " in md and "## Pareto front" in md
    assert (out / "error_vs_cost.png").stat().st_size > 10000
    peer_lines = [line for line in md.splitlines() if line.startswith("| Peer |")]
    assert len(peer_lines) == 1 and "| 25 |" in peer_lines[0], md  # the t = 2 point is left out
    cheapest = min((x for x in rows if float(x["error_primary"]) <= 0.05), key=lambda x: float(x["core_seconds"]))
    assert f"resolution {cheapest['resolution']}," in peer_lines[0]
    assert f"| {40.0 / float(cheapest['core_seconds']):.3g} |" in peer_lines[0]


def test_peers_are_those_of_the_case_its_primary_error_and_its_end_time(tmp_path):
    path = _peers(tmp_path / "p.csv", [
        {**PEER, "time_end": 0.5, "resolution": 25, "core_seconds": 4.0, "error_primary": 0.02},
        {**PEER, "time_end": 2.0, "resolution": 25, "core_seconds": 9.0, "error_primary": 0.03},
        {**PEER, "primary": "error_decay", "time_end": 0.5, "resolution": 25, "core_seconds": 4.0,
         "error_primary": 0.01},
        {**PEER, "case": "dam_break_2d", "primary": "error_front_shifted_max", "time_end": "", "resolution": 34,
         "core_seconds": 30.0, "error_primary": 0.06}])
    assert [p["core_seconds"] for p in peer_points(path, "taylor_green_2d", "error_l1", 0.5)] == [4.0]
    assert [p["core_seconds"] for p in peer_points(path, "taylor_green_2d", "error_l1", 2.0)] == [9.0]
    assert len(peer_points(path, "dam_break_2d", "error_front_shifted_max", 0.7225)) == 1  # any end time
    assert peer_points(tmp_path / "absent.csv", "taylor_green_2d", "error_l1", 0.5) == []
    ours = [{"core_seconds": 1.0, "error_primary": 0.05}, {"core_seconds": 3.0, "error_primary": 0.015},
            {"core_seconds": 8.0, "error_primary": 0.004}]
    assert matched_cost({"error_primary": 0.02}, ours)["core_seconds"] == 3.0
    assert matched_cost({"error_primary": 0.001}, ours) is None
    bad = tmp_path / "bad.csv"
    bad.write_text("case,code\ntaylor_green_2d,x\n")
    with pytest.raises(CaseError, match="columns"):
        peer_points(bad, "taylor_green_2d", "error_l1", 0.5)
    _peers(bad, [{**PEER, "time_end": 0.5, "resolution": 25, "core_seconds": "fast", "error_primary": 0.02}])
    with pytest.raises(CaseError, match="not a number"):
        peer_points(bad, "taylor_green_2d", "error_l1", 0.5)


@pytest.mark.mpi
def test_several_varied_keys_run_every_combination_and_name_the_cheapest_setting(tmp_path):
    r, out = _study(tmp_path, "taylor_green_2d", "--resolution", "12,16", "--set", "time.end=0.1",
                    "--set", "output.every=null", "--vary", "physics.kernel=wendland_c2,quintic_spline",
                    "--vary", "physics.shifting={},null")
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader(open(out / "study.csv")))
    assert len(rows) == 8 and {(x["physics.kernel"], x["physics.shifting"]) for x in rows} == {
        (k, s) for k in ("wendland_c2", "quintic_spline") for s in ("{}", "null")}
    md = (out / "study.md").read_text()
    assert md.count("- physics.kernel=") == 4 and "Recommended, per error level" in md


@pytest.mark.mpi
def test_a_case_without_a_reference_says_so(tmp_path):
    r, out = _study(tmp_path, "drop_impact_2d", "--resolution", "8", "--set", "time.end=0.002", timeout=300)
    assert r.returncode == 0, r.stderr
    assert "drop_impact_2d has no reference" in r.stdout
    header = open(out / "study.csv").readline()
    assert "error_" not in header and "core_seconds" in header
    assert not (out / "error_vs_cost.png").exists()


def test_the_fitted_order_its_spread_and_the_extrapolated_floor():
    rows = [{"resolution": r, "error_primary": 2.0 * r**-2.0 + 0.001} for r in (10, 20, 40, 80)]
    o = fitted_order(rows)
    # the floor bends the pairwise orders from 1.8 down to 0.8: too spread for an extrapolation
    assert 1.0 < o["order"] < 2.0 and o["spread"] > 0.5 and o["extrapolated"] is None
    exact = fitted_order([{"resolution": r, "error_primary": 2.0 * r**-2.0} for r in (10, 20, 40)])
    assert exact["order"] == pytest.approx(2.0) and exact["spread"] == pytest.approx(0.0, abs=1e-12)
    assert exact["extrapolated"] == pytest.approx(0.0, abs=1e-15)
    wild = fitted_order([{"resolution": r, "error_primary": e} for r, e in ((16, 0.013), (24, 0.019), (32, 1e-4))])
    assert wild["extrapolated"] is None  # pairwise orders disagree: no extrapolation
    assert fitted_order([{"resolution": 16, "error_primary": 0.1}]) is None


def test_the_pareto_front_keeps_only_runs_no_other_beats_and_recommends_the_cheapest():
    runs = [{"core_seconds": c, "error_primary": e, "name": n} for c, e, n in
            ((1.0, 0.1, "a"), (2.0, 0.2, "b"), (3.0, 0.02, "c"), (4.0, 0.03, "d"), (9.0, 0.005, "e"))]
    front = pareto_front(runs)
    assert [r["name"] for r in front] == ["a", "c", "e"]
    rec = dict((level, r["name"]) for level, r in recommendations(front))
    assert rec[0.3] == rec[0.1] == "a" and rec[0.03] == "c" and rec[0.01] == "e" and 0.003 not in rec
