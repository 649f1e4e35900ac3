"""Case files: validation with key paths, close matches, --set, safe YAML, bundled cases."""

import json
import os
import subprocess
import sys

import pytest
import yaml

from sph_mpi.case import apply_overrides, dump_case, find_case, load_case, parse_yaml, validate
from sph_mpi.cases import bundled_cases
from sph_mpi.errors import CaseError


def base():
    return yaml.safe_load(find_case("dam_break_2d").read_text())


@pytest.mark.parametrize("name", sorted(bundled_cases()))
def test_every_bundled_case_validates_and_round_trips(name):
    case = load_case(name)
    assert case["name"] == name
    assert isinstance(case["resolution"], int)
    again = validate(yaml.safe_load(dump_case(case)))  # the resolved case saved with a run reloads as is
    assert again == case


@pytest.mark.parametrize("edit,message", [
    (lambda d: d["physics"]["viscosity"].update(alpah=0.1),
     "physics.viscosity.alpah: unknown key (did you mean 'alpha'?)"),
    (lambda d: d.update(resolutoin=3), "resolutoin: unknown key (did you mean 'resolution'?)"),
    (lambda d: d["physics"].update(kernel="wendland_c3"), "physics.kernel: 'wendland_c3' is not one of"),
    (lambda d: d["physics"]["eos"].update(c0=-1.0), "physics.eos.c0: must be > 0 (got -1.0)"),
    (lambda d: d["physics"]["eos"].update(c0="fast"), "physics.eos.c0: must be a finite number, not 'fast'"),
    (lambda d: d.update(resolution=2.5), "resolution: must be an integer, not 2.5"),
    (lambda d: d["time"].pop("end"), "time.end: is required"),
    (lambda d: d["domain"].update(lo=[0.0]), "domain.lo: must have 2 entries (one per dimension), not 1"),
    (lambda d: d["time"].update(cfl=1.5), "time.cfl: must be in (0, 1] (got 1.5)"),
    (lambda d: d["particles"][0].update(type="fluid_blok"),
     "particles[0].type: unknown builder 'fluid_blok' (did you mean 'fluid_block'?)"),
    (lambda d: d["particles"][1].update(sides=["x-", "w+"]), "particles[1].sides: 'w+' is not a side"),
    (lambda d: d["particles"][0].update(hi=[1.0, 6.0]),
     "particles[0].hi[1]: 6.0 lies outside the domain [-0.3, 4.3]"),
    (lambda d: d["physics"].update(density="summation"), "physics.delta_sph: density diffusion needs"),
    (lambda d: d["domain"].update(hi=[4.3, -1.0]), "domain.hi[1]: must be > domain.lo[1]"),
    (lambda d: d["physics"].update(gravity=[0.0, float("nan")]), "physics.gravity[1]: must be a finite number"),
    (lambda d: d["particles"][0].update(material="oil"),
     "particles[0].material: no material named 'oil' (the case has no materials: section)"),
    (lambda d: (d.update(materials={"oil": {"rho0": 800.0}}), d["particles"][0].update(material="oli")),
     "particles[0].material: no material named 'oli' (did you mean 'oil'?)"),
    (lambda d: d.update(materials={"oil": {"rho0": -1.0}}), "materials.oil.rho0: must be > 0 (got -1.0)"),
    (lambda d: d.update(materials={"oil": {"rho": 800.0}}), "materials.oil.rho: unknown key (did you mean 'rho0'?)"),
    (lambda d: d.update(materials=[1, 2]), "materials: must be a mapping of names to entries"),
    (lambda d: (d.update(materials={"oil": {"rho0": 800.0}}), d["physics"].pop("delta_sph"),
                d["physics"].update(density="summation")), "physics.density: summation (rho = sum_j m_j W) mixes"),
    (lambda d: d.update(precision="float16"), "precision: 'float16' is not one of float64, float32"),
])
def test_bad_values_name_their_key_path(edit, message):
    d = base()
    edit(d)
    with pytest.raises(CaseError) as err:
        validate(d)
    assert message in str(err.value)
    assert "\n" not in str(err.value)


def test_periodic_box_must_hold_the_kernel_support_twice():
    d = yaml.safe_load(find_case("taylor_green_2d").read_text())
    d["resolution"] = 4
    with pytest.raises(CaseError, match="resolution: too coarse"):
        validate(d)


def test_set_overrides_any_key_and_rejects_unknown_ones():
    d = apply_overrides(base(), ["resolution=40", "physics.eos.c0=50", "particles.0.hi=[1.0, 1.5]",
                                 "physics.viscosity.alpha=0.2", "time.dt=1e-4"])
    case = validate(d)
    assert case["resolution"] == 40 and case["physics"]["eos"]["c0"] == 50.0
    assert case["particles"][0]["hi"] == [1.0, 1.5] and case["time"]["dt"] == 1e-4
    with pytest.raises(CaseError, match=r"physics\.eos\.co: unknown key \(did you mean 'c0'\?\)"):
        apply_overrides(base(), ["physics.eos.co=3"])
    with pytest.raises(CaseError, match="expected KEY=VALUE"):
        apply_overrides(base(), ["resolution"])
    with pytest.raises(CaseError, match="no list entry 7"):
        apply_overrides(base(), ["particles.7.lo=[0, 0]"])


def test_material_codes_follow_the_case_and_a_set_reaches_a_material():
    from sph_mpi.materials import material_table

    case = load_case("two_layer_tank_2d", ["materials.light.c0=40"])
    table = material_table(case)
    assert table.names == ("physics.eos", "light") and table.several
    assert table.rho0.tolist() == [1000.0, 500.0] and table.c0.tolist() == [31.32, 40.0]
    assert not material_table(load_case("dam_break_2d")).several  # one liquid: no material field
    assert "materials" not in load_case("dam_break_2d")  # and no key in its resolved case


def test_yaml_is_read_safely():
    with pytest.raises(CaseError, match="not valid YAML"):
        parse_yaml("name: !!python/object/apply:os.system ['echo pwned']\n")
    with pytest.raises(CaseError, match="not valid YAML at line 2"):
        parse_yaml("name: a\n  dim: [2\n")
    with pytest.raises(CaseError, match="duplicate key 'dim'"):
        parse_yaml("dim: 2\ndim: 3\n")


def test_unknown_case_names_the_closest_bundled_one():
    with pytest.raises(CaseError, match="did you mean 'dam_break_2d'"):
        find_case("dam_brake_2d")
    with pytest.raises(CaseError, match="no such case file: missing.yaml"):
        find_case("missing.yaml")


def _cli(*args, cwd):
    return subprocess.run([sys.executable, "-m", "sph_mpi", *args], capture_output=True, text=True, cwd=cwd,
                          timeout=120)


@pytest.mark.parametrize("probe, message", [
    ({"type": "point"}, "probes.p.at: is required for a point probe"),
    ({"type": "force", "from": [4.0, 0.0]}, "probes.p.to: is required for a force probe"),
    ({"type": "force", "from": [4.0, 0.0], "to": [4.0, 0.0]}, "probes.p.to: must differ from 'from'"),
    ({"type": "gauge", "x": 1.0, "at": [1.0]}, "probes.p.at: "),
    ({"type": "sensor"}, "probes.p.from: is required for a sensor probe"),
    ({"type": "tracer"}, "probes.p.at: is required for a tracer probe"),
    ({"type": "tracker"}, "probes.p.type: 'tracker' is not one of"),
])
def test_a_bad_probe_names_its_key(probe, message):
    d = parse_yaml(dump_case(load_case("dam_break_2d")))
    d["probes"] = {"p": probe}
    with pytest.raises(CaseError, match=message.replace("(", r"\(").replace(".", r"\.")):
        validate(d)


def test_a_probe_of_a_field_the_scene_lacks_is_refused_with_what_it_has():
    from sph_mpi.probes import build_probes
    from sph_mpi.scheme import build_scheme

    case = load_case("dam_break_2d", ["probes.p.type=point", "probes.p.at=[1.0, 1.0]", "probes.p.field=internal_energy"])
    with pytest.raises(CaseError, match="probes.p.field: this scene has no field 'internal_energy' .*pressure"):
        build_probes(case, build_scheme(case).fields)
    case = load_case("dam_break_2d", ["probes.p.type=point", "probes.p.at=[1.0, 1.0]", "probes.p.field=velocity"])
    with pytest.raises(CaseError, match="name one of velocity.x .. velocity.y"):
        build_probes(case, build_scheme(case).fields)


def test_tasks_started_as_singletons_are_refused_before_anything_is_written(tmp_path):
    """srun with a plugin the MPI library does not speak starts N singletons (MPICH does): each
    would write the same run into one folder."""
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, "-m", "sph_mpi", "poiseuille_2d", "--output", str(out)], capture_output=True,
                       text=True, cwd=tmp_path, timeout=120, env={**os.environ, "SLURM_STEP_NUM_TASKS": "4"})
    assert r.returncode == 2 and not out.exists()
    assert r.stderr.strip().splitlines() == ["sph-mpi: case error: srun started 4 tasks but MPI sees 1 rank: srun's "
                                             "MPI plugin does not fit this MPI library (set SPH_MPI_LAUNCH; jobs/README.md)"]


def test_cli_bad_case_is_one_line_exit_2_and_writes_nothing(tmp_path):
    bad = tmp_path / "bad.yaml"
    d = base()
    d["physics"]["viscosity"]["alpah"] = 0.1
    bad.write_text(yaml.safe_dump(d))
    out = tmp_path / "out"
    r = _cli(str(bad), "--output", str(out), cwd=tmp_path)
    assert r.returncode == 2
    assert r.stderr.strip().splitlines() == [
        "sph-mpi: case error: physics.viscosity.alpah: unknown key (did you mean 'alpha'?)"]
    assert not out.exists()
    r = _cli("dam_break_2d", "--set", "physics.eos.c0=0", "--output", str(out), cwd=tmp_path)
    assert r.returncode == 2 and "physics.eos.c0: must be > 0" in r.stderr and not out.exists()
    r = _cli("dam_break_2d", "--stepz", "3", cwd=tmp_path)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1
    r = _cli("nothere.yaml", cwd=tmp_path)
    assert r.returncode == 2 and "no such case file: nothere.yaml" in r.stderr
    (tmp_path / "afile").write_text("")
    for cmd in (["study", "dam_break_2d", "--resolution", "10"], ["stability"]):
        r = _cli(*cmd, "--output", str(tmp_path / "afile" / "x"), cwd=tmp_path)
        assert r.returncode == 2 and r.stderr.strip().splitlines() == [
            f"sph-mpi: case error: --output: cannot write to {tmp_path / 'afile' / 'x'}: Not a directory"], r.stderr


def test_more_threads_than_the_rank_may_use_are_said_and_capped(tmp_path):
    """A rank bound to one core (Open MPI binds one or two ranks to a core each) finds one numba
    thread: --threads 2 runs one, says so, and the summary records it."""
    out = tmp_path / "run"
    r = subprocess.run([sys.executable, "-m", "sph_mpi", "poiseuille_2d", "--threads", "2", "--steps", "1", "--output",
                        str(out), "-q"], capture_output=True, text=True, cwd=tmp_path, timeout=120,
                       env={**os.environ, "NUMBA_NUM_THREADS": "1"})
    assert r.returncode == 0, r.stderr
    assert "--threads 2: this rank may run on 1 core(s) only" in r.stderr and "running 1 thread(s)" in r.stderr
    assert json.loads((out / "summary.json").read_text())["threads"] == 1
    r = _cli("poiseuille_2d", "--threads", "0", cwd=tmp_path)
    assert r.returncode == 2 and r.stderr.strip() == "sph-mpi: case error: --threads must be >= 1, not 0"


@pytest.mark.parametrize("name", ["standing_wave_2d", "dam_break_3d"])
def test_check_counts_the_particles_a_run_builds_without_building_them(tmp_path, name):
    r = _cli(name, "--check", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    counted = r.stdout.splitlines()[1]
    out = tmp_path / "run"
    r = _cli(name, "--steps", "0", "--output", str(out), "-q", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    s = json.loads((out / "summary.json").read_text())
    assert counted == f"particles: {s['fluid_particles']} fluid, {s['wall_particles']} wall"
    # a resolution no machine could hold is still only counted (it would need terabytes to build)
    r = _cli("dam_break_2d", "--check", "--set", "resolution=100000", cwd=tmp_path)
    assert r.returncode == 0 and "particles: 20000000000 fluid, 3600018 wall" in r.stdout, r.stderr


def _limited(gib):
    """A child process that cannot map more than ``gib`` GiB: any large allocation fails in it."""
    import resource

    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (gib << 30, gib << 30))
    return limit


@pytest.mark.parametrize("name", sorted(bundled_cases()))
def test_an_absurd_resolution_is_refused_before_anything_large_is_allocated(tmp_path, name):
    """resolution 1e9 (a typo): one case-error line and exit 2, under a 3 GiB address-space limit
    (it once ended in a numpy MemoryError from a builder counting its wall lattice, and an int64
    particle count that overflowed to a negative number)."""
    out = tmp_path / "run"
    cmd = [sys.executable, "-m", "sph_mpi", name, "--set", "resolution=1000000000", "--output", str(out)]
    r = subprocess.run(cmd,
                       capture_output=True, text=True, cwd=tmp_path, timeout=120, preexec_fn=_limited(3))
    said = [line for line in r.stderr.splitlines() if line.startswith("sph-mpi:")]
    assert r.returncode == 2 and len(said) == 1, r.stderr
    assert said[0].startswith("sph-mpi: case error: resolution 1000000000 gives ")
    assert " particles: at least " in said[0]
    assert "Traceback" not in r.stderr and not out.exists()


@pytest.mark.parametrize("name", ["sedov_2d", "oscillating_plate_2d", "elastic_gate_2d"])
def test_float32_is_refused_beyond_the_liquids_it_was_measured_on(name):
    """A gas, a solid, a coupled structure: float32 was not validated there, so it is one line, not a run."""
    with pytest.raises(CaseError, match="precision: float32 is measured for liquids only"):
        load_case(name, ["precision=float32"])
    assert load_case("dam_break_2d", ["precision=float32"])["precision"] == "float32"
