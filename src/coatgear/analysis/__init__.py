"""Steady-state analysis of a gear-dynamics response.

Transient trimming, stationarity check, Poincaré sections, amplitude spectra over whole
mesh periods, phase-portrait data, periodicity classification and summary metrics.
Pure functions on pandas DataFrames with the dynamics-stage column names (SI units).
The numerical uncertainty of the metrics, which re-runs the dynamics, is in
:mod:`coatgear.analysis.uncertainty` (imported by name: not re-exported here, so
the analysis code does not depend on the dynamics code).
"""

from ._common import RESPONSE_UNITS, STATE_PAIRS, column_unit
from .metrics import metrics, signal_stats
from .periodicity import (classify_periodicity, combined_label, divergence_rate, find_period,
                          line_fraction, periodicity_report)
from .pipeline import PRODUCTS, analyse_response, product_units
from .spectrum import (amplitude_spectrum, dominant_peaks, harmonic_peaks, spectrum_table,
                       whole_periods)
from .steady import (check_settled, check_settled_periods, phase_portrait, poincare, poincare_points,
                     trim_transient)
from .summary import (BOOKKEEPING_COLUMNS, SPECTRAL_COLUMNS, SPECTRAL_SIGNALS, analyse, analyse_run,
                      spectral_metrics, transient_periods_of, window_periods, window_stats)

__all__ = [
    "RESPONSE_UNITS", "STATE_PAIRS", "PRODUCTS", "column_unit",
    "trim_transient", "check_settled", "poincare", "poincare_points", "phase_portrait",
    "amplitude_spectrum", "harmonic_peaks", "dominant_peaks", "spectrum_table", "whole_periods",
    "classify_periodicity", "periodicity_report", "find_period", "divergence_rate",
    "line_fraction", "metrics", "signal_stats", "analyse_response",
    "product_units", "check_settled_periods", "analyse", "analyse_run", "transient_periods_of",
    "window_periods", "window_stats", "combined_label", "BOOKKEEPING_COLUMNS", "SPECTRAL_COLUMNS",
    "SPECTRAL_SIGNALS", "spectral_metrics",
]
