"""The ``dynamics.friction`` section: its plan-time checks, its resolution and its conversion to SI.

:func:`friction_problems` is what the planner refuses; :func:`resolve_friction` turns a case's
checked block into what the dynamics stage needs, or nothing: a block that computes today's
constant μ is dropped (writing ``friction: {model: constant}`` shares the results of not
writing it), a constant model with a coating factor on a coated pair becomes that pair's
``friction_coefficient``, and a lubricated model gets the coating factor that applies (none
on an uncoated pair) and the flanks' contact modulus E* from the substrate. The stage then
converts it with :func:`friction_settings` (mPa s → Pa s, µm → m, once).
"""

from __future__ import annotations

#: What each model needs beyond ``model`` (config paths under ``dynamics.friction``).
NEEDS = {"constant": (), "benedict_kelley": ("lubricant.viscosity_mPa_s", "roughness_um"),
         "xu2007": ("lubricant.viscosity_mPa_s", "roughness_um")}


def _get(friction: dict, dotted: str):
    node = friction
    for part in dotted.split("."):
        if not isinstance(node, dict) or part not in node:
            return None
        node = node[part]
    return node


def coating_factor(friction: dict) -> float:
    return float(friction.get("coating_factor", 1.0))


def friction_problems(where: str, friction: dict | None, coated: bool, mu0: float,
                      mesh_model: str = "paper") -> list[str]:
    """Plan-time problems of a case's validated ``dynamics.friction`` (*where*: its config path).

    A parameter the selected model needs and does not have is named by its path (the schema has
    already refused non-positive or out-of-range values, naming theirs). Every model runs with both
    mesh models (``mesh_model``, ``mu0``: kept for the planner's call; nothing depends on them now).
    """
    if friction is None:
        return []
    model = friction.get("model")
    if model is None:  # the schema does not require it, so that its line comes after any value's own problem
        return [f"{where}.model: missing; a friction block names its model: {', '.join(NEEDS)}"]
    missing = [key for key in NEEDS[model] if _get(friction, key) is None]
    if missing:
        return [f"{where}.{key}: model {model} needs it (docs/friction.md)" for key in missing]
    return []


def resolve_friction(dyn: dict, coated: bool, substrate: dict) -> None:
    """In place: a case's checked ``dynamics`` section as the dynamics stage takes it (module docstring).

    A lubricated block gets ``contact_modulus_GPa`` = E*/(2(1 − ν²)) of two substrate flanks (the
    regressions' Hertz pressure uses the steel's, docs/friction.md) and keeps ``coating_factor``
    only where it applies.
    """
    friction = dyn.get("friction")
    if friction is None:
        return
    factor = coating_factor(friction) if coated else 1.0
    if friction["model"] == "constant":
        del dyn["friction"]
        if factor != 1.0:  # a constant μ for every pair: the same physics as that friction_coefficient
            dyn["friction_coefficient"] = dyn["friction_coefficient"] * factor
        return
    friction = dict(friction)
    friction.pop("coating_factor", None)
    if factor != 1.0:
        friction["coating_factor"] = factor
    friction["contact_modulus_GPa"] = substrate["E_GPa"] / (2.0 * (1.0 - substrate["poisson"] ** 2))
    dyn["friction"] = friction


def friction_settings(dyn: dict, coated: bool):
    """``dynamics`` section → :class:`coatgear.dynamics.friction.FrictionSettings` (mPa s → Pa s, µm → m).

    No ``friction`` block is the constant model with ``friction_coefficient``; the coating factor
    applies to a coated pair only (a block from :func:`resolve_friction` has it only where it applies:
    pass coated=True).
    """
    from ..dynamics.friction import FrictionSettings

    friction = dyn.get("friction")
    if friction is None:
        return FrictionSettings(model="constant", mu0=dyn["friction_coefficient"])
    viscosity = _get(friction, "lubricant.viscosity_mPa_s")
    roughness = friction.get("roughness_um")
    return FrictionSettings(
        model=friction["model"], mu0=dyn["friction_coefficient"],
        viscosity_Pa_s=0.0 if viscosity is None else viscosity * 1e-3,
        roughness_m=0.0 if roughness is None else roughness * 1e-6,
        coating_factor=coating_factor(friction) if coated else 1.0,
    )
