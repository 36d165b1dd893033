"""Cold and no-op `snakemake -j2 all` from a fresh clone: wall and CPU seconds.

    python benchmarks/bench_workflow.py [--runs 3] [--jobs 2]

Each run clones the repository's committed HEAD into a temporary directory
(so the numba cache and results/ start empty), runs ``snakemake -jN all`` there,
then the no-op rerun. CPU seconds are those of Snakemake and every job it ran
(user + system of all waited-for child processes). Prints every run and the
best; the goals are at most 45 s wall and 60 CPU-s cold, at most 2 s no-op.
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def timed(cmd: list[str], cwd: Path) -> tuple[float, float]:
    """(wall s, CPU s of the command and its descendants)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=cwd, env=dict(os.environ, MPLBACKEND="Agg"), capture_output=True, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed:\n{proc.stderr[-3000:]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def one_run(jobs: int) -> dict:
    with tempfile.TemporaryDirectory(prefix="coatgear-bench-") as tmp:
        clone = Path(tmp) / "coatgear"
        subprocess.run(["git", "clone", "-q", str(REPO), str(clone)], check=True)
        env_cache = os.environ.pop("NUMBA_CACHE_DIR", None)  # the Snakefile's default: .cache/numba in the clone
        try:
            cmd = [sys.executable, "-m", "snakemake", "-j", str(jobs), "all"]
            cold = timed(cmd, clone)
            noop = min(timed(cmd, clone) for _ in range(3))
        finally:
            if env_cache is not None:
                os.environ["NUMBA_CACHE_DIR"] = env_cache
        n_jobs = len(list((clone / "results" / "logs").rglob("*.log")))
    return {"cold_wall_s": cold[0], "cold_cpu_s": cold[1], "noop_wall_s": noop[0], "noop_cpu_s": noop[1],
            "jobs": n_jobs}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args()
    print(f"machine: {os.cpu_count()} cores, Python {sys.version.split()[0]}; repository HEAD of {REPO}")
    runs = []
    for i in range(args.runs):
        r = one_run(args.jobs)
        runs.append(r)
        print(f"run {i + 1}: cold {r['cold_wall_s']:.1f} s wall, {r['cold_cpu_s']:.1f} CPU-s; "
              f"no-op {r['noop_wall_s']:.2f} s wall, {r['noop_cpu_s']:.2f} CPU-s; {r['jobs']} job logs")
    best = {k: min(r[k] for r in runs) for k in runs[0]}
    print(f"best of {len(runs)}: cold {best['cold_wall_s']:.1f} s wall (goal 45), {best['cold_cpu_s']:.1f} CPU-s "
          f"(goal 60); no-op {best['noop_wall_s']:.2f} s wall (goal 2), {best['noop_cpu_s']:.2f} CPU-s")


if __name__ == "__main__":
    main()
