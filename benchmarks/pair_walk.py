"""The liquid's two pair kernels, as compiled and in the forms the pair walk could take, timed side by side.

    .venv/bin/python benchmarks/pair_walk.py [--resolution 142] [--after 0.2] [--rounds 30]

A dam break is run to ``--after`` (the surge), then the arguments of one call of continuity and
of momentum are kept, and each kernel is timed in every form below, alternated round by round in
one process on one thread (the best and the median of ``--rounds``), so that every form sees the
same state and the same machine load. Not a test: nothing here asserts on time.

- ``as compiled``: the kernels as the stages call them (the half walk of sph_mpi.physics.pairs,
  with the flags of ``sph_mpi.physics.pairs.contracted``: fused multiply-adds);
- ``without fast-math``: the same source compiled without them (every operation rounded alone);
- ``fastmath F``: compiled with LLVM's fast-math flags F, never ``reassoc`` (reassociation would
  let the compiler reorder a row's sum);
- ``gather, branch-free`` (continuity only): a probe of what SIMD would give. Every row walks
  all its neighbours (the gather view, each pair evaluated twice) with a pair function written
  without branches (Wendland C2, 2D, one material), so that LLVM vectorises the reduction with
  ``reassoc`` (the lanes' order is fixed by the row's list, so it would stay rank-invariant).
  Timed over the pruned list, which a kept list rebuilds every step (its gather view with it:
  the transposition is reported), and over the candidates within the skin, whose gather view
  would be transposed once a search;
- ``gather, its own pair function``: the same gather calling the kernel's pair function, whose
  per-pair branches (the r = 0 return, the support test) keep LLVM from vectorising it.
"""

from __future__ import annotations

import argparse
import time

import numba
import numpy as np
from mpi4py import MPI
from numba import njit, prange

from sph_mpi.case import load_case
from sph_mpi.driver import Simulation
from sph_mpi.fields import FLUID
from sph_mpi.neighbours import gather_view
from sph_mpi.physics import wcsph

FLAGS = {"without fast-math": False, "fastmath contract arcp": {"contract", "arcp"},
         "fastmath contract nsz nnan ninf": {"contract", "nsz", "nnan", "ninf"}}


def kept_arguments(sim, kernels):
    """The arguments of the next call of each kernel (a by_dimension dispatcher): one step run
    with every compiled variant wrapped."""
    kept, compiled = {}, {}
    for name, dispatcher in kernels.items():
        compiled[name] = dict(dispatcher.variants)
        for key, variant in compiled[name].items():
            def keep(*args, _variant=variant, _name=name):
                kept[_name] = (_variant, args)
                return _variant(*args)
            dispatcher.variants[key] = keep
    sim.run(max_steps=1)
    for name, dispatcher in kernels.items():
        dispatcher.variants.update(compiled[name])
    return kept


@njit(parallel=True, fastmath={"reassoc", "nsz", "nnan", "ninf", "contract"})
def gather_continuity_c2_2d(x, v, m, rho, kind, vol, start, nbr, n, fac_h, inv_h, eta2, dch, hydro, g0, g1, drho):
    """d rho_i/dt of sph_mpi.physics.wcsph (one material, delta-SPH) as a gather over every
    neighbour j of i, branch-free: Wendland C2's f'(q)/q = -5 (1 - q/2)^3 with (1 - q/2) clamped
    at 0 beyond the support, i's own entry zero by r_ii = 0, the diffusion on fluid partners by
    a factor 0 or 1."""
    for i in prange(n):
        xi0, xi1, vi0, vi1, ri = x[i, 0], x[i, 1], v[i, 0], v[i, 1], rho[i]
        s = 0.0
        for k in range(start[i], start[i + 1]):
            j = nbr[k]
            dx = xi0 - x[j, 0]
            dy = xi1 - x[j, 1]
            r2 = dx * dx + dy * dy
            vr = (vi0 - v[j, 0]) * dx + (vi1 - v[j, 1]) * dy
            t = max(1.0 - 0.5 * np.sqrt(r2) * inv_h, 0.0)
            gw = fac_h * (-5.0 * t * t * t)
            psi = 2.0 * dch * (rho[j] - ri + hydro * (g0 * dx + g1 * dy)) * (-r2 * gw) / (r2 + eta2)
            fluid_j = 1.0 if kind[j] == FLUID else 0.0  # a factor, not a branch: every load unconditional
            s += m[j] * vr * gw + fluid_j * psi * vol[j]
        drho[i] = s if kind[i] == FLUID else 0.0


@njit(parallel=True, fastmath={"reassoc", "nsz", "nnan", "ninf", "contract"})
def gather_continuity_own_pair(x, v, m, vol, rho, kind, mat, code, fac_h, inv_h, eta2, dch, hydro, dch_t, hydro_t,
                               gravity, start, nbr, n, drho):
    """The same gather with the kernel's own pair function (``wcsph._rate_terms``, 2D, one
    material): what its per-pair branches leave of the vectorisation."""
    for i in prange(n):
        s = 0.0
        for k in range(start[i], start[i + 1]):
            ci, _ = wcsph._rate_terms(i, nbr[k], x, v, m, vol, rho, kind, mat, code, 2, fac_h, inv_h, eta2, dch, hydro,
                                      dch_t, hydro_t, False, gravity)
            s += ci
        drho[i] = s


def timings(f, rounds):
    times = []
    for _ in range(rounds):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return times


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--resolution", type=int, default=142)
    p.add_argument("--after", type=float, default=0.2, help="run the flow to this simulated time first (s)")
    p.add_argument("--rounds", type=int, default=30)
    a = p.parse_args(argv)
    numba.set_num_threads(1)
    case = load_case("dam_break_2d", [f"resolution={a.resolution}", "output.every=null"])
    if case["physics"]["kernel"] != "wendland_c2" or "materials" in case["physics"]:
        raise SystemExit("the branch-free probe is written for one material and Wendland C2")
    sim = Simulation(case, MPI.COMM_SELF, None)
    sim.initialise()
    while sim.t < a.after:
        sim.run(max_steps=100)
    kept = kept_arguments(sim, {"continuity": wcsph.continuity, "momentum": wcsph.momentum})
    nl = sim.stepper.nl
    pairs = nl.pairs

    forms = {}
    for name, (variant, args) in kept.items():
        forms[name, "as compiled"] = (lambda v=variant, a_=args: v(*a_))
        for label, flags in FLAGS.items():
            g = njit(parallel=True, fastmath=flags)(variant.py_func)
            forms[name, label] = (lambda g=g, a_=args: g(*a_))

    names = "x v m rho kind mat half code sigma h n delta c0_t rho0_t gravity drho with_nd rhon vol".split()
    c = dict(zip(names, kept["continuity"][1]))
    h, n = c["h"], c["n"]
    consts = (n, c["sigma"] / h**4, 1.0 / h, 0.01 * h * h, c["delta"] * h * c["c0_t"][0],
              c["rho0_t"][0] / c["c0_t"][0] ** 2, c["gravity"][0], c["gravity"][1])
    t0 = time.perf_counter()
    pruned = gather_view(nl.order, nl.start, nl.nbr, nl.n_owned)
    transpose = [time.perf_counter() - t0]
    transpose += timings(lambda: gather_view(nl.order, nl.start, nl.nbr, nl.n_owned), 5)
    candidates = gather_view(nl.order, nl.cand_start, nl.cand, nl.n_owned)
    drho = np.zeros(n)
    for label, view in (("gather, branch-free, pruned list", pruned),
                        ("gather, branch-free, candidates", candidates)):
        forms["continuity", label] = (lambda v=view: gather_continuity_c2_2d(
            c["x"], c["v"], c["m"], c["rho"], c["kind"], c["vol"], v.start, v.nbr, *consts, drho))

    dch_t, hydro_t = c["delta"] * h * c["c0_t"], c["rho0_t"] / c["c0_t"] ** 2
    forms["continuity", "gather, its own pair function, pruned list"] = (lambda: gather_continuity_own_pair(
        c["x"], c["v"], c["m"], c["vol"], c["rho"], c["kind"], c["mat"], c["code"], consts[1], consts[2], consts[3],
        consts[4], consts[5], dch_t, hydro_t, c["gravity"], pruned.start, pruned.nbr, n, drho))

    reference = {}
    for (name, label), f in forms.items():  # compile, and check each form's answer
        f()
        out = kept[name][1][15] if name == "continuity" else kept[name][1][-1]
        got = (drho if "gather" in label else out)[:n].copy()
        reference.setdefault(name, got)
        fluid = c["kind"][:n] == FLUID
        largest = np.abs(reference[name][fluid]).max()
        forms[name, label] = (f, float(np.abs(got - reference[name])[fluid].max() / largest))
    times = {k: [] for k in forms}
    for _ in range(a.rounds):
        for k, (f, _) in forms.items():
            times[k] += timings(f, 1)

    print(f"dam_break_2d resolution {a.resolution} at t = {sim.t:.3f} s: {sum(sim.counts.values())} particles, "
          f"{pairs} pairs in the list, {nl.cand.shape[0]} candidates, {nl.builds} searches in "
          f"{sim.step} steps; one thread, best and median of {a.rounds} alternated rounds\n")
    print("| kernel | form | best ms | median ms | list pairs/s | speed against as compiled | "
          "largest difference (of the largest rate) |")
    print("|---|---|---|---|---|---|---|")
    for (name, label), (f, diff) in forms.items():
        tb, tm = min(times[name, label]), float(np.median(times[name, label]))
        base = min(times[name, "as compiled"])
        print(f"| {name} | {label} | {1e3 * tb:.3f} | {1e3 * tm:.3f} | {pairs / tb:.3e} | {base / tb:.3f} | "
              f"{diff:.1e} |")
    print(f"\nThe pruned list's gather view (every step under a kept list): {1e3 * min(transpose):.3f} ms "
          f"to transpose ({pruned.pairs} entries); the candidates': {candidates.pairs} entries.")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
