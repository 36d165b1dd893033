"""What the analytic coating stresses add to a case and to a sweep point (issue #20: at most 10 % and 20 %).

Best of N in-process runs, wall and CPU (user + system of this process, BLAS threads included):
- a case: the stiffness, dynamics and analysis stages into a temporary folder (as coatgear.api.run_case),
  against the case's stress stage (table and worst-position field; the quadrature caches cleared first);
- a sweep point: one batch of the `speed` sweep (coatgear.stages.sweep.run_batch), per point, against
  the stress stage of the whole sweep (re-simulation and peaks), per point.

    python benchmarks/bench_stresses.py [N]     (run from the repository; needs `snakemake -j2 all` done)
"""
import json
import os
import resource
import sys
import tempfile
import time
from pathlib import Path

# one BLAS thread, as Snakemake gives every coatgear job (threads: 1); numpy is imported in main()
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")


def clock():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return time.perf_counter(), r.ru_utime + r.ru_stime


def best(fn, n):
    walls, cpus = [], []
    for _ in range(n):
        fn(prepare=True)
        w0, c0 = clock()
        fn()
        w1, c1 = clock()
        walls.append(w1 - w0)
        cpus.append(c1 - c0)
    return min(walls), min(cpus)


def main(n=3):
    from coatgear import io
    from coatgear.config import plan_workflow, read_yaml, validate_config
    from coatgear.stages import stresses as st
    from coatgear.stages.analysis import run_analysis
    from coatgear.stages.dynamics import DYNAMICS_PRODUCTS, run_dynamics
    from coatgear.stages.stiffness import run_stiffness
    from coatgear.stages.sweep import run_batch
    from coatgear.stiffness import coating, contact_stress

    plan = plan_workflow(validate_config(read_yaml("config/config.yaml")), Path.cwd())
    print(f"load average {os.getloadavg()}")
    tmp = Path(tempfile.mkdtemp(prefix="bench-stresses-"))
    rows = {}
    for name, p in plan.cases.items():
        def case(prepare=False, p=p):
            if prepare:
                return
            s = run_stiffness(io.canonical_json(p.stiffness_params), p.stiffness_key, tmp / "k.parquet", Path.cwd())
            dyn = {w: tmp / f"{w}.parquet" for w in DYNAMICS_PRODUCTS}
            run_dynamics(io.canonical_json(p.dynamics_params), p.dynamics_key, s, dyn, cases=name)
            run_analysis(io.canonical_json(p.analysis_params), p.analysis_key, {**dyn, "stiffness": s},
                         {w: tmp / "a" / f"{w}.parquet" for w in ("steady", "poincare", "spectrum", "metrics")})
        spec = st.stress_case_spec(name, p.stiffness_params, p.resolved["dynamics"]["friction_coefficient"])
        steady = f"results/cases/{name}/steady.parquet"

        def stress(prepare=False, spec=spec, steady=steady):
            if prepare:
                contact_stress._quadrature.cache_clear()
                coating._layer_correction_table.cache_clear()  # the layered half-width's table, once per job
                return
            st.run_case_stresses(spec, steady, tmp / "s.parquet", tmp / "f.parquet",
                                 stiffness_path=f"results/cases/{name}/stiffness.parquet")
        case(), stress()  # warm: imports, numba from its cache
        rows[name] = (best(case, n), best(stress, n))
        (cw, cc), (sw, sc) = rows[name]
        print(f"case {name}: {cw:.3f} s wall, {cc:.3f} s CPU; stresses {sw:.3f} s wall, {sc:.3f} s CPU "
              f"= {100 * sw / cw:.1f} % wall, {100 * sc / cc:.1f} % CPU")
    sweeps = plan.sweeps["sweeps"]
    name = "speed"
    chunk = sweeps.chunks[name][0]
    batch = sweeps.batches[chunk["batch"]]
    n_points = len(batch.points)

    def sweep(prepare=False):
        if not prepare:
            run_batch(json.loads(json.dumps(batch.as_dict())), None, tmp / "p.parquet", tmp / "q.parquet",
                      base_dir=Path.cwd())
    cases = sweeps.specs[name]["cases"]
    sspec = json.loads(json.dumps({"cases": {c: st.stress_case_spec(c, plan.cases[c].stiffness_params,
                                                                  plan.cases[c].resolved["dynamics"]["friction_coefficient"])
                                             for c in cases},
                                   "points": st.sweep_point_dynamics(sweeps.chunks[name], sweeps.batches)}))
    stiff = {c: f"results/cases/{c}/stiffness.parquet" for c in cases}
    points_path = f"results/sweeps/{name}/points.parquet"
    n_all = len(io.read_table(points_path)[0])

    def sweep_stress(prepare=False):
        if prepare:
            contact_stress._quadrature.cache_clear()
            coating._layer_correction_table.cache_clear()
            return
        st.run_sweep_stresses(sspec, points_path, stiff, tmp / "ss.parquet")
    sweep(), sweep_stress()
    (pw, pc), (sw, sc) = best(sweep, n), best(sweep_stress, n)
    pw, pc, sw, sc = pw / n_points, pc / n_points, sw / n_all, sc / n_all
    print(f"sweep point ({name}, batch of {n_points}): {1e3 * pw:.1f} ms wall, {1e3 * pc:.1f} ms CPU; stresses "
          f"({n_all} points) {1e3 * sw:.1f} ms wall, {1e3 * sc:.1f} ms CPU per point = {100 * sw / pw:.1f} % wall, "
          f"{100 * sc / pc:.1f} % CPU")
    print(f"load average {os.getloadavg()}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 3)
