"""What the model is valid for, and what a plan may cost: checked while planning, before any job.

Refused (errors): a mesh frequency above :data:`MAX_MESH_FREQUENCY_HZ` (far above
the first gear-body modes, where a lumped 6-DOF model with rigid blanks says
nothing) or below :data:`MIN_MESH_FREQUENCY_HZ` (quasi-static; the run would exhaust
its step budget), a nominal line load above :data:`MAX_LINE_LOAD_N_PER_MM` (several times
the contact-stress capacity of hardened steel), a face width above
:data:`MAX_FACE_WIDTH_MODULES` modules (the model spreads the load evenly across the
face, which a spur face carries only up to some 10-20 modules; beyond, misalignment
and shaft bending concentrate it, ISO 6336's face load factor), a coating thicker than
:data:`MAX_COATING_ROOT_FRACTION` of the tooth thickness at the root (the model's layer is a
thin skin on a substrate core), and plans beyond the
``limits`` budgets. Warned: values that are valid but unusual for a spur pair of this kind.
"""

from __future__ import annotations

import math

MAX_MESH_FREQUENCY_HZ = 50_000.0
#: Below this the mesh excitation is quasi-static (the pair's mesh mode lies at a few kHz: the response
#: is the static deflection), and a run's steps grow as f_n/f_m, the mode still being resolved: by that
#: estimate (not measured) the paper's 800 mesh periods at 1 Hz take of the order of 1e8 steps, beyond
#: the step budget (solver.max_steps, 5e7), which ends the job as diverged.
MIN_MESH_FREQUENCY_HZ = 10.0
WARN_MESH_FREQUENCY_HZ = 20_000.0
MAX_LINE_LOAD_N_PER_MM = 5_000.0
MAX_FACE_WIDTH_MODULES = 30.0  # b/m; the paper's pair: 20 mm / 4.5 mm = 4.4
#: The thickest coating, as a fraction of the thinner tooth's thickness at the root circle (Sainsot's S_f):
#: the stiffness model carries the layer as a thin skin on both flanks of a substrate core and its
#: contact as a layer on a half-plane of substrate (docs/stiffness.md, section 3); FE confirms it up
#: to 150 um on the paper's pair, 1.3 % of S_f = 11.6 mm. At 5 % the layers of the two flanks
#: already take a tenth of the root section. The paper's pair allows 579 um (the schema's 500 um).
MAX_COATING_ROOT_FRACTION = 0.05
WARN_LINE_LOAD_N_PER_MM = (5.0, 1_500.0)
RESPONSE_COLUMNS = 27  # columns of a response table (time, phase, 10 states, 15 mesh quantities)
PAPER_SPAN_PER_TOOTH = 50  # 100 pi / omega_p is 50 z_p mesh periods


def span_mesh_periods(resolved: dict) -> int:
    span = resolved["solver"]["span_mesh_periods"]
    return int(span) if span is not None else PAPER_SPAN_PER_TOOTH * resolved["gear_pair"]["z_pinion"]


def response_MB(resolved: dict) -> float:
    """Size of a case's response table, MB."""
    rows = span_mesh_periods(resolved) * resolved["solver"]["samples_per_mesh_period"] + 1
    return rows * RESPONSE_COLUMNS * 8 / 1e6


def mesh_frequency_Hz(resolved: dict) -> float:
    return resolved["operating"]["speed_pinion_rad_per_s"] * resolved["gear_pair"]["z_pinion"] / (2.0 * math.pi)


def line_load_N_per_mm(resolved: dict, base_radius_pinion_m: float) -> float:
    """Nominal normal load per face width, F = T_p / r_bp over b."""
    return resolved["operating"]["torque_pinion_Nm"] / base_radius_pinion_m / resolved["gear_pair"]["face_width_mm"]


def operating_point_problems(resolved: dict, base_radius_pinion_m: float) -> tuple[list, list]:
    """(errors, warnings) of one resolved case or sweep point, each ``(quantity, text)``: *quantity* is
    ``"speed"`` or ``"torque"``, the key it concerns; *text* says what is wrong with no config path,
    so that the caller names the key the user wrote (a case's, the base's, a sweep point)."""
    errors, warnings = [], []
    f_m = mesh_frequency_Hz(resolved)
    if f_m > MAX_MESH_FREQUENCY_HZ:
        errors.append(("speed", f"mesh frequency {f_m:.4g} Hz is above {MAX_MESH_FREQUENCY_HZ:g} Hz, outside the "
                                f"lumped model's validity"))
    elif f_m < MIN_MESH_FREQUENCY_HZ:
        errors.append(("speed", f"mesh frequency {f_m:.4g} Hz is below {MIN_MESH_FREQUENCY_HZ:g} Hz, where the "
                                f"mesh excitation is quasi-static and a run would exhaust the step budget"))
    elif f_m > WARN_MESH_FREQUENCY_HZ:
        warnings.append(("speed", f"mesh frequency {f_m:.4g} Hz is unusually high; gear-body modes the model "
                                  f"leaves out may lie below it"))
    w = line_load_N_per_mm(resolved, base_radius_pinion_m)
    torque = resolved["operating"]["torque_pinion_Nm"]
    if w > MAX_LINE_LOAD_N_PER_MM:
        errors.append(("torque", f"nominal line load {w:.4g} N/mm is above {MAX_LINE_LOAD_N_PER_MM:g} N/mm, beyond "
                                 f"any steel flank (allowed: up to {torque * MAX_LINE_LOAD_N_PER_MM / w:.6g} N m)"))
    elif not WARN_LINE_LOAD_N_PER_MM[0] <= w <= WARN_LINE_LOAD_N_PER_MM[1]:
        warnings.append(("torque", f"nominal line load {w:.4g} N/mm is outside the usual "
                                   f"{WARN_LINE_LOAD_N_PER_MM[0]:g}-{WARN_LINE_LOAD_N_PER_MM[1]:g} N/mm"))
    return errors, warnings


#: The unit of each way of giving the pinion speed, and the speed in it of ω_p (rad/s) for z_p teeth.
SPEED_UNITS = {"speed_pinion_rad_per_s": ("rad/s", lambda w, z: w),
               "speed_pinion_rpm": ("rpm", lambda w, z: w * 30.0 / math.pi),
               "mesh_frequency_Hz": ("Hz", lambda w, z: w * z / (2.0 * math.pi))}


def speed_allowance(speed_key: str, z_pinion: int) -> str:
    """"(allowed: … to …)" of the mesh-frequency limits, in the unit of the key the user gave the speed in."""
    unit, of = SPEED_UNITS[speed_key]
    low, top = (of(2.0 * math.pi * f / z_pinion, z_pinion) for f in (MIN_MESH_FREQUENCY_HZ, MAX_MESH_FREQUENCY_HZ))
    return f" (allowed: {low:.6g} to {top:.6g} {unit})"


def check_operating_point(where: str, resolved: dict, base_radius_pinion_m: float) -> tuple[list[str], list[str]]:
    """(errors, warnings) of one resolved case or sweep point; ``where`` is its config path."""
    speed = resolved["operating"]["speed_pinion_rad_per_s"]
    torque = resolved["operating"]["torque_pinion_Nm"]
    z = resolved["gear_pair"]["z_pinion"]
    errors, warnings = operating_point_problems(resolved, base_radius_pinion_m)

    def line(quantity: str, text: str, error: bool) -> str:
        if quantity == "speed":
            return (f"{where}.operating.speed_pinion_rad_per_s={speed:g}: {text}"
                    + (speed_allowance("speed_pinion_rad_per_s", z) if error else ""))
        return f"{where}.operating.torque_pinion_Nm={torque:g}: {text}"

    return [line(q, t, True) for q, t in errors], [line(q, t, False) for q, t in warnings]


def check_face_width(where: str, gear_pair: dict) -> str | None:
    """An error if the face is wider than :data:`MAX_FACE_WIDTH_MODULES` modules; *where* is the gear_pair's path."""
    b, m = gear_pair["face_width_mm"], gear_pair["module_mm"]
    if b <= MAX_FACE_WIDTH_MODULES * m:
        return None
    return (f"{where}.face_width_mm={b:g}: the face is {b / m:.4g} modules wide (module_mm={m:g}); at most "
            f"{MAX_FACE_WIDTH_MODULES:g} modules, {MAX_FACE_WIDTH_MODULES * m:g} mm (the model spreads the load evenly "
            f"across the face; config/README.md, gear_pair)")


def coating_thickness_problem(thickness_um: float, outlines) -> str | None:
    """Why a coating of *thickness_um* is too thick for the teeth (pinion and gear :class:`ToothOutline`), or
    None: at most :data:`MAX_COATING_ROOT_FRACTION` of the thinner tooth's thickness at the root circle."""
    thinnest = min(outlines, key=lambda o: o.root_thickness_arc_m)
    root_um = thinnest.root_thickness_arc_m * 1e6
    limit_um = MAX_COATING_ROOT_FRACTION * root_um
    if thickness_um <= limit_um:
        return None
    return (f"the coating is {100 * thickness_um / root_um:.3g} % of the {thinnest.name}'s tooth thickness at the "
            f"root ({root_um / 1e3:.4g} mm); at most {100 * MAX_COATING_ROOT_FRACTION:g} %, {limit_um:.4g} um (the "
            f"model carries the layer as a thin skin on a substrate core; config/README.md, coating)")


def check_response_size(where: str, resolved: dict, limits: dict) -> list[str]:
    mb = response_MB(resolved)
    if mb <= limits["max_response_MB"]:
        return []
    span = span_mesh_periods(resolved)
    spp = resolved["solver"]["samples_per_mesh_period"]
    at = f"{where}.solver" if where else "solver"
    return [f"{at}.span_mesh_periods={span}: with samples_per_mesh_period={spp} the response would hold "
            f"{span * spp + 1:.4g} rows ({mb:.4g} MB), above limits.max_response_MB={limits['max_response_MB']:g}; "
            f"lower span_mesh_periods or samples_per_mesh_period, or raise the limit"]


def check_job_count(cfg: dict, cases: dict, sweeps: dict) -> list[str]:
    """The workflow's jobs (3 keyed stages and a copy per case, sweep batches, gathering, figures) within budget."""
    n = 4 * len(cases) + sum(len(p.batches) + 2 * len(p.specs) for p in sweeps.values()) + 5
    limit = cfg["limits"]["max_jobs"]
    if n <= limit:
        return []
    return [f"limits.max_jobs={limit}: the plan has about {n} jobs; raise batch_size of the largest sweep, "
            f"or the limit"]


def sweep_point_count(spec: dict) -> int:
    """Points of one sweep, counted without listing them (a step of 0.01 must not build a million values)."""
    def axis(suffix: str) -> int:
        if f"values{suffix}" in spec:
            return len(spec[f"values{suffix}"])
        start, step, stop = spec[f"start{suffix}"], spec[f"step{suffix}"], spec[f"stop{suffix}"]
        return max(0, math.floor((stop - start) / step + 1e-9) + 1)

    n = axis("") * (axis("_y") if "parameter_y" in spec else 1)
    return n * len(spec["cases"]) * (2 if spec.get("continuation") else 1)
