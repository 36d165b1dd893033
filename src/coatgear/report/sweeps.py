"""A few readable lines per sweep for the report: range, points, and what was found along it.

The report shows these lines instead of the sweep's rows; the full table is linked as
Parquet. Everything here is read from a sweep's ``points`` table (docs/outputs.md, "Sweep
tables"); nothing is recomputed.

What counts as found, along each (case, direction) series in order of the swept value:

- a **jump**: peak-to-peak DTE δ_pp between neighbouring points changes by more than
  :data:`JUMP_RATIO` (the larger over the smaller), the signature of a fold of the
  backlash nonlinearity (or of a resonance passed between two points);
- a **change of periodicity**: the label of the steady response changes (period-1 →
  period-2 is a period doubling, → chaotic …);
- **contact loss**: the values where the teeth separate (``frac_teeth_apart`` > 0);
- **hysteresis**: the values where the up- and down-sweep δ_pp differ by more than
  :data:`HYSTERESIS_REL` of the larger (coexisting orbits, reached from different sides);
- **the change against the reference case** (given one, for a sweep of several cases): the
  range of each other case's change of δ_pp and of the dynamic factor where both runs are
  one orbit (:func:`coatgear.analysis.sweep_change.change_against_case`), and where they
  are not.

A 2-D map (``parameter_y``) gives its grid, the extremes of δ_pp and of the dynamic
factor, and where they are.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np
import pandas as pd

from ..analysis.sweep_change import COEXISTING_REL, change_against_case

#: Neighbouring points whose δ_pp differ by more than this factor are a jump.
JUMP_RATIO = 1.5
#: Up and down δ_pp differing by more than this fraction of the larger is hysteresis.
HYSTERESIS_REL = COEXISTING_REL

#: (symbol, factor from the table's value, unit) of each swept parameter, for text.
PARAMETERS = {"mesh_frequency_Hz": ("f_m", 1e-3, "kHz"), "torque_pinion_Nm": ("T_p", 1.0, "N·m"),
              "coating_E_GPa": ("E_c", 1.0, "GPa"), "coating_thickness_um": ("t_c", 1.0, "µm"),
              "friction_coefficient": ("μ", 1.0, ""), "friction_coating_factor": ("μ_coated/μ_steel", 1.0, "")}


@dataclass(frozen=True)
class SweepSummary:
    """The report's lines of one sweep (plain text; the HTML layer escapes them)."""

    name: str
    lines: tuple[str, ...]


def _fmt(v: float) -> str:
    return f"{v:.4g}"


def _param(parameter: str) -> tuple[str, float, str]:
    return PARAMETERS.get(parameter, (parameter, 1.0, ""))


def _at(parameter: str, value: float) -> str:
    sym, factor, unit = _param(parameter)
    return f"{_fmt(value * factor)} {unit}".strip()


def _values(parameter: str, values: np.ndarray) -> str:
    v = np.unique(values[np.isfinite(values)])
    sym, factor, unit = _param(parameter)
    if v.size == 0:
        return f"{sym}: no points"
    steps = np.unique(np.round(np.diff(v), 9))
    spacing = f"step {_fmt(steps[0] * factor)} {unit}".strip() if steps.size == 1 else "uneven steps"
    return f"{sym} {_fmt(v[0] * factor)}–{_fmt(v[-1] * factor)} {unit} ({v.size} values, {spacing})"


def _ranges(parameter: str, values: np.ndarray) -> str:
    """'4–5.5 kHz, 9.5 kHz' for a sorted set of values on the sweep's grid (runs of neighbours joined)."""
    return ", ".join(f"{_at(parameter, a)}" if a == b else f"{_fmt(a * _param(parameter)[1])}–{_at(parameter, b)}"
                     for a, b in values)


def _runs(grid: np.ndarray, mask: np.ndarray) -> list[tuple[float, float]]:
    runs, start = [], None
    for i, m in enumerate(mask):
        if m and start is None:
            start = i
        if start is not None and (not m or i == len(mask) - 1):
            end = i if m else i - 1
            runs.append((float(grid[start]), float(grid[end])))
            start = None
    return runs


def _ordered(points: pd.DataFrame, labels: Mapping[str, str]) -> list[str]:
    """Cases in the order of ``labels`` (the caller's order), then any others in order of appearance."""
    present = list(dict.fromkeys(points["case"].astype(str)))
    return [c for c in labels if c in present] + [c for c in present if c not in labels]


def _series_lines(points: pd.DataFrame, parameter: str, labels: Mapping[str, str]) -> list[str]:
    lines = []
    order = {c: i for i, c in enumerate(_ordered(points, labels))}
    rank = {"up": 0, "down": 1}
    groups = sorted(points.groupby(["case", "direction"], sort=False),
                    key=lambda g: (order[str(g[0][0])], rank.get(str(g[0][1]), 2)))
    for (case, direction), s in groups:
        s = s.sort_values("value", kind="mergesort")
        x = s["value"].to_numpy(dtype=float)
        p2p = s["delta_m_p2p"].to_numpy(dtype=float)
        name = f"{labels.get(case, case)}" + ("" if direction == "none" else f", sweep {direction}")
        found = []
        i_max = int(np.nanargmax(p2p)) if np.isfinite(p2p).any() else None
        if i_max is not None:
            found.append(f"largest δ_pp {p2p[i_max] * 1e6:.3g} µm at {_at(parameter, x[i_max])}")
        hi, lo = np.fmax(p2p[1:], p2p[:-1]), np.fmin(p2p[1:], p2p[:-1])
        jumps = np.flatnonzero(hi > JUMP_RATIO * lo)
        if jumps.size:
            found.append("jumps of δ_pp between " + ", ".join(
                f"{_fmt(x[j] * _param(parameter)[1])} and {_at(parameter, x[j + 1])} "
                f"({p2p[j] * 1e6:.3g} → {p2p[j + 1] * 1e6:.3g} µm)" for j in jumps))
        if "periodicity" in s.columns:
            cats = s["periodicity"].astype(str).to_numpy()
            changes = [f"{cats[j]} → {cats[j + 1]} between {_fmt(x[j] * _param(parameter)[1])} and "
                       f"{_at(parameter, x[j + 1])}" for j in range(len(cats) - 1) if cats[j] != cats[j + 1]]
            found.append("periodicity " + ("; ".join(changes) if changes else f"{cats[0]} throughout"))
        if "frac_teeth_apart" in s.columns:
            apart = s["frac_teeth_apart"].to_numpy(dtype=float) > 0
            found.append("teeth separate at " + _ranges(parameter, _runs(x, apart)) if apart.any()
                         else "teeth stay in contact")
        lines.append(f"{name}: " + "; ".join(found) + ".")
    return lines


def _hysteresis_lines(points: pd.DataFrame, parameter: str, labels: Mapping[str, str]) -> list[str]:
    lines = []
    for case in _ordered(points, labels):
        s = points[points["case"].astype(str) == case]
        up = s[s["direction"] == "up"].set_index("value")["delta_m_p2p"]
        down = s[s["direction"] == "down"].set_index("value")["delta_m_p2p"]
        common = up.index.intersection(down.index).sort_values()
        if common.empty:
            continue
        a, b = up.loc[common].to_numpy(dtype=float), down.loc[common].to_numpy(dtype=float)
        differ = np.abs(a - b) > HYSTERESIS_REL * np.fmax(a, b)
        where = _ranges(parameter, _runs(common.to_numpy(dtype=float), differ)) if differ.any() else "none"
        lines.append(f"{labels.get(case, case)}: up and down sweeps differ (hysteresis) at {where}.")
    return lines


def _pct_at(row, parameter: str) -> str:
    """'−5.67 % (2.75 kHz, sweep down)': a change and where it is."""
    pct = f"{row['change_pct']:+.2f}".replace("-", "−")
    return f"{pct} % ({_at(parameter, row['value'])}, sweep {row['direction']})"


def _change_lines(points: pd.DataFrame, parameter: str, labels: Mapping[str, str], reference: str | None) -> list[str]:
    """Each other case's change of δ_pp and of the dynamic factor against ``reference``."""
    if not reference or reference not in set(points["case"].astype(str)) or points["case"].nunique() < 2:
        return []
    changes = {m: change_against_case(points, reference, m) for m in ("delta_m_p2p", "dynamic_factor")}
    lines = []
    for case in _ordered(points, labels):
        if case == reference:
            continue
        head = f"{labels.get(case, case)} against {labels.get(reference, reference)}"
        c = changes["delta_m_p2p"][changes["delta_m_p2p"]["case"] == case]  # "comparable" is the same for both
        if not c["comparable"].any():
            lines.append(f"{head}: no point where both runs are one orbit.")
            continue
        parts = []
        for m, what in (("delta_m_p2p", "δ_pp"), ("dynamic_factor", "dynamic factor")):
            ok = changes[m][(changes[m]["case"] == case) & changes[m]["comparable"]]
            lo, hi = ok.loc[ok["change_pct"].idxmin()], ok.loc[ok["change_pct"].idxmax()]
            parts.append(f"{what} {_pct_at(lo, parameter)} to {_pct_at(hi, parameter)}")
        grid = np.unique(c["value"].to_numpy(dtype=float))
        off = np.isin(grid, c.loc[~c["comparable"], "value"].to_numpy(dtype=float))
        where = (f"; not one orbit (periodicity, contact or coexisting orbits differ) at "
                 f"{_ranges(parameter, _runs(grid, off))}") if off.any() else ""
        lines.append(f"{head}, where both runs are one orbit ({int(c['comparable'].sum())} of {len(c)} points): "
                     + "; ".join(parts) + where + ".")
    return lines


def _map_lines(points: pd.DataFrame, parameter: str, parameter_y: str) -> list[str]:
    lines = [f"Grid: {_values(parameter, points['value'].to_numpy(dtype=float))} × "
             f"{_values(parameter_y, points['value_y'].to_numpy(dtype=float))}; {len(points)} points."]
    for col, what, factor, unit in (("delta_m_p2p", "δ_pp", 1e6, " µm"), ("dynamic_factor", "dynamic factor", 1.0, "")):
        if col not in points.columns:
            continue
        v = points[col].to_numpy(dtype=float)
        if not np.isfinite(v).any():
            continue
        i, j = int(np.nanargmin(v)), int(np.nanargmax(v))
        where = lambda k: (f"{_param(parameter)[0]} = {_at(parameter, points['value'].iloc[k])}, "  # noqa: E731
                           f"{_param(parameter_y)[0]} = {_at(parameter_y, points['value_y'].iloc[k])}")
        lines.append(f"{what}: {v[i] * factor:.4g}{unit} ({where(i)}) to {v[j] * factor:.4g}{unit} ({where(j)}).")
    if "periodicity" in points.columns:
        counts = points["periodicity"].astype(str).value_counts()
        lines.append("Periodicity: " + ", ".join(f"{k} {n}" for k, n in counts.items()) + " points.")
    return lines


def sweep_summary(name: str, points: pd.DataFrame, labels: Mapping[str, str] | None = None,
                  reference: str | None = None) -> SweepSummary:
    """The report's lines for one sweep's ``points`` table (brute-force sweeps and maps).

    ``labels``: case -> label, in the order the cases are listed (the others follow).
    ``reference``: the case the others' changes are given against (the sweep's uncoated case).
    """
    labels = dict(labels or {})
    if points.empty:
        return SweepSummary(name, ("No points.",))
    parameter = str(points["parameter"].iloc[0])
    cases = ", ".join(labels.get(c, c) for c in _ordered(points, labels))
    parameter_y = str(points["parameter_y"].iloc[0]) if "parameter_y" in points.columns else ""
    is_map = bool(parameter_y) and pd.to_numeric(points.get("value_y"), errors="coerce").notna().any()
    if is_map:
        return SweepSummary(name, (f"Design map over {_param(parameter)[0]} × {_param(parameter_y)[0]} for {cases}.",
                                   *_map_lines(points, parameter, parameter_y)))
    directions = sorted(set(points["direction"].astype(str)))
    head = (f"{_values(parameter, points['value'].to_numpy(dtype=float))}; {len(points)} points for {cases} "
            f"({', '.join(directions)}).")
    return SweepSummary(name, (head, *_series_lines(points, parameter, labels),
                               *_hysteresis_lines(points, parameter, labels),
                               *_change_lines(points, parameter, labels, reference)))
