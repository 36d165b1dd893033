"""Continuation sweeps (``method: continuation``): their defaults, checks, jobs and keys.

A continuation sweep follows the periodic orbits of each of its cases from
``start`` to ``stop`` by pseudo-arclength continuation
(:func:`coatgear.dynamics.continuation.continue_case`). One job per case (and per
coating modulus of ``coating_E_GPa_values``): its key hashes the stiffness
parameters at ``start`` (and at every node of an interpolated parameter), the
dynamics parameters at ``start``, the continuation settings and the code of
:mod:`coatgear.stages.continuation`. The case's own value of the continued
parameter and its brute-force solver settings (``span_mesh_periods``,
``samples_per_mesh_period``, ``initial_state``) do not enter it: the run starts
from the static state at ``start`` and never writes a response.
:func:`coatgear.config.plan.plan_sweeps` gathers them with the brute-force sweeps.
"""

from __future__ import annotations

import copy

from .codehash import source_hash
from .convert_continuation import SETTINGS_FIELDS
from .keys import content_hash, dynamics_params_of, stiffness_params_of
from .schema import ConfigError
from .sweep_spec import BRUTE_FORCE_KEYS, RANGE_OF, apply_parameter, bound_problem, is_continuation, point_case

#: Parameters the continuation follows.
CONTINUATION_PARAMETERS = ("mesh_frequency_Hz", "torque_pinion_Nm", "coating_E_GPa")
#: The rtol of a continuation sweep unless it sets one (the corrector's 1e-7 needs it).
CONTINUATION_RTOL = 1.0e-9


def continuation_defaults(name: str, spec: dict, props: dict, where: str = "sweeps",
                          limits: dict | None = None) -> dict:
    """A continuation sweep's spec with its defaults; every problem in one ConfigError (config paths)."""
    at = f"{where}.{name}"
    problems = [f"{at}.{k}: only for method: brute_force (a continuation sweep runs from start to stop, its "
                f"step set by arclength_step)" for k in BRUTE_FORCE_KEYS if k in spec]
    out = {k: copy.deepcopy(v["default"]) for k, v in props.items()
           if "default" in v and k not in BRUTE_FORCE_KEYS}
    out["rtol"] = CONTINUATION_RTOL
    out.update({k: copy.deepcopy(v) for k, v in spec.items() if k not in BRUTE_FORCE_KEYS})
    par, lo, hi = out["parameter"], min(out["start"], out["stop"]), max(out["start"], out["stop"])
    if par not in CONTINUATION_PARAMETERS:
        problems.append(f"{at}.parameter={par}: a continuation follows one of {', '.join(CONTINUATION_PARAMETERS)}")
    if out["start"] == out["stop"]:
        problems.append(f"{at}.stop={out['stop']:g}: equal to start; a continuation needs a range")
    for key in ("start", "stop"):
        if out[key] <= 0:
            problems.append(f"{at}.{key}={out[key]:g}: must be positive ({par})")
        elif par in RANGE_OF and bound_problem(par, out[key]):
            problems.append(f"{at}.{key}={out[key]:g}: {par} {bound_problem(par, out[key])}")
    if par == "mesh_frequency_Hz":
        from .limits import MAX_MESH_FREQUENCY_HZ

        if hi > MAX_MESH_FREQUENCY_HZ:
            key = "stop" if out["stop"] == hi else "start"
            problems.append(f"{at}.{key}={hi:g}: mesh frequency above {MAX_MESH_FREQUENCY_HZ:g} Hz, outside the "
                            f"lumped model's validity")
    nodes = out.get("nodes")
    if par == "coating_E_GPa" and nodes is None:
        problems.append(f"{at}.nodes: a coating_E_GPa continuation needs nodes (GPa) covering start..stop, where "
                        f"the stiffness tables are built")
    if nodes is not None:
        if par == "mesh_frequency_Hz":
            problems.append(f"{at}.nodes: only for coating_E_GPa or torque_pinion_Nm (the mesh frequency does not "
                            f"change the stiffness table)")
        elif any(b <= a for a, b in zip(nodes, nodes[1:])):
            problems.append(f"{at}.nodes={nodes}: must increase strictly")
        elif nodes[0] > lo or nodes[-1] < hi:
            problems.append(f"{at}.nodes={nodes}: must cover start..stop = {lo:g}..{hi:g} (no extrapolation)")
    if not out["arclength_step_min"] <= out["arclength_step"] <= out["arclength_step_max"]:
        problems.append(f"{at}.arclength_step={out['arclength_step']:g}: must lie within arclength_step_min="
                        f"{out['arclength_step_min']:g} .. arclength_step_max={out['arclength_step_max']:g}")
    if out["max_period"] < out["period"]:
        problems.append(f"{at}.max_period={out['max_period']}: below period={out['period']}")
    values = out.get("coating_E_GPa_values")
    if values is not None:
        if par == "coating_E_GPa":
            problems.append(f"{at}.coating_E_GPa_values: not with parameter coating_E_GPa (it is the continued "
                            f"parameter)")
        elif len(set(values)) != len(values):
            problems.append(f"{at}.coating_E_GPa_values={values}: a modulus is given twice")
        problems += [f"{at}.coating_E_GPa_values: point {i} coating_E_GPa = {v:g}: {bound_problem('coating_E_GPa', v)}"
                     for i, v in enumerate(values, 1) if bound_problem("coating_E_GPa", v)]
    n_jobs = len(out["cases"]) * len(values or [None])
    budget = (limits or {}).get("max_jobs")
    if budget is not None and n_jobs > budget:
        problems.append(f"{at}.coating_E_GPa_values: {n_jobs} continuation runs (cases x moduli), above "
                        f"limits.max_jobs={budget}")
    if problems:
        raise ConfigError("\n  ".join(problems))
    return out


def check_compare_with(name: str, spec: dict, section: str, cfg: dict) -> list[str]:
    """The brute-force sweep ``compare_with`` names: it exists, is 1-D, follows the same parameter, shares a case."""
    other = spec.get("compare_with")
    if other is None:
        return []
    at = f"{section}.{name}.compare_with={other}"
    target_section = compare_section(name, spec, section, cfg)
    target = (cfg.get(target_section) or {}).get(other)
    if target is None:
        where = "sweeps" if section == "sweeps" else "sweeps or sweeps_full"
        return [f"{at}: no brute-force sweep of that name in {where}"]
    if is_continuation(target):
        return [f"{at}: a continuation sweep; name a brute-force sweep"]
    if "parameter_y" in target:
        return [f"{at}: a 2-D map; name a 1-D brute-force sweep"]
    if target["parameter"] != spec["parameter"]:
        return [f"{at}: it sweeps {target['parameter']}, this sweep continues {spec['parameter']}"]
    if not set(target["cases"]) & set(spec["cases"]):
        return [f"{at}: no case in common (its cases: {target['cases']})"]
    return []


def compare_section(name: str, spec: dict, section: str, cfg: dict) -> str | None:
    """The section ('sweeps' or 'sweeps_full') of the sweep ``compare_with`` names (None without one)."""
    other = spec.get("compare_with")
    if other is None:
        return None
    if section == "sweeps_full" and other in (cfg.get("sweeps_full") or {}):
        return "sweeps_full"
    return "sweeps"


def job_settings(spec: dict) -> dict:
    """What a run does besides its physics: the continued parameter, the range and the numerical settings."""
    return {"parameter": spec["parameter"], "start": spec["start"], "stop": spec["stop"],
            "period": spec["period"], "settle_mesh_periods": spec["settle_mesh_periods"],
            **{k: spec[k] for k in SETTINGS_FIELDS}}


def plan_continuation(name: str, spec: dict, plans: dict, section: str = "sweeps",
                      code: str | None = None) -> tuple[dict, list]:
    """Jobs ``{key: job}`` and runs ``[{key, case, coating_E_GPa}]`` (in order) of one continuation sweep."""
    code = code or source_hash("continuation")
    at = f"{section}.{name}"
    settings = job_settings(spec)
    par = spec["parameter"]
    jobs, runs = {}, []
    for case in spec["cases"]:
        if case not in plans:
            raise ConfigError(f"{at}.cases: no case named {case!r} (cases: {sorted(plans)})")
        table_ref = plans[case].stiffness_params["table"]
        coated = par == "coating_E_GPa" or spec.get("coating_E_GPa_values") is not None
        if table_ref is not None and coated:
            raise ConfigError(f"{at}.cases: case {case!r} has an ingested stiffness table, which carries no "
                              f"coating model to vary")
        for e in spec.get("coating_E_GPa_values") or [None]:
            base = point_case(plans[case].resolved, plans[case].friction_source,
                              [] if e is None else [("coating_E_GPa", e)], spec.get("friction"))
            resolved = apply_parameter(base, par, spec["start"])
            stiff = stiffness_params_of(resolved, table_ref)
            nodes = None
            if spec.get("nodes") is not None:
                nodes = [{"value": float(v), "stiffness_params": stiffness_params_of(
                    apply_parameter(resolved, par, v), table_ref)} for v in spec["nodes"]]
            dyn = dynamics_params_of(resolved, None)
            dyn.pop("stiffness_key")
            dyn["solver"] = {"rtol": spec["rtol"], "max_steps": resolved["solver"]["max_steps"],
                             "max_abs_delta_m": resolved["solver"]["max_abs_delta_m"]}
            key = content_hash({"stiffness": stiff, "nodes": nodes, "dynamics": dyn, "settings": settings,
                                "code": code})
            jobs[key] = {"key": key, "stiffness_params": stiff, "nodes": nodes, "dynamics": dyn,
                         "settings": settings}
            runs.append({"key": key, "case": case, "coating_E_GPa": None if e is None else float(e)})
    return jobs, runs
