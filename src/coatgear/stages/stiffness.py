"""Stiffness stage: one normalised mesh-stiffness table per stiffness key."""

from __future__ import annotations

from pathlib import Path
from typing import Mapping

from .. import io
from ..config.stiffness_models import stiffness_table
from ._spec import as_params
from .job import logger


def phase_resolution(params: Mapping, table, base_dir: Path = Path("."), fe: dict | None = None) -> dict[str, float]:
    """Numerical uncertainty of the table's statistics: their change when ``n_phase`` is doubled.

    An ingested table is data: its own resolution is the file's, not ours (NaN). The FE
    model's is its change on the 2× refined mesh (``fe``, :func:`coatgear.config.stiffness_models.fe_resolution`;
    docs/fe.md §4), computed here when not given.
    """
    from ..stiffness.table import mesh_stiffness_statistics

    coarse = mesh_stiffness_statistics(table)
    if params["table"] is not None:
        return {f"{k}_unc": float("nan") for k in coarse}
    if params["stiffness"]["model"] == "fe":
        from ..config.stiffness_models import fe_resolution

        return dict((fe or fe_resolution(dict(params), table))["statistics"])
    finer = dict(params, stiffness={**params["stiffness"], "n_phase": 2 * params["stiffness"]["n_phase"]})
    fine = mesh_stiffness_statistics(stiffness_table(finer, base_dir)[0])
    return {f"{k}_unc": abs(coarse[k] - fine[k]) for k in coarse}


def run_stiffness(spec: str | Mapping, key: str, out_path: str | Path, base_dir: Path = Path(".")) -> Path:
    """Build the table of one stiffness spec (built-in model or an ingested file) and write it,
    with the numerical resolution of its statistics in the metadata."""
    from ..stiffness.table import TABLE_UNITS, mesh_stiffness_statistics

    params = as_params(spec)
    table, meta = stiffness_table(params, base_dir)
    fe = None
    if params["table"] is None and params["stiffness"]["model"] == "fe":
        from ..config.stiffness_models import fe_resolution

        fe = fe_resolution(params, table)
        # per mesh position |k_h − k_h/2| (N/m), beside the table-level values of ``resolution``
        meta["resolution_per_position"] = {"k_mesh_N_per_m_unc": fe["per_position_N_per_m"],
                                           "method": "|k_h - k_h/2|, settings.refined(2)", "refined": fe["refined"]}
    resolution = phase_resolution(params, table, base_dir, fe)
    units = {c: u for c, u in TABLE_UNITS.items() if c in table.columns}  # the optional own columns where present
    meta.update({"stage": "stiffness", "key": key, "params": params, "units": units, "resolution": resolution})
    st = mesh_stiffness_statistics(table)
    logger.info(f"  source: {meta['source']}, {len(table)} phases; k_mesh mean {st['k_mesh_mean_N_per_m']:.6g} "
                f"± {resolution['k_mesh_mean_N_per_m_unc']:.2g} N/m, min {st['k_mesh_min_N_per_m']:.6g}, "
                f"max {st['k_mesh_max_N_per_m']:.6g}")
    return io.write_table(table, out_path, meta)
