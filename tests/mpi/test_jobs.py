"""The Slurm scripts in jobs/, run through stand-in srun and sbatch (srun = mpirun -n $SLURM_NTASKS)."""

import json
import os
import subprocess

import pytest
from conftest import ROOT

pytestmark = pytest.mark.mpi
FAKE = ROOT / "tests" / "mpi" / "fakeslurm"


def sbatch(tmp_path, *args, env=None, timeout=300):
    e = dict(os.environ, PATH=f"{FAKE}:{ROOT / '.venv' / 'bin'}:{os.environ['PATH']}", FAKE_SLURM_DIR=str(tmp_path),
             SPH_MPI_VENV=str(ROOT / ".venv"), **(env or {}))
    r = subprocess.run(["sbatch", *map(str, args)], cwd=ROOT, env=e, capture_output=True, text=True, timeout=timeout)
    return r


def submitted(tmp_path):
    return (tmp_path / "submitted").read_text().splitlines()


def test_run_sbatch_runs_a_case_on_its_tasks(tmp_path):
    out = tmp_path / "run"
    r = sbatch(tmp_path, "--ntasks=2", "jobs/run.sbatch", "poiseuille_2d", "--steps", "5", "-q",
               env={"SPH_MPI_OUTPUT": str(out)})
    assert r.returncode == 0, r.stderr
    s = json.loads((out / "summary.json").read_text())
    assert s["ranks"] == 2 and s["steps"] == 5


def test_restart_chain_resubmits_until_the_case_completes(tmp_path):
    """Each job is cut by the time-limit signal after 4 s; the chain carries on to the end."""
    out = tmp_path / "chain"
    r = sbatch(tmp_path, "jobs/restart_chain.sbatch", "dam_break_2d", out, "--set", "resolution=24", "--set",
               "time.end=1.0", "-q", env={"FAKE_SLURM_SIGNAL_AFTER": "4", "FAKE_NTASKS": "2"}, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    jobs = submitted(tmp_path)
    assert len(jobs) >= 2, jobs   # at least one interruption and one continuation
    assert "interrupted by SIGUSR1" in r.stdout and "continuing from" in r.stdout
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "completed" and abs(s["time"] - 1.0) < 1e-12


def test_restart_chain_stops_at_its_limit(tmp_path):
    out = tmp_path / "chain"
    r = sbatch(tmp_path, "jobs/restart_chain.sbatch", "poiseuille_2d", out, "--steps", "20", "-q",
               env={"SPH_MPI_MAX_CHAIN": "3", "FAKE_NTASKS": "1"})
    assert r.returncode != 0 and "SPH_MPI_MAX_CHAIN reached" in r.stderr
    assert len(submitted(tmp_path)) == 3
    assert json.loads((out / "summary.json").read_text())["steps"] == 60  # 3 jobs x 20 steps, continued


def test_scaling_sbatch_collects_every_summary(tmp_path):
    top = tmp_path / "scaling"
    r = sbatch(tmp_path, "jobs/scaling.sbatch", "poiseuille_2d", "20", "10",
               env={"FAKE_NTASKS": "2", "SPH_MPI_OUTPUT": str(top)})
    assert r.returncode == 0, r.stderr
    for kind in ("strong", "weak"):
        table = (top / f"{kind}.md").read_text()
        assert f"{kind} scaling: poiseuille_2d" in table
        rows = [ln for ln in table.splitlines() if ln.startswith("| 1 |") or ln.startswith("| 2 |")]
        assert len(rows) == 2, table
    weak = json.loads((top / "weak" / "n2" / "summary.json").read_text())
    strong = json.loads((top / "strong" / "n2" / "summary.json").read_text())
    assert weak["particles"] > strong["particles"]
