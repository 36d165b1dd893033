"""The stiffness models a case can select, and the one function that builds a case's stiffness table.

``stiffness.model`` names a model in :data:`STIFFNESS_MODELS`; a new model is one
physics module plus one entry here (with its settings in the schema). A
``stiffness_table`` section replaces the model's table by an ingested file,
resampled, with the per-pair split taken from the model of the same geometry.
"""

from __future__ import annotations

from pathlib import Path

from .convert import coating_layer, gear_pair_spec, substrate_material


def builtin_settings(d: dict):
    """``stiffness`` section → :class:`coatgear.stiffness.builtin.BuiltinStiffnessSettings`."""
    from ..stiffness.builtin import BuiltinStiffnessSettings

    return BuiltinStiffnessSettings(n_phase=d["n_phase"], plane=d["plane"], foundation=d["foundation"],
                                    body_coupling=d["body_coupling"])


def table_spec(spec: dict, base_dir: Path, where: str):
    """``stiffness_table`` section → :class:`coatgear.stiffness.ingest.TableSpec`, path made absolute."""
    from ..stiffness.ingest import TableSpec

    mapping = dict(spec)
    path = Path(mapping["path"])
    mapping["path"] = str(path if path.is_absolute() else Path(base_dir) / path)
    return TableSpec.from_mapping(mapping, where=where)


def _builtin_model(params: dict, geom):
    from ..stiffness.builtin import builtin_stiffness_table

    return builtin_stiffness_table(geom, substrate_material(params["substrate"]), coating_layer(params["coating"]),
                                   params["torque_pinion_Nm"], builtin_settings(params["stiffness"]))


def fe_settings(d: dict, plane: str):
    """``stiffness.fe`` section → :class:`coatgear.stiffness.fe.FEStiffnessSettings` (µm → m)."""
    from ..stiffness.fe import FEStiffnessSettings

    return FEStiffnessSettings(n_positions=d["n_positions"], plane=plane, element_order=d["element_order"],
                               teeth_per_gear=d["teeth_per_gear"], contact_size_m=d["contact_size_um"] * 1e-6,
                               elements_through_layer=d["elements_through_layer"], max_elements=d["max_elements"])


def _modifications(params: dict):
    """The pair's flank modifications (None when the section is absent: the sharp pair, no code hashed)."""
    if not (params["gear_pair"].get("modifications")):
        return None
    from .convert_modifications import pair_modifications

    return pair_modifications(params["gear_pair"])


def _fe_model(params: dict, geom):
    """The FE table and, from the same solution, its coating stresses (``metadata["stresses_table"]``, a
    DataFrame the stiffness stage writes to its own file) when the spec asks for them (``stresses``)."""
    from ..stiffness.fe import fe_stiffness_and_stresses, fe_stiffness_table

    args = (geom, substrate_material(params["substrate"]), coating_layer(params["coating"]), params["torque_pinion_Nm"])
    settings = fe_settings(params["stiffness"]["fe"], params["stiffness"]["plane"])
    if params.get("stresses") is None:
        return fe_stiffness_table(*args, settings, _modifications(params))
    table, meta, stresses = fe_stiffness_and_stresses(*args, params["stresses"]["friction_coefficient"], settings,
                                                      _modifications(params))
    return table, {**meta, "stresses_table": stresses}


def fe_resolution(params: dict, table, stresses=None) -> dict:
    """The FE table's numerical uncertainty from its 2× refined mesh
    (:func:`coatgear.stiffness.fe.fe_refinement_uncertainty`); with ``stresses`` (the table's own stress
    table), theirs too (``"stresses"``: the table with its ``*_unc`` columns)."""
    from ..geometry import mesh_geometry
    from ..stiffness.fe import fe_refinement_uncertainty

    geom = mesh_geometry(gear_pair_spec(params["gear_pair"]))
    mu = None if stresses is None else params["stresses"]["friction_coefficient"]
    return fe_refinement_uncertainty(table, geom, substrate_material(params["substrate"]),
                                     coating_layer(params["coating"]), params["torque_pinion_Nm"],
                                     fe_settings(params["stiffness"]["fe"], params["stiffness"]["plane"]),
                                     _modifications(params), stresses=stresses, friction_coefficient=mu)


#: FE item (stiffness.fe.model.FEModificationError.item) -> config key under the gear's modifications section
_FE_MODIFICATION_KEYS = {"tip_rounding": "tip_rounding_radius_mm"}


def check_fe_case(params: dict, geom, where: str = "gear_pair", case: str | None = None) -> str | None:
    """Plan-time check of an FE stiffness spec (layer against the mesh, element budget, inputs, a tip
    rounding the mesh can represent), without meshing: the problem as one line, or None.

    A modification the FE mesh cannot represent is named by its own config path under ``where`` (the
    gear_pair section the user wrote, ``gear_pair`` or ``cases.<name>.gear_pair``) and its value."""
    from ..stiffness.fe import FEModelError, check_fe_model
    from ..stiffness.fe.model import FEModificationError, uncertainty_settings

    settings = fe_settings(params["stiffness"]["fe"], params["stiffness"]["plane"])
    fine = uncertainty_settings(settings, coating_layer(params["coating"]))
    try:
        for label, s in (("", settings), ("the 2× refined mesh of its uncertainty estimate: ", fine)):
            try:
                check_fe_model(geom, substrate_material(params["substrate"]), coating_layer(params["coating"]),
                               params["torque_pinion_Nm"], s, _modifications(params))
            except FEModelError as exc:
                if label and not isinstance(exc, FEModificationError):
                    raise FEModelError(f"{label}{exc}") from None
                raise
    except FEModificationError as exc:
        key = _FE_MODIFICATION_KEYS.get(exc.item, exc.item)
        value = params["gear_pair"]["modifications"][exc.gear].get(key)
        shown = f"{value:g}" if isinstance(value, (int, float)) else str(value)
        of_case = "" if case is None or where.startswith("cases.") else f" of case '{case}'"
        return f"{where}.modifications.{exc.gear}.{key}={shown}: {exc.reason}{of_case} (stiffness.model = fe)"
    except FEModelError as exc:
        return f"stiffness.model = fe: {exc}"
    return None


# Stiffness models a case can select (``stiffness.model``): name -> (params, geometry) -> (table, metadata).
STIFFNESS_MODELS = {"builtin": _builtin_model, "fe": _fe_model}


def stiffness_table(params: dict, base_dir: Path = Path(".")):
    """The normalised stiffness table of one stiffness spec: a model's, or an ingested file resampled.

    An ingested table takes its per-pair split from the built-in model of the same geometry.
    """
    from ..geometry import mesh_geometry

    geom = mesh_geometry(gear_pair_spec(params["gear_pair"]))
    model = params["stiffness"]["model"]
    table, meta = STIFFNESS_MODELS[model](params, geom)
    if params["table"] is None:
        return table, {"source": model, "model": meta}
    from ..stiffness.ingest import ingest_stiffness_table

    spec = table_spec(params["table"]["spec"], base_dir, "stiffness_table")
    ingested, ingest_meta = ingest_stiffness_table(spec, geom, params["stiffness"]["n_phase"], reference_table=table)
    return ingested, {"source": "ingested", "ingest": ingest_meta}
