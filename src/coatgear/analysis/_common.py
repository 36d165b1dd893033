"""Shared column names, units and grid validation for the analysis stage."""

from __future__ import annotations

import numpy as np
import pandas as pd

#: Units of the response columns written by the dynamics stage (SI).
RESPONSE_UNITS: dict[str, str] = {
    "t_s": "s", "mesh_phase": "1",
    "M_fric_pinion_Nm": "N*m", "M_fric_gear_Nm": "N*m",
    "x_p_m": "m", "y_p_m": "m", "x_g_m": "m", "y_g_m": "m", "u_m": "m",
    "x_p_dot_m_per_s": "m/s", "y_p_dot_m_per_s": "m/s", "x_g_dot_m_per_s": "m/s",
    "y_g_dot_m_per_s": "m/s", "u_dot_m_per_s": "m/s",
    "delta_m": "m", "delta_dot_m_per_s": "m/s", "f_delta_m": "m", "e_m": "m",
    "W_N": "N", "W_pair0_N": "N", "W_pair1_N": "N", "F_fric_N": "N", "mu_pair0": "1", "mu_pair1": "1",
    "k_mesh_N_per_m": "N/m", "n_pairs": "1", "contact_state": "1",
    # the per-pair mesh model's (dynamics.simulate.PER_PAIR_UNITS)
    "W_pairm1_N": "N", "mu_pairm1": "1", "g_pair0_m": "m", "g_pair1_m": "m", "g_pairm1_m": "m", "contact_pair0": "1",
    "contact_pair1": "1", "contact_pairm1": "1", "n_pairs_contact": "1",
}

#: Coordinates with a (displacement, velocity) pair: base -> (disp column, velocity column).
STATE_PAIRS: dict[str, tuple[str, str]] = {
    b: (f"{b}_m", f"{b}_dot_m_per_s") for b in ("x_p", "y_p", "x_g", "y_g", "u", "delta")
}

#: Grid spacing may differ from the mean by this relative amount (time is float, t = i*dt).
GRID_RTOL = 1e-6


def grid_dt(t_s: np.ndarray) -> float:
    """Sample spacing (s) of a uniform time grid; raises if the grid is not uniform."""
    t_s = np.asarray(t_s, dtype=float)
    if t_s.size < 2:
        raise ValueError("need at least two samples to define a time grid")
    steps = np.diff(t_s)
    dt = (t_s[-1] - t_s[0]) / (t_s.size - 1)
    if dt <= 0 or np.max(np.abs(steps - dt)) > GRID_RTOL * dt:
        raise ValueError("t_s is not a uniform, increasing grid")
    return float(dt)


def period_offset(t0_s: float, period_s: float) -> int:
    """Index of the mesh period that starts at *t0_s*; raises if t0 is not on a boundary."""
    k = t0_s / period_s
    n = int(round(k))
    # the boundary test is relative to one sample (period/spp is unknown here: use 1e-6 period)
    if abs(k - n) > 1e-6:
        raise ValueError(f"first sample t={t0_s!r} s is not on a mesh-period boundary")
    return n


def check_samples_per_period(samples_per_period: int) -> int:
    """Validate the integer number of samples per mesh period."""
    spp = int(samples_per_period)
    if spp != samples_per_period or spp < 2:
        raise ValueError("samples_per_period must be an integer >= 2")
    return spp


def periods_matrix(values: np.ndarray, samples_per_period: int) -> np.ndarray:
    """Reshape a whole-period record into (n_periods, samples_per_period)."""
    values = np.asarray(values, dtype=float)
    if values.size % samples_per_period:
        raise ValueError("record is not a whole number of mesh periods")
    return values.reshape(-1, samples_per_period)


def require_columns(df: pd.DataFrame, columns) -> None:
    """Raise a clear error naming the missing columns."""
    missing = [c for c in columns if c not in df.columns]
    if missing:
        raise KeyError(f"response is missing columns: {missing}")


_EXACT_UNITS = {
    "f_nat_1_Hz": "Hz", "f_nat_2_Hz": "Hz", "f_nat_3_Hz": "Hz", "f_damped_1_Hz": "Hz", "zeta_damped_1": "1",
    "f_frf_peak_Hz": "Hz",
    "n": "1", "freq_Hz": "Hz", "mesh_order": "1", "samples_per_period": "1",
    "mesh_frequency_Hz": "Hz", "n_periods": "mesh periods", "t_start_s": "s", "t_end_s": "s",
    "nominal_force_N": "N", "dynamic_factor": "1", "W_mean_over_nominal": "1",
    "frac_teeth_apart": "1", "frac_back_contact": "1", "frac_double_contact": "1",
    "transient_periods_dropped": "mesh periods",
    "friction_power_W": "W", "friction_loss_percent": "%",
    "settled": "1", "exact_statistics": "1", "backlash_events": "1", "coordinate": "", "displacement_m": "m", "velocity_m_per_s": "m/s",
    # where the metrics came from (coatgear.analysis.orbit): the orbit's period, Newton, Floquet multipliers
    "metrics_source": "", "metrics_source_reason": "", "orbit_period": "mesh periods", "orbit_newton_iterations": "1",
    "orbit_residual": "1", "orbit_stability": "", "floquet_mu_abs_max": "1",
    **{f"floquet_mu_{i}_{part}": "1" for i in range(1, 11) for part in ("re", "im")},
}
# suffix rules go before the prefix rule: 'delta_m_peak1_order' is an order, not metres
_SUFFIX_UNITS = (("_ok", "1"), ("_periodicity", ""), ("_divergence_per_period", "1/period"),
                 ("_line_fraction", "1"), ("_period", "mesh periods"), ("_order", "1"))


def column_unit(name: str) -> str:
    """Unit of any analysis-product column ('' for text labels, '1' for dimensionless).

    Derived columns inherit the unit of the response column they start with
    (``delta_m_p2p`` → m, ``W_N_amp`` → N, ``settle_y_p_m_tol`` → m).
    """
    if name.endswith("_unc"):  # a numerical uncertainty has its metric's unit
        return column_unit(name.removesuffix("_unc"))
    if name in _EXACT_UNITS:
        return _EXACT_UNITS[name]
    if name in RESPONSE_UNITS:
        return RESPONSE_UNITS[name]
    for suffix, unit in _SUFFIX_UNITS:
        if name.endswith(suffix):
            return unit
    bare = name.removeprefix("settle_")
    # longest matching prefix: 'delta_dot_m_per_s_x' must not match 'delta_m'
    for base in sorted(RESPONSE_UNITS, key=len, reverse=True):
        if bare.startswith(base + "_"):
            return RESPONSE_UNITS[base]
    raise KeyError(f"no unit known for column {name!r}")
