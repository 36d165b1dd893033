"""Benchmark: built-in loaded tooth contact analysis of the FZG pair (360 phases, three candidate pairs).

Run: python benchmarks/bench_ltca.py [repeats]
Prints wall and CPU time, best of N after a warm-up, for the uncoated and the coated (420 GPa)
pair, unmodified and with a 0.2 mm tip rounding plus 10 µm linear long tip relief on both gears,
next to the plain built-in table, and the load average. Target (issue #19): ≤ 0.2 s per case.
"""

from __future__ import annotations

import os
import sys
import time

from coatgear.geometry import GearPairSpec, mesh_geometry
from coatgear.stiffness.builtin import BuiltinStiffnessSettings, Coating, Material, builtin_stiffness_table
from coatgear.stiffness.ltca import builtin_ltca
from coatgear.tooth_modifications import FlankModifications, PairModifications, ProfileRelief, ProfileStart, TipRounding


def best_of(fn, repeats):
    fn()  # warm-up: outlines, layer-correction tables
    wall, cpu = [], []
    for _ in range(repeats):
        w0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall.append(time.perf_counter() - w0)
        cpu.append(time.process_time() - c0)
    return min(wall), min(cpu)


def main(repeats: int = 10) -> None:
    geom = mesh_geometry(GearPairSpec())
    g = geom
    substrate = Material(210e9, 0.3)
    settings = BuiltinStiffnessSettings(n_phase=360)
    relief = lambda rb, rho: ProfileRelief(10e-6, ProfileStart("roll_angle", rho / rb))
    mods = PairModifications(
        FlankModifications(tip_edge=TipRounding(0.2e-3), tip_relief=relief(g.base_radius_pinion_m, g.s_single_end_m)),
        FlankModifications(tip_edge=TipRounding(0.2e-3), tip_relief=relief(g.base_radius_gear_m, g.loa_length_m - g.s_single_begin_m)),
    )
    print(f"load average {os.getloadavg()[0]:.2f} / {os.getloadavg()[1]:.2f} (1 / 5 min), best of {repeats}")
    for label, coating in (("uncoated", None), ("420 GPa", Coating(55e-6, 420e9, 0.3))):
        w, c = best_of(lambda: builtin_stiffness_table(geom, substrate, coating, 60.0, settings), repeats)
        print(f"  {label:9s} builtin_stiffness_table      wall {w * 1e3:6.1f} ms  CPU {c * 1e3:6.1f} ms")
        for name, m in (("unmodified", PairModifications()), ("rounded+relief", mods)):
            w, c = best_of(lambda: builtin_ltca(geom, substrate, coating, 60.0, m, settings), repeats)
            print(f"  {label:9s} builtin_ltca {name:15s} wall {w * 1e3:6.1f} ms  CPU {c * 1e3:6.1f} ms  (target ≤ 200 ms)")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 10)
