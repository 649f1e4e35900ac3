"""Materials: which liquid a particle is, and the property tables the kernels index by its code.

A case may name several liquids under ``materials:``, each with its rest density rho0 and its
artificial sound speed c0 (default: physics.eos.c0); the EOS type, gamma and the background
pressure are physics.eos's for all. A ``fluid_block`` says which one it is made of.

Codes (the snapshot dataset ``material``): 0 is the liquid of physics.eos itself; the named
materials follow, 1, 2, ... in the order the case lists them. A case with one liquid carries
no ``material`` field at all (its kernels see code 0 everywhere), so its arithmetic is the
one-material arithmetic, bit for bit.

Where the materials meet, each keeps its own equation of state
(p = B_k ((rho / rho0_k)^gamma - 1), B_k = rho0_k c0_k^2 / gamma); the density diffusion of
delta-SPH acts only between particles of one material (diffusing density across an interface
would smear the density jump that the layers' rest state needs, Antuono et al. 2012 treat each
phase apart); a wall particle's density is the inverse EOS of a material averaged over its
fluid neighbours with the kernel weights (the material of the layer it faces).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

DEFAULT = "physics.eos"  # the name of material 0 in messages


@dataclass(frozen=True)
class MaterialTable:
    names: tuple[str, ...]   # by code
    rho0: np.ndarray         # rest density by code (kg/m^d)
    c0: np.ndarray           # artificial sound speed by code (m/s)

    @property
    def several(self) -> bool:
        """More than one liquid: particles carry a ``material`` code."""
        return len(self.names) > 1

    def code(self, name: str | None) -> int:
        return 0 if name is None else self.names.index(name)

    def eos(self, code: int, eos: dict) -> dict:
        """physics.eos with this material's rho0 and c0."""
        return dict(eos, rho0=float(self.rho0[code]), c0=float(self.c0[code]))


def material_table(case: dict) -> MaterialTable:
    """The table of a case: physics.eos's liquid, then ``materials:`` in order."""
    eos = case["physics"]["eos"]
    named = case.get("materials") or {}
    names = (DEFAULT, *named)
    rho0 = [eos["rho0"]] + [m["rho0"] for m in named.values()]
    c0 = [eos["c0"] or 0.0] + [m["c0"] if m["c0"] is not None else eos["c0"] for m in named.values()]
    return MaterialTable(tuple(names), np.array(rho0, float), np.array(c0, float))
