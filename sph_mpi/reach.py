"""How far a particle's neighbours reach: the scheme hook behind the halo, cells and pair list.

A scheme of one smoothing length h (the liquids) has one interaction radius kappa h for the whole
run. The gas scheme gives each particle its own h, solved with its density, so the reach follows
the largest h: the neighbour list holds every pair within kappa h_reach max(h_i, h_j), with
h_reach = 1.2 at first. When some particle's h would outgrow that, the density stage reports it,
the step's exchange is repeated with h_reach 1.25 times larger, and later steps ease it back.
A total-Lagrangian solid's pairs are its reference neighbours (within kappa h at t = 0), wherever
they are now: its reach starts a little beyond kappa h and widens, for good, when a stretched pair
has left the neighbour list (:class:`ReferenceReach`).

Physics never calls MPI: the global maximum of h arrives as ``global_max``, a callable the stepper
supplies, with the domain whose periodic lengths bound the radius.
"""

from __future__ import annotations

import numpy as np

from .cells import CellGrid
from .errors import CaseError
from .key_tree import KeyTree

WIDEN = 1.25       # factor on h_reach after a density stage found it too short
H_REACH_MIN = 1.2  # the reach every run starts from and eases back to


class FixedReach:
    """One radius for the whole run (kappa h)."""

    moves = False  # one radius: the halo plan and the neighbour list are kept with a skin while they hold
    kept_fields = ("x_searched",)  # where the kept list was searched: a restart searches there again

    def __init__(self, radius: float):
        self.r = float(radius)

    def radius(self, st, global_max, domain) -> float:
        return self.r

    def index(self, domain, radius: float, x, ids, reuse, inert):
        """What the search walks: cells of the radius (with the skin), lending ``reuse``'s arrays."""
        return CellGrid(domain.lo, radius, x, ids, reuse=reuse, inert=inert)

    def build(self, nl, grid, st, inert, slabs, scratch, stages, skin: float, at: str = "x") -> None:
        """The list of the rows searched at the positions ``at``, pruned at ``x`` (a restart
        resuming a kept list searches where the interrupted run did)."""
        nl.build(grid, st[at], st.n_owned, radius=self.r, inert=inert, slabs=slabs, scratch=scratch, skin=skin)
        if at != "x":
            nl.prune(st["x"])

    def widen(self) -> None:  # pragma: no cover - no stage of a fixed-h scheme reports
        raise AssertionError("a fixed-h scheme has nothing to widen")

    def settle(self, widened: bool) -> None:
        pass

    def outgrown(self, step: int, t: float) -> str:  # pragma: no cover - it never widens
        raise AssertionError("a fixed-h scheme has nothing to widen")


class ReferenceReach(FixedReach):
    """kappa h times a stretch, for a total-Lagrangian solid: every pair of reference neighbours
    stretched up to that factor is in the neighbour list. When the deformation stage finds a row
    that has lost one, the step's exchange is repeated with the stretch 1.25 times larger, and it
    stays so (a solid stretched once is likely to stretch again). Pairs beyond kappa h add exact
    zeros to every sum, so the results do not depend on the reach, bitwise."""

    def __init__(self, support: float, stretch: float):
        super().__init__(support * stretch)
        self.support, self.stretch = float(support), float(stretch)

    def widen(self) -> None:
        self.stretch *= WIDEN
        self.r = self.support * self.stretch

    def outgrown(self, step: int, t: float) -> str:
        return (f"a total-Lagrangian solid's reference neighbours kept outgrowing the neighbour search at step {step}, "
                f"t = {t:.6g} s (stretched {self.stretch:.3g} times kappa h)")


class SmoothingLengthReach:
    """Per-particle h: the reach kappa h_reach max h, no h beyond h_max_factor x the largest initial h."""

    moves = True
    kept_fields = ()

    def __init__(self, kappa: float, h_max_factor: float):
        self.kappa, self.h_max_factor = float(kappa), float(h_max_factor)
        self.h_reach = H_REACH_MIN
        self.h_cap = None  # set from the first (initial) h

    def radius(self, st, global_max, domain) -> float:
        hmax = global_max(float(st.owned("h").max()) if st.n_owned else 0.0)
        if self.h_cap is None:
            self.h_cap = self.h_max_factor * hmax
        radius = self.kappa * self.h_reach * hmax
        try:
            domain.check_radius(radius)
        except ValueError as exc:
            raise CaseError(f"smoothing lengths grew too large for the periodic box: {exc}") from None
        return radius

    def index(self, domain, radius: float, x, ids, reuse, inert):
        """What the search walks: the key tree (h spans orders of magnitude in a collapse, and
        cells as large as the largest radius would hold a dense core's rows by the thousand)."""
        return KeyTree(domain.lo, domain.hi, radius, x, ids)

    def build(self, nl, grid, st, inert, slabs, scratch, stages, skin: float, at: str = "x") -> None:
        reach = self.h_reach * st["h"]  # (no skin: h changes every step, and the list with it)
        nl.build(grid, st["x"], st.n_owned, h=reach, kappa=self.kappa, inert=inert, slabs=slabs, scratch=scratch)
        for stage in stages:
            if stage.reports:  # how far each h may grow: the list holds everyone within that
                stage.reach = np.minimum(reach[: st.n_owned], self.h_cap)

    def widen(self) -> None:
        self.h_reach *= WIDEN

    def settle(self, widened: bool) -> None:
        if widened:
            self.h_reach = max(H_REACH_MIN, self.h_reach / WIDEN)  # ease back once it fits again

    def outgrown(self, step: int, t: float) -> str:
        return (f"smoothing lengths kept outgrowing the neighbour search at step {step}, t = {t:.6g} s "
                "(h reached h_max_factor times the initial h?)")
