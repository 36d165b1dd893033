"""What every sweep spec shares, whichever its method: the method, whose keys are whose, the swept parameters.

Both :mod:`.sweeps` (brute force) and :mod:`.continuation` read specs with these;
neither imports the other, and :mod:`.plan` picks between them by
:func:`is_continuation`.
"""

from __future__ import annotations

from .convert import mesh_frequency_of, speed_for_mesh_frequency

PARAMETERS = {
    # name: (section, key) of the resolved case it overrides
    "mesh_frequency_Hz": ("operating", "speed_pinion_rad_per_s"),
    "torque_pinion_Nm": ("operating", "torque_pinion_Nm"),
    "coating_E_GPa": ("coating", "E_GPa"),
    "coating_thickness_um": ("coating", "thickness_um"),
}
#: Keys only a brute-force sweep takes.
BRUTE_FORCE_KEYS = ("step", "values", "parameter_y", "start_y", "step_y", "stop_y", "values_y", "continuation",
                    "span_mesh_periods", "transient_mesh_periods", "samples_per_mesh_period", "lyapunov",
                    "lyapunov_periods", "batch_size")
#: Keys only a continuation sweep takes.
CONTINUATION_KEYS = ("period", "max_period", "branch_switch", "settle_mesh_periods", "arclength_step",
                     "arclength_step_min", "arclength_step_max", "newton_tol", "max_newton", "max_points", "nodes",
                     "coating_E_GPa_values", "compare_with")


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
    else:
        out[section][PARAMETERS[parameter][1]] = value
    return out


def parameter_of(resolved: dict, parameter: str) -> float:
    """A case's value of a sweepable parameter, in the parameter's unit."""
    if parameter == "mesh_frequency_Hz":
        return mesh_frequency_of(resolved["operating"]["speed_pinion_rad_per_s"], resolved["gear_pair"]["z_pinion"])
    section, key = PARAMETERS[parameter]
    return float(resolved[section][key])
