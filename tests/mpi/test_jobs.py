"""The Slurm scripts in jobs/, submitted to a real Slurm (``jobs/local_slurm.sh up``; .ci/run starts one).

Where no Slurm controller answers, every test here is skipped and says so: a stand-in scheduler
would pass what a real one refuses (the MPI plugin, the resources a resubmission asks for).
"""

import json
import os
import subprocess
import time
import uuid

import numpy as np
import pytest
from conftest import ROOT, run_cli
from test_output_restart import sorted_fields

pytestmark = pytest.mark.mpi
LOCAL_SLURM = ROOT / "jobs" / "local_slurm.sh"


def _slurm_state() -> str:
    try:
        r = subprocess.run(["sinfo", "-h", "-o", "%T"], capture_output=True, text=True, timeout=20)
    except (OSError, subprocess.TimeoutExpired):
        return ""
    return r.stdout.split()[0] if r.returncode == 0 and r.stdout.split() else ""


@pytest.fixture(scope="module", autouse=True)
def slurm():
    state = _slurm_state()
    if state not in ("idle", "mixed", "allocated", "completing"):
        pytest.skip(f"no Slurm controller answers here (sinfo: {state or 'none'}): "
                    "`sudo bash jobs/local_slurm.sh up` starts one (.ci/run does)")


def _ours() -> bool:
    """Whether this machine's Slurm was set up by jobs/local_slurm.sh (so a test may reconfigure it)."""
    try:
        return os.geteuid() == 0 and "written by sph-mpi" in open("/etc/slurm/slurm.conf").read()
    except OSError:
        return False


def _scontrol(job: str) -> dict:
    r = subprocess.run(["scontrol", "show", "job", "-o", job], capture_output=True, text=True, timeout=30)
    return dict(kv.split("=", 1) for kv in r.stdout.split() if "=" in kv)


def submit(tmp_path, *args, env=None) -> str:
    """``sbatch`` from the repository root, output into tmp_path; the job id."""
    e = dict(os.environ, SPH_MPI_VENV=str(ROOT / ".venv"), **(env or {}))
    r = subprocess.run(["sbatch", "--parsable", f"--output={tmp_path}/%x-%j.out", *map(str, args)], cwd=ROOT,
                       env=e, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    return r.stdout.strip().split(";")[0]


def wait(name_or_id: str, timeout: float, by_name: bool = False) -> None:
    """Until no job of that id (or name: a chain's every job) is pending or running."""
    deadline = time.monotonic() + timeout
    query = ["squeue", "-h", "-o", "%i %T %r", "-n" if by_name else "-j", name_or_id]
    while True:
        r = subprocess.run(query, capture_output=True, text=True, timeout=30)
        if not r.stdout.strip():
            return
        if time.monotonic() > deadline:
            subprocess.run(["scancel", *(["-n", name_or_id] if by_name else [name_or_id])], timeout=30)
            pytest.fail(f"Slurm jobs still queued after {timeout:.0f} s: {r.stdout.strip()}", pytrace=False)
        time.sleep(1)


def finished(tmp_path, job: str, timeout: float = 180) -> tuple[dict, str]:
    wait(job, timeout)
    out = next(tmp_path.glob(f"*-{job}.out"))
    return _scontrol(job), out.read_text()


@pytest.fixture(params=["none", "pmix", "pmi2"])
def mpi_default(request):
    """The site's MpiDefault, set in slurm.conf for the test and put back to Debian's none."""
    if request.param != "none":
        if not _ours():
            pytest.skip("this Slurm was not set up by jobs/local_slurm.sh: its MpiDefault is left alone")
        subprocess.run(["bash", LOCAL_SLURM, "mpi-default", request.param], check=True, capture_output=True,
                       timeout=120)
    yield request.param
    if request.param != "none":
        subprocess.run(["bash", LOCAL_SLURM, "mpi-default", "none"], check=True, capture_output=True, timeout=120)


def test_run_sbatch_starts_its_tasks_whatever_the_mpi_default(tmp_path, mpi_default):
    out = tmp_path / "run"
    job = submit(tmp_path, "--ntasks=2", "jobs/run.sbatch", "poiseuille_2d", "--steps", "5", "-q",
                 env={"SPH_MPI_OUTPUT": str(out)})
    info, log = finished(tmp_path, job)
    assert info["JobState"] == "COMPLETED", log
    assert "sph_launch: srun --mpi=pmix" in log  # named on the srun line, whatever MpiDefault says
    s = json.loads((out / "summary.json").read_text())
    assert s["ranks"] == 2 and s["steps"] == 5


def test_run_sbatch_falls_back_to_mpirun_inside_the_allocation(tmp_path):
    out = tmp_path / "run"
    job = submit(tmp_path, "--ntasks=2", "jobs/run.sbatch", "poiseuille_2d", "--steps", "5", "-q",
                 env={"SPH_MPI_OUTPUT": str(out), "SPH_MPI_LAUNCH": "mpirun"})
    info, log = finished(tmp_path, job)
    assert info["JobState"] == "COMPLETED", log
    assert json.loads((out / "summary.json").read_text())["ranks"] == 2


def test_a_bad_case_fails_the_job_within_a_minute_with_the_case_error_in_its_output(tmp_path):
    t0 = time.monotonic()
    job = submit(tmp_path, "--ntasks=2", "jobs/run.sbatch", "no_such_case", env={"SPH_MPI_OUTPUT": str(tmp_path / "x")})
    info, log = finished(tmp_path, job, timeout=60)
    assert time.monotonic() - t0 < 60
    assert info["JobState"] == "FAILED" and info["ExitCode"] == "2:0", info
    errors = [ln for ln in log.splitlines() if ln.startswith("sph-mpi:")]
    # one line, from rank 0 only; it ends with the closest bundled name, or the list of them
    assert len(errors) == 1, log
    assert errors[0].startswith("sph-mpi: case error: no case file or bundled case named 'no_such_case' ("), log


def test_scaling_sbatch_collects_every_summary(tmp_path):
    top = tmp_path / "scaling"
    job = submit(tmp_path, "--ntasks=2", "jobs/scaling.sbatch", "poiseuille_2d", "20", "10",
                 env={"SPH_MPI_OUTPUT": str(top)})
    info, log = finished(tmp_path, job, timeout=300)
    assert info["JobState"] == "COMPLETED", log
    for kind in ("strong", "weak"):
        table = (top / f"{kind}.md").read_text()
        assert f"{kind} scaling: poiseuille_2d" in table
        rows = [ln for ln in table.splitlines() if ln.startswith("| 1 |") or ln.startswith("| 2 |")]
        assert len(rows) == 2, table
    weak = json.loads((top / "weak" / "n2" / "summary.json").read_text())
    strong = json.loads((top / "strong" / "n2" / "summary.json").read_text())
    assert weak["particles"] > strong["particles"] and strong["ranks"] == 2


# The dam break long after its front has hit the far wall (T = 58): in its former setting (no-slip
# walls with alpha 0.25 on them, tension on), which holds every particle in the tank that long
# (measured to t = 13 s on 2 ranks).
CHAIN_CASE = ["dam_break_2d", "--set", "resolution=40", "--set", "time.end=13.0", "--set", "output.every=1.0",
              "--set", "physics.walls.slip=no_slip", "--set", "physics.viscosity.alpha=0.25",
              "--set", "physics.eos.tension=true"]


def test_a_chain_cut_by_its_time_limit_keeps_its_resources_and_ends_bitwise_equal_to_one_run(tmp_path):
    """A 1-minute limit with SIGUSR1 25 s before it: each job checkpoints on the signal and
    resubmits itself with the chain's 2 tasks (the script asks for 4: a 2-CPU node would never
    run that) until the case completes; the end equals one uninterrupted 2-rank run bit for bit.

    Slurm's controller looks at time limits every 30 s and sends a job's signal at the first look
    that finds it within the lead plus 30 s of its end: here 5 to 35 s after the job starts (not
    sooner: a signal sent before the job step has started is lost). Each job thus steps at most
    35 s. To t = 6.5 s the case stepped 47 s on 2 quiet cores, a chain of two jobs (this test
    failed so once); to t = 13 s it steps about twice that, so the chain has at least three jobs."""
    name = f"chain-{uuid.uuid4().hex[:8]}"
    out = tmp_path / "chain"
    submit(tmp_path, "--ntasks=2", "--time=1", f"--job-name={name}", "jobs/restart_chain.sbatch", *CHAIN_CASE[:1],
           out, *CHAIN_CASE[1:], "-q", env={"SBATCH_SIGNAL": "USR1@25"})
    wait(name, timeout=600, by_name=True)
    logs = sorted(tmp_path.glob(f"{name}-*.out"), key=lambda p: int(p.stem.rsplit("-", 1)[1]))
    text = "\n".join(p.read_text() for p in logs)
    assert len(logs) >= 3, text  # at least two cuts by the signal
    for p in logs:
        info = _scontrol(p.stem.rsplit("-", 1)[1])
        if info:  # (finished jobs stay known to the controller for MinJobAge)
            assert info["NumTasks"] == "2" and info["TimeLimit"] == "00:01:00", info
            assert info["JobState"] == "COMPLETED", (info, text)
    assert text.count("interrupted by SIGUSR1") >= 2 and "continuing from" in text, text
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "completed" and s["time"] == 13.0 and s["ranks"] == 2

    whole = tmp_path / "whole"
    run_cli(2, *CHAIN_CASE, "--output", whole, "-q", timeout=400)
    last = f"checkpoint_{s['steps']:06d}.h5"
    a, fa = sorted_fields(whole / last)
    b, fb = sorted_fields(out / last)
    assert a.time == b.time and a.attrs["dt"] == b.attrs["dt"]
    for k in fa:
        assert np.array_equal(fa[k], fb[k]), k
    # every scheduled snapshot, equal (the chain has one more where each job was cut)
    snaps = sorted(p.name for p in whole.glob("snapshot_*.h5"))
    assert set(snaps) <= {p.name for p in out.glob("snapshot_*.h5")}
    for name in snaps:
        _, sa = sorted_fields(whole / name)
        _, sb = sorted_fields(out / name)
        assert all(np.array_equal(sa[k], sb[k]) for k in sa), name


def test_a_chain_stops_at_its_limit(tmp_path):
    out = tmp_path / "chain"
    name = f"chain-{uuid.uuid4().hex[:8]}"
    submit(tmp_path, "--ntasks=1", f"--job-name={name}", "jobs/restart_chain.sbatch", "poiseuille_2d", out,
           "--steps", "20", "-q", env={"SPH_MPI_MAX_CHAIN": "3"})
    wait(name, timeout=300, by_name=True)
    logs = sorted(tmp_path.glob(f"{name}-*.out"))
    assert len(logs) == 3
    assert "SPH_MPI_MAX_CHAIN reached" in "".join(p.read_text() for p in logs)
    assert json.loads((out / "summary.json").read_text())["steps"] == 60  # 3 jobs x 20 steps, continued


def test_a_chain_refuses_a_signal_that_would_not_fit_the_next_jobs_limit(tmp_path):
    """--signal on sbatch's command line reaches the first job only (Slurm tells no job its
    signal): with this script's USR1@180 in a 1-minute limit the next job could not step, so the
    chain stops with the remedy instead of resubmitting."""
    name = f"chain-{uuid.uuid4().hex[:8]}"
    job = submit(tmp_path, "--ntasks=1", "--time=1", "--signal=USR1@40", f"--job-name={name}",
                 "jobs/restart_chain.sbatch", "poiseuille_2d", tmp_path / "chain", "--steps", "5", "-q")
    info, log = finished(tmp_path, job)
    wait(name, timeout=60, by_name=True)
    assert info["JobState"] == "FAILED" and "SBATCH_SIGNAL=USR1@SECONDS" in log, log
    assert len(list(tmp_path.glob(f"{name}-*.out"))) == 1
