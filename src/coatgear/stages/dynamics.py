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
from .store import DYNAMICS_PRODUCTS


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
    result = run(table, geom, dynamics_params(params["operating"], params["dynamics"], params["gear_pair"]),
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


def _warm_up_system():
    """A small system of the paper's pair (constant pair stiffness) to compile the kernels on."""
    import numpy as np

    from ..geometry import GearPairSpec
    from ..stiffness.table import table_from_pair_curve

    geom = mesh_geometry(GearPairSpec())
    s = np.linspace(geom.s_start_m, geom.s_end_m, 50)
    return geom, table_from_pair_curve(geom, s, np.full_like(s, 2e8), 64)


def _warm_up_models(per_pair: bool):
    """The mesh models to compile: the paper's, and with ``per_pair`` the per-pair model on a rounded and
    relieved pair (its kernels are other specialisations, each about 30 CPU-s cold)."""
    from ..dynamics import DynamicsParams
    from ..tooth_modifications import FlankModifications, PairModifications, ProfileRelief, ProfileStart, TipRounding

    models = [DynamicsParams()]
    if per_pair:
        flank = FlankModifications(tip_edge=TipRounding(0.2e-3),
                                   tip_relief=ProfileRelief(10e-6, ProfileStart("length", 3e-3), "linear"))
        models.append(DynamicsParams(mesh_model="per_pair", modifications=PairModifications(flank, flank)))
    return models


def warm_orbit_kernel(per_pair: bool = False) -> None:
    """Compile (or load) the variational kernel of the orbit shooting (used by every case analysis); with
    ``per_pair`` the per-pair model's too."""
    import numpy as np

    from ..dynamics import SolverSettings
    from ..dynamics import orbits as ob
    from ..dynamics.params import pack

    geom, table = _warm_up_system()
    for params in _warm_up_models(per_pair):
        p, curve = pack(geom, params, SolverSettings(), table)
        ob.flow(p, curve, np.zeros(10), 1, variational=True)


def warm_numba(per_pair: bool = False) -> None:
    """Compile (or load from cache) every kernel once, before jobs fan out; with ``per_pair`` (a planned case
    has ``dynamics.mesh_model: per_pair``) the per-pair model's kernels too, so that its jobs, which run two
    at a time, do not each compile them.

    The variational kernel of the orbit shooting (:func:`warm_orbit_kernel`) compiles
    in a second process meanwhile: cold, each takes about 10 s of one core, so on two
    cores the warm-up's wall time stays that of the longer one (numba compiles under the
    GIL: a thread would not overlap). On Linux that process is forked from this one, which
    has imported numba and the kernels already (a fresh interpreter would import them again,
    about 1.5 CPU-s); elsewhere it is a fresh interpreter. The two write different cache
    entries, each file atomically (numba writes to a temporary name and renames).
    """
    from ..dynamics import SolverSettings, simulate

    orbit = _start_orbit_warm_up(per_pair)
    try:
        geom, table = _warm_up_system()
        for params in _warm_up_models(per_pair):
            simulate(table, geom, params, solver=SolverSettings(span_mesh_periods=4, samples_per_mesh_period=16),
                     case="warm-up")
    finally:
        code, err = orbit()
    if code != 0:
        raise RuntimeError(f"compiling the orbit kernel failed (exit {code}):\n{err[-3000:]}")
    logger.info("  kernels compiled or loaded from the numba cache (the orbit kernel in a second process)")


def _start_orbit_warm_up(per_pair: bool = False):
    """Start :func:`warm_orbit_kernel` in a second process; a function that waits for it: (exit status, stderr)."""
    import os
    import subprocess
    import sys

    if sys.platform.startswith("linux"):
        import traceback

        from ..dynamics import orbits  # noqa: F401 (imported before the fork: the child need not)

        read_fd, write_fd = os.pipe()
        pid = os.fork()
        if pid == 0:  # the orbit kernel's process: reports a failure on the pipe, never returns
            code = 0
            try:
                os.close(read_fd)
                warm_orbit_kernel(per_pair)
            except BaseException:
                code = 1
                try:
                    os.write(write_fd, traceback.format_exc()[-3000:].encode())
                except BaseException:
                    pass
            finally:
                os._exit(code)  # the compiled code is in the cache; no teardown
        os.close(write_fd)

        def wait():
            with os.fdopen(read_fd, "rb") as pipe:
                err = pipe.read().decode(errors="replace")
            _, status = os.waitpid(pid, 0)
            return os.waitstatus_to_exitcode(status), err

        return wait
    # os._exit: the compiled code is in the cache; the interpreter's teardown would add 0.3 CPU-s
    proc = subprocess.Popen([sys.executable, "-c", "from coatgear.stages.dynamics import warm_orbit_kernel; "
                             f"warm_orbit_kernel({bool(per_pair)}); import os; os._exit(0)"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)

    def wait_proc():
        _, err = proc.communicate()
        return proc.returncode, err

    return wait_proc
