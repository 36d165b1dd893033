"""A worked-example stiffness table (synthetic, FE-like) to start a bring-your-own-table case from.

Kept apart from :mod:`.ingest` so that editing the example does not change the
code hash of the stiffness stage.
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np
import pandas as pd

from ..geometry import MeshGeometry
from ..io import atomic_path
from .ingest import STIFFNESS_UNITS, UNIT_ALIASES, _unit_factor_to_N_per_m, pair_shape
from .table import pair_positions_m

def synthetic_total_N_per_m(geom: MeshGeometry, mesh_phase: np.ndarray, k_pair_peak_N_per_m: float) -> np.ndarray:
    """A plausible FE-like mesh stiffness: the sum of the in-contact pairs' k_peak·g(s) (piecewise smooth)."""
    s0, s1 = pair_positions_m(geom, np.mod(mesh_phase, 1.0))
    k1 = np.where(s1 <= geom.s_end_m * (1 + 1e-12), pair_shape(geom, s1), 0.0)
    return k_pair_peak_N_per_m * (pair_shape(geom, s0) + k1)


def _unit_slug(unit: str) -> str:
    return {"N/m": "N_per_m", "N/mm": "N_per_mm", "N/um": "N_per_um", "N/(mm*um)": "N_per_mm_um"}[unit]


def write_example_table(
    path: str | os.PathLike,
    geom: MeshGeometry,
    *,
    rows_per_period: int = 40,
    periods: int = 1,
    angle_offset_deg: float = 0.0,
    unit: str = "N/mm",
    k_pair_peak_N_per_m: float = 2.4e8,
    include_endpoint: bool = False,
) -> dict[str, Any]:
    """Write a worked-example total-stiffness CSV (degrees of pinion rotation) and return its spec mapping.

    Row i is at θ_i = i·(360°/z_p)/rows_per_period of pinion rotation; the table's zero lies
    ``angle_offset_deg`` after the entry of a new pair. Values come from
    :func:`synthetic_total_N_per_m`. The bytes depend only on the arguments.
    """
    unit = UNIT_ALIASES.get(unit, unit)
    if unit not in STIFFNESS_UNITS:
        raise ValueError(f"unit={unit!r} is not one of {list(STIFFNESS_UNITS)}")
    period_deg = 360.0 / geom.spec.z_pinion
    n = rows_per_period * periods + (1 if include_endpoint else 0)
    theta_deg = np.arange(n) * period_deg / rows_per_period
    k = synthetic_total_N_per_m(geom, (theta_deg + angle_offset_deg) / period_deg, k_pair_peak_N_per_m)
    column = f"k_mesh_{_unit_slug(unit)}"
    df = pd.DataFrame({"theta_p_deg": theta_deg, column: k / _unit_factor_to_N_per_m(unit, geom)})
    mapping = {
        "path": os.fspath(path),
        "abscissa": "theta_p_deg",
        "abscissa_unit": "deg",
        "quantity": "total",
        "stiffness": column,
        "stiffness_unit": unit,
        "angle_offset": float(angle_offset_deg),
        "coverage": "one_period" if periods == 1 else "multi_period",
    }
    header = (
        "# coatgear example stiffness table (synthetic, FE-like): total mesh stiffness vs pinion rotation\n"
        f"# z_p={geom.spec.z_pinion} mesh period={period_deg:.10g} deg; table zero is {angle_offset_deg:.10g} deg "
        "after a new pair enters contact\n"
    )
    tmp, final = atomic_path(path)
    try:
        with open(tmp, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(header)
            df.to_csv(fh, index=False, float_format="%.10g", lineterminator="\n")
        os.replace(tmp, final)
    finally:
        if tmp.exists():
            tmp.unlink()
    return mapping
