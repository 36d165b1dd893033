"""Coating-stress stage: the layered Hertz stresses of each case per mesh phase, pair and flank.

Run only by the named target ``snakemake -j2 coating_stresses`` (docs/stresses.md, "The pipeline
stage"): `all` and its outputs are unchanged.  Per case: :func:`coatgear.stiffness.flank_stresses.
case_flank_stresses` at the case's torque and ``dynamics.friction_coefficient``, the LTCA of the
sharp pair on the built-in compliances (whatever ``stiffness.model`` the case selects), and the
dynamic load from the case's steady table (max of W_N per mesh phase over the steady periods).
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Mapping

from .. import io
from ._spec import as_params
from .job import logger

#: phases of the LTCA grid evaluated (the grid of ``stiffness.n_phase`` is subsampled to about this many;
#: 360 = the whole default grid: the normalised-peak tables make a row cheap, ≈ 1–2 s per coated case)
STRESS_N_PHASE = 360

STRESS_UNITS = {"mesh_phase": "1", "pair": "1 (offset from pair 0: -1, 0, 1)", "gear": "pinion | gear",
                "s_m": "m (LOA position from N_p)", "roll_angle_rad": "rad (of the flank's own involute)",
                "diameter_m": "m (of the contact point on the flank)", "radius_of_curvature_*_m": "m",
                "load_share": "1", "normal_force_*_N": "N", "half_width_*_m": "m", "p0_*_Pa": "Pa",
                "friction_coefficient_*_signed": "1 (traction along +x = rolling direction when > 0)",
                "*_Pa": "Pa", "*_depth_*_m": "m (below the surface)",
                "surface_tension_x_*_over_a": "1 (x of the surface tension peak / a, x along the rolling direction)"}


def stress_case_spec(name: str, stiffness_params: Mapping, friction_coefficient: float) -> dict:
    """The inputs of one case's stresses: the LTCA's (:func:`.ltca.ltca_case_spec`) and μ."""
    from .ltca import ltca_case_spec

    return {**ltca_case_spec(name, stiffness_params), "friction_coefficient": float(friction_coefficient),
            "n_phase_stress": STRESS_N_PHASE}


def run_case_stresses(spec: str | Mapping, steady_path: str | Path | None, out_path: str | Path) -> Path:
    """One case's stress table (docs/stresses.md) with its per-gear summary in the metadata."""
    from ..stiffness.flank_stresses import case_flank_stresses
    from .ltca import _inputs

    spec = as_params(spec)
    geom, substrate, coating, _, settings = _inputs(spec)
    steady = None
    if steady_path is not None:
        steady, _ = io.read_table(steady_path)
        steady = steady[["mesh_phase", "W_N"]]
    t0 = time.perf_counter()
    table, meta = case_flank_stresses(geom, substrate, coating, spec["torque_pinion_Nm"], spec["friction_coefficient"],
                                      settings, n_phase=spec.get("n_phase_stress", STRESS_N_PHASE), steady=steady)
    elapsed = time.perf_counter() - t0
    s = meta["summary"]["pinion"]
    fmt = lambda v: "n/a" if v is None else f"{v / 1e6:.4g}"
    logger.info(f"  {spec['case']}: pinion layer von Mises {fmt(s['von_mises_layer_max_static_Pa'])} / "
                f"{fmt(s['von_mises_layer_max_dynamic_Pa'])} MPa (static / dynamic), interface shear "
                f"{fmt(s['interface_shear_max_static_Pa'])} / {fmt(s['interface_shear_max_dynamic_Pa'])} MPa; "
                f"{len(table)} rows in {elapsed:.2g} s ({meta['dynamic_load']})")
    meta = {"stage": "coating_stresses", "params": spec, "units": STRESS_UNITS, **meta,
            "model": "coatgear.flank_stresses (layered Hertz half-plane, built-in LTCA load shares)"}
    return io.write_table(table, out_path, meta)
