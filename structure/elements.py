"""The biquadratic quadrilateral (Q9) in the reference configuration: shape functions, Gauss
points, and each element's shape-function gradients with respect to the reference position X.

On the square [-1, 1]^2, node a at (xi_a, eta_a) has N_a(xi, eta) = L_{xi_a}(xi) L_{eta_a}(eta)
with the quadratic Lagrange polynomials L_-1(s) = s (s - 1) / 2, L_0(s) = 1 - s^2,
L_1(s) = s (s + 1) / 2. The 3 x 3 Gauss rule (points 0, +-sqrt(3/5), weights 8/9, 5/9) integrates
the element's mass and, at small strain, its stiffness exactly on an undistorted element.

A total-Lagrangian element needs these once: at Gauss point q of element e,
J = sum_a X_a (x) dN_a/dxi, grad_X N_a = J^-T dN_a/dxi and the weight w_q det J, all fixed for the
run (:func:`reference_gradients`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .mesh import Q9_NODES

_G = math.sqrt(0.6)
GAUSS_1D = np.array([-_G, 0.0, _G])
WEIGHTS_1D = np.array([5.0, 8.0, 5.0]) / 9.0
# the 9 points (xi, eta) and their weights, eta-major
GAUSS = np.array([[x, y] for y in GAUSS_1D for x in GAUSS_1D])
WEIGHTS = np.array([wx * wy for wy in WEIGHTS_1D for wx in WEIGHTS_1D])


def _lagrange(s, node):
    """L and dL/ds of the node at -1, 0 or 1, at s."""
    if node < 0:
        return 0.5 * s * (s - 1.0), s - 0.5
    if node > 0:
        return 0.5 * s * (s + 1.0), s + 0.5
    return 1.0 - s * s, -2.0 * s


def shape(xi: float, eta: float) -> tuple[np.ndarray, np.ndarray]:
    """N (9) and dN/d(xi, eta) (9 x 2) at a point of the reference square."""
    N, dN = np.empty(9), np.empty((9, 2))
    for a, (na, ma) in enumerate(Q9_NODES):
        lx, dlx = _lagrange(xi, na)
        ly, dly = _lagrange(eta, ma)
        N[a], dN[a, 0], dN[a, 1] = lx * ly, dlx * ly, lx * dly
    return N, dN


SHAPE = np.array([shape(*p)[0] for p in GAUSS])        # (9 points, 9 nodes)
SHAPE_GRADIENT = np.array([shape(*p)[1] for p in GAUSS])  # (9 points, 9 nodes, 2)


def reference_gradients(nodes: np.ndarray, elements: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(grad_X N, w det J): E x 9 points x 9 nodes x 2, and E x 9. An element whose Jacobian is
    not positive at a Gauss point (inverted, or its nodes out of the Q9 order) is refused."""
    X = nodes[elements]                                  # E x 9 nodes x 2
    J = np.einsum("ean,qnb->eqab", X.transpose(0, 2, 1), SHAPE_GRADIENT)  # dX_a / dxi_b
    det = J[..., 0, 0] * J[..., 1, 1] - J[..., 0, 1] * J[..., 1, 0]
    if np.any(det <= 0.0):
        bad = int(np.flatnonzero((det <= 0.0).any(axis=1))[0])
        raise ValueError(f"structure: element {bad} is inverted or its nodes are not in the quad9 order "
                         "(corners counter-clockwise, then the mid-sides, then the centre)")
    inv = np.linalg.inv(J)                               # dxi_b / dX_a
    grad = np.einsum("qnb,eqba->eqna", SHAPE_GRADIENT, inv)
    return np.ascontiguousarray(grad), det * WEIGHTS[None, :]


@njit(inline="always")
def deformation_gradient(x, elements, grad, e, q, F):
    """F = sum_a x_a (x) grad_X N_a at Gauss point q of element e, into the in-plane block of the
    3 x 3 array F (its z row and column left as they are: plane strain, F_zz = 1)."""
    for r in range(2):
        for c in range(2):
            s = 0.0
            for a in range(9):
                s += x[elements[e, a], r] * grad[e, q, a, c]
            F[r, c] = s


def locate(nodes: np.ndarray, elements: np.ndarray, points: np.ndarray, tol: float = 1e-10):
    """(element, xi (P x 2), N (P x 9)) of each point in the reference mesh: the first element,
    in element order, whose map X(xi) = sum_a N_a(xi) X_a reaches the point from inside the
    square (Newton's method from its centre); element -1 for a point outside every element."""
    points = np.asarray(points, float)
    found = np.full(len(points), -1, np.int64)
    xi = np.zeros((len(points), 2))
    N = np.zeros((len(points), 9))
    for e, nodes_e in enumerate(elements):
        X = nodes[nodes_e]
        lo, hi = X.min(axis=0) - tol, X.max(axis=0) + tol
        todo = np.flatnonzero((found < 0) & np.all((points >= lo) & (points <= hi), axis=1))
        for p in todo:
            s = np.zeros(2)
            for _ in range(30):
                n, dn = shape(*s)
                r = points[p] - n @ X
                J = X.T @ dn  # dX_a / dxi_b
                step = np.linalg.solve(J, r)
                s += step
                if np.abs(step).max() < 1e-14:
                    break
            if np.all(np.abs(s) <= 1.0 + 1e-9):
                found[p], xi[p] = e, s
                N[p] = shape(*s)[0]
    return found, xi, N
