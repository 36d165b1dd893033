"""The paper's figures (Figs. 5–13) and a metrics summary, from plain DataFrames.

Every function takes plain DataFrames (a dict ``label -> DataFrame`` for overlays) and an
output path *stem*, writes ``<stem>.png`` and ``<stem>.svg`` through :func:`.style.render`
and returns the list of paths written.  No physics is computed here beyond unit scaling
(m → µm, m/s → mm/s, N/m → N/µm) and tiling a periodic stiffness table over mesh periods.
"""

from __future__ import annotations

import re

from pathlib import Path
from typing import Mapping, Sequence

import numpy as np
import pandas as pd

from ..numbers import format_percent
from .style import (COLORS, DOUBLE_COLUMN_IN, SIGNAL_LABELS, SINGLE_COLUMN_IN, case_label, difference_limits,
                    display_scale, iso_value, last_periods, legend_below, line_style, mesh_period_s, panel_letter,
                    render, require, signal_columns, tiled_stiffness)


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
        # the ISO lines are references, not data: keep them inside the axes with a margin
        lo, hi = ax.get_ylim()
        span = max(hi, c_gamma * scale, c_prime * scale) - min(lo, c_gamma * scale, c_prime * scale)
        ax.set_ylim(min(lo, min(c_gamma, c_prime) * scale - 0.04 * span),
                    max(hi, max(c_gamma, c_prime) * scale + 0.04 * span))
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
            ax.plot(x, k * scale, label=case_label(labels.get(case, case)), **line_style(i))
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
RASTER_POINTS = 2_000  # a line with more points is rasterised inside the SVG (file size)
#: Points drawn per output sample in the phase portrait (64 samples per period -> 512 points).
PORTRAIT_REFINE = 8


def dense_portrait(t_s: np.ndarray, disp: np.ndarray, vel: np.ndarray,
                   refine: int = PORTRAIT_REFINE) -> tuple[np.ndarray, np.ndarray]:
    """(displacement, velocity) of a phase portrait refined between the response samples.

    The samples are points of the integrator's continuous solution at t_k = k T/N; the
    displacement between them is the cubic Hermite interpolant on (x_k, ẋ_k), exact slopes
    from the response itself (third order, C¹), and the velocity a modified-Akima
    interpolant (no overshoot where contact is lost or regained and the acceleration
    jumps). The curve passes through every sample; with N = 64 and ``refine`` = 8 the
    drawn polygon has 512 sides per mesh period, below the line width. Interpolation cannot
    add what the samples miss: a feature narrower than T/N (the velocity ringing at a
    contact change) is drawn as wide as one sample interval; a finer portrait needs a larger
    ``solver.samples_per_mesh_period``. Tested against the response's own samples (every
    second sample left out and interpolated from the others), modified Akima is the best
    of cubic spline, PCHIP and Akima: at 32 samples per period 90 % of the points within
    0.1–0.2 % of the velocity's peak-to-peak, against 0.5–1.6 % for straight lines.
    """
    from scipy.interpolate import Akima1DInterpolator, CubicHermiteSpline

    t = np.asarray(t_s, dtype=float)
    if t.size < 4 or refine <= 1:
        return np.asarray(disp, dtype=float), np.asarray(vel, dtype=float)
    fine = np.linspace(t[0], t[-1], (t.size - 1) * refine + 1)
    x = CubicHermiteSpline(t, disp, vel)(fine)
    v = Akima1DInterpolator(t, vel, method="makima")(fine)
    return x, v


def _draw_phase(ax, steady, cols, ylab, vlab, period_s) -> None:
    win = last_periods(steady, PHASE_PERIODS, period_s)
    x, v = dense_portrait(win[cols["t"]].to_numpy(dtype=float), win[cols["disp"]].to_numpy(dtype=float),
                          win[cols["vel"]].to_numpy(dtype=float))
    ax.plot(x * 1e6, v * 1e3, color=COLORS[2], linewidth=0.4, rasterized=x.size > RASTER_POINTS)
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
    ax.vlines(spec[cols["order"]], 0.0, spec[cols["amp"]] * 1e6, color=COLORS[0], linewidth=0.8,
              rasterized=len(spec) > RASTER_POINTS)  # thousands of bins: one image, not one path each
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


def _window(steady: pd.DataFrame, column: str, n_periods: int, what: str) -> pd.DataFrame:
    require(steady, ["t_s", "mesh_phase", column], what)
    return last_periods(steady, n_periods, mesh_period_s(steady))


def overlay_time(steady_by_case: Mapping[str, pd.DataFrame], column: str, ylabel: str, stem,
                 n_periods: int = 6, labels: Mapping[str, str] | None = None,
                 reference: str | None = None, reference_text: str | None = None) -> list[Path]:
    """Paper Figs. 8, 10, 12, 13: one response column vs time for every case, last n_periods.

    ``column`` is any response column (``x_p_m``, ``y_p_m``, ``delta_m``, ``f_delta_m``,
    ``W_N`` …), shown in display units (µm, mm/s, N).  ``ylabel`` names the quantity; the
    unit is appended unless ``ylabel`` already ends with ')'.  Cases are drawn in the
    order given (the stage orders them by coating modulus, then thickness).

    With ``reference`` (a key of ``steady_by_case``) a second panel shows every other case's
    difference from it, x(t) − x_ref(t), on the reference's samples (the others linearly
    interpolated there when their grids differ), against the mesh phase: the window's periods
    folded onto one (a steady period-1 difference is then one curve, not a band of ringing
    across six periods), in the same unit on the left axis and in %
    of the reference's peak-to-peak over the window on the right.  The axis spans at least
    ±1 % (:data:`.style.MIN_DIFFERENCE_PCT`), so a 1 % change is plainly visible and
    round-off is not magnified.  ``reference_text`` names the reference in the panel's
    label (default: its label).
    """
    labels = dict(labels or {})
    scale, unit = display_scale(column)
    label = ylabel if ylabel.rstrip().endswith(")") else f"{ylabel} ({unit})"
    windows = {case: _window(steady, column, n_periods, f"case {case!r}") for case, steady in steady_by_case.items()}
    differences = reference is not None and reference in windows and len(windows) > 1
    if reference is not None and reference not in windows:
        raise ValueError(f"reference case {reference!r} is not among the cases {sorted(windows)}")

    def draw(fig, axes):
        from matplotlib.ticker import MaxNLocator

        ax = axes[0, 0]
        for i, (case, win) in enumerate(windows.items()):
            ax.plot(win["t_s"], win[column] * scale, label=case_label(labels.get(case, case)), **line_style(i))
        ax.set_ylabel(label)
        legend_below(fig, ax)
        if not differences:
            ax.set_xlabel("Time $t$ (s)")
            ax.xaxis.set_major_locator(MaxNLocator(nbins=4))
            return
        ax.set_xlabel("Time $t$ (s)")
        ax.xaxis.set_major_locator(MaxNLocator(nbins=4))  # four ticks: 1.9850 … 2.0000 in a row crowded the axis
        panel_letter(ax, "a")
        dax = axes[1, 0]
        ref = windows[reference]
        t_ref = ref["t_s"].to_numpy(dtype=float)
        x_ref = ref[column].to_numpy(dtype=float)
        phase = ref["mesh_phase"].to_numpy(dtype=float)
        # the window's periods folded onto one mesh period: the steady differences ring at several
        # mesh orders, and six periods of that side by side read as a solid band
        wraps = np.flatnonzero(np.diff(phase) < 0) + 1
        p2p = float(np.ptp(x_ref)) or float(np.max(np.abs(x_ref))) or 1.0
        diffs = []
        for i, (case, win) in enumerate(windows.items()):
            if case == reference:
                dax.axhline(0.0, zorder=1.5, **line_style(i))
                continue
            x = np.interp(t_ref, win["t_s"].to_numpy(dtype=float), win[column].to_numpy(dtype=float))
            diffs.append(x - x_ref)
            dax.plot(np.insert(phase, wraps, np.nan), np.insert((x - x_ref) * scale, wraps, np.nan),
                     **line_style(i))
        lo, hi = difference_limits(np.concatenate(diffs), p2p)
        dax.set_ylim(lo * scale, hi * scale)
        dax.set_xlim(0.0, 1.0)
        name = reference_text or case_label(labels.get(reference, reference))
        dax.set_ylabel(f"Difference from\n{name} ({unit})", fontsize=6.5)
        pct = dax.secondary_yaxis("right", functions=(lambda y: 100.0 * y / (p2p * scale),
                                                      lambda q: q * p2p * scale / 100.0))
        pct.set_ylabel("% of its peak-to-peak", fontsize=6.5)
        pct.tick_params(labelsize=6.5, direction="in")
        dax.set_xlabel(f"Mesh phase $t/T_m$ (the {n_periods} periods of (a) overlaid)")
        panel_letter(dax, "b")

    if not differences:
        return render(draw, SINGLE_COLUMN_IN, 3.0, stem)
    return render_two_rows(draw, stem)


def render_two_rows(draw, stem) -> list[Path]:
    """A single-column figure with a main panel and a shorter difference panel under it."""
    def framed(fig, axes):
        axes[0, 0].get_gridspec().set_height_ratios([1.6, 1.0])
        draw(fig, axes)

    return render(framed, SINGLE_COLUMN_IN, 4.3, stem, nrows=2)


#: The metrics of the summary figure (Fig. 14): the paper's amplitudes and the dynamic factor.
SUMMARY_METRICS = (("delta_m_p2p", r"DTE $\delta$, peak-to-peak"), ("x_p_m_p2p", r"$x_p$, peak-to-peak"),
                   ("y_p_m_p2p", r"$y_p$, peak-to-peak"), ("dynamic_factor", r"Dynamic factor $W_{max}/W_0$"))


# raw ("E_c = 105 GPa") or as style.case_label typesets it ("$E_\mathrm{c}$ = 105 GPa")
_E_C = r"(?:E_c|\$E_\\mathrm\{c\}\$)"
_UNCOATED_LABEL = re.compile(r"^\s*(uncoated\b|" + _E_C + r"\s*=\s*E_s\b|\$E_\\mathrm\{c\}=E_\\mathrm\{s\}\$)")
_MODULUS_LABEL = re.compile(r"^\s*" + _E_C + r"\s*=\s*")


def short_case_label(label: str, width: int = 12) -> str:
    """A case's label short enough for a tick under a narrow panel: 'E_c = 105 GPa' -> '105 GPa',
    'E_c = E_s = 210 GPa' -> 'uncoated'; anything longer is cut with '…' (the legend has it whole)."""
    text = "uncoated" if _UNCOATED_LABEL.match(label) and "," not in label else _MODULUS_LABEL.sub("", label)
    if _UNCOATED_LABEL.match(text):
        text = "uncoated" + text[text.index(","):] if "," in text else "uncoated"
    if len(text) <= width:
        return text
    cut = text[:width - 1]
    return (cut.replace("$", "") if cut.count("$") % 2 else cut) + "…"  # never an unclosed $…$


def short_case_labels(labels: Sequence[str], width: int = 12) -> list[str]:
    """Tick labels of several cases: the parts (", "-separated) all labels share are left out, so the
    ticks show what differs ('uncoated' and 'uncoated, 3000 rpm' -> 'uncoated', '3000 rpm');
    then :func:`short_case_label`. The typeset uncoated label 'uncoated (a, b)' counts as the parts
    'uncoated', 'a', 'b' ('modified, 105 GPa' and 'uncoated (modified, 210 GPa)' -> '105 GPa', 'uncoated')."""
    def split(label: str) -> list[str]:
        m = re.fullmatch(r"uncoated \((.*)\)", label)
        if m is None:
            return [q.strip() for q in label.split(",")]
        inner = [q.strip() for q in m.group(1).split(",")]
        return ["uncoated"] + [q for q in inner if not _UNCOATED_LABEL.match(q)]  # E_c = E_s is 'uncoated'

    parts = [split(str(label)) for label in labels]
    common = set(parts[0]).intersection(*parts[1:]) if len(parts) > 1 else set()
    out = []
    for label, ps in zip(labels, parts):
        rest = [q for q in ps if q not in common]
        out.append(short_case_label(", ".join(rest) if rest else ps[0], width))
    return out


def metrics_bars(summary: pd.DataFrame, stem, columns: Sequence[tuple[str, str]] = SUMMARY_METRICS,
                 label_column: str = "case", labels: Mapping[str, str] | None = None,
                 reference: str | None = None, reference_text: str | None = None,
                 ticks: Sequence[str] | None = None) -> list[Path]:
    """Summary metrics across cases, one panel column per (column, quantity label).

    ``summary`` has one row per case (``label_column`` names it), in the order shown; values
    in display units (µm for ``*_m`` columns). The top row shows each value as a point with
    its numerical uncertainty (``<column>_unc`` if present) on an axis that does not start
    at zero, so 1–2 % differences show. With ``reference`` (a value of ``label_column``) a
    bottom row shows 100 (m / m_ref − 1) as bars, each labelled with its value, on an axis
    of at least ±2 %, under tick labels ``ticks`` (default: the labels, shortened).
    """
    labels = dict(labels or {})
    require(summary, [label_column] + [c for c, _ in columns], "summary")
    keys = [str(c) for c in summary[label_column]]
    if reference is not None and reference not in keys:
        raise ValueError(f"reference case {reference!r} is not in the summary's {label_column!r} column {keys}")
    names = [case_label(labels.get(k, k)) for k in keys]
    colors = [COLORS[i % len(COLORS)] for i in range(len(keys))]
    change = reference is not None and len(keys) > 1
    x = np.arange(len(keys))

    def draw(fig, axes):
        for j, (col, qty) in enumerate(columns):
            ax = axes[0, j]
            scale, unit = display_scale(col)
            values = summary[col].to_numpy(dtype=float) * scale
            unc = (summary[f"{col}_unc"].to_numpy(dtype=float) * scale if f"{col}_unc" in summary.columns
                   else np.zeros_like(values))
            for i in range(len(values)):
                ax.errorbar(x[i], values[i], yerr=unc[i], fmt="o", color=colors[i], markersize=4.0, capsize=2.0,
                            elinewidth=0.8, label=names[i] if j == 0 else None)
            pad = 0.15 * (np.ptp(values) or 0.02 * abs(values).max() or 1.0)
            ax.set_ylim(values.min() - pad, values.max() + pad)
            ax.set_xlim(-0.6, len(values) - 0.4)
            ax.set_title(qty if unit in ("1", "") else f"{qty} ({unit})", fontsize=7.0)
            ax.grid(axis="x", visible=False)
            ax.set_xticks(x, [""] * len(keys))
            if not change:
                continue
            bax = axes[1, j]
            ref = values[keys.index(reference)]
            pct = 100.0 * (values / ref - 1.0)
            pct_unc = 100.0 * np.hypot(unc, unc[keys.index(reference)] * values / ref) / abs(ref)
            bax.bar(x, pct, color=colors, width=0.6, yerr=pct_unc, ecolor="0.3", capsize=1.5,
                    error_kw={"elinewidth": 0.6})
            bax.axhline(0.0, color="0.2", linewidth=0.6)
            lo, hi = difference_limits(pct / 100.0, 2.0)  # at least ±2 %: 1-2 % bars stand out
            bax.set_ylim(100 * lo, 100 * hi)
            for i, p in enumerate(pct):
                if keys[i] == reference:
                    bax.text(x[i], 0.0, "ref.", ha="center", va="bottom", fontsize=6.0, color="0.3")
                    continue
                bax.annotate(format_percent(p), (x[i], p), xytext=(0, 2 if p >= 0 else -2), textcoords="offset points",
                             ha="center", va="bottom" if p >= 0 else "top", fontsize=6.0)
            bax.set_xticks(x, list(ticks) if ticks is not None else short_case_labels([str(labels.get(k, k))
                                                                                         for k in keys]), fontsize=6.0)
            bax.set_xlim(-0.6, len(values) - 0.4)
            bax.grid(axis="x", visible=False)
            if j == 0:
                name = reference_text or case_label(labels.get(reference, reference))
                bax.set_ylabel(f"Change from {name} (%)")
        # cases by colour in one legend: long labels never crowd the narrow panels
        legend_below(fig, axes[0, 0], ncols=min(len(keys), 4))

    return render(draw, DOUBLE_COLUMN_IN if len(columns) > 1 else SINGLE_COLUMN_IN, 4.0 if change else 2.6, stem,
                  nrows=2 if change else 1, ncols=len(columns))
