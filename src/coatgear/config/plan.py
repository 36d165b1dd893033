"""The plan: resolved cases, the parameters and content key of each stage, the sweeps, the whole plan.

A case is the base configuration deep-merged with the case's overrides. Each
pipeline stage gets a *key*: a hash of everything that can change its bytes —
its resolved parameters, the keys (or file hashes) of its inputs and the hash of
the source code that runs it (:mod:`.codehash`). Outputs live under their key, so
two cases with the same physics share one result, renaming a case recomputes
nothing and a code change recomputes only the stages it touches.

Planning also checks, before any job runs, what can be checked without
computing: the torque balance, that the geometry meshes, the operating limits, the
coating against the teeth, that a stiffness table reads and validates, and every
sweep point as a case. Every problem is collected and raised at once, each named by
the key the user wrote (a base section's once, not per case that inherits it) in
the config's units.

This is the one module that assembles: the keys come from :mod:`.keys`, each
sweep's defaults, checks and jobs from :mod:`.sweeps` (brute force) or
:mod:`.continuation`, which import neither this module nor each other.
"""

from __future__ import annotations

import copy
import re
from dataclasses import dataclass, field
from pathlib import Path

from ..io import canonical_json, file_sha256
from .continuation import check_compare_with, continuation_defaults, plan_continuation
from .convert import balanced_torque_gear_Nm, gear_pair_spec
from .convert_friction import friction_problems, resolve_friction
from .convert_operating import resolve_operating, speed_keys_problem
from .keys import dynamics_params_of, is_uncoated, stage_key, stiffness_params_of
from .schema import BASE_SECTIONS, ConfigError, deep_merge, file_kind, load_schema
from .sweep_spec import apply_parameter, is_continuation
from .sweeps import brute_force_defaults, plan_sweep, sweep_values


@dataclass(frozen=True)
class CasePlan:
    """A resolved case: the parameters and key of each of its stages."""

    name: str
    label: str
    resolved: dict
    stiffness_params: dict
    stiffness_key: str
    dynamics_params: dict
    dynamics_key: str
    analysis_params: dict
    analysis_key: str
    #: The case's friction as written, before :func:`.convert_friction.resolve_friction`: ``(the merged
    #: dynamics.friction block or None, dynamics.friction_coefficient)``; sweep points resolve it again
    #: for their own coating (:func:`.sweep_spec.point_case`).
    friction_source: tuple = (None, None)

    @property
    def ingested(self) -> bool:
        return self.resolved["stiffness_table"] is not None

    def key(self, stage: str) -> str:
        return {"stiffness": self.stiffness_key, "dynamics": self.dynamics_key, "analysis": self.analysis_key}[stage]


def _table_ref(section: str, table: dict | None, base_dir: Path) -> dict | None:
    """The table file's identity for the stiffness key: its spec and the sha256 of its bytes; *section* is
    the config path of the ``stiffness_table`` the user wrote (a case's or the base's)."""
    if table is None:
        return None
    where = f"{section}.path"
    given = table["path"]
    if not isinstance(given, str) or not given:
        raise ConfigError(f"{where}: must be a file name (a non-empty string), got {given!r}")
    shown = repr(given) if len(given) <= 80 else f"{given[:40]!r}… ({len(given)} characters)"
    if "\x00" in given:
        raise ConfigError(f"{where}: {shown} holds a NUL character, which no file name can")
    path = Path(given)
    path = path if path.is_absolute() else base_dir / path
    kind = file_kind(path)
    if kind is not None:
        raise ConfigError(f"{where}: {shown} is {kind}, not a table file")
    if not path.is_file():
        raise ConfigError(f"{where}: no such file {table['path']!r}")
    rows = _table_rows(path, table)
    if rows is None or rows > MAX_TABLE_ROWS:
        count = f"more than {MAX_TABLE_ROWS:,}" if rows is None else f"{rows:,}"
        raise ConfigError(f"{where}: {shown} has {count} rows; a stiffness table has at most {MAX_TABLE_ROWS:,} "
                          f"(a mesh period is resampled to a few hundred phases; resample it)")
    return {"spec": table, "sha256": file_sha256(path)}


#: Rows a stiffness table may have: a table of millions of rows is a mistake (a raw time series, a
#: wrong file), not more precision, and would be parsed at plan time and in every job that reads it.
MAX_TABLE_ROWS = 1_000_000


def _table_rows(path: Path, table: dict) -> int | None:
    """Data rows of a table file, never parsed whole: a Parquet file's row count from its metadata, a
    CSV's non-blank, non-comment lines after the header; None for a CSV of more than :data:`MAX_TABLE_ROWS`
    (not counted further)."""
    fmt = table.get("format") or ("parquet" if path.suffix.lower() in (".parquet", ".pq") else "csv")
    if fmt == "parquet":
        import pyarrow.parquet as pq

        try:
            return pq.ParquetFile(path).metadata.num_rows
        except Exception:  # noqa: BLE001 - unreadable: the table check names it
            return 0
    rows = -1  # the header
    with path.open("rb") as f:
        for line in f:
            text = line.strip()
            if text and not text.startswith(b"#"):
                rows += 1
                if rows > MAX_TABLE_ROWS:
                    return None
    return max(rows, 0)


def _check_torque(name: str, resolved: dict, override: dict) -> None:
    op = resolved["operating"]
    t_g = balanced_torque_gear_Nm(op["torque_pinion_Nm"], resolved["gear_pair"])
    if abs(op["torque_gear_Nm"] - t_g) > 1e-6 * t_g:
        own_op, own_gp = override.get("operating") or {}, override.get("gear_pair") or {}
        case = {"torque_gear_Nm", "torque_pinion_Nm"} & set(own_op) or {"z_pinion", "z_gear"} & set(own_gp)
        where = f"cases.{name}.operating" if case else "operating"  # the base's: once, not per case
        raise ConfigError(f"{where}.torque_gear_Nm={op['torque_gear_Nm']}: steady running at constant "
                          f"speed needs T_g = T_p z_g/z_p = {t_g:.6g} N m (docs/model.md)")


def _check_friction(name: str, resolved: dict, override: dict) -> tuple:
    """The friction model's plan-time checks (:func:`.convert_friction.friction_problems`), then the block as the
    dynamics stage takes it (:func:`.convert_friction.resolve_friction`): one that computes today's constant μ is
    dropped from the case, so writing it shares the results of not writing it. Returns the friction as written
    (``CasePlan.friction_source``)."""
    friction = resolved["dynamics"].get("friction")
    source = (None if friction is None else copy.deepcopy(friction), resolved["dynamics"]["friction_coefficient"])
    if friction is None:
        return source
    coated = not is_uncoated(resolved)
    own = "friction" in (override.get("dynamics") or {})
    where = f"cases.{name}.dynamics.friction" if own else "dynamics.friction"
    problems = friction_problems(where, friction, coated, resolved["dynamics"]["friction_coefficient"],
                                 resolved["dynamics"].get("mesh_model", "paper"))
    if problems:
        raise ConfigError("\n  ".join(problems))
    resolve_friction(resolved["dynamics"], coated, resolved["substrate"])
    return source


def plan_case(name: str, cfg: dict, base_dir: Path = Path(".")) -> CasePlan:
    override = cfg["cases"][name]
    resolved = deep_merge({k: cfg[k] for k in BASE_SECTIONS}, {k: v for k, v in override.items() if k != "label"})
    case_operating = override.get("operating", {})
    problems = [p for p in (speed_keys_problem("operating", cfg["operating"]),
                            speed_keys_problem(f"cases.{name}.operating", case_operating)) if p]
    if problems:
        raise ConfigError("\n  ".join(problems))
    # speed in rad/s only, whatever unit it was given in: the key depends on the physics alone
    resolved["operating"] = resolve_operating(cfg["operating"], case_operating, resolved["gear_pair"])
    _check_torque(name, resolved, override)
    friction_source = _check_friction(name, resolved, override)
    table_at = f"cases.{name}.stiffness_table" if override.get("stiffness_table") is not None else "stiffness_table"
    stiffness_params = stiffness_params_of(resolved, _table_ref(table_at, resolved["stiffness_table"], base_dir))
    s_key = stage_key("stiffness", stiffness_params)
    dynamics_params = dynamics_params_of(resolved, s_key)
    d_key = stage_key("dynamics", dynamics_params)
    analysis_params = {"dynamics_key": d_key, "analysis": resolved["analysis"]}
    a_key = stage_key("analysis", analysis_params)
    return CasePlan(name, override.get("label", name), resolved, stiffness_params, s_key,
                    dynamics_params, d_key, analysis_params, a_key, friction_source)


_SI_FIELD = re.compile(r"\b(\w+)_m=([-+0-9.eE]+)")
_DIAMETER = re.compile(r"\b(pinion|gear): (tip|bore) diameter ([-+0-9.eE]+) m")
_METRES = re.compile(r"([-+]?[0-9.]+(?:[eE][-+]?[0-9]+)?) m\b")


def _geometry_message(where: str, exc: Exception) -> str:
    """A geometry error in config terms: ``gear_pair.tip_diameter_pinion_mm=60`` rather than SI field names,
    every length in mm (the config's unit)."""
    text = _SI_FIELD.sub(lambda m: f"{where}.{m.group(1)}_mm={float(m.group(2)) * 1e3:g}", str(exc))
    text = _DIAMETER.sub(lambda m: f"{where}.{m.group(2)}_diameter_{m.group(1)}_mm={float(m.group(3)) * 1e3:g}:", text)
    text = _METRES.sub(lambda m: f"{float(m.group(1)) * 1e3:.6g} mm", text)
    text = re.sub(r"\brack\.(\w+)=", lambda m: f"{where}.rack_{m.group(1)}=", text)  # the rack's keys as written
    text = re.sub(r"(?<![.\w])(addendum|dedendum)_coeff=", r"rack_\1_coeff=", text)
    return text if text.startswith(where) else f"{where}: {text}"


def _geometry_problem(where: str, gp: dict, own: set) -> str | None:
    """Why the pair (``gear_pair`` section *gp*, at config path *where*) cannot be built, in the config's keys
    and units (mm), following the checks of :func:`coatgear.geometry.mesh_geometry` and
    :func:`coatgear.tooth_profile.tooth_outline` in their order; None if none of them explains it.
    A tooth that comes to a point is named by its profile shift, unless the case wrote only its tip
    diameter (*own*: the keys the case itself sets; empty for the base section)."""
    import math

    from ..geometry import inverse_involute

    m, alpha = gp["module_mm"], math.radians(gp["pressure_angle_deg"])
    teeth = {"pinion": gp["z_pinion"], "gear": gp["z_gear"]}
    r = {g: m * z / 2.0 for g, z in teeth.items()}
    rb = {g: r[g] * math.cos(alpha) for g in teeth}
    tip = {g: gp[f"tip_diameter_{g}_mm"] / 2.0 for g in teeth}
    a = gp["centre_distance_mm"]
    cos_aw = (r["pinion"] + r["gear"]) * math.cos(alpha) / a
    if not 0.0 < cos_aw < 1.0:
        return (f"{where}.centre_distance_mm={a:g}: the teeth mesh only at a centre distance above "
                f"(r_b,pinion + r_b,gear) = {rb['pinion'] + rb['gear']:.6g} mm (module_mm={m:g}, z_pinion="
                f"{teeth['pinion']}, z_gear={teeth['gear']}, pressure_angle_deg={gp['pressure_angle_deg']:g})")
    for g in teeth:
        if tip[g] <= rb[g]:
            return (f"{where}.tip_diameter_{g}_mm={2 * tip[g]:g}: the {g}'s tip circle lies inside its base circle "
                    f"(d_b = {2 * rb[g]:.6g} mm), so its teeth have no involute flank")
    loa = a * math.sin(math.acos(cos_aw))
    for g, other in (("gear", "pinion"), ("pinion", "gear")):
        if math.sqrt(tip[g] ** 2 - rb[g] ** 2) > loa:
            top = 2.0 * math.sqrt(loa ** 2 + rb[g] ** 2)
            return (f"{where}.tip_diameter_{g}_mm={2 * tip[g]:g}: the {g}'s tip reaches past the interference point "
                    f"of the {other} (the tangency of its base circle); at most {top:.6g} mm at centre_distance_mm="
                    f"{a:g}")
    eps = (math.sqrt(tip["pinion"] ** 2 - rb["pinion"] ** 2) + math.sqrt(tip["gear"] ** 2 - rb["gear"] ** 2)
           - loa) / (math.pi * m * math.cos(alpha))
    if not 1.0 <= eps < 2.0:
        return (f"{where}: the contact ratio of tip_diameter_pinion_mm={2 * tip['pinion']:g}, tip_diameter_gear_mm="
                f"{2 * tip['gear']:g} at centre_distance_mm={a:g} and module_mm={m:g} is {eps:.4f}; only spur pairs "
                f"with 1 <= contact ratio < 2 are supported")
    for g, z in teeth.items():
        x = gp[f"shift_{g}"]
        root = r[g] + x * m - gp["rack_dedendum_coeff"] * m
        bore = gp[f"bore_diameter_{g}_mm"]
        if not bore / 2.0 < root:
            return (f"{where}.bore_diameter_{g}_mm={bore:g}: not below the {g}'s root diameter {2 * root:.6g} mm "
                    f"(from module_mm={m:g}, shift_{g}={x:g} and rack_dedendum_coeff={gp['rack_dedendum_coeff']:g})")
        inv_point = math.pi / (2 * z) + 2 * x * math.tan(alpha) / z + math.tan(alpha) - alpha
        point = rb[g] / math.cos(inverse_involute(inv_point)) if inv_point > 0 else rb[g]
        if point <= tip[g]:
            tip_key, shift_key = f"tip_diameter_{g}_mm", f"shift_{g}"
            if tip_key in own and shift_key not in own:
                return (f"{where}.{tip_key}={2 * tip[g]:g}: the {g}'s teeth come to a point at a diameter of "
                        f"{2 * point:.6g} mm ({shift_key}={x:g}); the tip diameter must be below it")
            return (f"{where}.{shift_key}={x:g}: the {g}'s teeth come to a point at a diameter of {2 * point:.6g} "
                    f"mm, inside {tip_key}={2 * tip[g]:g}; raise {shift_key} or lower {tip_key}")
    return None


def _check_geometry(where: str, gear_pair: dict, own: set = frozenset()):
    """(geometry, (pinion, gear) outlines) of the pair, or (None, an error message): it must mesh and
    both teeth must generate."""
    from ..geometry import GeometryError, mesh_geometry
    from ..tooth_profile import pair_outlines

    try:
        geom = mesh_geometry(gear_pair_spec(gear_pair))
        outlines = pair_outlines(geom)
    except (GeometryError, ValueError) as exc:
        explained = None if "rack." in str(exc) else _geometry_problem(where, gear_pair, own)
        return None, explained or _geometry_message(where, exc)
    return (geom, outlines), None


def _own(cfg: dict, name: str, section: str) -> dict:
    """What case *name* itself writes in *section* (the rest it inherits from the base section)."""
    own = cfg["cases"][name].get(section)
    return own if isinstance(own, dict) else {}


def _operating_line(cfg: dict, name: str, resolved: dict, quantity: str, text: str, error: bool) -> str:
    """An operating-point problem of case *name*, named by the key the user wrote (the case's or the base's,
    the speed in the unit it was given in): a problem of the base section reads the same for every case."""
    from .convert_operating import SPEED_KEYS
    from .limits import SPEED_UNITS, speed_allowance

    own_op, own_gp = _own(cfg, name, "operating"), _own(cfg, name, "gear_pair")
    z = resolved["gear_pair"]["z_pinion"]
    if quantity == "speed":
        case_speed = any(k in own_op for k in SPEED_KEYS)
        given = own_op if case_speed else cfg["operating"]
        key = next((k for k in SPEED_KEYS if k in given), "speed_pinion_rad_per_s")
        value = SPEED_UNITS[key][1](resolved["operating"]["speed_pinion_rad_per_s"], z)
        at = f"cases.{name}.operating" if case_speed else "operating"
        text += speed_allowance(key, z) if error else ""
        if not case_speed and "z_pinion" in own_gp:
            return f"cases.{name}.gear_pair.z_pinion={z}: with {at}.{key}={value:g}, {text}"
        return f"{at}.{key}={value:g}: {text}"
    torque = resolved["operating"]["torque_pinion_Nm"]
    if "torque_pinion_Nm" in own_op:
        return f"cases.{name}.operating.torque_pinion_Nm={torque:g}: {text}"
    if own_gp:
        return f"cases.{name}.gear_pair: with operating.torque_pinion_Nm={torque:g}, {text}"
    return f"operating.torque_pinion_Nm={torque:g}: {text}"


def _coating_line(cfg: dict, name: str, thickness_um: float, problem: str) -> str:
    if "thickness_um" in _own(cfg, name, "coating"):
        return f"cases.{name}.coating.thickness_um={thickness_um:g}: {problem}"
    if _own(cfg, name, "gear_pair"):
        return f"cases.{name}.gear_pair: with coating.thickness_um={thickness_um:g}, {problem}"
    return f"coating.thickness_um={thickness_um:g}: {problem}"


_FE_SETTING_M = re.compile(r"\bsettings\.(\w+)_m=([-+0-9.eE]+)")
_FE_THICKNESS_M = re.compile(r"\bcoating\.thickness_m=([-+0-9.eE]+)")
_FE_LENGTH_M = re.compile(r"([-+]?[0-9.]+(?:[eE][-+]?[0-9]+)?) m\b")


def _fe_line(cfg: dict, name: str, problem: str) -> str:
    """An FE plan-time problem (:func:`.stiffness_models.check_fe_case`, in SI and the FE settings' names)
    in the config's keys and units (``coating.thickness_um=2``, ``stiffness.fe.contact_size_um=12``), under
    the case if it sets one of the keys named (or its gear pair), else once, under the base keys."""
    text = _FE_SETTING_M.sub(lambda m: f"stiffness.fe.{m.group(1)}_um={float(m.group(2)) * 1e6:.6g}", problem)
    text = _FE_THICKNESS_M.sub(lambda m: f"coating.thickness_um={float(m.group(1)) * 1e6:.6g}", text)
    text = text.replace("settings.", "stiffness.fe.")
    text = _FE_LENGTH_M.sub(lambda m: f"{float(m.group(1)) * 1e6:.3g} µm", text)
    override = cfg["cases"][name]
    named = re.findall(r"\b(coating|stiffness\.fe)\.(\w+)=", text)
    own = any(key in (override.get("coating") or {} if section == "coating"
                      else (override.get("stiffness") or {}).get("fe") or {}) for section, key in named)
    own = own or bool(_own(cfg, name, "gear_pair")) or "model" in (override.get("stiffness") or {})
    return f"cases.{name}: {text}" if own else text


def _mesh_model_warnings(cfg: dict, name: str, dyn: dict) -> list[str]:
    """Keys the case's mesh model ignores: per_pair_sine_ste without per_pair, the sine STE's amplitude and
    phase under per_pair without it (named where the case sets them; the base's defaults are not a choice)."""
    own = _own(cfg, name, "dynamics")
    per_pair = dyn.get("mesh_model", "paper") == "per_pair"
    if not per_pair and "per_pair_sine_ste" in dyn:
        at = f"cases.{name}.dynamics" if "per_pair_sine_ste" in own else "dynamics"
        value = str(dyn["per_pair_sine_ste"]).lower()
        return [f"{at}.per_pair_sine_ste={value}: applies only with dynamics.mesh_model=per_pair; "
                "ignored"]
    if per_pair and not dyn.get("per_pair_sine_ste", False):
        keys = [k for k in ("ste_amplitude_um", "ste_phase_deg") if k in own]
        if keys:
            return [f"cases.{name}.dynamics.{k}={own[k]:g}: the per-pair mesh model has no sine STE unless "
                    "dynamics.per_pair_sine_ste=true; ignored" for k in keys]
    return []


def _steady_part_problems(cfg: dict, name: str, resolved: dict) -> list[str]:
    """The analysis drops ceil(transient_fraction x span) whole mesh periods (analysis.steady.trim_transient);
    at least one must be left, or the analyse job would fail."""
    import math

    from .limits import span_mesh_periods

    n_total = span_mesh_periods(resolved)
    fraction = resolved["analysis"]["transient_fraction"]
    drop = math.ceil(fraction * n_total - 1e-9)
    if drop < n_total:
        return []
    own = "transient_fraction" in _own(cfg, name, "analysis") or "span_mesh_periods" in _own(cfg, name, "solver")
    return [f"{f'cases.{name}.' if own else ''}analysis.transient_fraction={fraction:g}: with solver.span_mesh_periods="
            f"{n_total} it drops {drop} of the {n_total} whole mesh periods and leaves no steady part to analyse; "
            f"lower it or raise span_mesh_periods"]


def _check_buildable(plans: dict[str, CasePlan], cfg: dict, base_dir: Path) -> tuple[list[str], list[str]]:
    """(errors, warnings): geometry that meshes, valid operating points, bounded sizes, coatings thinner than
    the teeth, tables that validate. Each is named by the key the user wrote: a problem of a base section
    that no case overrides is reported once, under the base key."""
    from .limits import check_face_width, check_response_size, coating_thickness_problem, operating_point_problems

    problems, warnings, geometries, seen_tables = [], [], {}, set()
    for name, plan in plans.items():
        gp = plan.resolved["gear_pair"]
        own = _own(cfg, name, "gear_pair")
        wide = check_face_width(f"cases.{name}.gear_pair" if {"face_width_mm", "module_mm"} & set(own)
                                else "gear_pair", gp)  # the key the user wrote: the case's, or the base's
        if wide:
            problems.append(wide)
            continue
        key = canonical_json(gp)
        if key not in geometries:
            # a pair the case does not touch is the base's: named by the base key the user wrote
            geometries[key] = _check_geometry(f"cases.{name}.gear_pair" if own else "gear_pair", gp, set(own))
            if geometries[key][1]:
                problems.append(geometries[key][1])
        if geometries[key][0] is None:
            continue
        geom, outlines = geometries[key][0]
        per_pair = plan.resolved["dynamics"].get("mesh_model", "paper") == "per_pair"
        if gp.get("modifications"):
            from .convert_modifications import check_modifications, check_per_pair

            where = f"cases.{name}.gear_pair" if "modifications" in own else "gear_pair"
            problem = check_modifications(where, gp, geom)
            if problem is None and per_pair:
                problem = check_per_pair(where, gp, geom)
            fe_table = plan.stiffness_params["stiffness"]["model"] == "fe" and not plan.ingested
            line = problem or (
                f"{where}.modifications: the FE table carries each pair's own stiffness on the flanks as made; the "
                "per-pair dynamics takes the modifications as each pair's no-load separation" if per_pair and fe_table
                else f"{where}.modifications: the built-in stiffness table is the sharp pair's; the per-pair dynamics "
                "takes them as each pair's no-load separation" if per_pair else
                f"{where}.modifications: in this version they enter the loaded tooth contact analysis (snakemake -j2 "
                "ltca) and the FE stiffness table (stiffness.model = fe); the built-in stiffness table is the sharp "
                "pair's, and the paper's mesh model ignores them (dynamics.mesh_model: per_pair uses them)")
            # a base section's modifications are reported once, under the base key
            if line not in (problems if problem else warnings):
                (problems if problem else warnings).append(line)
        warnings += _mesh_model_warnings(cfg, name, plan.resolved["dynamics"])
        found, warns = operating_point_problems(plan.resolved, geom.base_radius_pinion_m)
        errors = [_operating_line(cfg, name, plan.resolved, q, t, True) for q, t in found]
        warnings += [_operating_line(cfg, name, plan.resolved, q, t, False) for q, t in warns]
        solver = _own(cfg, name, "solver")
        own_span = {"span_mesh_periods", "samples_per_mesh_period"} & set(solver) or (
            plan.resolved["solver"]["span_mesh_periods"] is None and "z_pinion" in own)
        errors += check_response_size(f"cases.{name}" if own_span else "", plan.resolved, cfg["limits"])
        errors += _steady_part_problems(cfg, name, plan.resolved)
        coating = plan.stiffness_params["coating"]  # None: uncoated (E_c = E_s or no thickness)
        if coating is not None and not plan.ingested:
            thick = coating_thickness_problem(coating["thickness_um"], outlines)
            if thick:
                errors.append(_coating_line(cfg, name, coating["thickness_um"], thick))
        if plan.ingested and plan.resolved["coating"].get("strength"):
            # a strength asks for the coating's stresses and safety factors; a table has no stress model
            own_strength = "strength" in _own(cfg, name, "coating")
            table_at = f"cases.{name}.stiffness_table" if cfg["cases"][name].get("stiffness_table") is not None \
                else "stiffness_table"
            errors.append(f"{f'cases.{name}.' if own_strength else ''}coating.strength: case {name!r} takes its "
                          f"stiffness from an ingested table ({table_at}), which has no stress model: no stresses or "
                          "safety factors for it (docs/stresses.md); remove the strength or the table")
        problems += errors
        if plan.ingested and plan.stiffness_key not in seen_tables and not errors:
            seen_tables.add(plan.stiffness_key)
            from ..stiffness.table import StiffnessTableError
            from .stiffness_models import stiffness_table

            try:
                stiffness_table(plan.stiffness_params, base_dir)
            except (StiffnessTableError, ValueError, OSError) as exc:
                own_table = cfg["cases"][name].get("stiffness_table") is not None
                problems.append(f"{f'cases.{name}.' if own_table else ''}stiffness_table: {exc}")
        if plan.stiffness_params["stiffness"]["model"] == "fe" and not plan.ingested and not errors:
            from .stiffness_models import check_fe_case

            where = f"cases.{name}.gear_pair" if "modifications" in _own(cfg, name, "gear_pair") else "gear_pair"
            problem = check_fe_case(plan.stiffness_params, geom, where, name)
            if problem:
                # a modification the FE mesh cannot carry is named by its own key (check_fe_case); the rest here
                problems.append(problem if problem.startswith(f"{where}.modifications.") else _fe_line(cfg, name, problem))
    return list(dict.fromkeys(problems)), list(dict.fromkeys(warnings))


def _plan_cases(cfg: dict, base_dir: Path) -> tuple[dict[str, CasePlan], list[str]]:
    problems, plans = [], {}
    for name in cfg["cases"]:
        try:
            plans[name] = plan_case(name, cfg, base_dir)
        except ConfigError as exc:
            problems += str(exc).split("\n  ")
    problems = list(dict.fromkeys(problems))  # a problem of the base config is reported once, not per case
    warnings = []
    if not problems:
        errors, warnings = _check_buildable(plans, cfg, base_dir)
        problems += errors
    if problems:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(problems))
    return plans, warnings


def plan_cases(cfg: dict, base_dir: Path = Path(".")) -> dict[str, CasePlan]:
    """Every case's plan; ConfigError lists every problem of every case at once."""
    return _plan_cases(cfg, base_dir)[0]


@dataclass(frozen=True)
class SweepPlan:
    """The sweeps of one config section: specs with defaults, batches by key, chunks by sweep."""

    specs: dict = field(default_factory=dict)  # name -> spec with defaults (brute-force sweeps)
    batches: dict = field(default_factory=dict)  # batch key -> SweepBatch (identical physics shares one)
    chunks: dict = field(default_factory=dict)  # name -> [chunk dicts, in order]
    # continuation sweeps (method: continuation), kept apart: they have runs, not batches
    continuation: dict = field(default_factory=dict)  # name -> spec with defaults
    continuation_jobs: dict = field(default_factory=dict)  # run key -> job (identical physics shares one)
    continuation_runs: dict = field(default_factory=dict)  # name -> [{key, case, coating_E_GPa}, in order]


def with_defaults(name: str, spec: dict, where: str = "sweeps", limits: dict | None = None) -> dict:
    """A sweep spec with the schema's defaults filled and checked, by its method
    (:func:`.sweeps.brute_force_defaults` or :func:`.continuation.continuation_defaults`)."""
    props = load_schema()["$defs"]["sweep"]["properties"]
    defaults = continuation_defaults if is_continuation(spec) else brute_force_defaults
    return defaults(name, spec, props, where, limits)


def plan_sweeps(cfg: dict, plans: dict, section: str = "sweeps") -> SweepPlan:
    """All sweeps of a config section; ConfigError lists every problem."""
    out = SweepPlan()
    problems = []
    for name, spec in sorted(cfg.get(section, {}).items()):
        shape = sweep_shape_problems(f"{section}.{name}", spec)
        if shape:
            problems += shape
            continue
        if is_continuation(spec):
            try:
                full = with_defaults(name, spec, section, cfg.get("limits"))
                friction = sweep_friction_problems(f"{section}.{name}", full, plans)
                if friction:
                    problems += friction
                    continue
                jobs, runs = plan_continuation(name, full, plans, section)
            except ConfigError as exc:
                problems.append(str(exc))
                continue
            errors = check_compare_with(name, full, section, cfg)
            errors += sweep_point_problems(f"{section}.{name}", full, plans)
            if errors:
                problems += errors
                continue
            out.continuation[name] = full
            out.continuation_jobs.update(jobs)
            out.continuation_runs[name] = runs
            continue
        try:
            full = with_defaults(name, spec, section, cfg.get("limits"))
            friction = sweep_friction_problems(f"{section}.{name}", full, plans)
            if friction:
                problems += friction
                continue
            sweep_batches, sweep_chunks = plan_sweep(name, full, plans)
        except ConfigError as exc:
            problems.append(str(exc))
            continue
        errors = sweep_resolution_problems(f"{section}.{name}", full)
        errors = errors or sweep_point_problems(f"{section}.{name}", full, plans)
        errors += sweep_response_problems(f"{section}.{name}", full, cfg["limits"])
        errors += check_uncoated_column(f"{section}.{name}", full, plans)
        if errors:
            problems += errors
            continue
        out.specs[name] = full
        out.batches.update({b.key: b for b in sweep_batches})
        out.chunks[name] = [c.as_dict() for c in sweep_chunks]
    if problems:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(problems))
    return out


#: The swept parameters that set each quantity a point is checked for (the first one swept is named).
_SETS = {"speed": ("mesh_frequency_Hz",), "torque": ("torque_pinion_Nm",),
         "coating": ("coating_thickness_um", "coating_E_GPa")}


def sweep_point_problems(where: str, spec: dict, plans: dict) -> list[str]:
    """Every point of a sweep resolved as a case and checked as one, for each of its cases: the operating
    limits (mesh frequency, line load) and the coating against the teeth, as :func:`_check_buildable` checks
    a case. The first problem of a sweep, in one line naming the point and the parameter it sets
    (``sweeps.s: point 4 torque_pinion_Nm = 4000: nominal line load … above 5000 N/mm``); a continuation
    is checked at its start and stop (what it follows is monotone between) and each coating_E_GPa_values.
    Schema ranges are :func:`.sweep_spec.grid_problems`'."""
    import itertools

    from .keys import is_uncoated
    from .limits import coating_thickness_problem, operating_point_problems

    if is_continuation(spec):
        axes = [[(spec["parameter"], key, spec[key]) for key in ("start", "stop")]]
        if spec.get("coating_E_GPa_values"):
            axes.append([("coating_E_GPa", f"coating_E_GPa_values point {i}", float(v))
                         for i, v in enumerate(spec["coating_E_GPa_values"], 1)])
    else:
        axes = [[(spec[f"parameter{s}"], f"point {i}", v) for i, v in enumerate(sweep_values(spec, s), 1)]
                for s in ("", "_y") if f"parameter{s}" in spec]
    coating_axes = [points[0][0] for points in axes if points[0][0].startswith("coating_")]
    for case in spec["cases"]:
        if plans[case].ingested and coating_axes:
            return [f"{where}: case {case!r} takes its stiffness from a table (cases.{case}.stiffness_table), "
                    f"which has no coating in it: every {coating_axes[0]} of the sweep would be the same point"]
    for case in spec["cases"]:
        plan = plans[case]
        built = _check_geometry("", plan.resolved["gear_pair"])[0]  # cases are planned: it builds
        geom, outlines = built
        for point in itertools.product(*axes):
            resolved = plan.resolved
            for parameter, _, value in point:
                resolved = apply_parameter(resolved, parameter, value)
            found = operating_point_problems(resolved, geom.base_radius_pinion_m)[0]
            thickness = resolved["coating"]["thickness_um"]
            if not plan.ingested and not is_uncoated(resolved):
                problem = coating_thickness_problem(thickness, outlines)
                if problem:
                    found.append(("coating", problem))
            for quantity, text in found:
                named = sorted((p for p in point if p[0] in _SETS[quantity]), key=lambda p: _SETS[quantity].index(p[0]))
                parameter, label, value = named[0] if named else point[0]
                if quantity == "coating" and parameter != "coating_thickness_um":
                    text = f"with coating.thickness_um = {thickness:g} of case {case!r}, {text}"
                elif not named:
                    text = f"case {case!r}: {text}"
                return [f"{where}: {label} {parameter} = {value:g}: {text}"]
    return []


def sweep_friction_problems(where: str, spec: dict, plans: dict) -> list[str]:
    """The friction of a sweep's points, checked as a case's (:func:`.convert_friction.friction_problems`): the
    sweep's own ``friction`` block, and a swept ``friction_coating_factor`` with no block to set it in. (A swept
    ``friction_coefficient`` of a lubricated case is not refused: its points are one physics, which the
    sweep stage computes once, and a base-section model must not refuse the shipped sweeps.)"""
    from .sweep_spec import FRICTION_BLOCK_PARAMETERS

    if any(c not in plans for c in spec["cases"]):
        return []  # the sweep's planner names the unknown case
    block = spec.get("friction")
    out = []
    if block is not None:
        for case in spec["cases"]:
            dyn = plans[case].resolved["dynamics"]
            found = friction_problems(f"{where}.friction", block, True, plans[case].friction_source[1],
                                      dyn.get("mesh_model", "paper"))
            out += [p for p in found if p not in out]
    swept = [spec[f"parameter{s}"] for s in ("", "_y") if f"parameter{s}" in spec]
    for case in spec["cases"]:
        written = block if block is not None else plans[case].friction_source[0]
        for axis, parameter in zip(("parameter", "parameter_y"), swept):
            if parameter in FRICTION_BLOCK_PARAMETERS and written is None:
                out.append(f"{where}.{axis}={parameter}: case {case!r} has no dynamics.friction block to set "
                           f"{FRICTION_BLOCK_PARAMETERS[parameter]} in; give the sweep one ({where}.friction) or "
                           f"the case")
    return out


def sweep_shape_problems(where: str, spec: dict) -> list[str]:
    """What makes a sweep's gathered table ambiguous, refused before it is planned: a case given twice in
    ``cases`` (its rows would be gathered twice, and a map's figure refuses two rows at one grid point)
    and a map whose two axes set the same parameter (the second would overwrite the first)."""
    out = []
    cases = spec.get("cases") or []
    for i, case in enumerate(cases):
        if case in cases[:i]:
            out.append(f"{where}.cases: case {case!r} is given twice (as item {cases.index(case) + 1} and "
                       f"{i + 1}); give each case once")
            break
    if spec.get("parameter_y") is not None and spec.get("parameter_y") == spec.get("parameter"):
        out.append(f"{where}.parameter_y: {spec['parameter_y']} is the parameter of the x axis too; a map varies "
                   f"two different parameters")
    return out


def sweep_resolution_problems(where: str, spec: dict) -> list[str]:
    """Two points of an axis that are one value to 12 decimals (a step below the values' resolution, or
    values that differ by rounding only): they would be one point computed twice and drawn as two."""
    out = []
    for suffix in ("", "_y"):
        if f"parameter{suffix}" not in spec:
            continue
        first = {}
        for i, v in enumerate(sweep_values(spec, suffix), 1):
            key = round(v, 12)
            if key in first:
                given = f"values{suffix}" if f"values{suffix}" in spec else f"step{suffix}"
                out.append(f"{where}.{given}: points {first[key]} and {i} of {spec[f'parameter{suffix}']} are both "
                           f"{v:.12g} to 12 decimals, one point; " + ("use a coarser step" if given.startswith("step")
                                                                       else "give each value once"))
                break
            first[key] = i
    return out


def sweep_response_problems(where: str, spec: dict, limits: dict) -> list[str]:
    """A brute-force sweep point simulates span_mesh_periods x samples_per_mesh_period samples, held to the
    budget of a case's response (``limits.max_response_MB``)."""
    from .limits import RESPONSE_COLUMNS

    span, spp = spec["span_mesh_periods"], spec["samples_per_mesh_period"]
    rows = span * spp + 1
    mb = rows * RESPONSE_COLUMNS * 8 / 1e6
    if mb <= limits["max_response_MB"]:
        return []
    return [f"{where}.span_mesh_periods={span}: with samples_per_mesh_period={spp} each point would simulate "
            f"{rows:.4g} samples ({mb:.4g} MB), above limits.max_response_MB={limits['max_response_MB']:g}; lower "
            f"span_mesh_periods or samples_per_mesh_period, or raise the limit"]


def check_uncoated_column(where: str, spec: dict, plans: dict) -> list[str]:
    """A coating-modulus map's grid must hold E_c = E_s (within 1 %): its change figure draws
    every point against that column (figures.sweeps.change_against_uncoated_pct), so a grid
    without it would compute every point and then fail in the figures job."""
    if spec.get("parameter") != "coating_E_GPa" or "parameter_y" not in spec:
        return []
    e_s = float(plans[spec["cases"][0]].resolved["substrate"]["E_GPa"])
    xs = sweep_values(spec)
    if any(abs(x - e_s) <= 0.01 * e_s for x in xs):
        return []
    shown = ", ".join(f"{x:g}" for x in xs[:8]) + (", ..." if len(xs) > 8 else "")
    return [f"{where}: the coating-modulus axis ({shown} GPa) must include the substrate modulus "
            f"E_s = {e_s:g} GPa (the uncoated pair, the reference of the map's change figure)"]


@dataclass(frozen=True)
class WorkflowPlan:
    """Everything the workflow needs, resolved once: cases, stage specs by key, sweeps."""

    config: dict
    cases: dict  # name -> CasePlan, sorted by name
    sweeps: dict  # section ('sweeps' | 'sweeps_full') -> SweepPlan
    stiffness: dict = field(default_factory=dict)  # key -> params
    dynamics: dict = field(default_factory=dict)
    analysis: dict = field(default_factory=dict)
    names_by_key: dict = field(default_factory=dict)  # stage key -> "case, case"
    warnings: tuple = ()  # plausible but unusual values, one line each
    fe_twins: dict = field(default_factory=dict)  # twin name -> CasePlan: the coating series on FE stiffness

    @property
    def reference(self) -> CasePlan:
        return self.cases[self.config["reference_case"]]

    def coating_series(self) -> dict:
        """The cases the paper's E_c trends are judged on, and why any other case is left out.

        A member differs from the reference case only in the coating modulus, has a
        built-in (model) stiffness, and a modulus no other member has (of cases with the
        same modulus the reference, or else the first by name, is kept). Returns
        ``{"cases": [names by E_c], "E_c_GPa": [...], "left_out": {name: reason}}``.
        """
        further = {n for s in self.further_series().values() for n in s["cases"]}
        return without_notes_for(coating_series(self.cases, self.config["reference_case"]), further)

    def further_series(self) -> dict:
        """Coating series beside the paper's (:func:`further_series`): reference name -> series."""
        return further_series(self.cases, self.config["reference_case"])

    def paper_group(self) -> list[str]:
        """The cases the paper's figures draw: every case but the members of a further series."""
        members = {n for series in self.further_series().values() for n in series["cases"]}
        return [n for n in self.cases if n not in members]


def _without_modulus(resolved: dict) -> str:
    rest = {k: v for k, v in resolved.items() if k != "coating"}
    rest["coating"] = {k: v for k, v in resolved["coating"].items() if k != "E_GPa"}
    return canonical_json(rest)


def without_notes_for(series: dict, members: set) -> dict:
    """``series`` without the left-out notes of ``members``: the cases (or FE twins) of a further series, which
    are judged in their own series, so no note says they are left out of this one."""
    return {**series, "left_out": {n: why for n, why in series["left_out"].items() if n not in members}}


def coating_series(cases: dict, reference: str) -> dict:
    """See :meth:`WorkflowPlan.coating_series`."""
    ref = cases[reference]
    base = _without_modulus(ref.resolved)
    members, left_out = {}, {}
    for name in [reference] + sorted(n for n in cases if n != reference):
        p = cases[name]
        e = p.resolved["coating"]["E_GPa"]
        if p.ingested:
            left_out[name] = "its stiffness is an ingested table, which carries no coating model"
        elif _without_modulus(p.resolved) != base:
            left_out[name] = f"it differs from the reference case {reference!r} in more than the coating modulus"
        elif e in members:
            left_out[name] = f"case {members[e]!r} already has E_c = {e:g} GPa"
        else:
            members[e] = name
    order = sorted(members)
    return {"cases": [members[e] for e in order], "E_c_GPa": order, "left_out": left_out}


def further_series(cases: dict, reference: str) -> dict:
    """Coating series beside the paper's: each group of cases that differ from one another only in the
    coating modulus, have a built-in stiffness, are not the reference case's group, and hold an uncoated
    case (E_c = E_s) and at least one coated one. The shipped config has one, the pair as made
    (``modified_*``: tip roundings, tip relief and the per-pair mesh force). Its uncoated case is its
    reference: the coating's effect is judged against the same pair uncoated, never against the paper's.
    Returns ``{reference: {"cases": [names by E_c], "E_c_GPa": [...]}}``, sorted by reference name."""
    paper = _without_modulus(cases[reference].resolved)
    groups: dict[str, list[str]] = {}
    for name in sorted(cases):
        p = cases[name]
        if p.ingested or p.resolved["stiffness"]["model"] != "builtin":
            continue
        key = _without_modulus(p.resolved)
        if key != paper:
            groups.setdefault(key, []).append(name)
    out = {}
    for names in groups.values():
        e_s = cases[names[0]].resolved["substrate"]["E_GPa"]
        uncoated = [n for n in names if cases[n].resolved["coating"]["E_GPa"] == e_s]
        if not uncoated:
            continue
        series = coating_series({n: cases[n] for n in names}, uncoated[0])
        if len(series["cases"]) >= 2:
            out[uncoated[0]] = {"cases": series["cases"], "E_c_GPa": series["E_c_GPa"]}
    return dict(sorted(out.items()))


#: Suffix of an FE twin's name: the case with ``stiffness.model: fe`` (:func:`plan_fe_twins`).
FE_TWIN_SUFFIX = "@fe"


def plan_fe_twins(cfg: dict, cases: dict, reference: str, base_dir: Path = Path(".")) -> dict[str, CasePlan]:
    """The coating series again with the FE stiffness model: one twin per member, ``<name>@fe``, of the paper's
    series and of every further series (:func:`further_series`).

    Computed only by ``snakemake -j2 fe_validation``, so that the report can judge every claim under
    both stiffness models (report/claims.py :func:`~coatgear.report.claims.merge_model_verdicts`).
    A twin is its case with ``stiffness.model: fe`` and nothing else changed; an empty dict when the
    series already uses the FE model (its claims are then FE claims) or has fewer than two members.
    Its FE mesh is checked when the FE validation is planned to run (``check_fe_twins``), not here:
    a plain ``all`` never builds it.
    """
    series = coating_series(cases, reference)["cases"]
    if len(series) < 2 or any(cases[n].resolved["stiffness"]["model"] == "fe" for n in series):
        series = []
    # and each further series (the pair as made): the comparison of the two stiffness models on real tips
    series += [n for s in further_series(cases, reference).values() for n in s["cases"]]
    twins = {}
    for name in series:
        twin = f"{name}{FE_TWIN_SUFFIX}"
        entry = deep_merge(cfg["cases"][name], {"stiffness": {"model": "fe"},
                                                 "label": f"{cases[name].label}, FE stiffness"})
        twins[twin] = plan_case(twin, {**cfg, "cases": {**cfg["cases"], twin: entry}}, base_dir)
    return twins


def check_fe_twins(twins: dict[str, CasePlan]) -> list[str]:
    """Plan-time problems of the FE twins' FE tables (layer against the mesh, element budget, the
    refined mesh of the uncertainty estimate), one line each, named by the case the twin copies."""
    from ..geometry import mesh_geometry
    from .stiffness_models import check_fe_case

    problems = []
    for name, p in twins.items():
        geom = mesh_geometry(gear_pair_spec(p.resolved["gear_pair"]))
        problem = check_fe_case(p.stiffness_params, geom, case=name.removesuffix(FE_TWIN_SUFFIX))
        if problem:
            problems.append(f"fe_validation (the FE twin of case {name.removesuffix(FE_TWIN_SUFFIX)!r}): {problem}")
    return problems


def plan_workflow(cfg: dict, base_dir: Path = Path(".")) -> WorkflowPlan:
    """The whole plan of a validated configuration (ConfigError lists every problem)."""
    from .limits import check_job_count

    cases, warnings = _plan_cases(cfg, base_dir)
    cases = dict(sorted(cases.items()))
    problems, sweeps = [], {}
    for section in ("sweeps", "sweeps_full"):
        try:
            sweeps[section] = plan_sweeps(cfg, cases, section)
        except ConfigError as exc:
            problems.append(str(exc).removeprefix("invalid configuration:\n  "))
    if not problems:
        problems += check_job_count(cfg, cases, sweeps)
    if problems:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(problems))
    twins = plan_fe_twins(cfg, cases, cfg["reference_case"], base_dir)
    every = {**cases, **twins}  # a twin's keyed jobs run only when the FE validation asks for them
    names: dict[str, list[str]] = {}
    for name, p in every.items():
        for key in (p.stiffness_key, p.dynamics_key, p.analysis_key):
            names.setdefault(key, []).append(name)
    return WorkflowPlan(
        config=cfg, cases=cases, sweeps=sweeps,
        stiffness={p.stiffness_key: p.stiffness_params for p in every.values()},
        dynamics={p.dynamics_key: p.dynamics_params for p in every.values()},
        analysis={p.analysis_key: p.analysis_params for p in every.values()},
        names_by_key={k: ", ".join(v) for k, v in names.items()},
        warnings=tuple(warnings),
        fe_twins=twins,
    )
