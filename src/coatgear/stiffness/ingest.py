"""Ingest an external mesh-stiffness table (FE, KISSsoft, …) into the normalised table.

The user brings a CSV or Parquet file with one abscissa column and one or two
stiffness columns; :class:`TableSpec` says which columns, which units and how the
table is aligned. :func:`ingest_stiffness_table` turns it into the table of
:mod:`coatgear.stiffness.table` (one row per mesh phase in [0, 1), phase 0 = a
new pair enters at ``s_start``), so the dynamics cannot tell it from the
built-in model. The user-facing description is ``docs/ingest.md``.

Conventions (all in ``docs/ingest.md``):

* **Abscissa** — pinion rotation angle (``deg`` or ``rad``; one mesh period is
  2π/z_p) or mesh phase (``mesh_phase``, 1 = one mesh period). ``angle_offset``
  (in the abscissa's unit) is the angle of the table's zero *after* the entry of
  a new pair at ``s_start``: mesh phase φ = (abscissa + angle_offset) / period.
  Angles must increase strictly in the direction of pinion rotation.
* **Quantity** — ``total``: one column, the mesh stiffness k_mesh(φ);
  ``per_pair`` with one column: a single pair's stiffness over its whole
  engagement versus the angle from that pair's entry (0 … ε_α periods);
  ``per_pair`` with two columns: k_pair0, k_pair1 on the mesh-phase convention
  of :mod:`coatgear.stiffness.table` (pair 1 is zero in the single-contact zone).
* **Resampling** — linear interpolation, periodic, *piecewise between the two
  contact switches* φ = 0 (a pair enters) and φ = ε_α − 1 (a pair leaves), so
  the TVMS jumps stay sharp at their geometric places instead of being smeared
  over one source interval; between the last source point of a zone and the
  switch, values are extrapolated linearly from that zone's end interval.
  A spline would ring at the jumps.
* **Split of a total-only table** — from the per-pair ratio of a reference table
  of the same geometry (the built-in model) when one is given; otherwise from the
  contact state: single-contact zone all to the one pair, double-contact zone in
  proportion to the parabolic single-pair shape g(u) = 1 − 0.4 (2u − 1)²,
  u = (s − s_start)/(s_end − s_start) (the pair stiffness at the two ends of the
  path is 60 % of its value mid-path; an assumption, documented as such).
  Either way k_pair0 + k_pair1 equals the given total.

Every error a table can cause ends in one :class:`StiffnessTableError` naming the
file, the column or row and the value.
"""

from __future__ import annotations

import difflib
import hashlib
import io
import math
import os
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any, Mapping

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from ..geometry import MeshGeometry
from .table import (
    StiffnessTableError,
    pair_positions_m,
    phase_grid,
    table_from_pair_curve,
    table_from_pairs,
    validate_table,
)

ABSCISSA_UNITS = ("deg", "rad", "mesh_phase")
QUANTITIES = ("total", "per_pair")
COVERAGES = ("one_period", "multi_period")
SPLITS = ("auto", "reference", "geometric")
FORMAT_BY_SUFFIX = {".csv": "csv", ".parquet": "parquet", ".pq": "parquet"}
#: stiffness unit → factor to N/m; "N/(mm*um)" is per unit face width and is multiplied by b [mm] in addition
STIFFNESS_UNITS = {"N/m": 1.0, "N/mm": 1e3, "N/um": 1e6, "N/(mm*um)": 1e6}
UNIT_ALIASES = {
    "N/µm": "N/um",
    "N/μm": "N/um",
    "N/(mm*µm)": "N/(mm*um)",
    "N/(mm*μm)": "N/(mm*um)",
    "N/(mm·µm)": "N/(mm*um)",
    "N/(mm·um)": "N/(mm*um)",
    "N/mm/um": "N/(mm*um)",
}
PLAUSIBLE_MEAN_N_PER_M = (1e6, 1e11)
MIN_ROWS_PER_PERIOD = 8
PAIR_SHAPE_END_RATIO = 0.6  # g(0) = g(1) = 0.6 of the mid-path value


class TableSpecError(StiffnessTableError):
    """A stiffness-table spec (config) with an unknown key or a bad value."""


# --------------------------------------------------------------------------- spec


def _choice(value: Any, allowed: tuple[str, ...], key: str, where: str) -> str:
    if not isinstance(value, str) or value not in allowed:
        raise TableSpecError(f"{where}.{key}: {value!r} is not one of {list(allowed)}")
    return value


def _text(value: Any, key: str, where: str) -> str:
    if isinstance(value, os.PathLike):
        value = os.fspath(value)
    if not isinstance(value, str) or not value.strip():
        raise TableSpecError(f"{where}.{key}: {value!r} must be a non-empty string")
    return value


def _number(value: Any, key: str, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)) or not math.isfinite(value):
        raise TableSpecError(f"{where}.{key}: {value!r} must be a finite number")
    return float(value)


def _stiffness_columns(value: Any, quantity: str, where: str) -> tuple[str, ...]:
    cols = (value,) if isinstance(value, str) else value
    if not isinstance(cols, (list, tuple)) or not all(isinstance(c, str) and c for c in cols):
        raise TableSpecError(f"{where}.stiffness: {value!r} must be a column name or a list of column names")
    allowed = (1,) if quantity == "total" else (1, 2)
    if len(cols) not in allowed:
        raise TableSpecError(
            f"{where}.stiffness: {value!r} has {len(cols)} columns; quantity {quantity!r} takes "
            + ("one (the mesh stiffness)" if quantity == "total" else "one (a pair's curve from its entry) or two (pair0, pair1)")
        )
    return tuple(cols)


def _format(path: str, fmt: Any, where: str) -> str:
    if fmt is not None:
        return _choice(fmt, ("csv", "parquet"), "format", where)
    suffix = Path(path).suffix.lower()
    if suffix not in FORMAT_BY_SUFFIX:
        raise TableSpecError(
            f"{where}.path: {path!r}: cannot infer the format from suffix {suffix!r} "
            f"(known: {sorted(FORMAT_BY_SUFFIX)}); rename the file or set {where}.format"
        )
    return FORMAT_BY_SUFFIX[suffix]


def _normalise(d: Mapping[str, Any], where: str) -> dict[str, Any]:
    """Checked, normalised keyword arguments of :class:`TableSpec` (raise TableSpecError)."""
    out: dict[str, Any] = {}
    for key in ("path", "abscissa", "abscissa_unit", "stiffness", "stiffness_unit"):
        if d.get(key) is None:
            raise TableSpecError(f"{where}: required key {key!r} is missing")
    out["path"] = _text(d["path"], "path", where)
    out["format"] = _format(out["path"], d.get("format"), where)
    out["abscissa"] = _text(d["abscissa"], "abscissa", where)
    out["abscissa_unit"] = _choice(d["abscissa_unit"], ABSCISSA_UNITS, "abscissa_unit", where)
    out["quantity"] = _choice(d.get("quantity", "total"), QUANTITIES, "quantity", where)
    out["stiffness"] = _stiffness_columns(d["stiffness"], out["quantity"], where)
    unit = d["stiffness_unit"]
    unit = UNIT_ALIASES.get(unit, unit) if isinstance(unit, str) else unit
    out["stiffness_unit"] = _choice(unit, tuple(STIFFNESS_UNITS), "stiffness_unit", where)
    out["angle_offset"] = _number(d.get("angle_offset", 0.0), "angle_offset", where)
    out["coverage"] = _choice(d.get("coverage", "one_period"), COVERAGES, "coverage", where)
    tol = _number(d.get("periodicity_tolerance", 0.02), "periodicity_tolerance", where)
    if not 0.0 < tol < 1.0:
        raise TableSpecError(f"{where}.periodicity_tolerance: {tol!r} must lie in (0, 1)")
    out["periodicity_tolerance"] = tol
    out["split"] = _choice(d.get("split", "auto"), SPLITS, "split", where)
    if out["quantity"] == "per_pair" and out["split"] != "auto":
        raise TableSpecError(f"{where}.split: {out['split']!r} applies to quantity 'total' only")
    return out


@dataclass(frozen=True)
class TableSpec:
    """How to read one external stiffness table (see the module docstring and docs/ingest.md).

    ``angle_offset`` is in the abscissa's unit; ``stiffness`` holds one or two column names;
    ``periodicity_tolerance`` is the allowed median relative mismatch between mesh periods
    of a ``multi_period`` table.
    """

    path: str
    abscissa: str
    abscissa_unit: str
    stiffness: tuple[str, ...]
    stiffness_unit: str
    quantity: str = "total"
    format: str | None = None
    angle_offset: float = 0.0
    coverage: str = "one_period"
    periodicity_tolerance: float = 0.02
    split: str = "auto"

    def __post_init__(self) -> None:
        clean = _normalise({f.name: getattr(self, f.name) for f in fields(self)}, "TableSpec")
        for key, value in clean.items():
            object.__setattr__(self, key, value)

    @classmethod
    def from_mapping(cls, d: Mapping[str, Any], where: str = "stiffness_table") -> "TableSpec":
        """Build from a config mapping; unknown keys and bad values raise TableSpecError naming them."""
        if not isinstance(d, Mapping):
            raise TableSpecError(f"{where}: expected a mapping, got {type(d).__name__} {d!r}")
        allowed = [f.name for f in fields(cls)]
        for key in d:
            if key not in allowed:
                near = difflib.get_close_matches(str(key), allowed, n=1)
                hint = f" (did you mean {near[0]!r}?)" if near else ""
                raise TableSpecError(f"{where}: unknown key {key!r}{hint}; allowed keys: {allowed}")
        return cls(**_normalise(d, where))

    @property
    def layout(self) -> str:
        """'total', 'pair_curve' (one pair over its engagement) or 'pair0_pair1'."""
        if self.quantity == "total":
            return "total"
        return "pair_curve" if len(self.stiffness) == 1 else "pair0_pair1"

    def as_dict(self, path_name_only: bool = True) -> dict[str, Any]:
        """Plain mapping (the file name only, unless asked otherwise: no absolute paths in metadata)."""
        out = {f.name: getattr(self, f.name) for f in fields(self)}
        out["stiffness"] = list(self.stiffness)
        if path_name_only:
            out["path"] = Path(self.path).name
        return out


def angle_offset_for_position(geom: MeshGeometry, s_m: float, unit: str = "deg") -> float:
    """``angle_offset`` of a table whose zero is the instant the entering pair is at LOA position ``s_m``.

    The pinion turns by (s − s_start)/r_bp while a contact point advances from s_start to s
    (docs/model.md), e.g. ``s_m = geom.s_pitch_m`` for a table starting at the pitch point.
    """
    theta = (s_m - geom.s_start_m) / geom.base_radius_pinion_m
    if unit == "rad":
        return float(theta)
    if unit == "deg":
        return float(np.rad2deg(theta))
    if unit == "mesh_phase":
        return float(theta / geom.mesh_angle_pinion_rad)
    raise ValueError(f"unit={unit!r} is not one of {list(ABSCISSA_UNITS)}")


# --------------------------------------------------------------------------- reading


def _read_bytes(spec: TableSpec) -> bytes:
    try:
        return Path(spec.path).read_bytes()
    except OSError as exc:
        raise StiffnessTableError(f"stiffness table {spec.path!r}: cannot be read ({exc.strerror or exc})") from None


def _parse(raw: bytes, spec: TableSpec) -> pd.DataFrame:
    try:
        if spec.format == "csv":
            data = pd.read_csv(io.BytesIO(raw), comment="#", skipinitialspace=True)
        else:
            # pyarrow directly: pandas' read_parquet goes through the threaded dataset
            # reader, which here occasionally aborts the interpreter at exit
            data = pq.read_table(pa.BufferReader(raw)).to_pandas()
    except Exception as exc:  # noqa: BLE001 - any parser failure is one user-facing error
        raise StiffnessTableError(
            f"stiffness table {spec.path!r}: unreadable as {spec.format} ({type(exc).__name__}: {exc})"
        ) from None
    if len(data) == 0:
        raise StiffnessTableError(f"stiffness table {spec.path!r}: no data rows")
    data.columns = [str(c).strip() for c in data.columns]
    return data


def _require_columns(data: pd.DataFrame, spec: TableSpec) -> None:
    wanted = [spec.abscissa, *spec.stiffness]
    missing = [c for c in wanted if c not in data.columns]
    if missing:
        raise StiffnessTableError(
            f"stiffness table {spec.path!r}: column(s) {missing} not found; available columns: {list(data.columns)}"
        )


def _show(value: Any) -> str:
    """repr of a cell value without numpy's type wrapper (np.float64(0.1) → 0.1)."""
    return repr(value.item() if isinstance(value, np.generic) else value)


def _numeric(data: pd.DataFrame, col: str, src: str) -> np.ndarray:
    """Finite float values of one column; the first bad cell is named by row (0-based data row)."""
    raw = data[col]
    vals = pd.to_numeric(raw, errors="coerce").to_numpy(dtype=float)
    bad = np.flatnonzero(~np.isfinite(vals))
    if bad.size:
        i = int(bad[0])
        raise StiffnessTableError(
            f"stiffness table {src!r}: column {col!r} row {i} has value {_show(raw.iloc[i])} "
            f"(not a finite number; rows count from 0 after the header)"
        )
    return vals


def _check_increasing(a: np.ndarray, col: str, src: str) -> None:
    d = np.diff(a)
    bad = np.flatnonzero(d <= 0)
    if bad.size == 0:
        return
    i = int(bad[0])
    if d[i] == 0:
        raise StiffnessTableError(f"stiffness table {src!r}: column {col!r} repeats the value {_show(a[i])} at rows {i} and {i + 1}")
    raise StiffnessTableError(
        f"stiffness table {src!r}: column {col!r} is not strictly increasing: row {i + 1} has {_show(a[i + 1])} "
        f"after row {i} with {_show(a[i])} (angles must increase with pinion rotation; sort the table or flip the sign)"
    )


def _check_positive(v: np.ndarray, rows: np.ndarray, col: str, src: str, unit: str, allow_zero: bool = False) -> None:
    bad = np.flatnonzero(v < 0) if allow_zero else np.flatnonzero(v <= 0)
    if bad.size:
        i = int(bad[0])
        need = "negative" if allow_zero else "non-positive"
        raise StiffnessTableError(
            f"stiffness table {src!r}: column {col!r} row {int(rows[i])} has {need} stiffness {_show(v[i])} {unit}"
        )


def _unit_factor_to_N_per_m(unit: str, geom: MeshGeometry) -> float:
    factor = STIFFNESS_UNITS[unit]
    return factor * geom.spec.face_width_m * 1e3 if unit == "N/(mm*um)" else factor


def _check_magnitude(v_raw: np.ndarray, col: str, src: str, unit: str, geom: MeshGeometry) -> None:
    lo, hi = PLAUSIBLE_MEAN_N_PER_M
    mean_raw = float(np.mean(v_raw))
    mean = mean_raw * _unit_factor_to_N_per_m(unit, geom)
    if lo <= mean <= hi:
        return
    candidates = []
    for other in STIFFNESS_UNITS:
        m = mean_raw * _unit_factor_to_N_per_m(other, geom)
        if other != unit and 1e7 <= m <= 1e10:
            candidates.append((abs(math.log10(m / 3e8)), other))
    hint = (
        f"looks like {min(candidates)[1]} given as {unit}: set stiffness_unit: '{min(candidates)[1]}'"
        if candidates
        else "check the column and its unit"
    )
    raise StiffnessTableError(
        f"stiffness table {src!r}: column {col!r} has mean {mean_raw:.4g} {unit} = {mean:.3g} N/m, outside the "
        f"plausible range [{lo:.0e}, {hi:.0e}] N/m for a gear mesh; {hint}"
    )


def _abscissa_in_periods(a: np.ndarray, spec: TableSpec, geom: MeshGeometry) -> np.ndarray:
    """Abscissa + offset in mesh periods from the entry of a new pair."""
    shifted = a + spec.angle_offset
    if spec.abscissa_unit == "mesh_phase":
        return shifted
    period = 360.0 / geom.spec.z_pinion if spec.abscissa_unit == "deg" else geom.mesh_angle_pinion_rad
    return shifted / period


def _period_text(periods: float, geom: MeshGeometry) -> str:
    return f"{periods:.4g} mesh periods = {periods * 360.0 / geom.spec.z_pinion:.4g} deg of pinion rotation"


# --------------------------------------------------------------------------- one period


def _select_period(x: np.ndarray, spec: TableSpec, geom: MeshGeometry) -> tuple[np.ndarray, bool]:
    """Boolean mask of the rows of one mesh period (the first), and whether an endpoint row was dropped."""
    src, n = spec.path, len(x)
    if n < 2:
        raise StiffnessTableError(f"stiffness table {src!r}: only {n} row(s), at least {MIN_ROWS_PER_PERIOD} per mesh period needed")
    dx = float(np.median(np.diff(x)))
    span = float(x[-1] - x[0])
    one = f"one mesh period is {360.0 / geom.spec.z_pinion:.4g} deg = 360 deg/z_p (z_p = {geom.spec.z_pinion})"
    if span < 1.0 - 1.5 * dx:
        raise StiffnessTableError(
            f"stiffness table {src!r}: column {spec.abscissa!r} covers {_period_text(span, geom)}, "
            f"less than a full mesh period; {one}"
        )
    if spec.coverage == "one_period":
        if span > 1.0 + 0.25 * dx:
            raise StiffnessTableError(
                f"stiffness table {src!r}: column {spec.abscissa!r} covers {_period_text(span, geom)}, more than one "
                f"mesh period ({one}); set coverage: multi_period to take the first period"
            )
        endpoint = abs(span - 1.0) <= 0.25 * dx
        keep = np.ones(n, dtype=bool)
        keep[-1] = not endpoint
        return keep, endpoint
    keep = x < x[0] + 1.0 - 0.25 * dx
    return keep, False


def _periodic_interp(p_src: np.ndarray, v_src: np.ndarray, p_tgt: np.ndarray) -> np.ndarray:
    """Plain periodic linear interpolation on [0, 1)."""
    p_ext = np.concatenate([p_src - 1.0, p_src, p_src + 1.0])
    return np.interp(p_tgt, p_ext, np.tile(v_src, 3))


def _check_periodicity(x: np.ndarray, v: np.ndarray, keep: np.ndarray, col: str, spec: TableSpec, factor: float) -> float | None:
    """Median relative mismatch of the rows after the first period against it; raise above the tolerance."""
    rest = np.flatnonzero(~keep)
    if rest.size == 0:
        return None
    first = np.flatnonzero(keep)
    p_first, order = _wrap_sorted(x[first])
    expected = _periodic_interp(p_first, v[first][order], np.mod(x[rest], 1.0))
    scale = float(np.mean(v[first]))
    rel = np.abs(v[rest] - expected) / scale
    mismatch = float(np.median(rel))
    if mismatch > spec.periodicity_tolerance:
        w = int(np.argmax(rel))
        raise StiffnessTableError(
            f"stiffness table {spec.path!r}: column {col!r} rows {int(rest[0])}-{int(rest[-1])} (after the first mesh "
            f"period) differ from the first period by a median {100 * mismatch:.3g} % (tolerance "
            f"{100 * spec.periodicity_tolerance:.3g} %); worst row {int(rest[w])}: {v[rest[w]] / factor:.6g} vs "
            f"{expected[w] / factor:.6g} {spec.stiffness_unit}; check z_p, the abscissa unit and the load case"
        )
    return mismatch


def _wrap_sorted(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Phases in [0, 1) of one period's rows, sorted, and the sorting order."""
    p = np.mod(x, 1.0)
    p[p >= 1.0] = 0.0
    order = np.argsort(p, kind="stable")
    return p[order], order


# --------------------------------------------------------------------------- resampling


def _zone(phase: np.ndarray, double_end: float) -> np.ndarray:
    """0 in the double-contact zone [0, ε_α − 1] (as in table_from_pairs), 1 in the single-contact zone."""
    return (phase > double_end * (1 + 1e-12) + 1e-15).astype(int)


def _interp_extrapolated(p: np.ndarray, v: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Linear interpolation inside [p0, pn], linear extrapolation from the end intervals outside.

    Targets outside lie within one source spacing of a zone end (the zone is bounded by a
    contact switch), so the extrapolation error is O(k'' Δ²) like the interpolation's; a
    guard clip to [0.5 min v, 1.5 max v] stops a noisy end interval from running away.
    """
    out = np.interp(t, p, v)
    lo, hi = t < p[0], t > p[-1]
    out[lo] = v[0] + (t[lo] - p[0]) * (v[1] - v[0]) / (p[1] - p[0])
    out[hi] = v[-1] + (t[hi] - p[-1]) * (v[-1] - v[-2]) / (p[-1] - p[-2])
    return np.clip(out, 0.5 * v.min(), 1.5 * v.max())


def resample_periodic(p_src: np.ndarray, v_src: np.ndarray, p_tgt: np.ndarray, double_end: float) -> tuple[np.ndarray, bool]:
    """Periodic linear resampling with the contact switches φ = 0 and φ = ε_α − 1 kept sharp.

    Each zone is interpolated from its own source points only. Falls back to plain periodic
    interpolation (second value False) when a zone holds fewer than two source points.
    """
    z_src, z_tgt = _zone(p_src, double_end), _zone(p_tgt, double_end)
    if min(np.count_nonzero(z_src == 0), np.count_nonzero(z_src == 1)) < 2:
        return _periodic_interp(p_src, v_src, p_tgt), False
    out = np.empty_like(p_tgt, dtype=float)
    for zone in (0, 1):
        s, t = z_src == zone, z_tgt == zone
        out[t] = _interp_extrapolated(p_src[s], v_src[s], p_tgt[t])
    return out, True


# --------------------------------------------------------------------------- split


def pair_shape(geom: MeshGeometry, s_m: np.ndarray) -> np.ndarray:
    """Assumed single-pair stiffness shape g(u) = 1 − 0.4 (2u − 1)² along the path of contact (g ∈ [0.6, 1])."""
    u = (np.asarray(s_m, dtype=float) - geom.s_start_m) / (geom.s_end_m - geom.s_start_m)
    return 1.0 - (1.0 - PAIR_SHAPE_END_RATIO) * (2.0 * u - 1.0) ** 2


def _in_contact_pair1(geom: MeshGeometry, phase: np.ndarray) -> np.ndarray:
    _, s1 = pair_positions_m(geom, phase)
    return s1 <= geom.s_end_m * (1 + 1e-12)


def _split_geometric(geom: MeshGeometry, phase: np.ndarray) -> np.ndarray:
    """Pair-0 share of the total: 1 in single contact, g(s0)/(g(s0)+g(s1)) in double contact."""
    s0, s1 = pair_positions_m(geom, phase)
    g0, g1 = pair_shape(geom, s0), pair_shape(geom, s1)
    return np.where(_in_contact_pair1(geom, phase), g0 / (g0 + g1), 1.0)


def _split_reference(geom: MeshGeometry, phase: np.ndarray, ref: pd.DataFrame) -> np.ndarray:
    """Pair-0 share of the total taken from a reference table of the same geometry."""
    validate_table(ref, source="reference_table")
    p_ref = ref["mesh_phase"].to_numpy(dtype=float)
    s0_expected, _ = pair_positions_m(geom, p_ref)
    dev = np.abs(ref["s_pair0_m"].to_numpy(dtype=float) - s0_expected)
    if np.any(dev > 1e-6 * geom.base_pitch_m):
        i = int(np.argmax(dev))
        raise StiffnessTableError(
            f"reference_table: s_pair0_m row {i} = {_show(ref['s_pair0_m'].iloc[i])} m, this geometry puts pair 0 at "
            f"{_show(s0_expected[i])} m: the reference table is for another gear pair"
        )
    k0, k1 = ref["k_pair0_N_per_m"].to_numpy(dtype=float), ref["k_pair1_N_per_m"].to_numpy(dtype=float)
    share, _ = resample_periodic(p_ref, k0 / (k0 + k1), phase, geom.contact_ratio - 1.0)
    return np.where(_in_contact_pair1(geom, phase), share, 1.0)


def split_total(
    geom: MeshGeometry, phase: np.ndarray, total: np.ndarray, method: str, reference_table: pd.DataFrame | None
) -> tuple[np.ndarray, np.ndarray, str]:
    """Per-pair stiffness (k_pair0, k_pair1) whose sum is ``total``; and the method used."""
    if method == "reference" and reference_table is None:
        raise StiffnessTableError("split: 'reference' needs a reference_table (the built-in model of the same geometry)")
    use_ref = reference_table is not None and method in ("auto", "reference")
    share = _split_reference(geom, phase, reference_table) if use_ref else _split_geometric(geom, phase)
    k0 = share * total
    k1 = np.where(_in_contact_pair1(geom, phase), total - k0, 0.0)
    return k0, k1, ("reference_table_ratio" if use_ref else "geometric_parabolic_shape")


# --------------------------------------------------------------------------- layouts


def _periodic_layout(x, cols, spec, geom, phase, reference_table, factor):
    """Total or pair0/pair1 tables: one period, periodicity check, resampling, split."""
    keep, endpoint = _select_period(x, spec, geom)
    n_used = int(np.count_nonzero(keep))
    if n_used < MIN_ROWS_PER_PERIOD:
        raise StiffnessTableError(
            f"stiffness table {spec.path!r}: only {n_used} rows in one mesh period, at least {MIN_ROWS_PER_PERIOD} needed"
        )
    mismatch = [_check_periodicity(x, v, keep, c, spec, factor) for c, v in cols.items()]
    p_src, order = _wrap_sorted(x[keep])
    double_end = geom.contact_ratio - 1.0
    resampled, honoured = {}, True
    for c, v in cols.items():
        resampled[c], ok = resample_periodic(p_src, v[keep][order], phase, double_end)
        honoured &= ok
    names = list(cols)
    if spec.layout == "total":
        k0, k1, split = split_total(geom, phase, resampled[names[0]], spec.split, reference_table)
    else:
        k0, k1, split = resampled[names[0]], resampled[names[1]], "none (per-pair table)"
    info = {
        "rows_used": n_used,
        "endpoint_row_dropped": endpoint,
        "period_taken_mesh_periods": [float(x[keep][0]), float(x[keep][0]) + 1.0],
        "periodicity_median_mismatch": max((m for m in mismatch if m is not None), default=None),
        "jumps_honoured": honoured,
        "split_method": split,
    }
    return k0, k1, info


def _pair_curve_layout(x, v, v_raw, spec, geom, n_phase):
    """One pair's stiffness over its engagement [0, ε_α] periods from its entry → normalised table."""
    eps = geom.contact_ratio
    dx = float(np.median(np.diff(x))) if len(x) > 1 else 1.0
    eng = (x >= -0.25 * dx) & (x <= eps + 0.25 * dx)
    rows = np.flatnonzero(eng)
    if rows.size == 0 or x[rows[0]] > 1.5 * dx or x[rows[-1]] < eps - 1.5 * dx:
        lo, hi = (x[rows[0]], x[rows[-1]]) if rows.size else (x[0], x[-1])
        raise StiffnessTableError(
            f"stiffness table {spec.path!r}: column {spec.abscissa!r} covers {lo:.4g} to {hi:.4g} mesh periods from the "
            f"entry of the pair; its engagement runs from 0 to eps_alpha = {eps:.4g} ({_period_text(eps, geom)}); "
            f"check angle_offset"
        )
    need = math.ceil(MIN_ROWS_PER_PERIOD * eps)
    if rows.size < need:
        raise StiffnessTableError(
            f"stiffness table {spec.path!r}: only {rows.size} rows over the engagement of the pair, at least {need} needed "
            f"({MIN_ROWS_PER_PERIOD} per mesh period)"
        )
    _check_positive(v_raw[rows], rows, spec.stiffness[0], spec.path, spec.stiffness_unit)
    k = v[rows]
    s = geom.s_start_m + x[rows] * geom.base_pitch_m
    if s[0] > geom.s_start_m:
        s, k = np.concatenate([[geom.s_start_m], s]), np.concatenate([[k[0]], k])
    if s[-1] < geom.s_end_m:
        s, k = np.concatenate([s, [geom.s_end_m]]), np.concatenate([k, [k[-1]]])
    df = table_from_pair_curve(geom, s, k, n_phase)
    info = {
        "rows_used": int(rows.size),
        "rows_outside_engagement": int(len(x) - rows.size),
        "jumps_honoured": True,
        "split_method": "none (single pair curve)",
    }
    return df["k_pair0_N_per_m"].to_numpy(), df["k_pair1_N_per_m"].to_numpy(), info


# --------------------------------------------------------------------------- entry


def ingest_stiffness_table(
    spec: TableSpec, geom: MeshGeometry, n_phase: int, reference_table: pd.DataFrame | None = None
) -> tuple[pd.DataFrame, dict[str, Any]]:
    """Read, check, align, resample (and for a total-only table, split) an external table.

    Returns the normalised table (columns of :data:`coatgear.stiffness.table.TABLE_COLUMNS`)
    and metadata: source file name and sha256 of its bytes, the spec (file name only), the
    split method and what was done to the rows. Any problem raises one StiffnessTableError.
    """
    phase = phase_grid(n_phase)
    raw = _read_bytes(spec)
    data = _parse(raw, spec)
    _require_columns(data, spec)
    src, unit = spec.path, spec.stiffness_unit
    a = _numeric(data, spec.abscissa, src)
    cols_raw = {c: _numeric(data, c, src) for c in spec.stiffness}
    _check_increasing(a, spec.abscissa, src)
    rows = np.arange(len(a))
    if spec.layout != "pair_curve":
        first, *others = spec.stiffness
        _check_positive(cols_raw[first], rows, first, src, unit)
        for c in others:
            _check_positive(cols_raw[c], rows, c, src, unit, allow_zero=True)
    head = spec.stiffness[0]
    engaged = cols_raw[head][cols_raw[head] > 0] if spec.layout == "pair_curve" else cols_raw[head]
    _check_magnitude(engaged if engaged.size else cols_raw[head], head, src, unit, geom)
    factor = _unit_factor_to_N_per_m(unit, geom)
    cols = {c: v * factor for c, v in cols_raw.items()}
    x = _abscissa_in_periods(a, spec, geom)
    if spec.layout == "pair_curve":
        k0, k1, info = _pair_curve_layout(x, cols[head], cols_raw[head], spec, geom, n_phase)
    else:
        k0, k1, info = _periodic_layout(x, cols, spec, geom, phase, reference_table, factor)
    table = table_from_pairs(geom, phase, k0, k1)
    validate_table(table, source=f"stiffness table {src!r} after ingestion")
    meta = {
        "source_file": Path(src).name,
        "source_sha256": hashlib.sha256(raw).hexdigest(),
        "spec": spec.as_dict(),
        "layout": spec.layout,
        "n_phase": n_phase,
        "rows_read": int(len(a)),
        "interpolation": "linear, periodic, piecewise between the contact switches",
        "switch_phases": [0.0, float(geom.contact_ratio - 1.0)],
        "unit_factor_to_N_per_m": factor,
        **info,
    }
    return table, meta
