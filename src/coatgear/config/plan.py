"""The plan: resolved cases, the parameters and content key of each stage, the sweeps, the whole plan.

A case is the base configuration deep-merged with the case's overrides. Each
pipeline stage gets a *key*: a hash of everything that can change its bytes —
its resolved parameters, the keys (or file hashes) of its inputs and the hash of
the source code that runs it (:mod:`.codehash`). Outputs live under their key, so
two cases with the same physics share one result, renaming a case recomputes
nothing and a code change recomputes only the stages it touches.

Planning also checks, before any job runs, what can be checked without
computing: the torque balance, that the geometry meshes, that a stiffness table
reads and validates. Every problem is collected and raised at once.

This is the one module that assembles: the keys come from :mod:`.keys`, each
sweep's defaults, checks and jobs from :mod:`.sweeps` (brute force) or
:mod:`.continuation`, which import neither this module nor each other.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from ..io import canonical_json, file_sha256
from .continuation import check_compare_with, check_continuation_points, continuation_defaults, plan_continuation
from .convert import balanced_torque_gear_Nm, gear_pair_spec
from .convert_operating import resolve_operating, speed_keys_problem
from .keys import dynamics_params_of, stage_key, stiffness_params_of
from .schema import BASE_SECTIONS, ConfigError, deep_merge, file_kind, load_schema
from .sweep_spec import is_continuation
from .sweeps import brute_force_defaults, check_points, plan_sweep, sweep_values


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

    @property
    def ingested(self) -> bool:
        return self.resolved["stiffness_table"] is not None

    def key(self, stage: str) -> str:
        return {"stiffness": self.stiffness_key, "dynamics": self.dynamics_key, "analysis": self.analysis_key}[stage]


def _table_ref(name: str, table: dict | None, base_dir: Path) -> dict | None:
    """The table file's identity for the stiffness key: its spec and the sha256 of its bytes."""
    if table is None:
        return None
    where = f"cases.{name}.stiffness_table.path"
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


def _check_torque(name: str, resolved: dict) -> None:
    op = resolved["operating"]
    t_g = balanced_torque_gear_Nm(op["torque_pinion_Nm"], resolved["gear_pair"])
    if abs(op["torque_gear_Nm"] - t_g) > 1e-6 * t_g:
        raise ConfigError(f"cases.{name}.operating.torque_gear_Nm={op['torque_gear_Nm']}: steady running at constant "
                          f"speed needs T_g = T_p z_g/z_p = {t_g:.6g} N m (docs/model.md)")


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
    _check_torque(name, resolved)
    stiffness_params = stiffness_params_of(resolved, _table_ref(name, resolved["stiffness_table"], base_dir))
    s_key = stage_key("stiffness", stiffness_params)
    dynamics_params = dynamics_params_of(resolved, s_key)
    d_key = stage_key("dynamics", dynamics_params)
    analysis_params = {"dynamics_key": d_key, "analysis": resolved["analysis"]}
    a_key = stage_key("analysis", analysis_params)
    return CasePlan(name, override.get("label", name), resolved, stiffness_params, s_key,
                    dynamics_params, d_key, analysis_params, a_key)


_SI_FIELD = re.compile(r"\b(\w+)_m=([-+0-9.eE]+)")
_DIAMETER = re.compile(r"\b(pinion|gear): (tip|bore) diameter ([-+0-9.eE]+) m")


def _geometry_message(where: str, exc: Exception) -> str:
    """A geometry error in config terms: ``gear_pair.tip_diameter_pinion_mm=60`` rather than SI field names."""
    text = _SI_FIELD.sub(lambda m: f"{where}.{m.group(1)}_mm={float(m.group(2)) * 1e3:g}", str(exc))
    text = _DIAMETER.sub(lambda m: f"{where}.{m.group(2)}_diameter_{m.group(1)}_mm={float(m.group(3)) * 1e3:g}:", text)
    return text if text.startswith(where) else f"{where}: {text}"


def _check_geometry(where: str, gear_pair: dict):
    """The pair's mesh geometry, or an error message: it must mesh and both teeth must generate."""
    from ..geometry import GeometryError, mesh_geometry
    from ..tooth_profile import pair_outlines

    try:
        geom = mesh_geometry(gear_pair_spec(gear_pair))
        pair_outlines(geom)
    except (GeometryError, ValueError) as exc:
        return None, _geometry_message(where, exc)
    return geom, None


def _check_buildable(plans: dict[str, CasePlan], cfg: dict, base_dir: Path) -> tuple[list[str], list[str]]:
    """(errors, warnings): geometry that meshes, valid operating points, bounded sizes, tables that validate."""
    from .limits import check_face_width, check_operating_point, check_response_size

    problems, warnings, geometries, seen_tables = [], [], {}, set()
    for name, plan in plans.items():
        gp = plan.resolved["gear_pair"]
        own = cfg["cases"][name].get("gear_pair") or {}
        wide = check_face_width(f"cases.{name}.gear_pair" if {"face_width_mm", "module_mm"} & set(own)
                                else "gear_pair", gp)  # the key the user wrote: the case's, or the base's
        if wide:
            problems.append(wide)
            continue
        key = canonical_json(gp)
        if key not in geometries:
            # a pair the case does not touch is the base's: named by the base key the user wrote
            geometries[key] = _check_geometry(f"cases.{name}.gear_pair" if own else "gear_pair", gp)
            if geometries[key][1]:
                problems.append(geometries[key][1])
        geom = geometries[key][0]
        if geom is None:
            continue
        if gp.get("modifications"):
            from .convert_modifications import check_modifications

            where = f"cases.{name}.gear_pair" if "modifications" in own else "gear_pair"
            problem = check_modifications(where, gp, geom)
            if problem:
                problems.append(problem)
            else:
                warnings.append(f"{where}.modifications: in this version they enter only the loaded tooth contact "
                                "analysis (snakemake -j2 ltca); the stiffness table and the dynamics are the sharp pair's")
        errors, warns = check_operating_point(f"cases.{name}", plan.resolved, geom.base_radius_pinion_m)
        problems += errors + check_response_size(f"cases.{name}", plan.resolved, cfg["limits"])
        warnings += warns
        if plan.ingested and plan.stiffness_key not in seen_tables and not errors:
            seen_tables.add(plan.stiffness_key)
            from ..stiffness.table import StiffnessTableError
            from .stiffness_models import stiffness_table

            try:
                stiffness_table(plan.stiffness_params, base_dir)
            except (StiffnessTableError, ValueError, OSError) as exc:
                problems.append(f"cases.{name}.stiffness_table: {exc}")
        if plan.stiffness_params["stiffness"]["model"] == "fe" and not plan.ingested and not errors:
            from .stiffness_models import check_fe_case

            problem = check_fe_case(plan.stiffness_params, geom)
            if problem:
                problems.append(f"cases.{name}: {problem}")
    return list(dict.fromkeys(problems)), warnings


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
        if is_continuation(spec):
            try:
                full = with_defaults(name, spec, section, cfg.get("limits"))
                jobs, runs = plan_continuation(name, full, plans, section)
            except ConfigError as exc:
                problems.append(str(exc))
                continue
            errors = check_compare_with(name, full, section, cfg)
            errors += check_continuation_points(f"{section}.{name}", full, plans)
            if errors:
                problems += errors
                continue
            out.continuation[name] = full
            out.continuation_jobs.update(jobs)
            out.continuation_runs[name] = runs
            continue
        try:
            full = with_defaults(name, spec, section, cfg.get("limits"))
            sweep_batches, sweep_chunks = plan_sweep(name, full, plans)
        except ConfigError as exc:
            problems.append(str(exc))
            continue
        errors = check_points(f"{section}.{name}", sweep_batches, plans, full["cases"][0])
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
        return coating_series(self.cases, self.config["reference_case"])


def _without_modulus(resolved: dict) -> str:
    rest = {k: v for k, v in resolved.items() if k != "coating"}
    rest["coating"] = {k: v for k, v in resolved["coating"].items() if k != "E_GPa"}
    return canonical_json(rest)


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
    names: dict[str, list[str]] = {}
    for name, p in cases.items():
        for key in (p.stiffness_key, p.dynamics_key, p.analysis_key):
            names.setdefault(key, []).append(name)
    return WorkflowPlan(
        config=cfg, cases=cases, sweeps=sweeps,
        stiffness={p.stiffness_key: p.stiffness_params for p in cases.values()},
        dynamics={p.dynamics_key: p.dynamics_params for p in cases.values()},
        analysis={p.analysis_key: p.analysis_params for p in cases.values()},
        names_by_key={k: ", ".join(v) for k, v in names.items()},
        warnings=tuple(warnings),
    )
