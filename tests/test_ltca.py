"""Loaded tooth contact analysis on the built-in compliances (docs/modifications.md §3–4)."""

import itertools

import numpy as np
import pytest

from coatgear.stiffness.builtin import Coating, Material, builtin_stiffness_table
from coatgear.stiffness.ltca import PAIR_OFFSETS, builtin_ltca, solve_ltca, water_fill
from coatgear.tooth_modifications import (
    REGION_GEAR_TIP,
    REGION_PINION_TIP,
    FlankModifications,
    PairModifications,
    ProfileRelief,
    ProfileStart,
    TipRounding,
    pair_separation,
    resolve_pair,
)

STEEL = Material(210e9, 0.3)
DLC_420 = Coating(55e-6, 420e9, 0.3)


def long_tip_relief(g, amount_m, shape="linear"):
    """Harris's long relief on both gears: from the single-contact boundary to the tip."""
    return PairModifications(
        FlankModifications(tip_relief=ProfileRelief(amount_m, ProfileStart("roll_angle", g.s_single_end_m / g.base_radius_pinion_m), shape)),
        FlankModifications(tip_relief=ProfileRelief(amount_m, ProfileStart("roll_angle", (g.loa_length_m - g.s_single_begin_m) / g.base_radius_gear_m), shape)),
    )


@pytest.mark.parametrize("coating", [None, DLC_420], ids=["uncoated", "420GPa"])
def test_unmodified_sharp_pair_reproduces_the_builtin_table(paper_geometry, coating):
    table, _ = builtin_stiffness_table(paper_geometry, STEEL, coating, 60.0)
    res = builtin_ltca(paper_geometry, STEEL, coating, 60.0)
    assert np.array_equal(res.te_unloaded_m, np.zeros(len(table)))
    assert np.max(np.abs(res.k_secant_N_per_m / table["k_mesh_N_per_m"].to_numpy() - 1)) < 1e-9
    k0, k1 = table["k_pair0_N_per_m"].to_numpy(), table["k_pair1_N_per_m"].to_numpy()
    assert np.max(np.abs(res.k_pair_secant_N_per_m[:, 1] / k0 - 1)) < 1e-9
    two = k1 > 0
    assert np.max(np.abs(res.k_pair_secant_N_per_m[two, 2] / k1[two] - 1)) < 1e-9
    assert np.all(res.load_N[~two, 2] == 0) and np.all(res.load_N[:, 0] == 0)  # no contact off the path
    # the load-dependent Hertz term softens: tangent above secant
    assert np.all(res.k_tangent_N_per_m > res.k_secant_N_per_m)


def test_two_springs_with_a_gap_split_the_load_in_closed_form():
    k1, k2, gap = 2.0e8, 3.0e8, 4e-6
    W = np.array([100.0, k1 * gap * 0.999, k1 * gap * 1.001, 5000.0])
    delta, F = water_fill(np.tile([0.0, gap], (4, 1)), np.tile([1 / k1, 1 / k2], (4, 1)), W)
    one = W <= k1 * gap
    d_ref = np.where(one, W / k1, (W + k2 * gap) / (k1 + k2))
    assert delta == pytest.approx(d_ref, rel=1e-14)
    assert F[:, 0] == pytest.approx(k1 * d_ref, rel=1e-14)
    assert F[:, 1] == pytest.approx(np.where(one, 0.0, k2 * (d_ref - gap)), rel=1e-14, abs=1e-12)
    # and through the nonlinear driver with a constant compliance: one step
    d2, F2, it = solve_ltca(np.tile([0.0, gap], (4, 1)), lambda F: np.tile([1 / k1, 1 / k2], (len(F), 1)), 5000.0)
    assert d2 == pytest.approx((5000.0 + k2 * gap) / (k1 + k2), rel=1e-14) and it <= 2
    # a compliance that keeps changing is refused, not returned half-solved
    flip = iter(range(10**6))
    with pytest.raises(ValueError, match="did not converge in 5 iterations"):
        solve_ltca(np.tile([0.0, gap], (4, 1)), lambda F: np.tile([1 / k1, (1 + next(flip) % 2) / k2], (len(F), 1)),
                   5000.0, max_iter=5)


def test_water_filling_is_the_complementarity_solution():
    """Against brute force: the one active set whose loads are ≥ 0 and whose idle pairs stay open."""
    rng = np.random.default_rng(7)
    n = 400
    gap = rng.uniform(0, 10e-6, (n, 3)) * (rng.random((n, 3)) < 0.8)
    gap[rng.random((n, 3)) < 0.15] = np.inf
    gap[:, 1] = np.minimum(gap[:, 1], 5e-6)  # one pair always reachable
    c = rng.uniform(2e-9, 8e-9, (n, 3))
    W = rng.uniform(100, 4000, n)
    delta, F = water_fill(gap, c, W)
    for i in range(n):
        sols = []
        for act in itertools.product([0, 1], repeat=3):
            a = np.array(act, bool) & np.isfinite(gap[i])
            if not a.any():
                continue
            d = (W[i] + np.sum(gap[i, a] / c[i, a])) / np.sum(1 / c[i, a])
            Fi = np.where(a, (d - gap[i]) / c[i], 0.0)
            if np.all(Fi >= -1e-9) and np.all(gap[i, ~a] >= d - 1e-15):
                sols.append(d)
        assert sols and np.allclose(sols, delta[i], rtol=1e-12)
    assert F.sum(axis=1) == pytest.approx(W, rel=1e-12)


def test_modified_pair_shares_the_load_and_satisfies_complementarity(paper_geometry):
    g = paper_geometry
    tip = FlankModifications(tip_edge=TipRounding(0.3e-3), tip_relief=ProfileRelief(8e-6, ProfileStart("length", 2.5e-3), "parabolic"))
    res = builtin_ltca(g, STEEL, DLC_420, 60.0, PairModifications(tip, tip))
    assert res.load_share.sum(axis=1) == pytest.approx(np.ones(len(res.mesh_phase)), rel=1e-12)
    assert np.all(res.load_N >= 0)
    loaded = res.load_N > 0
    closing = res.lte_m[:, None] - res.gap_m
    # loaded pairs: their deflection δ_j(F_j) = F_j/k_j closes the rest of the gap exactly; idle ones stay open
    assert np.allclose(closing[loaded], (res.load_N / np.where(loaded, res.k_pair_secant_N_per_m, 1))[loaded], rtol=1e-10)
    # (an idle pair's flank is also moved away by its neighbours' loads through the body: body_deflection_m)
    idle = ~loaded & np.isfinite(res.gap_m)
    assert np.all((closing - res.body_deflection_m)[idle] <= 1e-15)
    assert np.all(res.body_deflection_m[loaded] >= 0)
    assert res.iterations < 30
    # roundings without relief give extended contact under load: pair −1 on the gear's rounding before s_start,
    # pair 1 on the pinion's past s_end
    edge = FlankModifications(tip_edge=TipRounding(0.3e-3))
    ext = builtin_ltca(g, STEEL, DLC_420, 60.0, PairModifications(edge, edge))
    early = (ext.load_N[:, 0] > 0) & (ext.region[:, 0] == REGION_GEAR_TIP) & (ext.s_m[:, 0] < g.s_start_m)
    late = (ext.load_N[:, 2] > 0) & (ext.region[:, 2] == REGION_PINION_TIP) & (ext.s_m[:, 2] > g.s_end_m)
    assert early.any() and late.any()


def test_tangent_stiffness_is_dW_dLTE(paper_geometry):
    g = paper_geometry
    mods = long_tip_relief(g, 10e-6)
    T, h = 60.0, 1e-4
    base = builtin_ltca(g, STEEL, DLC_420, T, mods)
    hi = builtin_ltca(g, STEEL, DLC_420, T * (1 + h), mods)
    lo = builtin_ltca(g, STEEL, DLC_420, T * (1 - h), mods)
    same = np.all((hi.load_N > 0) == (lo.load_N > 0), axis=1)
    k_fd = 2 * h * base.normal_force_N / (hi.lte_m - lo.lte_m)
    assert same.mean() > 0.9
    assert np.allclose(base.k_tangent_N_per_m[same], k_fd[same], rtol=2e-5)


def test_long_relief_makes_the_loaded_te_constant_at_the_design_load(paper_geometry):
    """Harris 1958 with constant pair stiffness k: C on both tips ⇒ LTE ≡ W/k at W = kC, ptp |W/k − C|/2 elsewhere."""
    g = paper_geometry
    flanks = resolve_pair(g, long_tip_relief(g, 10e-6))
    phase = np.arange(720) / 720
    s0 = g.s_start_m + phase * g.base_pitch_m
    gap = np.stack([pair_separation(g, flanks, s0 + o * g.base_pitch_m).gap_m for o in PAIR_OFFSETS], 1)
    k, C = 2.3e8, 10e-6
    const = lambda F: np.full(F.shape, 1.0 / k)
    for W in (0.5 * k * C, k * C, 1.6 * k * C):
        delta, F, _ = solve_ltca(gap, const, W)
        assert np.ptp(delta) == pytest.approx(abs(W / k - C) / 2, rel=1e-9, abs=1e-16)
        assert F.sum(axis=1) == pytest.approx(np.full(len(phase), W), rel=1e-12)


def test_builtin_harris_map_has_its_minimum_near_the_design_load(paper_geometry):
    """With the built-in compliances the minimum of ptp LTE over torque sits where W ≈ k_single · C."""
    g = paper_geometry
    C = 10e-6
    table, _ = builtin_stiffness_table(g, STEEL, None, 60.0)
    k_single = table["k_mesh_N_per_m"][table["n_pairs"] == 1].mean()
    T_design = k_single * C * g.base_radius_pinion_m  # ≈ 79 N m
    # the coupled double contact (docs/stiffness.md §2.1) moves the minimum to ≈ 1.1 T_design and the V's
    # right arm rises slower: it is sampled to 1.7 T_design
    torques = T_design * np.linspace(0.5, 1.7, 13)
    ptp = np.array([np.ptp(builtin_ltca(g, STEEL, None, T, long_tip_relief(g, C), n_phase=200).lte_m) for T in torques])
    i = int(np.argmin(ptp))
    assert 0.85 <= torques[i] / T_design <= 1.15
    unmodified = np.ptp(builtin_ltca(g, STEEL, None, torques[i], n_phase=200).lte_m)
    assert ptp[i] < 0.35 * unmodified
    assert ptp[0] > 2 * ptp[i] and ptp[-1] > 2 * ptp[i]  # the map's V


def test_contact_on_the_rounding_is_hertz_with_the_rounding_radius(paper_geometry):
    g = paper_geometry
    rr = 0.3e-3
    mods = PairModifications(FlankModifications(tip_edge=TipRounding(rr)), FlankModifications(tip_edge=TipRounding(rr)))
    res = builtin_ltca(g, STEEL, None, 60.0, mods)
    on_round = (res.load_N > 0) & np.isin(res.region, (REGION_PINION_TIP, REGION_GEAR_TIP))
    assert on_round.sum() >= 4
    Estar = 0.5 * STEEL.youngs_modulus_Pa / (1 - STEEL.poisson_ratio**2)
    P = res.load_N / g.spec.face_width_m
    R = 1 / (1 / res.curvature_pinion_m + 1 / res.curvature_gear_m)
    hertz = np.sqrt(4 * P * R / (np.pi * Estar))  # Johnson 1985 §4.3, line contact
    assert np.allclose(res.half_width_m[on_round], hertz[on_round], rtol=1e-10)
    assert np.all(np.isclose(res.curvature_pinion_m[res.region == REGION_PINION_TIP], rr))
    # far smaller than on the involutes: the rounding concentrates the contact
    on_inv = (res.load_N > 0) & ~on_round
    assert np.allclose(res.half_width_m[on_inv], hertz[on_inv], rtol=1e-10)


@pytest.mark.parametrize("settings", [dict(contact_model="yang_lin"), dict(contact_model="hertz_field"),
                                      dict(plane="stress", include_foundation=False, n_phase=97)],
                         ids=["yang_lin", "hertz_field", "stress_no_foundation"])
def test_every_contact_model_and_setting_reproduces_its_table(paper_geometry, settings):
    from coatgear.stiffness.builtin import BuiltinStiffnessSettings

    st = BuiltinStiffnessSettings(**settings)
    table, _ = builtin_stiffness_table(paper_geometry, STEEL, DLC_420, 60.0, st)
    res = builtin_ltca(paper_geometry, STEEL, DLC_420, 60.0, settings=st)
    assert np.max(np.abs(res.k_secant_N_per_m / table["k_mesh_N_per_m"].to_numpy() - 1)) < 1e-9
