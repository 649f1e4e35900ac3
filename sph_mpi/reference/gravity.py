"""Self-gravitating particle sets with known fields, and the error measure of a gravity solver.

The Plummer (1911) sphere of mass M and scale radius a has the density and potential

    rho(r) = 3 M / (4 pi a^3) (1 + r^2 / a^2)^(-5/2),   phi(r) = -G M / sqrt(r^2 + a^2),

and its enclosed mass M(r) = M r^3 / (r^2 + a^2)^(3/2), which inverts to the radius of a uniform
deviate X: r = a / sqrt(X^(-2/3) - 1) (Aarseth, Henon & Wielen 1974, A&A 37, 183). The tree
benchmarks of the peers (pytreegrav, GADGET) use it: a cored, centrally concentrated set whose
force error is dominated by the core.

Evrard's (1988, MNRAS 235, 911) collapse of a cold sphere (rho = M / (2 pi R^2 r), u = 0.05 G M / R)
has no closed form; its continuous profile starts with W = -(2/3) G M^2 / R, and its total energy
is a constant of the motion the scheme must keep (:func:`evrard`). A polytrope of index 1 in
equilibrium must stay as it is (:func:`polytrope`).

Shu's (1977, ApJ 214, 488) singular isothermal sphere, rho = c_s^2 / (2 pi G r^2), collapses from
the inside out: an expansion wave runs out at c_s, the gas inside it falls in, and the mass at the
centre grows at the constant rate m_0 c_s^3 / G with m_0 = 0.975 (his Table 2) (:func:`shu`).

Jeans's (1902) dispersion relation for a wave exp(i (k x - omega t)) in a uniform isothermal gas
with self-gravity, omega^2 = c_s^2 k^2 - 4 pi G rho0: a wave longer than the Jeans length
2 pi c_s / sqrt(4 pi G rho0) grows, from rest as cosh(gamma t) with gamma^2 = -omega^2; a shorter
one oscillates as cos(omega t) (:func:`jeans`).
"""

from __future__ import annotations

import numpy as np

from ..io import read_snapshot
from .liquids import probe_history, snapshots

SHU_M0 = 0.975  # Shu (1977), the expansion-wave solution's reduced accretion rate


def plummer_sphere(n: int, seed: int = 0, a: float = 1.0, mass: float = 1.0, r_max: float = 30.0):
    """Positions (n x 3) and masses (n) of a Plummer sphere sampled from its enclosed mass, cut
    at ``r_max`` scale radii (the far tail would stretch the tree's cube for no particle's sake;
    the cut holds 1 - 3 / (2 r_max^2) of the mass), all particles of equal mass."""
    if n < 1:
        raise ValueError(f"a Plummer sphere needs at least one particle, not {n}")
    rng = np.random.default_rng(seed)
    top = r_max ** 3 / (r_max ** 2 + 1.0) ** 1.5  # M(r_max) / M
    fraction = rng.random(n) * top
    r = a / np.sqrt(fraction ** (-2.0 / 3.0) - 1.0)
    direction = rng.normal(size=(n, 3))
    direction /= np.linalg.norm(direction, axis=1)[:, None]
    return r[:, None] * direction, np.full(n, mass / n)


def plummer_potential(r, G: float = 1.0, a: float = 1.0, mass: float = 1.0):
    """phi(r) = -G M / sqrt(r^2 + a^2) of the whole (uncut) sphere."""
    return -G * mass / np.sqrt(np.asarray(r) ** 2 + a * a)


def relative_force_error(acc, exact) -> tuple[float, float]:
    """The RMS force error relative to the RMS field, sqrt(<|a - a_exact|^2> / <|a_exact|^2>),
    and the largest per-particle relative error max |a - a_exact| / |a_exact| (the measures of
    the tree-accuracy reference: pytreegrav's and Phantom's tests)."""
    diff = np.sum((np.asarray(acc) - exact) ** 2, axis=1)
    norm = np.sum(np.asarray(exact) ** 2, axis=1)
    return float(np.sqrt(diff.mean() / norm.mean())), float(np.sqrt((diff / norm).max()))



def energies(snapshot) -> dict:
    """Kinetic, thermal and gravitational energy of a snapshot's gas: sum m v^2 / 2, sum m u and
    sum m phi / 2 (phi the self-gravity potential, each particle's own cloud in it)."""
    f = snapshot.fields
    m = f["mass"]
    return {"time": snapshot.time, "kinetic": float(0.5 * (m * (f["velocity"] ** 2).sum(axis=1)).sum()),
            "thermal": float((m * f["internal_energy"]).sum()),
            "gravitational": float(0.5 * (m * f["gravitational_potential"]).sum())}


def evrard(case, run_dir) -> dict:
    """The collapse's energies at every snapshot: the largest drift of the total from its start,
    relative to it (the primary error), when and how high the thermal energy peaks (the bounce,
    about one free-fall time in), and the start's W against the continuous profile's -2/3 G M^2 / R."""
    series = [energies(read_snapshot(f, fields=["mass", "velocity", "internal_energy", "gravitational_potential"]))
              for f in snapshots(run_dir)]
    if not series:
        raise ValueError(f"{run_dir} holds no snapshots")
    total = np.array([e["kinetic"] + e["thermal"] + e["gravitational"] for e in series])
    thermal = np.array([e["thermal"] for e in series])
    b = next(b for b in case["particles"] if b["type"] == "evrard_sphere")
    G = case["physics"]["self_gravity"]["G"]
    w_exact = -2.0 / 3.0 * G * b["mass"] ** 2 / b["radius"]
    peak = int(thermal.argmax())
    return {"error_energy": float(np.abs(total - total[0]).max() / abs(total[0])),
            "energy_start": float(total[0]), "energy_end": float(total[-1]),
            "thermal_peak": float(thermal[peak]), "thermal_peak_time": float(series[peak]["time"]),
            "error_start_potential": float(series[0]["gravitational"] / w_exact - 1.0),
            "time": float(series[-1]["time"])}


def _central_density_and_half_mass_radius(snapshot, fraction=0.02):
    """The mean density of the innermost ``fraction`` of the mass about the centre of mass, and the
    radius holding half the mass (equal or unequal masses alike)."""
    f = snapshot.fields
    m, x = f["mass"], f["position"]
    r = np.linalg.norm(x - (m[:, None] * x).sum(axis=0) / m.sum(), axis=1)
    order = np.argsort(r, kind="stable")
    within = np.cumsum(m[order]) / m.sum()
    core = order[: max(int(np.searchsorted(within, fraction)), 1)]
    return float(f["density"][core].mean()), float(r[order][np.searchsorted(within, 0.5)])


def polytrope(case, run_dir) -> dict:
    """A polytrope of index 1 that must stay in equilibrium: the largest drift of its central
    density (the mean over the innermost 2 % of the mass) and of its half-mass radius from their
    values at the start, or at the end of a relaxation (``relax_until``; the primary error: the
    central density's), the start's central density
    against rho_c = pi M / (4 R^3), and the start's half-mass radius against the exact one, the r of
    sin xi - xi cos xi = pi / 2."""
    b = next(b for b in case["particles"] if b["type"] == "polytrope_sphere")
    settled = case["physics"]["self_gravity"]["relax_until"]
    rows = [(s.time, *_central_density_and_half_mass_radius(s))
            for s in (read_snapshot(f, fields=["mass", "position", "density"]) for f in snapshots(run_dir))]
    rows = [r for r in rows if r[0] >= settled * (1 - 1e-12)]  # watched from the relaxation's end
    if not rows:
        raise ValueError(f"{run_dir} holds no snapshots after the relaxation (t >= {settled:g})")
    t, rho_c, r_half = (np.array(c) for c in zip(*rows))
    exact_rho_c = np.pi * b["mass"] / (4.0 * b["radius"] ** 3)
    lo, hi = 0.0, np.pi  # the exact half-mass radius: (sin xi - xi cos xi) / pi = 1/2
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if (np.sin(mid) - mid * np.cos(mid)) / np.pi < 0.5 else (lo, mid)
    return {"error_central_density": float(np.abs(rho_c / rho_c[0] - 1.0).max()),
            "error_half_mass_radius": float(np.abs(r_half / r_half[0] - 1.0).max()),
            "error_start_central_density": float(rho_c[0] / exact_rho_c - 1.0),
            "error_start_half_mass_radius": float(r_half[0] / (0.5 * (lo + hi) * b["radius"] / np.pi) - 1.0),
            "central_density_end": float(rho_c[-1]), "time": float(t[-1])}


def shu(case, run_dir) -> dict:
    """The sinks' accretion rate in Shu's collapse: the least-squares slope of the sinks' mass
    (the ``sinks`` probe) against time over [3 r_in / c_s, R / (2 c_s)], against 0.975 c_s^3 / G.
    The window opens once the gas that stood at the inner edge r_in has had time to fall in, and
    closes when the rarefaction running in from the sphere's free surface at c_s meets the
    expansion wave running out (at r = R / 2): up to then the collapse is Shu's, after it the
    truncated sphere's."""
    b = next(b for b in case["particles"] if b["type"] == "singular_isothermal_sphere")
    c_s, G = case["physics"]["gas"]["sound_speed"], case["physics"]["self_gravity"]["G"]
    history = probe_history(case, run_dir, "sinks", column="mass")
    if history is None:
        raise ValueError(f"{run_dir}: Shu's collapse is measured by a sinks probe in probes.csv")
    t, mass = history
    lo, hi = 3.0 * b["inner_radius"] / c_s, 0.5 * b["radius"] / c_s
    inside = (t >= lo) & (t <= hi)
    if np.count_nonzero(inside) < 3:
        raise ValueError(f"{run_dir}: fewer than 3 samples of the sinks' mass in t = [{lo:g}, {hi:g}]")
    rate = float(np.polyfit(t[inside], mass[inside], 1)[0])
    exact = SHU_M0 * c_s ** 3 / G
    return {"error_accretion_rate": rate / exact - 1.0, "accretion_rate": rate, "exact_accretion_rate": exact,
            "window": [lo, hi], "sink_mass_end": float(mass[-1]), "time": float(t[-1])}


def jeans_amplitude(snapshot, k: float, lo: float) -> float:
    """The wave's amplitude A of rho = rho0 (1 - A cos k (x - lo)) from the particles:
    A = -2 sum m cos k (x - lo) / sum m (the mode's Fourier coefficient of the mass)."""
    f = snapshot.fields
    gas = f["kind"] == 0
    m, x = f["mass"][gas], f["position"][gas, 0]
    return float(-2.0 * (m * np.cos(k * (x - lo))).sum() / m.sum())


def _best_rate(t, amp, shape):
    """The rate r with amp ~ amp[0] shape(r t) in least squares, by golden-section search on a
    bracket found by scanning (the residual is smooth and one-humped near the answer)."""
    def residual(r):
        return float(((amp - amp[0] * shape(r * t)) ** 2).sum())
    rates = np.linspace(1e-3, 50.0 / max(t[-1], 1e-12), 2001)
    r0 = rates[int(np.argmin([residual(r) for r in rates]))]
    a, b = max(r0 - (rates[1] - rates[0]), 0.0), r0 + (rates[1] - rates[0])
    g = (np.sqrt(5.0) - 1.0) / 2.0
    for _ in range(80):
        c, d = b - g * (b - a), a + g * (b - a)
        a, b = (a, d) if residual(c) < residual(d) else (c, b)
    return 0.5 * (a + b)


def jeans(case, run_dir) -> dict:
    """A Jeans wave's growth (or oscillation) rate from the snapshots' mode amplitude against the
    dispersion relation: the least-squares fit of A(t) = A(0) cosh(gamma t) (unstable) or
    A(0) cos(omega t) (stable) over every snapshot, against sqrt(|c_s^2 k^2 - 4 pi G rho0|)."""
    b = next(b for b in case["particles"] if b["type"] == "jeans_wave")
    c_s, G = case["physics"]["gas"]["sound_speed"], case["physics"]["self_gravity"]["G"]
    k = 2.0 * np.pi / b["wavelength"]
    lo = case["domain"]["lo"][0]
    series = [(s.time, jeans_amplitude(s, k, lo)) for s in
              (read_snapshot(f, fields=["kind", "mass", "position"]) for f in snapshots(run_dir))]
    if len(series) < 3:
        raise ValueError(f"{run_dir}: a rate needs at least 3 snapshots, not {len(series)}")
    t, amp = (np.array(c) for c in zip(*series))
    omega2 = c_s ** 2 * k ** 2 - 4.0 * np.pi * G * b["rho0"]
    exact = float(np.sqrt(abs(omega2)))
    rate = _best_rate(t, amp, np.cosh if omega2 < 0 else np.cos)
    return {"error_rate": rate / exact - 1.0, "rate": rate, "exact_rate": exact,
            "unstable": bool(omega2 < 0), "amplitude_start": float(amp[0]), "amplitude_end": float(amp[-1]),
            "time": float(t[-1])}
