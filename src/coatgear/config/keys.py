"""Content keys and the stage inputs they hash: what cases, sweep points and continuation runs share.

A key is a hash of everything that can change a stage's bytes (its parameters, the
keys of its inputs, the code that runs it: :mod:`.codehash`). The planners
(:mod:`.plan`, :mod:`.sweeps`, :mod:`.continuation`) build their keys from these
helpers; a stage that only needs the hash (:mod:`coatgear.stages.sweep`) imports
this module, not a planner, so editing the planning code does not rekey it.
"""

from __future__ import annotations

import hashlib

from ..io import canonical_json
from .codehash import source_hash


def content_hash(obj) -> str:
    return hashlib.sha256(canonical_json(obj).encode()).hexdigest()[:20]


def stage_key(stage: str, params: dict) -> str:
    return content_hash({"stage": stage, "params": params, "code": source_hash(stage)})


def is_uncoated(resolved: dict) -> bool:
    c, s = resolved["coating"], resolved["substrate"]
    return c["thickness_um"] == 0 or (c["E_GPa"] == s["E_GPa"] and c["poisson"] == s["poisson"])


def _model_settings(stiffness: dict, ingested: bool) -> dict:
    """The ``stiffness`` settings the selected model (and an ingested table's resampling) uses."""
    keep = {"builtin": ("model", "n_phase", "plane", "foundation", "body_coupling"),
            "fe": ("model", "plane", "fe")}[stiffness["model"]]
    if ingested:
        keep += ("n_phase",)
    return {k: stiffness[k] for k in keep}


def stiffness_params_of(resolved: dict, table_ref: dict | None) -> dict:
    """The stiffness stage's inputs of a resolved case: only what the selected model uses
    (an uncoated pair ignores the coating's thickness, the built-in model the FE settings)."""
    return {
        "gear_pair": resolved["gear_pair"], "substrate": resolved["substrate"],
        # a strength (coating.strength) is the stress stage's alone: it changes no stiffness
        "coating": None if is_uncoated(resolved) else {k: v for k, v in resolved["coating"].items() if k != "strength"},
        "stiffness": _model_settings(resolved["stiffness"], table_ref is not None),
        "torque_pinion_Nm": resolved["operating"]["torque_pinion_Nm"], "table": table_ref,
        # the FE model's table job writes the coating stresses of its own solution too (docs/stresses.md), under
        # the friction traction of the case's constant μ
        **({"stresses": {"friction_coefficient": resolved["dynamics"]["friction_coefficient"]}}
           if resolved["stiffness"]["model"] == "fe" and table_ref is None else {}),
    }


def _mesh_model_settings(dyn: dict) -> dict:
    """``dynamics`` with only what its mesh model uses: ``mesh_model: paper`` is the default (its keys stay the
    paper cases' own), ``per_pair_sine_ste`` counts only with per_pair, the sine STE only where it is added."""
    if dyn.get("mesh_model", "paper") == "paper":
        return {k: v for k, v in dyn.items() if k not in ("mesh_model", "per_pair_sine_ste")}
    if dyn.get("per_pair_sine_ste", False):
        return dyn
    return {k: v for k, v in dyn.items() if k not in ("per_pair_sine_ste", "ste_amplitude_um", "ste_phase_deg")}


def dynamics_params_of(resolved: dict, stiffness_key: str | None) -> dict:
    """The dynamics stage's inputs of a resolved case (the dynamics section as its mesh model uses it)."""
    return {"stiffness_key": stiffness_key, "gear_pair": resolved["gear_pair"], "operating": resolved["operating"],
            "dynamics": _mesh_model_settings(resolved["dynamics"]), "solver": resolved["solver"]}
