"""Partition, migration and halo exchange on hand-built fixtures (2, 3, 4 ranks)."""

import time

import pytest
from conftest import run_script

pytestmark = pytest.mark.mpi


@pytest.mark.parametrize("ranks", [1, 2, 3, 4])
@pytest.mark.parametrize("periodic", ["1", "0"], ids=["periodic-x", "open"])
def test_every_neighbour_within_radius_is_present(ranks, periodic):
    r = run_script(ranks, "halo_migration.py", periodic, "0.07")
    assert f"OK ranks={ranks}" in r.stdout
    imbalance = float(r.stdout.split("imbalance=")[1].split()[0])
    assert imbalance <= 1.05, r.stdout


@pytest.mark.parametrize("how", ["raise", "kill"])
def test_a_failing_rank_ends_the_job_within_10_s(tmp_path, how):
    r = run_script(2, "rank_failure.py", how, tmp_path, check=False, timeout=60)
    ended = time.time()
    assert r.returncode != 0
    if how == "raise":
        assert "rank 1" in r.stderr and "injected failure" in r.stderr
    failed_at = float((tmp_path / "failed_at").read_text())
    assert ended - failed_at < 10.0, ended - failed_at
