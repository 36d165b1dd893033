"""Planning of parameter sweeps beyond the paper: speed, load and coating sweeps, continuation, maps.

A sweep varies one parameter (or two, for a map) of a base case. Every point is
content-addressed like a case: its key hashes the point's resolved stiffness and
dynamics parameters (with the solver settings the sweep runs it with), the
sweep's analysis settings, the code, and — in a continuation sweep, where each
point starts from the previous point's final state — the previous point's key.
Points are run in batches (``batch_size`` points per job) so a 1,000-point sweep
is a few tens of jobs, not thousands. Running them is :mod:`coatgear.stages.sweep`.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field

import numpy as np

from .codehash import source_hash
from .convert import mesh_frequency_of, speed_for_mesh_frequency
from .plan import content_hash, dynamics_params_of, stiffness_params_of
from .schema import ConfigError, load_schema

PARAMETERS = {
    # name: (section, key) of the resolved case it overrides
    "mesh_frequency_Hz": ("operating", "speed_pinion_rad_per_s"),
    "torque_pinion_Nm": ("operating", "torque_pinion_Nm"),
    "coating_E_GPa": ("coating", "E_GPa"),
    "coating_thickness_um": ("coating", "thickness_um"),
}
# Solver settings a sweep sets for its points (the rest comes from the base case).
SWEEP_SOLVER_KEYS = ("rtol", "span_mesh_periods", "samples_per_mesh_period")
# Settings of the per-point analysis.
SWEEP_ANALYSIS_KEYS = ("transient_mesh_periods", "lyapunov", "lyapunov_periods")


def sweep_values(spec: dict, axis: str = "") -> list[float]:
    """Values of a sweep axis: ``values`` as given, or start + i·step up to stop (inclusive).

    The step form keeps existing points when a range is extended.
    """
    if f"values{axis}" in spec:
        return [float(v) for v in spec[f"values{axis}"]]
    start, step, stop = spec[f"start{axis}"], spec[f"step{axis}"], spec[f"stop{axis}"]
    n = int(np.floor((stop - start) / step + 1e-9)) + 1
    return [float(np.round(start + i * step, 12)) for i in range(n)]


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


@dataclass(frozen=True)
class SweepBatch:
    """A job: physics only, so identical physics anywhere shares one batch file."""

    key: str  # hash of the point keys (which include the chain history)
    points: tuple  # of dicts: key, stiffness_params, dynamics, settings
    continued: bool  # whether it starts from the previous batch's final state
    previous: str | None  # key of that batch

    def as_dict(self) -> dict:
        return {"key": self.key, "continued": self.continued, "points": list(self.points)}


@dataclass(frozen=True)
class SweepChunk:
    """Where a batch sits in a sweep: the labels its rows get when the sweep is gathered."""

    batch: str
    case: str
    direction: str
    labels: tuple  # of (index, index_y, value, value_y), one per point of the batch

    def as_dict(self) -> dict:
        return {"batch": self.batch, "case": self.case, "direction": self.direction,
                "labels": [list(lb) for lb in self.labels]}


def _chunk_ids(spec: dict, grid: list, continuation: bool) -> list[int]:
    """Batch number of each point of a chain.

    An independent 1-D sweep given by start/step/stop is chunked on the absolute
    grid index round(x/step), so moving start or stop changes at most the two edge
    batches; otherwise (continuation, maps, explicit values) by position in the chain.
    """
    size = spec["batch_size"]
    if not continuation and "parameter_y" not in spec and "values" not in spec:
        return [int(np.floor(np.round(x / spec["step"]) / size)) for _, x, _, _ in grid]
    return [k // size for k in range(len(grid))]


def point_solver(resolved: dict, spec: dict) -> dict:
    """The solver section a sweep point runs with: the base case's, with the sweep's settings."""
    solver = dict(resolved["solver"])
    solver.update({k: spec[k] for k in SWEEP_SOLVER_KEYS})
    solver["initial_state"] = "static"
    return solver


def plan_sweep(name: str, spec: dict, plans: dict, code: str | None = None) -> tuple[list[SweepBatch], list[SweepChunk]]:
    """Batches (jobs) and chunks (labels, in order) of one sweep."""
    code = code or source_hash("sweep")
    xs = sweep_values(spec)
    ys = sweep_values(spec, "_y") if "parameter_y" in spec else [None]
    directions = ("up", "down") if spec["continuation"] else ("none",)
    settings = {k: spec[k] for k in SWEEP_ANALYSIS_KEYS}
    batches, chunks = [], []
    for case in spec["cases"]:
        if case not in plans:
            raise ConfigError(f"sweeps.{name}.cases: no case named {case!r} (cases: {sorted(plans)})")
        base = plans[case].resolved
        for direction in directions:
            grid = [(i, x, j, y) for j, y in enumerate(ys) for i, x in enumerate(xs)]
            if direction == "down":
                grid = grid[::-1]
            points, prev_key = [], None
            for i, x, j, y in grid:
                resolved = apply_parameter(base, spec["parameter"], x)
                if y is not None:
                    resolved = apply_parameter(resolved, spec["parameter_y"], y)
                resolved["solver"] = point_solver(resolved, spec)
                stiff = stiffness_params_of(resolved, plans[case].stiffness_params["table"])
                dyn = dynamics_params_of(resolved, None)
                key = content_hash({"stiffness": stiff, "dynamics": dyn, "settings": settings, "code": code,
                                    "previous": prev_key if spec["continuation"] else None})
                points.append({"key": key, "stiffness_params": stiff, "dynamics": dyn, "settings": settings})
                prev_key = key
            ids = _chunk_ids(spec, grid, spec["continuation"])
            prev_batch = None
            for cid in sorted(set(ids), key=ids.index):
                members = [k for k, c in enumerate(ids) if c == cid]
                chunk_points = tuple(points[k] for k in members)
                bkey = content_hash([p["key"] for p in chunk_points])
                batches.append(SweepBatch(bkey, chunk_points, spec["continuation"],
                                          prev_batch if spec["continuation"] else None))
                chunks.append(SweepChunk(bkey, case, direction, tuple(
                    (grid[k][0], grid[k][2], grid[k][1], grid[k][3]) for k in members)))
                prev_batch = bkey
    return batches, chunks


def parameter_of(resolved: dict, parameter: str) -> float:
    """A case's value of a sweepable parameter, in the parameter's unit."""
    if parameter == "mesh_frequency_Hz":
        return mesh_frequency_of(resolved["operating"]["speed_pinion_rad_per_s"], resolved["gear_pair"]["z_pinion"])
    section, key = PARAMETERS[parameter]
    return float(resolved[section][key])


def case_marks(spec: dict, plans: dict) -> list:
    """(x, y, label) of every configured built-in case on a design map's axes (e.g. the paper's cases)."""
    if "parameter_y" not in spec:
        return []
    return [[parameter_of(p.resolved, spec["parameter"]), parameter_of(p.resolved, spec["parameter_y"]), name]
            for name, p in sorted(plans.items()) if p.resolved["stiffness_table"] is None]


def with_defaults(name: str, spec: dict, where: str = "sweeps", limits: dict | None = None) -> dict:
    """A sweep spec with the schema's defaults filled; checks what the schema cannot.

    A continuation sweep (``method: continuation``) gets its own defaults and checks
    (:func:`.continuation.continuation_defaults`); the checks below are the brute
    force's. The number of points is checked against ``limits.max_sweep_points`` before any
    point is listed.
    """
    from .limits import sweep_point_count

    from .continuation import CONTINUATION_KEYS, continuation_defaults, is_continuation

    props = load_schema()["$defs"]["sweep"]["properties"]
    if is_continuation(spec):
        return continuation_defaults(name, spec, props, where, limits)
    wrong = [k for k in CONTINUATION_KEYS if k in spec]
    if wrong:
        raise ConfigError("\n  ".join(f"{where}.{name}.{k}: only for method: continuation" for k in wrong))
    out = {k: copy.deepcopy(v["default"]) for k, v in props.items()
           if "default" in v and k not in CONTINUATION_KEYS and k != "method"}
    out.update(copy.deepcopy(spec))
    if "parameter_y" in out and not ("values_y" in out or all(f"{k}_y" in out for k in ("start", "step", "stop"))):
        raise ConfigError(f"{where}.{name}: parameter_y needs values_y or start_y, step_y, stop_y")
    if out["transient_mesh_periods"] >= out["span_mesh_periods"] - 10:
        raise ConfigError(f"{where}.{name}.transient_mesh_periods={out['transient_mesh_periods']}: leave at least "
                          f"10 of span_mesh_periods={out['span_mesh_periods']} for the steady part")
    n = sweep_point_count(out)
    if n == 0:
        raise ConfigError(f"{where}.{name}: the range start..stop holds no point")
    from .limits import MAX_MESH_FREQUENCY_HZ

    for suffix in ("", "_y"):
        if out.get(f"parameter{suffix}") == "mesh_frequency_Hz":
            top = max(out[f"values{suffix}"]) if f"values{suffix}" in out else out[f"stop{suffix}"]
            if top > MAX_MESH_FREQUENCY_HZ:
                key = f"values{suffix}" if f"values{suffix}" in out else f"stop{suffix}"
                raise ConfigError(f"{where}.{name}.{key}={top:g}: mesh frequency above {MAX_MESH_FREQUENCY_HZ:g} Hz, "
                                  f"outside the lumped model's validity")
    budget = (limits or {}).get("max_sweep_points")
    if budget is not None and n > budget:
        axis = "step" if "step" in out else "values"
        raise ConfigError(f"{where}.{name}.{axis}: the sweep has {n} points (cases x directions x values), above "
                          f"limits.max_sweep_points={budget}; use a coarser {axis} or a narrower range, or raise "
                          f"the limit")
    return out


def _check_points(where: str, batches: list, plans: dict, case: str) -> list[str]:
    """Operating-point errors of a sweep's points (the first per sweep: one line, not thousands)."""
    from ..geometry import mesh_geometry
    from .convert import gear_pair_spec
    from .limits import check_operating_point

    geom = mesh_geometry(gear_pair_spec(plans[case].resolved["gear_pair"]))
    for batch in batches:
        for point in batch.points:
            errors, _ = check_operating_point(where, point["dynamics"], geom.base_radius_pinion_m)
            if errors:
                return [errors[0] + " (at a point of this sweep)"]
    return []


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


def plan_sweeps(cfg: dict, plans: dict, section: str = "sweeps") -> SweepPlan:
    """All sweeps of a config section; ConfigError lists every problem."""
    out = SweepPlan()
    problems = []
    from .continuation import check_compare_with, check_continuation_points, is_continuation, plan_continuation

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
        errors = _check_points(f"{section}.{name}", sweep_batches, plans, full["cases"][0])
        if errors:
            problems += errors
            continue
        out.specs[name] = full
        out.batches.update({b.key: b for b in sweep_batches})
        out.chunks[name] = [c.as_dict() for c in sweep_chunks]
    if problems:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(problems))
    return out
