"""Summary stage: one row of metrics per case, with stiffness figures, ISO 6336-1 ratios and stage keys."""

from __future__ import annotations

from pathlib import Path
from typing import Mapping

from .. import io
from .._version import __version__
from ..config.convert import gear_pair_spec
from ..geometry import mesh_geometry
from ._spec import as_params
from .job import logger


def iso_reference(stiffness_params: Mapping):
    """ISO 6336-1 c′ and c_γα of a stiffness spec's (uncoated) pair (the Fig. 5 check)."""
    from ..stiffness.iso6336 import iso6336_for_geometry

    geom = mesh_geometry(gear_pair_spec(stiffness_params["gear_pair"]))
    e = stiffness_params["substrate"]["E_GPa"] * 1e9
    return iso6336_for_geometry(geom, torque_pinion_N_m=stiffness_params["torque_pinion_Nm"],
                                youngs_modulus_pinion_Pa=e, youngs_modulus_gear_Pa=e)


def run_summary(cases: str | Mapping, out_path: str | Path) -> Path:
    """``cases[name]`` holds label, E_c_GPa, thickness_um, ingested, keys, stiffness_params and the
    paths of its ``metrics`` and ``stiffness`` tables."""
    from ..report.summary import summary_row, summary_table

    cases = as_params(cases)
    rows = []
    for name, c in cases.items():
        metrics, m_meta = io.read_table(c["metrics"])
        stiffness, s_meta = io.read_table(c["stiffness"])
        rows.append(summary_row({"name": name, **c}, metrics, stiffness, iso_reference(c["stiffness_params"]),
                                s_meta.get("resolution"), m_meta.get("uncertainty")))
    logger.info(f"  {len(rows)} cases: {', '.join(cases)}")
    return io.write_table(summary_table(rows), out_path,
                          {"stage": "summary", "cases": list(cases), "coatgear_version": __version__})
