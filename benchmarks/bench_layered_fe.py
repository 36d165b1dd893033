"""Analytic (Fourier) against FE layered contact stresses: issue #20's 12-point table and its timing.

    python benchmarks/bench_layered_fe.py [--mu 0.1] [--size-scale 1] [--truncation]

For E_c/E_s ∈ {0.5, 2, 3} × t/a ∈ {0.2, 0.5, 1, 2} (ν = 0.3 both, μ = 0.1), the peak interface shear
|τ_xz| at z = t, the peak von Mises in the layer and the peak surface σ_x, in units of p0:
``coatgear.stiffness.fe.layered_halfplane.compare_layered`` (the FE at element size h/2 with its
uncertainty |f_h − f_h/2|, against ``coatgear.stiffness.contact_stress``).  Prints a Markdown table
(docs/stresses.md, *Verification against FE*), then wall and CPU seconds per point and in all, and the
load average before and after.  ``--truncation`` adds the domain-size study of the far boundary
(E_c/E_s = 3, t/a = 2, the largest layer correction of the far field), Flamant and clamped.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import time

from coatgear.stiffness.fe.layered_halfplane import PEAK_QUANTITIES, compare_layered, truncation_check

GRID = [(e, t) for e in (0.5, 2.0, 3.0) for t in (0.2, 0.5, 1.0, 2.0)]
LABEL = {"interface_shear": "interface max \\|τ_xz\\|", "layer_von_mises": "layer max σ_vM",
         "surface_tension": "surface max σ_x"}


def _commit() -> str:
    try:
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                              check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mu", type=float, default=0.1)
    ap.add_argument("--size-scale", type=float, default=1.0, help="element sizes of the coarser FE level (1: default)")
    ap.add_argument("--truncation", action="store_true", help="also the domain-size study of the far boundary")
    args = ap.parse_args()
    load0 = os.getloadavg()
    print(f"commit {_commit()}; {os.cpu_count()} cores; load average {load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f}; "
          f"μ = {args.mu}, ν_c = ν_s = 0.3; OMP/BLAS threads {os.environ.get('OMP_NUM_THREADS', 'default')}")
    print()
    print("| E_c/E_s | t/a | " + " | ".join(f"{LABEL[q]}: analytic / FE ± unc. (diff.)" for q in PEAK_QUANTITIES)
          + " | FE unknowns (h, h/2) |")
    print("|---|---|" + "---|" * len(PEAK_QUANTITIES) + "---|")
    w_all, c_all = time.perf_counter(), time.process_time()
    timing, worst = [], 0.0
    for e, t in GRID:
        r = compare_layered(e, t, args.mu, size_scale=args.size_scale)
        cells = []
        for q in PEAK_QUANTITIES:
            v = r[q]
            cells.append(f"{v['analytic']:.4f} / {v['fe']:.4f} ± {v['fe_uncertainty']:.4f} "
                         f"({v['difference_pct']:+.2f} %)")
            worst = max(worst, abs(v["difference_pct"]))
        print(f"| {e:g} | {t:g} | " + " | ".join(cells) + f" | {r['fe_dofs'][0]:,} / {r['fe_dofs'][1]:,} |", flush=True)
        timing.append((e, t, r["wall_s"], r["cpu_s"]))
    wall, cpu = time.perf_counter() - w_all, time.process_time() - c_all
    load1 = os.getloadavg()
    print()
    print(f"largest |difference|: {worst:.2f} %")
    print("per point (analytic + FE at h and h/2): " + ", ".join(f"{e:g}/{t:g}: {w:.1f} s wall, {c:.1f} CPU-s"
                                                               for e, t, w, c in timing))
    print(f"all 12 points: {wall:.1f} s wall, {cpu:.1f} CPU-s; load average after {load1[0]:.2f} {load1[1]:.2f} "
          f"{load1[2]:.2f}")
    if args.truncation:
        print()
        print("far boundary, E_c/E_s = 3, t/a = 2 (peaks / p0 at element size h; surface window ±6a):")
        for ff in ("flamant", "clamped"):
            res = truncation_check(3.0, 2.0, args.mu, (60.0, 120.0, 240.0, 480.0), far_field=ff,
                                   size_scale=args.size_scale)
            for w, peaks in res.items():
                print(f"  {ff:8s} W = D = {w:5.0f}a: " + ", ".join(f"{q} {peaks[q]:.5f}" for q in PEAK_QUANTITIES))


if __name__ == "__main__":
    main()
