"""Lubricated friction in the per-pair mesh model (issue #21; docs/friction.md, "In the kernel").

References outside the per-pair kernel: μ_j from :func:`coatgear.dynamics.friction.pair_mu` at each pair's
load and nominal kinematics, the paper model's kernel with the same lubricated model (the identity with the
paper's STE written for every pair), central differences of the flow (monodromy, mesh-period column).

The default run checks the per-pair friction at given states (the response tables' code, which compiles in
seconds) and the packing; everything that integrates compiles the per-pair integrator with a lubricated
model (≈ 40 CPU-s each for the plain and the orbit kernels) and runs in CI's extended step.
"""

import numpy as np
import pytest
from checks import IDENTITY_COLUMNS, assert_same_run, mesh_period_column_error, monodromy_errors

from coatgear.dynamics import DynamicsParams, SolverSettings
from coatgear.dynamics import friction as fric
from coatgear.dynamics import kernel as K
from coatgear.dynamics import orbits as ob
from coatgear.dynamics import pair_kernel as pk
from coatgear.dynamics import params as P
from coatgear.dynamics import variational as var
from coatgear.dynamics.driver import friction_arg, per_pair_arg
from coatgear.dynamics.params import pack
from coatgear.dynamics.simulate import run, static_initial_state
from coatgear.tooth_modifications import (
    FlankModifications, PairModifications, ProfileRelief, ProfileStart, TipRounding, pair_separation, resolve_pair,
)

ESTAR_PA = fric.contact_modulus_Pa(210e9, 0.3, 210e9, 0.3)
OIL = {"viscosity_Pa_s": 23.2e-3, "roughness_m": 0.4e-6}  # as tests/test_friction_kernel.py
MODELS = {
    "xu2007": fric.FrictionSettings("xu2007", **OIL),
    "benedict_kelley": fric.FrictionSettings("benedict_kelley", **OIL),
    "xu2007_coated": fric.FrictionSettings("xu2007", coating_factor=0.7, **OIL),
    "xu2007_mu0": fric.FrictionSettings("xu2007", coating_factor=0.0, **OIL),
}
SPEEDS = {"contact": 2 * np.pi * 1000.0 / 16, "impacting": 2 * np.pi * 4500.0 / 16, "paper": 50.0 * np.pi}
GL_X = np.polynomial.legendre.leggauss(5)[0] * 0.5 + 0.5


def rounded_relieved(radius_m=0.2e-3, relief_m=10e-6):
    """The per-pair tests' modified pair (tests/test_dynamics_per_pair.py): tip rounding and linear relief."""
    flank = FlankModifications(tip_edge=TipRounding(radius_m),
                               tip_relief=ProfileRelief(relief_m, ProfileStart("length", 3e-3)))
    return PairModifications(flank, flank)


def _params(model, speed, **kw):
    settings = MODELS.get(model)
    kw.setdefault("speed_pinion_rad_per_s", SPEEDS.get(speed))
    return DynamicsParams(friction=settings, contact_modulus_Pa=ESTAR_PA if settings is not None else 0.0, **kw)


def _per_pair(model, speed, mods=None, **kw):
    return _params(model, speed, mesh_model="per_pair", modifications=mods or PairModifications(), **kw)


def _pair_mu_reference(geom, params, s_m, normal_N):
    """μ_s of each (s, N) from friction.pair_mu at the nominal kinematics (friction.path_kinematics)."""
    c = fric.pack(params.friction, params.contact_modulus_Pa)
    s_m, normal_N = np.broadcast_arrays(np.asarray(s_m, dtype=float), np.asarray(normal_N, dtype=float))
    kin = fric.path_kinematics(geom, params.speed_pinion_rad_per_s, s_m)
    w = normal_N / geom.spec.face_width_m
    mu = np.array([fric.pair_mu(c, wi, vs, ve, r) if wi > 0.0 else 0.0 for wi, vs, ve, r in
                   zip(w.ravel(), kin["sliding_m_per_s"].ravel(), kin["entraining_m_per_s"].ravel(),
                       kin["radius_m"].ravel())]).reshape(w.shape)
    return mu, kin["sliding_m_per_s"]


def _slot_positions(p, phase, work):
    """(s_a, s_b) of the samples: slot A at pair 0's position, slot B one base pitch ahead or behind."""
    s_a = p[P.P_SSTART] + phase * p[P.P_PB]
    return s_a, s_a + work[..., pk.W_OFF_B] * p[P.P_PB]


def _normal_forces(work, bits):
    """N_j = max(σ_j W_j, 0) of both slots from their contact bits."""
    side = lambda b: np.where(b == pk.BITS_DRIVE, 1.0, np.where(b == pk.BITS_BACK, -1.0, 0.0))  # noqa: E731
    return (np.maximum(side(bits & 3) * work[..., 4], 0.0), np.maximum(side((bits >> 2) & 3) * work[..., 5], 0.0))


# --- packing (no compile) ---------------------------------------------------------------------------------

def test_per_pair_packs_the_paper_friction_block_after_its_slots(paper_geometry, smooth_table):
    """The per-pair array is the constant model's followed by the paper model's friction block (same slots at the
    same indices of ``fr``); with_mesh_frequency scales the block's speeds and leaves the per-pair slots alone."""
    solver = SolverSettings()
    q, curve = pack(paper_geometry, _per_pair("xu2007", "contact", rounded_relieved()), solver, smooth_table)
    q0, curve0 = pack(paper_geometry, _per_pair(None, "contact", rounded_relieved()), solver, smooth_table)
    paper, _ = pack(paper_geometry, _params("xu2007", "contact"), solver, smooth_table)
    assert friction_arg(q0) is None and per_pair_arg(q) is q
    n = q0.shape[0]
    assert q.shape[0] == P.N_PARAMS_PER_PAIR + P.N_PARAMS_FRICTION == n + P.N_PARAMS_FRICTION
    assert np.array_equal(q[:n], q0) and np.array_equal(curve, curve0)
    fr = friction_arg(q)
    assert fr.base is q and np.array_equal(fr[P.N_PARAMS:], paper[P.N_PARAMS:])
    assert fr[P.P_LOA] == paper[P.P_LOA] and np.count_nonzero(fr[:P.N_PARAMS]) == 1  # no stale copy of p's slots
    f = ob.with_mesh_frequency(q, 1300.0)
    assert np.array_equal(f[P.N_PARAMS:n], q[P.N_PARAMS:n])  # the per-pair slots untouched
    fr1 = friction_arg(f)
    assert fr1[P.P_FR_OMEGA_P] == pytest.approx(fr[P.P_FR_OMEGA_P] * 1.3, rel=1e-14)
    assert fr1[P.P_FR_OMEGA_G] == pytest.approx(fr[P.P_FR_OMEGA_G] * 1.3, rel=1e-14)
    fresh, _ = pack(paper_geometry, _per_pair("xu2007", None, rounded_relieved(),
                                              speed_pinion_rad_per_s=SPEEDS["contact"] * 1.3), solver, smooth_table)
    assert np.allclose(f, fresh, rtol=1e-14, atol=0.0)


# --- μ_j at given states (the response tables' code: compiles in seconds) ------------------------------------

@pytest.mark.parametrize("model", ["xu2007", "benedict_kelley", "xu2007_coated"])
def test_per_pair_mu_equals_pair_mu_at_given_states(paper_geometry, smooth_table, model):
    """μ_j, F_j and the moments of the per-pair kernel at prescribed states (relieved and rounded flanks: slot A
    and slot B in and out of contact, drive and back side) against friction.pair_mu at each pair's N_j and s_j."""
    g = paper_geometry
    params = _per_pair(model, "paper", rounded_relieved())
    n_per = 97
    p, curve = pack(g, params, SolverSettings(span_mesh_periods=1, samples_per_mesh_period=n_per), smooth_table)
    fr = friction_arg(p)
    assert fr is not None
    flanks = resolve_pair(g, rounded_relieved())
    b = params.backlash_half_m
    phase = (np.arange(n_per) + 0.37) / n_per  # off the breakpoints
    t = phase * p[P.P_TMESH]
    s_a = g.s_start_m + phase * g.base_pitch_m
    rows, bits_rows = [], []
    for side, depth in ((1.0, 4e-6), (1.0, 25e-6), (-1.0, 6e-6)):
        delta = side * (b + depth)
        states = np.zeros((n_per, 10))
        states[:, 6], states[:, 8] = 1e-3, -2e-3  # δ̇ ≠ 0: the damping share counts in W_j
        states[:, 4] = delta  # y_p = y_g = 0: δ = u (no STE in the per-pair model without it)
        iv = np.array([pk.interval_of_phase(p, ph) for ph in phase])
        off = p[pk.PP_IV + pk.IV_W * iv + P.IV_OFF_B]
        s_b = s_a + off * g.base_pitch_m
        gap = lambda s: pair_separation(g, flanks, s).gap_m  # noqa: E731
        bits_a = np.where(side * delta >= b + gap(s_a), 1 if side > 0 else 2, 0)
        gap_b = gap(np.where(off != 0, s_b, s_a))  # an empty slot B (off = 0) carries nothing
        bits_b = np.where((off != 0) & (side * delta >= b + gap_b), 1 if side > 0 else 2, 0)
        bits = (bits_a | (bits_b << 2)).astype(np.int64)
        work = np.empty((n_per, K.N_WORK))
        K.mesh_outputs(p, curve, per_pair_arg(p), fr, t, phase, states, bits.astype(np.int8), work)
        rows.append(work)
        bits_rows.append(bits)
    work, bits = np.concatenate(rows), np.concatenate(bits_rows)
    phase_all = np.tile(phase, 3)
    s_a, s_b = _slot_positions(p, phase_all, work)
    assert np.all(work[:, pk.W_BITS] == bits)
    n_a, n_b = _normal_forces(work, bits)
    assert (n_a > 0).sum() > 50 and (n_b > 0).sum() > 10 and (n_a == 0).sum() > 10  # both slots, in and out
    assert ((bits & 3) == pk.BITS_BACK).any() and (work[:, pk.W_OFF_B] < 0).any()  # back side; slot B as pair −1
    mu_a, vs_a = _pair_mu_reference(g, params, s_a, n_a)
    mu_b, vs_b = _pair_mu_reference(g, params, s_b, n_b)
    np.testing.assert_allclose(work[:, K.W_MU0], mu_a, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(work[:, K.W_MU1], mu_b, rtol=1e-12, atol=1e-15)
    assert np.ptp(work[:, K.W_MU0]) > 0.01  # it follows the contact
    f_a, f_b = -mu_a * n_a, -mu_b * n_b
    np.testing.assert_allclose(work[:, 6], f_a + f_b, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(work[:, 9], f_a * s_a + f_b * s_b, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(work[:, 10], -(f_a * (g.loa_length_m - s_a) + f_b * (g.loa_length_m - s_b)),
                               rtol=1e-12, atol=1e-14)
    # the direction λ_j of the interval (the constant model's) and friction power ≤ 0 at the nominal motion
    iv = np.array([pk.interval_of_phase(p, ph) for ph in phase_all])
    lam_a, lam_b = p[pk.PP_IV + pk.IV_W * iv + P.IV_LAM_A], p[pk.PP_IV + pk.IV_W * iv + P.IV_LAM_B]
    assert np.all(f_a * lam_a >= 0.0) and np.all(f_b * lam_b >= 0.0)
    assert np.all(mu_a * vs_a >= 0.0) and np.all(mu_b * vs_b >= 0.0)
    w_p = params.speed_pinion_rad_per_s
    power = work[:, 9] * w_p + work[:, 10] * w_p / g.gear_ratio
    assert np.all(power <= 1e-12 * np.max(np.abs(power))) and power.min() < 0.0
    if model == "xu2007_coated":
        ref, _ = _pair_mu_reference(g, _per_pair("xu2007", "paper"), s_a, n_a)
        np.testing.assert_allclose(work[:, K.W_MU0], 0.7 * ref, rtol=1e-12, atol=1e-15)


# --- integrated (CI's extended step: the per-pair integrator with a lubricated model) -------------------------

_ORBITS: dict = {}


def _orbit(geom, table, params, rtol=1e-12, settle=100):
    """(p, curve, converged period-1 orbit), once per setting in this module."""
    key = (repr(params), rtol)
    if key not in _ORBITS:
        p, curve = pack(geom, params, SolverSettings(rtol=rtol), table)
        y = ob.to_kernel(p, static_initial_state(p, float(table.k_mesh_N_per_m.mean()), params))
        y = ob.settle(p, curve, y, settle)
        orb = ob.find_periodic_orbit(p, curve, y, 1, tol=1e-10)
        assert orb.converged, orb.status
        _ORBITS[key] = p, curve, orb
    return _ORBITS[key]


@pytest.mark.extended  # the per-pair integrator with a lubricated model (≈ 40 CPU-s cold)
@pytest.mark.parametrize("model,speed", [("xu2007", "impacting"), ("benedict_kelley", "contact"),
                                         ("xu2007_coated", "paper")])
def test_identity_with_the_paper_model_lubricated(paper_geometry, smooth_table, model, speed):
    """Zero modifications and the paper's STE written for every pair: per-pair + lubricated reproduces the paper
    model + lubricated to 1e-9 (as the constant-μ identity, tests/test_dynamics_per_pair.py) on the state, μ_j,
    the friction, the exact per-period statistics and the Poincaré section."""
    solver = SolverSettings(rtol=1e-11, span_mesh_periods=40, samples_per_mesh_period=64)
    a = run(smooth_table, paper_geometry, _params(model, speed), solver)
    b = run(smooth_table, paper_geometry, _per_pair(model, speed, per_pair_sine_ste=True), solver)
    if speed == "impacting":
        assert a.meta["stats"]["backlash_events"] > 100 and (a.response["contact_state"] == -1).any()
    assert np.ptp(a.response["mu_pair0"]) > 0.01
    assert_same_run(a, b, IDENTITY_COLUMNS + ("M_fric_gear_Nm", "mu_pair0", "mu_pair1"))


@pytest.mark.extended  # the per-pair integrator with a lubricated model (≈ 40 CPU-s cold)
@pytest.mark.parametrize("model", ["xu2007", "benedict_kelley"])
def test_friction_power_is_never_positive_per_pair(paper_geometry, smooth_table, model):
    """Relieved and rounded flanks with the sine STE at 4.5 kHz (contact loss, back-flank impacts): M_p ω_p + M_g ω_g
    ≤ 0 at every output sample, and μ_j V_s,j ≥ 0 for both slots (slot B holds pair 1 or pair −1)."""
    g = paper_geometry
    params = _per_pair(model, "impacting", rounded_relieved(), per_pair_sine_ste=True)
    r = run(smooth_table, g, params, SolverSettings(span_mesh_periods=60, samples_per_mesh_period=64))
    resp = r.response
    assert r.meta["params"]["friction"]["model"] == MODELS[model].model
    assert r.meta["params"]["mesh_model"] == "per_pair"
    w_p = params.speed_pinion_rad_per_s
    power = resp.M_fric_pinion_Nm.to_numpy() * w_p + resp.M_fric_gear_Nm.to_numpy() * w_p / g.gear_ratio
    assert np.all(power <= 1e-12 * np.max(np.abs(power))) and np.min(power) < 0.0
    s_a = g.s_start_m + resp.mesh_phase.to_numpy() * g.base_pitch_m
    off_b = np.where(np.isfinite(resp.g_pair1_m), 1.0, np.where(np.isfinite(resp.g_pairm1_m), -1.0, 0.0))
    for s, col in ((s_a, "mu_pair0"), (s_a + g.base_pitch_m, "mu_pair1"), (s_a - g.base_pitch_m, "mu_pairm1")):
        v_s = fric.path_kinematics(g, w_p, s)["sliding_m_per_s"]
        assert np.all(resp[col].to_numpy() * v_s >= 0.0)
    assert (resp.contact_pair0 == -1).any() and (resp.contact_pair1 == -1).any()  # back-flank contact is covered
    assert (off_b < 0).any() and np.ptp(resp.mu_pair0) > 0.01
    # slot B's μ is split by the pair it holds, as W: each column 0 where its pair is not in slot B
    assert np.all(resp.mu_pair1[off_b <= 0] == 0.0) and np.all(resp.mu_pairm1[off_b >= 0] == 0.0)


@pytest.mark.extended  # the per-pair orbit kernel with a lubricated model (≈ 40 CPU-s cold)
@pytest.mark.parametrize("model", ["xu2007", "benedict_kelley", "xu2007_coated"])
def test_per_pair_kernel_mu_equals_pair_mu_along_the_orbit(paper_geometry, smooth_table, model):
    """μ_j the per-pair kernel evaluates at 5 Gauss nodes of every step of an impacting orbit = friction.pair_mu at
    the same load and slot position (1e-12)."""
    params = _per_pair(model, "impacting", rounded_relieved())
    p, curve, orb = _orbit(paper_geometry, smooth_table, params)
    fl = ob.flow(p, curve, orb.y0, 1, variational=False, record=True)
    rt, rh, ry, rk, rd = fl.records
    n = rt.shape[0]
    st, sy, sw = np.empty((n, GL_X.size)), np.empty((n, GL_X.size, 10)), np.empty((n, GL_X.size, K.N_WORK))
    var.sample_records(p, curve, per_pair_arg(p), friction_arg(p), rt, rh, ry, rk, rd, n, GL_X, st, sy, sw)
    phase = p[P.P_PHI0] + st / p[P.P_TMESH] - rd[:, 0][:, None]
    s_a, s_b = _slot_positions(p, phase, sw)
    bits = np.broadcast_to(rd[:, 4].astype(np.int64)[:, None], st.shape) & pk.CONTACT_MASK
    n_a, n_b = _normal_forces(sw, bits)
    for s, normal, col in ((s_a, n_a, K.W_MU0), (s_b, n_b, K.W_MU1)):
        ref, _ = _pair_mu_reference(paper_geometry, params, s, normal)
        np.testing.assert_allclose(sw[..., col], ref, rtol=1e-12, atol=1e-15)
        assert np.all(sw[..., col][normal == 0.0] == 0.0)
    assert (n_a == 0).any() and (n_b > 0).any() and orb.n_events >= 2


@pytest.mark.extended  # the per-pair orbit kernel with a lubricated model (≈ 40 CPU-s cold)
@pytest.mark.parametrize("model", ["xu2007", "benedict_kelley"])
def test_per_pair_lubricated_monodromy_matches_finite_differences(paper_geometry, smooth_table, model):
    """Φ of the variational equations (∂F_j/∂N_j = −(μ_s + w ∂μ_s/∂w) per slot, the clip kinks located) against
    central differences of the flow, on an impacting orbit with each pair's events (saltation)."""
    p, curve, orb = _orbit(paper_geometry, smooth_table, _per_pair(model, "impacting", rounded_relieved()))
    assert orb.n_events >= 2
    with_saltation, without = monodromy_errors(ob, p, curve, orb.y0)
    assert with_saltation < 1e-6 and without > 1e-4


@pytest.mark.extended  # the per-pair orbit kernel with a lubricated model (≈ 40 CPU-s cold)
def test_per_pair_mesh_period_column_matches_finite_differences(paper_geometry, smooth_table):
    """∂y(τ=1)/∂T_m at fixed τ with μ's speed term (W_DFDT*) on the per-pair orbit of the identity (zero
    modifications, the sine STE: no pair's separation moves, so the column has its closed form), against central
    differences in T_m, and equal to the paper model's column."""
    params = _per_pair("xu2007", "impacting", per_pair_sine_ste=True)
    p, curve, orb = _orbit(paper_geometry, smooth_table, params, settle=40)
    assert orb.n_events >= 4
    assert mesh_period_column_error(ob, P, p, curve, orb.y0) < 1e-5
    q, c, orb_paper = _orbit(paper_geometry, smooth_table, _params("xu2007", "impacting"), settle=40)
    col_pp = ob.flow(p, curve, orb.y0, 1, sens=ob.mesh_period_sensitivity(p)).sensitivity
    col_paper = ob.flow(q, c, orb_paper.y0, 1, sens=ob.mesh_period_sensitivity(q)).sensitivity
    sc = ob.state_scale(p)
    assert np.max(np.abs(col_pp - col_paper) / sc) < 1e-6 * np.max(np.abs(col_paper) / sc)


@pytest.mark.extended  # the per-pair integrator with a lubricated model (≈ 40 CPU-s cold)
def test_per_pair_frictionless_limit_has_no_off_line_of_action_motion(paper_geometry, smooth_table):
    """A lubricated model scaled by 0 on the relieved pair: x_p ≡ 0 and F ≡ 0 at every sample; the same model at
    its μ moves x_p."""
    solver = SolverSettings(span_mesh_periods=20, samples_per_mesh_period=64)
    r0 = run(smooth_table, paper_geometry, _per_pair("xu2007_mu0", "contact", rounded_relieved()), solver)
    assert np.all(r0.response.x_p_m == 0.0) and np.all(r0.response.x_p_dot_m_per_s == 0.0)
    assert np.all(r0.response.F_fric_N == 0.0) and np.all(r0.response.x_g_m == 0.0)
    r1 = run(smooth_table, paper_geometry, _per_pair("xu2007", "contact", rounded_relieved()), solver)
    assert np.ptp(r1.response.x_p_m) > 1e-8


@pytest.mark.extended  # the per-pair kernels with a lubricated model through the whole case (≈ 40 CPU-s cold)
def test_a_lubricated_per_pair_case_runs_through_the_pipeline_with_every_column_in_its_unit():
    """api.run_case of a per-pair xu2007 case: the stages write every response column with its unit (mu_pairm1
    included), slot B's μ split by the pair it holds, and the metrics carry the friction power."""
    from coatgear import api
    from coatgear.analysis._common import column_unit

    cfg = {"dynamics": {"mesh_model": "per_pair", "per_pair_sine_ste": True,
                        "friction": {"model": "xu2007", "lubricant": {"viscosity_mPa_s": 23.2}, "roughness_um": 0.4}},
           "solver": {"span_mesh_periods": 60},
           "cases": {"uncoated": {"label": "uncoated", "coating": {"E_GPa": 210.0}}}}
    r = api.run_case(cfg, "uncoated")
    assert {"mu_pair0", "mu_pair1", "mu_pairm1"} <= set(r.response.columns)
    [column_unit(c) for c in r.response.columns]  # a column without a unit raises
    assert np.all(r.response["mu_pairm1"] == 0.0)  # unmodified flanks: pair −1 never touches
    assert r.metrics["friction_power_W"].iloc[0] > 0.0
