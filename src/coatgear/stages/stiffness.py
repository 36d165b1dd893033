"""Stiffness stage: one normalised mesh-stiffness table per stiffness key."""

from __future__ import annotations

from pathlib import Path
from typing import Mapping

from .. import io
from ..config.stiffness_models import stiffness_table
from ._spec import as_params
from .job import logger


def run_stiffness(spec: str | Mapping, key: str, out_path: str | Path, base_dir: Path = Path(".")) -> Path:
    """Build the table of one stiffness spec (built-in model or an ingested file) and write it."""
    from ..stiffness.table import TABLE_UNITS

    params = as_params(spec)
    table, meta = stiffness_table(params, base_dir)
    meta.update({"stage": "stiffness", "key": key, "params": params, "units": TABLE_UNITS})
    k = table["k_mesh_N_per_m"]
    logger.info(f"  source: {meta['source']}, {len(table)} phases; k_mesh mean {k.mean():.6g} N/m, "
                f"min {k.min():.6g}, max {k.max():.6g}")
    return io.write_table(table, out_path, meta)
