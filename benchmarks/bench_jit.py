"""JIT cost of the kernels of the constant friction model: a fresh NUMBA_CACHE_DIR and a fresh interpreter per part.

Parts: the warm-up's plain simulation (coatgear.stages.dynamics._warm_up_system, 4 mesh periods) and the
orbit kernel (warm_orbit_kernel), each compiled from nothing; wall and CPU seconds of the child and the
load average. Run it against another checkout with PYTHONPATH=<checkout>/src to compare (docs/friction.md).

    python benchmarks/bench_jit.py [repeats]
"""
import os
import resource
import subprocess
import sys
import tempfile
import time

PARTS = {
    "plain": "from coatgear.stages.dynamics import _warm_up_system; from coatgear.dynamics import SolverSettings, "
             "simulate; g, t = _warm_up_system(); simulate(t, g, solver=SolverSettings(span_mesh_periods=4, "
             "samples_per_mesh_period=16), case='w')",
    "orbit": "from coatgear.stages.dynamics import warm_orbit_kernel; warm_orbit_kernel()",
}

if __name__ == "__main__":
    for _ in range(int(sys.argv[1]) if len(sys.argv) > 1 else 1):
        for name, code in PARTS.items():
            env = dict(os.environ, NUMBA_CACHE_DIR=tempfile.mkdtemp(prefix="nbjit"))
            r0, w0 = resource.getrusage(resource.RUSAGE_CHILDREN), time.perf_counter()
            subprocess.run([sys.executable, "-c", code], env=env, check=True)
            w1, r1 = time.perf_counter(), resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu = (r1.ru_utime + r1.ru_stime) - (r0.ru_utime + r0.ru_stime)
            print(f"{name}: wall {w1 - w0:.2f} s cpu {cpu:.2f} s load {os.getloadavg()[0]:.2f}", flush=True)
