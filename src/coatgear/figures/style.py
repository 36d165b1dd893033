"""The figures' fixed style, unit scaling and deterministic, atomic writer (shared by every figure).

Every function takes plain DataFrames (a dict ``case -> DataFrame`` for overlays) and an
output path *stem*, writes ``<stem>.png`` (300 dpi) and ``<stem>.svg`` and returns the
list of paths written.  No physics is computed here beyond unit scaling (m → µm,
m/s → mm/s, N/m → N/µm, dimensionless: no unit) and tiling a periodic stiffness table over mesh periods.

Determinism: figures are built on :class:`matplotlib.figure.Figure` (no pyplot state)
with the Agg canvas, inside :func:`matplotlib.rc_context` starting from matplotlib's
built-in defaults (a user's matplotlibrc has no effect), DejaVu Sans, fixed sizes
(single column 3.5 in, double column 7.2 in), ``svg.hashsalt = 'coatgear'`` and no
date/software metadata, so the same inputs give byte-identical files.  Each file is
written to a temporary sibling and renamed (no half-written figure).

Column names are those of the stiffness table (:mod:`coatgear.stiffness.table`), the
dynamics response (:mod:`coatgear.dynamics.simulate`) and the analysis products
(:mod:`coatgear.analysis`); all look-ups of analysis columns go through
:func:`signal_columns`.
"""

from __future__ import annotations

import os
import re
import sys
from pathlib import Path
from typing import Sequence

import matplotlib

if "matplotlib.pyplot" not in sys.modules:  # never switch an interactive session's backend
    matplotlib.use("Agg")

import numpy as np
import pandas as pd
from cycler import cycler
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ..analysis._common import column_unit
from ..io import atomic_path, record_checksum

SINGLE_COLUMN_IN = 3.5
DOUBLE_COLUMN_IN = 7.2
DPI = 300
#: Okabe–Ito colour-blind-safe palette; line styles differ too, for grey-scale print.
COLORS = ("#000000", "#D55E00", "#0072B2", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#F0E442")
LINESTYLES = ("-", "--", "-.", ":", (0, (5, 1, 1, 1, 1, 1)), (0, (1, 1)), (0, (8, 2)), (0, (3, 1, 3, 3)))

STYLE = {
    "font.family": "sans-serif",
    "font.sans-serif": ["DejaVu Sans"],
    "mathtext.fontset": "dejavusans",
    "font.size": 8.0,
    "axes.titlesize": 8.0,
    "axes.labelsize": 8.0,
    "xtick.labelsize": 7.0,
    "ytick.labelsize": 7.0,
    "legend.fontsize": 6.5,
    "legend.frameon": False,
    "lines.linewidth": 0.9,
    "lines.markersize": 3.0,
    "axes.linewidth": 0.6,
    "axes.grid": True,
    "grid.linewidth": 0.35,
    "grid.alpha": 0.5,
    "xtick.direction": "in",
    "ytick.direction": "in",
    "xtick.major.width": 0.6,
    "ytick.major.width": 0.6,
    "axes.formatter.useoffset": False,
    "axes.prop_cycle": cycler(color=list(COLORS)),
    "figure.dpi": 100,
    "savefig.dpi": DPI,
    "savefig.facecolor": "white",
    "figure.facecolor": "white",
    "svg.fonttype": "path",
    "svg.hashsalt": "coatgear",
    "path.simplify": True,
}

SAVE_METADATA = {"png": {"Software": None}, "svg": {"Date": None, "Creator": None}}

#: Unit scaling of SI columns for display: column suffix -> (factor, unit label).
DISPLAY_UNITS = (
    ("_m_per_s", 1e3, "mm/s"),
    ("_N_per_m", 1e-6, "N/µm"),
    ("_Nm", 1.0, "N·m"),
    ("_m", 1e6, "µm"),
    ("_N", 1.0, "N"),
    ("_s", 1.0, "s"),
)

#: Axis labels of the signals four_panel and the overlays know (quantity, rate).
SIGNAL_LABELS = {
    "x_p": (r"Pinion OLOA displacement $x_p$", r"Velocity $\dot{x}_p$"),
    "y_p": (r"Pinion LOA displacement $y_p$", r"Velocity $\dot{y}_p$"),
    "x_g": (r"Gear OLOA displacement $x_g$", r"Velocity $\dot{x}_g$"),
    "y_g": (r"Gear LOA displacement $y_g$", r"Velocity $\dot{y}_g$"),
    "delta": (r"DTE $\delta$", r"Rate $\dot{\delta}$"),
}


# --------------------------------------------------------------------------- adapters
def signal_columns(signal: str) -> dict[str, str]:
    """Column names of one coordinate in the analysis products (the one place they live).

    Keys: ``disp`` and ``vel`` (steady and Poincaré tables, m and m/s), ``amp`` (spectrum
    table, m zero-to-peak), ``t`` (time, s), ``order`` (spectrum mesh order, 1).
    """
    if signal not in SIGNAL_LABELS:
        raise ValueError(f"signal={signal!r}: expected one of {sorted(SIGNAL_LABELS)}")
    disp = f"{signal}_m"
    return {"disp": disp, "vel": f"{signal}_dot_m_per_s", "amp": f"{disp}_amp",
            "t": "t_s", "order": "mesh_order"}


#: SI unit of a column (as coatgear.analysis.column_unit names it) -> (factor, shown unit).
UNIT_SCALES = {"m": (1e6, "µm"), "m/s": (1e3, "mm/s"), "N/m": (1e-6, "N/µm"), "N": (1.0, "N"),
               "s": (1.0, "s"), "Hz": (1.0, "Hz"), "1": (1.0, "")}


def display_scale(column: str) -> tuple[float, str]:
    """(factor, unit) that turns an SI column into the unit shown on an axis.

    Response and stiffness columns by their unit suffix; derived analysis columns
    (``delta_m_p2p``, ``dynamic_factor`` …) by :func:`coatgear.analysis.column_unit`.
    """
    for suffix, factor, unit in DISPLAY_UNITS:
        if column.endswith(suffix):
            return factor, unit
    try:
        return UNIT_SCALES.get(column_unit(column), (1.0, column_unit(column) or ""))
    except KeyError:
        return 1.0, ""


def require(df: pd.DataFrame, columns: Sequence[str], what: str) -> None:
    missing = [c for c in columns if c not in df.columns]
    if missing:
        raise KeyError(f"{what}: missing columns {missing}")


def mesh_period_s(steady: pd.DataFrame) -> float:
    """Mesh period T (s) of a response on the dynamics grid (from ``mesh_phase`` and ``t_s``)."""
    require(steady, ["t_s", "mesh_phase"], "steady response")
    t = steady["t_s"].to_numpy(dtype=float)
    step = np.diff(steady["mesh_phase"].to_numpy(dtype=float))
    step = step[step > 0]
    if t.size < 2 or step.size == 0:
        raise ValueError("cannot infer the mesh period: need a uniform t_s and a rising mesh_phase")
    samples_per_period = int(round(1.0 / float(np.median(step))))
    return samples_per_period * (t[-1] - t[0]) / (t.size - 1)


def last_periods(steady: pd.DataFrame, n_periods: float, period_s: float) -> pd.DataFrame:
    """Rows of the last ``n_periods`` mesh periods (the whole record if shorter)."""
    t = steady["t_s"].to_numpy(dtype=float)
    t0 = t[-1] - n_periods * period_s
    return steady[t >= t0 - 1e-9 * period_s]


def tiled_stiffness(table: pd.DataFrame, n_periods: int) -> tuple[np.ndarray, np.ndarray]:
    """Pinion angle (deg) and k_mesh (N/m) of a periodic table repeated over n_periods.

    The first sample of the next period is appended so the curve closes.
    """
    require(table, ["mesh_phase", "theta_p_deg", "k_mesh_N_per_m"], "stiffness table")
    phase = table["mesh_phase"].to_numpy(dtype=float)
    theta = table["theta_p_deg"].to_numpy(dtype=float)
    k = table["k_mesh_N_per_m"].to_numpy(dtype=float)
    nz = phase > 0
    period_deg = float(np.median(theta[nz] / phase[nz])) if nz.any() else 0.0
    angles = [theta + i * period_deg for i in range(n_periods)] + [theta[:1] + n_periods * period_deg]
    values = [k] * n_periods + [k[:1]]
    return np.concatenate(angles), np.concatenate(values)


# --------------------------------------------------------------------------- drawing helpers
def new_figure(width_in: float, height_in: float, nrows: int = 1, ncols: int = 1):
    fig = Figure(figsize=(width_in, height_in), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(nrows, ncols, squeeze=False)
    return fig, axes


def line_style(i: int) -> dict:
    return {"color": COLORS[i % len(COLORS)], "linestyle": LINESTYLES[i % len(LINESTYLES)]}


def save(fig: Figure, stem: str | os.PathLike) -> list[Path]:
    """Write <stem>.png and <stem>.svg atomically; return both paths.

    The constrained layout is solved once, for the PNG, and then frozen: the SVG gets the
    same axes positions (rather than a re-solve at the SVG's 72 dpi text metrics, which
    would also cost an eighth of the figure's time).
    """
    written = []
    for ext, meta in SAVE_METADATA.items():
        tmp, final = atomic_path(Path(f"{os.fspath(stem)}.{ext}"))
        try:
            fig.savefig(tmp, format=ext, dpi=DPI, metadata=meta)
            os.replace(tmp, final)
        finally:
            if tmp.exists():
                tmp.unlink()
        fig.set_layout_engine("none")
        record_checksum(final)
        written.append(final)
    return written


def render(draw, width_in: float, height_in: float, stem, nrows: int = 1, ncols: int = 1) -> list[Path]:
    """Build a figure with the fixed style, let ``draw(fig, axes)`` fill it, save it."""
    with matplotlib.rc_context():
        matplotlib.rcdefaults()
        matplotlib.rcParams.update(STYLE)
        fig, axes = new_figure(width_in, height_in, nrows, ncols)
        draw(fig, axes)
        return save(fig, stem)


def legend_below(fig, ax, ncols: int = 2) -> None:
    """Legend outside the axes, below them, so it never hides a curve."""
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        fig.legend(handles, labels, loc="outside lower center", ncols=ncols)


def panel_letter(ax, letter: str) -> None:
    ax.set_title(f"({letter})", loc="left", fontweight="bold")


def iso_value(iso, key: str) -> float:
    """c′ or c_γα (N/m) from a mapping or an IsoStiffness-like object."""
    if hasattr(iso, "as_dict"):
        iso = iso.as_dict()
    return float(iso[key])




# --------------------------------------------------------------------------- labels
#: A symbol with a subscript written plainly in a config label: E_c, E_s, t_c, f_m ...
_SUBSCRIPT = re.compile(r"(?<![$\\\w])([A-Za-z])_([A-Za-z0-9]{1,3})\b")
#: "E_c = E_s" (the uncoated pair) in a plain label, any spacing.
_UNCOATED = re.compile(r"E_c\s*=\s*E_s")


def case_label(label: str) -> str:
    """A case label typeset for a figure: ``E_c`` -> $E_\\mathrm{c}$, ``um`` -> µm.

    A label that already holds mathtext (a '$') is left as it is. A label saying
    ``E_c = E_s`` names the uncoated pair and reads "uncoated ($E_\\mathrm{c}=E_\\mathrm{s}$ = 210 GPa)".
    Subscripts that are words (c, s, pp) are upright (ISO 80000-2: they are labels, not variables).
    """
    text = str(label)
    if "$" in text:
        return text
    uncoated = bool(_UNCOATED.search(text))
    text = _UNCOATED.sub("E_c=E_s", text)
    text = re.sub(r"(?<=\d)\s*um\b", " µm", text)
    text = _SUBSCRIPT.sub(lambda m: f"${m.group(1)}_\\mathrm{{{m.group(2)}}}$", text)
    text = text.replace("$=$", "=")  # E_c=E_s -> one math run: $E_\mathrm{c}=E_\mathrm{s}$
    if uncoated and "uncoated" not in text.lower():
        text = f"uncoated ({text})"
    return text


# --------------------------------------------------------------------------- differences and colour scales
#: The smallest half-height of a difference axis, in % of the reference: a 1 % change fills
#: half of it, and round-off (1e-9 %) is not blown up into an apparent effect.
MIN_DIFFERENCE_PCT = 1.0


def difference_limits(values: np.ndarray, full_scale: float) -> tuple[float, float]:
    """Symmetric axis limits for differences, at least ±MIN_DIFFERENCE_PCT % of ``full_scale``."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    span = max(float(np.max(np.abs(v))) * 1.15 if v.size else 0.0, MIN_DIFFERENCE_PCT / 100.0 * abs(full_scale))
    return (-span, span) if span > 0 else (-1.0, 1.0)


def robust_limits(z: np.ndarray, low_pct: float = 2.0, high_pct: float = 98.0,
                  outlier_fraction: float = 0.05) -> tuple[float, float, bool, bool]:
    """(vmin, vmax, clipped_low, clipped_high) of a colour scale that one extreme cell cannot set.

    The limits are the ``low_pct``/``high_pct`` percentiles of the finite values (and never
    beyond the second-smallest / second-largest value, so on a small map too no single
    cell sets the scale); an end is clipped only when the extreme lies beyond its percentile
    by more than ``outlier_fraction`` of the percentile range (a smooth map keeps its full range).
    """
    v = np.asarray(z, dtype=float)
    v = v[np.isfinite(v)]
    lo, hi = float(np.min(v)), float(np.max(v))
    p_lo, p_hi = (float(x) for x in np.percentile(v, [low_pct, high_pct]))
    if v.size >= 3:  # on a small map the percentiles reach into the extreme cell itself: never let one cell decide
        second = np.sort(v)
        p_lo, p_hi = max(p_lo, float(second[1])), min(p_hi, float(second[-2]))
    margin = outlier_fraction * max(p_hi - p_lo, 1e-300)
    clip_lo, clip_hi = lo < p_lo - margin, hi > p_hi + margin
    vmin, vmax = (p_lo if clip_lo else lo), (p_hi if clip_hi else hi)
    if vmax <= vmin:
        vmin, vmax = vmin - 0.5 * (abs(vmin) or 1.0), vmax + 0.5 * (abs(vmax) or 1.0)
    return vmin, vmax, clip_lo, clip_hi


#: Axis label with unit of each swept parameter (sweep, continuation and stress-sweep figures).
PARAMETER_LABELS = {
    "mesh_frequency_Hz": "Mesh frequency $f_m$ (Hz)",
    "torque_pinion_Nm": "Pinion torque $T_p$ (N·m)",
    "coating_E_GPa": r"Coating modulus $E_\mathrm{c}$ (GPa)",
    "coating_thickness_um": r"Coating thickness $t_\mathrm{c}$ (µm)",
    "friction_coefficient": r"Friction coefficient $\mu$",
    "friction_coating_factor": r"Coating friction factor $\mu_\mathrm{coated}/\mu_\mathrm{steel}$",
}


def parameter_label(parameter: str) -> str:
    """Axis label with unit of a swept parameter (the raw name if it is not a known one)."""
    return PARAMETER_LABELS.get(parameter, parameter)
