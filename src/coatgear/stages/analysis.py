"""Analysis stage: steady state, Poincaré section, spectrum and metrics of one response."""

from __future__ import annotations

from pathlib import Path
from typing import Mapping

from .. import io
from ._spec import as_params
from .job import logger


def run_analysis(spec: str | Mapping, key: str, response_path: str | Path, out_paths: Mapping[str, str | Path]) -> dict:
    from ..analysis import analyse_response, write_analysis

    params = as_params(spec)
    response, r_meta = io.read_table(response_path)
    products = analyse_response(response, r_meta["samples_per_mesh_period"], r_meta["mesh_frequency_Hz"],
                                r_meta["nominal_force_N"],
                                transient_fraction=params["analysis"]["transient_fraction"])
    m = products["metrics"].iloc[0]
    logger.info(f"  {len(products['steady'])} steady samples; delta mean {m['delta_m_mean']:.6g} m, "
                f"p2p {m['delta_m_p2p']:.6g} m; periodicity {m['delta_periodicity']}, settled {m['settled']}")
    meta = {"stage": "analysis", "key": key, "params": params, "dynamics_key": r_meta["key"]}
    return write_analysis(products, {k: Path(v) for k, v in out_paths.items()}, meta)
