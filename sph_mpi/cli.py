"""The ``sph-mpi`` command.

    mpirun -n N sph-mpi CASE [--output DIR] [--steps N] [--set KEY=VALUE]... [--check]
                             [--restart checkpoint_NNNNNN.h5]
    sph-mpi plot OUTPUT_DIR [--field F] [--step N] [--out FILE.png]
    sph-mpi study CASE --resolution R1,R2,... [--ranks 1,2] [--vary KEY=V1,V2] --output DIR
    sph-mpi stability --output DIR [--only NAME,...]
    sph-mpi report --output DIR [--size laptop|full] [--only CASE,...] [--jobs N]

CASE is a YAML file or the name of a bundled case (``sph-mpi --list`` shows them). Exit status:
0 done, 1 internal or I/O error, 2 bad case or command line (one line on stderr naming the
key), 3 stopped by the instability watchdog.
"""

from __future__ import annotations

import argparse
import os
import sys

from . import plot, stability, study, validation_report  # noqa: F401 - each registers its subcommand
from .commands import SUBCOMMANDS, Parser
from .errors import EXIT_CASE, EXIT_UNSTABLE, CaseError, UnstableError, install_mpi_excepthook
from .runs import describe


def run_parser() -> argparse.ArgumentParser:
    p = Parser(prog="sph-mpi", description="Run an SPH case (under mpirun for several ranks).")
    p.add_argument("case", nargs="?", help="case file (YAML) or name of a bundled case")
    p.add_argument("--output", "-o", metavar="DIR", help="output folder (default runs/CASE_NAME)")
    p.add_argument("--steps", type=int, metavar="N", help="run N steps from where the run starts, then stop")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override a case key, e.g. --set resolution=40 --set physics.viscosity.alpha=0.05")
    p.add_argument("--restart", metavar="FILE",
                   help="continue from a checkpoint (on any number of ranks); physics must not change")
    p.add_argument("--overwrite", action="store_true",
                   help="replace the snapshots and checkpoints of an earlier run in the output folder")
    p.add_argument("--check", action="store_true",
                   help="validate the case and print the stages and fields the run would use; run nothing")
    p.add_argument("--threads", type=int, default=1, metavar="T",
                   help="numba threads per rank (default 1: one rank per core)")
    p.add_argument("--list", action="store_true", help="list the bundled cases")
    p.add_argument("--quiet", "-q", action="store_true", help="no progress lines")
    return p


def _world():
    from mpi4py import MPI

    return MPI.COMM_WORLD


def _comm():
    """COMM_WORLD, refused when the batch system started more tasks than MPI joined."""
    comm = _world()
    # srun with an MPI plugin the library does not speak starts N singletons (MPICH does; Open
    # MPI refuses): N copies of one run would write into one folder
    step_tasks = os.environ.get("SLURM_STEP_NUM_TASKS", "1")
    if comm.size == 1 and step_tasks.isdigit() and int(step_tasks) > 1:
        raise CaseError(f"srun started {step_tasks} tasks but MPI sees 1 rank: srun's MPI plugin does not "
                        "fit this MPI library (set SPH_MPI_LAUNCH; jobs/README.md)")
    return comm


def _say(comm, *lines, file=None):
    if comm.rank == 0:
        print(*lines, sep="\n", file=file or sys.stdout, flush=True)


def run_main(argv) -> int:
    args = run_parser().parse_args(argv)
    # A batch system's stop signal can come while the run is still being set up (MPI, numba and
    # the case loading on a busy node take seconds): from here on it is recorded, not fatal, and
    # the run acts on it after its first step (below).
    from . import signals

    early: list[int] = []
    signals.catch(lambda signum, frame: early.append(int(signum)))
    comm = _comm()
    from .log import setup_logging

    setup_logging(comm.rank, comm.size)
    if comm.rank == 0:
        from . import compilation
        from .log import get_logger

        compilation.announce(get_logger("cli").info)
    if args.list:
        from sph_mpi.cases import bundled_cases

        _say(comm, *[f"{name:24s} {path}" for name, path in bundled_cases().items()])
        return 0
    if not args.case:
        print("sph-mpi: error: no case given (a YAML file or a bundled case name; see sph-mpi --list)",
              file=sys.stderr)
        return EXIT_CASE
    import numba

    if args.threads < 1:
        raise CaseError(f"--threads must be >= 1, not {args.threads}")
    threads = min(args.threads, numba.config.NUMBA_NUM_THREADS)
    if threads < args.threads:  # never fewer threads than asked for without a word
        from .log import get_logger

        get_logger("cli").warning("--threads %d: this rank may run on %d core(s) only (its CPU affinity; under "
                                  "mpirun give each rank its cores: --map-by slot:PE=%d, or --bind-to none): "
                                  "running %d thread(s)", args.threads, threads, args.threads, threads)
    numba.set_num_threads(threads)
    if args.steps is not None and args.steps < 0:
        raise CaseError(f"--steps must be >= 0, not {args.steps}")

    from .case import load_case
    from .driver import Simulation
    from .run_folder import output_fields
    from .scheme import build_scheme

    case = load_case(args.case, args.set)
    if args.check:
        scheme = build_scheme(case)
        output_fields(case, scheme)
        _say(comm, *describe(case, scheme))
        return 0
    if args.restart and not os.path.isfile(args.restart):
        raise CaseError(f"--restart: no such file: {args.restart}")
    output = args.output or (os.path.dirname(os.path.abspath(args.restart)) if args.restart
                             else f"runs/{case['name']}")
    sim = Simulation(case, comm, output, overwrite=args.overwrite)
    if args.quiet:
        import logging

        logging.getLogger("sph_mpi").setLevel(logging.WARNING)
    # A batch system's stop signal reaches every rank, not all at once: a rank whose run has
    # already stopped (and checkpointed) must not be killed by its own copy arriving late.
    def remember(signum, frame):  # before or after the stepping loop: recorded, acted on by all ranks
        sim._signal_seen = int(signum)

    signals.catch(remember)
    if early:
        sim._signal_seen = early[-1]
    if args.restart:
        sim.restore(args.restart)
    else:
        sim.initialise()
    s = sim.run(args.steps)
    signals.ignore()  # the checkpoint and summary are written
    _say(comm, summary_paragraph(s, output))
    return 0


def summary_paragraph(s: dict, output: str) -> str:
    rate = s["particle_steps_per_second"]
    rate_txt = f"{rate:.3g} particle-steps/s" if rate else "no steps timed"
    bal = (f" Load imbalance {s['load_imbalance']:.3f} (max/mean), {s['rebalances']} rebalance(s); "
           f"ghosts {100 * s['ghost_fraction']:.1f}% of particles." if s["ranks"] > 1 else "")
    return (f"{s['case']}: {s['status']}, {s['steps_this_run']} steps to t = {s['time']:.5g} s in "
            f"{s['wall_seconds']:.1f} s on {s['ranks']} rank(s) ({s['particles']} particles: "
            f"{s['fluid_particles']} fluid, {s['wall_particles']} wall"
            f"{', ' + str(s['solid_particles']) + ' solid' if s.get('solid_particles') else ''}"
            f"{', ' + str(s['sink_particles']) + ' sink' if s.get('sink_particles') else ''}; {rate_txt}).{bal} "
            f"{len(s['snapshots'])} snapshot(s) and summary.json in {output}.")


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    install_mpi_excepthook()
    try:
        if argv and argv[0] in SUBCOMMANDS:
            return SUBCOMMANDS[argv[0]](argv[1:])
        return run_main(argv)
    except UnstableError as exc:
        # The ranks stopped together (the verdict travels in the per-step Allreduce).
        if _world().rank == 0:
            print(f"sph-mpi: unstable: {exc}", file=sys.stderr, flush=True)
        return EXIT_UNSTABLE
    except CaseError as exc:
        # Every rank validated the same case and reached the same verdict: rank 0 says it once.
        if _world().rank == 0:
            print(f"sph-mpi: case error: {exc}", file=sys.stderr, flush=True)
        return EXIT_CASE
    except FileNotFoundError as exc:
        # A missing file is seen by the rank that looked for it, not necessarily by all: on
        # several ranks the others may be waiting for it in a collective call, so end the job.
        comm = _world()
        where = f"rank {comm.rank}: " if comm.size > 1 else ""
        print(f"sph-mpi: {where}error: {exc}", file=sys.stderr, flush=True)
        if comm.size > 1:
            comm.Abort(1)
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
