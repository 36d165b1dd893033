"""Verification problems of the FE building blocks against closed-form solutions.

* :func:`hertz_cylinder_on_flat` – plane-strain frictionless line contact of an elastic
  cylinder on an elastic block, solved with the same influence-matrix/active-set machinery
  as the gears; compared with Hertz: a = √(4 w R / (π E*)), p0 = 2 w / (π a)
  (Johnson, *Contact Mechanics*, 1985, §4.3, eqs. 4.43–4.45).
* :func:`cantilever_tip_deflection` – clamped rectangular beam with a parabolic end shear;
  compared with Timoshenko beam theory δ = P L³/(3 E I) + P L/(κ G A), Cowper's
  κ = 10(1+ν)/(12+11ν) for a rectangle (Cowper, J. Appl. Mech. 33:335, 1966; Timoshenko &
  Goodier 1970, §21 for the elasticity solution).

Returned as plain dicts (no I/O); used by tests/test_fe_validation.py and the benchmark.
"""

from __future__ import annotations

import numpy as np

from .assemble import boundary_facets_near, elastic_body, facet_traction_operator, lame_parameters
from .contact import solve_contact
from .mesh import SUBSTRATE, mesh_outline
from .model import hertz_half_width_m


def _hat(grid, spacing):
    def weights(coord):
        return np.clip(1.0 - np.abs(coord[None, :] - grid[:, None]) / spacing, 0.0, None)

    return weights


def hertz_cylinder_on_flat(radius_m: float = 10e-3, line_load_N_per_m: float = 3.0e5, youngs_modulus_Pa: float = 210e9,
                           poisson_ratio: float = 0.3, fine_size_m: float = 5e-6, grid_spacing_m: float = 10e-6,
                           window_half_widths: float = 1.5, fine_radius_factor: float = 2.5) -> dict:
    """FE contact of a half-disc (rigid coupling on its flat top) on a clamped block; Hertz comparison.

    Pressure nodes are at the same x on both bodies (hats in the x coordinate), so the two
    compliance matrices add directly.  a_fe and p0_fe come from a least-squares fit of
    p² = p0² (1 − x²/a²) to the nodal pressures above 20 % of the peak.
    """
    E, nu = youngs_modulus_Pa, poisson_ratio
    a_h = hertz_half_width_m(line_load_N_per_m, radius_m, np.inf, E, nu, E, nu)
    p0_h = 2.0 * line_load_N_per_m / (np.pi * a_h)
    half = window_half_widths * a_h
    n = int(np.ceil(half / grid_spacing_m))
    x = np.arange(-n, n + 1) * (half / n)
    dx = float(x[1] - x[0])
    R, W, H = radius_m, 2.0 * radius_m, 2.0 * radius_m
    coarse = R / 10
    block = mesh_outline("block", [("line", (-W, -H), (W, -H)), ("line", (W, -H), (W, 0.0)), ("line", (W, 0.0), (0.0, 0.0)),
                                   ("line", (0.0, 0.0), (-W, 0.0)), ("line", (-W, 0.0), (-W, -H))],
                         (0.0, 0.0), fine_size_m, coarse, fine_radius_factor * half, 0.3)
    disc = mesh_outline("cylinder", [("arc", (-R, R), (0.0, R), (0.0, 0.0)), ("arc", (0.0, 0.0), (0.0, R), (R, R)),
                                     ("line", (R, R), (-R, R))],
                        (0.0, 0.0), fine_size_m, coarse, fine_radius_factor * half, 0.3)
    mats = {SUBSTRATE: (E, nu)}
    b_block = elastic_body(block, mats, "strain", 2, clamped=lambda p: p[1] < -H + 1e-9)
    b_disc = elastic_body(disc, mats, "strain", 2, clamped=lambda p: p[1] > R - 1e-9)
    hats = _hat(x, dx)
    m = np.full(len(x), dx)
    m[[0, -1]] = 0.5 * dx

    def block_w(pts):  # top face, inward normal −y
        return hats(pts[:, 0])[:, :, None] * np.array([0.0, -1.0])[None, None, :]

    def disc_w(pts):  # inward normal towards the centre
        nrm = np.array([0.0, R])[None, :] - pts
        nrm /= np.linalg.norm(nrm, axis=1)[:, None]
        return hats(pts[:, 0])[:, :, None] * nrm[None, :, :]

    C = np.zeros((len(x), len(x)))
    for body, wfn, y0 in ((b_block, block_w, 0.0), (b_disc, disc_w, None)):
        facets = boundary_facets_near(body, (0.0, 0.0), half + 2 * dx)
        mid = body.mesh.p[:, body.mesh.facets[:, facets]].mean(axis=1)
        keep = np.abs(mid[1]) < 1e-9 if y0 is not None else mid[1] < 0.5 * R
        G = facet_traction_operator(body, facets[keep], wfn, coord_fn=lambda q: q[:, 0], breaks=x)
        U = body.solve(G.T.toarray())
        C += (G @ U) / m[:, None]
    C = 0.5 * (C + C.T)
    gap0 = R - np.sqrt(R**2 - x**2)
    sol = solve_contact(C, gap0, np.ones_like(x), m, line_load_N_per_m)
    p = sol.pressure_Pa
    fit = p > 0.2 * p.max()
    A = np.column_stack([np.ones(fit.sum()), x[fit] ** 2])
    c0, c1 = np.linalg.lstsq(A, p[fit] ** 2, rcond=None)[0]
    p0_fe, a_fe = float(np.sqrt(c0)), float(np.sqrt(-c0 / c1))
    return {"a_fe_m": a_fe, "a_hertz_m": a_h, "p0_fe_Pa": p0_fe, "p0_hertz_Pa": p0_h,
            "p_max_node_Pa": float(p.max()), "x_m": x, "pressure_Pa": p,
            "force_check_N_per_m": float(np.sum(p * m)),
            "n_elements": block.n_elements + disc.n_elements, "active_nodes": int(sol.active.sum())}


def cantilever_tip_deflection(length_m: float = 40e-3, height_m: float = 4e-3, force_N_per_m: float = 1e4,
                              youngs_modulus_Pa: float = 210e9, poisson_ratio: float = 0.3, size_m: float = 0.5e-3,
                              plane: str = "stress", element_order: int = 2) -> dict:
    """Clamped beam (x=0), parabolic shear resultant P at x=L; FE vs Timoshenko tip deflection at mid-height."""
    L, h, P = length_m, height_m, force_N_per_m
    beam = mesh_outline("beam", [("line", (0.0, -h / 2), (L, -h / 2)), ("line", (L, -h / 2), (L, h / 2)),
                                 ("line", (L, h / 2), (0.0, h / 2)), ("line", (0.0, h / 2), (0.0, -h / 2))],
                        None, size_m, size_m, size_m, 0.3)
    E, nu = youngs_modulus_Pa, poisson_ratio
    body = elastic_body(beam, {SUBSTRATE: (E, nu)}, plane, element_order, clamped=lambda p: p[0] < 1e-12)
    facets = body.mesh.boundary_facets()
    mid = body.mesh.p[:, body.mesh.facets[:, facets]].mean(axis=1)
    end = facets[np.abs(mid[0] - L) < 1e-12]

    def shear(pts):  # τ(y) = 3P/(2h) (1 − (2y/h)²), acting in +y
        tau = 1.5 * P / h * (1.0 - (2.0 * pts[:, 1] / h) ** 2)
        return (tau[:, None] * np.array([0.0, 1.0])[None, :])[None, :, :]

    F = facet_traction_operator(body, end, shear).toarray()[0]
    u = body.solve(F)
    tip = np.flatnonzero((np.abs(body.mesh.p[0] - L) < 1e-12) & (np.abs(body.mesh.p[1]) < 1e-12))
    if tip.size != 1:
        raise RuntimeError("beam mesh has no node at the tip centre")
    v_fe = float(u[body.basis.nodal_dofs[1, tip[0]]])
    lam, mu = lame_parameters(E, nu, plane)
    E_beam = E if plane == "stress" else E / (1 - nu**2)
    I, A = h**3 / 12.0, h
    kappa = 10 * (1 + nu) / (12 + 11 * nu)
    v_th = P * L**3 / (3 * E_beam * I) + P * L / (kappa * mu * A)
    return {"tip_deflection_fe_m": v_fe, "tip_deflection_timoshenko_m": float(v_th),
            "bending_only_m": float(P * L**3 / (3 * E_beam * I)), "n_elements": beam.n_elements,
            "applied_force_check_N_per_m": float(F.sum())}
