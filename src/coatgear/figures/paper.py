"""The paper's figures (Figs. 5–13) and a metrics summary, from plain DataFrames.

Every function takes plain DataFrames (a dict ``label -> DataFrame`` for overlays) and an
output path *stem*, writes ``<stem>.png`` and ``<stem>.svg`` through :func:`.style.render`
and returns the list of paths written.  No physics is computed here beyond unit scaling
(m → µm, m/s → mm/s, N/m → 10⁸ N/m) and tiling a periodic stiffness table over mesh periods.
"""

from __future__ import annotations

from pathlib import Path
from typing import Mapping, Sequence

import numpy as np
import pandas as pd

from .style import (COLORS, DOUBLE_COLUMN_IN, SIGNAL_LABELS, SINGLE_COLUMN_IN, display_scale, iso_value, last_periods, legend_below, line_style, mesh_period_s, panel_letter, render, require, signal_columns, tiled_stiffness)


# --------------------------------------------------------------------------- stiffness figures
def fig5_stiffness_validation(tables: Mapping[str, pd.DataFrame], iso, ingested: Mapping[str, pd.DataFrame] | None,
                              stem, n_periods: int = 2) -> list[Path]:
    """Paper Fig. 5: built-in mesh stiffness vs pinion angle against ISO 6336-1 and ingested tables.

    ``tables``: built-in (uncoated) stiffness tables, name -> table; ``iso``: mapping (or
    :class:`~coatgear.stiffness.iso6336.IsoStiffness`) with ``c_prime_N_per_m`` (single-pair
    stiffness c′) and ``c_gamma_alpha_N_per_m`` (mean mesh stiffness c_γα); ``ingested``:
    external tables (FE, KISSsoft, …) overlaid with markers, or None.
    """
    c_prime = iso_value(iso, "c_prime_N_per_m")
    c_gamma = iso_value(iso, "c_gamma_alpha_N_per_m")
    scale, unit = display_scale("k_mesh_N_per_m")

    def draw(fig, axes):
        ax = axes[0, 0]
        i = 0
        for name, table in tables.items():
            x, k = tiled_stiffness(table, n_periods)
            ax.plot(x, k * scale, label=name, **line_style(i))
            i += 1
        for name, table in (ingested or {}).items():
            x, k = tiled_stiffness(table, n_periods)
            st = line_style(i)
            ax.plot(x, k * scale, label=f"{name} (ingested)", color=st["color"], linestyle="none",
                    marker="o", markerfacecolor="none", markersize=2.5, markeredgewidth=0.6)
            i += 1
        ax.axhline(c_gamma * scale, color="0.35", linestyle="--", linewidth=0.8,
                   label=r"ISO 6336-1 $c_{\gamma\alpha}$ (mean)")
        ax.axhline(c_prime * scale, color="0.35", linestyle=":", linewidth=0.8,
                   label=r"ISO 6336-1 $c'$ (single pair)")
        ax.set_xlabel("Pinion rotation angle (deg)")
        ax.set_ylabel(f"Mesh stiffness $k_m$ ({unit})")
        legend_below(fig, ax)

    return render(draw, SINGLE_COLUMN_IN, 3.0, stem)


def fig6_stiffness_by_coating(tables: Mapping[str, pd.DataFrame], labels: Mapping[str, str] | None,
                              stem, n_periods: int = 2) -> list[Path]:
    """Paper Fig. 6: mesh stiffness vs pinion angle over ``n_periods`` mesh periods, one line per case.

    ``labels``: case -> legend text (e.g. 'E_c = 105 GPa'); the case name if absent.
    """
    labels = dict(labels or {})
    scale, unit = display_scale("k_mesh_N_per_m")

    def draw(fig, axes):
        ax = axes[0, 0]
        for i, (case, table) in enumerate(tables.items()):
            x, k = tiled_stiffness(table, n_periods)
            ax.plot(x, k * scale, label=labels.get(case, case), **line_style(i))
        ax.set_xlabel("Pinion rotation angle (deg)")
        ax.set_ylabel(f"Mesh stiffness $k_m$ ({unit})")
        legend_below(fig, ax)

    return render(draw, SINGLE_COLUMN_IN, 3.0, stem)


# --------------------------------------------------------------------------- response figures
def _draw_time(ax, steady, cols, period_s, n_periods, ylab) -> None:
    win = last_periods(steady, n_periods, period_s)
    ax.plot(win[cols["t"]], win[cols["disp"]] * 1e6, color=COLORS[0])
    ax.set_xlabel("Time $t$ (s)")
    ax.set_ylabel(f"{ylab} (µm)")


PHASE_PERIODS = 32  # mesh periods of the phase portrait: every orbit up to period 8 closes 4 times
RASTER_POINTS = 20_000  # a line with more points is rasterised inside the SVG


def _draw_phase(ax, steady, cols, ylab, vlab, period_s) -> None:
    win = last_periods(steady, PHASE_PERIODS, period_s)
    ax.plot(win[cols["disp"]] * 1e6, win[cols["vel"]] * 1e3, color=COLORS[2], linewidth=0.4,
            rasterized=len(win) > RASTER_POINTS)
    ax.set_xlabel(f"{ylab} (µm)")
    ax.set_ylabel(f"{vlab} (mm/s)")


def _draw_poincare(ax, poincare, cols, ylab, vlab) -> None:
    ax.plot(poincare[cols["disp"]] * 1e6, poincare[cols["vel"]] * 1e3, linestyle="none",
            marker="o", markersize=2.0, color=COLORS[1])
    ax.set_xlabel(f"{ylab} (µm)")
    ax.set_ylabel(f"{vlab} (mm/s)")


def _mesh_frequency_note(spectrum, cols) -> str:
    """', f_m = … Hz' from the spectrum's freq_Hz / mesh_order, or '' if it has no freq_Hz."""
    if "freq_Hz" not in spectrum.columns:
        return ""
    order = spectrum[cols["order"]].to_numpy(dtype=float)
    freq = spectrum["freq_Hz"].to_numpy(dtype=float)
    nz = order > 0
    return f", $f_m$ = {float(np.median(freq[nz] / order[nz])):.4g} Hz" if nz.any() else ""


def _draw_spectrum(ax, spectrum, cols, ylab, max_order) -> None:
    spec = spectrum[spectrum[cols["order"]] <= max_order + 1e-9]
    ax.vlines(spec[cols["order"]], 0.0, spec[cols["amp"]] * 1e6, color=COLORS[0], linewidth=0.8)
    ax.set_xlim(0.0, max_order)
    ax.set_ylim(bottom=0.0)
    ax.set_xticks(np.arange(0, int(max_order) + 1))
    ax.set_xlabel(r"Frequency (mesh orders $f/f_m$)" + _mesh_frequency_note(spectrum, cols))
    ax.set_ylabel(f"Amplitude of {ylab.split(' ')[-1]} (µm)")


def four_panel(steady: pd.DataFrame, poincare: pd.DataFrame, spectrum: pd.DataFrame, signal: str,
               title: str | None, stem, window_periods: int = 10, max_order: float = 10.0) -> list[Path]:
    """Paper Figs. 7, 9, 11: (a) time history, (b) phase portrait, (c) Poincaré map, (d) spectrum.

    ``signal`` is 'x_p', 'y_p' or 'delta' (also 'x_g', 'y_g').  (a) shows the last
    ``window_periods`` mesh periods, (b) the last :data:`PHASE_PERIODS`, (c) the stroboscopic
    samples at whole mesh periods, (d) the zero-to-peak amplitude up to ``max_order``.
    """
    cols = signal_columns(signal)
    require(steady, [cols["t"], "mesh_phase", cols["disp"], cols["vel"]], "steady")
    require(poincare, [cols["disp"], cols["vel"]], "poincare")
    require(spectrum, [cols["order"], cols["amp"]], "spectrum")
    ylab, vlab = SIGNAL_LABELS[signal]
    period_s = mesh_period_s(steady)

    def draw(fig, axes):
        _draw_time(axes[0, 0], steady, cols, period_s, window_periods, ylab)
        _draw_phase(axes[0, 1], steady, cols, ylab, vlab, period_s)
        _draw_poincare(axes[1, 0], poincare, cols, ylab, vlab)
        # same window as the phase portrait: a period-1 section is one point, not a zoom on round-off
        axes[1, 0].set_xlim(axes[0, 1].get_xlim())
        axes[1, 0].set_ylim(axes[0, 1].get_ylim())
        _draw_spectrum(axes[1, 1], spectrum, cols, ylab, max_order)
        for ax, letter in zip(axes.flat, "abcd"):
            panel_letter(ax, letter)
        if title:
            fig.suptitle(title, fontsize=8.5)

    return render(draw, DOUBLE_COLUMN_IN, 5.0, stem, nrows=2, ncols=2)


def overlay_time(steady_by_case: Mapping[str, pd.DataFrame], column: str, ylabel: str, stem,
                 n_periods: int = 6, labels: Mapping[str, str] | None = None) -> list[Path]:
    """Paper Figs. 8, 10, 12, 13: one response column vs time for every case, last n_periods.

    ``column`` is any response column (``x_p_m``, ``y_p_m``, ``delta_m``, ``f_delta_m``,
    ``W_N`` …), shown in display units (µm, mm/s, N).  ``ylabel`` names the quantity; the
    unit is appended unless ``ylabel`` already ends with ')'.
    """
    labels = dict(labels or {})
    scale, unit = display_scale(column)
    label = ylabel if ylabel.rstrip().endswith(")") else f"{ylabel} ({unit})"

    def draw(fig, axes):
        ax = axes[0, 0]
        for i, (case, steady) in enumerate(steady_by_case.items()):
            require(steady, ["t_s", column], f"case {case!r}")
            win = last_periods(steady, n_periods, mesh_period_s(steady))
            ax.plot(win["t_s"], win[column] * scale, label=labels.get(case, case), **line_style(i))
        ax.set_xlabel("Time $t$ (s)")
        ax.set_ylabel(label)
        legend_below(fig, ax)

    return render(draw, SINGLE_COLUMN_IN, 3.0, stem)


def metrics_bars(summary: pd.DataFrame, stem, columns: Sequence[tuple[str, str]] = (
        ("delta_m_p2p", r"Peak-to-peak DTE $\delta$"), ("dynamic_factor", "Dynamic factor max $W$/$W_0$")),
                 label_column: str = "case", labels: Mapping[str, str] | None = None) -> list[Path]:
    """Bar charts of summary metrics across cases, one panel per (column, quantity label).

    ``summary`` has one row per case (``label_column`` names it); values are shown in
    display units (µm for ``*_m`` columns).
    """
    labels = dict(labels or {})
    require(summary, [label_column] + [c for c, _ in columns], "summary")
    names = [labels.get(str(c), str(c)) for c in summary[label_column]]

    def draw(fig, axes):
        for ax, (col, qty) in zip(axes.flat, columns):
            scale, unit = display_scale(col)
            values = summary[col].to_numpy(dtype=float) * scale
            ax.bar(np.arange(len(values)), values, color=[COLORS[i % len(COLORS)] for i in range(len(values))],
                   width=0.6)
            ax.set_xticks(np.arange(len(values)), names, rotation=30, ha="right")
            ax.set_ylabel(qty if unit == "1" else f"{qty} ({unit})")
            ax.grid(axis="x", visible=False)

    return render(draw, DOUBLE_COLUMN_IN if len(columns) > 1 else SINGLE_COLUMN_IN, 2.4, stem,
                   nrows=1, ncols=len(columns))
