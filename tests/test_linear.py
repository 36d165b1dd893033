"""Damped modes and the linear FRF of dynamics.linear, against independent computations."""

from dataclasses import replace

import numpy as np
import pytest
from scipy import signal

from coatgear.analysis import amplitude_spectrum, trim_transient
from coatgear.dynamics import DynamicsParams, SolverSettings, simulate
from coatgear.dynamics.linear import (damped_modes, damping_matrix, dte_frf, frf_peak, linear_matrices,
                                      natural_frequencies_Hz, state_matrix)
from coatgear.dynamics.params import equivalent_torsional_mass_kg, mesh_damping_N_s_per_m

from conftest import synthetic_table

K_MESH = 2.92e8  # about the uncoated pair's mean (N/m)


def all_eigenvalues(modes):
    lam = []
    for m in modes:
        lam.append(m.eigenvalue_per_s)
        if m.oscillatory:
            lam.append(m.eigenvalue_per_s.conjugate())
    return np.array(lam)


def test_damped_eigenvalues_satisfy_the_quadratic_eigenproblem(paper_geometry):
    params = DynamicsParams()
    modes = damped_modes(paper_geometry, params, K_MESH)
    lam = all_eigenvalues(modes)
    assert lam.size == 6
    mass, stiff = linear_matrices(paper_geometry, params, K_MESH)
    damp = damping_matrix(paper_geometry, params, K_MESH)
    for value in lam:  # λ²M + λC + K is singular at every eigenvalue
        mat = value**2 * mass + value * damp + stiff
        sv = np.linalg.svd(mat, compute_uv=False)
        assert sv[-1] <= 1e-10 * sv[0]
    # Vieta on det(λ²M + λC + K) = det M Π(λ − λ_i): Σλ_i = −tr(M⁻¹C), Πλ_i = det K / det M
    m_inv = np.linalg.inv(mass)
    assert lam.sum().real == pytest.approx(-np.trace(m_inv @ damp), rel=1e-10)
    assert np.prod(lam).real == pytest.approx(np.linalg.det(stiff) / np.linalg.det(mass), rel=1e-8)
    # the paper's heavily over-damped supports leave one oscillatory mode, the mesh mode
    osc = [m for m in modes if m.oscillatory]
    assert len(osc) == 1
    assert osc[0].frequency_Hz == pytest.approx(6.0e3, rel=0.02)
    assert osc[0].damping_ratio == pytest.approx(0.14, abs=0.01)
    assert max(natural_frequencies_Hz(paper_geometry, params, K_MESH)) == pytest.approx(7.46e3, rel=0.01)


def test_rigid_supports_leave_the_single_dof_mesh_oscillator(paper_geometry):
    """k_b → ∞, c_b = 0: m_e ü + c_m u̇ + k_m u = 0, so ω_n = √(k_m/m_e), ζ = c_m / (2√(k_m m_e))."""
    params = replace(DynamicsParams(), support_stiffness_N_per_m=1e16, support_damping_N_s_per_m=0.0)
    m_e = equivalent_torsional_mass_kg(paper_geometry, params)
    c_m = mesh_damping_N_s_per_m(K_MESH, paper_geometry, params)
    mesh = min(damped_modes(paper_geometry, params, K_MESH), key=lambda m: m.natural_frequency_Hz)
    assert mesh.natural_frequency_Hz == pytest.approx(np.sqrt(K_MESH / m_e) / (2 * np.pi), rel=1e-6)
    zeta = c_m / (2 * np.sqrt(K_MESH * m_e))
    assert mesh.damping_ratio == pytest.approx(zeta, rel=1e-6)
    assert mesh.frequency_Hz == pytest.approx(mesh.natural_frequency_Hz * np.sqrt(1 - zeta**2), rel=1e-9)


def test_undamped_limit_matches_the_undamped_frequencies(paper_geometry):
    params = replace(DynamicsParams(), support_damping_N_s_per_m=0.0, damping_ratio=0.0)
    modes = damped_modes(paper_geometry, params, K_MESH)
    osc = sorted(m.frequency_Hz for m in modes if m.oscillatory)
    assert osc == pytest.approx(sorted(natural_frequencies_Hz(paper_geometry, params, K_MESH)), rel=1e-9)
    assert all(abs(m.damping_ratio) < 1e-9 for m in modes if m.oscillatory)


def test_frf_matches_scipy_state_space(paper_geometry):
    """δ̂/ê from a state-space model built independently (scipy.signal) vs the direct complex solve."""
    params = DynamicsParams()
    mass, stiff = linear_matrices(paper_geometry, params, K_MESH)
    c_m = mesh_damping_N_s_per_m(K_MESH, paper_geometry, params)
    damp = damping_matrix(paper_geometry, params, K_MESH)
    v = np.array([1.0, -1.0, 1.0])
    m_inv = np.linalg.inv(mass)
    # M q̈ + C q̇ + K q = v(k_m e + c_m ė); with p = q̇ − M⁻¹v c_m e the input derivative drops out
    a = state_matrix(paper_geometry, params, K_MESH)
    b = np.r_[m_inv @ v * c_m, m_inv @ (v * K_MESH - damp @ m_inv @ v * c_m)][:, None]
    c = np.r_[v, np.zeros(3)][None, :]
    sys = signal.StateSpace(a, b, c, np.array([[-1.0]]))
    f = np.geomspace(100.0, 30e3, 60)
    _, h_ss = signal.freqresp(sys, 2 * np.pi * f)
    h = dte_frf(paper_geometry, params, K_MESH, f)
    assert np.allclose(h, h_ss, rtol=1e-7, atol=0)
    f_peak, mag = frf_peak(paper_geometry, params, K_MESH)
    fine = np.linspace(f_peak - 50, f_peak + 50, 2001)
    _, h_fine = signal.freqresp(sys, 2 * np.pi * fine)
    assert abs(fine[np.argmax(np.abs(h_fine))] - f_peak) <= 0.1
    assert mag == pytest.approx(np.abs(h_fine).max(), rel=1e-6)
    assert f_peak == pytest.approx(6.2e3, rel=0.02)
    assert c_m == pytest.approx(1544.8, rel=2e-3)  # Eq. (6) at this k_m (docs/model.md)


def test_frf_predicts_the_simulated_linear_response(paper_geometry):
    """Constant mesh stiffness, no backlash, no friction, teeth in contact: the kernel's steady δ
    at the mesh frequency must have the amplitude |δ̂/ê|·e_a of the linear FRF."""
    table = synthetic_table(paper_geometry, k_base=K_MESH, constant=True, n_phase=2000)
    f_mesh = 3000.0
    params = replace(DynamicsParams(), backlash_half_m=0.0, friction_coefficient=0.0, ste_amplitude_m=1e-6,
                     speed_pinion_rad_per_s=2 * np.pi * f_mesh / paper_geometry.spec.z_pinion)
    resp, meta = simulate(table, paper_geometry, params,
                          SolverSettings(span_mesh_periods=300, samples_per_mesh_period=32, rtol=1e-9))
    steady = trim_transient(resp, 32, 200)
    assert (steady["contact_state"] == 1).all()
    spec = amplitude_spectrum(steady["delta_m"].to_numpy(), steady["t_s"].iloc[1] - steady["t_s"].iloc[0], f_mesh)
    amp = spec.loc[np.isclose(spec["mesh_order"], 1.0), "amplitude"].iloc[0]
    k_mean = float(table["k_mesh_N_per_m"].mean())
    expected = abs(dte_frf(paper_geometry, params, k_mean, [f_mesh])[0]) * params.ste_amplitude_m
    assert amp == pytest.approx(expected, rel=1e-6)  # measured 2e-9
