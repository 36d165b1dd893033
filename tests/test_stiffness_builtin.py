"""Built-in potential-energy TVMS model: tooth outline, compliances, coating, table contract."""

from __future__ import annotations

import numpy as np
import pytest

from coatgear.geometry import BasicRack, GearPairSpec, mesh_geometry
from coatgear.stiffness.builtin import (
    BuiltinStiffnessSettings,
    Coating,
    Material,
    builtin_pair_curve,
    builtin_stiffness_table,
)
from coatgear.stiffness.coating import (
    approach_shape_g,
    gao_weight_I0,
    gao_weight_I1,
    hertz_half_width_m,
    layered_approach_compliance_m_per_N,
    layered_contact_m_per_N,
    layered_surface_ratio,
)
from coatgear.stiffness.table import TABLE_COLUMNS, validate_table
from coatgear.tooth_profile import fillet_envelope, pair_outlines, rack_cutter, tooth_outline

STEEL = Material(210e9, 0.3)
TORQUE = 60.0
FAST = BuiltinStiffnessSettings(n_phase=240, n_contact_points=61)


@pytest.fixture(scope="module")
def geom():
    return mesh_geometry(GearPairSpec())


@pytest.fixture(scope="module")
def outlines(geom):
    return pair_outlines(geom)


def dlc(E_GPa, t=55e-6):
    return Coating(t, E_GPa * 1e9, 0.3)


# ----------------------------------------------------------------------------- tooth outline


def polar(o):
    return np.hypot(o.outline_x_m, o.outline_y_m), np.arctan2(o.outline_x_m, o.outline_y_m)


def test_involute_points_lie_on_the_involute(outlines):
    for o in outlines:
        R, th = polar(o)
        inv = ~o.outline_is_fillet
        assert inv.sum() > 100
        np.testing.assert_allclose(th[inv], o.involute_half_angle_rad(R[inv]), rtol=0, atol=1e-13)
        assert R[inv][0] == pytest.approx(o.form_radius_m, rel=1e-12)
        assert R[inv][-1] == pytest.approx(o.tip_radius_m, rel=1e-12)


def test_root_circle_as_generated(geom, outlines):
    m, rack = geom.spec.module_m, geom.spec.rack
    for o, x, r_geom in zip(outlines, (geom.spec.shift_pinion, geom.spec.shift_gear), (geom.root_radius_pinion_m, geom.root_radius_gear_m)):
        R, _ = polar(o)
        expected = o.reference_radius_m - (rack.dedendum_coeff * m - x * m)
        assert R.min() == pytest.approx(expected, rel=1e-12)
        assert o.root_radius_m == pytest.approx(r_geom, rel=1e-12)
        # the outline starts on the root circle at the half-angle θ_f
        assert np.arctan2(o.outline_x_m[0], o.outline_y_m[0]) == pytest.approx(o.root_half_angle_rad, rel=1e-12)


def test_half_thickness_at_reference_circle(geom, outlines):
    m, a = geom.spec.module_m, geom.spec.pressure_angle_rad
    for o, x in zip(outlines, (geom.spec.shift_pinion, geom.spec.shift_gear)):
        R, th = polar(o)
        r = o.reference_radius_m
        expected = m * (np.pi / 2 + 2 * x * np.tan(a)) / 2
        assert r * o.involute_half_angle_rad(r) == pytest.approx(expected, rel=1e-14)
        arc_half = r * np.interp(r, R, th)  # from the sampled outline
        assert arc_half == pytest.approx(expected, rel=1e-6)
        # h(y) on the centreline grid agrees with the chordal half thickness there
        y_ref = r * np.cos(arc_half / r)
        assert o.half_thickness_at(y_ref) == pytest.approx(r * np.sin(arc_half / r), rel=1e-6)


def test_fillet_tangent_to_flank_without_undercut(outlines):
    pinion = outlines[0]
    assert not pinion.undercut
    cutter = rack_cutter(pinion.module_m, pinion.pressure_angle_rad, pinion.shift, BasicRack())
    X, Y, _ = fillet_envelope(cutter, pinion.reference_radius_m, 4000)
    R_end = np.hypot(X[-1], Y[-1])
    assert R_end == pytest.approx(pinion.form_radius_m, rel=1e-12)
    assert np.arctan2(X[-1], Y[-1]) == pytest.approx(pinion.involute_half_angle_rad(R_end), abs=1e-12)
    t_fillet = np.array([X[-1] - X[-2], Y[-1] - Y[-2]])
    xi, yi = pinion.outline_x_m, pinion.outline_y_m
    k = np.argmin(pinion.outline_is_fillet)
    t_inv = np.array([xi[k + 1] - xi[k], yi[k + 1] - yi[k]])
    cos = t_fillet @ t_inv / np.linalg.norm(t_fillet) / np.linalg.norm(t_inv)
    assert np.arccos(min(cos, 1.0)) < 2e-3  # same tangent direction
    # fillet lies outside the (virtual) involute continuation below the form circle
    Rf, Tf = np.hypot(X, Y), np.arctan2(X, Y)
    below = (Rf > pinion.base_radius_m) & (Rf < pinion.form_radius_m * (1 - 1e-6))
    assert np.all(Tf[below] >= pinion.involute_half_angle_rad(Rf[below]) - 1e-13)


def test_gear_undercut_handled(geom, outlines):
    gear = outlines[1]
    assert gear.undercut  # x = −0.5 < x_min ≈ −0.40
    assert gear.base_radius_m <= gear.form_radius_m < float(geom.roll_radius_gear_m(geom.s_end_m))
    assert 0 < gear.undercut_depth_m < 1e-6  # the 0.38 m tip rounding barely touches the involute here
    gaps = np.hypot(np.diff(gear.outline_x_m), np.diff(gear.outline_y_m))
    assert gaps.max() < 20e-6


def _brute_force_cutter_check(o):
    """Sweep the rack cutter: no cutter point may lie inside the generated outline, and it must touch it."""
    m, a = o.module_m, o.pressure_angle_rad
    cutter = rack_cutter(m, a, o.shift, BasicRack())
    g = np.linspace(np.pi + a, 1.5 * np.pi, 400)
    u = cutter.centre_u_m + cutter.tip_radius_m * np.cos(g)
    v = cutter.centre_v_m + cutter.tip_radius_m * np.sin(g)
    vf = np.linspace(cutter.tangent_point_v_m, o.shift * m + 1.3 * m, 400)
    u = np.r_[u, np.pi * m / 4 + (o.shift * m - vf) * np.tan(a)]
    v = np.r_[v, vf]
    r = o.reference_radius_m
    phi = np.linspace(-0.2, 1.2, 6000)[:, None]
    px, py = u[None, :] - r * phi, r + v[None, :]
    X = px * np.cos(phi) + py * np.sin(phi)
    Y = -px * np.sin(phi) + py * np.cos(phi)
    R, T = np.hypot(X, Y).ravel(), np.arctan2(X, Y).ravel()
    Ro, To = polar(o)
    sel = (R > o.root_radius_m + 0.1 * m) & (R < o.tip_radius_m)  # Θ(R) is vertical at the root circle & (T > 0) & (T < 2 * np.pi / o.z)
    gap = (T[sel] - np.interp(R[sel], Ro, To)) * R[sel]
    return gap.min()


@pytest.mark.parametrize("z, x", [(24, -0.5), (12, -0.5), (16, 0.853)])
def test_outline_is_the_envelope_of_the_cutter(z, x):
    m = 4.5e-3
    o = tooth_outline(z, m, np.deg2rad(20), x, z * m / 2 + m * (1 + x), 0.3 * z * m / 2)
    assert _brute_force_cutter_check(o) > -0.2e-6  # nothing of the cutter inside the tooth (sampling tolerance)
    if z == 12:
        assert o.undercut and o.undercut_depth_m > 50e-6 and o.form_radius_m > o.base_radius_m


def test_outline_errors():
    with pytest.raises(ValueError, match="bore"):
        tooth_outline(16, 4.5e-3, np.deg2rad(20), 0.0, 40.5e-3, 40e-3)
    with pytest.raises(ValueError, match="tip"):
        tooth_outline(16, 4.5e-3, np.deg2rad(20), 0.0, 60e-3, 10e-3)


# ----------------------------------------------------------------------------- compliances


@pytest.fixture(scope="module")
def uncoated_curve(geom):
    return builtin_pair_curve(geom, STEEL, None, TORQUE, FAST)


def test_components_positive_and_bending_dominant_near_tip(uncoated_curve):
    c = uncoated_curve
    comp = [col for col in c.columns if col.startswith("c_") and col != "c_total_m_per_N"]
    assert len(comp) == 12
    own = [col for col in comp if "coupling" not in col]
    assert (c[own].to_numpy() > 0).all()
    # the neighbour's load through the body: only in double contact, and smaller than the tooth's own terms
    coupling = c["c_coupling_pinion_m_per_N"] + c["c_coupling_gear_m_per_N"]
    two = c["n_pairs"] == 2
    assert (coupling[two] > 0).all() and (coupling[~two] == 0).all()
    assert (coupling < 0.1 * c["c_total_m_per_N"]).all()
    for gear, row in (("pinion", -1), ("gear", 0)):  # contact at the pinion tip (s_end) / gear tip (s_start)
        vals = {k: c[f"c_{k}_{gear}_m_per_N"].iloc[row] for k in ("bending", "shear", "axial", "foundation", "contact")}
        assert max(vals, key=vals.get) == "bending", vals
        assert vals["bending"] > 5 * c[f"c_bending_{gear}_m_per_N"].iloc[-1 - row]  # tip ≫ root
    np.testing.assert_allclose(c["c_total_m_per_N"] * c["k_pair_N_per_m"], 1.0, rtol=1e-14)


def test_uncoated_single_pair_range_and_iso6336(geom, uncoated_curve):
    k = uncoated_curve["k_pair_N_per_m"]
    assert 1e8 < k.max() < 4e8 and 1e8 < k.min()
    # ISO 6336-1 (method B) single stiffness c' = c'_th C_M C_R C_B, per face width
    s = geom.spec
    z1, z2, x1, x2 = s.z_pinion, s.z_gear, s.shift_pinion, s.shift_gear
    q = 0.04723 + 0.15551 / z1 + 0.25791 / z2 - 0.00635 * x1 - 0.11654 * x1 / z1 - 0.00193 * x2 - 0.24188 * x2 / z2 + 0.00529 * x1**2 + 0.00182 * x2**2
    c_prime = (1 / q) * 0.8 * 1.0 * (1 + 0.5 * (1.2 - 1.25)) * 1e9 * s.face_width_m  # N/m
    single = uncoated_curve.loc[uncoated_curve["n_pairs"] == 1, "k_pair_N_per_m"]
    assert single.max() == pytest.approx(c_prime, rel=0.15)


def test_load_sharing(geom, uncoated_curve):
    W = TORQUE / geom.base_radius_pinion_m
    c = uncoated_curve
    np.testing.assert_allclose(c.loc[c["n_pairs"] == 1, "load_N"], W, rtol=1e-14)
    assert (c.loc[c["n_pairs"] == 2, "load_N"] < W).all()
    a = c["a_m"]
    assert 70e-6 < a[c["n_pairs"] == 1].max() < 110e-6  # Hertz half-width ≈ 90 µm at the pitch point


def test_plane_stress_is_softer(geom):
    _, strain = builtin_stiffness_table(geom, STEEL, None, TORQUE, FAST)
    _, stress = builtin_stiffness_table(geom, STEEL, None, TORQUE, BuiltinStiffnessSettings(n_phase=240, plane="stress"))
    ratio = stress["summary"]["k_mesh_mean_N_per_m"] / strain["summary"]["k_mesh_mean_N_per_m"]
    assert 0.90 < ratio < 0.98


# ----------------------------------------------------------------------------- coating


def test_gao_weights_and_approach_shape():
    assert gao_weight_I0(0.0, 0.3) == 0.0 and gao_weight_I1(0.0) == 0.0
    assert gao_weight_I0(1e4, 0.3) == pytest.approx(1.0, abs=1e-4)
    xi = np.linspace(0.01, 20, 400)
    assert np.all(np.diff(gao_weight_I0(xi, 0.3)) > 0)
    zeta, nu = 1e4, 0.3
    assert approach_shape_g(zeta, nu) == pytest.approx(np.log(2 * zeta) - nu / (2 * (1 - nu)), abs=1e-6)  # Weber
    # closed form = quadrature of the plane-strain axial strain of the Hertz field
    a, d, E = 1e-4, 2e-3, 210e9
    z = np.linspace(0, d, 200001)
    p0 = 2 * 1000.0 / (np.pi * a)  # P = 1000 N/m
    sz = -p0 * a / np.sqrt(a**2 + z**2)
    sx = -p0 * ((a**2 + 2 * z**2) / (a * np.sqrt(a**2 + z**2)) - 2 * z / a)
    eps = ((1 - nu**2) * sz - nu * (1 + nu) * sx) / E
    delta = -np.trapezoid(eps, z)
    assert layered_approach_compliance_m_per_N(a, d, 1.0, E, nu, E, nu, 0.0) * 1000.0 == pytest.approx(delta, rel=1e-8)


def _thin_layer_slope(E_s, nu_s, E_c, nu_c):
    """dR/d(kt) at kt → 0, by hand: a thin bonded layer under p cos kx on a half-plane.

    Homogeneous surface state σ_xx = σ_zz = −p, ε_xx = −p(1+ν)(1−2ν)/E.  The layer takes the
    substrate's ε_xx (bonded) and σ_zz = −p: (i) its own through-thickness strain ε_zz^c changes
    the approach by −t(ε_zz^c − ε_zz^s); (ii) its membrane force t(σ_xx^c + p) cos kx puts the
    shear traction −d/dx of it on the substrate, whose normal surface displacement
    (Johnson 1985, eq. 2.24b) is t(σ_xx^c + p)(1−2ν)(1+ν)/E.  Divided by 2p/(E*_s k).
    """
    p = 1.0
    eps_x = -p * (1 + nu_s) * (1 - 2 * nu_s) / E_s
    sx_c = (E_c * eps_x - nu_c * (1 + nu_c) * p) / (1 - nu_c**2)
    ez_c = (-(1 - nu_c**2) * p - nu_c * (1 + nu_c) * sx_c) / E_c
    du = -(ez_c - eps_x) + (sx_c + p) * (1 - 2 * nu_s) * (1 + nu_s) / E_s
    return du * E_s / (1 - nu_s**2) / (2 * p)


@pytest.mark.parametrize("E_c, nu_c", [(420e9, 0.3), (105e9, 0.25), (650e9, 0.2)])
def test_layered_half_plane_kernel_limits(E_c, nu_c):
    E_s, nu_s = 210e9, 0.3
    # no layer / thick layer: the substrate's / the coating's own half-plane compliance
    assert layered_surface_ratio(1e-6, E_s, nu_s, E_c, nu_c)[0] == pytest.approx(1.0, abs=1e-5)
    ratio_thick = (1 - nu_c**2) / E_c / ((1 - nu_s**2) / E_s)
    assert layered_surface_ratio(40.0, E_s, nu_s, E_c, nu_c)[0] == pytest.approx(ratio_thick, rel=1e-8)
    # the layer of the substrate's own material changes nothing
    tau = np.geomspace(1e-3, 50, 60)
    np.testing.assert_allclose(layered_surface_ratio(tau, E_s, nu_s, E_s, nu_s), 1.0, atol=1e-9)
    # thin layer: slope against the hand-derived membrane + through-thickness result
    slope = (layered_surface_ratio(1e-4, E_s, nu_s, E_c, nu_c)[0] - 1.0) / 1e-4
    assert slope == pytest.approx(_thin_layer_slope(E_s, nu_s, E_c, nu_c), rel=0.005)
    # monotone between the limits (saturated to round-off beyond kt ≈ 15)
    r = layered_surface_ratio(tau[tau < 10], E_s, nu_s, E_c, nu_c)
    assert np.all(np.diff(r) * np.sign(ratio_thick - 1) > 0)


def test_layered_contact_limits():
    F, L, R1, R2 = np.array([500.0, 1773.6]), 0.02, 0.012, 0.018
    d1, d2 = np.array([3e-3, 2e-3]), np.array([4e-3, 2.5e-3])
    E, nu = 210e9, 0.3
    bare = (E, nu, E, nu, 0.0)
    c1, c2, a = layered_contact_m_per_N(F, L, R1, R2, bare, bare, d1, d2)
    a_h = hertz_half_width_m(F, L, R1, R2, E / (1 - nu**2), E / (1 - nu**2))
    np.testing.assert_allclose(a, a_h, rtol=1e-13)  # Ritz half-width of homogeneous bodies = Hertz
    np.testing.assert_allclose(c1, layered_approach_compliance_m_per_N(a_h, d1, L, E, nu, E, nu, 0.0), rtol=1e-12)
    np.testing.assert_allclose(c2, layered_approach_compliance_m_per_N(a_h, d2, L, E, nu, E, nu, 0.0), rtol=1e-12)
    # a layer much thicker than the contact: Hertz with the coating's modulus
    soft = (E, nu, 105e9, 0.3, 1.5e-3)
    _, _, a_soft = layered_contact_m_per_N(F, L, R1, R2, soft, soft, d1, d2)
    a_c = hertz_half_width_m(F, L, R1, R2, 105e9 / 0.91, 105e9 / 0.91)
    np.testing.assert_allclose(a_soft, a_c, rtol=0.02)
    # a stiff layer stiffens, a soft one softens, each body on its own
    for Ec, sign in ((420e9, -1), (105e9, +1)):
        coat = (E, nu, Ec, 0.3, 55e-6)
        k1, k2, _ = layered_contact_m_per_N(F, L, R1, R2, coat, bare, d1, d2)
        assert np.all(np.sign(k1 - c1) == sign)


def test_equal_modulus_reproduces_uncoated_exactly(geom):
    t0, m0 = builtin_stiffness_table(geom, STEEL, None, TORQUE, FAST)
    for coat in (dlc(210), Coating(0.0, 420e9, 0.25)):
        t1, m1 = builtin_stiffness_table(geom, STEEL, coat, TORQUE, FAST)
        assert np.array_equal(t0.to_numpy(), t1.to_numpy())
        assert m0["summary"] == m1["summary"]
    c0 = builtin_pair_curve(geom, STEEL, None, TORQUE, FAST)
    c1 = builtin_pair_curve(geom, STEEL, dlc(210), TORQUE, FAST)
    assert np.array_equal(c0.to_numpy(), c1.to_numpy())


def test_stiffness_rises_with_coating_modulus_at_every_phase(geom):
    Es = np.linspace(60, 650, 24)
    k0, k1 = [], []
    for E in Es:
        t, _ = builtin_stiffness_table(geom, STEEL, dlc(E), TORQUE, FAST)
        k0.append(t["k_pair0_N_per_m"].to_numpy())
        k1.append(t["k_pair1_N_per_m"].to_numpy())
    k0, k1 = np.array(k0), np.array(k1)
    in1 = k1[0] > 0
    assert np.all(np.diff(k0, axis=0) > 0)
    assert np.all(np.diff(k1[:, in1], axis=0) > 0)


def test_increments_not_proportional_to_modulus(geom):
    mean = {E: builtin_stiffness_table(geom, STEEL, dlc(E), TORQUE, FAST)[1]["summary"]["k_mesh_mean_N_per_m"] for E in (105, 210, 420)}
    d1, d2 = mean[210] - mean[105], mean[420] - mean[210]
    assert d1 > 0 and d2 > 0
    assert d2 < 0.9 * 2 * d1  # doubling E_c does not double the increment (paper §3, Fig. 6)
    assert 0.005 < d2 / mean[210] < 0.1 and 0.005 < d1 / mean[210] < 0.1  # "a few per cent"


def test_coating_settings_select_gears(geom):
    both = builtin_stiffness_table(geom, STEEL, dlc(420), TORQUE, FAST)[1]["summary"]["k_mesh_mean_N_per_m"]
    pin = builtin_stiffness_table(geom, STEEL, dlc(420), TORQUE, BuiltinStiffnessSettings(n_phase=240, coat_gear=False))[1]
    none = builtin_stiffness_table(geom, STEEL, None, TORQUE, FAST)[1]["summary"]["k_mesh_mean_N_per_m"]
    assert none < pin["summary"]["k_mesh_mean_N_per_m"] < both


# ----------------------------------------------------------------------------- table contract


def test_table_contract(geom):
    table, meta = builtin_stiffness_table(geom, STEEL, dlc(105), TORQUE, BuiltinStiffnessSettings())
    assert tuple(table.columns) == TABLE_COLUMNS
    validate_table(table, "builtin")
    assert len(table) == 360 >= 200
    two = table["n_pairs"].to_numpy() == 2
    assert two.mean() == pytest.approx(geom.contact_ratio - 1, abs=1.5 / len(table))
    # double contact right after a new pair enters (phase < ε − 1), single contact after
    phase = table["mesh_phase"].to_numpy()
    assert np.all(phase[two] < geom.contact_ratio - 1 + 1e-12) and np.all(phase[~two] >= geom.contact_ratio - 1 - 1e-12)
    k = table["k_mesh_N_per_m"]
    assert k[two].min() > k[~two].max()
    s = meta["summary"]
    assert s["k_mesh_mean_N_per_m"] == pytest.approx(k.mean())
    assert s["k_mesh_peak_to_peak_N_per_m"] == pytest.approx(k.max() - k.min())
    import json

    json.dumps(meta)  # metadata must be JSON-serialisable


def test_determinism(geom):
    a = builtin_stiffness_table(geom, STEEL, dlc(420), TORQUE, FAST)
    b = builtin_stiffness_table(geom, STEEL, dlc(420), TORQUE, FAST)
    assert np.array_equal(a[0].to_numpy(), b[0].to_numpy()) and a[1] == b[1]


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"plane": "3d"}, "plane"),
        ({"n_phase": 4}, "n_phase"),
        ({"contact_model": "x"}, "contact_model"),
        ({"n_profile_y": 10}, "n_profile_y"),
    ],
)
def test_settings_errors(kwargs, field):
    with pytest.raises(ValueError, match=field):
        BuiltinStiffnessSettings(**kwargs)


def test_input_errors(geom):
    with pytest.raises(ValueError, match="torque_pinion_Nm"):
        builtin_stiffness_table(geom, STEEL, None, -1.0, FAST)
    with pytest.raises(ValueError, match="thickness_m"):
        Coating(-1e-6, 100e9, 0.3)
    with pytest.raises(ValueError, match="poisson_ratio"):
        Material(210e9, 0.6)
