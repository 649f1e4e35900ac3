"""Weakly compressible SPH: density, equation of state and momentum (the walls: :mod:`.walls`).

Every function here is a numba kernel over arrays. Pair kernels take the half neighbour list
``half`` = (order, pos, bounds, start, nbr) of :class:`sph_mpi.neighbours.NeighbourList`, visit
each pair once and add its terms to both rows, in the two phases of :mod:`.pairs`. Rows [0, n)
(the owned rows) hold the results; ghost rows are left with partial sums. Notation:
r_ij = r_i - r_j, grad_i W_ij = W'(r) r_ij / r = -grad_j W_ij, V_j = m_j / rho_j,
eta^2 = 0.01 h^2.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from ..fields import FLUID
from ..kernels import shape, slope_over_q
from ..specialise import by_dimension
from .pairs import contracted, pair_walk, scalar, separation, shape_of_pair, vector

EOS_LINEAR, EOS_TAIT = 0, 1


@njit(inline="always")
def _fluid(row, kind):
    return kind[row] == FLUID


@njit(inline="always")
def _mass_terms(i, j, x, m, code, dim, inv_h):
    """m_j W_ij / (sigma_d h^-d) for i, m_i W_ij / (sigma_d h^-d) for j."""
    w = shape_of_pair(x, i, j, code, dim, inv_h)
    return m[j] * w, m[i] * w


_density_walk = pair_walk("density_summation", scalar("rho"), pair=_mass_terms, receives=_fluid)


@njit(cache=True, parallel=True)
def density_summation(x, m, kind, half, code, dim, sigma, h, n, rho):
    """rho_i = sum_j m_j W_ij over every neighbour, walls and i itself included (fluid rows)."""
    w0 = shape(code, dim, 0.0)
    for i in prange(half[0].shape[0]):
        if kind[i] == FLUID:
            rho[i] = m[i] * w0  # its own term first
    _density_walk(half, rho=rho, x=x, m=m, code=code, dim=dim, inv_h=1.0 / h, kind=kind)
    fac = sigma / h**dim
    for i in prange(n):
        if kind[i] == FLUID:
            rho[i] *= fac


@njit(inline="always")
def _continuity_pair(x, v, m, vol, rho, kind, mat, i, j, code, dim, fac_h, inv_h, eta2, dch0, hydro0, dch_t, hydro_t,
                     several, gravity, with_w):
    """One pair's d rho/dt terms for i and for j (zero for a row that is not fluid), and, with
    ``with_w``, W_ij / sigma_d h^-d (else 0: a kernel evaluation per pair saved). ``vol`` is
    m / rho per row; ``mat`` the material codes (empty: one material, code 0)."""
    r2 = 0.0
    vr = 0.0
    gr = 0.0  # g . (r_j - r_i)
    for d in range(dim):
        dx = x[i, d] - x[j, d]
        r2 += dx * dx
        vr += (v[i, d] - v[j, d]) * dx
        gr -= gravity[d] * dx
    if r2 == 0.0:
        return 0.0, 0.0, 0.0
    q = np.sqrt(r2) * inv_h
    gw = fac_h * slope_over_q(code, dim, q)  # grad_i W_ij = gw r_ij, gw < 0
    vgw = vr * gw                             # v_ij . grad_i W_ij = v_ji . grad_j W_ji
    fi = kind[i] == FLUID
    fj = kind[j] == FLUID
    dch = dch0
    hydro = hydro0
    same = True
    if several:  # a compile-time constant (the kernel's variant)
        # several materials: rho_i V_j, not m_j (a heavier neighbour's mass is no larger volume:
        # Colagrossi & Landrini 2003); diffusion within one material only, with its rho0 and c0
        ci = rho[i] * vol[j] * vgw
        cj = rho[j] * vol[i] * vgw
        mi = mat[i]
        same = mi == mat[j]
        dch = dch_t[mi]
        hydro = hydro_t[mi]
    else:
        ci = m[j] * vgw
        cj = m[i] * vgw
    if dch > 0.0 and fi and fj and same:
        # (rho_j - rho_i - rho^H_ji) (r_ji . grad_i W_ij) / (r^2 + eta^2): antisymmetric in i, j
        psi = 2.0 * dch * (rho[j] - rho[i] - hydro * gr) * (-r2 * gw) / (r2 + eta2)
        ci += psi * vol[j]
        cj -= psi * vol[i]
    return (ci if fi else 0.0), (cj if fj else 0.0), (shape(code, dim, q) if with_w else 0.0)


_CONTINUITY_DOC = """d rho_i / dt = sum_j m_j (v_i - v_j) . grad_i W_ij  [+ delta-SPH diffusion]  (fluid rows).

With delta > 0, the density diffusion of Molteni & Colagrossi (2009) with the hydrostatic
correction of Fourtakas et al. (2019), on fluid-fluid pairs:
    + delta h c0 sum_j 2 (rho_j - rho_i - rho^H_ji) (r_ji . grad_i W_ij) / (r^2 + eta^2) V_j
where rho^H_ji = rho0 g . (r_j - r_i) / c0^2 is the density difference hydrostatic equilibrium
needs between j and i, so a fluid at rest under gravity is not diffused away from it. (For
the Tait EOS the exact difference rho0 [(1 + rho0 g . r_ji / B)^(1/gamma) - 1] differs from
this by about (gamma - 1) g r / (2 c0^2) of itself over a kernel's reach -- 1e-3 of rho^H,
1e-7 rho0, in the bundled dam break -- and would cost a pow per pair.) With several
materials (``mat``, codes into the tables ``c0_t`` and ``rho0_t``) each pair of one material
diffuses with that material's c0 and rho0, and a pair of two materials does not diffuse.

With ``with_number_density`` the same pass also gives rhon_i = m_i sum_j W_ij (the
transport-velocity formulation's particle volumes) of fluid rows, sparing a second walk of
the neighbours; a wall row gets its own rho (its dummy particle's volume m / rho).

``vol`` is scratch for V = m / rho of every row (a division per row, not two per pair); it
may be empty without the diffusion and with one material. With several materials the
continuity sum is rho_i sum_j V_j v_ij . grad_i W_ij (Colagrossi & Landrini 2003), a wall
row's V its lattice volume m / rho0.
"""


@njit(inline="always")
def _rate_terms(i, j, x, v, m, vol, rho, kind, mat, code, dim, fac_h, inv_h, eta2, dch0, hydro0, dch_t, hydro_t,
                several, gravity):
    """d rho / dt of i and of j."""
    ci, cj, _ = _continuity_pair(x, v, m, vol, rho, kind, mat, i, j, code, dim, fac_h, inv_h, eta2, dch0, hydro0,
                                 dch_t, hydro_t, several, gravity, False)
    return ci, cj


@njit(inline="always")
def _rate_and_number_terms(i, j, x, v, m, vol, rho, kind, mat, code, dim, fac_h, inv_h, eta2, dch0, hydro0, dch_t,
                           hydro_t, several, gravity):
    """d rho / dt and W_ij / (sigma_d h^-d) of i and of j (the number density: fluid rows only)."""
    ci, cj, w = _continuity_pair(x, v, m, vol, rho, kind, mat, i, j, code, dim, fac_h, inv_h, eta2, dch0, hydro0,
                                 dch_t, hydro_t, several, gravity, True)
    return ci, (w if kind[i] == FLUID else 0.0), cj, (w if kind[j] == FLUID else 0.0)


_continuity_walk = pair_walk("continuity", scalar("drho"), pair=_rate_terms)
_continuity_number_walk = pair_walk("continuity_number_density", scalar("drho") + scalar("rhon"),
                                    pair=_rate_and_number_terms)


@njit(cache=True, parallel=True)
def equation_of_state(rho, kind, mat, n, eos, rho0_t, c0_t, gamma, p_background, tension, p):
    """Pressure of fluid rows: linear p = c0^2 (rho - rho0) (the course notes), or
    Tait p = B ((rho / rho0)^gamma - 1) with B = rho0 c0^2 / gamma; plus a background pressure.
    rho0 and c0 are the row's material's (``mat`` codes into the tables; empty: code 0).

    ``tension`` False: the liquid holds no tension, rho = max(rho, rho0) first, so p >= p_background.
    Where a free surface stretches (a thinning front, a jet, a splash) the continuity equation
    lowers the density of rows whose kernel is cut by the surface, and the Tait tension that
    follows (-B at most, 1.7 bar at c0 = 34 m/s against a dynamic pressure of 0.07 bar) pairs
    and flings them: the tensile instability. Real water there stays at rho0 and atmospheric
    pressure. Summation-density codes re-initialise a free-surface flow's density alike, never
    below rho0 (Zhang, Rezavand & Hu 2020, J. Comput. Phys. 404, 109135)."""
    seven = gamma == 7.0  # water's exponent: x^7 by three multiplications instead of a pow
    several = mat.shape[0] > 0
    rho00 = rho0_t[0]
    c20 = c0_t[0] * c0_t[0]
    B0 = rho00 * c20 / gamma
    for i in prange(n):
        if kind[i] != FLUID:
            continue
        rho0, c2, B = rho00, c20, B0
        if several:  # this row's material's
            rho0 = rho0_t[mat[i]]
            c2 = c0_t[mat[i]] * c0_t[mat[i]]
            B = rho0 * c2 / gamma
        if not tension and rho[i] < rho0:
            rho[i] = rho0
        if eos == EOS_LINEAR:
            p[i] = c2 * (rho[i] - rho0) + p_background
        else:
            r = rho[i] / rho0
            if seven:
                r2 = r * r
                rg = r2 * r2 * r2 * r
            else:
                rg = r**gamma
            p[i] = B * (rg - 1.0) + p_background


@njit(cache=True, inline="always")
def density_from_pressure(eos, p, rho0, c0, gamma, p_background):
    """The inverse of :func:`equation_of_state` (used for wall particles)."""
    q = p - p_background
    if eos == EOS_LINEAR:
        return rho0 + q / (c0 * c0)
    B = rho0 * c0 * c0 / gamma
    base = 1.0 + q / B
    if base < 1e-6:
        base = 1e-6
    return rho0 * base ** (1.0 / gamma)


@njit(cache=True, parallel=True)
def pressure_over_density2(rho, p, n, out_prho2, out_irho):
    """Per-row p / rho^2 and 1 / rho (rows [0, n)): the pair loop then divides once per pair.
    An empty ``out_irho`` skips 1 / rho (only the laminar viscosity reads it)."""
    keep = out_irho.shape[0] > 0
    for i in prange(n):
        ir = 1.0 / rho[i]
        if keep:
            out_irho[i] = ir
        out_prho2[i] = p[i] * ir * ir


@njit(cache=True, parallel=True)
def volume_mass(m, rho, kind, rho0_wall, n, out):
    """rho V per row: m for a fluid row, rho_w m / rho0 for a wall row (its lattice cell's volume
    m / rho0 at its extrapolated density): the mass a multiphase momentum sum weighs it by."""
    for i in prange(n):
        out[i] = m[i] if kind[i] == FLUID else rho[i] * (m[i] / rho0_wall)


@njit(inline="always")
def _momentum_pair(i, j, x, v, vw, m, rho, p, prho2, irho, mu, kind, code, dim, fac_h, inv_h, eta2, h,
                   alpha, beta, c0, nu, wall_viscous, multiphase, generalised, interface, body):
    """One pair's accelerations of i and of j (zero for a row that is not fluid, but for the
    interface marker of a coupled structure, ``interface``: a wall row with a body code takes
    the reaction of its fluid partner, the force on it per unit of its own mass).

    A pair costs one square root and at most one division: 1 / ((r^2 + eta^2)(rho_i + rho_j))
    gives both 1 / (r^2 + eta^2) and 1 / rho_bar."""
    d0, d1, d2, r2 = separation(x, i, j, dim)
    fi = kind[i] == FLUID
    fj = kind[j] == FLUID
    # grad_i W_ij = gw r_ij; zero for two particles at one point (every term below carries gw)
    gw = fac_h * slope_over_q(code, dim, np.sqrt(r2) * inv_h) if r2 > 0.0 else 0.0
    if multiphase:
        # Hu & Adams (2006): (V_i^2 + V_j^2) p~_ij / (m_i m_j), p~_ij = (rho_j p_i + rho_i p_j) / (rho_i + rho_j):
        # a uniform pressure pushes by the volumes, not by the neighbours' unequal masses
        vi = m[i] * irho[i]
        vj = m[j] * irho[j]
        pij = (rho[j] * p[i] + rho[i] * p[j]) / (rho[i] + rho[j]) * (vi * vi + vj * vj) / (m[i] * m[j])
    else:
        pij = prho2[i] + prho2[j]
    visc = 0.0
    w0 = 0.0  # v_ij, with the wall velocity for a wall row
    w1 = 0.0
    w2 = 0.0
    viscous = nu > 0.0 or generalised
    if (fi and fj) or wall_viscous:
        # a wall row takes part with its wall velocity vw instead of v
        w0 = (v[i, 0] if fi else vw[i, 0]) - (v[j, 0] if fj else vw[j, 0])
        vr = w0 * d0
        if dim > 1:
            w1 = (v[i, 1] if fi else vw[i, 1]) - (v[j, 1] if fj else vw[j, 1])
            vr += w1 * d1
        if dim > 2:
            w2 = (v[i, 2] if fi else vw[i, 2]) - (v[j, 2] if fj else vw[j, 2])
            vr += w2 * d2
        e2 = r2 + eta2
        rr = rho[i] + rho[j]
        inv = 1.0 / (e2 * rr) if alpha > 0.0 or viscous else 0.0  # no division for an inviscid pair
        if alpha > 0.0:
            # computed for every pair and kept only for approaching ones: a select, not a
            # branch (whether a pair approaches is random in a disordered flow)
            mu_ij = h * vr * (rr * inv)                       # h v_ij . r_ij / (r^2 + eta^2)
            av = (-alpha * c0 * mu_ij + beta * mu_ij * mu_ij) * (2.0 * e2 * inv)  # / rho_bar
            pij += av if vr < 0.0 else 0.0
        if generalised:
            # mu per row (mu_i + mu_j) / (rho_i rho_j); a wall row shears with its fluid partner's mu
            mui = mu[i] if fi else mu[j]
            muj = mu[j] if fj else mu[i]
            visc = (mui + muj) * irho[i] * irho[j] * gw * r2 * (rr * inv)
        elif nu > 0.0:
            visc = nu * (irho[i] + irho[j]) * gw * r2 * (rr * inv)
    s = -pij * gw
    f0 = s * d0 + visc * w0  # the pair's push on i per unit mass of j; j gets -f per unit mass of i
    f1 = s * d1 + visc * w1
    f2 = s * d2 + visc * w2
    mj = m[j] if fi or (interface and body[i] > 0) else 0.0
    mi = m[i] if fj or (interface and body[j] > 0) else 0.0
    return mj * f0, mj * f1, mj * f2, -mi * f0, -mi * f1, -mi * f2


_MOMENTUM_DOC = """dv_i/dt for fluid rows (the course notes' symmetric pressure force, plus viscosity):

    - sum_j m_j (p_i / rho_i^2 + p_j / rho_j^2 + Pi_ij) grad_i W_ij              pressure
    + sum_j m_j nu (rho_i + rho_j) / (rho_i rho_j) (r_ij . grad_i W_ij) / (r^2 + eta^2) v_ij
                                                    laminar viscosity (Morris et al. 1997)
    + g                                                                        body force

Pi_ij = (-alpha c0 mu_ij + beta mu_ij^2) / rho_bar_ij when v_ij . r_ij < 0, else 0, with
mu_ij = h v_ij . r_ij / (r^2 + eta^2) (Monaghan 1992). For a wall neighbour j the viscous
terms use its wall velocity vw_j (no-slip), or are left out (``wall_viscous`` False:
free-slip, Adami 2012). ``prho2`` = p / rho^2 and ``irho`` = 1 / rho per row
(:func:`pressure_over_density2`). Every term is antisymmetric in i and j: momentum is
conserved to round-off.

``generalised`` (a generalised-Newtonian liquid, :mod:`.rheology`): the laminar term with the
viscosity of each row, sum_j m_j (mu_i + mu_j) / (rho_i rho_j) (r_ij . grad_i W_ij) /
(r^2 + eta^2) v_ij, which is the term above for mu = rho nu; a wall row takes its fluid
partner's mu. ``mu`` is read only then.

``body`` not empty (a coupled structure, :mod:`sph_mpi.coupling`): the wall rows with a body
code get in ``a`` the reaction of the fluid on them, sum_j -m_j (the pressure, artificial and
laminar terms above), so that m a is the fluid's force on the row: equal and opposite to what
the row gives the fluid, pair by pair.

``multiphase`` (several materials): the pressure term is that of Hu & Adams (2006),
(1 / m_i) (V_i^2 + V_j^2) p~_ij with p~_ij = (rho_j p_i + rho_i p_j) / (rho_i + rho_j), and
``m`` holds rho V per row (:func:`volume_mass`), a wall row's V being its lattice cell;
``p`` is read only then.
"""


# The walks are module globals, dimension-generic: inlined into a variant, whose dim is a
# constant, their tests of dim fold away. (Held in the variant's closure instead, a walk would
# change numba's cache key in every process: its dispatcher pickles with a fresh id.)
_momentum_walk = pair_walk("momentum", vector("a"), pair=_momentum_pair)


def _momentum_variant(dim, multiphase, generalised, interface):
    @njit(cache=True, parallel=True, fastmath=contracted())
    def momentum_d(x, v, vw, m, rho, p, prho2, irho, mu, kind, body, half, code, sigma, h, n, alpha, beta, c0, nu,
                   wall_viscous, multiphase_arg, gravity, a):
        # multiphase, generalised, interface: this variant's constants (the arguments chose the variant)
        rows = half[0].shape[0]
        for i in prange(rows):
            for d in range(dim):
                a[i, d] = 0.0
        _momentum_walk(half, a=a, x=x, v=v, vw=vw, m=m, rho=rho, p=p, prho2=prho2, irho=irho, mu=mu, kind=kind,
                       code=code, dim=dim, fac_h=sigma / h ** (dim + 2), inv_h=1.0 / h, eta2=0.01 * h * h, h=h,
                       alpha=alpha, beta=beta, c0=c0, nu=nu, wall_viscous=wall_viscous, multiphase=multiphase,
                       generalised=generalised, interface=interface, body=body)
        for i in prange(n):
            if kind[i] == FLUID:
                for d in range(dim):
                    a[i, d] += gravity[d]
    return momentum_d


def _continuity_variant(dim, several, with_number_density):
    @njit(cache=True, parallel=True, fastmath=contracted())
    def continuity_d(x, v, m, rho, kind, mat, half, code, sigma, h, n, delta, c0_t, rho0_t, gravity, drho,
                     with_number_density_arg, rhon, vol):
        # several, with_number_density: this variant's constants (the arguments chose the variant)
        dch_t = np.empty(c0_t.shape[0])
        hydro_t = np.empty(c0_t.shape[0])
        for k in range(c0_t.shape[0]):
            dch_t[k] = delta * h * c0_t[k]
            hydro_t[k] = rho0_t[k] / (c0_t[k] * c0_t[k])
        w0 = shape(code, dim, 0.0)
        for i in prange(half[0].shape[0]):
            drho[i] = 0.0
            if delta > 0.0 or several:  # a wall's volume: its lattice cell m / rho0 (walls carry material 0's rho0)
                vol[i] = m[i] / (rho[i] if kind[i] == FLUID or not several else rho0_t[0])
            if with_number_density:
                # the particle's own W(0) first; a wall row's volume is its own density's (its lattice
                # cell, the wall state's rho at the last evaluation): walls sum no number density
                rhon[i] = w0 if kind[i] == FLUID else rho[i]
        if with_number_density:
            _continuity_number_walk(half, drho=drho, rhon=rhon, x=x, v=v, m=m, vol=vol, rho=rho, kind=kind, mat=mat,
                                    code=code, dim=dim, fac_h=sigma / h ** (dim + 2), inv_h=1.0 / h,
                                    eta2=0.01 * h * h, dch0=dch_t[0], hydro0=hydro_t[0], dch_t=dch_t,
                                    hydro_t=hydro_t, several=several, gravity=gravity)
            fac_w = sigma / h**dim
            for i in prange(n):
                if kind[i] == FLUID:
                    rhon[i] *= m[i] * fac_w
        else:
            _continuity_walk(half, drho=drho, x=x, v=v, m=m, vol=vol, rho=rho, kind=kind, mat=mat, code=code, dim=dim,
                             fac_h=sigma / h ** (dim + 2), inv_h=1.0 / h, eta2=0.01 * h * h, dch0=dch_t[0],
                             hydro0=hydro_t[0], dch_t=dch_t, hydro_t=hydro_t, several=several, gravity=gravity)
    return continuity_d


# the variant's constants: the multiphase pressure term; a viscosity per row (mu not empty);
# interface markers (body not empty)
momentum = by_dimension(None, _momentum_variant, 13, flag=lambda a: (a[22], a[8].shape[0] > 0, a[10].shape[0] > 0),
                        name="momentum", doc=_MOMENTUM_DOC,
                        params="x v vw m rho p prho2 irho mu kind body half code dim sigma h n alpha beta c0 nu "
                               "wall_viscous multiphase gravity a")
continuity = by_dimension(None, _continuity_variant, 8, flag=lambda a: (a[5].shape[0] > 0, a[17]),  # materials, rhon
                          name="continuity", doc=_CONTINUITY_DOC,
                          params="x v m rho kind mat half code dim sigma h n delta c0_t rho0_t gravity drho "
                                 "with_number_density rhon vol")
