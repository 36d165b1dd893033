"""Dynamics stage: one response table per dynamics key; and the numba warm-up job."""

from __future__ import annotations

from pathlib import Path
from typing import Mapping

from .. import io
from ..config.convert import gear_pair_spec
from ..config.convert_dynamics import dynamics_params, solver_settings
from ..geometry import mesh_geometry
from ._spec import as_params
from .job import logger


DYNAMICS_PRODUCTS = ("response", "periods", "section")


def run_dynamics(spec: str | Mapping, key: str, stiffness_path: str | Path, out_paths: Mapping[str, str | Path],
                 cases: str = "") -> dict:
    """Integrate the 6-DOF model of one dynamics spec over its stiffness table; write its three tables.

    ``out_paths`` names the files of ``response`` (sampled), ``periods`` (exact
    statistics of every mesh period on the dense output) and ``section`` (the state
    at every t = n T_m). ``cases`` (names sharing this key) only names the run in
    error messages: the files carry no case name, since several cases may share them.
    """
    from ..dynamics.simulate import period_units, run

    params = as_params(spec)
    table, s_meta = io.read_table(stiffness_path)
    geom = mesh_geometry(gear_pair_spec(params["gear_pair"]))
    result = run(table, geom, dynamics_params(params["operating"], params["dynamics"]),
                 solver_settings(params["solver"]), case=cases or key, stats_from_period=0)
    meta = dict(result.meta)
    meta.update({"key": key, "params_resolved": params, "stiffness_key": s_meta.get("key")})
    meta.pop("case")
    st = meta["stats"]
    logger.info(f"  mesh frequency {meta['mesh_frequency_Hz']:.6g} Hz, {meta['span_mesh_periods']} mesh periods, "
                f"{meta['samples_per_mesh_period']} samples per period, rtol {params['solver']['rtol']:g}")
    logger.info(f"  solver: {st['accepted_steps']} accepted steps, {st['rejected_steps']} rejected, "
                f"{st['rhs_evaluations']} RHS evaluations, {st['backlash_events']} backlash events")
    tables = {"response": result.response, "periods": result.periods, "section": result.section}
    units = {"response": meta["units"], "periods": period_units(), "section": meta["units"]}
    return {name: io.write_table(tables[name], out_paths[name], {**meta, "product": name, "units": units[name]})
            for name in DYNAMICS_PRODUCTS}


def warm_numba() -> None:
    """Compile (or load from cache) every kernel once, before jobs fan out."""
    import numpy as np

    from ..dynamics import SolverSettings, simulate
    from ..geometry import GearPairSpec
    from ..stiffness.table import table_from_pair_curve

    geom = mesh_geometry(GearPairSpec())
    s = np.linspace(geom.s_start_m, geom.s_end_m, 50)
    table = table_from_pair_curve(geom, s, np.full_like(s, 2e8), 64)
    simulate(table, geom, solver=SolverSettings(span_mesh_periods=4, samples_per_mesh_period=16), case="warm-up")
    logger.info("  kernels compiled or loaded from the numba cache")
