"""Numerical uncertainty of the metrics of a run (for the report's verdicts).

The exact statistics (:mod:`coatgear.analysis.summary`) remove the output grid
from the error budget; what is left is the integration error. It is estimated
the usual way for an adaptive method with tolerance proportionality (Hairer,
Nørsett & Wanner, *Solving ODEs I*, §II.4): re-run at a tenth of the tolerance and
take the change of each metric, |m(rtol) − m(rtol/10)|, which bounds the error of
m(rtol) when the global error falls with the tolerance (tested in
tests/test_dynamics.py::test_convergence_with_tolerance). To that is added the
level of the local error the controller admits per step — atol_i + rtol·|m|,
atol the kernel's absolute tolerance of the signal's unit — which is what the
dense output between step ends (order 4, Shampine 1986) and the extremum search
on it can be off by, even where two runs happen to agree.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from .summary import STAT_COLUMNS, analyse_run, transient_periods_of

#: The metrics an uncertainty is given for: the statistics of every signal, the force ratios and fractions.
UNCERTAINTY_METRICS = tuple(f"{c}_{s}" for c in STAT_COLUMNS for s in ("mean", "min", "max", "p2p", "rms")) + (
    "dynamic_factor", "W_mean_over_nominal", "frac_teeth_apart", "frac_back_contact", "frac_double_contact")


def _run_row(table, geom, params, solver, d, y0):
    from ..dynamics.simulate import run

    r = run(table, geom, params, solver, case="uncertainty", y0=y0, stats_from_period=d, keep_response=False)
    m = r.meta
    return analyse_run(r.periods, r.section, m["mesh_frequency_Hz"], m["nominal_force_N"], d), m


def method_bound(metric: str, value: float, rtol: float, atol_m: float, atol_N: float,
                 nominal_force_N: float = 1.0) -> float:
    """Local-error level of one metric: atol of its unit + rtol·|value| (× 2 for a p2p: two extrema).

    ``atol_m`` for lengths (m), ``atol_N`` for forces (N); the force ratios use atol_N / W₀.
    """
    if metric.startswith("frac_"):
        return 1e-12  # event times are located to 1e-15 mesh periods
    if metric in ("dynamic_factor", "W_mean_over_nominal"):
        return atol_N / nominal_force_N + rtol * abs(value)
    atol = atol_N if metric.startswith("W_N") else atol_m
    bound = atol + rtol * abs(value)
    return 2.0 * bound if metric.endswith("_p2p") else bound


def metric_uncertainty(table, geom, params, solver, transient_periods: int | None = None, *,
                       transient_fraction: float | None = None, rtol_factor: float = 0.1,
                       y0: np.ndarray | None = None, row: dict | None = None,
                       return_rows: bool = False):
    """Absolute numerical uncertainty of each metric in :data:`UNCERTAINTY_METRICS` (metric → value, its unit).

    Runs the case (stiffness ``table``, ``geom``, ``params``, ``solver``; ``y0`` as in
    ``simulate``) at ``solver.rtol`` — unless its metrics ``row`` from
    :func:`~coatgear.analysis.analyse_run` over the same window is given — and at
    ``rtol_factor``·rtol, and returns |Δ| + :func:`method_bound` per metric. The
    window is the periods after ``transient_periods`` (or ``transient_fraction`` of
    the span, rounded up). With ``return_rows`` also the two metric rows.
    """
    from ..dynamics.params import P_ATOL_V, P_ATOL_X, P_CM, pack
    from ..dynamics.simulate import default_span_mesh_periods

    n_total = solver.span_mesh_periods or default_span_mesh_periods(geom, params)
    d = transient_periods_of(n_total, transient_periods, transient_fraction)
    if row is None:
        row, _ = _run_row(table, geom, params, solver, d, y0)
    fine, meta = _run_row(table, geom, params, replace(solver, rtol=solver.rtol * rtol_factor), d, y0)
    p, _ = pack(geom, params, solver, table)
    atol_m = p[P_ATOL_X]
    atol_N = float(table["k_mesh_N_per_m"].mean()) * p[P_ATOL_X] + p[P_CM] * p[P_ATOL_V]
    w0 = meta["nominal_force_N"]
    out = {}
    for key in UNCERTAINTY_METRICS:
        a, b = float(row[key]), float(fine[key])
        bound = method_bound(key, a, solver.rtol, atol_m, atol_N, w0)
        out[key] = abs(a - b) + bound
    return (out, row, fine) if return_rows else out


def uncertainty_columns(uncertainty: dict) -> dict:
    """{metric: u} → {``<metric>_unc``: u}: the summary/claims convention (an absolute value, the metric's unit)."""
    return {f"{k}_unc": float(v) for k, v in uncertainty.items()}
