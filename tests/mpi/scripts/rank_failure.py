"""One rank fails at step 5 of a run: the whole job must end promptly, non-zero.

argv: HOW OUTDIR    HOW = raise (an exception on rank 1) | kill (rank 1 dies of SIGKILL)
"""

import os
import signal
import sys
import time

from mpi4py import MPI

from sph_mpi.case import load_case
from sph_mpi.driver import Simulation
from sph_mpi.errors import install_mpi_excepthook

install_mpi_excepthook()
how, out = sys.argv[1], sys.argv[2]
comm = MPI.COMM_WORLD
sim = Simulation(load_case("dam_break_2d", ["resolution=10"]), comm, out)
sim.initialise()
stage = sim.scheme.stages[-1]
real_run = stage.run


def failing(s):
    if comm.rank == 1 and sim.step == 5:
        with open(os.path.join(out, "failed_at"), "w") as f:
            f.write(repr(time.time()))
        if how == "kill":
            os.kill(os.getpid(), signal.SIGKILL)
        raise RuntimeError("injected failure in the momentum stage")
    real_run(s)


stage.run = failing
sim.run(max_steps=1000)
