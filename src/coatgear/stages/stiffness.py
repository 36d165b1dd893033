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


#: the units of an FE stress table (:mod:`coatgear.stiffness.fe.stresses`)
FE_STRESS_UNITS = {"mesh_phase": "1", "pair": "1 (the FE table's pair 0 or 1)", "gear": "pinion | gear",
                   "s_m": "m (LOA position from N_p)", "roll_angle_rad": "rad (of the flank's own involute)",
                   "diameter_m": "m (of the contact point on the flank)", "normal_force_N": "N (torque-equivalent)",
                   "friction_coefficient_signed": "1 (traction along +x = rolling direction when > 0)",
                   "half_width_m": "m (from the FE pressure's second moment)", "p0_Pa": "Pa (largest nodal pressure)",
                   "*_Pa": "Pa", "*_depth_m": "m (below the surface)",
                   "surface_tension_x_over_a": "1 (x of the surface tension peak / a, along the rolling direction)",
                   "*_unc*": "|value on the mesh - value on the 2x refined mesh|, same unit"}


def run_stiffness(spec: str | Mapping, key: str, out_path: str | Path, base_dir: Path = Path("."),
                  stresses_path: str | Path | None = None) -> Path:
    """Build the table of one stiffness spec (built-in model or an ingested file) and write it,
    with the numerical resolution of its statistics in the metadata. An FE spec with ``stresses`` also
    writes, to ``stresses_path``, the coating stresses of its own solution (docs/stresses.md, *FE stresses of
    the gear model*) with their change on the 2× refined mesh."""
    from ..stiffness.table import TABLE_UNITS, mesh_stiffness_statistics

    params = as_params(spec)
    if stresses_path is not None and params.get("stresses") is None:
        raise ValueError(f"stiffness key {key}: an FE stress table was asked for ({stresses_path}), but the spec "
                         "has no stresses (only an FE stiffness spec has)")
    # without a path to write them to (a caller of the library, coatgear.api), the FE stresses are not computed:
    # the table is the same bytes either way
    model_params = params if stresses_path is not None else {k: v for k, v in params.items() if k != "stresses"}
    table, meta = stiffness_table(model_params, base_dir)
    stresses = meta["model"].pop("stresses_table", None) if meta.get("source") == "fe" else None
    fe = None
    if params["table"] is None and params["stiffness"]["model"] == "fe":
        from ..config.stiffness_models import fe_resolution

        fe = fe_resolution(model_params, table, stresses)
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
    if stresses_path is not None:
        t = meta["model"]["timings"]
        logger.info(f"  FE stresses: {len(stresses)} rows in {t['stresses_wall_s']:.2f} s wall, "
                    f"{t['stresses_cpu_s']:.2f} CPU-s of the table's {t['total_wall_s']:.1f} s")
        io.write_table(fe["stresses"], stresses_path,
                       {"stage": "stiffness", "what": "FE coating stresses", "key": key, "params": params,
                        "units": FE_STRESS_UNITS, "friction_coefficient": params["stresses"]["friction_coefficient"],
                        "timings": {"table": t, "refined": fe["refined"]["timings"]}})
    return io.write_table(table, out_path, meta)
