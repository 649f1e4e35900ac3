"""Snapshot write bandwidth against dd on the same disk, and the share of a run spent writing.

    mpirun -n 2 .venv/bin/python benchmarks/io_bandwidth.py [--particles 1000000] [--dir DIR]
        [--repeats 5] [--case dam_break_2d]

1. A snapshot of ``--particles`` particles with the fields of a 2D WCSPH run (id, position,
   velocity, density, pressure, mass, kind: 65 bytes per particle) is written collectively
   (sph_mpi.io.write_snapshot) ``--repeats`` times; the best time gives the bandwidth. The same
   number of bytes is written by ``dd`` into the same folder. Both are measured twice: into the
   page cache (what a run normally pays) and forced to disk (dd conv=fdatasync; the snapshot
   followed by fsync), so that like is compared with like.
2. The bundled case is run at its default output cadence on this communicator; the fraction of
   the stepping time spent in snapshot output is read from its summary.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from mpi4py import MPI

from sph_mpi.io import slab, write_snapshot


def fields(n, rank, size):
    a, b = slab(n, rank, size)
    k = b - a
    rng = np.random.default_rng(rank)
    return {"id": np.arange(a, b, dtype=np.int64), "position": rng.random((k, 2)), "velocity": rng.random((k, 2)),
            "density": rng.random(k), "pressure": rng.random(k), "mass": rng.random(k),
            "kind": np.zeros(k, np.int8)}


def dd(path, nbytes, sync):
    mb = max(1, nbytes // 2**20)
    cmd = ["dd", "if=/dev/zero", f"of={path}", "bs=1M", f"count={mb}"] + (["conv=fdatasync"] if sync else [])
    t = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True)
    el = time.perf_counter() - t
    os.remove(path)
    return mb * 2**20 / el


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--particles", type=int, default=1_000_000)
    p.add_argument("--dir", default=None, help="folder on the disk to measure (default: a temp folder here)")
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--case", default="dam_break_2d")
    a = p.parse_args(argv)
    comm = MPI.COMM_WORLD
    d = a.dir or (tempfile.mkdtemp(prefix="sph_io_", dir=".") if comm.rank == 0 else None)
    d = comm.bcast(d)
    f = fields(a.particles, comm.rank, comm.size)
    nbytes = comm.allreduce(sum(v.nbytes for v in f.values()))
    results = {}
    for sync in (False, True):
        best = np.inf
        for r in range(a.repeats):
            path = os.path.join(d, f"bench_{r}.h5")
            comm.Barrier()
            t = time.perf_counter()
            write_snapshot(comm, path, f, step=r, time=0.0, dim=2)
            if sync and comm.rank == 0:
                fd = os.open(path, os.O_RDONLY)
                os.fsync(fd)
                os.close(fd)
            comm.Barrier()
            best = min(best, time.perf_counter() - t)
            if comm.rank == 0:
                os.remove(path)
        dd_bw = max(dd(os.path.join(d, "dd.bin"), nbytes, sync) for _ in range(a.repeats)) if comm.rank == 0 else None
        results["disk" if sync else "page_cache"] = {"snapshot_MBps": nbytes / best / 1e6,
                                                      "dd_MBps": dd_bw / 1e6 if dd_bw else None}
    # share of run time spent writing at the case's default cadence
    share = None
    if comm.rank == 0:
        out = os.path.join(d, "run")
    else:
        out = None
    out = comm.bcast(out)
    from sph_mpi.case import load_case
    from sph_mpi.driver import Simulation

    sim = Simulation(load_case(a.case), comm, out)
    sim.initialise()
    s = sim.run()
    share = s["stage_seconds"].get("output", 0.0) / s["stepping_seconds"]
    if comm.rank == 0:
        for v in results.values():
            v["ratio"] = v["snapshot_MBps"] / v["dd_MBps"]
        print(f"{a.particles} particles ({nbytes / 1e6:.1f} MB) on {comm.size} rank(s), folder {d}")
        for k, v in results.items():
            print(f"  {k:10s}: snapshot {v['snapshot_MBps']:8.1f} MB/s, dd {v['dd_MBps']:8.1f} MB/s, "
                  f"ratio {v['ratio']:.2f}")
        print(f"  {a.case} at its default cadence ({len(s['snapshots'])} snapshots): "
              f"{100 * share:.2f}% of the stepping time spent writing")
        print(json.dumps({"bandwidth": results, "output_share": share}))
        subprocess.run(["rm", "-rf", d] if a.dir is None else ["true"])
    return 0


if __name__ == "__main__":
    sys.exit(main())
