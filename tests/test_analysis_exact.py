"""One analysis for cases and sweep points (analysis.analyse_run).

A case keeps its sampled response and tracks every period; a sweep point keeps
no response and tracks only the periods after its transient. With the same
physics both must give the same metrics row and labels — here called the way
``coatgear.sweeps.run_point`` calls it.
"""

import numpy as np
import pytest

from coatgear.analysis import BOOKKEEPING_COLUMNS, SPECTRAL_COLUMNS, analyse, analyse_response, analyse_run
from coatgear.analysis import combined_label
from coatgear.dynamics import DynamicsParams, SolverSettings
from coatgear.dynamics.simulate import run

SPAN, TRANSIENT = 200, 100


def case_row(table, geom, params):
    r = run(table, geom, params, SolverSettings(span_mesh_periods=SPAN, samples_per_mesh_period=64),
            stats_from_period=0)
    m = r.meta
    products = analyse_response(r.response, 64, m["mesh_frequency_Hz"], m["nominal_force_N"], TRANSIENT,
                                periods=r.periods, section=r.section)
    return products, r


def sweep_row(table, geom, params):
    r = run(table, geom, params, SolverSettings(span_mesh_periods=SPAN, samples_per_mesh_period=16),
            stats_from_period=TRANSIENT, keep_response=False)
    assert r.response is None
    m = r.meta
    return analyse_run(r.periods, r.section, m["mesh_frequency_Hz"], m["nominal_force_N"], TRANSIENT), r


@pytest.mark.parametrize("params, label", [
    (DynamicsParams(), "period-1"),
    (DynamicsParams(speed_pinion_rad_per_s=2400.0, ste_amplitude_m=20e-6), None),  # impacts
], ids=["paper", "impacting"])
def test_case_and_sweep_point_give_the_same_row(paper_geometry, smooth_table, params, label):
    products, r_case = case_row(smooth_table, paper_geometry, params)
    case = products["metrics"].iloc[0].to_dict()
    sweep, r_sweep = sweep_row(smooth_table, paper_geometry, params)
    assert r_case.meta["final_state"] == pytest.approx(r_sweep.meta["final_state"], rel=0, abs=0)
    assert set(case) == set(sweep)
    compared = 0
    for key, value in case.items():
        if key in BOOKKEEPING_COLUMNS:
            continue
        if key in SPECTRAL_COLUMNS:  # need samples: the sweep point has none
            assert np.isnan(sweep[key])
            continue
        if isinstance(value, float) and np.isnan(value):
            assert np.isnan(sweep[key]), key
        else:
            assert sweep[key] == value, key
        compared += 1
    assert compared > 60
    assert case["samples_per_period"] == 64 and sweep["samples_per_period"] == 0
    assert case["x_p_m_peak1_amp"] > 0 and np.isfinite(case["x_p_m_h2_amp"])  # spectral columns of x_p too
    if label:
        assert case["delta_periodicity"] == label and case["settled"]
    else:
        assert case["frac_teeth_apart"] > 0.02 and case["backlash_events"] > 100
    # the case's Poincaré product is the exact section of the kept periods
    assert len(products["poincare"]) == SPAN - TRANSIENT
    assert products["poincare"]["n"].iloc[0] == TRANSIENT


def test_analyse_of_a_run_result_matches_analyse_run(paper_geometry, smooth_table):
    _, r = case_row(smooth_table, paper_geometry, DynamicsParams())
    by_fraction = analyse(r, transient_fraction=0.5)
    by_periods = analyse(r, TRANSIENT)
    assert by_fraction == by_periods or all(
        by_fraction[k] == by_periods[k] or (np.isnan(by_fraction[k]) and np.isnan(by_periods[k]))
        for k in by_fraction)
    assert by_periods["transient_periods_dropped"] == TRANSIENT and by_periods["n_periods"] == SPAN - TRANSIENT


def test_unsettled_window_is_labelled_unsettled(paper_geometry, smooth_table):
    """The settle check gates the label for cases and sweep points alike: a window that
    starts in the start-up transient must not be called period-1."""
    r = run(smooth_table, paper_geometry, DynamicsParams(speed_pinion_rad_per_s=2400.0, ste_amplitude_m=20e-6),
            SolverSettings(span_mesh_periods=12, samples_per_mesh_period=16), stats_from_period=0)
    row = analyse(r, 0)
    assert not row["settled"]
    assert row["delta_periodicity"] == "unsettled"


def test_window_needs_tracked_periods(paper_geometry, smooth_table):
    r = run(smooth_table, paper_geometry, DynamicsParams(), SolverSettings(span_mesh_periods=20),
            stats_from_period=10, keep_response=False)
    with pytest.raises(ValueError, match="track them"):
        analyse_run(r.periods, r.section, r.meta["mesh_frequency_Hz"], r.meta["nominal_force_N"], 5)


def test_combined_label_rule():
    assert combined_label("period-2", 0.5) == "period-2"
    assert combined_label("quasi-periodic", 0.05) == "chaotic"
    assert combined_label("aperiodic", -0.05) == "unsettled"
    assert combined_label("aperiodic", 0.0) == "quasi-periodic"
    assert combined_label("chaotic", float("nan")) == "chaotic"
