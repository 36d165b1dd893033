"""Verification of the pseudo-arclength continuation of periodic orbits.

References: the analytic frequency response of the linear system (built in the
test), brute-force sweeps with :func:`coatgear.dynamics.simulate` (the jumps of
an up and a down sweep bracket the folds; past a period doubling the
long-time response is the period-2 orbit), and direct shooting at fixed
parameter values.
"""

import numpy as np
import pandas as pd
import pytest

from coatgear.dynamics import DynamicsParams, SolverSettings, simulate
from coatgear.dynamics import continuation as co
from coatgear.dynamics import orbits as ob
from coatgear.dynamics import params as P
from coatgear.dynamics.params import equivalent_torsional_mass_kg, pack
from coatgear.dynamics.simulate import static_initial_state
from coatgear.stiffness.builtin import BuiltinStiffnessSettings, Coating, Material, builtin_stiffness_table
from conftest import STIFFNESS_V2

Z_P = 16


def speed(f_hz):
    return 2 * np.pi * f_hz / Z_P


@pytest.fixture(scope="module")
def builtin_table(paper_geometry):
    return builtin_stiffness_table(paper_geometry, Material(210e9, 0.3), None, 60.0,
                                   BuiltinStiffnessSettings(**STIFFNESS_V2))[0]


def start(geom, table, f_hz, rtol=1e-9, **kw):
    params = DynamicsParams(speed_pinion_rad_per_s=speed(f_hz), **kw)
    p, curve = pack(geom, params, SolverSettings(rtol=rtol), table)
    y0 = ob.to_kernel(p, static_initial_state(p, float(table["k_mesh_N_per_m"].mean()), params))
    return params, p, curve, y0


def brute_p2p(geom, table, freqs, span=200, transient=120):
    """δ peak-to-peak of a brute-force sweep, each point from the previous final state."""
    out, y0 = [], None
    for f in freqs:
        resp, meta = simulate(table, geom, DynamicsParams(speed_pinion_rad_per_s=speed(f)),
                              SolverSettings(span_mesh_periods=span, samples_per_mesh_period=32), y0=y0)
        y0 = np.asarray(meta["final_state"])
        out.append(np.ptp(resp["delta_m"].to_numpy()[transient * 32:]))
    return np.array(out)


def test_linear_branch_follows_the_frf(paper_geometry, smooth_table):
    """Constant stiffness, no friction, no contact loss: δ's amplitude along the branch is the analytic FRF."""
    g = paper_geometry
    params = DynamicsParams(friction_coefficient=0.0, ste_amplitude_m=2e-6, speed_pinion_rad_per_s=speed(1000.0))
    p, curve0 = pack(g, params, SolverSettings(rtol=1e-10), smooth_table)
    k = 2.5e8
    curve = np.zeros_like(curve0)
    curve[0, :, 0], curve[1, :, 0], curve[2, :, 0] = 0.5 * k, k, 0.5 * k
    y0 = ob.to_kernel(p, static_initial_state(p, k, params))
    par = co.mesh_frequency_parameter(p, curve, bounds_Hz=(1000.0, 3000.0))
    df = co.continue_orbits(par, 1000.0, y0, 1, settings=co.ContinuationSettings(step_max=0.2, locate=False,
                                                                                 branch_switch=False))
    pts = df[df.mu_abs_max.notna()]
    assert len(pts) > 10 and pts.value.max() > 2900.0
    assert (pts.n_events == 0).all()
    m_e = equivalent_torsional_mass_kg(g, params)
    mass = np.diag([params.mass_pinion_kg, params.mass_gear_kg, m_e])
    v = np.array([1.0, -1.0, 1.0])
    c_m = p[P.P_CM]
    stiff = params.support_stiffness_N_per_m * np.diag([1.0, 1.0, 0.0]) + k * np.outer(v, v)
    damp = params.support_damping_N_s_per_m * np.diag([1.0, 1.0, 0.0]) + c_m * np.outer(v, v)
    for f, amp in zip(pts.value, pts.delta_harmonic_amp_m):
        w = 2 * np.pi * f
        q = np.linalg.solve(-w**2 * mass + 1j * w * damp + stiff, v * (k + 1j * w * c_m) * params.ste_amplitude_m)
        assert amp[0] == pytest.approx(abs(v @ q - params.ste_amplitude_m), rel=1e-7), f


def test_folds_bracketed_by_brute_force_jumps(paper_geometry, builtin_table):
    """The resonance near 4 kHz bends over: two folds, an unstable middle branch, and the up/down
    sweeps jump within one sweep step of the folds."""
    g, table = paper_geometry, builtin_table
    _, p, curve, y0 = start(g, table, 3400.0)
    par = co.mesh_frequency_parameter(p, curve, bounds_Hz=(3400.0, 4700.0))
    df = co.continue_orbits(par, 3400.0, y0, 1, settle_periods=40,
                            settings=co.ContinuationSettings(branch_switch=False))
    assert df.status.iloc[-1] == "outside_range"
    folds = sorted(b["value"] for b in df.attrs["bifurcations"] if b["type"] == "fold")
    assert len(folds) == 2
    lo_fold, hi_fold = folds
    # between the folds the branch runs backwards in frequency and is unstable (a multiplier > 1)
    idx = [i for i, r in df.iterrows() if isinstance(r.bifurcation, str) and "fold" in r.bifurcation]
    middle = df.loc[idx[0]:idx[1] - 1]
    assert (middle.tangent_dparam < 0).all()
    assert (middle.mu_abs_max > 1.0).mean() > 0.8
    assert (df.loc[:idx[0] - 2, "stability"] == "stable").all()

    step = 50.0
    freqs = np.arange(3600.0, 4500.0 + 1, step)
    up = brute_p2p(g, table, freqs)
    down = brute_p2p(g, table, freqs[::-1])[::-1]
    hyst = np.abs(up - down) > 0.3 * np.minimum(up, down)
    assert hyst.any()
    f_h = freqs[hyst]
    # the hysteresis band of the sweeps is the fold interval to within one sweep step
    assert abs(f_h.min() - lo_fold) <= step and abs(f_h.max() - hi_fold) <= step


def test_period_doubling_switch_matches_brute_force(paper_geometry, builtin_table):
    g, table = paper_geometry, builtin_table
    _, p, curve, y0 = start(g, table, 5500.0)
    par = co.mesh_frequency_parameter(p, curve, bounds_Hz=(5500.0, 6100.0))
    df = co.continue_orbits(par, 5500.0, y0, 1, settle_periods=200, settings=co.ContinuationSettings())
    pds = [b for b in df.attrs["bifurcations"] if b["type"] == "period_doubling"]
    assert len(pds) == 1 and pds[0]["period"] == 1
    f_pd = pds[0]["value"]
    assert 5600.0 < f_pd < 5800.0
    one = df[(df.period == 1) & df.mu_abs_max.notna()]
    before, after = one[one.value < f_pd - 5], one[one.value > f_pd + 5]
    assert (before.stability == "stable").all() and (after.stability == "unstable").all()
    assert (after.mu_1_re < -1.0).all() and np.allclose(after.mu_1_im, 0.0)  # a real multiplier below −1
    two = df[(df.period == 2) & df.mu_abs_max.notna()]
    assert len(two) > 5 and two.parent_branch.iloc[0] == 0 and (two.stability == "stable").all()

    # brute force 60 Hz past the PD settles onto the period-2 branch's orbit
    f_test = f_pd + 60.0
    params = DynamicsParams(speed_pinion_rad_per_s=speed(f_test))
    resp, meta = simulate(table, g, params, SolverSettings(rtol=1e-10, span_mesh_periods=500,
                                                           samples_per_mesh_period=32))
    pf = ob.with_mesh_frequency(p, f_test)
    near = two.iloc[np.argmin(np.abs(two.value - f_test))]
    orb = ob.find_periodic_orbit(pf, curve, np.array([near[f"y0_{i}"] for i in range(10)]), 2, tol=1e-9)
    assert orb.converged and orb.stability == "stable"
    assert np.max(np.abs(ob.flow(pf, curve, orb.y0, 1, variational=False).y_end - orb.y0) / ob.state_scale(pf)) > 1e-2
    d_last = resp["delta_m"].to_numpy()[-2 * 32 - 1:]
    sol = []
    for y_start in (orb.y0, ob.flow(pf, curve, orb.y0, 1, variational=False).y_end):  # both phase shifts
        r, _ = simulate(table, g, params, SolverSettings(rtol=1e-10, span_mesh_periods=2, samples_per_mesh_period=32),
                        y0=ob.to_physical(pf, y_start))
        sol.append(np.max(np.abs(r["delta_m"].to_numpy() - d_last)) / np.max(np.abs(d_last)))
    assert min(sol) < 1e-6


def test_status_kept_never_a_crash(paper_geometry, builtin_table):
    g, table = paper_geometry, builtin_table
    _, p, curve, y0 = start(g, table, 1000.0)
    par = co.mesh_frequency_parameter(p, curve, bounds_Hz=(1000.0, 1300.0))
    df = co.continue_orbits(par, 1000.0, y0, 1, settle_periods=20)
    assert df.status.iloc[-1] == "outside_range" and (df.status.iloc[:-1] == "converged").all()
    # a corrector that cannot converge with the smallest allowed step ends the branch with its status
    bad = co.ContinuationSettings(max_newton=1, step=0.3, step_min=0.2, step_max=0.3, newton_tol=1e-14)
    df = co.continue_orbits(par, 1000.0, y0, 1, settle_periods=20, settings=bad)
    assert df.status.iloc[-1] == "newton_not_converged"
    # a diverging integration (|δ| bound far too small) is a status, not an exception
    q = p.copy()
    q[P.P_DMAX] = 1e-7
    par_bad = co.mesh_frequency_parameter(q, curve, bounds_Hz=(1000.0, 1300.0))
    df = co.continue_orbits(par_bad, 1000.0, y0, 1)
    assert len(df) == 1 and df.status.iloc[0] == "integration_failed"


def test_torque_branch_equals_direct_shooting(paper_geometry, builtin_table):
    g, table = paper_geometry, builtin_table
    _, p, curve, y0 = start(g, table, 2000.0)
    par = co.torque_parameter(p, curve, 60.0, bounds_Nm=(60.0, 120.0))
    df = co.continue_orbits(par, 60.0, y0, 1, settle_periods=60, settings=co.ContinuationSettings(step_max=0.5))
    pts = df[df.mu_abs_max.notna()]
    assert pts.value.max() > 115.0
    sc = ob.state_scale(p)
    for _, r in pts.iloc[[len(pts) // 2, -1]].iterrows():
        y = np.array([r[f"y0_{i}"] for i in range(10)])
        direct = ob.find_periodic_orbit(ob.with_torque(p, r.value, 60.0), curve, y0, 1, tol=1e-9)
        assert np.max(np.abs(direct.y0 - y) / sc) < 1e-6
    # the mean mesh force follows the torque: W̄ ≈ T_p/r_bp
    w_mean = pts.W_N_mean.to_numpy() / (pts.value.to_numpy() / g.base_radius_pinion_m)
    assert np.all(np.abs(w_mean - 1) < 0.03)


def test_coating_modulus_through_interpolated_tables(paper_geometry):
    g = paper_geometry
    moduli = [105.0, 210.0, 420.0]
    tables = {e: builtin_stiffness_table(g, Material(210e9, 0.3), Coating(55e-6, e * 1e9, 0.3), 60.0,
                                         BuiltinStiffnessSettings())[0] for e in moduli}
    params = DynamicsParams(speed_pinion_rad_per_s=speed(3000.0))
    solver = SolverSettings(rtol=1e-9)
    par = co.coating_modulus_parameter(g, params, solver, moduli, lambda e: tables[e])
    p0, c0 = par.system(105.0)
    y0 = ob.to_kernel(p0, static_initial_state(p0, float(tables[105.0]["k_mesh_N_per_m"].mean()), params))
    df = co.continue_orbits(par, 105.0, y0, 1, settle_periods=60, settings=co.ContinuationSettings(step_max=0.3))
    pts = df[df.mu_abs_max.notna()]
    assert df.status.iloc[-1] == "outside_range" and pts.value.max() > 400.0
    # at the node E = 210 GPa the interpolated system is the packed table itself
    p210, c210 = pack(g, params, solver, tables[210.0])
    pi, ci = par.system(210.0)
    assert np.allclose(pi, p210, rtol=1e-12, atol=0) and np.allclose(ci, c210, rtol=1e-12, atol=0)
    near = pts.iloc[np.argmin(np.abs(pts.value - 210.0))]
    direct = ob.find_periodic_orbit(p210, c210, np.array([near[f"y0_{i}"] for i in range(10)]), 1, tol=1e-9)
    assert direct.converged
    # a stiffer coating stiffens the mesh: δ's mean falls monotonically along the branch
    assert np.all(np.diff(pts.sort_values("value").delta_m_mean.to_numpy()) < 0)


def test_grazing_located_where_contact_loss_begins(paper_geometry, builtin_table):
    """Grazing (di Bernardo et al. 2008): min δ − b crosses zero at the located frequency.

    Below it the teeth stay in contact (no events), above it they separate
    briefly (two events); the gap at δ's minimum is linear in f through zero.
    """
    g, table = paper_geometry, builtin_table
    _, p, curve, y0 = start(g, table, 3500.0)
    par = co.mesh_frequency_parameter(p, curve, bounds_Hz=(3500.0, 3900.0))
    df = co.continue_orbits(par, 3500.0, y0, 1, settle_periods=60)
    graz = [b["value"] for b in df.attrs["bifurcations"] if b["type"] == "grazing"]
    assert len(graz) == 1
    f_g = graz[0]
    pts = df[df.mu_abs_max.notna()]
    gaps = []
    for off in (-2.0, 2.0):
        pf = ob.with_mesh_frequency(p, f_g + off)
        near = pts.iloc[np.argmin(np.abs(pts.value - (f_g + off)))]
        orb = ob.find_periodic_orbit(pf, curve, np.array([near[f"y0_{i}"] for i in range(10)]), 1)
        met = ob.orbit_metrics(pf, curve, orb.y0, 1)
        gaps.append(met["delta_m_min"] - pf[P.P_B])
        assert orb.n_events == (0 if off < 0 else 2)
    assert gaps[0] > 0 > gaps[1]
    # linear through zero: the located point is within 1 % of the interval's zero crossing
    f_zero = f_g - 2.0 + 4.0 * gaps[0] / (gaps[0] - gaps[1])
    assert abs(f_zero - f_g) < 0.04
    # brute force agrees on the side: in contact throughout 20 Hz below, separating 20 Hz above
    for off, apart in ((-20.0, False), (20.0, True)):
        resp, _ = simulate(table, g, DynamicsParams(speed_pinion_rad_per_s=speed(f_g + off)),
                           SolverSettings(span_mesh_periods=300, samples_per_mesh_period=256))
        assert ((resp["contact_state"].to_numpy()[-256:] == 0).any()) == apart


def test_turning_back_and_parquet_round_trip(paper_geometry, builtin_table, tmp_path):
    """A branch that keeps folding within a narrow window ends as 'turning_back'; the table
    (statuses, lists, bifurcation labels) survives a Parquet round trip."""
    g, table = paper_geometry, builtin_table
    _, p, curve, y0 = start(g, table, 3400.0)
    par = co.mesh_frequency_parameter(p, curve, bounds_Hz=(3400.0, 4700.0))
    st = co.ContinuationSettings(branch_switch=False, max_folds=1, fold_window=1.0)
    df = co.continue_orbits(par, 3400.0, y0, 1, settle_periods=40, settings=st)
    assert df.status.iloc[-1] == "turning_back"
    assert sum(b["type"] == "fold" for b in df.attrs["bifurcations"]) == 2
    path = tmp_path / "branch.parquet"
    df.to_parquet(path)
    back = pd.read_parquet(path)
    assert list(back.status) == list(df.status)
    assert list(back.bifurcation) == list(df.bifurcation)
    assert np.allclose(np.stack(back.delta_harmonic_amp_m.to_numpy()), np.stack(df.delta_harmonic_amp_m.to_numpy()))


def test_continue_case_writes_a_pipeline_table(paper_geometry, builtin_table, tmp_path):
    """The pipeline entry point: a downward mesh-frequency run, written and read with coatgear.io."""
    from coatgear import io

    df, meta = co.continue_case(builtin_table, paper_geometry, DynamicsParams(), SolverSettings(rtol=1e-9),
                                "mesh_frequency_Hz", 3000.0, 2500.0, settle_periods=60)
    assert df.status.iloc[-1] == "outside_range" and df.value.iloc[-2] >= 2500.0
    assert (df.value.diff().iloc[1:-1] < 0).all()  # downward
    assert meta["converged_points"] == int(df.mu_abs_max.notna().sum())
    path = io.write_table(df, tmp_path / "branch.parquet", meta)
    back, meta_back = io.read_table(path)
    assert len(back) == len(df) and meta_back["parameter"] == "mesh_frequency_Hz"
    # the physical phase-0 state restarts the brute-force integrator on the orbit
    r = df.iloc[len(df) // 2]
    params = DynamicsParams(speed_pinion_rad_per_s=speed(r.value))
    y_phys = r[[f"phase0_{n}" for n in P.STATE_NAMES]].to_numpy(dtype=float)
    _, m = simulate(builtin_table, paper_geometry, params, SolverSettings(rtol=1e-10, span_mesh_periods=1), y0=y_phys)
    pf = ob.with_mesh_frequency(pack(paper_geometry, params, SolverSettings(rtol=1e-9), builtin_table)[0], r.value)
    assert np.max(np.abs((np.asarray(m["final_state"]) - y_phys) / ob.state_scale(pf))) < 1e-5


def test_neimark_sacker_where_the_mesh_mode_loses_its_damping(paper_geometry, smooth_table):
    """Linear case (constant stiffness, μ = 0, teeth in contact): continuing in the mesh damping c_m
    down through negative values, the complex pair of the mesh mode leaves the unit circle where the
    mode's eigenvalue (from M, C, K built here) crosses the imaginary axis."""
    g = paper_geometry
    params = DynamicsParams(friction_coefficient=0.0, ste_amplitude_m=1e-6, speed_pinion_rad_per_s=speed(2000.0))
    p, curve0 = pack(g, params, SolverSettings(rtol=1e-10), smooth_table)
    k = 2.5e8
    curve = np.zeros_like(curve0)
    curve[0, :, 0], curve[1, :, 0], curve[2, :, 0] = 0.5 * k, k, 0.5 * k
    c_hi, c_lo = 2000.0, -4000.0
    systems = []
    for c in (c_lo, c_hi):
        q = p.copy()
        q[P.P_CM] = c
        systems.append((q, curve))
    par = co.interpolated_parameter("mesh_damping_N_s_per_m", np.array([c_lo, c_hi]), systems, 1000.0)
    p_start, _ = par.system(c_hi)
    y0 = ob.to_kernel(p_start, static_initial_state(p_start, k, params))
    df = co.continue_orbits(par, c_hi, y0, 1, direction=-1, settle_periods=20,
                            settings=co.ContinuationSettings(step_max=0.3, branch_switch=False))
    ns = [b["value"] for b in df.attrs["bifurcations"] if b["type"] == "neimark_sacker"]
    assert len(ns) == 1 and (df.n_events.fillna(0) == 0).all()

    m_e = equivalent_torsional_mass_kg(g, params)
    v = np.array([1.0, -1.0, 1.0])
    kb, cb = params.support_stiffness_N_per_m, params.support_damping_N_s_per_m

    def max_growth(c_m):
        mass = np.diag([params.mass_pinion_kg, params.mass_gear_kg, m_e])
        stiff = kb * np.diag([1.0, 1.0, 0.0]) + k * np.outer(v, v)
        damp = cb * np.diag([1.0, 1.0, 0.0]) + c_m * np.outer(v, v)
        a = np.block([[np.zeros((3, 3)), np.eye(3)],
                      [-np.linalg.solve(mass, stiff), -np.linalg.solve(mass, damp)]])
        lam = np.linalg.eigvals(a)
        return np.max(lam[np.abs(lam.imag) > 1.0].real)

    from scipy.optimize import brentq
    c_star = brentq(max_growth, c_lo, c_hi, xtol=1e-9)
    assert c_lo < c_star < 0.0
    assert ns[0] == pytest.approx(c_star, abs=1e-6 * (c_hi - c_lo))
    pts = df[df.mu_abs_max.notna()]
    assert (pts[pts.value > c_star + 1].stability == "stable").all()
    assert (pts[pts.value < c_star - 1].stability == "unstable").all()
    unstable = pts[pts.value < c_star - 1].iloc[0]
    assert abs(unstable.mu_1_im) > 1e-3  # a complex pair, not a real multiplier


def test_a_corner_is_passed_where_its_geometry_allows_and_a_jump_is_not():
    """At a corner of angle θ the corrector lands h·tan θ from the predictor (far leg, in the
    hyperplane normal to the old tangent): accepted below corner_step, not above it; a move
    beyond that geometry, or a near-reversal, is refused at any step."""
    st = co.ContinuationSettings()
    theta = np.arccos(0.24)  # the 76° corner of the 420 GPa period-2 branch at 6.12 kHz
    for h in (st.corner_step, 1e-4, st.step_min):
        assert co._corrector_accepted(0.97 * np.tan(theta) * h, np.cos(theta), h, st)
        assert not co._corrector_accepted((st.max_corrector_distance + np.tan(theta)) * h * 1.05, np.cos(theta), h,
                                          st)
        assert not co._corrector_accepted(0.1 * h, 0.05, h, st)  # 87°: not a corner the branch can have
    h = 10 * st.corner_step
    assert not co._corrector_accepted(0.97 * np.tan(theta) * h, np.cos(theta), h, st)
    assert co._corrector_accepted(0.4 * h, 0.9, h, st) and not co._corrector_accepted(0.6 * h, 0.9, h, st)
