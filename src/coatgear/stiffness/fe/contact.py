"""Unilateral frictionless contact of two elastic bodies through their surface compliance matrices.

Discretisation (influence-matrix method; Johnson, *Contact Mechanics*, 1985, §5.9 and
Kalker's active-set idea; for gears Vijayakar, IJNME 31:525, 1991, combined FE/surface
formulation): the contact pressure is a piecewise-linear field p(ξ) = Σ p_k φ_k(ξ) on a
grid of nodes across the contact; C (m/Pa) maps nodal pressures to the φ-weighted mean
normal approach of both surfaces (from the FE compliance of each body), g0 is the initial
separation along the line of action, and a rigid-body coordinate θ (pinion rotation,
or a rigid approach in the validation problems) closes the gap by arm_k θ.  The problem

    h = g0 − arm θ + C p ≥ 0,   p ≥ 0,   p_k h_k = 0,   Σ_k w_k arm_k p_k = Q

(Q the applied torque or force, w_k the force per unit nodal pressure) is a linear
complementarity problem with one equality; it is solved exactly by a primal active-set
iteration (remove nodes in tension, add penetrating nodes, repeat).  No pressure shape is
assumed: contact zone, pressure and load sharing between several pairs all come out.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .settings import FEModelError


@dataclass(frozen=True)
class ContactSolution:
    pressure_Pa: np.ndarray
    rigid: float  # θ (rad) or rigid approach (m)
    active: np.ndarray  # bool mask
    gap_m: np.ndarray
    iterations: int


def solve_contact(C: np.ndarray, gap0_m: np.ndarray, arm: np.ndarray, weight: np.ndarray, load: float,
                  max_iter: int = 500) -> ContactSolution:
    """Active-set solution of the contact LCP above (see module docstring)."""
    n = len(gap0_m)
    warm = weight * arm
    p_ref = load / np.sum(warm)
    c_ref = float(np.mean(np.diag(C)))
    th_ref = c_ref * p_ref / float(np.mean(arm))
    active = np.ones(n, dtype=bool)
    tol = 1e-12 * max(c_ref * p_ref, 1e-30)
    for it in range(1, max_iter + 1):
        A = np.flatnonzero(active)
        m = len(A)
        M = np.zeros((m + 1, m + 1))
        M[:m, :m] = C[np.ix_(A, A)] * p_ref
        M[:m, m] = -arm[A] * th_ref
        M[m, :m] = warm[A] * p_ref / load
        rhs = np.concatenate([-gap0_m[A], [1.0]])
        try:
            sol = np.linalg.solve(M, rhs)
        except np.linalg.LinAlgError:
            raise FEModelError("contact solve: singular active-set system") from None
        p = np.zeros(n)
        p[A] = sol[:m] * p_ref
        theta = sol[m] * th_ref
        if np.any(p[A] < 0):
            neg = A[p[A] < 0]
            active[neg] = False
            if not active.any():
                raise FEModelError("contact solve: every node went into tension")
            continue
        h = gap0_m - arm * theta + C @ p
        pen = (~active) & (h < -tol - 1e-9 * np.abs(gap0_m))
        if not pen.any():
            return ContactSolution(p, float(theta), active.copy(), h, it)
        active |= pen
    raise FEModelError(f"contact solve: active set did not settle in {max_iter} iterations")


def interpolation_matrix(x_from: np.ndarray, x_to: np.ndarray, outside: str = "zero") -> np.ndarray:
    """Dense matrix T with (T f)(x_to) = piecewise-linear interpolant of nodal values f at x_from.

    ``x_from`` ascending.  ``outside="zero"``: zero beyond the end nodes' half-cell;
    ``"clamp"``: constant extrapolation.
    """
    x_from = np.asarray(x_from, float)
    x_to = np.asarray(x_to, float)
    T = np.zeros((len(x_to), len(x_from)))
    j = np.clip(np.searchsorted(x_from, x_to) - 1, 0, len(x_from) - 2)
    f = (x_to - x_from[j]) / (x_from[j + 1] - x_from[j])
    rows = np.arange(len(x_to))
    fc = np.clip(f, 0.0, 1.0)
    T[rows, j] = 1 - fc
    T[rows, j + 1] += fc
    if outside == "zero":
        h0, h1 = x_from[1] - x_from[0], x_from[-1] - x_from[-2]
        lo = x_to < x_from[0]
        hi = x_to > x_from[-1]
        T[lo, 0] = np.clip(1 - (x_from[0] - x_to[lo]) / h0, 0, 1)
        T[hi, -1] = np.clip(1 - (x_to[hi] - x_from[-1]) / h1, 0, 1)
        T[lo, 1] = 0
        T[hi, -2] = 0
    return T
