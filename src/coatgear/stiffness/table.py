"""The normalised mesh-stiffness table: the one contract between stiffness and dynamics.

One row per mesh phase φ ∈ [0, 1) on a uniform grid (endpoint excluded, the
table is periodic). Mesh phase 0 is the instant a new tooth pair enters contact
at ``s_start``. Pair 0 is that new pair, at ``s = s_start + φ p_b``; pair 1 entered
one mesh period earlier, at ``s = s_start + (φ + 1) p_b``, and is in contact while
``s ≤ s_end`` (ε_α < 2, so never more than two pairs). The built-in model and an
ingested table both end up here, so the dynamics stage cannot tell them apart.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..geometry import MeshGeometry

TABLE_COLUMNS = (
    "mesh_phase",
    "theta_p_rad",
    "theta_p_deg",
    "s_pair0_m",
    "s_pair1_m",
    "k_pair0_N_per_m",
    "k_pair1_N_per_m",
    "k_mesh_N_per_m",
    "n_pairs",
)

TABLE_UNITS = {
    "mesh_phase": "1 (fraction of a mesh period)",
    "theta_p_rad": "rad (pinion rotation from the entry of pair 0)",
    "theta_p_deg": "deg",
    "s_pair0_m": "m (along the LOA from N_p)",
    "s_pair1_m": "m",
    "k_pair0_N_per_m": "N/m",
    "k_pair1_N_per_m": "N/m",
    "k_mesh_N_per_m": "N/m",
    "n_pairs": "1",
}


#: Optional columns: each pair's own stiffness, without its no-load separation, where the table's
#: ``k_pair*`` include it (an FE table of a modified pair: a relieved pair's load over the rigid approach
#: is lowered by the relief it has to close first). The per-pair mesh model, which adds every pair's
#: separation itself (docs/model.md §7), reads these; the paper's mesh model reads ``k_mesh``.
OWN_COLUMNS = ("k_pair0_own_N_per_m", "k_pair1_own_N_per_m")
TABLE_UNITS.update({c: "N/m (without the pair's no-load separation)" for c in OWN_COLUMNS})


def with_own_stiffness(table: pd.DataFrame, k_pair0_own, k_pair1_own) -> pd.DataFrame:
    """``table`` with each pair's own stiffness (:data:`OWN_COLUMNS`); pair 1's is zero where it is out of contact."""
    out = table.copy()
    out[OWN_COLUMNS[0]] = np.asarray(k_pair0_own, dtype=float)
    out[OWN_COLUMNS[1]] = np.where(table["n_pairs"].to_numpy() >= 2, np.asarray(k_pair1_own, dtype=float), 0.0)
    return out


def own_stiffness_table(table: pd.DataFrame) -> pd.DataFrame:
    """The table the per-pair mesh model integrates: ``k_pair*`` and ``k_mesh`` replaced by the pairs' own
    stiffness where the table carries it (:data:`OWN_COLUMNS`), else the table itself (a sharp pair's
    table, or the built-in one, whose pairs have no separation)."""
    if not all(c in table.columns for c in OWN_COLUMNS):
        return table
    out = table.drop(columns=list(OWN_COLUMNS))
    out["k_pair0_N_per_m"] = table[OWN_COLUMNS[0]].to_numpy(dtype=float)
    out["k_pair1_N_per_m"] = table[OWN_COLUMNS[1]].to_numpy(dtype=float)
    out["k_mesh_N_per_m"] = out["k_pair0_N_per_m"].to_numpy() + out["k_pair1_N_per_m"].to_numpy()
    return out


class StiffnessTableError(ValueError):
    """A stiffness table that cannot be used (message names file, column, row, value)."""


def phase_grid(n_phase: int) -> np.ndarray:
    """Uniform mesh phases in [0, 1), endpoint excluded."""
    if n_phase < 8:
        raise StiffnessTableError(f"n_phase={n_phase}: at least 8 phases per mesh period are needed")
    return np.arange(n_phase, dtype=float) / n_phase


def pair_positions_m(geom: MeshGeometry, mesh_phase: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """LOA positions of pair 0 and pair 1 at the given mesh phases."""
    s0 = geom.s_start_m + np.asarray(mesh_phase) * geom.base_pitch_m
    return s0, s0 + geom.base_pitch_m


def table_from_pairs(geom: MeshGeometry, mesh_phase: np.ndarray, k_pair0: np.ndarray, k_pair1: np.ndarray) -> pd.DataFrame:
    """Assemble the normalised table from per-pair stiffness on a phase grid.

    ``k_pair1`` is forced to zero where pair 1 is past ``s_end`` (out of contact).
    """
    mesh_phase = np.asarray(mesh_phase, dtype=float)
    s0, s1 = pair_positions_m(geom, mesh_phase)
    in1 = s1 <= geom.s_end_m * (1 + 1e-12)
    k0 = np.asarray(k_pair0, dtype=float).copy()
    k1 = np.where(in1, np.asarray(k_pair1, dtype=float), 0.0)
    theta = mesh_phase * geom.mesh_angle_pinion_rad
    return pd.DataFrame(
        {
            "mesh_phase": mesh_phase,
            "theta_p_rad": theta,
            "theta_p_deg": np.rad2deg(theta),
            "s_pair0_m": s0,
            "s_pair1_m": s1,
            "k_pair0_N_per_m": k0,
            "k_pair1_N_per_m": k1,
            "k_mesh_N_per_m": k0 + k1,
            "n_pairs": (1 + in1).astype(np.int8),
        }
    )


def table_from_pair_curve(geom: MeshGeometry, s_m: np.ndarray, k_pair_N_per_m: np.ndarray, n_phase: int) -> pd.DataFrame:
    """Lay one tooth pair's stiffness curve k(s), s ∈ [s_start, s_end], onto the phase grid.

    Linear interpolation in s; the curve must cover the whole path of contact.
    """
    s_m = np.asarray(s_m, dtype=float)
    k = np.asarray(k_pair_N_per_m, dtype=float)
    tol = 1e-9 * geom.base_pitch_m
    if s_m[0] > geom.s_start_m + tol or s_m[-1] < geom.s_end_m - tol:
        raise StiffnessTableError(
            f"pair curve covers s=[{s_m[0]:.6g}, {s_m[-1]:.6g}] m, the path of contact is [{geom.s_start_m:.6g}, {geom.s_end_m:.6g}] m"
        )
    phase = phase_grid(n_phase)
    s0, s1 = pair_positions_m(geom, phase)
    k0 = np.interp(s0, s_m, k)
    k1 = np.interp(np.minimum(s1, geom.s_end_m), s_m, k)
    return table_from_pairs(geom, phase, k0, k1)


def validate_table(df: pd.DataFrame, source: str = "stiffness table", geom: MeshGeometry | None = None) -> None:
    """Check a normalised table before the dynamics uses it; raise StiffnessTableError.

    With ``geom``, the contact positions must be those of that gear pair (a table
    built for another geometry would be silently misplaced).
    """
    missing = [c for c in TABLE_COLUMNS if c not in df.columns]
    if missing:
        raise StiffnessTableError(f"{source}: missing columns {missing}")
    phase = df["mesh_phase"].to_numpy()
    if len(phase) < 8 or phase[0] != 0.0 or np.any(np.diff(phase) <= 0) or phase[-1] >= 1.0:
        raise StiffnessTableError(f"{source}: mesh_phase must rise from 0 to below 1 on at least 8 rows")
    off_grid = np.flatnonzero(np.abs(phase - phase_grid(len(phase))) > 1e-9)
    if off_grid.size:
        raise StiffnessTableError(f"{source}: mesh_phase row {off_grid[0]} is {phase[off_grid[0]]!r}, not on the "
                                  f"uniform grid k/{len(phase)} (resample with table_from_pairs)")
    for col in ("k_pair0_N_per_m", "k_pair1_N_per_m", "k_mesh_N_per_m") + tuple(c for c in OWN_COLUMNS if c in df):
        v = df[col].to_numpy()
        bad = np.flatnonzero(~np.isfinite(v) | (v < 0))
        if bad.size:
            raise StiffnessTableError(f"{source}: column {col} row {bad[0]} has value {v[bad[0]]!r}")
    if geom is not None:
        s0, _ = pair_positions_m(geom, phase)
        wrong = np.flatnonzero(np.abs(df["s_pair0_m"].to_numpy() - s0) > 1e-9 * geom.base_pitch_m + 1e-12)
        if wrong.size:
            raise StiffnessTableError(f"{source}: s_pair0_m row {wrong[0]} is {df['s_pair0_m'].iloc[wrong[0]]!r} m, "
                                      f"this gear pair has {s0[wrong[0]]!r} m: the table is for another geometry")
    bad = np.flatnonzero(df["k_mesh_N_per_m"].to_numpy() <= 0)
    if bad.size:
        raise StiffnessTableError(f"{source}: k_mesh_N_per_m row {bad[0]} is {df['k_mesh_N_per_m'].iloc[bad[0]]!r}; the mesh stiffness must be positive")


def mesh_stiffness_statistics(df: pd.DataFrame) -> dict[str, float]:
    """Mean, min, max and peak-to-peak of the mesh stiffness over the period (N/m), and the
    largest value in single-tooth contact (the ISO c′ comparison)."""
    k = df["k_mesh_N_per_m"].to_numpy(dtype=float)
    single = df["n_pairs"].to_numpy() == 1
    return {"k_mesh_mean_N_per_m": float(k.mean()), "k_mesh_min_N_per_m": float(k.min()),
            "k_mesh_max_N_per_m": float(k.max()), "k_mesh_p2p_N_per_m": float(np.ptp(k)),
            "k_single_max_N_per_m": float(k[single].max()) if single.any() else float("nan")}


def model_summary(df: pd.DataFrame, contact_half_widths_m) -> dict[str, float]:
    """The ``summary`` a stiffness model writes into its metadata (N/m, m): mesh stiffness
    statistics, single-pair extremes, the double-contact fraction and the contact half-widths."""
    st = mesh_stiffness_statistics(df)
    single = df["n_pairs"].to_numpy() == 1
    k_single = df["k_mesh_N_per_m"].to_numpy()[single]  # one pair in contact: the mesh stiffness is that pair's
    return {
        "k_mesh_mean_N_per_m": st["k_mesh_mean_N_per_m"],
        "k_mesh_min_N_per_m": st["k_mesh_min_N_per_m"],
        "k_mesh_max_N_per_m": st["k_mesh_max_N_per_m"],
        "k_mesh_peak_to_peak_N_per_m": st["k_mesh_p2p_N_per_m"],
        "k_single_pair_max_N_per_m": st["k_single_max_N_per_m"],
        "k_single_pair_min_N_per_m": float(k_single.min()) if k_single.size else float("nan"),
        "double_contact_fraction": float(np.mean(~single)),
        "contact_half_width_min_m": float(np.min(contact_half_widths_m)),
        "contact_half_width_max_m": float(np.max(contact_half_widths_m)),
    }
