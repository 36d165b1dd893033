"""What every sweep spec shares, whichever its method: the method, whose keys are whose, the swept parameters.

Both :mod:`.sweeps` (brute force) and :mod:`.continuation` read specs with these;
neither imports the other, and :mod:`.plan` picks between them by
:func:`is_continuation`.
"""

from __future__ import annotations

from .convert import mesh_frequency_of, speed_for_mesh_frequency
from .convert_friction import resolve_friction
from .keys import is_uncoated

PARAMETERS = {
    # name: (section, key) of the resolved case it overrides
    "mesh_frequency_Hz": ("operating", "speed_pinion_rad_per_s"),
    "torque_pinion_Nm": ("operating", "torque_pinion_Nm"),
    "coating_E_GPa": ("coating", "E_GPa"),
    "coating_thickness_um": ("coating", "thickness_um"),
    "friction_coefficient": ("dynamics", "friction_coefficient"),
    "friction_coating_factor": ("dynamics", "friction"),
}
#: Swept parameters that set a key of the friction block as the case (or the sweep) wrote it,
#: ``dynamics.friction.<key>``, before the block is resolved for the point (:func:`point_case`).
FRICTION_BLOCK_PARAMETERS = {"friction_coating_factor": "coating_factor"}
#: Keys only a brute-force sweep takes.
BRUTE_FORCE_KEYS = ("step", "values", "parameter_y", "start_y", "step_y", "stop_y", "values_y", "continuation",
                    "span_mesh_periods", "transient_mesh_periods", "samples_per_mesh_period", "lyapunov",
                    "lyapunov_periods", "batch_size")
#: Keys only a continuation sweep takes.
CONTINUATION_KEYS = ("period", "max_period", "branch_switch", "settle_mesh_periods", "arclength_step",
                     "arclength_step_min", "arclength_step_max", "newton_tol", "max_newton", "max_points", "nodes",
                     "coating_E_GPa_values", "compare_with")


#: The case key each swept parameter sets: every sweep value must lie in that key's range.
RANGE_OF = {"mesh_frequency_Hz": ("operating", "mesh_frequency_Hz"), "torque_pinion_Nm": ("operating", "torque_pinion_Nm"),
            "coating_E_GPa": ("coating", "E_GPa"), "coating_thickness_um": ("coating", "thickness_um"),
            "friction_coefficient": ("dynamics", "friction_coefficient"),
            "friction_coating_factor": ("dynamics", "friction", "coating_factor")}
#: Narrower ranges a swept value must also lie in than its case key's (name: (bounds, why)). A swept μ of 0
#: is a frictionless point (x_p ≡ 0, nothing to plot on a friction axis); above 0.3 a lubricated steel
#: pair is no longer what a Coulomb μ per pair describes (dry or scuffing contact).
SWEEP_BOUNDS = {"friction_coefficient": ({"exclusiveMinimum": 0.0, "maximum": 0.3}, "a swept friction level")}
_BOUNDS = (("exclusiveMinimum", lambda v, b: v > b, ">"), ("minimum", lambda v, b: v >= b, ">="),
           ("exclusiveMaximum", lambda v, b: v < b, "<"), ("maximum", lambda v, b: v <= b, "<="))


def bound_problem(parameter: str, value: float) -> str | None:
    """Why *value* of a swept parameter is outside the range of the case key it sets, or None."""
    from .schema import load_schema

    path = RANGE_OF[parameter]
    prop = load_schema()
    for part in path:
        prop = prop["properties"][part]
    ranges = [(prop, f"as {'.'.join(path)} of a case")]
    if parameter in SWEEP_BOUNDS:
        ranges.insert(0, SWEEP_BOUNDS[parameter])
    for prop, why in ranges:
        for bound, ok, word in _BOUNDS:
            if bound in prop and not ok(value, prop[bound]):
                return f"must be {word} {prop[bound]:g} ({why})"
    return None


def grid_problems(at: str, spec: dict) -> list[str]:
    """Every sweep value outside its parameter's range, and every value given twice, one line each:
    ``sweeps.m: point 3 coating_E_GPa = -100: must be > 0`` (points counted from 1, x axis first).
    A start/step/stop axis is checked at its first and last point (the values between lie between)."""
    out = []
    for suffix in ("", "_y"):
        par = spec.get(f"parameter{suffix}")
        if par is None:
            continue
        if f"values{suffix}" in spec:
            points = list(enumerate(spec[f"values{suffix}"], 1))
            first = {}
            for i, v in points:
                if v in first:
                    out.append(f"{at}.values{suffix}: point {i} {par} = {v:g} repeats point {first[v]}; give each "
                               f"value once")
                first.setdefault(v, i)
        else:
            start, step, stop = spec[f"start{suffix}"], spec[f"step{suffix}"], spec[f"stop{suffix}"]
            n = max(1, int((stop - start) / step + 1e-9) + 1)
            points = [(1, start)] + ([(n, start + (n - 1) * step)] if n > 1 else [])
        for i, v in points:
            problem = bound_problem(par, v)
            if problem:
                out.append(f"{at}: point {i} {par} = {v:g}: {problem}")
    return out


def is_continuation(spec: dict) -> bool:
    return spec.get("method", "brute_force") == "continuation"


def apply_parameter(resolved: dict, parameter: str, value: float) -> dict:
    """The resolved case with one swept parameter set (torque keeps the gear ratio).

    Only the changed section is copied; the others are shared with *resolved*, so
    treat the result as read-only.
    """
    section = PARAMETERS[parameter][0]
    out = {**resolved, section: dict(resolved[section])}
    if parameter == "mesh_frequency_Hz":
        out["operating"]["speed_pinion_rad_per_s"] = speed_for_mesh_frequency(value, out["gear_pair"]["z_pinion"])
    elif parameter == "torque_pinion_Nm":
        ratio = out["operating"]["torque_gear_Nm"] / out["operating"]["torque_pinion_Nm"]
        out["operating"]["torque_pinion_Nm"] = value
        out["operating"]["torque_gear_Nm"] = value * ratio
    elif parameter in FRICTION_BLOCK_PARAMETERS:  # into the block as written; point_case resolves it
        out["dynamics"]["friction"] = {**(out["dynamics"].get("friction") or {}),
                                       FRICTION_BLOCK_PARAMETERS[parameter]: value}
    else:
        out[section][PARAMETERS[parameter][1]] = value
    return out


def point_case(resolved: dict, friction_source: tuple, settings, friction: dict | None = None) -> dict:
    """A sweep point's resolved case: the case *resolved* with each ``(parameter, value)`` of *settings* set,
    and its friction then resolved for the point as the planner resolves a case's
    (:func:`.convert_friction.resolve_friction`).

    ``friction_source``: the case's friction as written, ``(block or None, friction_coefficient)``
    (``CasePlan.friction_source``); *friction*: the sweep's own block, which replaces the case's. So a
    point's coating factor follows the point's coating: a coating-modulus sweep that reaches E_c = E_s is
    uncoated there and drops the factor, as a case would, and ``friction_coating_factor`` sets the factor
    of the block as written. With no block at all the point is *resolved* with the parameters set, so the
    points of a case without one keep their keys.
    """
    out = dict(resolved)  # the caller may set a section of the point (its solver) without touching the case
    for parameter, value in settings:
        if parameter not in FRICTION_BLOCK_PARAMETERS:
            out = apply_parameter(out, parameter, value)
    block, mu0 = friction_source
    block = friction if friction is not None else block
    if block is None:
        return out
    block = dict(block)
    for parameter, value in settings:
        if parameter in FRICTION_BLOCK_PARAMETERS:
            block[FRICTION_BLOCK_PARAMETERS[parameter]] = value
    swept = any(parameter == "friction_coefficient" for parameter, _ in settings)
    dyn = {**out["dynamics"], "friction": block,
           "friction_coefficient": out["dynamics"]["friction_coefficient"] if swept else mu0}
    resolve_friction(dyn, not is_uncoated(out), out["substrate"])
    return {**out, "dynamics": dyn}


def parameter_of(resolved: dict, parameter: str) -> float:
    """A case's value of a sweepable parameter, in the parameter's unit."""
    if parameter == "mesh_frequency_Hz":
        return mesh_frequency_of(resolved["operating"]["speed_pinion_rad_per_s"], resolved["gear_pair"]["z_pinion"])
    if parameter in FRICTION_BLOCK_PARAMETERS:  # a resolved block keeps a factor only where it applies
        return float((resolved["dynamics"].get("friction") or {}).get(FRICTION_BLOCK_PARAMETERS[parameter], 1.0))
    section, key = PARAMETERS[parameter]
    return float(resolved[section][key])
