"""LTCA stage: the built-in loaded tooth contact analysis of each case, and the Harris map.

Run only by the named target ``snakemake -j2 ltca`` (docs/modifications.md): `all` and its
outputs stay those of the paper's sharp, unmodified cases.  Per case, the LTCA at the case's
torque with its ``gear_pair.modifications`` (none: the sharp pair, whose secant stiffness is
the built-in table).  The Harris map: peak-to-peak loaded TE against torque for several
amounts of long linear tip relief on both gears (Harris 1958), per case (coated and uncoated).
The LTCA always uses the built-in compliances, whatever ``stiffness.model`` a case selects.
"""

from __future__ import annotations

from pathlib import Path
from typing import Mapping

import numpy as np

from .. import io
from ._spec import as_params
from .job import logger

#: the Harris map's grid: tip relief amounts (µm, long linear relief on both gears) and torques (× the case's)
HARRIS_RELIEF_UM = (0.0, 5.0, 10.0, 15.0, 20.0)
HARRIS_TORQUE_FACTORS = tuple(float(f) for f in np.round(np.linspace(0.25, 3.0, 12), 6))

LTCA_UNITS = {"mesh_phase": "1", "lte_m": "m (loaded static TE along the LOA)", "te_unloaded_m": "m",
              "k_secant_N_per_m": "N/m (W/(LTE − TE0))", "k_tangent_N_per_m": "N/m (dW/dLTE)",
              "s_pair*_m": "m (LOA position of pair −1, 0, 1)", "gap_pair*_m": "m (unloaded separation; inf: cannot touch)",
              "load_share_pair*": "1", "k_pair*_secant_N_per_m": "N/m", "n_loaded": "1"}


def ltca_case_spec(name: str, stiffness_params: Mapping) -> dict:
    """The inputs of one case's LTCA: the pair (with its modifications), materials, torque, built-in settings."""
    p = stiffness_params
    return {"case": name, "gear_pair": p["gear_pair"], "substrate": p["substrate"], "coating": p["coating"],
            "torque_pinion_Nm": p["torque_pinion_Nm"],
            "stiffness": {k: p["stiffness"][k] for k in ("n_phase", "plane", "foundation", "body_coupling")
                          if k in p["stiffness"]}}


def _inputs(spec: Mapping):
    from ..config.convert import coating_layer, gear_pair_spec, substrate_material
    from ..config.convert_modifications import pair_modifications
    from ..geometry import mesh_geometry
    from ..stiffness.builtin import BuiltinStiffnessSettings

    st = spec["stiffness"]
    defaults = BuiltinStiffnessSettings()
    settings = BuiltinStiffnessSettings(n_phase=st.get("n_phase", 360), plane=st.get("plane", "strain"),
                                        foundation=st.get("foundation", defaults.foundation),
                                        body_coupling=st.get("body_coupling", defaults.body_coupling))
    return (mesh_geometry(gear_pair_spec(spec["gear_pair"])), substrate_material(spec["substrate"]),
            coating_layer(spec["coating"]), pair_modifications(spec["gear_pair"]), settings)


def run_case_ltca(spec: str | Mapping, out_path: str | Path) -> Path:
    """One case's LTCA table (:meth:`coatgear.stiffness.ltca.LTCAResult.frame`) with its summary in the metadata."""
    from ..stiffness.ltca import builtin_ltca

    spec = as_params(spec)
    geom, substrate, coating, mods, settings = _inputs(spec)
    res = builtin_ltca(geom, substrate, coating, spec["torque_pinion_Nm"], mods, settings)
    summary = res.summary()
    logger.info(f"  {spec['case']}: LTE mean {summary['lte_mean_m'] * 1e6:.4g} um, p2p {summary['lte_peak_to_peak_m'] * 1e6:.4g} um; "
                f"k_secant mean {summary['k_secant_mean_N_per_m']:.6g} N/m ({res.iterations} iterations)")
    meta = {"stage": "ltca", "params": spec, "units": LTCA_UNITS, "summary": summary, "normal_force_N": res.normal_force_N,
            "modified": not mods.is_unmodified, "model": "coatgear.builtin_ltca (built-in compliances)"}
    return io.write_table(res.frame(), out_path, meta)


def harris_relief(geom, amount_m: float):
    """Long linear tip relief of ``amount_m`` on both gears, from the single-contact boundaries."""
    from ..tooth_modifications import ProfileRelief, ProfileStart

    return (ProfileRelief(amount_m, ProfileStart("roll_angle", geom.s_single_end_m / geom.base_radius_pinion_m)),
            ProfileRelief(amount_m, ProfileStart("roll_angle", (geom.loa_length_m - geom.s_single_begin_m) / geom.base_radius_gear_m)))


def run_harris_map(specs: str | list, out_path: str | Path) -> Path:
    """Peak-to-peak LTE (and mean secant stiffness) over HARRIS_TORQUE_FACTORS × HARRIS_RELIEF_UM per case.

    Each case's own tip edges and root relief are kept; its tip relief is replaced by the map's.
    """
    import dataclasses

    import pandas as pd

    from ..stiffness.ltca import builtin_ltca
    from ..tooth_modifications import PairModifications

    import json

    specs = json.loads(specs) if isinstance(specs, str) else list(specs)
    rows = []
    for spec in specs:
        geom, substrate, coating, mods, settings = _inputs(spec)
        for relief_um in HARRIS_RELIEF_UM:
            rp, rg = harris_relief(geom, relief_um * 1e-6)
            m = PairModifications(dataclasses.replace(mods.pinion, tip_relief=rp if relief_um else None),
                                  dataclasses.replace(mods.gear, tip_relief=rg if relief_um else None))
            for f in HARRIS_TORQUE_FACTORS:
                T = f * spec["torque_pinion_Nm"]
                s = builtin_ltca(geom, substrate, coating, T, m, settings).summary()
                rows.append({"case": spec["case"], "label": spec.get("label", spec["case"]),
                             "E_c_GPa": (substrate if coating is None else coating).youngs_modulus_Pa / 1e9,
                             "tip_relief_um": relief_um, "torque_pinion_Nm": T, "lte_peak_to_peak_m": s["lte_peak_to_peak_m"],
                             "lte_mean_m": s["lte_mean_m"], "k_secant_mean_N_per_m": s["k_secant_mean_N_per_m"],
                             "k_tangent_mean_N_per_m": s["k_tangent_mean_N_per_m"]})
        logger.info(f"  {spec['case']}: {len(HARRIS_RELIEF_UM)} relief amounts × {len(HARRIS_TORQUE_FACTORS)} torques")
    table = pd.DataFrame(rows)
    meta = {"stage": "ltca_harris_map", "params": specs, "tip_relief_um": list(HARRIS_RELIEF_UM),
            "torque_factors": list(HARRIS_TORQUE_FACTORS), "relief": "long linear tip relief on both gears"}
    return io.write_table(table, out_path, meta)
