"""Exact metrics on the dense output: extrema, means, RMS and fractions of dynamics.simulate.run.

References are independent of the code under test: scipy's DOP853 (the
plain-Python ReferenceModel) with Gauss quadrature on each smooth segment, the
momentum balance of the pinion and gear supports, the contact-ratio geometry,
and the sampled response (samples lie on the same dense output, so they can
never fall outside the exact extrema).
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

from coatgear.analysis import analyse, analyse_response, window_periods, window_stats
from coatgear.dynamics import DynamicsParams, SolverSettings
from coatgear.dynamics.params import pack
try:  # the reference integrator lives with the tests on main, in the package before
    from reference_integrator import ReferenceModel
except ImportError:
    from coatgear.dynamics.reference import ReferenceModel
from coatgear.dynamics.simulate import PERIOD_SIGNALS, run, static_initial_state

PAPER = DynamicsParams()
IMPACTING = DynamicsParams(speed_pinion_rad_per_s=2400.0, ste_amplitude_m=20e-6)  # as test_dynamics
SPAN, FROM = 24, 12


@pytest.fixture(scope="module", params=["paper", "impacting"])
def runs_64_1024(request, paper_geometry, smooth_table):
    prm = PAPER if request.param == "paper" else IMPACTING
    out = {spp: run(smooth_table, paper_geometry, prm,
                    SolverSettings(span_mesh_periods=SPAN, samples_per_mesh_period=spp), stats_from_period=FROM)
           for spp in (64, 1024)}
    return request.param, out


def test_extrema_do_not_depend_on_the_output_grid(runs_64_1024):
    name, runs = runs_64_1024
    stats = {spp: window_stats(window_periods(r.periods, FROM), PERIOD_SIGNALS) for spp, r in runs.items()}
    if name == "impacting":
        assert runs[64].meta["stats"]["backlash_events"] > 50
    for col in PERIOD_SIGNALS:
        p2p64, p2p1024 = stats[64][f"{col}_p2p"], stats[1024][f"{col}_p2p"]
        assert p2p64 > 0
        assert abs(p2p64 - p2p1024) <= 1e-5 * p2p64, col
        for key in ("min", "max", "mean", "rms"):
            assert stats[64][f"{col}_{key}"] == pytest.approx(stats[1024][f"{col}_{key}"], rel=1e-12, abs=1e-300)


def test_samples_never_fall_outside_the_exact_extrema(runs_64_1024):
    """Samples are points of the same dense output: a missed interior extremum shows as a sample beyond it."""
    name, runs = runs_64_1024
    for spp, r in runs.items():
        ex = window_stats(window_periods(r.periods, FROM), PERIOD_SIGNALS)
        steady = r.response.iloc[FROM * spp:SPAN * spp]
        for col in PERIOD_SIGNALS:
            x = steady[col].to_numpy()
            slack = 1e-12 * ex[f"{col}_p2p"]
            assert x.min() >= ex[f"{col}_min"] - slack, (name, spp, col)
            assert x.max() <= ex[f"{col}_max"] + slack, (name, spp, col)
        if spp == 1024:  # and the fine grid closes in on them
            for col in ("delta_m", "y_p_m", "W_N"):
                assert np.ptp(steady[col].to_numpy()) == pytest.approx(ex[f"{col}_p2p"], rel=3e-3), col


def test_mean_force_equals_the_support_momentum_balance(runs_64_1024):
    """M2/M4 integrated over the window: ∫W dt = −k_b∫y_p dt − [m_p ẏ_p + c_b y_p] = k_b∫y_g dt + [m_g ẏ_g + c_b y_g].

    ∫W dt is Gauss quadrature of k(s) f(δ) + c δ̇; ∫y dt the closed-form integral of
    another polynomial; the end states come from the Poincaré section.
    """
    name, runs = runs_64_1024
    r = runs[64]
    prm = PAPER if name == "paper" else IMPACTING
    win = window_periods(r.periods, FROM)
    ex = window_stats(win)
    t_w = win["t_tracked_s"].sum()
    a, b = r.section.iloc[FROM], r.section.iloc[SPAN]
    kb, cb = prm.support_stiffness_N_per_m, prm.support_damping_N_s_per_m
    from_pinion = -kb * ex["y_p_m_mean"] - (prm.mass_pinion_kg * (b.y_p_dot_m_per_s - a.y_p_dot_m_per_s)
                                            + cb * (b.y_p_m - a.y_p_m)) / t_w
    from_gear = kb * ex["y_g_m_mean"] + (prm.mass_gear_kg * (b.y_g_dot_m_per_s - a.y_g_dot_m_per_s)
                                         + cb * (b.y_g_m - a.y_g_m)) / t_w
    assert ex["W_N_mean"] == pytest.approx(from_pinion, rel=2e-6)
    assert ex["W_N_mean"] == pytest.approx(from_gear, rel=2e-6)
    # the sampled mean at 64 points per period is visibly biased by W's jumps (the check can fail)
    sampled = r.response["W_N"].iloc[FROM * 64:SPAN * 64].mean()
    if name == "paper":
        assert abs(sampled - ex["W_N_mean"]) > 20 * abs(ex["W_N_mean"] - from_pinion)


def test_contact_fractions_are_exact(runs_64_1024, paper_geometry):
    name, runs = runs_64_1024
    row = analyse(runs[1024], FROM)
    assert row["frac_double_contact"] == pytest.approx(paper_geometry.contact_ratio - 1.0, rel=1e-9)
    steady = runs[1024].response.iloc[FROM * 1024:SPAN * 1024]
    for key, state in (("frac_teeth_apart", 0), ("frac_back_contact", -1)):
        sampled = float(np.mean(steady["contact_state"].to_numpy() == state))
        # each of the located events moves the sampled fraction by < 1 sample
        n_events = row["backlash_events"]
        assert abs(row[key] - sampled) <= (n_events + 1) / len(steady)
        if name == "impacting":
            assert row[key] > 0.02
        else:
            assert row[key] == 0.0


# ---------------------------------------------------------------- independent reference
def _reference_window(table, geom, params, y0, t_a, t_b, n_sample=400, n_gauss=12, sub=8):
    """Statistics of δ, y_p, W over [t_a, t_b] from scipy DOP853, per smooth segment (no impacts).

    Each segment between breakpoints is solved with dense output; integrals by
    n_gauss-point Gauss–Legendre on `sub` sub-intervals per segment, extrema from
    n_sample points per segment including both ends (one-sided limits).
    """
    model = ReferenceModel(table, geom, params)
    p, _ = pack(geom, params, SolverSettings(), table)
    atol = np.r_[[p[27] * 1e-4] * 5, [p[28] * 1e-4] * 5]
    xg, wg = np.polynomial.legendre.leggauss(n_gauss)
    acc = {c: [0.0, 0.0, np.inf, -np.inf] for c in ("delta_m", "y_p_m", "W_N")}
    t_min = {}
    t0, y = 0.0, np.asarray(y0, float)
    mode = model.mode_of(0.0, y)
    assert mode == 1

    def signals(t, states, args):
        e = params.ste_amplitude_m * np.sin(2 * np.pi / model.t_mesh * t + params.ste_phase_rad)
        delta = states[1] - states[3] + states[4] - e
        # W from the pinion's LOA equation M2: m_p ÿ_p = −W − c_b ẏ_p − k_b y_p
        acc_yp = np.array([model.rhs(ti, states[:, i], *args)[6] for i, ti in enumerate(t)])
        w = -(params.mass_pinion_kg * acc_yp + params.support_damping_N_s_per_m * states[6]
              + params.support_stiffness_N_per_m * states[1])
        return {"delta_m": delta, "y_p_m": states[1], "W_N": w}

    for t_bp in model.breakpoints(t_b):
        period, in1, lam = model.discrete_state(0.5 * (t0 + t_bp))
        args = (mode, period, in1, lam)
        sol = solve_ivp(model.rhs, (t0, t_bp), y, method="DOP853", rtol=1e-12, atol=atol, args=args, dense_output=True)
        assert sol.status == 0
        lo, hi = max(t0, t_a), t_bp
        if hi > lo + 1e-15:
            edges = np.linspace(lo, hi, sub + 1)
            for a, b in zip(edges[:-1], edges[1:]):
                tq = 0.5 * (a + b) + 0.5 * (b - a) * xg
                for c, v in signals(tq, sol.sol(tq), args).items():
                    acc[c][0] += 0.5 * (b - a) * np.dot(wg, v)
                    acc[c][1] += 0.5 * (b - a) * np.dot(wg, v * v)
            ts = np.linspace(lo, hi, n_sample)
            for c, v in signals(ts, sol.sol(ts), args).items():
                for sign, slot in ((1.0, 2), (-1.0, 3)):
                    # the best sample, then Brent on the dense solution between its neighbours
                    i = int(np.argmin(sign * v))
                    best = sign * v[i]
                    a, b = ts[max(i - 1, 0)], ts[min(i + 1, n_sample - 1)]
                    res = minimize_scalar(lambda tt: sign * signals(np.array([tt]), sol.sol(tt)[:, None], args)[c][0],
                                          bounds=(a, b), method="bounded", options={"xatol": 1e-14 * (hi - lo)})
                    t_best = ts[i] if best <= res.fun else res.x
                    best = min(best, res.fun)
                    if slot == 2 and best < acc[c][2]:
                        t_min[c] = t_best
                    acc[c][slot] = min(acc[c][slot], best) if slot == 2 else max(acc[c][slot], -best)
        t0, y = t_bp, sol.y[:, -1]
    t_w = t_b - t_a
    out = {}
    for c, (i1, i2, lo, hi) in acc.items():
        mean = i1 / t_w
        out.update({f"{c}_mean": mean, f"{c}_rms": np.sqrt(i2 / t_w - mean**2), f"{c}_p2p": hi - lo,
                    f"{c}_t_min": t_min[c]})
    return out


@pytest.fixture(scope="module")
def builtin_table(paper_geometry):
    from coatgear.stiffness.builtin import BuiltinStiffnessSettings, Material, builtin_stiffness_table

    return builtin_stiffness_table(paper_geometry, Material(210e9, 0.3), None, 60.0, BuiltinStiffnessSettings())[0]


@pytest.mark.parametrize("which", ["smooth", "builtin"])
def test_means_rms_and_p2p_match_an_independent_tight_reference(paper_geometry, smooth_table, builtin_table, which):
    """``builtin``: load sharing makes the pair stiffness jump at the contact switches, so W jumps
    there and its minimum is a one-sided limit at the instant the pair leaves (phase ε − 1, off
    the sample grid; the stiffness drops there): the reference has it as a segment end."""
    table = smooth_table if which == "smooth" else builtin_table
    span, first = 6, 3
    solver = SolverSettings(span_mesh_periods=span, rtol=1e-10, samples_per_mesh_period=64)
    r = run(table, paper_geometry, PAPER, solver, stats_from_period=first)
    ex = window_stats(window_periods(r.periods, first))
    p, _ = pack(paper_geometry, PAPER, solver, table)
    y0 = static_initial_state(p, float(table["k_mesh_N_per_m"].mean()), PAPER)
    t_m = r.meta["mesh_period_s"]
    ref = _reference_window(table, paper_geometry, PAPER, y0, first * t_m, span * t_m)
    for c in ("delta_m", "y_p_m", "W_N"):
        # measured: 3e-10, 5e-7 (y_p: RMS 5e-8 m about a 2.6e-5 m mean), 2e-9
        assert ex[f"{c}_mean"] == pytest.approx(ref[f"{c}_mean"], rel=1e-8), c
        assert ex[f"{c}_rms"] == pytest.approx(ref[f"{c}_rms"], rel=3e-6), c
        assert ex[f"{c}_p2p"] == pytest.approx(ref[f"{c}_p2p"], rel=1e-7), c
    if which == "builtin":  # W's minimum is a one-sided limit at the pair's exit, a breakpoint off the grid
        phase = ref["W_N_t_min"] / t_m % 1.0
        assert phase == pytest.approx(paper_geometry.contact_ratio - 1.0, abs=1e-9)
    # the sampled statistics of the same run are much further off (the test can tell)
    sampled = analyse_response(r.response, 64, r.meta["mesh_frequency_Hz"], r.meta["nominal_force_N"],
                               first)["metrics"].iloc[0]
    assert abs(sampled["W_N_rms"] / ref["W_N_rms"] - 1) > 1e-3
    assert abs(sampled["delta_m_p2p"] / ref["delta_m_p2p"] - 1) > 1e-3


@pytest.mark.parametrize("params", [PAPER, IMPACTING], ids=["paper", "impacting"])
def test_metric_uncertainty_covers_the_actual_error(paper_geometry, smooth_table, params):
    """The estimate at rtol must cover the difference to a run at rtol/1000 (the 'truth' here)."""
    from coatgear.analysis import analyse_run
    from coatgear.analysis.uncertainty import UNCERTAINTY_METRICS, metric_uncertainty, uncertainty_columns

    solver = SolverSettings(span_mesh_periods=40, rtol=1e-6)
    unc, row, _ = metric_uncertainty(smooth_table, paper_geometry, params, solver, 20, return_rows=True)
    assert set(unc) == set(UNCERTAINTY_METRICS)
    truth = run(smooth_table, paper_geometry, params, SolverSettings(span_mesh_periods=40, rtol=1e-9),
                stats_from_period=20, keep_response=False)
    ref = analyse_run(truth.periods, truth.section, truth.meta["mesh_frequency_Hz"], truth.meta["nominal_force_N"], 20)
    for key in UNCERTAINTY_METRICS:
        assert abs(row[key] - ref[key]) <= unc[key], key
    # a looser tolerance gives a larger estimate
    loose = metric_uncertainty(smooth_table, paper_geometry, params, SolverSettings(span_mesh_periods=40, rtol=1e-4), 20)
    assert loose["delta_m_p2p"] > 10 * unc["delta_m_p2p"]
    assert unc["delta_m_p2p"] < 1e-4 * row["delta_m_p2p"]
    assert uncertainty_columns(unc)["y_p_m_p2p_unc"] == unc["y_p_m_p2p"]
