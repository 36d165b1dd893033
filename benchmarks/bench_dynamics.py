"""Benchmark: coatgear's numba Dormand–Prince against scipy's RK45 on the same model.

Prints, for the paper's operating point with the built-in uncoated stiffness
(or a smooth synthetic table with --synthetic): wall time per case after
compilation, scipy ``solve_ivp`` RK45 with a plain-Python right-hand side at the
same tolerance over the same span, their ratio, both errors against a tight
DOP853 reference, and right-hand-side evaluations. Then the full paper span
(2 s, 800 mesh periods) for coatgear alone: ``simulate`` (no statistics) and
``run`` with the exact per-period statistics over the last half (what a case's
analysis window needs) and over all periods. Times are the best of several runs
(wall clock and process CPU time: the machine may be shared).

    python benchmarks/bench_dynamics.py [--periods 40] [--rtol 1e-6] [--synthetic]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from coatgear.dynamics import DynamicsParams, SolverSettings, simulate
from coatgear.dynamics.params import P_ATOL_V, P_ATOL_X, pack
try:
    from coatgear.dynamics.reference import ReferenceModel
except ImportError:  # moved next to the tests
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
    from reference_integrator import ReferenceModel
from coatgear.dynamics.simulate import run, static_initial_state
from coatgear.geometry import GearPairSpec, mesh_geometry
from coatgear.stiffness.table import table_from_pair_curve


def stiffness_table(geom, synthetic: bool):
    if not synthetic:
        try:
            from coatgear.stiffness.builtin import BuiltinStiffnessSettings, Material, builtin_stiffness_table
            table, _ = builtin_stiffness_table(geom, Material(210e9, 0.3), None, 60.0, BuiltinStiffnessSettings())
            return table, "built-in uncoated"
        except ImportError:
            pass
    s = np.linspace(geom.s_start_m, geom.s_end_m, 400)
    x = (s - geom.s_start_m) / (geom.s_end_m - geom.s_start_m)
    return table_from_pair_curve(geom, s, 2e8 + 1.2e8 * np.sin(np.pi * x), 360), "synthetic"


def best_of(n, fn):
    best = np.inf
    for _ in range(n):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def best_cpu_of(n, fn):
    best = np.inf
    for _ in range(n):
        t0 = time.process_time()
        fn()
        best = min(best, time.process_time() - t0)
    return best


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--periods", type=int, default=40, help="mesh periods of the side-by-side span")
    ap.add_argument("--rtol", type=float, default=SolverSettings().rtol)
    ap.add_argument("--synthetic", action="store_true")
    args = ap.parse_args()

    geom = mesh_geometry(GearPairSpec())
    table, source = stiffness_table(geom, args.synthetic)
    params = DynamicsParams()
    solver = SolverSettings(span_mesh_periods=args.periods, rtol=args.rtol)
    t0 = time.perf_counter()
    simulate(table, geom, params, SolverSettings(span_mesh_periods=4))
    first_call = time.perf_counter() - t0

    t_cg, (resp, meta) = best_of(5, lambda: simulate(table, geom, params, solver))
    p, _ = pack(geom, params, solver, table)
    y0 = static_initial_state(p, float(table["k_mesh_N_per_m"].mean()), params)
    t_eval = resp["t_s"].to_numpy()
    atol = np.r_[[p[P_ATOL_X]] * 5, [p[P_ATOL_V]] * 5]

    ref_model = ReferenceModel(table, geom, params)
    ref = ref_model.solve(y0, t_eval[-1], t_eval, method="DOP853", rtol=1e-12, atol=atol * 1e-6)
    rk45_model = ReferenceModel(table, geom, params)
    t0 = time.perf_counter()
    rk45 = rk45_model.solve(y0, t_eval[-1], t_eval, method="RK45", rtol=args.rtol, atol=atol)
    t_rk45 = time.perf_counter() - t0

    def dte(states):
        return states[:, 1] - states[:, 3] + states[:, 4] - resp["e_m"].to_numpy()

    d_ref = dte(ref)
    scale = np.max(np.abs(d_ref))
    err_cg = np.max(np.abs(resp["delta_m"].to_numpy() - d_ref)) / scale
    err_rk45 = np.max(np.abs(dte(rk45) - d_ref)) / scale

    print(f"stiffness table: {source}; rtol = {args.rtol:g}; span = {args.periods} mesh periods "
          f"({args.periods * meta['mesh_period_s']:.4g} s)")
    print(f"first call in this process (compile or cache load): {first_call:.2f} s")
    print(f"{'':22s}{'wall [s]':>12s}{'RHS evals':>12s}{'max rel DTE err':>18s}")
    print(f"{'coatgear (numba DP5)':22s}{t_cg:12.4f}{meta['stats']['rhs_evaluations']:12d}{err_cg:18.2e}")
    print(f"{'scipy RK45 (Python)':22s}{t_rk45:12.4f}{rk45_model.rhs_calls:12d}{err_rk45:18.2e}")
    print(f"speed-up: {t_rk45 / t_cg:.0f}x (target >= 250x)")

    full = SolverSettings(rtol=args.rtol, samples_per_mesh_period=64)
    run(table, geom, params, SolverSettings(span_mesh_periods=4), stats_from_period=0)  # compile
    t_full, (resp_full, meta_full) = best_of(5, lambda: simulate(table, geom, params, full))
    n_full = meta_full["span_mesh_periods"]
    print(f"full paper span ({n_full} mesh periods, 2 s): {t_full:.3f} s per case "
          f"(target <= 0.1 s), {meta_full['stats']['accepted_steps']} steps, "
          f"{meta_full['stats']['rhs_evaluations']} RHS evaluations")
    cpu_plain = best_cpu_of(5, lambda: simulate(table, geom, params, full))
    for label, first in (("last half", n_full // 2), ("all periods", 0)):
        t_stats, _ = best_of(5, lambda: run(table, geom, params, full, stats_from_period=first))
        cpu_stats = best_cpu_of(5, lambda: run(table, geom, params, full, stats_from_period=first))
        print(f"  with exact statistics over the {label}: {t_stats:.3f} s wall ({t_stats / t_full - 1:+.0%}), "
              f"CPU {cpu_stats:.3f} s vs {cpu_plain:.3f} s ({cpu_stats / cpu_plain - 1:+.0%})")


if __name__ == "__main__":
    main()
