"""Verification of the dynamics stage: agreement with scipy, convergence, energy, balance, friction, modes."""

from dataclasses import replace

import numpy as np
import pytest

from coatgear.dynamics import DynamicsError, DynamicsParams, SolverSettings, simulate
from coatgear.dynamics.params import equivalent_torsional_mass_kg, pack
from reference_integrator import ReferenceModel
from coatgear.dynamics.simulate import static_initial_state

from conftest import synthetic_table

CONSERVATIVE = DynamicsParams(support_damping_N_s_per_m=0.0, damping_ratio=0.0, friction_coefficient=0.0,
                              ste_amplitude_m=0.0)
STATE = ["x_p_m", "y_p_m", "x_g_m", "y_g_m", "u_m",
         "x_p_dot_m_per_s", "y_p_dot_m_per_s", "x_g_dot_m_per_s", "y_g_dot_m_per_s", "u_dot_m_per_s"]


def reference_delta(table, geom, params, solver, response):
    p, _ = pack(geom, params, solver, table)
    y0 = static_initial_state(p, float(table["k_mesh_N_per_m"].mean()), params)
    model = ReferenceModel(table, geom, params)
    atol = np.r_[[p[27] * 1e-4] * 5, [p[28] * 1e-4] * 5]
    out = model.solve(y0, response["t_s"].iloc[-1], response["t_s"].to_numpy(), rtol=1e-11, atol=atol)
    return out[:, 1] - out[:, 3] + out[:, 4] - response["e_m"].to_numpy()


@pytest.mark.parametrize("params, rtol, span", [
    # the paper's operating point at the default tolerance: contact switching, friction reversals
    # (every mesh period has both). 8 mesh periods: its largest deviation from the reference,
    # 4.0e-7 of max |δ|, is reached in the first two and is the same over 24 (damped: nothing
    # accumulates); the reference's Python right-hand side takes a third of a second a period
    (DynamicsParams(), SolverSettings().rtol, 8),
    # near the mesh resonance: double-sided impacts, each a located event; impacts
    # amplify differences (the deviation grows over the 24 periods), so a tighter tolerance
    # for the same bound
    (DynamicsParams(speed_pinion_rad_per_s=2400.0, ste_amplitude_m=20e-6), 1e-8, 24),
], ids=["paper", "impacting"])
def test_agrees_with_scipy_dop853(paper_geometry, smooth_table, params, rtol, span):
    solver = SolverSettings(span_mesh_periods=span, rtol=rtol)
    response, meta = simulate(smooth_table, paper_geometry, params, solver)
    d_ref = reference_delta(smooth_table, paper_geometry, params, solver, response)
    rel = np.max(np.abs(d_ref - response["delta_m"])) / np.max(np.abs(d_ref))
    assert rel <= 1e-6
    if params.speed_pinion_rad_per_s > 1000:
        assert meta["stats"]["backlash_events"] > 10
        assert set(np.unique(response["contact_state"])) >= {0, 1}


@pytest.mark.parametrize("params, min_ratio", [
    # smooth between breakpoints: the global error falls ~ rtol^(5/6..1), over 4 decades > 1e3
    (DynamicsParams(), 1e3),
    # impacts: located events, but the friction clip at zero normal force is an unlocated kink,
    # so the observed order drops; it must still converge
    (DynamicsParams(speed_pinion_rad_per_s=2400.0, ste_amplitude_m=6e-6), 1e2),
], ids=["paper", "impacting"])
def test_convergence_with_tolerance(paper_geometry, smooth_table, params, min_ratio):
    ref, _ = simulate(smooth_table, paper_geometry, params, SolverSettings(span_mesh_periods=20, rtol=1e-12))
    errors = []
    for rtol in (1e-5, 1e-7, 1e-9):
        r, _ = simulate(smooth_table, paper_geometry, params, SolverSettings(span_mesh_periods=20, rtol=rtol))
        errors.append(np.max(np.abs(r["delta_m"] - ref["delta_m"])))
    assert errors[0] > errors[1] > errors[2]
    assert errors[0] / errors[2] > min_ratio


def energy(resp, geom, params):
    m_e = equivalent_torsional_mass_kg(geom, params)
    a_t = (geom.base_radius_pinion_m * params.torque_pinion_Nm / params.inertia_pinion_kg_m2
           + geom.base_radius_gear_m * params.torque_gear_Nm / params.inertia_gear_kg_m2)
    kin = 0.5 * (params.mass_pinion_kg * (resp.x_p_dot_m_per_s**2 + resp.y_p_dot_m_per_s**2)
                 + params.mass_gear_kg * (resp.x_g_dot_m_per_s**2 + resp.y_g_dot_m_per_s**2)
                 + m_e * resp.u_dot_m_per_s**2)
    pot = 0.5 * params.support_stiffness_N_per_m * (resp.x_p_m**2 + resp.y_p_m**2 + resp.x_g_m**2 + resp.y_g_m**2)
    pot += 0.5 * resp.k_mesh_N_per_m * resp.f_delta_m**2 - m_e * a_t * resp.u_m
    return (kin + pot).to_numpy(), kin.to_numpy()


def off_equilibrium(table, geom, params):
    """Static state with the pinion pushed 2 µm along the LOA: stays in contact."""
    p, _ = pack(geom, params, SolverSettings(), table)
    y0 = static_initial_state(p, float(table["k_mesh_N_per_m"].mean()), params)
    y0[1] += 2e-6
    y0[0] += 1e-6
    return y0


@pytest.mark.extended  # CI's second test step
@pytest.mark.slow
def test_energy_conserved_in_conservative_limit(paper_geometry):
    # a fine table: between nodes the spline of the ramps is not exactly constant
    table = synthetic_table(paper_geometry, constant=True, n_phase=8000)
    solver = SolverSettings(span_mesh_periods=40, rtol=1e-12)
    resp, _ = simulate(table, paper_geometry, CONSERVATIVE, solver, y0=off_equilibrium(table, paper_geometry, CONSERVATIVE))
    e, kin = energy(resp, paper_geometry, CONSERVATIVE)
    assert np.ptp(kin) > 1e-3 * np.max(np.abs(e))  # it really oscillates
    drift = np.max(np.abs(e - e[0]))
    assert drift / np.max(np.abs(e)) <= 1e-8
    assert drift / np.max(kin) <= 1e-7  # also against the oscillation energy alone


def test_energy_not_conserved_with_damping(paper_geometry):
    """The energy check can fail: with mesh damping the energy decays."""
    table = synthetic_table(paper_geometry, constant=True)
    params = replace(CONSERVATIVE, damping_ratio=0.07)
    resp, _ = simulate(table, paper_geometry, params, SolverSettings(span_mesh_periods=40, rtol=1e-11),
                       y0=off_equilibrium(table, paper_geometry, params))
    e, _ = energy(resp, paper_geometry, params)
    assert e[-1] < e[0] - 1e-3 * abs(e[0])


def test_static_balance_explained_by_friction(paper_geometry, smooth_table):
    """Mean mesh force = T_p/r_bp plus the torsional effect of the friction moments.

    The time-mean force is read from the smooth bearing deflections
    (k_b·mean(y_g − y_p)/2 = mean W exactly in steady state); sampled means of W
    itself are biased by its jumps at contact entry/exit.
    """
    params = DynamicsParams()
    resp, meta = simulate(smooth_table, paper_geometry, params,
                          SolverSettings(span_mesh_periods=120, samples_per_mesh_period=512))
    steady = resp[resp.t_s >= resp.t_s.iloc[-1] / 2].iloc[:-1]
    w0 = params.torque_pinion_Nm / paper_geometry.base_radius_pinion_m
    assert w0 == pytest.approx(1773.6, abs=0.1)
    w_mean = params.support_stiffness_N_per_m * (steady.y_g_m - steady.y_p_m).mean() / 2
    m_e = equivalent_torsional_mass_kg(paper_geometry, params)
    friction_term = m_e * (paper_geometry.base_radius_pinion_m / params.inertia_pinion_kg_m2 * steady.M_fric_pinion_Nm
                           - paper_geometry.base_radius_gear_m / params.inertia_gear_kg_m2 * steady.M_fric_gear_Nm)
    assert abs(friction_term.mean()) > 5.0  # friction matters at the 1 % level here
    assert w_mean == pytest.approx(w0 + friction_term.mean(), abs=2.0)
    assert steady.W_N.mean() == pytest.approx(w_mean, rel=5e-3)


@pytest.mark.parametrize("params", [
    DynamicsParams(),  # the paper's point: drive-side contact throughout
    DynamicsParams(speed_pinion_rad_per_s=2400.0, ste_amplitude_m=20e-6),  # impacts, back-flank contact
], ids=["paper", "impacting"])
def test_friction_dissipates(paper_geometry, smooth_table, params):
    resp, _ = simulate(smooth_table, paper_geometry, params, SolverSettings(span_mesh_periods=60))
    g = paper_geometry
    w_p = params.speed_pinion_rad_per_s
    w_g = w_p / g.gear_ratio
    power = resp.M_fric_pinion_Nm * w_p + resp.M_fric_gear_Nm * w_g
    s0 = g.s_start_m + resp.mesh_phase * g.base_pitch_m
    loss = 0.0
    for j, w in enumerate((resp.W_pair0_N, resp.W_pair1_N)):
        s = s0 + j * g.base_pitch_m
        normal = np.maximum(resp.contact_state * w, 0.0)  # compressive force on the flanks in contact
        loss = loss + params.friction_coefficient * normal * np.abs(w_p * s - w_g * (g.loa_length_m - s))
    assert np.all(power <= 1e-9)
    assert power.mean() == pytest.approx(-loss.mean(), rel=1e-9)
    assert power.mean() < 0 and abs(power.mean()) > 1.0  # watts: it dissipates for real
    if params.speed_pinion_rad_per_s > 1000:
        assert (resp.contact_state == -1).mean() > 0.05  # the back flanks were really in contact


def test_natural_frequencies_match_linearised_system(paper_geometry):
    g, params = paper_geometry, replace(CONSERVATIVE, backlash_half_m=0.0)
    k_m = 3.0e8
    table = synthetic_table(g, k_base=k_m, constant=True)
    resp, _ = simulate(table, g, params, SolverSettings(span_mesh_periods=800, rtol=1e-9, initial_state="zero",
                                                        samples_per_mesh_period=64))
    m_e = equivalent_torsional_mass_kg(g, params)
    mass = np.diag([params.mass_pinion_kg, params.mass_gear_kg, m_e])
    v = np.array([1.0, -1.0, 1.0])
    stiff = params.support_stiffness_N_per_m * np.diag([1.0, 1.0, 0.0]) + k_m * np.outer(v, v)
    assert np.allclose(stiff, stiff.T) and np.all(np.linalg.eigvalsh(stiff) >= -1e-6)
    freqs = np.sort(np.sqrt(np.abs(np.linalg.eigvals(np.linalg.solve(mass, stiff))))) / (2 * np.pi)
    signal = resp.y_p_m.to_numpy()[:-1] - resp.y_p_m.mean()
    dt = resp.t_s.iloc[1]
    spec = np.abs(np.fft.rfft(signal))
    f = np.fft.rfftfreq(signal.size, dt)
    peaks = [f[i] for i in range(1, len(spec) - 1) if spec[i] > spec[i - 1] and spec[i] > spec[i + 1] and spec[i] > 0.05 * spec.max()]
    for fn in freqs[freqs > 1.0]:
        assert min(abs(pk - fn) for pk in peaks) < 2.0 * f[1], (fn, peaks)


def test_diverging_run_reports_case(paper_geometry, smooth_table):
    with pytest.raises(DynamicsError, match=r"case 'blowup'.*max_abs_delta_m"):
        simulate(smooth_table, paper_geometry, DynamicsParams(), SolverSettings(span_mesh_periods=4, max_abs_delta_m=1e-6),
                 case="blowup")
    with pytest.raises(DynamicsError, match=r"case 'budget'.*max_steps"):
        simulate(smooth_table, paper_geometry, DynamicsParams(), SolverSettings(span_mesh_periods=4, max_steps=50), case="budget")


def test_output_grid_whole_mesh_periods(paper_geometry, smooth_table):
    solver = SolverSettings(span_mesh_periods=10, samples_per_mesh_period=32)
    resp, meta = simulate(smooth_table, paper_geometry, DynamicsParams(), solver)
    assert len(resp) == 10 * 32 + 1
    assert resp.t_s.iloc[-1] == pytest.approx(10 * meta["mesh_period_s"], rel=1e-14)
    assert np.all(resp.mesh_phase.to_numpy()[::32] == 0.0)
    assert set(resp.n_pairs.unique()) == {1, 2}
    double = np.mean(resp.n_pairs.to_numpy()[:-1] == 2)
    assert double == pytest.approx(paper_geometry.contact_ratio - 1.0, abs=1.5 / 32)


def test_paper_default_span_is_800_mesh_periods(paper_geometry):
    from coatgear.dynamics.simulate import default_span_mesh_periods
    assert default_span_mesh_periods(paper_geometry, DynamicsParams()) == 800


@pytest.mark.parametrize("samples, periods, speed", [(7, 13, 2345.6), (13, 200, 1000.0), (100, 13, 1000.0), (64, 40, 157.08)])
def test_every_output_sample_is_written(paper_geometry, smooth_table, samples, periods, speed):
    """The last sample's time i·dt_out can round past t_end; it must still be written."""
    resp, meta = simulate(smooth_table, paper_geometry, DynamicsParams(speed_pinion_rad_per_s=speed),
                          SolverSettings(span_mesh_periods=periods, samples_per_mesh_period=samples))
    assert len(resp) == periods * samples + 1
    assert np.all(np.abs(resp["y_p_m"].to_numpy()) > 1e-7)  # no unwritten (zero) row
    assert resp[STATE].iloc[-1].to_numpy() == pytest.approx(np.asarray(meta["final_state"]), rel=0, abs=0)


def test_table_of_another_geometry_is_rejected(paper_geometry, smooth_table):
    import dataclasses

    from coatgear.geometry import mesh_geometry
    from coatgear.stiffness.table import StiffnessTableError

    other = mesh_geometry(dataclasses.replace(paper_geometry.spec, tip_diameter_gear_m=112.0e-3))
    with pytest.raises(StiffnessTableError, match="another geometry"):
        simulate(smooth_table, other, DynamicsParams(), SolverSettings(span_mesh_periods=4), case="x")
    skewed = smooth_table.copy()
    skewed.loc[5, "mesh_phase"] += 1e-4
    with pytest.raises(StiffnessTableError, match="row 5.*uniform grid"):
        simulate(skewed, paper_geometry, DynamicsParams(), SolverSettings(span_mesh_periods=4), case="x")


def test_stiffness_follows_the_table_across_its_jumps(paper_geometry):
    """Load sharing makes the built-in pair stiffness jump at the contact switches; the kernel's
    per-zone splines must follow the table between nodes without ringing across those jumps."""
    from coatgear.stiffness.builtin import BuiltinStiffnessSettings, Material, builtin_stiffness_table

    table, _ = builtin_stiffness_table(paper_geometry, Material(210e9, 0.3), None, 60.0, BuiltinStiffnessSettings())
    k0 = table["k_pair0_N_per_m"].to_numpy()
    assert abs(k0[-1] - table["k_pair1_N_per_m"].iloc[0]) > 1e-3 * k0[-1]  # there really is a jump
    resp, _ = simulate(table, paper_geometry, DynamicsParams(),
                       SolverSettings(span_mesh_periods=4, samples_per_mesh_period=4 * len(table)))
    phase = resp["mesh_phase"].to_numpy()[:-1]
    k_out = resp["k_mesh_N_per_m"].to_numpy()[:-1]
    # reference: linear interpolation of the table within each contact zone
    grid, n2 = table["mesh_phase"].to_numpy(), table["n_pairs"].to_numpy() == 2
    ref = np.empty_like(phase)
    for zone in (n2, ~n2):
        inside = (phase >= grid[zone][0]) & (phase <= grid[zone][-1])
        ref[inside] = np.interp(phase[inside], grid[zone], table["k_mesh_N_per_m"].to_numpy()[zone])
    both = np.zeros_like(phase, dtype=bool)
    for zone in (n2, ~n2):
        both |= (phase >= grid[zone][0]) & (phase <= grid[zone][-1])
    assert both.mean() > 0.98
    assert np.max(np.abs(k_out[both] / ref[both] - 1)) < 5e-4


def test_not_a_knot_cells_match_scipy_cubic_spline():
    """The numpy spline of the kernel's stiffness curves is scipy's not-a-knot spline."""
    from scipy.interpolate import CubicSpline

    from coatgear.dynamics.params import not_a_knot_cells

    rng = np.random.default_rng(7)
    for n in (2, 3, 4, 9, 257):
        y = 3e8 + 1e8 * rng.standard_normal(n)
        expected = CubicSpline(np.arange(n, dtype=float), y, bc_type="not-a-knot").c[::-1].T
        got = not_a_knot_cells(y)
        assert got.shape == expected.shape
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12 * np.abs(y).max())
