"""How a scheme moves its particles in the drift: the scheme hook for the advecting velocity.

The leapfrog (:mod:`sph_mpi.integrator`) drifts x += v dt. Two remedies for particle disorder
change what v is, and they are the scheme's business, not the driver's:

- the transport-velocity formulation (Adami, Hu & Adams 2013, their section 3.4) advects with
  v~ = v + a_b dt/2, formed after the first half-kick from the background-pressure push a_b;
- particle shifting (Lind et al. 2012) adds the shifting velocity v_s the previous step left.

The driver calls :meth:`Advection.prepare` after each first half-kick (and at t = 0 with dt = 0)
and :meth:`Advection.drift`, which returns how far the farthest particle moved (the halo
keeper's bound on motion since its plan).
"""

from __future__ import annotations

from .integrator import drift
from .physics.tvf import transport_velocity


class Advection:
    """x += v dt, plus v_s dt under particle shifting."""

    velocity = "v"

    def __init__(self, shifting: bool = False):
        self.shifting = bool(shifting)

    def prepare(self, st, n: int, half_dt: float) -> None:
        """Nothing to form: the particles move with their own velocity."""

    def drift(self, st, n: int, dt: float) -> float:
        moved = drift(st["x"], st[self.velocity], st["kind"], n, dt)
        if self.shifting:
            moved += drift(st["x"], st["vs"], st["kind"], n, dt)  # x += v_s dt
        return moved

    def describe(self) -> list[str]:
        return [f"drift: x += ({'v~' if self.velocity == 'vt' else 'v'}{' + v_s' if self.shifting else ''}) dt"]


class TransportAdvection(Advection):
    """x += v~ dt with v~ = v + a_b dt/2 (Adami 2013); walls keep v~ = v."""

    velocity = "vt"

    def prepare(self, st, n: int, half_dt: float) -> None:
        transport_velocity(st["vt"], st["v"], st["at"], st["kind"], n, half_dt)

    def describe(self) -> list[str]:
        return ["transport velocity: v~ = v + a_b dt/2"] + super().describe()
