"""The one metrics row of a run: used by the cases and by every sweep point.

Inputs are what :func:`coatgear.dynamics.simulate.run` returns: the exact
per-mesh-period statistics (extrema on the Dormand–Prince dense output, exact
integrals; see :mod:`coatgear.dynamics.kernel`) and the Poincaré section (the
state at every t = n·T_m). Optionally the sampled steady record, for the
spectral columns only (harmonic amplitudes and dominant peaks of δ, from the
DFT of the samples). Everything else — min, max, peak-to-peak, mean and RMS of
every metric signal, the dynamic factor, the contact fractions, the settle check
and the periodicity labels — is independent of ``samples_per_mesh_period``.

Formulas (window = the M whole mesh periods after the transient, length M·T):

- min/max: over the periods' dense-output extrema (one-sided limits at breakpoints
  and backlash events included); p2p = max − min;
- mean = Σ∫x dt / (M·T); RMS about the mean = sqrt(Σ∫x² dt / (M·T) − mean²);
- dynamic factor = max W / W₀ with W₀ = T_p/r_bp; W_mean_over_nominal = mean W / W₀;
- frac_teeth_apart, frac_back_contact, frac_double_contact: exact time fractions
  (backlash events are located, contact entry/exit are breakpoints);
- settle check :func:`~coatgear.analysis.steady.check_settled_periods` on the
  per-period Poincaré value, exact mean and exact min/max;
- periodicity :func:`~coatgear.analysis.periodicity.periodicity_report` of the
  (displacement, velocity) Poincaré points with the exact p2p of both as the
  amplitude scale; 'unsettled' wherever the settle check of that coordinate fails.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from ._common import STATE_PAIRS, check_samples_per_period, grid_dt, require_columns
from .periodicity import LABEL_UNSETTLED, periodicity_report
from .spectrum import _rfft_amplitude, dominant_peaks, whole_periods
from .steady import SETTLE_COLUMNS, check_settled_periods, trim_transient

STAT_COLUMNS = ("x_p_m", "y_p_m", "x_g_m", "y_g_m", "delta_m", "f_delta_m", "W_N")
PERIODICITY_BASES = ("delta", "x_p", "y_p")
N_HARMONICS = 3
#: Columns of the row that describe the record, not the physics (they differ between
#: a case and a sweep point with the same physics: grid, what was kept).
BOOKKEEPING_COLUMNS = ("samples_per_period", "transient_periods_dropped")
#: Signals whose harmonics and dominant spectral peaks are reported (δ; x_p for the
#: superharmonics of the bearing motion the paper discusses).
SPECTRAL_SIGNALS = ("delta_m", "x_p_m")
#: Spectral columns: from the sampled record; NaN without one.
SPECTRAL_COLUMNS = tuple(f"{c}_h{k}_amp" for c in SPECTRAL_SIGNALS for k in range(1, N_HARMONICS + 1)) + tuple(
    f"{c}_peak{j}_{q}" for c in SPECTRAL_SIGNALS for j in range(1, 4) for q in ("order", "amp"))


def window_periods(periods: pd.DataFrame, transient_periods: int, n_periods: int | None = None,
                   mesh_frequency_Hz: float | None = None) -> pd.DataFrame:
    """Rows n = d … d+M−1 of a per-period statistics table; checks they are complete.

    ``n_periods`` = M defaults to all rows from d on. With ``mesh_frequency_Hz`` each
    row must have integrated a whole period (t_tracked_s = T within 1e-9 T).
    """
    d = int(transient_periods)
    if d != transient_periods or d < 0:
        raise ValueError("transient_periods must be a non-negative integer")
    require_columns(periods, ["n", "t_tracked_s"])
    sel = periods[periods["n"] >= d]
    if n_periods is not None:
        sel = sel[sel["n"] < d + int(n_periods)]
    if sel.empty:
        raise ValueError(f"no tracked mesh period from n = {d} on (tracked: {periods['n'].min()} … "
                         f"{periods['n'].max()})")
    n = sel["n"].to_numpy()
    if n[0] != d or np.any(np.diff(n) != 1):
        raise ValueError(f"the per-period statistics do not cover periods {d} … {d + len(sel) - 1} contiguously "
                         "(track them from the transient's end: run(stats_from_period <= transient_periods))")
    t = sel["t_tracked_s"].to_numpy(dtype=float)
    if not np.all(np.isfinite(t)):
        raise ValueError("untracked mesh periods in the window (NaN statistics)")
    if mesh_frequency_Hz is not None:
        period = 1.0 / mesh_frequency_Hz
        if np.max(np.abs(t - period)) > 1e-9 * period:
            raise ValueError("a tracked row does not span one whole mesh period")
    return sel


def _arrays(periods) -> dict[str, np.ndarray]:
    """Columns of a per-period table as float arrays (one conversion, not one per column)."""
    if isinstance(periods, dict):
        return periods
    values = periods.to_numpy(dtype=float)
    return {c: values[:, i] for i, c in enumerate(periods.columns)}


def window_stats(periods, columns=STAT_COLUMNS) -> dict[str, float]:
    """min, max, p2p, mean and RMS about the mean of each column over the rows given.

    ``periods``: rows of the per-period statistics table (DataFrame, or a dict of its
    columns as arrays). Keys ``{col}_mean``, ``{col}_min``, ``{col}_max``, ``{col}_p2p``,
    ``{col}_rms`` in the column's unit; exact on the dense output (see the module docstring).
    """
    a = _arrays(periods)
    t_total = float(a["t_tracked_s"].sum())
    out: dict[str, float] = {}
    for col in columns:
        lo = float(a[f"{col}_min"].min())
        hi = float(a[f"{col}_max"].max())
        mean = float(a[f"{col}_integral"].sum()) / t_total
        mean_sq = float(a[f"{col}_sq_integral"].sum()) / t_total
        out[f"{col}_mean"] = mean
        out[f"{col}_min"] = lo
        out[f"{col}_max"] = hi
        out[f"{col}_p2p"] = hi - lo
        out[f"{col}_rms"] = math.sqrt(max(mean_sq - mean * mean, 0.0))
    return out


def spectral_metrics(steady: pd.DataFrame | None, n_periods: int, mesh_frequency_Hz: float,
                     signals=SPECTRAL_SIGNALS) -> dict[str, float]:
    """Harmonic amplitudes at mesh orders 1…3 (exact bins) and the 3 largest spectral peaks
    (any order, sub-harmonics included) of each signal, from the sampled steady record.

    ``{c}_h{k}_amp`` (unit of c), ``{c}_peak{j}_order`` (1), ``{c}_peak{j}_amp`` (unit of c);
    NaN without a record or where fewer peaks stand above 1e-6 of the largest.
    """
    out = {f"{c}_h{k}_amp": np.nan for c in signals for k in range(1, N_HARMONICS + 1)}
    out.update({f"{c}_peak{j}_{q}": np.nan for c in signals for j in range(1, 4) for q in ("order", "amp")})
    if steady is None:
        return out
    dt = grid_dt(steady["t_s"].to_numpy(dtype=float))
    if whole_periods(len(steady), dt, mesh_frequency_Hz) != n_periods:
        raise ValueError("the steady record does not span the statistics window")
    for c in signals:
        x = steady[c].to_numpy(dtype=float)
        amp, _ = _rfft_amplitude(x)
        for k in range(1, N_HARMONICS + 1):
            bin_k = k * n_periods  # exact bin of mesh order k: the record is M whole periods
            out[f"{c}_h{k}_amp"] = float(amp[bin_k]) if bin_k < amp.size else np.nan
        peaks = dominant_peaks(x, dt, mesh_frequency_Hz, n_peaks=3)
        for j in range(min(3, len(peaks))):
            out[f"{c}_peak{j + 1}_order"] = float(peaks["mesh_order"].iloc[j])
            out[f"{c}_peak{j + 1}_amp"] = float(peaks["amplitude"].iloc[j])
    return out


def analyse_run(periods: pd.DataFrame, section: pd.DataFrame, mesh_frequency_Hz: float, nominal_force_N: float,
                transient_periods: int, n_periods: int | None = None, *, steady: pd.DataFrame | None = None,
                samples_per_period: int | None = None, settle_kwargs: dict | None = None,
                periodicity_kwargs: dict | None = None) -> dict:
    """The metrics row of one run over the M periods after ``transient_periods`` (one dict).

    ``periods``, ``section``: :class:`coatgear.dynamics.simulate.RunResult` tables.
    ``n_periods`` = M defaults to every tracked period from the transient's end.
    ``steady`` (the sampled record of exactly those periods, e.g. from
    :func:`~coatgear.analysis.steady.trim_transient`) only feeds the spectral
    columns (:data:`SPECTRAL_COLUMNS`: harmonics and peaks of δ and x_p, NaN without it); ``samples_per_period`` is
    reported (0 if not given). Column names and units: docs/outputs.md, metrics.
    """
    win = window_periods(periods, transient_periods, n_periods, mesh_frequency_Hz)
    m = len(win)
    d = int(transient_periods)
    n_sec = section["n"].to_numpy()
    sec_rows = (n_sec >= d) & (n_sec < d + m)
    if int(sec_rows.sum()) != m:
        raise ValueError(f"the Poincaré section lacks periods of {d} … {d + m - 1}")
    sec = _arrays(section[sec_rows])
    a = _arrays(win)
    t_total = float(a["t_tracked_s"].sum())
    row: dict = {"samples_per_period": int(samples_per_period) if samples_per_period else 0,
                 "mesh_frequency_Hz": float(mesh_frequency_Hz), "n_periods": m,
                 "transient_periods_dropped": d,
                 "t_start_s": float(a["t_start_s"][0]),
                 "t_end_s": float(a["t_start_s"][0] + m / mesh_frequency_Hz)}
    stats = window_stats(a)
    row.update(stats)
    row["nominal_force_N"] = float(nominal_force_N)
    row["dynamic_factor"] = stats["W_N_max"] / nominal_force_N
    row["W_mean_over_nominal"] = stats["W_N_mean"] / nominal_force_N
    row["frac_teeth_apart"] = float(a["t_apart_s"].sum()) / t_total
    row["frac_back_contact"] = float(a["t_back_s"].sum()) / t_total
    row["frac_double_contact"] = float(a["t_double_s"].sum()) / t_total
    row["backlash_events"] = int(round(a["backlash_events"].sum()))
    row.update(spectral_metrics(steady, m, mesh_frequency_Hz))

    settle_cols = tuple(dict.fromkeys(SETTLE_COLUMNS + tuple(STATE_PAIRS[b][0] for b in PERIODICITY_BASES)))
    t_per = a["t_tracked_s"]
    per_period = {col: (sec[col], a[f"{col}_integral"] / t_per, a[f"{col}_min"], a[f"{col}_max"])
                  for col in settle_cols}
    settled, drift = check_settled_periods(per_period, **(settle_kwargs or {}))
    row["settled"] = bool(settled)
    for col in settle_cols:
        for key in ("mean_drift", "p2p_drift", "poincare_drift", "tol"):
            row[f"settle_{col}_{key}"] = float(drift[f"{col}_{key}"])
        row[f"settle_{col}_period"] = int(drift[f"{col}_period"])
        row[f"settle_{col}_ok"] = bool(drift[f"{col}_ok"])
    for base in PERIODICITY_BASES:
        disp, vel = STATE_PAIRS[base]
        scale = [float(a[f"{c}_max"].max() - a[f"{c}_min"].min()) for c in (disp, vel)]
        rep = periodicity_report(np.column_stack([sec[disp], sec[vel]]), scale, **(periodicity_kwargs or {}))
        ok = drift[f"{disp}_ok"]
        row[f"{base}_periodicity"] = rep["label"] if ok else LABEL_UNSETTLED
        row[f"{base}_period"] = int(rep["period"])
        row[f"{base}_divergence_per_period"] = float(rep["divergence_per_period"])
        row[f"{base}_line_fraction"] = float(rep["line_fraction"])
    row["exact_statistics"] = True
    return row


def transient_periods_of(n_total: int, transient_periods: int | None = None,
                         transient_fraction: float | None = None) -> int:
    """Whole periods dropped as transient: given, or the fraction rounded up (as trim_transient)."""
    if (transient_periods is None) == (transient_fraction is None):
        raise ValueError("give exactly one of transient_periods or transient_fraction")
    if transient_periods is not None:
        return int(transient_periods)
    if not 0.0 <= transient_fraction < 1.0:
        raise ValueError("transient_fraction must be in [0, 1)")
    return math.ceil(transient_fraction * n_total - 1e-9)


def analyse(result, transient_periods: int | None = None, *, transient_fraction: float | None = None,
            settle_kwargs: dict | None = None, periodicity_kwargs: dict | None = None) -> dict:
    """:func:`analyse_run` of a :class:`~coatgear.dynamics.simulate.RunResult` (a case or a sweep point).

    The steady sampled record (spectral columns) is taken from ``result.response``
    when the run kept it.
    """
    meta = result.meta
    n_total = int(meta["span_mesh_periods"])
    d = transient_periods_of(n_total, transient_periods, transient_fraction)
    steady, spp = None, None
    if result.response is not None:
        spp = check_samples_per_period(meta["samples_per_mesh_period"])
        steady = trim_transient(result.response, spp, d)
    return analyse_run(result.periods, result.section, meta["mesh_frequency_Hz"], meta["nominal_force_N"], d,
                       steady=steady, samples_per_period=spp, settle_kwargs=settle_kwargs,
                       periodicity_kwargs=periodicity_kwargs)
