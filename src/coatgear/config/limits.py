"""What the model is valid for, and what a plan may cost: checked while planning, before any job.

Refused (errors): a mesh frequency above :data:`MAX_MESH_FREQUENCY_HZ` (far above
the first gear-body modes, where a lumped 6-DOF model with rigid blanks says
nothing), a nominal line load above :data:`MAX_LINE_LOAD_N_PER_MM` (several times
the contact-stress capacity of hardened steel), a face width above
:data:`MAX_FACE_WIDTH_MODULES` modules (the model spreads the load evenly across the
face, which a spur face carries only up to some 10-20 modules; beyond, misalignment
and shaft bending concentrate it, ISO 6336's face load factor), and plans beyond the
``limits`` budgets. Warned: values that are valid but unusual for a spur pair of this kind.
"""

from __future__ import annotations

import math

MAX_MESH_FREQUENCY_HZ = 50_000.0
WARN_MESH_FREQUENCY_HZ = 20_000.0
MAX_LINE_LOAD_N_PER_MM = 5_000.0
MAX_FACE_WIDTH_MODULES = 30.0  # b/m; the paper's pair: 20 mm / 4.5 mm = 4.4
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


def check_operating_point(where: str, resolved: dict, base_radius_pinion_m: float) -> tuple[list[str], list[str]]:
    """(errors, warnings) of one resolved case or sweep point; ``where`` is its config path."""
    errors, warnings = [], []
    f_m = mesh_frequency_Hz(resolved)
    speed = resolved["operating"]["speed_pinion_rad_per_s"]
    if f_m > MAX_MESH_FREQUENCY_HZ:
        errors.append(f"{where}.operating.speed_pinion_rad_per_s={speed:g}: mesh frequency {f_m:.4g} Hz is above "
                      f"{MAX_MESH_FREQUENCY_HZ:g} Hz, outside the lumped model's validity (allowed: up to "
                      f"{2 * math.pi * MAX_MESH_FREQUENCY_HZ / resolved['gear_pair']['z_pinion']:.6g} rad/s)")
    elif f_m > WARN_MESH_FREQUENCY_HZ:
        warnings.append(f"{where}.operating.speed_pinion_rad_per_s={speed:g}: mesh frequency {f_m:.4g} Hz is "
                        f"unusually high; gear-body modes the model leaves out may lie below it")
    torque = resolved["operating"]["torque_pinion_Nm"]
    w = line_load_N_per_mm(resolved, base_radius_pinion_m)
    if w > MAX_LINE_LOAD_N_PER_MM:
        errors.append(f"{where}.operating.torque_pinion_Nm={torque:g}: nominal line load {w:.4g} N/mm is above "
                      f"{MAX_LINE_LOAD_N_PER_MM:g} N/mm, beyond any steel flank (allowed: up to "
                      f"{torque * MAX_LINE_LOAD_N_PER_MM / w:.6g} N m)")
    elif not WARN_LINE_LOAD_N_PER_MM[0] <= w <= WARN_LINE_LOAD_N_PER_MM[1]:
        warnings.append(f"{where}.operating.torque_pinion_Nm={torque:g}: nominal line load {w:.4g} N/mm is "
                        f"outside the usual {WARN_LINE_LOAD_N_PER_MM[0]:g}-{WARN_LINE_LOAD_N_PER_MM[1]:g} N/mm")
    return errors, warnings


def check_face_width(where: str, gear_pair: dict) -> str | None:
    """An error if the face is wider than :data:`MAX_FACE_WIDTH_MODULES` modules; *where* is the gear_pair's path."""
    b, m = gear_pair["face_width_mm"], gear_pair["module_mm"]
    if b <= MAX_FACE_WIDTH_MODULES * m:
        return None
    return (f"{where}.face_width_mm={b:g}: the face is {b / m:.4g} modules wide (module_mm={m:g}); at most "
            f"{MAX_FACE_WIDTH_MODULES:g} modules, {MAX_FACE_WIDTH_MODULES * m:g} mm (the model spreads the load evenly "
            f"across the face; config/README.md, gear_pair)")


def check_response_size(where: str, resolved: dict, limits: dict) -> list[str]:
    mb = response_MB(resolved)
    if mb <= limits["max_response_MB"]:
        return []
    span = span_mesh_periods(resolved)
    spp = resolved["solver"]["samples_per_mesh_period"]
    return [f"{where}.solver.span_mesh_periods={span}: with samples_per_mesh_period={spp} the response would hold "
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
