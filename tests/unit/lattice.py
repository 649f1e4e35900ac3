"""Lattices for operator tests."""

import numpy as np


def lattice(n: int, dim: int, length: float = 1.0, jitter: float = 0.0, seed: int = 0):
    """n^dim particles at cell centres of [0, length]^dim; returns (x, dx)."""
    dx = length / n
    g = (np.arange(n) + 0.5) * dx
    x = np.stack([a.ravel() for a in np.meshgrid(*([g] * dim), indexing="ij")], axis=1)
    if jitter:
        x += jitter * dx * (np.random.default_rng(seed).random(x.shape) - 0.5)
    return x, dx
