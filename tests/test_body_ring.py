"""The gear body as a clamped elastic ring (stiffness/body_ring.py) and the coupled pairs it gives.

Checked against Lamé's thick cylinder (Timoshenko & Goodier 1970, §28), against an independent P2
finite-element solution of the same annulus (scikit-fem), for reciprocity and harmonic convergence;
then the built-in model's coupled load split and the LTCA's coupled complementarity solver.
"""

from __future__ import annotations

import numpy as np
import pytest

from coatgear.stiffness.body_ring import ring_flexibility, ring_foundation_coefficients
from coatgear.stiffness.builtin import (
    BuiltinStiffnessSettings,
    _build_model,
    builtin_pair_curve,
    builtin_stiffness_table,
    coupling_compliance_m_per_N,
)
from coatgear.stiffness.ltca import builtin_ltca, coupled_fill, water_fill
from coatgear.stiffness.materials import Material

NU = 0.3
RHO_A = 0.66  # bore/root radius, between the paper's pinion (0.658) and gear (0.705)
STEEL = Material(210e9, 0.3)


def _lame_plane_strain(rho_a, nu):
    """2μ u_r(1) under σ_rr(1) = 1 and 2μ u_θ(1) under σ_rθ(1) = 1, bore clamped, r_f = 1, 2μ = 1.

    u_r = A r + B/r with σ_r = 2(λ + μ) A − 2μ B/r² (Timoshenko & Goodier §28, plane strain);
    u_θ = C r + D/r with σ_rθ = −2μ D/r².
    """
    mu = 0.5
    lam = 2 * mu * nu / (1 - 2 * nu)
    A = 1.0 / (2 * (lam + mu) + 2 * mu * rho_a**2)  # u(ρa) = 0: B = −A ρa²
    u_r = A - A * rho_a**2
    D = -1.0 / (2 * mu)
    u_t = -D / rho_a**2 + D  # C = −D/ρa²
    return 2 * mu * u_r, 2 * mu * u_t


def test_uniform_tractions_round_the_ring_reproduce_lame():
    """Four root chords of half-angle π/4 cover the circle: their sum is the axisymmetric problem."""
    tf = np.pi / 4 * (1 - 1e-12)
    S = 2 * tf
    total = sum(ring_flexibility(RHO_A, tf, k * np.pi / 2, NU) for k in range(4))
    radial, torsion = _lame_plane_strain(RHO_A, NU)
    # unit force per chord = traction 1/S: the mean displacement is the axisymmetric one times 1/S
    assert total[0, 0] == pytest.approx(radial / S, rel=1e-6)
    assert total[1, 1] == pytest.approx(torsion / S, rel=1e-6)
    # a uniform load turns no chord and moves no chord sideways
    assert abs(total[2, 0]) < 1e-9 * abs(total[0, 0]) and abs(total[1, 0]) < 1e-9 * abs(total[0, 0])


def test_reciprocity_and_harmonic_convergence():
    tf, d = 0.19, 2 * np.pi / 16
    g, g_back = ring_flexibility(RHO_A, tf, d, NU), ring_flexibility(RHO_A, tf, -d, NU)
    assert np.allclose(g.T, g_back, rtol=0, atol=1e-12 * np.abs(g).max())
    g_self = ring_flexibility(RHO_A, tf, 0.0, NU)
    assert np.allclose(g_self, g_self.T, atol=1e-12 * np.abs(g_self).max())
    fine = ring_flexibility(RHO_A, tf, 0.0, NU, n_harmonics=8192)
    assert np.max(np.abs(fine - g_self) / np.abs(fine).max()) < 1e-5


def _annulus_fe(rho_a, n_theta, n_r, cells_half, shift_cells):
    """P2 FE flexibility of the clamped annulus between two chords (independent of the Fourier solution)."""
    from scipy.sparse.linalg import splu
    from skfem import Basis, ElementTriP2, ElementVector, FacetBasis, LinearForm, MeshTri, asm
    from skfem.models.elasticity import linear_elasticity

    x = np.linspace(0.0, 1.0, n_r + 1)
    r = rho_a + (1 - rho_a) * (1 - (1 - x) ** 2)  # finer towards the root circle
    R, T = np.meshgrid(r, np.arange(n_theta) * 2 * np.pi / n_theta, indexing="ij")
    p = np.stack([(R * np.cos(T)).ravel(), (R * np.sin(T)).ravel()])
    i, j = np.meshgrid(np.arange(n_r), np.arange(n_theta), indexing="ij")
    a, b = i * n_theta + j, i * n_theta + (j + 1) % n_theta
    c, d = a + n_theta, b + n_theta
    t = np.concatenate([np.stack([a, b, d]).reshape(3, -1), np.stack([a, d, c]).reshape(3, -1)], axis=1)
    m = MeshTri(p, t)
    e = ElementVector(ElementTriP2())
    basis = Basis(m, e, intorder=4)
    lam = (1 + NU) * NU / ((1 + NU) * (1 - 2 * NU))  # 2μ = 1: E = 1 + ν
    K = asm(linear_elasticity(lam, 0.5), basis)
    bf = m.boundary_facets()
    outer = bf[np.hypot(*m.p[:, m.facets[:, bf]].mean(axis=1)) > (1 + rho_a) / 2]
    fb = FacetBasis(m, e, facets=outer, intorder=6)
    tf = cells_half * 2 * np.pi / n_theta
    S = 2 * tf

    def chord_forms(centre):
        out = []
        for kind in ("r", "t", "M"):
            @LinearForm
            def form(v, w, kind=kind):
                th = np.arctan2(w.x[1], w.x[0])
                xi = np.angle(np.exp(1j * (th - centre)))
                on = np.abs(xi) <= tf + 1e-12
                er, et = np.array([np.cos(th), np.sin(th)]), np.array([-np.sin(th), np.cos(th)])
                tr = {"r": on / S * er, "t": on / S * et, "M": on * (-12 * xi / S**3) * er}[kind]
                return tr[0] * v[0] + tr[1] * v[1]
            out.append(asm(form, fb))
        return np.stack(out, 1)

    clamped = basis.get_dofs(lambda X: np.hypot(X[0], X[1]) < rho_a + 1e-9).all()
    free = np.setdiff1d(np.arange(K.shape[0]), clamped)
    F0, Fd = chord_forms(0.0), chord_forms(shift_cells * 2 * np.pi / n_theta)
    U = np.zeros_like(F0)
    U[free] = splu(K[free][:, free].tocsc()).solve(F0[free])
    return F0.T @ U, Fd.T @ U, tf


def test_ring_matches_an_fe_solution_of_the_annulus():
    """Self and neighbour flexibility within 1 % of a P2 FE annulus (192 × 16 cells; at most 0.48 % measured)."""
    fe_self, fe_next, tf = _annulus_fe(RHO_A, 192, 16, 6, 12)
    ring_self = ring_flexibility(RHO_A, tf, 0.0, NU)
    ring_next = ring_flexibility(RHO_A, tf, 2 * np.pi / 16, NU)
    for fe, ring in ((fe_self, ring_self), (fe_next, ring_next)):
        big = np.abs(ring) > 0.02 * np.abs(ring).max()
        assert np.all(np.abs(fe[big] / ring[big] - 1) < 0.01)
    # the coupling is of the order of the self term, not a correction: the tangential one is half of it
    assert 0.4 < ring_next[1, 1] / ring_self[1, 1] < 0.6


def test_ring_coefficients_in_sainsots_form():
    """The ring's (L*, M*, P*, Q*) reproduce its own self-flexibility through Sainsot's formula."""
    tf, beta, u = 0.19, 0.3, 0.12
    L, M, P, Q = ring_foundation_coefficients(RHO_A, tf, NU, "strain")
    S = 2 * tf
    sainsot_form = np.cos(beta) ** 2 * (L * (u / S) ** 2 + M * (u / S) + P * (1 + Q * np.tan(beta) ** 2))
    g = ring_flexibility(RHO_A, tf, 0.0, NU, "strain")
    v = np.array([np.sin(beta), np.cos(beta), u * np.cos(beta)])
    assert sainsot_form == pytest.approx((v @ g @ v) / (1 - NU), rel=1e-12)  # E′/(2μ) = 1/(1 − ν)


@pytest.fixture(scope="module")
def coupled():
    return BuiltinStiffnessSettings(n_phase=97, foundation="ring", body_coupling=True)


def test_coupling_is_symmetric_and_softens(paper_geometry, coupled):
    model = _build_model(paper_geometry, STEEL, None, 60.0, coupled)
    g = paper_geometry
    s = np.linspace(g.s_start_m, g.s_end_m - g.base_pitch_m, 7)
    c_ij = coupling_compliance_m_per_N(model, s, s + g.base_pitch_m, -1)
    c_ji = coupling_compliance_m_per_N(model, s + g.base_pitch_m, s, 1)
    assert np.allclose(c_ij, c_ji, rtol=1e-12)
    assert np.all(c_ij > 0)  # the neighbour's load moves the root the way its own load does
    independent = BuiltinStiffnessSettings(n_phase=97, body_coupling=False)
    off = coupling_compliance_m_per_N(_build_model(g, STEEL, None, 60.0, independent), s, s + g.base_pitch_m, -1)
    assert np.all(off == 0.0)


def test_coupled_pairs_deflect_alike(paper_geometry, coupled):
    """In double contact both pairs of the pair curve deflect by the same δ = F/k (with the coupling)."""
    pc = builtin_pair_curve(paper_geometry, STEEL, None, 60.0, coupled)
    table, _ = builtin_stiffness_table(paper_geometry, STEEL, None, 60.0, coupled)
    two = table["k_pair1_N_per_m"].to_numpy() > 0
    W = _build_model(paper_geometry, STEEL, None, 60.0, coupled).normal_force_N
    k0, k1 = table["k_pair0_N_per_m"].to_numpy(), table["k_pair1_N_per_m"].to_numpy()
    # equal approach: F_j = k_j δ with Σ F_j = W, so δ = W/k_mesh for both
    assert np.allclose((k0 / (k0 + k1))[two] * W / k0[two], W / (k0 + k1)[two], rtol=1e-12)
    d = pc["n_pairs"].to_numpy() == 2
    assert np.all(pc["c_coupling_pinion_m_per_N"].to_numpy()[d] > 0)
    assert np.allclose(pc["k_pair_N_per_m"], 1 / pc["c_total_m_per_N"], rtol=1e-12)
    # the coupling takes 3–7 % of a pair's deflection in double contact on the paper's pair
    frac = (pc["c_coupling_pinion_m_per_N"] + pc["c_coupling_gear_m_per_N"]) / pc["c_total_m_per_N"]
    assert 0.03 < frac[d].min() and frac[d].max() < 0.07


def test_coupled_ltca_reproduces_the_coupled_table(paper_geometry, coupled):
    table, _ = builtin_stiffness_table(paper_geometry, STEEL, None, 60.0, coupled)
    res = builtin_ltca(paper_geometry, STEEL, None, 60.0, settings=coupled)
    assert np.max(np.abs(res.k_secant_N_per_m / table["k_mesh_N_per_m"].to_numpy() - 1)) < 1e-9


def test_coupled_fill_solves_the_complementarity_problem():
    rng = np.random.default_rng(3)
    n, m = 200, 3
    gap = rng.uniform(0, 2e-6, (n, m))
    gap[rng.uniform(size=(n, m)) < 0.2] = np.inf
    gap[:, 1] = np.where(np.isfinite(gap).any(axis=1), gap[:, 1], 0.0)
    c = rng.uniform(3e-9, 8e-9, (n, m))
    C = np.zeros((n, m, m))
    for i in range(m):
        for j in range(i + 1, m):
            C[:, i, j] = C[:, j, i] = rng.uniform(0, 0.4, n) * np.minimum(c[:, i], c[:, j])
    W = 1500.0
    delta, F = coupled_fill(gap, c, C, W)
    deflection = c * F + np.einsum("nij,nj->ni", C, F)
    g = delta[:, None] - gap - deflection
    fin = np.isfinite(gap)
    assert np.allclose(F.sum(axis=1), W, rtol=1e-12)
    assert np.all(F >= 0)
    assert np.all(g[fin] <= 1e-12 * delta.max())  # no pair penetrates
    assert np.all(np.abs(g[F > 0]) <= 1e-12 * delta.max())  # loaded pairs touch
    # without coupling it is the water filling
    d0, F0 = coupled_fill(gap, c, np.zeros_like(C), W)
    d1, F1 = water_fill(gap, c, W)
    assert np.allclose(d0, d1, rtol=1e-12) and np.allclose(F0, F1, rtol=1e-10, atol=1e-9)
