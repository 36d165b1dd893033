"""FE stresses of the gear model against the analytic layered stresses, at the same positions and loads.

Part of ``snakemake -j2 fe_validation`` (docs/stresses.md, *FE stresses of the gear model*). The FE twins'
stiffness jobs write the coating stresses of their own FE solution (stages/stiffness.py); this stage sets
each sharp twin's rows beside the analytic model's peaks at the FE's own pair force and position
(:func:`coatgear.stiffness.fe.stresses.analytic_at_fe_rows`), so that the two differ only by what the
analytic model assumes (a Hertz pressure on a coated half-plane, no tooth bending) and by the FE's mesh.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Mapping, Sequence

import pandas as pd

from .. import io
from .job import logger


def fe_stress_cases(twins: Mapping) -> list[dict]:
    """The compared twins: those with an FE stress table on the sharp pair (a tip rounding's contact has a
    radius the analytic rows do not know), as {case, stiffness_params, stiffness_key}, by name."""
    out = []
    for name in sorted(twins):
        p = twins[name].stiffness_params
        if p.get("stresses") is None or p["gear_pair"].get("modifications"):
            continue
        out.append({"case": name, "stiffness_params": p, "stiffness_key": twins[name].stiffness_key})
    return out


def run_fe_stress_comparison(cases: str | Sequence[Mapping], stress_paths: Sequence[str | Path],
                             out_path: str | Path) -> Path:
    """One table of every compared row (FE, its refinement uncertainty, analytic, ratio), with the per case
    and gear summary of :func:`coatgear.stiffness.fe.stresses.comparison_summary` in the metadata."""
    from ..config.convert import coating_layer, gear_pair_spec, substrate_material
    from ..geometry import mesh_geometry
    from ..stiffness.fe.stresses import analytic_at_fe_rows, comparison_summary

    cases = json.loads(cases) if isinstance(cases, str) else list(cases)  # a list: the JSON of the rule or Python
    frames, summary = [], []
    for entry, path in zip(cases, stress_paths):
        p = entry["stiffness_params"]
        rows, meta = io.read_table(path)
        geom = mesh_geometry(gear_pair_spec(p["gear_pair"]))
        coating = coating_layer(p["coating"])
        mu = float(meta["friction_coefficient"])
        compared = analytic_at_fe_rows(geom, substrate_material(p["substrate"]), coating, p["torque_pinion_Nm"], mu,
                                       rows)
        E_c = p["substrate"]["E_GPa"] if p["coating"] is None else p["coating"]["E_GPa"]
        compared.insert(0, "case", entry["case"])
        compared.insert(1, "E_c_GPa", float(E_c))
        frames.append(compared)
        for row in comparison_summary(compared):
            summary.append({"case": entry["case"], "E_c_GPa": float(E_c), **row})
        logger.info(f"  {entry['case']}: {len(compared)} rows, {int(compared['near_tip_corner'].sum())} at a tip "
                    f"corner")
    table = pd.concat(frames, ignore_index=True)
    summary.sort(key=lambda r: r["E_c_GPa"])  # stable: each case's rows keep their gear and quantity order
    return io.write_table(table, out_path, {"stage": "fe_stresses", "summary": summary,
                                            "rows": "one per FE row: FE value, its |h - h/2|, analytic at the same "
                                                    "force and position, FE/analytic"})

