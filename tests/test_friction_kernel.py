"""Lubricated friction inside the dynamics kernel (issue #21; docs/friction.md, "In the kernel").

Every reference is computed here, outside the kernel: μ_j from :func:`coatgear.dynamics.friction.pair_mu`
at the pair's load and nominal kinematics, the power terms of the energy balance from the equations of
docs/model.md (M1–M5), the flow's derivatives by central differences of plain integrations.
"""

import numpy as np
import pytest

from checks import mesh_period_column_error, monodromy_errors

from coatgear import api
from coatgear.config import codehash
from coatgear.dynamics import DynamicsParams, SolverSettings, simulate
from coatgear.dynamics import friction as fric
from coatgear.dynamics import kernel as K
from coatgear.dynamics import orbits as ob
from coatgear.dynamics import params as P
from coatgear.dynamics import variational as var
from coatgear.dynamics.driver import friction_arg
from coatgear.dynamics.params import equivalent_torsional_mass_kg, pack
from coatgear.dynamics.simulate import static_initial_state

# here, not in test_friction_cli.py: the lubricated kernels compile once per test run, in this module's worker
EXAMPLE = codehash.PACKAGE_DIR.parents[1] / "config" / "examples" / "dlc_friction.yaml"
ESTAR_PA = fric.contact_modulus_Pa(210e9, 0.3, 210e9, 0.3)
OIL = {"viscosity_Pa_s": 23.2e-3, "roughness_m": 0.4e-6}  # docs/friction.md: ISO VG 100 at 70 °C, ground flanks
MODELS = {
    "xu2007": fric.FrictionSettings("xu2007", **OIL),
    "benedict_kelley": fric.FrictionSettings("benedict_kelley", **OIL),
    "xu2007_coated": fric.FrictionSettings("xu2007", coating_factor=0.7, **OIL),
}
# 1 kHz mesh frequency: contact throughout; 4.5 kHz: the teeth separate and hit the back flanks
SPEEDS = {"contact": 2 * np.pi * 1000.0 / 16, "impacting": 2 * np.pi * 4500.0 / 16}
GL_X, GL_W = np.polynomial.legendre.leggauss(5)
GL_X, GL_W = 0.5 * (GL_X + 1.0), 0.5 * GL_W  # on [0, 1]

_ORBITS: dict = {}


def _params(model, speed, **kw):
    settings = MODELS.get(model)
    return DynamicsParams(speed_pinion_rad_per_s=SPEEDS[speed], friction=settings,
                          contact_modulus_Pa=ESTAR_PA if settings is not None else 0.0, **kw)


def _orbit(geom, table, model, speed, rtol=1e-11, **kw):
    """(params, p, curve, converged period-1 orbit), once per setting in this module."""
    key = (model, speed, rtol, tuple(sorted(kw.items())))
    if key not in _ORBITS:
        params = _params(model, speed, **kw)
        p, curve = pack(geom, params, SolverSettings(rtol=rtol), table)
        y = ob.to_kernel(p, static_initial_state(p, float(table.k_mesh_N_per_m.mean()), params))
        y = ob.settle(p, curve, y, 40)
        orb = ob.find_periodic_orbit(p, curve, y, 1, tol=1e-10)
        assert orb.converged, orb.status
        _ORBITS[key] = params, p, curve, orb
    return _ORBITS[key]


def _pair_mu_reference(geom, params, s_m, normal_N):
    """μ_s of each (s, N) from friction.pair_mu at the nominal kinematics (friction.path_kinematics)."""
    c = fric.pack(params.friction, params.contact_modulus_Pa)
    kin = fric.path_kinematics(geom, params.speed_pinion_rad_per_s, np.asarray(s_m, dtype=float))
    w = np.asarray(normal_N, dtype=float) / geom.spec.face_width_m
    mu = np.array([fric.pair_mu(c, wi, vs, ve, r) for wi, vs, ve, r in
                   zip(w.ravel(), kin["sliding_m_per_s"].ravel(), kin["entraining_m_per_s"].ravel(),
                       kin["radius_m"].ravel())]).reshape(w.shape)
    return mu, kin["sliding_m_per_s"]


def _orbit_samples(p, curve, orb):
    """One period of the orbit on 5 Gauss nodes of every accepted step: (t, kernel states, mesh_state, discrete
    state, step sizes)."""
    fl = ob.flow(p, curve, orb.y0, 1, variational=False, record=True)
    rt, rh, ry, rk, rd = fl.records
    n = rt.shape[0]
    st, sy, sw = np.empty((n, GL_X.size)), np.empty((n, GL_X.size, 10)), np.empty((n, GL_X.size, K.N_WORK))
    var.sample_records(p, curve, None, friction_arg(p), rt, rh, ry, rk, rd, n, GL_X, st, sy, sw)
    return st, sy, sw, rd, rh


@pytest.mark.parametrize("model", ["xu2007", "benedict_kelley"])
def test_monodromy_matches_finite_differences_of_the_flow(paper_geometry, smooth_table, model):
    """Φ of the variational equations (∂F_j/∂N_j = −(μ_s + w ∂μ_s/∂w)) against central differences, with
    back-flank impacts (saltation) in the orbit."""
    _, p, curve, orb = _orbit(paper_geometry, smooth_table, model, "impacting", rtol=1e-12)
    assert friction_arg(p) is not None and orb.n_events >= 4
    with_saltation, _ = monodromy_errors(ob, p, curve, orb.y0, bare=False)
    assert with_saltation < 1e-6


def test_mesh_period_column_matches_finite_differences(paper_geometry, smooth_table):
    """∂y(τ=1)/∂T_m at fixed τ: the lubricated μ follows V_s, V_e ∝ 1/T_m (the continuation's speed column)."""
    _, p, curve, orb = _orbit(paper_geometry, smooth_table, "xu2007", "impacting", rtol=1e-12)
    assert mesh_period_column_error(ob, P, p, curve, orb.y0) < 1e-5


def _energy_terms(geom, params, p, curve, orb):
    """Work of every term of M1–M5 over one period of the orbit, J (docs/friction.md, "Energy balance").

    The vibration's energy E = ½ Σ m v² + ½ m_e u̇² + ½ k_b Σ q² (kinetic and supports; the mesh force
    is counted as work) changes by

        ΔE = W_T + W_e + W_k + W_f − D_b − D_m

    W_T = ∫ m_e A_T u̇ (the torques), W_e = −∫ W ė (the STE), W_k = −∫ k f(δ) δ̇ (the elastic mesh force on
    the deflection rate: the stiffness variation's input), W_f = ∫ F (ẋ_p − ẋ_g) + m_e (r_bp M_p/I_p −
    r_bg M_g/I_g) u̇ (friction on the vibration), D_b = c_b ∫ Σ q̇², D_m = c_m ∫ δ̇² (in contact): M1–M4
    times the velocities plus M5 (as ü) times m_e u̇. F, M_p, M_g are recomputed here from
    friction.pair_mu; W_j, k f(δ) and δ̇ are the kernel's mesh_state.
    """
    st, sy, sw, rd, rh = _orbit_samples(p, curve, orb)
    m_e = equivalent_torsional_mass_kg(geom, params)
    rbp, rbg = geom.base_radius_pinion_m, geom.base_radius_gear_m
    arg = p[P.P_WE] * st + p[P.P_PHE]
    e_dot = p[P.P_EA] * p[P.P_WE] * np.cos(arg)
    u_dot = sy[..., 9] + e_dot
    mode = rd[:, 4][:, None]
    in_contact = mode != K.MODE_APART
    phase = p[P.P_PHI0] + st / p[P.P_TMESH] - rd[:, 0][:, None]
    s0 = geom.s_start_m + phase * geom.base_pitch_m
    force = np.zeros_like(st)
    m_p = np.zeros_like(st)
    m_g = np.zeros_like(st)
    loss = np.zeros_like(st)
    for j, (s, col) in enumerate(((s0, 4), (s0 + geom.base_pitch_m, 5))):
        normal = np.maximum(mode * sw[..., col], 0.0)
        mu, v_s = _pair_mu_reference(geom, params, s, normal)
        f_j = -mu * normal  # on the pinion along x (docs/model.md §2)
        force += f_j
        m_p += f_j * s
        m_g -= f_j * (geom.loa_length_m - s)
        loss += mu * normal * v_s  # Σ μ_s N_j V_s ≥ 0: the sliding loss of the nominal motion
    w = sw[..., 4] + sw[..., 5]
    delta_dot = sw[..., 1]
    kf = sw[..., 7] * sw[..., 2]
    kb, cb, cm = params.support_stiffness_N_per_m, params.support_damping_N_s_per_m, p[P.P_CM]
    rates = {
        "torques": m_e * p[P.P_AT] * u_dot,
        "ste": -w * e_dot,
        "stiffness": -kf * delta_dot * in_contact,
        "friction": force * (sy[..., 5] - sy[..., 7])
        + m_e * (rbp * m_p / params.inertia_pinion_kg_m2 - rbg * m_g / params.inertia_gear_kg_m2) * u_dot,
        "support_damping": cb * (sy[..., 5] ** 2 + sy[..., 6] ** 2 + sy[..., 7] ** 2 + sy[..., 8] ** 2),
        "mesh_damping": cm * delta_dot**2 * in_contact,
        "sliding_loss": loss,
    }
    work = {k: float(np.sum(v * GL_W[None, :] * rh[:, None])) for k, v in rates.items()}

    def energy(y):
        y_u = ob.to_physical(p, y)
        return 0.5 * (params.mass_pinion_kg * (y_u[5] ** 2 + y_u[6] ** 2) + params.mass_gear_kg
                      * (y_u[7] ** 2 + y_u[8] ** 2) + m_e * y_u[9] ** 2 + kb * np.sum(y_u[:4] ** 2))

    y_end = ob.flow(p, curve, orb.y0, 1, variational=False).y_end
    work["delta_E"] = energy(y_end) - energy(orb.y0)
    return work, rates


@pytest.mark.parametrize("model, speed", [("xu2007", "contact"), ("benedict_kelley", "contact"),
                                          ("xu2007_coated", "impacting")])
def test_energy_balance_over_the_steady_orbit_closes(paper_geometry, smooth_table, model, speed):
    """Input = damping + friction on one period of the steady orbit, to 1e-6 of the dissipation."""
    params, p, curve, orb = _orbit(paper_geometry, smooth_table, model, speed)
    work, _ = _energy_terms(paper_geometry, params, p, curve, orb)
    inputs = work["torques"] + work["ste"] + work["stiffness"]
    damping = work["support_damping"] + work["mesh_damping"]
    # input power = damping dissipation + friction dissipation (friction's work on the vibration, −W_f)
    assert abs(inputs - (damping - work["friction"]) - work["delta_E"]) < 1e-6 * damping
    assert abs(work["torques"]) < 1e-6 * damping  # ∮ u̇ = 0 on a periodic orbit
    assert abs(work["friction"]) > 1e-4 * damping  # friction takes part: the check would see a wrong μ
    # the drive's view: it supplies the sliding loss of the nominal motion, which is never negative
    assert work["sliding_loss"] > 0.0


def test_energy_balance_fails_with_another_mu(paper_geometry, smooth_table):
    """The check can fail: the kernel's orbit with the power terms of a 10 % larger μ does not balance."""
    params, p, curve, orb = _orbit(paper_geometry, smooth_table, "xu2007", "contact")
    wrong = DynamicsParams(**{**params.__dict__, "friction": fric.FrictionSettings(
        "xu2007", coating_factor=1.1, **OIL)})
    work, _ = _energy_terms(paper_geometry, wrong, p, curve, orb)
    residual = work["torques"] + work["ste"] + work["stiffness"] + work["friction"] - work["support_damping"] \
        - work["mesh_damping"] - work["delta_E"]
    assert abs(residual) > 1e-5 * (work["support_damping"] + work["mesh_damping"])


@pytest.mark.parametrize("model", ["constant", "xu2007"])
def test_frictionless_limit_has_no_off_line_of_action_motion(paper_geometry, smooth_table, model):
    """μ = 0 (the constant model's 0, or a lubricated model scaled by 0): x_p ≡ 0 on the steady orbit (Fig. 7)."""
    if model == "constant":
        params = DynamicsParams(speed_pinion_rad_per_s=SPEEDS["contact"], friction_coefficient=0.0)
    else:
        params = DynamicsParams(speed_pinion_rad_per_s=SPEEDS["contact"], contact_modulus_Pa=ESTAR_PA,
                                friction=fric.FrictionSettings("xu2007", coating_factor=0.0, **OIL))
    p, curve = pack(paper_geometry, params, SolverSettings(rtol=1e-10), smooth_table)
    y = ob.to_kernel(p, static_initial_state(p, float(smooth_table.k_mesh_N_per_m.mean()), params))
    orb = ob.find_periodic_orbit(p, curve, ob.settle(p, curve, y, 20), 1, tol=1e-9)
    assert orb.converged
    _, sy, sw, _, _ = _orbit_samples(p, curve, orb)
    assert np.all(sy[..., 0] == 0.0) and np.all(sy[..., 5] == 0.0) and np.all(sy[..., 2] == 0.0)
    assert np.all(sw[..., 6] == 0.0)
    # and the lubricated model with its μ does move it
    if model == "xu2007":
        _, p1, c1, orb1 = _orbit(paper_geometry, smooth_table, "xu2007", "contact")
        assert np.ptp(_orbit_samples(p1, c1, orb1)[1][..., 0]) > 1e-8


@pytest.mark.parametrize("model", ["xu2007", "benedict_kelley", "xu2007_coated"])
def test_kernel_mu_equals_pair_mu_along_the_orbit(paper_geometry, smooth_table, model):
    """μ_j the kernel evaluates at every Gauss node of the orbit = friction.pair_mu at the same load and position."""
    params, p, curve, orb = _orbit(paper_geometry, smooth_table, model, "impacting")
    st, sy, sw, rd, _ = _orbit_samples(p, curve, orb)
    mode = rd[:, 4][:, None]
    phase = p[P.P_PHI0] + st / p[P.P_TMESH] - rd[:, 0][:, None]
    s0 = paper_geometry.s_start_m + phase * paper_geometry.base_pitch_m
    for s, w_col, mu_col in ((s0, 4, K.W_MU0), (s0 + paper_geometry.base_pitch_m, 5, K.W_MU1)):
        normal = np.maximum(mode * sw[..., w_col], 0.0)
        ref, _ = _pair_mu_reference(paper_geometry, params, s, normal)
        assert np.allclose(sw[..., mu_col], ref, rtol=1e-12, atol=1e-15)
        assert np.all(sw[..., mu_col][normal == 0.0] == 0.0)  # no load, no friction
    assert np.ptp(sw[..., K.W_MU0]) > 0.01  # it follows the contact
    if model == "xu2007_coated":  # the coating factor scales μ of the same load and kinematics
        ref, _ = _pair_mu_reference(paper_geometry, _params("xu2007", "impacting"), s0,
                                    np.maximum(mode * sw[..., 4], 0.0))
        assert np.allclose(sw[..., K.W_MU0], 0.7 * ref, rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("model, speed", [("xu2007", "impacting"), ("benedict_kelley", "impacting"),
                                          ("benedict_kelley", "contact")])
def test_friction_power_is_never_positive_at_any_sample(paper_geometry, smooth_table, model, speed):
    """Σ F_j v_j = M_p ω_p + M_g ω_g ≤ 0 at every output sample, and per pair μ_j V_s ≥ 0 (drive and back contact)."""
    params = _params(model, speed)
    resp, meta = simulate(smooth_table, paper_geometry, params,
                          SolverSettings(span_mesh_periods=60, samples_per_mesh_period=64))
    assert meta["params"]["friction"]["model"] == MODELS[model].model
    w_p = params.speed_pinion_rad_per_s
    power = resp.M_fric_pinion_Nm.to_numpy() * w_p + resp.M_fric_gear_Nm.to_numpy() * w_p / paper_geometry.gear_ratio
    assert np.all(power <= 1e-12 * np.max(np.abs(power))) and np.min(power) < 0.0
    s0 = paper_geometry.s_start_m + resp.mesh_phase.to_numpy() * paper_geometry.base_pitch_m
    for j, col in enumerate(("mu_pair0", "mu_pair1")):
        v_s = fric.path_kinematics(paper_geometry, w_p, s0 + j * paper_geometry.base_pitch_m)["sliding_m_per_s"]
        assert np.all(resp[col].to_numpy() * v_s >= 0.0)
    if speed == "impacting":
        assert (resp.contact_state == -1).any()  # back-flank contact is covered


def test_constant_model_packs_and_compiles_as_before(paper_geometry, smooth_table):
    """No friction block: the packed array is today's (no P_FR_* slots), so the kernel's fr is None."""
    params = DynamicsParams()
    p, _ = pack(paper_geometry, params, SolverSettings(), smooth_table)
    assert p.shape[0] == P.N_PARAMS and friction_arg(p) is None
    assert "friction" not in params.as_dict() and "contact_modulus_Pa" not in params.as_dict()
    q, _ = pack(paper_geometry, _params("xu2007", "contact"), SolverSettings(), smooth_table)
    assert np.array_equal(q[:P.N_PARAMS], pack(paper_geometry, _params(None, "contact"), SolverSettings(),
                                                smooth_table)[0])
    with pytest.raises(ValueError, match="contact_modulus_Pa"):  # a lubricated model needs E* (either mesh model)
        DynamicsParams(mesh_model="per_pair", friction=MODELS["xu2007"])


def test_dlc_example_runs_through_the_api():
    """Both cases planned and integrated as the dynamics stage does (api.simulate, 40 mesh periods): the coated
    flank's lower μ lowers the friction power."""
    out = {}
    for case in ("steel", "dlc"):
        r = api.simulate(EXAMPLE, case, solver={"span_mesh_periods": 40, "samples_per_mesh_period": 64})
        assert r.meta["params"]["friction"]["model"] == "xu2007"
        out[case] = r.response.iloc[-64 * 10:]  # the last ten periods
    mu_steel = np.abs(out["steel"].mu_pair0.to_numpy())
    mu_dlc = np.abs(out["dlc"].mu_pair0.to_numpy())
    assert 0.01 < mu_steel.max() < 0.06 and mu_dlc.max() < 0.8 * mu_steel.max()
    power = {c: -np.mean(r.M_fric_pinion_Nm.to_numpy()) for c, r in out.items()}  # ∝ P_f at the nominal ω_p
    assert 0.0 < power["dlc"] < 0.8 * power["steel"]


@pytest.mark.extended  # about 40 s: a 22-point branch with the variational equations
def test_speed_continuation_with_a_lubricated_model_equals_direct_shooting(paper_geometry, smooth_table):
    """Pseudo-arclength continuation in the mesh frequency (its column with μ's speed term): every checked point
    is the orbit Newton shooting finds on a system packed afresh at that speed (ω_p, ω_g and μ's kinematics)."""
    from coatgear.dynamics import continuation as co

    params, p, curve, orb = _orbit(paper_geometry, smooth_table, "xu2007", "contact", rtol=1e-10)
    par = co.mesh_frequency_parameter(p, curve, bounds_Hz=(1000.0, 1400.0))
    df = co.continue_orbits(par, 1000.0, orb.y0, 1, settings=co.ContinuationSettings(step_max=0.2, locate=False,
                                                                                     branch_switch=False))
    pts = df[df.mu_abs_max.notna()]
    assert pts.value.max() > 1350.0 and pts.status.isin(["converged", "outside_range"]).all()
    sc = ob.state_scale(p)
    for _, r in pts.iloc[[len(pts) // 2, -1]].iterrows():
        y = np.array([r[f"y0_{i}"] for i in range(10)])
        fresh = DynamicsParams(**{**params.__dict__, "speed_pinion_rad_per_s": 2 * np.pi * r.value / 16})
        q, c = pack(paper_geometry, fresh, SolverSettings(rtol=1e-10), smooth_table)
        assert np.allclose(q, ob.with_mesh_frequency(p, r.value), rtol=1e-14, atol=0.0)
        direct = ob.find_periodic_orbit(q, c, y, 1, tol=1e-9)
        assert direct.converged and np.max(np.abs(direct.y0 - y) / sc) < 1e-6
