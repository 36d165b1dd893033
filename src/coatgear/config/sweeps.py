"""Brute-force sweeps beyond the paper (speed, load and coating sweeps, chained points, maps): their
defaults, checks, points, batches and keys.

A sweep varies one parameter (or two, for a map) of a base case. Every point is
content-addressed like a case: its key hashes the point's resolved stiffness and
dynamics parameters (with the solver settings the sweep runs it with), the
sweep's analysis settings, the code, and — in a continuation sweep, where each
point starts from the previous point's final state — the previous point's key.
Points are run in batches (``batch_size`` points per job) so a 1,000-point sweep
is a few tens of jobs, not thousands. Running them is :mod:`coatgear.stages.sweep`;
:func:`coatgear.config.plan.plan_sweeps` gathers every sweep of a config section.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np

from .codehash import source_hash
from .keys import content_hash, dynamics_params_of, stiffness_params_of
from .schema import ConfigError
from .sweep_spec import CONTINUATION_KEYS, grid_problems, parameter_of, point_case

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
                settings_xy = [(spec["parameter"], x)] + ([(spec["parameter_y"], y)] if y is not None else [])
                resolved = point_case(base, plans[case].friction_source, settings_xy, spec.get("friction"))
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


def case_marks(spec: dict, plans: dict) -> list:
    """(x, y, label) of every configured built-in case on a design map's axes (e.g. the paper's cases)."""
    if "parameter_y" not in spec:
        return []
    return [[parameter_of(p.resolved, spec["parameter"]), parameter_of(p.resolved, spec["parameter_y"]), name]
            for name, p in sorted(plans.items()) if p.resolved["stiffness_table"] is None]


def brute_force_defaults(name: str, spec: dict, props: dict, where: str = "sweeps",
                         limits: dict | None = None) -> dict:
    """A brute-force sweep's spec with the schema's defaults (*props*) filled; checks what the schema cannot.

    The number of points is checked against ``limits.max_sweep_points`` before any
    point is listed.
    """
    from .limits import sweep_point_count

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
    problems = grid_problems(f"{where}.{name}", out)
    if problems:
        raise ConfigError("\n  ".join(problems))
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


#: The speeds of the two stiffness models' comparison on a further coating series (the pair as made),
#: when the config has no brute-force sweep ``speed`` over the mesh frequency to take them from.
SERIES_SPEED_SWEEP = {"parameter": "mesh_frequency_Hz", "start": 500.0, "step": 250.0, "stop": 10000.0,
                      "span_mesh_periods": 200, "transient_mesh_periods": 120, "samples_per_mesh_period": 256,
                      "rtol": 1e-6, "lyapunov": False, "lyapunov_periods": 100}


def series_speed_points(plans: dict, cases: list[str], sweep: dict | None) -> dict:
    """The speed points of the FE-against-built-in comparison on a further coating series
    (:mod:`coatgear.stages.series_speeds`): the mesh frequencies of ``sweep`` (the config's brute-force
    ``speed`` sweep, or :data:`SERIES_SPEED_SWEEP`), each case at each of them as a sweep point runs it
    (``point_case``, the sweep's solver and analysis settings). Returns ``{"mesh_frequency_Hz": [...],
    "cases": {case: [point, ...]}}``; a point is ``{"key", "dynamics", "settings"}``; the job pairs it with
    each stiffness table itself."""
    spec = dict(SERIES_SPEED_SWEEP)
    if sweep is not None and sweep.get("parameter") == "mesh_frequency_Hz" and "parameter_y" not in sweep:
        spec.update({k: sweep[k] for k in ("start", "step", "stop", "values", "span_mesh_periods",
                                           "transient_mesh_periods", "samples_per_mesh_period", "rtol")
                     if k in sweep})
        if "values" in sweep:
            spec.pop("start"), spec.pop("step"), spec.pop("stop")
    spec["lyapunov"] = False  # the comparison reads amplitudes; no exponent
    xs = sweep_values(spec)
    settings = {k: spec[k] for k in SWEEP_ANALYSIS_KEYS}
    out = {}
    for case in cases:
        points = []
        for x in xs:
            resolved = point_case(plans[case].resolved, plans[case].friction_source, [("mesh_frequency_Hz", x)], None)
            resolved["solver"] = point_solver(resolved, spec)
            dyn = dynamics_params_of(resolved, None)
            points.append({"key": content_hash({"dynamics": dyn, "settings": settings}), "dynamics": dyn,
                           "settings": settings})
        out[case] = points
    return {"mesh_frequency_Hz": xs, "cases": out}
