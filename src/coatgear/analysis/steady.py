"""Steady-state extraction: transient trimming, stationarity check, Poincaré sections,
phase-portrait data.

All functions assume the dynamics-stage grid: uniform ``t_s`` with an integer
``samples_per_period`` samples per mesh period and the first row on a period boundary.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from ._common import (STATE_PAIRS, check_samples_per_period, grid_dt, period_offset,
                      periods_matrix, require_columns)
from .periodicity import _as_points, find_period, halves_shift, monotone_trend

SETTLE_COLUMNS = ("delta_m", "x_p_m", "y_p_m")


def trim_transient(response: pd.DataFrame, samples_per_period: int,
                   transient_periods: int | None = None, *,
                   transient_fraction: float | None = None) -> pd.DataFrame:
    """Drop the start-up transient, keeping a whole number of mesh periods.

    Give exactly one of

    * ``transient_periods`` – number of whole mesh periods dropped from the start;
    * ``transient_fraction`` – fraction (0 <= f < 1) of the run's whole periods dropped,
      rounded *up* to a whole period (0.5 keeps the last half).

    Rows after the last complete period (e.g. a closing sample at t = n·T) are dropped
    too, so the result has ``n_kept * samples_per_period`` rows, starts on a period
    boundary and spans exactly ``n_kept`` periods: the record an FFT needs to be
    leakage-free at mesh harmonics.  The index is reset; columns are unchanged.
    """
    spp = check_samples_per_period(samples_per_period)
    require_columns(response, ["t_s"])
    t = response["t_s"].to_numpy(dtype=float)
    period_offset(t[0], grid_dt(t) * spp)  # the cut below is only on boundaries if t0 is
    n_total = len(response) // spp
    if (transient_periods is None) == (transient_fraction is None):
        raise ValueError("give exactly one of transient_periods or transient_fraction")
    if transient_periods is not None:
        drop = int(transient_periods)
        if drop != transient_periods or drop < 0:
            raise ValueError("transient_periods must be a non-negative integer")
    else:
        if not 0.0 <= transient_fraction < 1.0:
            raise ValueError("transient_fraction must be in [0, 1)")
        drop = math.ceil(transient_fraction * n_total - 1e-9)
    if drop >= n_total:
        raise ValueError(f"dropping {drop} periods leaves nothing of {n_total} whole periods")
    steady = response.iloc[drop * spp:n_total * spp]
    return steady.reset_index(drop=True)


def check_settled(steady: pd.DataFrame, samples_per_period: int,
                  columns=SETTLE_COLUMNS, tol_rel: float = 1e-3,
                  aperiodic_tol_rel: float = 0.05, abs_floor: float = 1e-12,
                  max_period: int = 8) -> tuple[bool, dict[str, float]]:
    """Is the kept record stationary?  Returns ``(settled, drift)``.

    For each column (default δ, x_p, y_p; units of the column) the whole-period record is
    split into a first and a second half of equal length and three shifts are measured:

    * ``{col}_mean_drift`` – change of the period-averaged mean between halves;
    * ``{col}_p2p_drift``  – change of the mean per-period peak-to-peak between halves;
    * ``{col}_poincare_drift`` – change of the mean Poincaré value between halves
      (for a periodic response the largest |P[k+n] - P[k]| over the whole record instead,
      i.e. how far successive Poincaré points of the orbit still move).

    Tolerance ``{col}_tol`` = ``max(tol_rel * p2p, abs_floor)`` with ``tol_rel`` = 1e-3
    of the record's peak-to-peak and ``abs_floor`` in the column's unit (1e-12 m).

    * If the second half is period-n (n <= max_period, repeating within the tolerance)
      the half lengths are multiples of n and every shift must be <= tol.
    * A non-periodic response (chaos, torus) fluctuates between halves even when
      stationary, so a shift above tol only counts if the statistic also moves
      monotonically across 10 equal segments (:func:`monotone_trend`, <= 1 inversion:
      chance 5.5e-6 for a stationary random sequence) — or if it exceeds
      ``aperiodic_tol_rel * p2p`` (5 %) regardless of trend.

    ``{col}_period`` is the period found in the second half (0 = none; detected from
    the Poincaré value and the per-period mean and p2p together), ``{col}_ok`` the
    verdict for that column.  Fewer than 4 periods cannot be judged and count as not
    settled.
    """
    spp = check_samples_per_period(samples_per_period)
    require_columns(steady, list(columns))
    per_period = {}
    for col in columns:
        x = periods_matrix(steady[col].to_numpy(dtype=float), spp)
        per_period[col] = (x[:, 0], x.mean(axis=1), x.min(axis=1), x.max(axis=1))
    return check_settled_periods(per_period, tol_rel, aperiodic_tol_rel, abs_floor, max_period)


def check_settled_periods(per_period: dict, tol_rel: float = 1e-3, aperiodic_tol_rel: float = 0.05,
                          abs_floor: float = 1e-12, max_period: int = 8) -> tuple[bool, dict[str, float]]:
    """The settle check of :func:`check_settled` on per-period statistics.

    ``per_period`` maps a column name to four arrays over the kept mesh periods
    (one value each, in the column's unit): the Poincaré value at the period's
    start, the period's mean, minimum and maximum. :func:`check_settled` passes
    the sampled ones; :func:`coatgear.analysis.analyse_run` the exact ones of the
    dense output (``dynamics.simulate.run``), so the verdict does not depend on the
    output grid. Returns ``(settled, drift)`` with the keys of :func:`check_settled`.
    """
    drift: dict[str, float] = {}
    settled = True
    for col, (poinc, mean, lo, hi) in per_period.items():
        poinc, mean = np.asarray(poinc, dtype=float), np.asarray(mean, dtype=float)
        lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
        n_per = poinc.size
        p2p_all = float(hi.max() - lo.min()) if n_per else 0.0
        p2p = hi - lo
        # the period is found from the return value *and* the per-period mean and p2p: a
        # sine-phased f/2 component is invisible at t = nT but changes every other period
        per_stats = np.column_stack([poinc, mean, p2p])
        period = 0
        if n_per >= 4:
            period, _ = find_period(per_stats[n_per // 2:], p2p_all, tol_rel, abs_floor, max_period)
        step = max(period, 1)
        n_half = (n_per // 2) // step * step
        tol = max(tol_rel * p2p_all, abs_floor)
        stats = {"mean_drift": mean, "p2p_drift": p2p, "poincare_drift": poinc}
        ok = n_half >= 2
        for key, values in stats.items():
            if n_half < 2:
                shift = np.inf
            elif key == "poincare_drift" and period:
                # a periodic orbit: successive returns must repeat over the whole record
                shift = float(np.max(np.abs(poinc[period:] - poinc[:-period])))
            else:
                shift = halves_shift(values, n_half)
            drift[f"{col}_{key}"] = shift
            if period or shift > aperiodic_tol_rel * p2p_all:
                ok &= shift <= tol
            else:
                ok &= shift <= tol or not monotone_trend(values)
        drift[f"{col}_tol"] = tol
        drift[f"{col}_period"] = period
        drift[f"{col}_ok"] = bool(ok)
        settled &= ok
    return bool(settled), drift


def poincare(steady: pd.DataFrame, samples_per_period: int, bases=None) -> pd.DataFrame:
    """Stroboscopic Poincaré section: one row per mesh period, at the period's start.

    Takes rows 0, spp, 2·spp, … (``steady`` must start on a period boundary), so the
    sample times are exact multiples of the mesh period T = spp·dt — no interpolation.
    Columns: ``n`` (int64, mesh-period index counted from t = 0), ``t_s`` (s), then the
    (displacement m, velocity m/s) pair of each coordinate in ``bases`` (default all of
    x_p, y_p, x_g, y_g, u, delta present), e.g. ``delta_m``, ``delta_dot_m_per_s``.
    """
    spp = check_samples_per_period(samples_per_period)
    require_columns(steady, ["t_s"])
    if bases is None:
        bases = [b for b, pair in STATE_PAIRS.items() if all(c in steady for c in pair)]
    cols = [c for b in bases for c in STATE_PAIRS[b]]
    require_columns(steady, cols)
    t = steady["t_s"].to_numpy(dtype=float)
    period_s = grid_dt(t) * spp
    n0 = period_offset(t[0], period_s)
    rows = steady.iloc[::spp]
    out = {"n": np.arange(n0, n0 + len(rows), dtype=np.int64),
           "t_s": rows["t_s"].to_numpy(dtype=float)}
    for c in cols:
        out[c] = rows[c].to_numpy(dtype=float)
    return pd.DataFrame(out)


def poincare_points(section: pd.DataFrame, base: str) -> np.ndarray:
    """(n_periods, 2) array of (displacement m, velocity m/s) of one coordinate."""
    return _as_points(section[list(STATE_PAIRS[base])].to_numpy(dtype=float))


def phase_portrait(steady: pd.DataFrame, bases=("x_p", "y_p", "delta"),
                   max_points: int | None = None) -> pd.DataFrame:
    """Tidy phase-portrait data: one row per (coordinate, sample).

    Columns ``coordinate`` (str, e.g. 'delta'), ``t_s`` (s), ``displacement_m`` (m),
    ``velocity_m_per_s`` (m/s).  With ``max_points`` every k-th sample is kept,
    k = ceil(n_rows / max_points), the same rows for every coordinate.
    """
    require_columns(steady, ["t_s"] + [c for b in bases for c in STATE_PAIRS[b]])
    stride = 1 if not max_points else max(1, math.ceil(len(steady) / max_points))
    rows = steady.iloc[::stride]
    parts = [pd.DataFrame({"coordinate": b,
                           "t_s": rows["t_s"].to_numpy(dtype=float),
                           "displacement_m": rows[STATE_PAIRS[b][0]].to_numpy(dtype=float),
                           "velocity_m_per_s": rows[STATE_PAIRS[b][1]].to_numpy(dtype=float)})
             for b in bases]
    return pd.concat(parts, ignore_index=True)
