"""Entry point: response table -> steady, Poincaré, spectrum and metrics products."""

from __future__ import annotations


import pandas as pd

from ._common import check_samples_per_period, column_unit, grid_dt
from .metrics import metrics
from .spectrum import spectrum_table
from .steady import poincare, trim_transient
from .summary import analyse_run

PRODUCTS = ("steady", "poincare", "spectrum", "metrics")

DESCRIPTIONS = {
    "steady": "response after the start-up transient, whole mesh periods only",
    "poincare": "stroboscopic Poincare section, one row per mesh period at its start",
    "spectrum": "single-sided zero-to-peak amplitude spectra over whole mesh periods, "
                "mean removed, rectangular window",
    "metrics": "one-row summary: statistics, dynamic factor, contact fractions, "
               "harmonics of delta, settle check, periodicity labels",
}


def analyse_response(response: pd.DataFrame, samples_per_period: int,
                     mesh_frequency_Hz: float, nominal_force_N: float,
                     transient_periods: int | None = None, *,
                     transient_fraction: float | None = None,
                     spectrum_max_order: float | None = None,
                     settle_kwargs: dict | None = None,
                     periodicity_kwargs: dict | None = None,
                     periods: pd.DataFrame | None = None,
                     section: pd.DataFrame | None = None) -> dict[str, pd.DataFrame]:
    """Analyse a dynamics-stage response; returns {'steady','poincare','spectrum','metrics'}.

    ``mesh_frequency_Hz`` must equal 1/(samples_per_period·dt) of the response grid (it is
    checked, relative 1e-6).  ``nominal_force_N`` is the static normal mesh force (N).
    One of ``transient_periods`` (whole periods dropped) or ``transient_fraction``
    (fraction of the run dropped, rounded up to whole periods) selects the steady part.
    ``spectrum_max_order`` truncates the spectrum table (default: up to Nyquist).

    ``periods`` and ``section`` — the exact per-period statistics and Poincaré states of
    :func:`coatgear.dynamics.simulate.run` for this response — make the metrics row the
    one of :func:`coatgear.analysis.analyse_run` (extrema on the dense output, exact
    means, RMS and contact fractions: independent of ``samples_per_period``; the same
    function a sweep point calls) and the ``poincare`` product the exact section.
    Without them the metrics are computed from the samples (:func:`metrics`).
    """
    spp = check_samples_per_period(samples_per_period)
    dt = grid_dt(response["t_s"].to_numpy(dtype=float))
    if abs(mesh_frequency_Hz * dt * spp - 1.0) > 1e-6:
        raise ValueError(f"mesh_frequency_Hz={mesh_frequency_Hz} does not match the grid "
                         f"(1/(spp*dt) = {1.0 / (spp * dt)} Hz)")
    steady = trim_transient(response, spp, transient_periods, transient_fraction=transient_fraction)
    dropped = int(round((steady["t_s"].iloc[0] - response["t_s"].iloc[0]) / (dt * spp)))
    spectrum = spectrum_table(steady, dt, mesh_frequency_Hz, max_order=spectrum_max_order)
    if periods is not None:
        if section is None:
            raise ValueError("periods given without the section of the same run")
        n_kept = len(steady) // spp
        row = analyse_run(periods, section, mesh_frequency_Hz, nominal_force_N, dropped, n_kept, steady=steady,
                          samples_per_period=spp, settle_kwargs=settle_kwargs,
                          periodicity_kwargs=periodicity_kwargs)
        kept = section[(section["n"] >= dropped) & (section["n"] < dropped + n_kept)]
        return {"steady": steady, "poincare": kept.reset_index(drop=True), "spectrum": spectrum,
                "metrics": pd.DataFrame([row])}
    section = poincare(steady, spp)
    summary = metrics(steady, spp, mesh_frequency_Hz, nominal_force_N, section=section,
                      settle_kwargs=settle_kwargs, periodicity_kwargs=periodicity_kwargs)
    summary.insert(3, "transient_periods_dropped", dropped)
    return {"steady": steady, "poincare": section, "spectrum": spectrum, "metrics": summary}


def product_units(df: pd.DataFrame) -> dict[str, str]:
    """Unit of every column of a product table."""
    return {c: column_unit(c) for c in df.columns}
