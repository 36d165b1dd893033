"""Continuation of periodic orbits against the brute-force speed sweep, side by side.

    python benchmarks/bench_continuation.py [--repeat 3] [--modulus-GPa 210] [--step-Hz 250]

1. Pseudo-arclength continuation in mesh frequency, 500 Hz → 10 kHz, for the
   paper's pair with the built-in stiffness (uncoated unless --modulus-GPa):
   wall time (best of --repeat, one core: numba is single-threaded), converged
   points (all branches, stable and unstable), cost in mesh-period
   integrations with variational equations per converged point, the located
   folds, period doublings, grazings.
2. The brute-force sweep of the same range (coatgear.dynamics.simulate, 200
   mesh periods per point, each point started from the previous one's final
   state, upward and downward, rtol 1e-6 as the sweeps use): wall time, the
   jumps (peak-to-peak of δ changing by more than 30 % between neighbours)
   and period changes, each compared with the folds/PDs of the continuation.
3. Accuracy of each against a tight reference at a few stable points: the
   reference is a brute-force run at rtol 1e-11 over 800 mesh periods started
   from the sweep point's final state (same attractor); errors are the
   relative error of δ's peak-to-peak and the max scaled state error at mesh
   phase 0 (nearest of the n phase shifts for a period-n orbit).

Timings on a shared 2-core machine are noisy: best of several repeats.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import pandas as pd

from coatgear.dynamics import DynamicsParams, SolverSettings, simulate
from coatgear.dynamics import continuation as co
from coatgear.dynamics import orbits as ob
from coatgear.dynamics.params import pack
from coatgear.dynamics.simulate import static_initial_state
from coatgear.geometry import GearPairSpec, mesh_geometry
from coatgear.stiffness.builtin import BuiltinStiffnessSettings, Coating, Material, builtin_stiffness_table

Z_P = 16


def speed_of(f_hz):
    return 2 * np.pi * f_hz / Z_P


def build(modulus_gpa):
    geom = mesh_geometry(GearPairSpec())
    coating = None if modulus_gpa == 210.0 else Coating(55e-6, modulus_gpa * 1e9, 0.3)
    table, _ = builtin_stiffness_table(geom, Material(210e9, 0.3), coating, 60.0, BuiltinStiffnessSettings())
    return geom, table


def run_continuation(geom, table, f0=500.0, f1=10000.0, settings=co.ContinuationSettings()):
    params = DynamicsParams(speed_pinion_rad_per_s=speed_of(f0))
    p, curve = pack(geom, params, SolverSettings(rtol=1e-9), table)
    y0 = ob.to_kernel(p, static_initial_state(p, float(table["k_mesh_N_per_m"].mean()), params))
    par = co.mesh_frequency_parameter(p, curve, bounds_Hz=(f0, f1))
    return co.continue_orbits(par, f0, y0, 1, settle_periods=30, settings=settings), p, curve


def poincare_period(delta_at_periods, p2p, max_n=8):
    """Smallest n with δ(kT) repeating after n periods (tolerance 1e-4 of the peak-to-peak), else 0."""
    d = np.asarray(delta_at_periods)
    for n in range(1, max_n + 1):
        if np.max(np.abs(d[n:] - d[:-n])) < 1e-4 * max(p2p, 1e-12):
            return n
    return 0


def brute_sweep(geom, table, freqs, span=200, transient=120, spp=64):
    rows = []
    for direction, fs in (("up", freqs), ("down", freqs[::-1])):
        y0 = None
        for f in fs:
            params = DynamicsParams(speed_pinion_rad_per_s=speed_of(f))
            resp, meta = simulate(table, geom, params, SolverSettings(span_mesh_periods=span, samples_per_mesh_period=spp),
                                  y0=y0)
            y0 = np.asarray(meta["final_state"])
            d = resp["delta_m"].to_numpy()[transient * spp:]
            p2p = float(np.ptp(d))
            rows.append({"direction": direction, "f_Hz": f, "p2p": p2p, "period": poincare_period(d[::spp], p2p),
                         "final": y0})
    return pd.DataFrame(rows)


def jumps(sweep, step):
    """(direction, f_from, f_to) where δ's peak-to-peak changes by > 30 % between neighbours."""
    out = []
    for direction, g in sweep.groupby("direction", sort=False):
        g = g.sort_values("f_Hz", ascending=direction == "up")
        p, f = g["p2p"].to_numpy(), g["f_Hz"].to_numpy()
        for i in range(len(p) - 1):
            if abs(p[i + 1] - p[i]) > 0.3 * min(p[i], p[i + 1]):
                out.append((direction, f[i], f[i + 1]))
    return out


def period_changes(sweep):
    out = []
    for direction, g in sweep.groupby("direction", sort=False):
        g = g.sort_values("f_Hz")
        n, f = g["period"].to_numpy(), g["f_Hz"].to_numpy()
        for i in range(len(n) - 1):
            if n[i] != n[i + 1]:
                out.append((direction, f[i], f[i + 1], int(n[i]), int(n[i + 1])))
    return out


STATE_COLS = ["x_p_m", "y_p_m", "x_g_m", "y_g_m", "u_m", "x_p_dot_m_per_s", "y_p_dot_m_per_s", "x_g_dot_m_per_s",
              "y_g_dot_m_per_s", "u_dot_m_per_s"]


def reference(geom, table, f, y_start, n_ref=800, spp=4096):
    """p2p of δ over the last 8 periods (4096 samples per period) and the last 8 phase-0 states."""
    params = DynamicsParams(speed_pinion_rad_per_s=speed_of(f))
    _, meta = simulate(table, geom, params, SolverSettings(rtol=1e-11, span_mesh_periods=n_ref - 8,
                                                            samples_per_mesh_period=4), y0=y_start)
    resp, _ = simulate(table, geom, params, SolverSettings(rtol=1e-11, span_mesh_periods=8, samples_per_mesh_period=spp),
                       y0=np.asarray(meta["final_state"]))
    d = resp["delta_m"].to_numpy()
    phase0 = resp[STATE_COLS].to_numpy()[::spp][1:]
    return float(np.ptp(d)), phase0


def bc_period_of_reference(geom, table, f, y_start, n_ref=400, spp=16):
    params = DynamicsParams(speed_pinion_rad_per_s=speed_of(f))
    resp, _ = simulate(table, geom, params, SolverSettings(rtol=1e-11, span_mesh_periods=n_ref,
                                                            samples_per_mesh_period=spp), y0=y_start)
    d = resp["delta_m"].to_numpy()[n_ref // 2 * spp:]
    return poincare_period(d[::spp], float(np.ptp(d)))


def state_error(p, y_phys, phase0_states):
    sc = ob.state_scale(p)
    yk = ob.to_kernel(p, y_phys)
    return min(float(np.max(np.abs(ob.to_kernel(p, s) - yk) / sc)) for s in phase0_states)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--modulus-GPa", type=float, default=210.0)
    ap.add_argument("--step-Hz", type=float, default=250.0)
    ap.add_argument("--no-brute", action="store_true")
    args = ap.parse_args()
    geom, table = build(args.modulus_GPa)
    run_continuation(geom, table, 500.0, 600.0)  # compile / load the numba caches
    times = []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        df, p, curve = run_continuation(geom, table)
        times.append(time.perf_counter() - t0)
    conv = df[df["mu_abs_max"].notna()]
    n_var = df.attrs["var_integrations"]
    n_state = df.attrs["state_integrations"]
    print(f"== continuation 500 Hz -> 10 kHz, E_c = {args.modulus_GPa} GPa ==")
    print(f"wall time best of {args.repeat}: {min(times):.2f} s (all: {', '.join(f'{t:.2f}' for t in times)})")
    print(f"converged points: {len(conv)} (stable {int((conv.stability == 'stable').sum())}, unstable "
          f"{int((conv.stability == 'unstable').sum())}), branches {df.branch.nunique()}, "
          f"periods {sorted(conv.period.unique().tolist())}")
    print(f"mesh-period integrations with variational equations: {n_var:.0f} = {n_var / len(conv):.2f} per point; "
          f"state-only (metrics, checks): {n_state:.0f} = {n_state / len(conv):.2f} per point")
    print(df.groupby("branch").agg(period=("period", "first"), parent=("parent_branch", "first"),
                                   points=("point", "size"), f_min=("value", "min"), f_max=("value", "max"),
                                   end=("status", "last")).to_string())
    bif = co.bifurcation_table(df)
    print("bifurcations:")
    print(bif.to_string())
    if args.no_brute:
        return
    freqs = np.arange(500.0, 10000.0 + 1e-9, args.step_Hz)
    t0 = time.perf_counter()
    sweep = brute_sweep(geom, table, freqs)
    t_brute = time.perf_counter() - t0
    print(f"\n== brute-force sweep, {len(freqs)} points up and down, 200 mesh periods each ==")
    print(f"wall time: {t_brute:.2f} s ({2 * len(freqs)} points, {2 * len(freqs) * 200} mesh periods)")
    folds = bif[bif.type == "fold"]["value"].to_numpy()
    pds = bif[bif.type == "period_doubling"]["value"].to_numpy()
    up = sweep[sweep.direction == "up"].set_index("f_Hz")["p2p"]
    down = sweep[sweep.direction == "down"].set_index("f_Hz")["p2p"]
    for direction, fa, fb in jumps(sweep, args.step_Hz):
        lo, hi = min(fa, fb), max(fa, fb)
        near = folds[(folds >= lo - args.step_Hz) & (folds <= hi + args.step_Hz)]
        hyst = any(abs(up[f] - down[f]) > 0.3 * min(up[f], down[f]) for f in (fa, fb))
        kind = "hysteresis jump" if hyst else "steep change, same both ways"
        print(f"jump {direction:4s} {fa:7.0f} -> {fb:7.0f} Hz ({kind}): folds within one step: "
              f"{', '.join(f'{v:.1f}' for v in near) or 'none'}")
    for direction, fa, fb, na, nb in period_changes(sweep):
        near = pds[(pds >= fa - args.step_Hz) & (pds <= fb + args.step_Hz)]
        print(f"period {direction:4s} {fa:7.0f}-{fb:7.0f} Hz: {na} -> {nb}; PDs within one step: "
              f"{', '.join(f'{v:.1f}' for v in near) or 'none'}")
    print("\n== accuracy against a tight reference (rtol 1e-11, 800 periods from the sweep's state) ==")
    print("(brute: its own p2p on 64 samples/period and final state; cont: the continuation orbit nearest in")
    print(" (f, state), corrected at f by shooting with the continuation's settings, extrema located)")
    print(f"{'f_Hz':>7s} {'dir':>4s} {'n':>2s} {'n_brute':>7s} {'p2p_ref_um':>11s} {'brute p2p err':>13s} {'brute state':>11s} "
          f"{'cont p2p err':>12s} {'cont state':>10s}")
    par = co.mesh_frequency_parameter(p, curve, bounds_Hz=(500.0, 10000.0))
    for f in (1000.0, 3000.0, 4000.0, 6500.0, 9500.0):
        for direction in ("up", "down"):
            row = sweep[(sweep.direction == direction) & (sweep.f_Hz == f)].iloc[0]
            p2p_ref, phase0 = reference(geom, table, f, row.final)
            # δ at phase 0 (e(0) = e_a sin φ_e = 0 for the default φ_e)
            n_ref = poincare_period(phase0[:, 1] - phase0[:, 3] + phase0[:, 4], p2p_ref, max_n=4)
            pf = ob.with_mesh_frequency(p, f)
            # continuation: the branch point of the reference's period nearest in (λ, state), corrected at λ = f
            cand = conv[conv.period == n_ref].copy()
            sc = ob.state_scale(pf)
            cand["d"] = [abs(v - f) / 1000 + min(np.max(np.abs(np.array([r[f"y0_{i}"] for i in range(10)]) - ob.to_kernel(pf, s)) / sc)
                                                  for s in phase0) for v, (_, r) in zip(cand.value, cand.iterrows())]
            if cand.empty:
                print(f"{f:7.0f} {direction:>4s}: reference period {n_ref}, no continuation branch of that period")
                continue
            best = cand.sort_values("d").iloc[0]
            y_guess = np.array([best[f"y0_{i}"] for i in range(10)])
            orb = ob.find_periodic_orbit(pf, par.system(f)[1], y_guess, int(n_ref), tol=1e-7)
            met = ob.orbit_metrics(pf, curve, orb.y0, orb.n_periods)
            e_cont = abs(met["delta_m_p2p"] - p2p_ref) / p2p_ref
            s_cont = state_error(pf, orb.physical_state(pf), phase0)
            e_brute = abs(row.p2p - p2p_ref) / p2p_ref
            s_brute = state_error(pf, row.final, phase0)
            print(f"{f:7.0f} {direction:>4s} {n_ref:2d} {int(row.period):7d} {p2p_ref * 1e6:11.4f} {e_brute:13.2e} "
                  f"{s_brute:11.2e} {e_cont:12.2e} {s_cont:10.2e}")


if __name__ == "__main__":
    main()
