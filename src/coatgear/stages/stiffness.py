"""Stiffness stage: one normalised mesh-stiffness table per stiffness key."""

from __future__ import annotations

from pathlib import Path
from typing import Mapping

from .. import io
from ..config.stiffness_models import stiffness_table
from ._spec import as_params
from .job import logger


def phase_resolution(params: Mapping, table, base_dir: Path = Path(".")) -> dict[str, float]:
    """Numerical uncertainty of the table's statistics: their change when ``n_phase`` is doubled.

    An ingested table is data: its own resolution is the file's, not ours (NaN). The FE
    model's is its mesh convergence (docs/fe.md), not a second table here (NaN).
    """
    from ..stiffness.table import mesh_stiffness_statistics

    coarse = mesh_stiffness_statistics(table)
    if params["table"] is not None or params["stiffness"]["model"] != "builtin":
        return {f"{k}_unc": float("nan") for k in coarse}
    finer = dict(params, stiffness={**params["stiffness"], "n_phase": 2 * params["stiffness"]["n_phase"]})
    fine = mesh_stiffness_statistics(stiffness_table(finer, base_dir)[0])
    return {f"{k}_unc": abs(coarse[k] - fine[k]) for k in coarse}


def run_stiffness(spec: str | Mapping, key: str, out_path: str | Path, base_dir: Path = Path(".")) -> Path:
    """Build the table of one stiffness spec (built-in model or an ingested file) and write it,
    with the numerical resolution of its statistics in the metadata."""
    from ..stiffness.table import TABLE_UNITS, mesh_stiffness_statistics

    params = as_params(spec)
    table, meta = stiffness_table(params, base_dir)
    resolution = phase_resolution(params, table, base_dir)
    meta.update({"stage": "stiffness", "key": key, "params": params, "units": TABLE_UNITS, "resolution": resolution})
    st = mesh_stiffness_statistics(table)
    logger.info(f"  source: {meta['source']}, {len(table)} phases; k_mesh mean {st['k_mesh_mean_N_per_m']:.6g} "
                f"± {resolution['k_mesh_mean_N_per_m_unc']:.2g} N/m, min {st['k_mesh_min_N_per_m']:.6g}, "
                f"max {st['k_mesh_max_N_per_m']:.6g}")
    return io.write_table(table, out_path, meta)
