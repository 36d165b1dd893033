"""Figures of parameter sweeps: bifurcation diagram, frequency response, periodicity map, design map.

A sweep varies one parameter (mesh frequency, pinion torque, coating modulus or coating
thickness) and simulates the gear pair at each point; a continuation sweep runs 'up' and
'down' so jumps and hysteresis of the backlash nonlinearity show.  A 2-D map varies two
parameters on a grid.  Inputs are the sweep tables:

* ``points`` – one row per sweep point: ``sweep``, ``case``, ``direction`` ('up', 'down',
  'none'), ``index``, ``parameter``, ``value`` (already in the parameter's unit: Hz, N·m,
  GPa, µm), for maps ``parameter_y`` / ``value_y``, the metrics (``delta_m_p2p`` … in SI),
  ``periodicity``, ``lle_per_period`` and the linearised natural frequencies
  ``f_nat_1_Hz`` … ``f_nat_3_Hz``;
* ``poincare`` – long table of Poincaré samples: ``sweep``, ``case``, ``direction``,
  ``index``, ``value``, ``n``, ``delta_m``, ``delta_dot_m_per_s``.

Every function writes ``<stem>.png`` and ``<stem>.svg`` with the fixed style and the
deterministic, atomic writer of :mod:`coatgear.figures` and returns the paths written.
A missing required column raises :class:`ValueError` naming it.  No physics is computed
here beyond unit scaling and medians of the natural frequencies.
"""

from __future__ import annotations

import re
from typing import Mapping, Sequence

import numpy as np
import pandas as pd
from matplotlib.patches import Patch
from matplotlib import patheffects

from ..analysis.sweep_change import change_against_case
from ..friction_levels import FRICTION_LEVELS
from .style import PARAMETER_LABELS, parameter_label  # noqa: F401 (re-exported: the sweep figures' axis labels)
from .style import (COLORS, DOUBLE_COLUMN_IN, SINGLE_COLUMN_IN, case_label, display_scale, legend_below,
                    line_style, render, robust_limits)

__all__ = ["bifurcation_diagram", "frequency_response", "friction_response", "periodicity_map", "design_map",
           "coating_change",
           "PARAMETER_LABELS", "PERIODICITY_STYLES", "parameter_label", "metric_axis_label"]

#: Short symbol and unit of each swept parameter, for notes on a figure.
_SHORT_PARAMETER = {"mesh_frequency_Hz": ("$f_m$", " Hz"), "torque_pinion_Nm": ("$T_p$", " N·m"),
                    "coating_E_GPa": (r"$E_\mathrm{c}$", " GPa"), "coating_thickness_um": (r"$t_\mathrm{c}$", " µm"),
                    "friction_coefficient": (r"$\mu$", ""),
                    "friction_coating_factor": (r"$\mu_\mathrm{coated}/\mu_\mathrm{steel}$", "")}

#: Quantity names of the metric columns (the unit comes from :func:`metric_axis_label`).
METRIC_NAMES = {
    "delta_m_mean": r"Mean DTE $\bar{\delta}$",
    "delta_m_p2p": r"Peak-to-peak DTE $\delta_{pp}$",
    "delta_m_rms": r"RMS DTE fluctuation $\delta_{rms}$",
    "W_N_max": r"Maximum mesh force $W_{max}$",
    "dynamic_factor": r"Dynamic factor $W_{max}/W_0$",
    "frac_teeth_apart": "Fraction of time teeth apart",
    "frac_back_contact": "Fraction of time in back contact",
    "period": "Response period",
    "lle_per_period": r"Largest Lyapunov exponent $\lambda_1$",
    "k_mesh_mean_N_per_m": r"Mean mesh stiffness $\bar{k}_m$",
    "f_nat_1_Hz": r"Natural frequency $f_{n1}$",
    "f_nat_2_Hz": r"Natural frequency $f_{n2}$",
    "f_nat_3_Hz": r"Natural frequency $f_{n3}$",
}
#: Units display_scale does not know (or names unhelpfully): column -> (factor, unit).
_METRIC_UNITS = {"lle_per_period": (1.0, "1/mesh period"), "period": (1.0, "mesh periods"),
                 "f_nat_1_Hz": (1.0, "Hz"), "f_nat_2_Hz": (1.0, "Hz"), "f_nat_3_Hz": (1.0, "Hz")}

#: Fixed colour and marker of each periodicity category, in legend order.
PERIODICITY_STYLES = {
    "period-1": ("#0072B2", "o"),
    "period-2": ("#56B4E9", "s"),
    "period-3": ("#009E73", "^"),
    "period-4": ("#F0E442", "D"),
    "period-5": ("#999933", "v"),
    "period-6": ("#44AA99", "p"),
    "period-7": ("#88CCEE", "h"),
    "period-8": ("#332288", "8"),
    "period>8": ("#117733", "H"),
    "quasi-periodic": ("#E69F00", "d"),
    "chaotic": ("#D55E00", "*"),
    "unsettled": ("#BBBBBB", "x"),
    "aperiodic": ("#CC79A7", "P"),
}
_UNKNOWN_PERIODICITY = ("#555555", ".")

#: Colour and marker of each sweep direction when a panel shows one case.
_DIRECTION_COLOR = {"up": COLORS[2], "down": COLORS[1], "none": COLORS[0]}
_DIRECTION_MARKER = {"up": "^", "down": "v", "none": "o"}
_DIRECTION_LINESTYLE = {"up": "-", "down": "--", "none": "-"}
_DIRECTION_TEXT = {"up": "sweep up", "down": "sweep down", "none": "single pass"}
_DIRECTION_ORDER = {"up": 0, "down": 1, "none": 2}

#: Natural-frequency columns and their label subscripts.
#: (column, label) of the linearised frequencies drawn on a mesh-frequency axis. The damped modes
#: are the resonances of the damped system (with the paper's support damping only the mesh mode
#: oscillates); their 1/2 and 1/3 mark the superharmonic resonances. The undamped frequencies
#: are drawn for reference only, without fractions.
_DAMPED_COLUMNS = (("f_damped_1_Hz", "d"), ("f_damped_2_Hz", "d2"))
_FNAT_COLUMNS = (("f_nat_1_Hz", "n1"), ("f_nat_2_Hz", "n2"), ("f_nat_3_Hz", "n3"))
#: Above this many dots the bifurcation cloud is rasterised inside the SVG (file size).
_RASTER_DOTS = 2000


# --------------------------------------------------------------------------- small helpers
def _require_columns(df: pd.DataFrame, columns: Sequence[str], what: str) -> None:
    """Raise ValueError naming every missing column (figures._require raises KeyError)."""
    missing = [c for c in columns if c not in df.columns]
    if missing:
        raise ValueError(f"{what} table is missing required column(s) {missing}")


def metric_axis_label(metric: str, label: str | None = None) -> tuple[float, str]:
    """(factor, axis label with unit) of a metric column shown in display units.

    ``label`` overrides the quantity name; the unit is appended unless it ends with ')'
    or the metric is dimensionless.
    """
    if metric in _METRIC_UNITS:
        factor, unit = _METRIC_UNITS[metric]
    else:
        factor, unit = display_scale(metric)
    name = label if label is not None else METRIC_NAMES.get(metric, metric)
    if name.rstrip().endswith(")") or unit in ("1", ""):
        return factor, name
    return factor, f"{name} ({unit})"


def _single_parameter(points: pd.DataFrame, column: str = "parameter") -> str:
    names = sorted({str(p) for p in points[column].dropna()})
    if len(names) != 1:
        raise ValueError(f"one swept parameter per figure expected in column {column!r}, got {names}; "
                         "filter the table by sweep first")
    return names[0]


def _cases(points: pd.DataFrame) -> list[str]:
    """Cases in order of first appearance (the sweep's own order, not alphabetical)."""
    return list(dict.fromkeys(str(c) for c in points["case"]))


def _series(points: pd.DataFrame) -> list[tuple[str, str]]:
    """(case, direction) pairs: cases in order of appearance, then up, down, none."""
    pairs = dict.fromkeys(zip(points["case"].astype(str), points["direction"].astype(str)))
    cases = _cases(points)
    return sorted(pairs, key=lambda cd: (cases.index(cd[0]), _DIRECTION_ORDER.get(cd[1], 9), cd[1]))


def _series_label(case: str, direction: str, n_cases: int, labels: Mapping[str, str]) -> str:
    name = case_label(labels.get(case, case))
    text = _DIRECTION_TEXT.get(direction, direction)
    if n_cases == 1:
        return text[0].upper() + text[1:]
    return name if direction == "none" else f"{name}, {text}"


def _series_style(case_i: int, direction: str, n_cases: int) -> dict:
    """Line style of one (case, direction): colour by direction for one case, else by case."""
    color = _DIRECTION_COLOR.get(direction, COLORS[0]) if n_cases == 1 else line_style(case_i)["color"]
    return {"color": color, "linestyle": _DIRECTION_LINESTYLE.get(direction, "-"),
            "marker": _DIRECTION_MARKER.get(direction, "o")}


def _natural_frequencies(points: pd.DataFrame, columns=_FNAT_COLUMNS) -> list[tuple[float, str]]:
    """(median frequency in Hz, subscript) of the frequency columns present and finite."""
    out = []
    for col, sub in columns:
        if col in points.columns:
            f = pd.to_numeric(points[col], errors="coerce").to_numpy(dtype=float)
            f = f[np.isfinite(f) & (f > 0)]
            if f.size:
                out.append((float(np.median(f)), sub))
    return out


def _resonance_lines(axes, points: pd.DataFrame, parameter: str, x_range: tuple[float, float],
                     label_ax=None) -> bool:
    """Vertical lines at the damped modes f_d (dashed) and f_d/2, f_d/3 (dotted), and at the
    undamped f_nk (dash-dot, light, no fractions).

    Only for mesh-frequency sweeps and only lines inside ``x_range``; ``label_ax`` gets the
    text labels above its top spine, laid out by :func:`_label_layout` so none overlap.
    Returns the rows of labels used (1 or 2; 1 without ``label_ax``), 0 if no line was drawn.
    """
    if parameter != "mesh_frequency_Hz":
        return False
    lo, hi = x_range
    span = hi - lo if hi > lo else max(abs(hi), 1.0)
    lines = []
    for order in (1, 2, 3):  # fundamentals first: they win the label space
        for f, sub in _natural_frequencies(points, _DAMPED_COLUMNS):
            x = f / order
            if lo <= x <= hi:
                text = f"$f_{{{sub}}}$" if order == 1 else f"$f_{{{sub}}}/{order}$"
                lines.append((x, order, text))
    for f, sub in _natural_frequencies(points):
        if lo <= f <= hi:
            lines.append((f, 0, f"$f_{{{sub}}}$"))
    for x, order, text in lines:
        style = {0: {"color": "0.7", "linestyle": "-.", "linewidth": 0.6},
                 1: {"color": "0.3", "linestyle": "--", "linewidth": 0.7}}.get(
            order, {"color": "0.6", "linestyle": ":", "linewidth": 0.7})
        for ax in axes:
            ax.axvline(x, zorder=0.8, **style)
    rows = 0
    if label_ax is not None:
        axes_in = max(label_ax.figure.get_figwidth() - _AXES_MARGIN_IN, 1.0)
        for x, order, text, ha, row in _label_layout(lines, axes_in / span):
            text = {"left": f" {text}", "right": f"{text} "}.get(ha, text)  # a space off the line
            label_ax.annotate(text, (x, 1.01), xycoords=label_ax.get_xaxis_transform(), xytext=(0, _LABEL_ROW_PT * row),
                              textcoords="offset points", ha=ha, va="bottom", fontsize=5.5,
                              color="0.25" if order == 1 else "0.45", annotation_clip=False)
            rows = max(rows, row + 1)
    return max(rows, 1) if lines else 0


#: Width of one character of a 5.5 pt line label (in), and the axes' width less than the figure's.
_LABEL_CHAR_IN = 0.045
_AXES_MARGIN_IN = 0.65


def _label_width(text: str) -> float:
    """Estimated width (in) of a mathtext label such as '$f_{n1}$' or '$f_{d}/2$' (subscripts count 0.7)."""
    body = text.replace("$", "").replace("\\mathrm", "")
    main, subs = 0.0, 0.0
    for part in re.split(r"(_\{[^}]*\}|_.)", body):
        if part.startswith("_"):
            subs += len(part.strip("_{}"))
        else:
            main += len(part.replace("{", "").replace("}", ""))
    return _LABEL_CHAR_IN * (main + 0.7 * subs + 0.6)  # + the space kept off the line


#: Rows of line labels above an axis: a label that fits in neither goes without text.
_LABEL_ROWS = 2
_LABEL_ROW_PT = 6.5


def _label_layout(lines, in_per_unit: float) -> list[tuple[float, int, str, str, int]]:
    """(x, order, text, horizontal alignment, row) of the line labels that fit, none overlapping.

    Labels are taken in priority order (fundamentals first), each as an interval of its
    estimated width (``in_per_unit``: inches per data unit on the axis). A label goes in
    the first of :data:`_LABEL_ROWS` rows where it fits centred on its line, or beside it
    (left- or right-aligned to the line); one that fits nowhere is left out (its line
    stays; the legend names the kind). So close lines such as f_n1, f_n2 and f_d/3 all
    keep readable labels.
    """
    placed: list[list[tuple[float, float]]] = [[] for _ in range(_LABEL_ROWS)]
    out = []
    for x, order, text in lines:
        w = _label_width(text) / in_per_unit
        done = False
        for row in range(_LABEL_ROWS):
            for ha, (a, b) in (("center", (x - w / 2, x + w / 2)), ("left", (x, x + w)), ("right", (x - w, x))):
                if all(b <= lo or a >= hi for lo, hi in placed[row]):
                    placed[row].append((a, b))
                    out.append((x, order, text, ha, row))
                    done = True
                    break
            if done:
                break
    return sorted(out, key=lambda p: (p[4], p[0]))


def _resonance_legend_proxies(ax) -> None:
    """Legend entries for the resonance lines (no data drawn)."""
    ax.plot([], [], color="0.3", linestyle="--", linewidth=0.7, label=r"Damped mode $f_d$ (linearised)")
    ax.plot([], [], color="0.6", linestyle=":", linewidth=0.7, label=r"Superharmonic $f_d/2$, $f_d/3$")
    ax.plot([], [], color="0.7", linestyle="-.", linewidth=0.6, label=r"Undamped $f_{nk}$")


def _stacked_panels(axes, points: pd.DataFrame, parameter: str, x_range: tuple[float, float]):
    """The column of panels of a stacked figure, sharing x, with the resonance lines: (panels, raised)."""
    axs = list(axes[:, 0])
    for ax in axs[1:]:
        ax.sharex(axs[0])
    return axs, _resonance_lines(axs, points, parameter, x_range, label_ax=axs[0])


def _finish_stacked(fig, axs, parameter: str, raised) -> None:
    """x tick labels and label on the bottom panel only; the resonance entries; one legend below."""
    if raised:
        _resonance_legend_proxies(axs[0])
    for ax in axs[:-1]:
        ax.tick_params(labelbottom=False)
    axs[-1].set_xlabel(parameter_label(parameter))
    legend_below(fig, axs[0], ncols=1)  # single column: two columns of these labels overflow it


def _titles(ax, letter: str | None, text: str | None, raised: int) -> None:
    """Panel letter (left, bold) and title (centre), lifted above resonance labels if any."""
    pad = 6.0 + _LABEL_ROW_PT * int(raised) - (1.5 if raised else 0.0)  # above every row of line labels
    if letter:
        ax.set_title(f"({letter})", loc="left", fontweight="bold", pad=pad)
    if text:
        ax.set_title(text, loc="center", pad=pad)


def _x_range(values: np.ndarray) -> tuple[float, float]:
    v = values[np.isfinite(values)]
    return (float(v.min()), float(v.max())) if v.size else (0.0, 1.0)


def _cell_edges(centres: np.ndarray) -> np.ndarray:
    """Cell edges at the midpoints of sorted centres; the outer cells are mirrored."""
    c = np.asarray(centres, dtype=float)
    if c.size == 1:
        half = 0.05 * abs(c[0]) if c[0] != 0 else 0.5
        return np.array([c[0] - half, c[0] + half])
    mid = 0.5 * (c[1:] + c[:-1])
    return np.concatenate([[c[0] - (mid[0] - c[0])], mid, [c[-1] + (c[-1] - mid[-1])]])


# --------------------------------------------------------------------------- 1. bifurcation diagram
def bifurcation_diagram(points: pd.DataFrame, poincare: pd.DataFrame, stem, case: str | None = None, *,
                        labels: Mapping[str, str] | None = None) -> list:
    """Poincaré samples of the DTE δ (µm) vs the swept parameter; 'up' and 'down' overlaid.

    One panel per case (or only ``case``).  Up-sweep samples are small filled dots, down-sweep
    samples open rings of another colour, so coinciding branches show as a dot in a ring and
    hysteresis as separate clouds.  For mesh-frequency sweeps the median linearised natural
    frequencies f_nk and their superharmonics f_nk/2, f_nk/3 are marked when in range.

    ``points`` needs ``sweep``, ``case``, ``direction``, ``parameter``, ``value`` (the f_nat
    columns are optional); ``poincare`` needs ``sweep``, ``case``, ``direction``, ``value``,
    ``delta_m``.  Only Poincaré rows of the sweeps in ``points`` are drawn.
    """
    labels = dict(labels or {})
    _require_columns(points, ["sweep", "case", "direction", "parameter", "value"], "points")
    _require_columns(poincare, ["sweep", "case", "direction", "value", "delta_m"], "poincare")
    if case is not None:
        points = points[points["case"].astype(str) == str(case)]
        poincare = poincare[poincare["case"].astype(str) == str(case)]
        if points.empty:
            raise ValueError(f"no sweep points for case {case!r}")
    if points.empty:
        raise ValueError("points table is empty")
    parameter = _single_parameter(points)
    poincare = poincare[poincare["sweep"].astype(str).isin(set(points["sweep"].astype(str)))]
    cases = _cases(points)
    x_all = np.concatenate([points["value"].to_numpy(dtype=float), poincare["value"].to_numpy(dtype=float)])
    x_range = _x_range(x_all)
    scale, _ = display_scale("delta_m")
    rasterize = len(poincare) > _RASTER_DOTS
    n = len(cases)

    def draw(fig, axes):
        axs = list(axes[:, 0])
        for i, (c, ax) in enumerate(zip(cases, axs)):
            if i:
                ax.sharex(axs[0])
            sub = poincare[poincare["case"].astype(str) == c]
            dirs = sorted(set(sub["direction"].astype(str)) | set(
                points.loc[points["case"].astype(str) == c, "direction"].astype(str)),
                key=lambda d: (_DIRECTION_ORDER.get(d, 9), d))
            for d in dirs:
                s = sub[sub["direction"].astype(str) == d]
                color = _DIRECTION_COLOR.get(d, COLORS[0])
                x = s["value"].to_numpy(dtype=float)
                y = s["delta_m"].to_numpy(dtype=float) * scale
                if d == "down":
                    kw = {"marker": "o", "markersize": 2.4, "markerfacecolor": "none", "markeredgewidth": 0.35}
                else:
                    kw = {"marker": "o", "markersize": 1.3, "markeredgewidth": 0.0}
                ax.plot(x, y, linestyle="none", color=color, rasterized=rasterize, zorder=2 if d == "down" else 2.1,
                        **kw)
                # legend proxy with a readable marker size
                proxy = dict(kw, markersize=4.0 if d == "down" else 3.0,
                             markeredgewidth=0.6 if d == "down" else 0.0)
                ax.plot([], [], linestyle="none", color=color, label=_series_label(c, d, 1, labels), **proxy)
            drew = _resonance_lines([ax], points, parameter, x_range, label_ax=ax)
            if drew and i == 0:
                _resonance_legend_proxies(ax)
            ax.set_ylabel(r"Poincaré DTE $\delta$ (µm)")
            if n > 1:
                _titles(ax, "abcdefghijklmnopqrstuvwxyz"[i % 26], case_label(labels.get(c, c)), drew)
            if i < n - 1:
                ax.tick_params(labelbottom=False)
        axs[-1].set_xlabel(parameter_label(parameter))
        axs[0].set_xlim(x_range[0] - 0.01 * (x_range[1] - x_range[0]), x_range[1] + 0.01 * (x_range[1] - x_range[0]))
        legend_below(fig, axs[0], ncols=4 if n > 1 else 2)

    if n == 1:
        return render(draw, SINGLE_COLUMN_IN, 3.0, stem)
    return render(draw, DOUBLE_COLUMN_IN, 0.6 + 1.75 * n, stem, nrows=n)


# --------------------------------------------------------------------------- 2. frequency response
_RESPONSE_PANELS = ("delta_m_p2p", "delta_m_rms", "dynamic_factor")
#: Shorter quantity names for the stacked panels (the long ones overlap at 3.5 in).
_RESPONSE_NAMES = {"delta_m_p2p": r"Peak-to-peak DTE $\delta$", "delta_m_rms": r"RMS DTE $\delta$",
                   "dynamic_factor": r"Dynamic factor $W_{max}/W_0$"}


def frequency_response(points: pd.DataFrame, stem, *, labels: Mapping[str, str] | None = None) -> list:
    """Peak-to-peak δ (µm), RMS δ (µm) and dynamic factor vs the swept parameter, stacked.

    One line with markers per (case, direction), drawn in order of the parameter value (a
    continuation branch is a function of the parameter); up-sweeps ▲ solid, down-sweeps ▼
    dashed.  Natural-frequency lines as in :func:`bifurcation_diagram`; a horizontal line at
    dynamic factor 1 (static load).

    ``points`` needs ``sweep``, ``case``, ``direction``, ``parameter``, ``value``,
    ``delta_m_p2p``, ``delta_m_rms``, ``dynamic_factor``.
    """
    labels = dict(labels or {})
    _require_columns(points, ["sweep", "case", "direction", "parameter", "value", *_RESPONSE_PANELS], "points")
    if points.empty:
        raise ValueError("points table is empty")
    parameter = _single_parameter(points)
    cases = _cases(points)
    series = _series(points)
    x_range = _x_range(points["value"].to_numpy(dtype=float))

    def draw(fig, axes):
        axs, raised = _stacked_panels(axes, points, parameter, x_range)
        for ax, col, letter in zip(axs, _RESPONSE_PANELS, "abc"):
            factor, ylab = metric_axis_label(col, _RESPONSE_NAMES[col])
            for c, d in series:
                st = _series_style(cases.index(c), d, len(cases))
                grp = points[(points["case"].astype(str) == c) & (points["direction"].astype(str) == d)]
                first = True
                for _, s in grp.groupby("sweep", sort=True):
                    s = s.sort_values("value", kind="mergesort")
                    ax.plot(s["value"].to_numpy(dtype=float), s[col].to_numpy(dtype=float) * factor,
                            markersize=2.6, markerfacecolor="white" if d == "down" else st["color"],
                            markeredgewidth=0.6, label=_series_label(c, d, len(cases), labels) if first else None,
                            **st)
                    first = False
            ax.set_ylabel(ylab)
            _titles(ax, letter, None, raised and ax is axs[0])
        axs[2].axhline(1.0, color="0.3", linestyle="-", linewidth=0.6, zorder=0.8)
        _finish_stacked(fig, axs, parameter, raised)

    return render(draw, SINGLE_COLUMN_IN, 6.4, stem, nrows=3)


# --------------------------------------------------------------------------- 3. periodicity map
def periodicity_map(points: pd.DataFrame, stem, *, labels: Mapping[str, str] | None = None) -> list:
    """Periodicity category of every sweep point, one row per (case, direction), and the LLE.

    Top panel: x = swept parameter, each point a cell (edges at midpoints to its
    neighbours) coloured by its periodicity category (fixed colour per category, legend).
    Bottom panel: largest Lyapunov exponent per mesh period vs the parameter with a zero
    line; left out when ``lle_per_period`` is absent or all NaN.

    ``points`` needs ``case``, ``direction``, ``parameter``, ``value``, ``periodicity``
    (``lle_per_period`` optional).
    """
    labels = dict(labels or {})
    _require_columns(points, ["case", "direction", "parameter", "value", "periodicity"], "points")
    if points.empty:
        raise ValueError("points table is empty")
    parameter = _single_parameter(points)
    cases = _cases(points)
    series = _series(points)
    lle = (pd.to_numeric(points["lle_per_period"], errors="coerce").to_numpy(dtype=float)
           if "lle_per_period" in points.columns else np.full(len(points), np.nan))
    has_lle = bool(np.isfinite(lle).any())
    x_range = _x_range(points["value"].to_numpy(dtype=float))
    span = x_range[1] - x_range[0]
    present = set(points["periodicity"].astype(str))
    order = [p for p in PERIODICITY_STYLES if p in present] + sorted(present - set(PERIODICITY_STYLES))
    n_rows = len(series)
    top_h = 0.35 + 0.22 * n_rows

    def draw(fig, axes):
        ax = axes[0, 0]
        ax.grid(False)
        for row, (c, d) in enumerate(series):
            grp = points[(points["case"].astype(str) == c) & (points["direction"].astype(str) == d)]
            grp = grp.sort_values("value", kind="mergesort").drop_duplicates("value", keep="last")
            x = grp["value"].to_numpy(dtype=float)
            edges = _cell_edges(x) if x.size > 1 else np.array([x[0] - 0.005 * (span or 1), x[0] + 0.005 * (span or 1)])
            cats = grp["periodicity"].astype(str).to_numpy()
            for cat in order:
                sel = np.flatnonzero(cats == cat)
                if sel.size:
                    color = PERIODICITY_STYLES.get(cat, _UNKNOWN_PERIODICITY)[0]
                    ax.broken_barh([(edges[k], edges[k + 1] - edges[k]) for k in sel], (row - 0.38, 0.76),
                                   facecolors=color, edgecolors="none")
        ax.set_yticks(np.arange(n_rows), [_series_label(c, d, len(cases), labels) if len(cases) > 1
                                          else f"{case_label(labels.get(c, c))}, {_DIRECTION_TEXT.get(d, d)}"
                                          for c, d in series])
        ax.set_ylim(n_rows - 0.5, -0.5)
        ax.tick_params(axis="y", length=0)
        for side in ("left", "right", "top"):
            ax.spines[side].set_visible(False)
        ax.set_xlim(*(x_range if span > 0 else (x_range[0] - 1.0, x_range[1] + 1.0)))
        raised = _resonance_lines([ax], points, parameter, x_range, label_ax=ax)
        _titles(ax, "a" if has_lle else None, None, raised)
        if has_lle:
            ax.tick_params(labelbottom=False)
            ax2 = axes[1, 0]
            ax2.sharex(ax)
            ax2.axhline(0.0, color="0.3", linewidth=0.6, zorder=0.8)
            for c, d in series:
                grp = points[(points["case"].astype(str) == c) & (points["direction"].astype(str) == d)]
                grp = grp.sort_values("value", kind="mergesort")
                y = pd.to_numeric(grp["lle_per_period"], errors="coerce").to_numpy(dtype=float)
                if not np.isfinite(y).any():
                    continue
                st = _series_style(cases.index(c), d, len(cases))
                ax2.plot(grp["value"].to_numpy(dtype=float), y, markersize=2.4, markeredgewidth=0.5,
                         markerfacecolor="white" if d == "down" else st["color"],
                         label=_series_label(c, d, len(cases), labels), **st)
            _resonance_lines([ax2], points, parameter, x_range)
            ax2.set_ylabel(metric_axis_label("lle_per_period", "Largest Lyapunov\nexponent $\\lambda_1$")[1])
            ax2.set_xlabel(parameter_label(parameter))
            _titles(ax2, "b", None, False)
            ax2.legend(loc="best", ncols=2 if len(series) > 3 else 1)
            axes[0, 0].get_gridspec().set_height_ratios([top_h, 1.8])
        else:
            ax.set_xlabel(parameter_label(parameter))
        # category legend from proxy patches (broken_barh collections carry no per-category label)
        handles = [Patch(facecolor=PERIODICITY_STYLES.get(cat, _UNKNOWN_PERIODICITY)[0], edgecolor="none")
                   for cat in order]
        fig.legend(handles, order, loc="outside lower center", ncols=min(len(order), 7),
                   title="Periodicity of the steady response", title_fontsize=6.5)

    height = top_h + 0.9 + (1.8 if has_lle else 0.0)
    return render(draw, DOUBLE_COLUMN_IN, height, stem, nrows=2 if has_lle else 1)


# --------------------------------------------------------------------------- 4. design map
def design_map(points: pd.DataFrame, metric: str, stem, marks: Sequence[tuple[float, float, str]] | None = None,
               metric_label: str | None = None, diverging: bool = False) -> list:
    """Heat map of ``metric`` over a 2-D sweep grid of ``value`` × ``value_y``.

    Cells are centred on the grid values with edges at the midpoints (non-uniform grids
    are drawn to scale); grid points that are absent or NaN show grey.  The metric is shown
    in display units (``delta_m_*`` in µm) with its unit on the colour bar; ``metric_label``
    overrides the quantity name.  ``marks``: (x, y, label) points to mark, e.g. the paper's
    coating cases (E_c = 105, 210, 420 GPa at f_m = 400 Hz).

    ``points`` needs ``parameter``, ``value``, ``parameter_y``, ``value_y`` and ``metric``;
    rows without a finite ``value_y`` (1-D sweeps) are ignored; one row per grid point
    (filter the table to one case and direction first). ``diverging=True`` draws a signed
    metric (e.g. a change in %) on a blue–red map centred on zero.

    The colour scale is robust (:func:`.style.robust_limits`): it spans the 2nd–98th
    percentile of the cells when an extreme lies well beyond them, so one outlying cell
    cannot wash out the rest; the colour bar then has an arrow at the clipped end, the
    clipped extreme cells are marked ×, and a note under the map gives their value and place.
    """
    _require_columns(points, ["parameter", "value", "parameter_y", "value_y", metric], "points")
    grid = points[np.isfinite(pd.to_numeric(points["value_y"], errors="coerce").to_numpy(dtype=float))
                  & np.isfinite(pd.to_numeric(points["value"], errors="coerce").to_numpy(dtype=float))]
    if grid.empty:
        raise ValueError("design_map needs a 2-D sweep: no row has a finite value_y")
    if not pd.api.types.is_numeric_dtype(grid[metric]):
        raise ValueError(f"metric {metric!r} is not numeric")
    px, py = _single_parameter(grid, "parameter"), _single_parameter(grid, "parameter_y")
    dup = grid.duplicated(["value", "value_y"])
    if dup.any():
        first = grid.loc[dup, ["value", "value_y"]].iloc[0].tolist()
        raise ValueError(f"several rows at grid point (value, value_y) = {first}: filter the table to one "
                         "case and direction first")
    xs = np.unique(grid["value"].to_numpy(dtype=float))
    ys = np.unique(grid["value_y"].to_numpy(dtype=float))
    factor, clabel = metric_axis_label(metric, metric_label)
    z = np.full((ys.size, xs.size), np.nan)
    ix = np.searchsorted(xs, grid["value"].to_numpy(dtype=float))
    iy = np.searchsorted(ys, grid["value_y"].to_numpy(dtype=float))
    z[iy, ix] = grid[metric].to_numpy(dtype=float) * factor
    if not np.isfinite(z).any():
        raise ValueError(f"metric {metric!r} is NaN at every grid point")
    xe, ye = _cell_edges(xs), _cell_edges(ys)
    vmin, vmax, clip_lo, clip_hi = robust_limits(z)
    if diverging:  # centred on zero: the larger robust end sets both
        span = max(abs(vmin), abs(vmax))
        clip_lo, clip_hi = bool(np.nanmin(z) < -span), bool(np.nanmax(z) > span)
        vmin, vmax = -span, span
    short_x, short_y = _SHORT_PARAMETER.get(px, (px, "")), _SHORT_PARAMETER.get(py, (py, ""))
    notes = []
    unit_match = re.search(r"\(([^()]*)\)$", clabel)
    unit_note = f" {unit_match.group(1)}" if unit_match and unit_match.group(1) not in ("1", "") else ""
    for clipped, pick, word in ((clip_hi, np.nanargmax, "max"), (clip_lo, np.nanargmin, "min")):
        if clipped:
            iy_, ix_ = np.unravel_index(pick(z), z.shape)
            notes.append((xs[ix_], ys[iy_], f"{word} {z[iy_, ix_]:.4g}{unit_note} at "
                                            f"{short_x[0]} = {xs[ix_]:g}{short_x[1]}, {short_y[0]} = {ys[iy_]:g}{short_y[1]}"))

    def draw(fig, axes):
        ax = axes[0, 0]
        ax.grid(False)
        ax.set_facecolor("0.85")
        mesh = ax.pcolormesh(xe, ye, np.ma.masked_invalid(z), cmap="RdBu_r" if diverging else "viridis",
                             shading="flat", edgecolors="face", linewidth=0.0, vmin=vmin, vmax=vmax)
        extend = {(True, True): "both", (True, False): "min", (False, True): "max"}.get((clip_lo, clip_hi), "neither")
        cbar = fig.colorbar(mesh, ax=ax, pad=0.02, extend=extend)
        cbar.set_label(clabel)
        cbar.ax.tick_params(labelsize=7.0)
        for x, y, _ in notes:  # the clipped extreme cells, so the eye finds them
            ax.plot([x], [y], linestyle="none", marker="x", markersize=4.0, color="white", markeredgewidth=1.4,
                    zorder=3)
            ax.plot([x], [y], linestyle="none", marker="x", markersize=4.0, color="black", markeredgewidth=0.7,
                    zorder=3.1)
        if notes:  # above the map, where no mark or label sits
            ax.set_title("Colour scale clipped at the 2nd–98th percentile (×):\n" + ";\n".join(t for _, _, t in notes),
                         fontsize=5.5, loc="left", color="0.2")
        outline = [patheffects.withStroke(linewidth=1.6, foreground="white")]
        x_span = float(xe[-1] - xe[0]) or 1.0
        last_x, raised = None, False
        for x, y, text in sorted(marks or (), key=lambda m: (m[1], m[0])):
            ax.plot([x], [y], linestyle="none", marker="o", markersize=4.5, markerfacecolor="white",
                    markeredgecolor="black", markeredgewidth=0.8, zorder=3, clip_on=False)
            if text:
                # a label close to its left neighbour's goes one line higher, so the two never overlap
                raised = (not raised) if last_x is not None and abs(x - last_x) < 0.25 * x_span else False
                last_x = x
                ax.annotate(str(text), (x, y), xytext=(0, 11.5 if raised else 4.5), textcoords="offset points",
                            fontsize=6.5, ha="center", va="bottom", zorder=4, path_effects=outline,
                            annotation_clip=False)
        ax.set_xlabel(parameter_label(px))
        ax.set_ylabel(parameter_label(py))

    return render(draw, SINGLE_COLUMN_IN, 3.0 + 0.12 * (len(notes) + 1) if notes else 3.0, stem)


def change_against_uncoated_pct(points: pd.DataFrame, metric: str, substrate_E_GPa: float) -> pd.Series:
    """100 (m / m_ref − 1) with m_ref the metric at E_c = E_s in the same row of a coating map.

    The x value nearest to the substrate modulus is the reference; a map without a
    point within 1 % of E_s has no uncoated reference and raises ValueError.
    """
    xs = np.unique(points["value"].to_numpy(dtype=float))
    ref_x = xs[np.argmin(np.abs(xs - substrate_E_GPa))]
    if abs(ref_x - substrate_E_GPa) > 0.01 * substrate_E_GPa:
        raise ValueError(f"coating map has no point at E_c = E_s = {substrate_E_GPa} GPa (nearest {ref_x} GPa)")
    ref = points[points["value"] == ref_x].set_index("value_y")[metric]
    return 100.0 * (points[metric] / points["value_y"].map(ref).to_numpy() - 1.0)


# --------------------------------------------------------------------------- 5. change against a reference case
_CHANGE_PANELS = ("delta_m_p2p", "dynamic_factor")
_CHANGE_NAMES = {"delta_m_p2p": r"$\delta_{pp}$", "dynamic_factor": r"$W_{max}/W_0$"}


def coating_change(points: pd.DataFrame, reference: str, stem, *, labels: Mapping[str, str] | None = None,
                   reference_text: str = "uncoated") -> list:
    """Change (%) of δ's peak-to-peak and of the dynamic factor against ``reference``, stacked.

    One line per other (case, direction), over the points where the two runs are the same
    kind of orbit (:func:`coatgear.analysis.sweep_change.change_against_case`); up-sweeps ▲ solid, down-sweeps ▼ dashed,
    as in :func:`frequency_response`. The other points (grey ×) are drawn at their value or,
    beyond the panel's range (set by the comparable points), on its edge. Natural-frequency
    lines as in :func:`bifurcation_diagram`; a line at 0.
    """
    labels = dict(labels or {})
    if points.empty:
        raise ValueError("points table is empty")
    parameter = _single_parameter(points)
    cases = _cases(points)
    x_range = _x_range(points["value"].to_numpy(dtype=float))
    changes = {col: change_against_case(points, reference, col) for col in _CHANGE_PANELS}

    def draw(fig, axes):
        axs, raised = _stacked_panels(axes, points, parameter, x_range)
        for ax, col, letter in zip(axs, _CHANGE_PANELS, "ab"):
            ch = changes[col]
            ok = ch[ch["comparable"]]
            lo, hi = (float(ok["change_pct"].min()), float(ok["change_pct"].max())) if len(ok) else (-1.0, 1.0)
            lo, hi = min(lo, 0.0), max(hi, 0.0)
            pad = 0.08 * (hi - lo or 1.0)
            lo, hi = lo - pad, hi + pad
            ax.axhline(0.0, color="0.3", linewidth=0.6, zorder=0.8)
            for c, d in _series(points):
                if c == reference:
                    continue
                st = _series_style(cases.index(c), d, len(cases))
                s = ok[(ok["case"] == c) & (ok["direction"] == d)].sort_values("value", kind="mergesort")
                ax.plot(s["value"].to_numpy(dtype=float), s["change_pct"].to_numpy(dtype=float), markersize=2.6,
                        markerfacecolor="white" if d == "down" else st["color"], markeredgewidth=0.6,
                        label=_series_label(c, d, len(cases), labels) if ax is axs[0] else None, **st)
            off = ch[~ch["comparable"]]
            if len(off):
                ax.plot(off["value"].to_numpy(dtype=float), np.clip(off["change_pct"].to_numpy(dtype=float), lo, hi),
                        linestyle="none", marker="x", markersize=3.2, color="0.55", markeredgewidth=0.7,
                        clip_on=False, zorder=2.5,
                        label="not one orbit in both cases (× on the edge: beyond it)"
                        if ax is axs[0] else None)
            ax.set_ylim(lo, hi)
            ax.set_ylabel(f"Change of {_CHANGE_NAMES[col]}\nfrom {reference_text} (%)")
            _titles(ax, letter, None, raised and ax is axs[0])
        _finish_stacked(fig, axs, parameter, raised)

    return render(draw, SINGLE_COLUMN_IN, 4.8, stem, nrows=2)


# --------------------------------------------------------------------------- friction level
#: The paper's constant friction coefficient (Xiao et al. 2020, Table 3), marked on a friction axis.
#: (column, axis label, factor to the shown unit) of the panels of :func:`friction_response`.
_FRICTION_PANELS = (("x_p_m_p2p", r"Peak-to-peak $x_p$ (µm)", 1e6),
                    ("delta_m_p2p", r"Peak-to-peak DTE $\delta$ (µm)", 1e6),
                    ("dynamic_factor", r"Dynamic factor $W_{max}/W_0$", 1.0),
                    ("friction_power_W", r"Friction power $\bar{P}_f$ (W)", 1.0))


#: Where :func:`friction_response` marks each friction parameter: the paper's μ, a coating factor of 1 (the
#: coated flank as steel).
FRICTION_MARKS = {"friction_coefficient": (FRICTION_LEVELS["friction_coefficient"][0], r"paper's $\mu$ = {:g}"),
                  "friction_coating_factor": (FRICTION_LEVELS["friction_coating_factor"][0],
                                              "factor {:g}: coated flank as steel")}


def friction_response(points: pd.DataFrame, stem, *, labels: Mapping[str, str] | None = None) -> list:
    """x_p and δ peak-to-peak (µm), dynamic factor and mean friction power (W) vs the friction level, stacked.

    The friction level is the constant μ or a lubricated model's coating factor (the table's ``parameter``).
    One line per (case, direction), the cases overlaid; a dotted vertical line at the parameter's
    :data:`FRICTION_MARKS` value (the paper's μ, or a factor of 1).
    The friction-power panel has the loss in % of the transmitted power T_p ω_p on its right axis (the
    cases of one sweep share T_p and ω_p unless the table says otherwise, then the right axis is left out).

    ``points`` needs ``sweep``, ``case``, ``direction``, ``parameter``, ``value`` and the panels' columns,
    ``friction_loss_percent`` for the right axis.
    """
    labels = dict(labels or {})
    cols = [c for c, _, _ in _FRICTION_PANELS]
    _require_columns(points, ["sweep", "case", "direction", "parameter", "value", *cols, "friction_loss_percent"],
                     "points")
    if points.empty:
        raise ValueError("points table is empty")
    parameter = _single_parameter(points)
    mark, mark_text = FRICTION_MARKS[parameter]
    cases = _cases(points)
    series = _series(points)
    p = points["friction_power_W"].to_numpy(dtype=float)
    pct = points["friction_loss_percent"].to_numpy(dtype=float)
    ok = np.isfinite(p) & np.isfinite(pct) & (p > 0)
    ratio = pct[ok] / p[ok] if ok.any() else np.array([])
    percent_per_W = float(ratio[0]) if ratio.size and np.allclose(ratio, ratio[0], rtol=1e-9) else None

    def draw(fig, axes):
        axs = list(axes[:, 0])
        for ax in axs[1:]:
            ax.sharex(axs[0])
        for ax, (col, ylab, factor), letter in zip(axs, _FRICTION_PANELS, "abcd"):
            ax.axvline(mark, color="0.35", linestyle=":", linewidth=0.8, zorder=0.8,
                       label=mark_text.format(mark) if ax is axs[0] else None)
            for c, d in series:
                st = _series_style(cases.index(c), d, len(cases))
                s = points[(points["case"].astype(str) == c) & (points["direction"].astype(str) == d)]
                s = s.sort_values("value", kind="mergesort")
                ax.plot(s["value"].to_numpy(dtype=float), s[col].to_numpy(dtype=float) * factor, markersize=2.6,
                        markerfacecolor="white" if d == "down" else st["color"], markeredgewidth=0.6,
                        label=_series_label(c, d, len(cases), labels) if ax is axs[0] else None, **st)
            ax.set_ylabel(ylab)
            ax.set_title(f"({letter})", loc="left", fontweight="bold")
        axs[2].axhline(1.0, color="0.3", linestyle="-", linewidth=0.6, zorder=0.7)
        if percent_per_W is not None:
            right = axs[3].secondary_yaxis("right", functions=(lambda w: w * percent_per_W,
                                                               lambda q: q / percent_per_W))
            right.set_ylabel(r"% of $T_p\omega_p$")
        axs[3].set_ylim(bottom=0.0)
        for ax in axs[:-1]:
            ax.tick_params(labelbottom=False)
        axs[-1].set_xlabel(parameter_label(parameter))
        legend_below(fig, axs[0], ncols=1)

    return render(draw, SINGLE_COLUMN_IN, 7.6, stem, nrows=4)


#: The quantities of :func:`friction_bars`: Fig. 14's, and the friction power.
FRICTION_BAR_METRICS = (("delta_m_p2p", r"DTE $\delta$, peak-to-peak"), ("x_p_m_p2p", r"$x_p$, peak-to-peak"),
                        ("y_p_m_p2p", r"$y_p$, peak-to-peak"), ("dynamic_factor", r"Dynamic factor $W_{max}/W_0$"),
                        ("friction_power_W", r"Friction power $\bar{P}_f$"))


def friction_bar_rows(points: pd.DataFrame, reference: str, coated: str,
                      labels: Mapping[str, str] | None = None) -> tuple[pd.DataFrame, list[str], list[str]]:
    """The rows of :func:`friction_bars` from a friction sweep's points: (table, legend names, tick labels).

    At the parameter's reference level (the paper's μ, or a coating factor of 1) and its DLC-like level
    (:data:`coatgear.friction_levels.FRICTION_LEVELS`): the reference case and the coated case at the
    reference level (the modulus alone), then the coated case at the DLC-like level (modulus and friction:
    the coating as bought). Raises ValueError if a level is not on the sweep's grid.
    """
    from .paper import short_case_label

    labels = dict(labels or {})
    parameter = _single_parameter(points)
    level, low = FRICTION_LEVELS[parameter]
    symbol = {"friction_coefficient": "μ", "friction_coating_factor": "factor"}[parameter]
    rows, names, ticks = [], [], []
    for case, value in ((reference, level), (coated, level), (coated, low)):
        at = points[(points["case"].astype(str) == case) & (np.abs(points["value"].to_numpy(dtype=float) - value)
                                                            <= 1e-9)]
        if at.empty:
            raise ValueError(f"sweep has no point of case {case!r} at {parameter} = {value:g}")
        rows.append({"row": f"{case}@{value:g}", **{c: float(at[c].iloc[0]) for c, _ in FRICTION_BAR_METRICS},
                     **({"friction_power_W_unc": float(at["friction_power_W_unc"].iloc[0])}
                        if "friction_power_W_unc" in at.columns else {})})
        short = short_case_label(str(labels.get(case, case)), 24)
        if parameter == "friction_coating_factor" and case == reference:  # a coating factor is no uncoated pair's
            names.append(f"{short}, steel friction")
        else:
            names.append(f"{short}, {symbol} {value:g}" + (" (DLC-like)" if value != level else ""))
        ticks.append("")  # the narrow panels have no room for words: the legend names each colour
    return pd.DataFrame(rows), names, ticks


def friction_bars(points: pd.DataFrame, stem, reference: str, coated: str, *,
                  labels: Mapping[str, str] | None = None) -> list:
    """Fig. 14 with the coating's friction beside its modulus: the metrics of :func:`friction_bar_rows`, each with
    its change from the reference case at the reference level (:func:`coatgear.figures.paper.metrics_bars`)."""
    from .paper import metrics_bars

    table, names, ticks = friction_bar_rows(points, reference, coated, labels)
    keys = [str(k) for k in table["row"]]
    return metrics_bars(table, stem, columns=FRICTION_BAR_METRICS, label_column="row", labels=dict(zip(keys, names)),
                        reference=keys[0], reference_text=names[0], ticks=ticks)
