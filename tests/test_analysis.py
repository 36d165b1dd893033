"""Tests of coatgear.analysis: trimming, settle check, Poincaré, spectra, periodicity,
metrics and the product writer.  Every expected value is computed independently of the
code under test (closed forms, literature regimes of the Duffing oscillator)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy.integrate import ode

from coatgear import io
from coatgear.analysis import (RESPONSE_UNITS, amplitude_spectrum, analyse_response,
                               check_settled, classify_periodicity, harmonic_peaks,
                               periodicity_report, phase_portrait, poincare, trim_transient)
from coatgear.stages.analysis import write_analysis

SPP = 64
F_MESH = 1250.0  # Hz
T_MESH = 1.0 / F_MESH
DT = T_MESH / SPP
INT8_COLUMNS = ("n_pairs", "contact_state")


def make_response(n_periods: int, spp: int = SPP, dt: float = DT, extra_sample=False,
                  **columns) -> pd.DataFrame:
    """Response frame with every dynamics column; unspecified columns are zero.

    ``columns`` maps column name -> callable(t) or array.
    """
    n = n_periods * spp + (1 if extra_sample else 0)
    t = np.arange(n) * dt
    data = {}
    for name in RESPONSE_UNITS:
        if name == "t_s":
            data[name] = t
            continue
        v = columns.get(name, 0.0)
        v = v(t) if callable(v) else v
        v = np.broadcast_to(np.asarray(v, dtype=float), t.shape).copy()
        data[name] = v.astype(np.int8) if name in INT8_COLUMNS else v
    return pd.DataFrame(data)


def tone_response(n_periods, components, base="delta", **kw):
    """Displacement Σ A cos(2π order f_mesh t + φ) on one coordinate, with its velocity."""
    def disp(t):
        return sum(a * np.cos(2 * np.pi * o * F_MESH * t + p) for o, a, p in components)

    def vel(t):
        return sum(-a * 2 * np.pi * o * F_MESH * np.sin(2 * np.pi * o * F_MESH * t + p)
                   for o, a, p in components)
    return make_response(n_periods, **{f"{base}_m": disp, f"{base}_dot_m_per_s": vel}, **kw)


# ---------------------------------------------------------------- trimming / Poincaré
def test_trim_keeps_whole_periods_from_a_boundary():
    resp = make_response(10, extra_sample=True, delta_m=lambda t: t)
    steady = trim_transient(resp, SPP, 3)
    assert len(steady) == 7 * SPP
    assert steady["t_s"].iloc[0] == pytest.approx(3 * T_MESH, rel=1e-12)
    assert steady["t_s"].iloc[-1] == pytest.approx(10 * T_MESH - DT, rel=1e-12)
    assert list(steady.index) == list(range(7 * SPP))
    # fraction: drop ceil(0.55 * 10) = 6 periods, keep 4
    assert len(trim_transient(resp, SPP, transient_fraction=0.55)) == 4 * SPP
    assert len(trim_transient(resp, SPP, transient_fraction=0.5)) == 5 * SPP


def test_trim_rejects_bad_requests():
    resp = make_response(4)
    with pytest.raises(ValueError):
        trim_transient(resp, SPP, 4)
    with pytest.raises(ValueError):
        trim_transient(resp, SPP, 1, transient_fraction=0.5)
    shifted = resp.iloc[SPP // 2:].reset_index(drop=True)  # starts mid-period
    with pytest.raises(ValueError):
        trim_transient(shifted, SPP, 1)


def test_poincare_samples_exactly_at_whole_periods():
    resp = tone_response(20, [(1, 1e-6, 0.3), (2.5, 2e-7, 1.0)])
    steady = trim_transient(resp, SPP, 5)
    sec = poincare(steady, SPP)
    assert len(sec) == 15
    assert sec["n"].tolist() == list(range(5, 20))
    k = sec["t_s"].to_numpy() / T_MESH
    np.testing.assert_allclose(k, np.round(k), rtol=0, atol=1e-9)
    np.testing.assert_array_equal(np.round(k).astype(int), sec["n"].to_numpy())
    # values are the rows at those times: displacement = closed form at t = nT
    t = sec["n"].to_numpy() * T_MESH
    expect = 1e-6 * np.cos(2 * np.pi * t * F_MESH + 0.3) + 2e-7 * np.cos(2 * np.pi * 2.5 * F_MESH * t + 1.0)
    np.testing.assert_allclose(sec["delta_m"], expect, rtol=0, atol=1e-18)
    assert {"x_p_m", "x_p_dot_m_per_s", "u_m", "u_dot_m_per_s"} <= set(sec.columns)


def test_phase_portrait_is_tidy_and_decimated():
    steady = trim_transient(tone_response(10, [(1, 1e-6, 0)]), SPP, 2)
    pp = phase_portrait(steady, max_points=100)
    assert list(pp.columns) == ["coordinate", "t_s", "displacement_m", "velocity_m_per_s"]
    per = pp.groupby("coordinate").size()
    assert set(per.index) == {"x_p", "y_p", "delta"} and (per == -(-512 // 6)).all()  # stride ceil(512/100) = 6
    d = pp[pp.coordinate == "delta"]
    np.testing.assert_allclose(d["displacement_m"], 1e-6 * np.cos(2 * np.pi * F_MESH * d["t_s"]), atol=1e-18)


# ---------------------------------------------------------------- spectra
@pytest.mark.parametrize("n", [640, 641])
def test_pure_tone_reads_exactly_its_amplitude(n):
    dt = 1e-4
    t = np.arange(n) * dt
    t_rec = n * dt
    f_mesh = 10 / t_rec  # 10 mesh periods in the record
    for k, a in [(1, 2.5), (37, 0.7), (n // 2 - 1, 1.3)]:
        x = 4.0 + a * np.sin(2 * np.pi * k / t_rec * t)
        spec = amplitude_spectrum(x, dt, f_mesh)
        amp = spec["amplitude"].to_numpy()
        assert amp[k] == pytest.approx(a, rel=1e-12)
        assert spec["freq_Hz"].iloc[k] == pytest.approx(k / t_rec, rel=1e-12)
        assert spec["mesh_order"].iloc[k] == pytest.approx(k / 10, rel=1e-12)
        assert amp[0] < 1e-12  # mean removed, DC not doubled
        others = np.delete(amp, k)
        assert others.max() < 1e-11 * a  # no leakage
    if n % 2 == 0:  # Nyquist bin is not doubled: a cos at f_s/2 reads its amplitude
        x = 0.9 * np.cos(np.pi * np.arange(n))
        assert amplitude_spectrum(x, dt, f_mesh)["amplitude"].iloc[-1] == pytest.approx(0.9, rel=1e-12)


def test_spectrum_rejects_partial_periods():
    with pytest.raises(ValueError):
        amplitude_spectrum(np.ones(SPP * 10 + 5), DT, F_MESH)


def test_harmonic_amplitudes_of_a_sum_of_tones():
    comps = [(1, 3.0e-6, 0.4), (2, 1.1e-6, -1.2), (3, 0.25e-6, 2.0), (0.5, 0.6e-6, 0.0),
             (4.25, 0.05e-6, 0.7)]
    steady = trim_transient(tone_response(40, comps), SPP, 8)  # 32 periods, even -> 1/2 on a bin
    peaks = harmonic_peaks(steady["delta_m"], DT, F_MESH, n_harmonics=5, n_other=4)
    harm = peaks[peaks.kind == "harmonic"].set_index("mesh_order")
    for order, a, phase in comps[:3]:
        assert harm.loc[float(order), "amplitude"] == pytest.approx(a, rel=1e-9)
        # phase relative to the record start t0 = 8 T: whole periods shift a harmonic by 2π k
        assert np.angle(np.exp(1j * (harm.loc[float(order), "phase_rad"] - phase))) == pytest.approx(0, abs=1e-9)
    assert harm.loc[4.0, "amplitude"] < 1e-9 * 3e-6 and harm.loc[5.0, "amplitude"] < 1e-9 * 3e-6
    other = peaks[peaks.kind == "non-harmonic"]
    # only real content is reported (round-off is below min_rel), largest first
    assert other["mesh_order"].tolist() == [0.5, 4.25]
    np.testing.assert_allclose(other["amplitude"], [0.6e-6, 0.05e-6], rtol=1e-9)
    assert other["freq_Hz"].iloc[0] == pytest.approx(0.5 * F_MESH, rel=1e-12)


# ---------------------------------------------------------------- periodicity
def duffing(gamma, n_periods, spp=16, x0=(1.0, 0.0)):
    """x'' + 0.3x' - x + x³ = γ cos(1.2 t), sampled spp times per forcing period.

    DOP853 at rtol 1e-10, atol 1e-12 as Hairer's Fortran code (scipy's ``ode``): the same
    method and tolerances as ``solve_ivp(method="DOP853")``, whose Python stepping took
    4-5 times as long for the 1200 forcing periods of the three runs.
    """
    w = 1.2

    def rhs(t, s):
        return [s[1], -0.3 * s[1] + s[0] - s[0] ** 3 + gamma * np.cos(w * t)]
    t = np.arange(n_periods * spp) * (2 * np.pi / w) / spp
    solver = ode(rhs).set_integrator("dop853", rtol=1e-10, atol=1e-12, nsteps=10**7)
    solver.set_initial_value(x0, 0.0)
    out = np.empty((t.size, 2))
    out[0] = x0
    for i in range(1, t.size):
        out[i] = solver.integrate(t[i])
        assert solver.successful(), (gamma, t[i])
    return out  # (n, 2): x, x'


@pytest.fixture(scope="module")
def duffing_runs():
    # double-well Duffing, δ = 0.3, ω = 1.2: γ = 0.20 period-1, 0.28 period-2 (period-
    # doubling cascade), 0.50 chaotic (e.g. Wikipedia "Duffing equation" after Jordan &
    # Smith, Nonlinear ODEs, 4th ed., §13); first 100 forcing periods are transient.
    runs = {}
    for gamma, n in [(0.20, 250), (0.28, 250), (0.50, 700)]:
        runs[gamma] = duffing(gamma, n)[100 * 16:]
    return runs


def label_of_continuous(x, spp):
    """Classify a continuous (n, c) record sampled spp per period, scale = its p2p."""
    return periodicity_report(x[::spp], np.ptp(x, axis=0))


@pytest.mark.parametrize("gamma, expect", [(0.20, "period-1"), (0.28, "period-2"), (0.50, "chaotic")])
def test_duffing_regimes(duffing_runs, gamma, expect):
    assert label_of_continuous(duffing_runs[gamma], 16)["label"] == expect


def test_synthetic_period_1_and_2():
    t = np.arange(400 * SPP) * DT
    w = 2 * np.pi * F_MESH
    # period-1 with strong superharmonics
    x1 = 1e-6 * np.cos(w * t) + 3e-7 * np.sin(2 * w * t) + 1e-7 * np.cos(3 * w * t)
    assert classify_periodicity(x1[::SPP], np.ptp(x1)) == "period-1"
    # f + f/2: the sine-phased f/2 vanishes in the displacement at t = nT, so use (x, x')
    x2 = 1e-6 * np.sin(w * t) + 2e-7 * np.sin(w * t / 2)
    v2 = 1e-6 * w * np.cos(w * t) + 2e-7 * w / 2 * np.cos(w * t / 2)
    state = np.column_stack([x2, v2])
    assert classify_periodicity(state[::SPP], np.ptp(state, axis=0)) == "period-2"
    # a subharmonic at 1e-2 of p2p is far above the 1e-3 tolerance: not period-1
    x3 = 1e-6 * np.cos(w * t) + 1e-8 * np.cos(w * t / 2)
    assert classify_periodicity(x3[::SPP], np.ptp(x3)) == "period-2"
    # ... while one below the tolerance is
    x4 = 1e-6 * np.cos(w * t) + 1e-10 * np.cos(w * t / 2)
    assert classify_periodicity(x4[::SPP], np.ptp(x4)) == "period-1"
    # period-3 and period-8 sequences
    assert classify_periodicity(np.tile([0.0, 1.0, 0.4], 50), 1.0) == "period-3"
    assert classify_periodicity(np.tile(np.linspace(0, 1, 8) ** 2, 40), 1.0) == "period-8"
    assert classify_periodicity(np.tile(np.linspace(0, 1, 11) ** 2, 40), 1.0) == "period>8"


def test_quasi_periodic_two_incommensurate_tones():
    w = 2 * np.pi * F_MESH
    ratio = (np.sqrt(5) - 1) / 2  # golden mean: maximally incommensurate
    t = np.arange(1000 * SPP) * DT
    x = 1e-6 * np.cos(w * t) + 4e-7 * np.cos(ratio * w * t + 0.3) + 1e-7 * np.cos(2 * ratio * w * t)
    rep = periodicity_report(x[::SPP], np.ptp(x))
    assert rep["label"] == "quasi-periodic", rep
    assert abs(rep["divergence_per_period"]) < 0.05 and rep["line_fraction"] > 0.99
    # the same with 300 periods only, and with a (x, x') section
    v = np.gradient(x, DT)
    state = np.column_stack([x, v])[: 300 * SPP]
    assert classify_periodicity(state[::SPP], np.ptp(state, axis=0)) == "quasi-periodic"


def test_two_torus_section_is_not_called_chaotic():
    # three incommensurate tones sampled at the period of one: the section fills a 2-torus,
    # whose 3-D delay embedding has false neighbours (apparent divergence > 0.1); the
    # discrete spectrum of the sequence must keep it quasi-periodic
    n = np.arange(1000)
    seq = np.sin(2 * np.pi * (np.sqrt(5) - 1) / 2 * n) + 0.5 * np.sin(2 * np.pi * 0.37 * np.sqrt(2) * n)
    rep = periodicity_report(seq, np.ptp(seq))
    assert rep["divergence_per_period"] > 0.1 and rep["line_fraction"] > 0.99
    assert rep["label"] == "quasi-periodic"


def logistic(n, x0=0.2345):
    x = np.empty(n)
    x[0] = x0
    for i in range(1, n):
        x[i] = 4.0 * x[i - 1] * (1.0 - x[i - 1])
    return x


def henon(n, a=1.4, b=0.3):
    x, y, out = 0.1, 0.1, np.empty(n)
    for i in range(n + 100):
        x, y = 1 - a * x * x + y, b * x
        if i >= 100:
            out[i - 100] = x
    return out


def lorenz(n, tau=0.5):
    """x of the Lorenz system every tau; DOP853 at rtol = atol = 1e-9 (Fortran, as in duffing())."""
    def rhs(t, s):
        return [10 * (s[1] - s[0]), s[0] * (28 - s[2]) - s[1], s[0] * s[1] - 8 / 3 * s[2]]
    t = np.arange(n + 40) * tau
    solver = ode(rhs).set_integrator("dop853", rtol=1e-9, atol=1e-9, nsteps=10**7)
    solver.set_initial_value([1, 1, 1], 0.0)
    x = np.empty(t.size)
    x[0] = 1.0
    for i in range(1, t.size):
        x[i] = solver.integrate(t[i])[0]
        assert solver.successful(), t[i]
    return x[40:]


# the sequences are made by the test, not at collection (every pytest-xdist worker collects)
@pytest.mark.parametrize("name, make", [("logistic", logistic), ("henon", henon), ("lorenz", lorenz)])
def test_chaotic_sequences(name, make):
    seq = make(1000)
    rep = periodicity_report(seq, np.ptp(seq))
    assert rep["label"] == "chaotic", (name, rep)
    assert rep["divergence_per_period"] > 0.2  # λ: ln2 = 0.69 logistic, 0.42 Hénon


def test_contracting_transient_is_not_called_quasi_periodic():
    n = np.arange(300)
    seq = 1.0 + 0.5 * 0.97 ** n * np.cos(2.0 * n)  # spiral into a fixed point
    assert classify_periodicity(seq, 1.0) == "unsettled"


# ---------------------------------------------------------------- settle check
def test_settled_responses_pass(duffing_runs):
    steady = trim_transient(tone_response(60, [(1, 1e-6, 0), (2, 2e-7, 1), (0.5, 1e-7, 0)]), SPP, 10)
    ok, drift = check_settled(steady, SPP, columns=("delta_m",))
    assert ok and drift["delta_m_period"] == 2 and drift["delta_m_poincare_drift"] < 1e-18
    # sine-phased f/2 (zero at every t = nT) over an odd number (51) of periods
    steady = trim_transient(tone_response(60, [(1, 1e-6, 0), (0.5, 1e-7, -np.pi / 2)]), SPP, 9)
    ok, drift = check_settled(steady, SPP, columns=("delta_m",))
    assert ok and drift["delta_m_period"] == 2, drift
    for gamma in (0.28, 0.50):
        x = duffing_runs[gamma][:, 0]
        frame = pd.DataFrame({"delta_m": x})
        ok, drift = check_settled(frame, 16, columns=("delta_m",))
        assert ok, (gamma, drift)


@pytest.mark.parametrize("kind", ["growing", "drifting", "decaying"])
def test_unsettled_responses_are_flagged(kind):
    w = 2 * np.pi * F_MESH
    env = {"growing": lambda t: 1e-6 * np.exp(t / (40 * T_MESH)) * np.cos(w * t),
           "drifting": lambda t: 1e-6 * np.cos(w * t) + 1e-7 * t / (40 * T_MESH),
           # period-1 tone plus a decaying free vibration at 0.37 f_mesh
           "decaying": lambda t: 1e-6 * np.cos(w * t)
           + 3e-7 * np.exp(-t / (30 * T_MESH)) * np.cos(0.37 * w * t)}[kind]
    resp = make_response(100, delta_m=env, delta_dot_m_per_s=lambda t: np.gradient(env(t), DT))
    steady = trim_transient(resp, SPP, 20)
    ok, drift = check_settled(steady, SPP, columns=("delta_m",))
    assert not ok, drift
    products = analyse_response(resp, SPP, F_MESH, 1000.0, 20)
    m = products["metrics"].iloc[0]
    assert not m["settled"] and m["delta_periodicity"] == "unsettled"


# ---------------------------------------------------------------- metrics and products
def realistic_response(n_periods=40):
    w = 2 * np.pi * F_MESH

    def contact(t):  # per period: 0.1 apart, 0.05 back-side, rest drive-side
        ph = (t * F_MESH) % 1.0
        return np.where(ph < 0.1, 0, np.where(ph < 0.15, -1, 1))
    return make_response(
        n_periods,
        delta_m=lambda t: 2e-6 + 1e-6 * np.cos(w * t) + 3e-7 * np.cos(2 * w * t + 0.5),
        delta_dot_m_per_s=lambda t: -1e-6 * w * np.sin(w * t) - 6e-7 * w * np.sin(2 * w * t + 0.5),
        f_delta_m=lambda t: 1.5e-6 + 1e-6 * np.sin(w * t),
        x_p_m=lambda t: 5e-7 * np.sin(w * t), x_p_dot_m_per_s=lambda t: 5e-7 * w * np.cos(w * t),
        y_p_m=lambda t: -3e-6 + 4e-7 * np.cos(w * t),
        y_p_dot_m_per_s=lambda t: -4e-7 * w * np.sin(w * t),
        x_g_m=lambda t: 2e-7 * np.cos(w * t), y_g_m=3e-6,
        W_N=lambda t: 1000.0 * (1.0 + 0.25 * np.sin(w * t)),
        contact_state=contact,
        n_pairs=lambda t: np.where((t * F_MESH) % 1.0 < 0.6, 2, 1),
        k_mesh_N_per_m=4e8)


def test_metrics_values():
    prod = analyse_response(realistic_response(), SPP, F_MESH, nominal_force_N=800.0, transient_periods=8)
    m = prod["metrics"].iloc[0]
    assert m["n_periods"] == 32 and m["transient_periods_dropped"] == 8
    # delta = 2 + cos + 0.3 cos(2·+0.5) µm
    assert m["delta_m_mean"] == pytest.approx(2e-6, rel=1e-9)
    assert m["delta_m_rms"] == pytest.approx(np.sqrt((1e-12 + 9e-14) / 2), rel=1e-9)
    assert m["delta_m_h1_amp"] == pytest.approx(1e-6, rel=1e-9)
    assert m["delta_m_h2_amp"] == pytest.approx(3e-7, rel=1e-9)
    assert m["delta_m_h3_amp"] < 1e-15
    assert (m["delta_m_peak1_order"], m["delta_m_peak2_order"]) == (1.0, 2.0)
    assert np.isnan(m["delta_m_peak3_order"])
    assert m["y_p_m_mean"] == pytest.approx(-3e-6, rel=1e-9)
    assert m["y_p_m_p2p"] == pytest.approx(8e-7, rel=1e-9)
    assert m["x_p_m_rms"] == pytest.approx(5e-7 / np.sqrt(2), rel=1e-9)
    assert m["y_g_m_p2p"] == 0.0 and m["y_g_m_min"] == 3e-6
    assert m["W_N_max"] == pytest.approx(1250.0, rel=1e-9)
    assert m["dynamic_factor"] == pytest.approx(1250.0 / 800.0, rel=1e-9)
    assert m["frac_teeth_apart"] == pytest.approx(0.1, abs=1 / SPP)
    assert m["frac_back_contact"] == pytest.approx(0.05, abs=1 / SPP)
    assert m["frac_double_contact"] == pytest.approx(0.6, abs=1 / SPP)
    assert m["settled"]
    assert m["delta_periodicity"] == m["x_p_periodicity"] == m["y_p_periodicity"] == "period-1"
    spec = prod["spectrum"]
    assert {"freq_Hz", "mesh_order", "delta_m_amp", "W_N_amp", "x_p_m_amp", "y_p_m_amp"} <= set(spec.columns)
    assert spec.loc[spec.mesh_order == 1.0, "W_N_amp"].item() == pytest.approx(250.0, rel=1e-9)
    assert len(prod["poincare"]) == 32 and len(prod["steady"]) == 32 * SPP


def test_analyse_rejects_inconsistent_mesh_frequency():
    with pytest.raises(ValueError):
        analyse_response(realistic_response(10), SPP, F_MESH * 1.01, 800.0, 2)


def test_write_analysis_is_deterministic_and_carries_units(tmp_path):
    prod = analyse_response(realistic_response(), SPP, F_MESH, 800.0, transient_fraction=0.25,
                            spectrum_max_order=10)
    assert prod["spectrum"]["mesh_order"].max() == 10.0
    meta = {"case": "unit-test", "params": {"a": 1}}
    first = write_analysis(prod, tmp_path / "a", meta)
    second = write_analysis(analyse_response(realistic_response(), SPP, F_MESH, 800.0,
                                             transient_fraction=0.25, spectrum_max_order=10),
                            tmp_path / "b", meta)
    assert set(first) == {"steady", "poincare", "spectrum", "metrics"}
    for key in first:
        assert first[key].read_bytes() == second[key].read_bytes(), key
        df, md = io.read_table(first[key])
        assert md["case"] == "unit-test" and md["product"] == key
        assert set(md["units"]) == set(df.columns)
    _, md = io.read_table(first["metrics"])
    u = md["units"]
    assert (u["delta_m_p2p"], u["W_N_rms"], u["dynamic_factor"], u["delta_m_peak1_order"],
            u["settle_y_p_m_tol"], u["delta_periodicity"]) == ("m", "N", "1", "1", "m", "")
    only = write_analysis(prod, {"metrics": tmp_path / "c" / "m.parquet"}, meta)
    assert list(only) == ["metrics"] and only["metrics"].exists()


def test_blackman_harris_window_is_scipys():
    from scipy.signal import get_window

    from coatgear.analysis.periodicity import blackman_harris

    for n in (1, 2, 7, 64, 1001):
        np.testing.assert_allclose(blackman_harris(n), get_window("blackmanharris", n, fftbins=True), atol=1e-15)
