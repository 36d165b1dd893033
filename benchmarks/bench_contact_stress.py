"""Layered contact-stress field: wall and CPU seconds of a 100 × 100 field, best of N.

    python benchmarks/bench_contact_stress.py [--repeats 5]

The field of ``coatgear.stiffness.contact_stress.layered_stress_grid`` (Hertz pressure plus
μ = 0.05 friction on a layer twice as stiff as the substrate) on a 100 × 100 grid over
|x| ≤ 2a, 0 ≤ z ≤ 1.5a, for layer thicknesses t/a = 1, 0.2 and 0.05 (the thinner the layer,
the more quadrature nodes: docs/stresses.md). The first call builds and caches the quadrature;
the repeats time the cached evaluation. Target (docs/stresses.md): well under 1 s per field.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from coatgear.stiffness.contact_stress import layered_stress_grid

E = 210e9
STIFF = (E, 0.3, 2.0 * E, 0.25)  # (E_s, ν_s, E_c, ν_c)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    x, z = np.linspace(-2, 2, 100), np.linspace(0, 1.5, 100)
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f}; best of {args.repeats}")
    print(f"{'t/a':>6s}{'first call [s]':>16s}{'wall [s]':>10s}{'CPU [s]':>10s}")
    for lam in (1.0, 0.2, 0.05):
        t0 = time.perf_counter()
        layered_stress_grid(x, z, 1.0, 1.0, 0.05, *STIFF, lam)
        first = time.perf_counter() - t0
        walls, cpus = [], []
        for _ in range(args.repeats):
            w0, c0 = time.perf_counter(), time.process_time()
            layered_stress_grid(x, z, 1.0, 1.0, 0.05, *STIFF, lam)
            walls.append(time.perf_counter() - w0)
            cpus.append(time.process_time() - c0)
        print(f"{lam:6g}{first:16.3f}{min(walls):10.3f}{min(cpus):10.3f}")


if __name__ == "__main__":
    main()
