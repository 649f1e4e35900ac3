"""Sink particles (Bate, Bonnell & Price 1995, MNRAS 277, 362): point masses that stand for a
collapsed core once the gas in it can no longer be resolved, and accrete the gas that falls in.

Every kernel here takes the sinks and the gas of every rank, each sorted by particle id, so that
each sum runs in id order and every rank gets the same bits (:mod:`sph_mpi.sinks` gathers them).

**Gravity**, by direct summation. A sink is a kernel-shaped cloud of fixed softening length
eps (:mod:`sph_mpi.physics.softening`), so its pull is Newton's beyond kappa eps:

    a_j += -G sum_s m_s phi'(r_js, eps) e_js,   a_s += -G sum_j m_j phi'(r_sj, eps) e_sj
           -G sum_{s' != s} m_s' phi'(r_ss', eps) e_ss',

the pair forces equal and opposite, so momentum is kept to round-off.

**Accretion.** A gas particle j within the accretion radius r_acc of a sink goes into the sink it
is most bound to, if it is bound to it, e_j = |v_js|^2 / 2 - G m_s / r_js < 0, and its specific
angular momentum about it is below that of a circular orbit at r_acc, |r_js x v_js| <
sqrt(G m_s r_acc) (Bate et al. 1995, sec. 2.2.2: it would not otherwise fall in within the step).

**Creation** (their sec. 2.2.1) at a gas particle denser than rho_crit, with no sink within
2 r_acc (its accretion sphere then meets no other), whose neighbours within r_acc (itself too)
are collapsing, div v < 0, and bound:

    alpha = E_th / |E_grav| <= 1/2,   alpha + beta <= 1 (beta = E_rot / |E_grav|),   E_kin + E_th + E_grav < 0,

with E_grav their softened self-energy, E_kin their kinetic energy about their centre of mass and
E_rot its rotational part, sum m |w x r|^2 / (2 |r|^2) for relative position r and velocity w.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from .softening import field_over_r, pair_potential, potential


@njit(inline="always")
def _pull(xa, xb, mb, eps, G, kappa, bounds, field, psi):
    """The softened pull of mass mb at xb on a unit mass at xa: (a_x, a_y, a_z, phi)."""
    dx, dy, dz = xa[0] - xb[0], xa[1] - xb[1], xa[2] - xb[2]
    r = np.sqrt(dx * dx + dy * dy + dz * dz)
    f = G * mb * field_over_r(r, eps, kappa, bounds, field)
    return -f * dx, -f * dy, -f * dz, G * mb * potential(r, eps, kappa, bounds, psi)


@njit(cache=True, parallel=True)
def sink_gravity(xs, ms, xg, mg, eps, G, kappa, bounds, field, psi, a_gas, phi_gas, a_sink, phi_sink):
    """The sinks' pull on the gas (a_gas, phi_gas: gas by id) and the gas's and the other sinks' on
    the sinks (a_sink, phi_sink: sinks by id); the module docstring's sums, each in id order."""
    ns, ng = xs.shape[0], xg.shape[0]
    for j in prange(ng):
        ax = ay = az = ph = 0.0
        for s in range(ns):
            px, py, pz, pp = _pull(xg[j], xs[s], ms[s], eps, G, kappa, bounds, field, psi)
            ax += px
            ay += py
            az += pz
            ph += pp
        a_gas[j, 0], a_gas[j, 1], a_gas[j, 2], phi_gas[j] = ax, ay, az, ph
    for s in prange(ns):
        ax = ay = az = ph = 0.0
        for j in range(ng):
            px, py, pz, pp = _pull(xs[s], xg[j], mg[j], eps, G, kappa, bounds, field, psi)
            ax += px
            ay += py
            az += pz
            ph += pp
        for t in range(ns):
            if t != s:
                px, py, pz, pp = _pull(xs[s], xs[t], ms[t], eps, G, kappa, bounds, field, psi)
                ax += px
                ay += py
                az += pz
                ph += pp
        a_sink[s, 0], a_sink[s, 1], a_sink[s, 2], phi_sink[s] = ax, ay, az, ph


@njit(cache=True, parallel=True)
def accretion_targets(xs, vs, ms, xg, vg, G, r_acc, target):
    """target[j] = the sink (index by id) gas particle j falls into this step, or -1: within r_acc
    of the sink it is most bound to, bound to it, and below circular angular momentum at r_acc."""
    ns, ng = xs.shape[0], xg.shape[0]
    for j in prange(ng):
        target[j] = -1
        best, best_e = -1, 0.0
        for s in range(ns):
            dx, dy, dz = xg[j, 0] - xs[s, 0], xg[j, 1] - xs[s, 1], xg[j, 2] - xs[s, 2]
            wx, wy, wz = vg[j, 0] - vs[s, 0], vg[j, 1] - vs[s, 1], vg[j, 2] - vs[s, 2]
            r = np.sqrt(dx * dx + dy * dy + dz * dz)
            e = 0.5 * (wx * wx + wy * wy + wz * wz) - (G * ms[s] / r if r > 0.0 else np.inf)
            if best < 0 or e < best_e:
                best, best_e = s, e
        if best < 0 or best_e >= 0.0:
            continue
        s = best
        dx, dy, dz = xg[j, 0] - xs[s, 0], xg[j, 1] - xs[s, 1], xg[j, 2] - xs[s, 2]
        if dx * dx + dy * dy + dz * dz >= r_acc * r_acc:
            continue
        wx, wy, wz = vg[j, 0] - vs[s, 0], vg[j, 1] - vs[s, 1], vg[j, 2] - vs[s, 2]
        lx, ly, lz = dy * wz - dz * wy, dz * wx - dx * wz, dx * wy - dy * wx
        if lx * lx + ly * ly + lz * lz < G * ms[s] * r_acc:
            target[j] = s


@njit(cache=True)
def group_energies(x, v, m, u, h, G, kappa, bounds, psi):
    """(E_grav, E_kin, E_th, E_rot) of a group of gas particles, in their order: the softened
    self-energy over pairs (Price & Monaghan's symmetrised potential), the kinetic energy about
    the centre of mass and its rotational part, sum m |w x r|^2 / (2 |r|^2)."""
    n = x.shape[0]
    mt = 0.0
    c = np.zeros(3)
    w = np.zeros(3)
    for i in range(n):
        mt += m[i]
        for d in range(3):
            c[d] += m[i] * x[i, d]
            w[d] += m[i] * v[i, d]
    for d in range(3):
        c[d] /= mt
        w[d] /= mt
    e_grav = e_kin = e_th = e_rot = 0.0
    for i in range(n):
        for j in range(i + 1, n):
            dx, dy, dz = x[i, 0] - x[j, 0], x[i, 1] - x[j, 1], x[i, 2] - x[j, 2]
            ph = pair_potential(np.sqrt(dx * dx + dy * dy + dz * dz), h[i], h[j], kappa, bounds, psi)
            e_grav += G * m[i] * m[j] * ph
        rx, ry, rz = x[i, 0] - c[0], x[i, 1] - c[1], x[i, 2] - c[2]
        wx, wy, wz = v[i, 0] - w[0], v[i, 1] - w[1], v[i, 2] - w[2]
        e_kin += 0.5 * m[i] * (wx * wx + wy * wy + wz * wz)
        e_th += m[i] * u[i]
        r2 = rx * rx + ry * ry + rz * rz
        if r2 > 0.0:
            lx, ly, lz = ry * wz - rz * wy, rz * wx - rx * wz, rx * wy - ry * wx
            e_rot += 0.5 * m[i] * (lx * lx + ly * ly + lz * lz) / r2
    return e_grav, e_kin, e_th, e_rot


def merged(m, x, v, a, spin):
    """One body of the rows (a sink first, then the gas it takes, in id order): the mass, centre of
    mass, its velocity, the acceleration that keeps the total force (sum m a / M), and the spin,
    the rows' spins plus their angular momentum about the new centre. Linear momentum, angular
    momentum (orbital plus spin) and the force are what they were."""
    M = m.sum()
    X = (m[:, None] * x).sum(axis=0) / M
    V = (m[:, None] * v).sum(axis=0) / M
    A = (m[:, None] * a).sum(axis=0) / M
    S = spin.sum(axis=0) + (m[:, None] * np.cross(x - X, v - V)).sum(axis=0)
    return M, X, V, A, S
