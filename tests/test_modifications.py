"""Tooth modifications: relief shapes at their ends, tip-edge geometry, the pair separation (docs/modifications.md)."""

import numpy as np
import pytest

from coatgear.tooth_modifications import (
    REGION_GEAR_TIP,
    REGION_INVOLUTE,
    REGION_NONE,
    REGION_PINION_TIP,
    DeviationTable,
    FlankModifications,
    ModificationError,
    PairModifications,
    ProfileRelief,
    ProfileStart,
    TipChamfer,
    TipRounding,
    _chamfer_points,
    distance_to_mate_involute_m,
    pair_separation,
    resolve_flank,
    resolve_pair,
)


def _d(r_b, rho):
    return 2.0 * float(np.hypot(r_b, rho))


def test_linear_tip_relief_ends_and_shape(paper_geometry):
    g = paper_geometry
    rb = g.base_radius_pinion_m
    rho_s = g.s_single_end_m
    f = resolve_flank(g, "pinion", FlankModifications(tip_relief=ProfileRelief(12e-6, ProfileStart("diameter", _d(rb, rho_s)))))
    rho_a = f.rho_tip_form_m
    assert rho_a == pytest.approx(g.s_end_m, rel=1e-14)  # sharp tip: the involute ends at the tip circle
    assert f.deviation_at(rho_s) == pytest.approx(0.0, abs=1e-18)
    assert f.deviation_at(rho_s - 1e-3) == 0.0
    assert f.deviation_at(rho_a) == pytest.approx(12e-6, rel=1e-12)
    assert f.deviation_at(0.5 * (rho_s + rho_a)) == pytest.approx(6e-6, rel=1e-12)
    # linear: constant slope C/L from the start to the tip
    x = np.linspace(rho_s, rho_a, 7)
    assert np.allclose(np.diff(f.deviation_at(x)) / np.diff(x), 12e-6 / (rho_a - rho_s), rtol=1e-9)


def test_parabolic_relief_is_slope_continuous_at_its_start(paper_geometry):
    g = paper_geometry
    rb = g.base_radius_gear_m
    L_m = 3e-3
    f = resolve_flank(g, "gear", FlankModifications(tip_relief=ProfileRelief(20e-6, ProfileStart("length", L_m), "parabolic")))
    rho_a, rho_s = f.rho_tip_form_m, f.rho_tip_form_m - L_m
    h = 1e-7
    left = (f.deviation_at(rho_s) - f.deviation_at(rho_s - h)) / h
    right = (f.deviation_at(rho_s + h) - f.deviation_at(rho_s)) / h
    assert left == 0.0 and abs(right) < 20e-6 / L_m * 1e-3  # slope 0 on both sides (2C h/L² → 0)
    assert f.deviation_at(rho_a) == pytest.approx(20e-6, rel=1e-12)
    assert f.deviation_at(rho_s + 0.5 * L_m) == pytest.approx(5e-6, rel=1e-12)  # C (1/2)²
    # the tip slope is 2C/L
    assert (f.deviation_at(rho_a) - f.deviation_at(rho_a - h)) / h == pytest.approx(2 * 20e-6 / L_m, rel=1e-4)


def test_root_relief_and_start_kinds_agree(paper_geometry):
    g = paper_geometry
    rb = g.base_radius_pinion_m
    rho_sap = g.s_start_m
    rho_s = rho_sap + 2e-3
    kinds = [ProfileStart("length", 2e-3), ProfileStart("diameter", _d(rb, rho_s)), ProfileStart("roll_angle", rho_s / rb)]
    flanks = [resolve_flank(g, "pinion", FlankModifications(root_relief=ProfileRelief(8e-6, k))) for k in kinds]
    for f in flanks:
        a, b, C, n = f.root_relief
        assert (a, b, C, n) == pytest.approx((rho_s, rho_sap, 8e-6, 1), rel=1e-12)
        assert f.deviation_at(rho_sap) == pytest.approx(8e-6, rel=1e-12)
        assert f.deviation_at(rho_s) == pytest.approx(0.0, abs=1e-18)
        assert f.deviation_at(rho_s + 1e-3) == 0.0


def test_deviation_table_interpolates_and_must_cover_the_active_flank(paper_geometry):
    g = paper_geometry
    rb = g.base_radius_pinion_m
    xi = np.array([g.s_start_m - 1e-4, 20e-3, g.s_end_m + 1e-4]) / rb
    f = resolve_flank(g, "pinion", FlankModifications(deviation=DeviationTable("roll_angle", tuple(xi), (1e-6, 3e-6, -1e-6))))
    assert f.deviation_at(20e-3) == pytest.approx(3e-6)
    assert f.deviation_at(0.5 * (xi[0] * rb + 20e-3)) == pytest.approx(2e-6)
    short = DeviationTable("roll_angle", tuple(xi[:2]), (1e-6, 3e-6))
    with pytest.raises(ModificationError, match=r"pinion\.deviation = .* deg: does not cover the active flank"):
        resolve_flank(g, "pinion", FlankModifications(deviation=short))


def test_rounding_is_tangent_to_involute_and_tip_circle(paper_geometry):
    g = paper_geometry
    for name, rb, ra in (("pinion", g.base_radius_pinion_m, g.tip_radius_pinion_m), ("gear", g.base_radius_gear_m, g.tip_radius_gear_m)):
        rr = 0.3e-3
        f = resolve_flank(g, name, FlankModifications(tip_edge=TipRounding(rr)))
        rho_t = f.rho_tip_form_m
        # centre on the involute's normal at ρ_t, ρ_r inside, and at r_a − ρ_r from the gear centre
        centre_radius = np.hypot(rb, rho_t - rr)
        assert centre_radius == pytest.approx(ra - rr, rel=1e-13)
        assert f.tip_form_diameter_m < 2 * ra
        assert f.top_land_half_angle_rad > 0


def test_rounding_gap_is_tangent_at_the_end_of_the_involute_and_matches_brute_force(paper_geometry):
    g = paper_geometry
    rr = 0.3e-3
    flanks = resolve_pair(g, PairModifications(FlankModifications(tip_edge=TipRounding(rr)), FlankModifications(tip_edge=TipRounding(rr))))
    fp = flanks[0]
    rho_t = fp.rho_tip_form_m
    h = 1e-6
    sep = pair_separation(g, flanks, np.array([rho_t - h, rho_t, rho_t + h, rho_t + 2 * h]))
    assert list(sep.region) == [REGION_INVOLUTE, REGION_INVOLUTE, REGION_PINION_TIP, REGION_PINION_TIP]
    # value and slope continuous: the gap grows like h² past the tangency (second difference ≈ curvature term)
    assert abs(sep.gap_m[2]) < 1e-10 and sep.gap_m[3] == pytest.approx(4 * sep.gap_m[2], rel=0.05)
    # brute force: least normal distance over the rounding's arc, sampled densely, at a few positions
    a, al = g.spec.centre_distance_m, g.working_pressure_angle_rad
    rb, rbm = g.base_radius_pinion_m, g.base_radius_gear_m
    for s in (rho_t + 0.05e-3, rho_t + 0.2e-3, rho_t + 0.4e-3):
        beta_t = al + (rho_t - s) / rb
        C = rb * np.array([np.cos(beta_t), np.sin(beta_t)]) + (rho_t - rr) * np.array([np.sin(beta_t), -np.cos(beta_t)])
        th = np.linspace(beta_t - np.pi / 2, np.arctan2(C[1], C[0]), 200001)
        pts = C + rr * np.stack([np.cos(th), np.sin(th)], -1)
        brute = distance_to_mate_involute_m(pts, np.full(len(th), s), rb, rbm, a, al)[0].min()
        exact = pair_separation(g, flanks, np.array([s])).gap_m[0]
        assert exact == pytest.approx(brute, abs=2e-10)
        assert exact > 0


def test_distance_to_mate_involute_is_zero_on_it_and_conjugate_flanks_touch_only_on_the_loa(paper_geometry):
    g = paper_geometry
    a, al, L = g.spec.centre_distance_m, g.working_pressure_angle_rad, g.loa_length_m
    rb, rbm = g.base_radius_pinion_m, g.base_radius_gear_m
    s = 16e-3
    off = np.linspace(-0.1, 0.1, 21)
    gam = np.pi + al + off
    X = np.array([a, 0.0]) + rbm * np.stack([np.cos(gam), np.sin(gam)], -1) + ((L - s) + rbm * off)[:, None] * np.stack([np.sin(gam), -np.cos(gam)], -1)
    assert np.max(np.abs(distance_to_mate_involute_m(X, np.full(21, s), rb, rbm, a, al)[0])) < 1e-15
    rho = s + np.linspace(-3e-3, 3e-3, 13)
    b = al + (rho - s) / rb
    P = rb * np.stack([np.cos(b), np.sin(b)], -1) + rho[:, None] * np.stack([np.sin(b), -np.cos(b)], -1)
    d = distance_to_mate_involute_m(P, np.full(13, s), rb, rbm, a, al)[0]
    assert abs(d[6]) < 1e-15 and np.all(d[np.arange(13) != 6] > 0)


def test_chamfer_gap_starts_at_zero_and_matches_brute_force(paper_geometry):
    g = paper_geometry
    rbg = g.base_radius_gear_m
    rho_k = g.loa_length_m - g.s_start_m - 0.4e-3
    edge = TipChamfer(ProfileStart("diameter", _d(rbg, rho_k)), np.deg2rad(20.0))
    flanks = resolve_pair(g, PairModifications(gear=FlankModifications(tip_edge=edge)))
    assert flanks[1].rho_tip_form_m == pytest.approx(rho_k, rel=1e-12)
    s_k = g.loa_length_m - rho_k
    sep = pair_separation(g, flanks, np.array([s_k + 1e-6, s_k - 1e-7, s_k - 0.1e-3, s_k - 0.3e-3]))
    assert list(sep.region) == [REGION_INVOLUTE, REGION_GEAR_TIP, REGION_GEAR_TIP, REGION_GEAR_TIP]
    assert 0 < sep.gap_m[1] < 1e-9
    # a chamfer opens linearly (its angle): gap ≈ Δρ sin κ-ish, far more than a rounding's h²
    assert sep.gap_m[3] > 2 * sep.gap_m[2] > 0
    a, al = g.spec.centre_distance_m, g.working_pressure_angle_rad
    for s, gap in zip(sep.s_m[2:], sep.gap_m[2:]):
        s_own = g.loa_length_m - s
        pts = _chamfer_points(rbg, g.tip_radius_gear_m, rho_k, edge.angle_rad, 100001)
        b0 = al - s_own / rbg
        R = np.array([[np.cos(b0), -np.sin(b0)], [np.sin(b0), np.cos(b0)]])
        brute = distance_to_mate_involute_m(pts @ R.T, np.full(len(pts), s_own), rbg, g.base_radius_pinion_m, a, al)[0].min()
        assert gap == pytest.approx(brute, abs=1e-10)


def test_unmodified_pair_touches_on_the_path_only(paper_geometry):
    g = paper_geometry
    flanks = resolve_pair(g, PairModifications())
    s = np.array([g.s_start_m - 1e-5, g.s_start_m, 20e-3, g.s_end_m, g.s_end_m + 1e-5])
    sep = pair_separation(g, flanks, s)
    assert list(sep.region) == [REGION_NONE, REGION_INVOLUTE, REGION_INVOLUTE, REGION_INVOLUTE, REGION_NONE]
    assert np.array_equal(sep.gap_m, [np.inf, 0.0, 0.0, 0.0, np.inf])


@pytest.mark.parametrize(
    "mods, pattern",
    [
        (FlankModifications(tip_edge=TipRounding(3e-3)), r"pinion\.tip_rounding = 3 mm: beyond the top land"),
        (FlankModifications(tip_relief=ProfileRelief(2e-3, ProfileStart("length", 2e-3))),
         r"pinion\.tip_relief\.amount = 2000 um: larger than the tooth allows"),
        (FlankModifications(tip_relief=ProfileRelief(10e-6, ProfileStart("length", 30e-3))),
         r"pinion\.tip_relief\.start = length 30 mm: outside the active flank"),
        (FlankModifications(tip_relief=ProfileRelief(10e-6, ProfileStart("length", 8e-3)),
                            root_relief=ProfileRelief(10e-6, ProfileStart("length", 12e-3))), r"overlaps the tip relief"),
    ],
)
def test_modifications_the_tooth_cannot_carry_are_refused_by_name_and_value(paper_geometry, mods, pattern):
    with pytest.raises(ModificationError, match=pattern):
        resolve_flank(paper_geometry, "pinion", mods)


# --- config: gear_pair.modifications (µm / mm / deg), refused at plan time by config path and value -----------

def _paper_cfg():
    from coatgear.config import load_config
    from coatgear.config.codehash import PACKAGE_DIR

    return load_config(PACKAGE_DIR.parents[1] / "config" / "config.yaml")


def _plan(change):
    import copy

    from coatgear.config import plan_workflow, validate_config

    c = copy.deepcopy(_paper_cfg())
    change(c)
    return plan_workflow(validate_config(c))


GOOD = {"pinion": {"tip_rounding_radius_mm": 0.2, "tip_relief": {"amount_um": 10, "shape": "linear", "start": {"length_mm": 3.0}}},
        "gear": {"tip_chamfer": {"start": {"diameter_mm": 111.8}, "angle_deg": 30},
                 "root_relief": {"amount_um": 5, "shape": "parabolic", "start": {"diameter_mm": 106.0}}}}


def test_paper_cases_carry_no_modifications_and_a_modified_case_converts_to_SI():
    from coatgear.config.convert_modifications import pair_modifications

    base = _plan(lambda c: None)
    paper = {n: p for n, p in base.cases.items() if not n.startswith("modified_")}  # the pair as made has them
    assert sorted(paper) == ["soft", "stiff", "uncoated"]
    assert all("modifications" not in p.resolved["gear_pair"] for p in paper.values())  # keys as before
    plans = _plan(lambda c: c["cases"]["soft"].update(gear_pair={"modifications": GOOD}))
    soft = plans.cases["soft"]
    assert soft.stiffness_key != base.cases["soft"].stiffness_key
    m = pair_modifications(soft.resolved["gear_pair"])
    assert m.pinion.tip_edge == TipRounding(0.2e-3)
    r = m.pinion.tip_relief
    assert (r.amount_m, r.start.kind, r.start.value, r.shape) == pytest.approx((10e-6, "length", 3e-3, "linear"), rel=1e-15)
    assert m.gear.tip_edge.start.kind == "diameter" and m.gear.tip_edge.start.value == pytest.approx(111.8e-3, rel=1e-15)
    assert m.gear.tip_edge.angle_rad == pytest.approx(np.deg2rad(30), rel=1e-15)
    assert m.gear.root_relief.start.value == pytest.approx(106e-3, rel=1e-15) and m.gear.root_relief.shape == "parabolic"
    assert pair_modifications(base.cases["soft"].resolved["gear_pair"]).is_unmodified


@pytest.mark.parametrize("mods, expected", [
    ({"pinion": {"tip_rounding_radius_mm": 2.5}},
     r"cases\.soft\.gear_pair\.modifications\.pinion\.tip_rounding_radius_mm=2\.5: beyond the top land"),
    ({"gear": {"tip_relief": {"amount_um": 3000, "shape": "linear", "start": {"length_mm": 2}}}},
     r"cases\.soft\.gear_pair\.modifications\.gear\.tip_relief\.amount_um=3000: larger than the tooth allows"),
    ({"pinion": {"root_relief": {"amount_um": 5, "shape": "linear", "start": {"length_mm": 40}}}},
     r"cases\.soft\.gear_pair\.modifications\.pinion\.root_relief\.start=\{length_mm: 40\}: outside the active flank"),
    ({"pinion": {"deviation": {"diameter_mm": [75.0, 80.0], "deviation_um": [1.0, 2.0]}}},
     r"cases\.soft\.gear_pair\.modifications\.pinion\.deviation=\{diameter_mm: \[75, 80\], deviation_um: \[1, 2\]\}: "
     r"does not cover the active flank"),
])
def test_modifications_the_tooth_cannot_carry_are_refused_at_plan_time(mods, expected):
    import re

    from coatgear.config import ConfigError

    with pytest.raises(ConfigError) as err:
        _plan(lambda c: c["cases"]["soft"].update(gear_pair={"modifications": mods}))
    assert re.search(expected, str(err.value)), str(err.value)


def test_schema_refuses_a_rounding_with_a_chamfer_and_two_starts():
    from coatgear.config import ConfigError

    with pytest.raises(ConfigError, match=r"modifications"):
        _plan(lambda c: c["gear_pair"].update(modifications={"pinion": {
            "tip_rounding_radius_mm": 0.2, "tip_chamfer": {"start": {"length_mm": 1}, "angle_deg": 20}}}))
    with pytest.raises(ConfigError, match=r"start"):
        _plan(lambda c: c["gear_pair"].update(modifications={"pinion": {
            "tip_relief": {"amount_um": 5, "shape": "linear", "start": {"length_mm": 1, "diameter_mm": 80}}}}))


@pytest.mark.parametrize("mods, expected", [
    ({"pinion": {"tip_relief": {"amount_um": 5, "start": {"length_mm": 1}}}},
     r"pinion\.tip_relief=\{amount_um: 5, start: \{length_mm: 1\}\}: needs amount_um, start and shape \(missing: shape\)"),
    ({"gear": {"tip_chamfer": {"angle_deg": 20}}}, r"gear\.tip_chamfer=\{angle_deg: 20\}: needs start and angle_deg"),
    ({"gear": {"root_relief": {"amount_um": 5, "shape": "linear", "start": {}}}},
     r"gear\.root_relief\.start=\{\}: give exactly one of"),
    ({"pinion": {"deviation": {"roll_angle_deg": [20.0, 30.0, 40.0], "deviation_um": [1, 2]}}},
     r"pinion\.deviation=.*: 3 positions and 2 deviations"),
])
def test_incomplete_modifications_are_refused_at_plan_time(mods, expected):
    from coatgear.config import ConfigError

    with pytest.raises(ConfigError, match=expected):
        _plan(lambda c: c["gear_pair"].update(modifications=mods))


def test_relief_carries_the_rounding_with_it_so_the_gap_is_continuous_at_the_end_of_the_involute(paper_geometry):
    g = paper_geometry
    tip = FlankModifications(tip_edge=TipRounding(0.25e-3), tip_relief=ProfileRelief(7e-6, ProfileStart("length", 2e-3), "parabolic"))
    flanks = resolve_pair(g, PairModifications(tip, tip))
    for s_end_inv, region in ((flanks[0].rho_tip_form_m, REGION_PINION_TIP), (g.loa_length_m - flanks[1].rho_tip_form_m, REGION_GEAR_TIP)):
        h = 1e-8
        sep = pair_separation(g, flanks, np.array([s_end_inv - h, s_end_inv + h]) if region == REGION_PINION_TIP
                              else np.array([s_end_inv + h, s_end_inv - h]))
        assert sep.region[0] == 0 and sep.region[1] == region
        # both sides equal the relief amount (7 µm at the tip form point) to within the relief's slope × h
        assert sep.gap_m == pytest.approx([7e-6, 7e-6], abs=2 * 7e-6 / 2e-3 * h + 1e-12)


def test_gear_rounding_gap_is_the_euclidean_distance_in_the_pinion_frame(paper_geometry):
    """Independent of the mirrored own-gear frame: build the pinion's involute and the gear's rounded tip in the
    pinion-centred frame and take the least Euclidean distance between them (the common normal's length)."""
    g = paper_geometry
    rr = 0.3e-3
    flanks = resolve_pair(g, PairModifications(gear=FlankModifications(tip_edge=TipRounding(rr))))
    a, al, L = g.spec.centre_distance_m, g.working_pressure_angle_rad, g.loa_length_m
    rbp, rbg = g.base_radius_pinion_m, g.base_radius_gear_m
    rho_t = flanks[1].rho_tip_form_m
    e = lambda t: np.stack([np.cos(t), np.sin(t)], -1)
    u = lambda t: np.stack([np.sin(t), -np.cos(t)], -1)
    for ds in (0.05e-3, 0.2e-3, 0.4e-3):
        s = (L - rho_t) - ds  # past the end of the gear's involute, towards and before s_start
        gam_t = np.pi + al + (rho_t - (L - s)) / rbg
        C = np.array([a, 0.0]) + rbg * e(gam_t) + (rho_t - rr) * u(gam_t)
        lo, hi = np.arctan2(*u(gam_t)[::-1]), np.arctan2(*(C - [a, 0.0])[::-1])
        th = lo + np.linspace(0, 1, 801) * ((hi - lo + np.pi) % (2 * np.pi) - np.pi)
        arc = C + rr * e(th)
        rho = s + np.linspace(-1.5e-3, 1.5e-3, 3001)
        b = al + (rho - s) / rbp
        inv = rbp * e(b) + rho[:, None] * u(b)
        # least distance from each arc point to the involute polyline's segments (chord error ~1e-11 m)
        p0, seg = inv[:-1], np.diff(inv, axis=0)
        w = arc[:, None, :] - p0[None]
        t = np.clip(np.sum(w * seg, -1) / np.sum(seg * seg, -1), 0.0, 1.0)
        d_fine = np.min(np.linalg.norm(w - t[..., None] * seg[None], axis=-1))
        gap = pair_separation(g, flanks, np.array([s])).gap_m[0]
        assert gap == pytest.approx(d_fine, abs=1e-10)
