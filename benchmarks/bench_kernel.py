"""Benchmark: the production kernel against the floor, a minimal Dormand–Prince of the same equations.

The floor (:func:`minimal_dp5`) integrates the same equations with the same
Dormand–Prince step (:func:`coatgear.dynamics.driver.dp_step`: the same right-hand
side, stages and error norm) and step controller, stepping onto the same mesh
breakpoints; it has no statistics,
no dense output, no located events (the contact mode is taken from each
accepted step's end) and returns only the final state. The production kernel
is what a case's ``simulate`` job runs: :func:`coatgear.dynamics.simulate.run`
with the exact per-period statistics of every period, the Poincaré section and
the sampled response, on the paper's pair with the built-in uncoated stiffness at
the config's solver settings (2 s, 800 mesh periods, 256 samples per period).

Printed, from one run: per-case wall and CPU seconds of both (best of --repeats),
right-hand-side evaluations, ns per evaluation and their ratio, and the final
states' agreement (both follow the same trajectory to the tolerance).

    python benchmarks/bench_kernel.py [--repeats 7] [--samples 256] [--periods 800]
"""

from __future__ import annotations

import argparse
import os
import time

# one BLAS thread, as Snakemake gives every coatgear job (threads: 1): OpenBLAS's workers spin after the
# packing's small solves and would add their CPU time to run()'s
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from numba import njit  # noqa: E402

from coatgear.dynamics import DynamicsParams, SolverSettings  # noqa: E402
from coatgear.dynamics import kernel as K  # noqa: E402
from coatgear.dynamics.driver import dp_step  # noqa: E402
from coatgear.dynamics.params import P_B, P_H0, P_TMESH, N_STATE, pack  # noqa: E402
from coatgear.dynamics.simulate import run, static_initial_state  # noqa: E402
from coatgear.geometry import GearPairSpec, mesh_geometry  # noqa: E402
from coatgear.stiffness.builtin import BuiltinStiffnessSettings, Material, builtin_stiffness_table  # noqa: E402


@njit(cache=True, error_model="numpy")
def minimal_dp5(p, curve, y0, n_periods, out_counters):
    """DP5(4) over n mesh periods from phase 0: the production controller, nothing else."""
    n = N_STATE
    y = y0.copy()
    y_new = np.empty(n)
    ytmp = np.empty(n)
    work = np.empty(K.N_WORK)
    k = np.empty((7, n))
    bvec = np.zeros(n)
    w_stage = np.zeros(7)
    t_mesh = p[P_TMESH]
    bps = K.breakpoint_phases(p, None)
    nbp = bps.shape[0]
    t_end = n_periods * t_mesh
    mode = K.mode_of(y[1] - y[3] + y[4], p[P_B])
    h = p[P_H0] if p[P_H0] > 0.0 else 1e-3 * t_mesh
    t = 0.0
    period = 0.0
    ib = 1 if nbp > 0 and bps[0] <= 0.0 else 0
    n_rhs = 0
    while t < t_end:
        if ib >= nbp:
            ib = 0
            period += 1.0
        t_bp = (period + bps[ib]) * t_mesh
        prev = bps[ib - 1] if ib > 0 else bps[nbp - 1] - 1.0
        mid = 0.5 * (prev + bps[ib])
        nper = period if mid >= 0.0 else period - 1.0
        in1, lam0, lam1 = K.branch_at(p, mid - np.floor(mid))
        K.rhs(t, y, p, curve, None, None, nper, in1, lam0, lam1, mode, work, k, 0)
        n_rhs += 1
        while True:
            hit = False
            h_free = h
            if t + h >= t_bp - 1e-14 * t_mesh:
                h = t_bp - t
                hit = True
            err = dp_step(w_stage, None, t, y, h, k, p, curve, None, None, nper, in1, lam0, lam1, mode, n, k, y_new, ytmp,
                          work, bvec, bvec)
            n_rhs += 6
            if err > 1.0:
                h *= max(K.MIN_FACTOR, K.SAFETY * err ** K.ERROR_EXPONENT)
                continue
            factor = K.MAX_FACTOR if err == 0.0 else min(K.MAX_FACTOR, K.SAFETY * err ** K.ERROR_EXPONENT)
            for i in range(n):
                y[i] = y_new[i]
            mode_new = K.mode_of(y[1] - y[3] + y[4], p[P_B])
            t_new = t + h
            h = max(h * factor, h_free) if h < h_free else h * factor
            if hit:
                t = t_bp
                mode = mode_new
                break
            t = t_new
            if mode_new != mode:
                mode = mode_new
                K.rhs(t, y, p, curve, None, None, nper, in1, lam0, lam1, mode, work, k, 0)
                n_rhs += 1
            else:
                for i in range(n):
                    k[0, i] = k[6, i]
        ib += 1
    out_counters[0] = n_rhs
    return y


def best(n, fn):
    """Best wall and best CPU time of n calls (each measured on its own)."""
    wall = cpu = np.inf
    for _ in range(n):
        w0, c0 = time.perf_counter(), time.process_time()
        out = fn()
        wall = min(wall, time.perf_counter() - w0)
        cpu = min(cpu, time.process_time() - c0)
    return wall, cpu, out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--samples", type=int, default=256, help="output samples per mesh period (config: 256)")
    ap.add_argument("--periods", type=int, default=800, help="mesh periods (the paper's 2 s: 800)")
    args = ap.parse_args()

    geom = mesh_geometry(GearPairSpec())
    table, _ = builtin_stiffness_table(geom, Material(210e9, 0.3), None, 60.0, BuiltinStiffnessSettings())
    params = DynamicsParams()
    solver = SolverSettings(span_mesh_periods=args.periods, samples_per_mesh_period=args.samples)
    p, curve = pack(geom, params, solver, table)
    y0 = static_initial_state(p, float(table["k_mesh_N_per_m"].mean()), params)
    y0_kernel = np.empty(N_STATE)
    K.to_kernel_state(p, 0.0, y0, y0_kernel)
    counters = np.zeros(1)

    minimal_dp5(p, curve, y0_kernel, 2, counters)  # compile or load
    run(table, geom, params, SolverSettings(span_mesh_periods=2, samples_per_mesh_period=4))
    from coatgear.dynamics.simulate import run_kernel_stats
    # the three in turn, repeat by repeat, so that a drift of the machine's speed falls on all of them alike
    # (run one after the other, the floor's best varied by 20 % between runs of this benchmark); the
    # production time includes packing, the static state and the response table, the kernel is the rest
    parts = {"floor": lambda: minimal_dp5(p, curve, y0_kernel, args.periods, counters),
             "run": lambda: run(table, geom, params, solver, stats_from_period=0),
             "kernel": lambda: run_kernel_stats(p, curve, y0, args.periods, args.samples, solver.max_steps, 0)}
    timed = {name: (np.inf, np.inf, None) for name in parts}
    for _ in range(args.repeats):
        for name, fn in parts.items():
            w, c, out = best(1, fn)
            timed[name] = (min(timed[name][0], w), min(timed[name][1], c), out)
    (w_min, c_min, y_min), (w_prod, c_prod, res), (w_kern, c_kern, out) = timed.values()
    n_min = int(counters[0])
    n_prod = res.meta["stats"]["rhs_evaluations"]
    y_prod = out[1][-1].copy()
    y_min_u = y_min.reshape(1, -1).copy()
    K.from_kernel_state(p, np.array([args.periods * p[P_TMESH]]), y_min_u)
    scale = np.abs(y_prod[:5]).max()
    agree = np.abs(y_min_u[0, :5] - y_prod[:5]).max() / scale

    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f}; "
          f"{args.periods} mesh periods, {args.samples} samples per period, rtol {solver.rtol:g}; "
          f"in turn, best of {args.repeats}")
    print(f"{'':40s}{'wall [s]':>10s}{'CPU [s]':>10s}{'RHS evals':>12s}{'ns/eval wall':>14s}{'ns/eval CPU':>13s}")
    rows = (("floor: minimal DP5, same equations", w_min, c_min, n_min),
            ("production kernel: stats, section, samples", w_kern, c_kern, n_prod),
            ("production run(): kernel and tables", w_prod, c_prod, n_prod))
    for label, w, c, n in rows:
        print(f"{label[:40]:40s}{w:10.4f}{c:10.4f}{n:12d}{1e9 * w / n:14.1f}{1e9 * c / n:13.1f}")
    print(f"kernel per RHS evaluation: {(w_kern / n_prod) / (w_min / n_min):.3f}x the floor in wall time, "
          f"{(c_kern / n_prod) / (c_min / n_min):.3f}x in CPU time (target <= 1.2x)")
    print(f"final displacements, production vs floor: {agree:.1e} relative")


if __name__ == "__main__":
    main()
