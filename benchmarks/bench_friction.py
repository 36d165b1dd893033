"""Report: μ along the path of contact of the paper's pair for each friction model, and its cost.

The paper's pair (Xiao et al. 2020, Table 1) at its operating point, 1500 rpm and 60 N m,
lubricated with a mineral ISO VG 100 gear oil at 70 °C; flanks ground to 0.4 µm. For the
constant, Benedict–Kelley and Xu (2007) models (coatgear.dynamics.friction), uncoated and
DLC-coated (coating factor below), it prints μ (signed: positive past the pitch point, where
the pinion flank is the faster) at positions along the line of action, with the kinematics
and the Hertz pressure there; then the cost of one evaluation of each numba function (μ
alone and μ with its derivatives), in ns, measured in a compiled loop over varying inputs;
then, in the same run, the cost of one case with each model in the kernel (``--case-repeats``,
0 to skip): the case's simulation as its ``simulate`` job runs it (800 mesh periods, 256 samples
per period, exact statistics of the last half) and its orbit as the analysis shoots it (Newton
from the run's end state at rtol, rtol/10 and rtol/100, with the variational equations), wall
and CPU seconds, best of the repeats, each model's ratio to the constant model's, and the load
average before and after. No figure: text only.

The lubricant's viscosity at 70 °C: 100 mm²/s at 40 °C and 11.2 mm²/s at 100 °C (ISO 3448
VG 100; 11.2 is a typical value for a mineral gear oil of viscosity index about 97), joined
by the Walther equation of ASTM D341, log log(ν + 0.7) = A − B log T: 27.3 mm²/s; density
0.88 g/cm³ at 15 °C less 6.5e-4 per K: 0.849 g/cm³; so η = 23.2 mPa s.

    python benchmarks/bench_friction.py [--points 13] [--evaluations 2000000] [--case-repeats 5]
"""

from __future__ import annotations

import argparse
import math
import os
import time

# One BLAS thread, as Snakemake gives every coatgear job (threads: 1): OpenBLAS's worker threads, which
# spin for a while after the small solves of a case, would otherwise add their CPU time to the timings.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from numba import njit  # noqa: E402

from coatgear.dynamics import friction as F  # noqa: E402
from coatgear.geometry import GearPairSpec, mesh_geometry  # noqa: E402

DLC_FACTOR = 0.7  # illustrative: within the 0.5-0.9 reported for DLC in boundary/mixed lubrication (docs/friction.md)
ROUGHNESS_M = 0.4e-6


def walther_viscosity_mm2_per_s(t_C: float, t1_C=40.0, nu1=100.0, t2_C=100.0, nu2=11.2) -> float:
    """ASTM D341: log10 log10(ν + 0.7) = A − B log10(T/K) through two points."""
    f = lambda nu: math.log10(math.log10(nu + 0.7))  # noqa: E731
    b = (f(nu1) - f(nu2)) / (math.log10(t2_C + 273.15) - math.log10(t1_C + 273.15))
    a = f(nu1) + b * math.log10(t1_C + 273.15)
    return 10.0 ** (10.0 ** (a - b * math.log10(t_C + 273.15))) - 0.7


def oil_viscosity_Pa_s(t_C: float = 70.0) -> float:
    density = 880.0 * (1.0 - 6.5e-4 * (t_C - 15.0))  # kg/m³
    return walther_viscosity_mm2_per_s(t_C) * 1e-6 * density


@njit(error_model="numpy")  # not cached: numba would not see an edit of friction.py
def _loop_mu(c, w, vs, ve, r, n):
    acc = 0.0
    m = w.size
    for i in range(n):
        j = i % m
        acc += F.pair_mu(c, w[j], vs[j], ve[j], r[j])
    return acc


@njit(error_model="numpy")  # not cached: numba would not see an edit of friction.py
def _loop_derivatives(c, w, vs, ve, r, n):
    acc = 0.0
    m = w.size
    for i in range(n):
        j = i % m
        mu, a, b, d = F.pair_mu_derivatives(c, w[j], vs[j], ve[j], r[j])
        acc += mu + a + b + d
    return acc


@njit(error_model="numpy")  # not cached: numba would not see an edit of friction.py
def _loop_empty(c, w, vs, ve, r, n):
    acc = 0.0
    m = w.size
    for i in range(n):
        j = i % m
        acc += w[j] * c[1] + vs[j] + ve[j] + r[j]
    return acc


def ns_per_evaluation(loop, c, inputs, n, repeats=5) -> float:
    loop(c, *inputs, 10)  # compile
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        loop(c, *inputs, n)
        best = min(best, time.perf_counter() - t0)
    return best / n * 1e9


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--points", type=int, default=13)
    ap.add_argument("--evaluations", type=int, default=2_000_000)
    ap.add_argument("--case-repeats", type=int, default=5, help="repeats of the per-case cost (0: skip it)")
    ap.add_argument("--kernel-only", action="store_true", help="per case: the kernel's simulation and orbit only")
    ap.add_argument("--mesh-model", choices=("paper", "per_pair"), default="paper",
                    help="per case: the mesh model (per_pair: unmodified flanks with the paper's sine STE per pair)")
    args = ap.parse_args()
    geom = mesh_geometry(GearPairSpec())
    omega, torque = 50.0 * math.pi, 60.0
    estar = F.contact_modulus_Pa(210e9, 0.3, 210e9, 0.3)
    eta = oil_viscosity_Pa_s(70.0)
    print(f"paper pair, 1500 rpm, 60 N m; ISO VG 100 at 70 C: nu = {walther_viscosity_mm2_per_s(70.0):.1f} mm2/s, "
          f"eta = {eta * 1e3:.1f} mPa s; roughness {ROUGHNESS_M * 1e6:.1f} um; E* = {estar / 1e9:.1f} GPa; "
          f"DLC factor {DLC_FACTOR}")
    s = np.linspace(geom.s_start_m, geom.s_end_m, args.points)
    s = np.sort(np.append(s, [geom.s_pitch_m - 0.2e-3, geom.s_pitch_m, geom.s_pitch_m + 0.2e-3]))
    models = {}
    for model in ("constant", "benedict_kelley", "xu2007"):
        for label, factor in (("", 1.0), (" DLC", DLC_FACTOR)):
            st = F.FrictionSettings(model=model, mu0=0.067, viscosity_Pa_s=eta, roughness_m=ROUGHNESS_M,
                                    coating_factor=factor)
            models[model + label] = F.mu_along_path(geom, st, omega, torque, estar, s_m=s)
    k = models["constant"]
    head = ["s-s_P mm", "V_s m/s", "V_e m/s", "SR", "R mm", "w N/mm", "P_h GPa"] + list(models)
    print(" ".join(f"{h:>10}" for h in head))
    for i in range(s.size):
        row = [(s[i] - geom.s_pitch_m) * 1e3, k["sliding_m_per_s"][i], k["entraining_m_per_s"][i],
               k["slide_to_roll"][i], k["radius_m"][i] * 1e3, k["load_N_per_m"][i] * 1e-3,
               k["hertz_pressure_Pa"][i] * 1e-9] + [m["mu"][i] for m in models.values()]
        print(" ".join(f"{v:>10.4f}" for v in row))
    print("mean |mu| over the path (uniform in s): " + ", ".join(
        f"{name} {np.mean(np.abs(m['mu'])):.4f}" for name, m in models.items()))

    rng = np.random.default_rng(1)
    m = 4096  # inputs cycled from a small table: cache-resident, as a kernel's registers are
    pts = rng.uniform(geom.s_start_m, geom.s_end_m, m)
    kin = F.path_kinematics(geom, omega, pts)
    inputs = (rng.uniform(2e4, 1.8e5, m), np.ascontiguousarray(kin["sliding_m_per_s"]),
              np.ascontiguousarray(kin["entraining_m_per_s"]), np.ascontiguousarray(kin["radius_m"]))
    load = os.getloadavg()
    print(f"cost per evaluation, ns (best of 5 x {args.evaluations:,}; load average {load[0]:.1f} {load[1]:.1f} "
          f"{load[2]:.1f}; the empty loop's cost subtracted):")
    c0 = F.pack(F.FrictionSettings(model="constant"), estar)
    empty = ns_per_evaluation(_loop_empty, c0, inputs, args.evaluations)
    print(f"{'empty loop':>16} {empty:6.2f}")
    for model in ("constant", "benedict_kelley", "xu2007"):
        c = F.pack(F.FrictionSettings(model=model, viscosity_Pa_s=eta, roughness_m=ROUGHNESS_M), estar)
        a = ns_per_evaluation(_loop_mu, c, inputs, args.evaluations) - empty
        b = ns_per_evaluation(_loop_derivatives, c, inputs, args.evaluations) - empty
        print(f"{model:>16} mu {a:6.2f}   mu + derivatives {b:6.2f}")
    if args.case_repeats > 0:
        case_cost(geom, eta, estar, args.case_repeats, not args.kernel_only, args.mesh_model)


def _best(n, fn):
    """Best wall and best CPU seconds of n calls, each measured on its own."""
    wall = cpu = math.inf
    for _ in range(n):
        w0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall, cpu = min(wall, time.perf_counter() - w0), min(cpu, time.process_time() - c0)
    return wall, cpu


def case_cost(geom, eta, estar, repeats: int, whole_case: bool = True, mesh_model: str = "paper") -> None:
    """Per-case wall and CPU seconds of the constant, Benedict–Kelley and Xu models in the kernel of ``mesh_model``
    (per_pair: zero modifications and the paper's sine STE on every pair, the paper model's physics)."""
    from coatgear.dynamics import DynamicsParams, SolverSettings
    from coatgear.dynamics import orbits as ob
    from coatgear.dynamics.params import pack
    from coatgear.dynamics.simulate import run
    from coatgear.stiffness.builtin import BuiltinStiffnessSettings, Material, builtin_stiffness_table

    table, _ = builtin_stiffness_table(geom, Material(210e9, 0.3), None, 60.0, BuiltinStiffnessSettings())
    solver = SolverSettings(samples_per_mesh_period=256)  # the config's; the paper's 800 periods
    models = {"constant": None}
    for model in ("benedict_kelley", "xu2007"):
        models[model] = F.FrictionSettings(model=model, viscosity_Pa_s=eta, roughness_m=ROUGHNESS_M)
    rows = {}
    load0 = os.getloadavg()
    for name, settings in models.items():
        params = DynamicsParams(friction=settings, contact_modulus_Pa=estar if settings else 0.0, mesh_model=mesh_model,
                                per_pair_sine_ste=mesh_model == "per_pair")
        run(table, geom, params, SolverSettings(span_mesh_periods=4, samples_per_mesh_period=16))  # compile/load
        res = run(table, geom, params, solver, stats_from_period=400)
        y_end = np.asarray(res.meta["final_state"], dtype=float)

        def shoot():
            for rtol in (solver.rtol, solver.rtol / 10, solver.rtol / 100):
                p, curve = pack(geom, params, SolverSettings(rtol=rtol, samples_per_mesh_period=256), table)
                orb = ob.find_periodic_orbit(p, curve, ob.to_kernel(p, y_end), 1, tol=1e-8)
                assert orb.converged, (name, rtol, orb.status)

        shoot()  # compile/load the variational kernel
        sim = _best(repeats, lambda: run(table, geom, params, solver, stats_from_period=400))
        orbit = _best(repeats, shoot)
        rows[name] = (sim, orbit, res.meta["stats"]["rhs_evaluations"])
    whole = {}
    if whole_case:  # the whole case in-process as `coatgear run` computes it: stiffness, simulation, orbit, analysis
        from coatgear import api

        base = {"dynamics": {"friction": {"model": "constant", "lubricant": {"viscosity_mPa_s": eta * 1e3},
                                          "roughness_um": ROUGHNESS_M * 1e6}},
                "solver": {"samples_per_mesh_period": 256},
                "cases": {"uncoated": {"label": "uncoated", "coating": {"E_GPa": 210.0}}}}
        per_pair = {"mesh_model": "per_pair", "per_pair_sine_ste": True} if mesh_model == "per_pair" else {}
        cfgs = {name: {**base, "dynamics": {"friction": {**base["dynamics"]["friction"], "model": name}, **per_pair}}
                for name in models}
        for cfg in cfgs.values():
            api.run_case(cfg, "uncoated")  # compile/load
        # the models in turn, repeat by repeat: a drift of the machine's speed (a whole case's I/O and
        # allocations vary by ±15 % from run to run) then falls on all of them alike
        whole = {name: (math.inf, math.inf) for name in models}
        for _ in range(repeats):
            for name, cfg in cfgs.items():
                w, c = _best(1, lambda: api.run_case(cfg, "uncoated"))
                whole[name] = (min(whole[name][0], w), min(whole[name][1], c))
    load1 = os.getloadavg()
    print(f"cost per case ({mesh_model} mesh model; paper pair, 800 mesh periods, 256 samples per period, "
          f"rtol {solver.rtol:g}; best of "
          f"{repeats}; {os.cpu_count()} cores, load average {load0[0]:.2f} before, {load1[0]:.2f} after):")
    print(f"{'model':>16} {'simulate wall s':>16} {'CPU s':>8} {'RHS evals':>10} {'orbit wall s':>13} {'CPU s':>8}"
          f" {'case wall s':>12} {'CPU s':>8} {'x constant (wall, CPU)':>24}")
    base = rows["constant"]
    for name, ((sw, sc), (ow, oc), n) in rows.items():
        rw = (sw + ow) / (base[0][0] + base[1][0])
        rc = (sc + oc) / (base[0][1] + base[1][1])
        print(f"{name:>16} {sw:16.3f} {sc:8.3f} {n:10d} {ow:13.3f} {oc:8.3f} {sw + ow:12.3f} {sc + oc:8.3f}"
              f" {rw:11.3f} {rc:11.3f}")
    if whole:
        print(f"the whole case through api.run_case (stiffness, simulation, orbit at three tolerances, analysis, "
              f"tables; the models in turn, best of {repeats}):")
        for name, (w, c) in whole.items():
            print(f"{name:>16} wall {w:7.3f} s  CPU {c:7.3f} s  x constant {w / whole['constant'][0]:6.3f} (wall), "
                  f"{c / whole['constant'][1]:6.3f} (CPU)")


if __name__ == "__main__":
    main()
