"""Verification of periodic-orbit shooting and Floquet multipliers on the gear kernel.

Every reference here is independent of the code under test: analytic frequency
response and eigenvalues of the linear system built from M, C, K in the test,
the Mathieu tongue from perturbation theory, finite differences of the plain
flow (events re-located in every run), and the brute-force integrator.
"""


import numpy as np
import pytest
from scipy.interpolate import CubicSpline
from scipy.linalg import expm
from scipy.optimize import brentq

from checks import mesh_period_column_error, monodromy_errors

from coatgear.dynamics import DynamicsParams, SolverSettings, simulate
from coatgear.dynamics import orbits as ob
from coatgear.dynamics import params as P
from coatgear.dynamics.params import equivalent_torsional_mass_kg, pack
from coatgear.dynamics.simulate import static_initial_state


def _constant_curve(p, n_cells, k0_double, k_single, k1_leaving):
    """Stiffness zones with constant values (pair 0 double / single, pair 1 leaving)."""
    curve = np.zeros((3, n_cells, 4))
    curve[0, :, 0], curve[1, :, 0], curve[2, :, 0] = k0_double, k_single, k1_leaving
    return curve


@pytest.fixture(scope="module")
def linear_case(paper_geometry, smooth_table):
    """Constant mesh stiffness k (split k/2 + k/2 in double contact), μ = 0, STE forcing.

    The backlash stays in the model (b = 10 µm) but at 1.5 kHz the teeth never
    separate, so the orbit is that of the linear system.
    """
    params = DynamicsParams(friction_coefficient=0.0, speed_pinion_rad_per_s=2 * np.pi * 1500.0 / 16)
    p, curve0 = pack(paper_geometry, params, SolverSettings(rtol=1e-11), smooth_table)
    k = 2.5e8
    curve = _constant_curve(p, curve0.shape[1], 0.5 * k, k, 0.5 * k)
    return params, p, curve, k


def test_linear_forced_orbit_matches_frf_and_exponentials(paper_geometry, linear_case):
    params, p, curve, k = linear_case
    g = paper_geometry
    y_guess = ob.to_kernel(p, static_initial_state(p, k, params))
    orb = ob.find_periodic_orbit(p, curve, y_guess, 1, tol=1e-10)
    assert orb.converged and orb.n_events == 0

    # analytic steady state of M q̈ + C q̇ + K q = F0 + v (k (e + b) + c ė), q = (y_p, y_g, u)
    m_e = equivalent_torsional_mass_kg(g, params)
    mass = np.diag([params.mass_pinion_kg, params.mass_gear_kg, m_e])
    v = np.array([1.0, -1.0, 1.0])
    c_m = p[P.P_CM]
    kb, cb = params.support_stiffness_N_per_m, params.support_damping_N_s_per_m
    stiff = kb * np.diag([1.0, 1.0, 0.0]) + k * np.outer(v, v)
    damp = cb * np.diag([1.0, 1.0, 0.0]) + c_m * np.outer(v, v)
    w = 2 * np.pi * 1500.0
    ea = params.ste_amplitude_m
    q_amp = np.linalg.solve(-w**2 * mass + 1j * w * damp + stiff, v * (k + 1j * w * c_m) * ea)
    delta_amp = abs(v @ q_amp - ea)  # δ = v·q − e, e = e_a sin ωt
    f0 = np.array([0.0, 0.0, m_e * p[P.P_AT]]) + v * k * params.backlash_half_m
    delta_mean = v @ np.linalg.solve(stiff, f0)

    met = ob.orbit_metrics(p, curve, orb.y0, 1)
    assert met["delta_m_mean"] == pytest.approx(delta_mean, rel=1e-8)
    assert met["delta_harmonic_amp_m"][0] == pytest.approx(delta_amp, rel=1e-8)
    assert met["delta_harmonic_amp_m"][1] < 1e-8 * delta_amp  # no second harmonic: it is linear
    assert met["delta_m_max"] - met["delta_m_min"] == pytest.approx(2 * delta_amp, rel=1e-8)

    # multipliers: exp(λT) of the first-order system, OLOA coordinates included
    a = np.zeros((10, 10))
    a[:5, 5:] = np.eye(5)
    m5 = np.diag([params.mass_pinion_kg, params.mass_pinion_kg, params.mass_gear_kg, params.mass_gear_kg, m_e])
    idx = [1, 3, 4]  # y_p, y_g, u within (x_p, y_p, x_g, y_g, u)
    k5 = kb * np.diag([1.0, 1.0, 1.0, 1.0, 0.0])
    c5 = cb * np.diag([1.0, 1.0, 1.0, 1.0, 0.0])
    k5[np.ix_(idx, idx)] += k * np.outer(v, v)
    c5[np.ix_(idx, idx)] += c_m * np.outer(v, v)
    a[5:, :5] = -np.linalg.solve(m5, k5)
    a[5:, 5:] = -np.linalg.solve(m5, c5)
    mu_exact = np.exp(np.linalg.eigvals(a) / 1500.0)
    mu = orb.multipliers
    for m in mu_exact:
        assert np.min(np.abs(mu - m)) < 1e-8, (m, mu)
    # and the whole monodromy against the matrix exponential (in scaled units: entries mix m and m/s)
    sc = ob.state_scale(p)
    diff = (orb.monodromy - expm(a / 1500.0)) * sc[None, :] / sc[:, None]
    assert np.max(np.abs(diff)) < 1e-8


def _mathieu_system(paper_geometry, smooth_table, delta_m, eps, n_cells=720):
    """The gear kernel reduced to Hill's equation v'' + (δ_M + ε cos t') v = 0 in t' = 2π t/T.

    Masses of the bearing coordinates set to infinity (1/m = 0: y, x frozen),
    no damping, friction, STE, backlash (b = 0) or torque; the mesh stiffness
    k(φ) = ω_e² (δ_M + ε cos 2πφ)/C_T with C_T = r_bp²/I_p + r_bg²/I_g, laid on
    the kernel's per-zone cubic cells (pair 0 carries all of it, pair 1 none).
    """
    params = DynamicsParams(friction_coefficient=0.0, damping_ratio=0.0, support_damping_N_s_per_m=0.0,
                            ste_amplitude_m=0.0, backlash_half_m=0.0)
    p, _ = pack(paper_geometry, params, SolverSettings(rtol=1e-11), smooth_table)
    p[P.P_INV_MP] = p[P.P_INV_MG] = 0.0
    p[P.P_AT] = 0.0
    ds = p[P.P_PB] / n_cells
    p[P.P_INV_DS] = 1.0 / ds
    p[P.P_ZORIGIN:P.P_ZORIGIN + 3] = [p[P.P_SSTART], p[P.P_SSTART], p[P.P_SSTART] + p[P.P_PB]]
    p[P.P_ZCELLS:P.P_ZCELLS + 3] = n_cells
    phi = np.arange(n_cells + 1) / n_cells
    k_nodes = p[P.P_WE] ** 2 * (delta_m + eps * np.cos(2 * np.pi * phi)) / p[P.P_CT]
    c = CubicSpline(np.arange(n_cells + 1.0), k_nodes, bc_type="periodic").c[::-1].T
    curve = np.zeros((3, n_cells, 4))
    curve[0], curve[1] = c, c
    return p, curve


def _mathieu_trace(paper_geometry, smooth_table, delta_m, eps):
    p, curve = _mathieu_system(paper_geometry, smooth_table, delta_m, eps)
    y0 = np.zeros(10)
    y0[4] = 1e-6
    fl = ob.flow(p, curve, y0, 1)
    block = fl.monodromy[np.ix_([4, 9], [4, 9])]  # y, x rows are frozen: block triangular
    assert abs(np.linalg.det(block) - 1.0) < 1e-8  # Liouville: conservative
    return np.trace(block)


@pytest.mark.parametrize("eps", [0.04, 0.08])
def test_mathieu_first_tongue(paper_geometry, smooth_table, eps):
    """Boundaries of the principal (period-doubling) tongue: δ = 1/4 ± ε/2 − ε²/8 + O(ε³)."""
    lo = brentq(lambda d: _mathieu_trace(paper_geometry, smooth_table, d, eps) + 2.0, 0.25 - eps, 0.25 - 0.1 * eps,
                xtol=1e-10)
    hi = brentq(lambda d: _mathieu_trace(paper_geometry, smooth_table, d, eps) + 2.0, 0.25 + 0.1 * eps, 0.25 + eps,
                xtol=1e-10)
    assert _mathieu_trace(paper_geometry, smooth_table, 0.25, eps) < -2.0  # inside: unstable, μ < −1
    assert lo == pytest.approx(0.25 - eps / 2, abs=0.2 * eps**2)
    assert hi == pytest.approx(0.25 + eps / 2, abs=0.2 * eps**2)
    # the O(ε²) term is the classical −ε²/8 on both sides
    assert lo - (0.25 - eps / 2) == pytest.approx(-eps**2 / 8, abs=0.02 * eps**2)
    assert hi - (0.25 + eps / 2) == pytest.approx(-eps**2 / 8, abs=0.02 * eps**2)


@pytest.fixture(scope="module")
def impacting(paper_geometry, smooth_table):
    params = DynamicsParams(speed_pinion_rad_per_s=2 * np.pi * 4500.0 / 16)
    p, curve = pack(paper_geometry, params, SolverSettings(rtol=1e-12), smooth_table)
    y = ob.settle(p, curve, ob.to_kernel(p, static_initial_state(p, float(smooth_table.k_mesh_N_per_m.mean()),
                                                                  params)), 60)
    orb = ob.find_periodic_orbit(p, curve, y, 1, tol=1e-10)
    assert orb.converged
    return params, p, curve, orb


def test_saltation_matches_finite_differences(impacting):
    """Monodromy with saltation at the contact-loss/re-contact events against central differences."""
    _, p, curve, orb = impacting
    assert orb.n_events >= 4  # drive → apart → back → apart → drive
    met = ob.orbit_metrics(p, curve, orb.y0, 1)
    assert met["frac_teeth_apart"] > 0.1 and met["frac_back_contact"] > 0.1
    with_saltation, without = monodromy_errors(ob, p, curve, orb.y0)
    assert with_saltation < 1e-6
    assert without > 1e-2  # the check can fail: without the saltation matrices Φ is wrong by O(1)


def test_stable_orbit_agrees_with_brute_force(paper_geometry, smooth_table, impacting):
    """The shooting orbit at 4.5 kHz (impacting, stable) against a 400-period brute-force run."""
    params, p, curve, orb = impacting
    assert orb.stability == "stable"
    n_spp = 64
    resp, meta = simulate(smooth_table, paper_geometry, params,
                          SolverSettings(rtol=1e-10, span_mesh_periods=400, samples_per_mesh_period=n_spp))
    last = resp["delta_m"].to_numpy()[-n_spp - 1:]
    one, _ = simulate(smooth_table, paper_geometry, params,
                      SolverSettings(rtol=1e-10, span_mesh_periods=1, samples_per_mesh_period=n_spp),
                      y0=orb.physical_state(p))
    rel = np.max(np.abs(one["delta_m"].to_numpy() - last)) / np.max(np.abs(last))
    assert rel < 1e-6
    final = np.asarray(meta["final_state"])
    sc = ob.state_scale(p)
    assert np.max(np.abs(ob.to_kernel(p, final) - orb.y0) / sc) < 1e-4


def test_parameter_column_matches_finite_differences(impacting):
    """∂y(τ=1)/∂T_m at fixed τ from the sensitivity column against central differences in T_m."""
    _, p, curve, orb = impacting
    assert mesh_period_column_error(ob, P, p, curve, orb.y0) < 1e-5


def test_orbit_metrics_against_dense_sampling(impacting, paper_geometry, smooth_table):
    """Extrema and means from the continuous extension against a densely sampled brute-force period."""
    params, p, curve, orb = impacting
    met = ob.orbit_metrics(p, curve, orb.y0, 1)
    one, _ = simulate(smooth_table, paper_geometry, params,
                      SolverSettings(rtol=1e-12, span_mesh_periods=1, samples_per_mesh_period=20000),
                      y0=orb.physical_state(p))
    d = one["delta_m"].to_numpy()
    assert met["delta_m_max"] == pytest.approx(d.max(), rel=1e-7)
    assert met["delta_m_min"] == pytest.approx(d.min(), rel=1e-7)
    assert met["delta_m_max"] >= d.max() and met["delta_m_min"] <= d.min()  # located, not sampled
    assert met["delta_m_mean"] == pytest.approx(d[:-1].mean(), rel=1e-6)
    fd = one["f_delta_m"].to_numpy()
    assert met["f_delta_m_max"] == pytest.approx(fd.max(), rel=1e-7)
    assert met["f_delta_m_min"] == pytest.approx(fd.min(), rel=1e-7)
    assert met["f_delta_m_mean"] == pytest.approx(fd[:-1].mean(), rel=1e-5)
    w = one["W_N"].to_numpy()
    assert met["W_N_max"] == pytest.approx(w.max(), rel=1e-4)
    assert met["y_p_m_mean"] == pytest.approx(one["y_p_m"].to_numpy()[:-1].mean(), rel=1e-6)


def test_no_free_rotation_multiplier(impacting):
    """The relative torsional coordinate has no neutral mode: no multiplier at +1."""
    _, _, _, orb = impacting
    assert np.min(np.abs(orb.multipliers - 1.0)) > 0.05
