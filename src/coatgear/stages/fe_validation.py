"""FE-validation stage: the FE model against the built-in model over coating modulus and thickness.

Run only by the named target ``snakemake -j2 fe_validation`` (or by ``all`` when
``fe_validation.report`` is true): too slow for the cheap ``all``.  The work is split into
one job per coating thickness (:func:`fe_validation_parts`, content-keyed like every
stiffness stage), each computing the FE and built-in tables of its moduli, E_c = E_s (the
reference of the coating effect, on the same FE mesh) included; :func:`run_fe_validation_gather`
joins them into the comparison table and the TVMS table the figure and the report read.

An FE table that an FE twin (``<case>@fe``, :func:`coatgear.config.plan.plan_fe_twins`) computes
anyway as an ordinary keyed stiffness job is read from that job's table instead of computed
again (:func:`twin_tables`): only where the two are the same computation, call for call.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Mapping, Sequence

import numpy as np

if TYPE_CHECKING:  # the Snakefile plans the parts at parse time (fe_common.smk): no pandas there
    import pandas as pd

from .. import io
from ._spec import as_params
from .job import logger

STATISTICS = ("mean", "p2p", "single_max")
MODELS = ("fe", "builtin")


def fe_validation_parts(section: Mapping, resolved: Mapping) -> list[dict]:
    """The parameters of each job: one per thickness, with its coating moduli (E_s always included).

    ``section`` is the validated ``fe_validation`` config section, ``resolved`` the reference
    case's resolved config (pair, substrate, torque, coating Poisson ratio, stiffness settings).
    """
    E_s = float(resolved["substrate"]["E_GPa"])
    t0 = float(section["thickness_um"])
    moduli: dict[float, set] = {}
    for E in list(section["moduli_GPa"]) + list(section["tvms_moduli_GPa"]):
        moduli.setdefault(t0, set()).add(float(E))
    for t in section["thicknesses_um"]:
        moduli.setdefault(float(t), set()).update(float(E) for E in section["thickness_moduli_GPa"])
    common = {"gear_pair": resolved["gear_pair"], "substrate": resolved["substrate"],
              "torque_pinion_Nm": resolved["operating"]["torque_pinion_Nm"],
              "coating_poisson": resolved["coating"]["poisson"],
              "stiffness": {"plane": resolved["stiffness"]["plane"], "fe": resolved["stiffness"]["fe"]}}
    return [{**common, "thickness_um": t, "moduli_GPa": sorted(moduli[t] | {E_s})} for t in sorted(moduli)]


def twin_computes(part: Mapping, E_GPa: float, stiffness_params: Mapping) -> bool:
    """Whether the stiffness job of ``stiffness_params`` makes exactly the FE table this part would
    compute for ``E_GPa``: the same call of :func:`coatgear.stiffness.fe.fe_stiffness_table` (pair,
    substrate, torque, plane and FE settings, a sharp pair, and a coating of the part's thickness,
    modulus and Poisson ratio), so that its table can stand in for the part's, bit for bit.

    A job of an uncoated case never does: its layer is ``uncoated_layer_thickness_m`` (55e-6 m) while
    the part's is ``thickness_um * 1e-6`` (5.4999999999999995e-05 m for 55 um), one ulp apart, and
    gmsh meshes the two differently (41,749 and 41,709 pinion triangles on the paper's pair): the
    same physics, not the same numbers. The part keeps computing its E_c = E_s reference."""
    sp = stiffness_params
    if sp.get("table") is not None or sp["stiffness"].get("model") != "fe":
        return False
    if sp["gear_pair"] != part["gear_pair"] or sp["gear_pair"].get("modifications"):
        return False  # the part meshes the sharp pair: a modified twin's table is another computation
    if sp["substrate"] != part["substrate"] or float(sp["torque_pinion_Nm"]) != float(part["torque_pinion_Nm"]):
        return False
    if sp["stiffness"].get("plane") != part["stiffness"]["plane"] or sp["stiffness"].get("fe") != part["stiffness"]["fe"]:
        return False
    c = sp.get("coating")
    if c is None or set(c) - {"thickness_um", "E_GPa", "poisson"}:
        return False
    return (float(c["thickness_um"]) == float(part["thickness_um"]) and float(c["E_GPa"]) == float(E_GPa)
            and float(c["poisson"]) == float(part["coating_poisson"]))


def twin_tables(parts: Sequence[Mapping], twins: Mapping) -> list[dict]:
    """The parts with ``twin_tables``: for each modulus whose FE table an FE twin's stiffness job
    computes anyway (:func:`twin_computes`), that job's key (``twins``: twin name → CasePlan), so the
    part reads the table instead of computing it again. The key is part of the part's parameters,
    and so of its content key: a changed twin table (code or settings) rekeys the part."""
    out = []
    for part in parts:
        reuse = []
        for E in part["moduli_GPa"]:
            for name in sorted(twins):
                if twin_computes(part, E, twins[name].stiffness_params):
                    reuse.append({"E_GPa": float(E), "stiffness_key": twins[name].stiffness_key})
                    break
        out.append({**part, "twin_tables": reuse} if reuse else dict(part))
    return out


class FEValidationError(ValueError):
    """A twin's table given to a part is not the table the part would compute."""


def _twin_table(params: Mapping, entry: Mapping, path: str | Path):
    """The twin's FE table for ``entry`` (``{"E_GPa", "stiffness_key"}``) and its FE metadata, checked
    against the job that wrote it: its key and its parameters (the same computation, :func:`twin_computes`)."""
    table, meta = io.read_table(path)
    if meta.get("key") != entry["stiffness_key"] or meta.get("source") != "fe" or \
            not twin_computes(params, entry["E_GPa"], meta.get("params") or {}):
        raise FEValidationError(f"{path}: not the FE table of stiffness key {entry['stiffness_key']} at "
                                f"E_c = {entry['E_GPa']:g} GPa, t = {params['thickness_um']:g} um")
    return table, meta["model"]


def check_fe_validation(parts: Sequence[Mapping]) -> list[str]:
    """Plan-time problems of the FE-validation parts (a layer the FE mesh cannot make, element budget)."""
    from ..config.convert import gear_pair_spec, substrate_material
    from ..config.stiffness_models import fe_settings
    from ..geometry import mesh_geometry
    from ..stiffness.fe import FEModelError, check_fe_model

    problems = []
    for p in parts:
        geom = mesh_geometry(gear_pair_spec(p["gear_pair"]))
        try:
            check_fe_model(geom, substrate_material(p["substrate"]), _coating(p, p["thickness_um"], p["moduli_GPa"][0]),
                           p["torque_pinion_Nm"], fe_settings(p["stiffness"]["fe"], p["stiffness"]["plane"]))
        except FEModelError as exc:
            problems.append(f"fe_validation.thicknesses_um: {p['thickness_um']:g} um: {exc}")
    return problems


def _models(params: Mapping):
    from ..config.convert import gear_pair_spec, substrate_material
    from ..config.stiffness_models import fe_settings
    from ..geometry import mesh_geometry
    from ..stiffness.builtin import BuiltinStiffnessSettings

    geom = mesh_geometry(gear_pair_spec(params["gear_pair"]))
    fe = fe_settings(params["stiffness"]["fe"], params["stiffness"]["plane"])
    return geom, substrate_material(params["substrate"]), fe, BuiltinStiffnessSettings(plane=fe.plane)


def _coating(params: Mapping, thickness_um: float, E_GPa: float):
    from ..stiffness.materials import Coating

    return Coating(thickness_um * 1e-6, E_GPa * 1e9, float(params["coating_poisson"]))


def table_statistics(table: pd.DataFrame) -> dict[str, float]:
    """Mean and peak-to-peak of k_mesh and the single-pair maximum (largest pair stiffness in single contact)."""
    k = table["k_mesh_N_per_m"].to_numpy()
    single = table["n_pairs"].to_numpy() == 1
    return {"mean": float(k.mean()), "p2p": float(k.max() - k.min()),
            "single_max": float(table["k_pair0_N_per_m"].to_numpy()[single].max())}


def run_fe_validation_part(spec: str | Mapping, key: str, tvms_path: str | Path, stats_path: str | Path,
                           twin_paths: Sequence[str | Path] = ()) -> Path:
    """FE and built-in tables of one thickness: the TVMS rows and their statistics.

    The built-in statistics are taken on the FE's phase grid (same positions, so peak-to-peak
    values compare like with like); its TVMS curve is on its own 360-phase grid. The FE table of
    a modulus in ``params["twin_tables"]`` is read from the twin's stiffness table (``twin_paths``,
    in that order) instead of computed: the same computation (:func:`twin_tables`).
    """
    from dataclasses import replace

    import pandas as pd

    from ..stiffness.builtin import builtin_stiffness_table
    from ..stiffness.fe import fe_stiffness_table

    params = as_params(spec)
    geom, substrate, fe, bset = _models(params)
    t = float(params["thickness_um"])
    entries = list(params.get("twin_tables", ()))
    if len(entries) != len(twin_paths):
        raise FEValidationError(f"{len(entries)} twin tables planned, {len(twin_paths)} given")
    from_twin = {float(e["E_GPa"]): (e, p) for e, p in zip(entries, twin_paths)}
    curves, stats = [], []
    for E in params["moduli_GPa"]:
        coat = _coating(params, t, E)
        if float(E) in from_twin:
            fe_table, meta = _twin_table(params, *from_twin[float(E)])
        else:
            fe_table, meta = fe_stiffness_table(geom, substrate, coat, params["torque_pinion_Nm"], fe)
        bi_grid, _ = builtin_stiffness_table(geom, substrate, coat, params["torque_pinion_Nm"],
                                             replace(bset, n_phase=fe.n_positions))
        bi_table, _ = builtin_stiffness_table(geom, substrate, coat, params["torque_pinion_Nm"], bset)
        row = {"thickness_um": t, "E_c_GPa": float(E)}
        for model, table in (("fe", fe_table), ("builtin", bi_grid)):
            row.update({f"{model}_{k}_N_per_m": v for k, v in table_statistics(table).items()})
        stats.append(row)
        for model, table in (("fe", fe_table), ("builtin", bi_table)):
            curves.append(table[["mesh_phase", "n_pairs", "k_pair0_N_per_m", "k_pair1_N_per_m", "k_mesh_N_per_m"]]
                          .assign(thickness_um=t, E_c_GPa=float(E), model=model))
        m = meta["mesh"]
        logger.info(f"  t = {t:g} um, E_c = {E:g} GPa: FE mean {row['fe_mean_N_per_m']:.5g} N/m, built-in "
                    f"{row['builtin_mean_N_per_m']:.5g} N/m; FE {m['pinion']['n_elements']}+{m['gear']['n_elements']} "
                    f"triangles, " + (f"read from the FE twin's table {from_twin[float(E)][1]}" if float(E) in from_twin
                                      else f"{meta['timings']['total_wall_s']:.1f} s"))
    meta = {"stage": "fe_validation", "key": key, "params": params}
    io.write_table(pd.concat(curves, ignore_index=True), tvms_path, meta)
    return io.write_table(pd.DataFrame(stats), stats_path, meta)


def comparison_table(stats: pd.DataFrame, E_s_GPa: float, section: Mapping) -> pd.DataFrame:
    """One row per (thickness, E_c): both models' statistics, their coating effect in % against the
    same model's E_c = E_s pair of that thickness, and the differences (built-in − FE, in points
    and as a fraction of the FE effect)."""
    import pandas as pd

    rows = []
    for t, grp in stats.groupby("thickness_um", sort=True):
        ref = grp[np.isclose(grp["E_c_GPa"], E_s_GPa)]
        if len(ref) != 1:
            raise ValueError(f"fe_validation: no E_c = E_s = {E_s_GPa} GPa row at t = {t} um")
        ref = ref.iloc[0]
        for _, r in grp.sort_values("E_c_GPa").iterrows():
            row = {"thickness_um": float(t), "E_c_GPa": float(r["E_c_GPa"])}
            for m in MODELS:
                for s in STATISTICS:
                    row[f"{m}_{s}_N_per_m"] = float(r[f"{m}_{s}_N_per_m"])
            for m in MODELS:
                for s in STATISTICS:
                    row[f"{m}_{s}_effect_pct"] = 100.0 * (r[f"{m}_{s}_N_per_m"] / ref[f"{m}_{s}_N_per_m"] - 1.0)
            for s in STATISTICS:
                diff = row[f"builtin_{s}_effect_pct"] - row[f"fe_{s}_effect_pct"]
                row[f"{s}_effect_diff_pct_points"] = diff
                fe_eff = row[f"fe_{s}_effect_pct"]
                row[f"{s}_effect_diff_over_fe_effect"] = diff / abs(fe_eff) if fe_eff != 0 else float("nan")
                row[f"builtin_over_fe_{s}"] = row[f"builtin_{s}_N_per_m"] / row[f"fe_{s}_N_per_m"]
            row["in_modulus_sweep"] = bool(t == section["thickness_um"])
            row["in_thickness_sweep"] = bool(any(np.isclose(row["E_c_GPa"], section["thickness_moduli_GPa"])))
            rows.append(row)
    return pd.DataFrame(rows)


def builtin_curves(params: Mapping, section: Mapping, n_moduli: int = 25, n_thickness: int = 20) -> pd.DataFrame:
    """Built-in coating effect (mean, single-pair max) on dense E_c and thickness grids, for the
    figure's curves: the current layered model and model version 1 ("hertz_field") beside it."""
    from dataclasses import replace

    import pandas as pd

    from ..stiffness.builtin import builtin_stiffness_table

    geom, substrate, fe, bset = _models(params)
    bset = replace(bset, n_phase=fe.n_positions)
    E_s, T = float(params["substrate"]["E_GPa"]), params["torque_pinion_Nm"]
    lo, hi = min(section["moduli_GPa"] + [E_s]), max(section["moduli_GPa"] + [E_s])
    t_lo, t_hi = min(section["thicknesses_um"]), max(section["thicknesses_um"])
    points = [("modulus", float(section["thickness_um"]), float(E)) for E in np.geomspace(lo, hi, n_moduli)]
    points += [("thickness", float(t), float(E)) for E in section["thickness_moduli_GPa"]
               for t in np.geomspace(t_lo, t_hi, n_thickness)]
    rows = []
    for contact_model in ("layered", "hertz_field"):
        s = replace(bset, contact_model=contact_model)
        ref = table_statistics(builtin_stiffness_table(geom, substrate, None, T, s)[0])
        for sweep, t, E in points:
            st = table_statistics(builtin_stiffness_table(geom, substrate, _coating(params, t, E), T, s)[0])
            rows.append({"sweep": sweep, "contact_model": contact_model, "thickness_um": t, "E_c_GPa": E,
                         **{f"{k}_effect_pct": 100.0 * (st[k] / ref[k] - 1.0) for k in STATISTICS}})
    return pd.DataFrame(rows)


def run_fe_validation_gather(parts: Sequence[str | Mapping], section: str | Mapping, tvms_paths: Sequence[str],
                             stats_paths: Sequence[str], comparison_path: str | Path, tvms_out: str | Path,
                             curves_path: str | Path) -> Path:
    """Join the parts: the comparison table (Parquet), all TVMS rows, and the built-in curves."""
    import pandas as pd

    section = as_params(section)
    parts = [as_params(p) for p in parts]
    # by thickness, not in the order given (the parts' content keys, which hash the code): the TVMS
    # rows and the metadata do not move with an edit of the code
    order = sorted(range(len(parts)), key=lambda i: float(parts[i]["thickness_um"]))
    parts, tvms_paths, stats_paths = ([seq[i] for i in order] for seq in (parts, tvms_paths, stats_paths))
    E_s = float(parts[0]["substrate"]["E_GPa"])
    stats = pd.concat([io.read_table(p)[0] for p in stats_paths], ignore_index=True)
    comp = comparison_table(stats, E_s, section)
    tvms = pd.concat([io.read_table(p)[0] for p in tvms_paths], ignore_index=True)
    curves = builtin_curves(parts[0], section)
    worst = comp.loc[~np.isclose(comp["E_c_GPa"], E_s), "mean_effect_diff_over_fe_effect"].abs().max()
    logger.info(f"  {len(comp)} coating cases; largest |built-in − FE| on the mean effect: {worst:.2f} of the FE effect")
    meta = {"stage": "fe_validation", "fe_validation": section, "substrate_E_GPa": E_s,
            "thickness_um": section["thickness_um"],
            "params": {k: v for k, v in parts[0].items() if k != "twin_tables"}}
    io.write_table(tvms, tvms_out, meta)
    io.write_table(curves, curves_path, meta)
    return io.write_table(comp, comparison_path, meta)
