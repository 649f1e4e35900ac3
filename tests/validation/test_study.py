"""sph-mpi study: a tiny Taylor-Green study whose error falls with resolution."""

import csv
import subprocess
import sys

import pytest

from conftest import ROOT


@pytest.mark.mpi
def test_taylor_green_error_falls_with_resolution(tmp_path):
    out = tmp_path / "study"
    r = subprocess.run([sys.executable, "-m", "sph_mpi", "study", "taylor_green_2d", "--resolution", "16,24,32",
                        "--set", "time.end=0.5", "--set", "output.every=0.25", "--output", str(out)],
                       capture_output=True, text=True, cwd=ROOT, timeout=600)
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader(open(out / "study.csv")))
    assert [int(x["resolution"]) for x in rows] == [16, 24, 32]
    assert all(x["status"] == "completed" for x in rows)
    l1 = [float(x["error_l1"]) for x in rows]
    assert l1[0] > l1[1] > l1[2], l1
    assert l1[2] < 0.02  # 2 % at t = 0.5 from resolution 32
    md = (out / "study.md").read_text()
    assert "Observed order of convergence" in md and "error_l1: 16 -> 24: p = " in md
    assert (out / "error_vs_runtime.png").stat().st_size > 10000


def test_a_case_without_a_reference_says_so(tmp_path):
    out = tmp_path / "study"
    r = subprocess.run([sys.executable, "-m", "sph_mpi", "study", "drop_impact_2d", "--resolution", "8",
                        "--set", "time.end=0.002", "--output", str(out)], capture_output=True, text=True,
                       cwd=ROOT, timeout=300)
    assert r.returncode == 0, r.stderr
    assert "drop_impact_2d has no reference" in r.stdout
    header = open(out / "study.csv").readline()
    assert "error_" not in header and "wall_seconds" in header
    assert not (out / "error_vs_runtime.png").exists()
