"""Cold and no-op `snakemake -j2 all` from a fresh clone: wall and CPU seconds.

    python benchmarks/bench_workflow.py [--runs 3] [--jobs 2] [--python python3]

As a new user would run it: the README's main command installs coatgear into a fresh
venv (`pip install -c requirements.lock -e .`, timed separately and not part of the goal:
it is pip's download and install), then every run clones the repository's committed
HEAD afresh to the same path (so the numba cache and results/ start empty), runs
``snakemake -jN all`` there, then the no-op rerun. The venv has no cluster extra, as the
README's first command: Snakemake imports every installed executor plugin at start-up,
and the SLURM plugin alone brings pandas into every Snakemake call (about 0.6 s).
CPU seconds are those of Snakemake and every job it ran (user + system of all
waited-for child processes). Prints every run with the load average before and after it (the
machine's other work stretches wall time far more than CPU time) and the best; the goals
(issue 23) are at most 30 s wall and 45 CPU-s cold, at most 2 s no-op.
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def timed(cmd: list[str], cwd: Path, env: dict) -> tuple[float, float]:
    """(wall s, CPU s of the command and its descendants)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed:\n{proc.stderr[-3000:]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def install(root: Path, python: str) -> tuple[Path, Path]:
    """A fresh venv with coatgear installed editable from ``root/coatgear`` (README command 1)."""
    clone = root / "coatgear"
    subprocess.run(["git", "clone", "-q", str(REPO), str(clone)], check=True)
    venv = root / "venv"
    subprocess.run([python, "-m", "venv", str(venv)], check=True)
    t0 = time.perf_counter()
    subprocess.run([str(venv / "bin" / "pip"), "install", "-q", "-c", str(clone / "requirements.lock"), "-e",
                    str(clone)], check=True)
    print(f"pip install -c requirements.lock -e . : {time.perf_counter() - t0:.0f} s (not part of the goal)")
    return clone, venv / "bin" / "python"


def one_run(clone: Path, python: Path, jobs: int) -> dict:
    shutil.rmtree(clone)
    subprocess.run(["git", "clone", "-q", str(REPO), str(clone)], check=True)
    # the venv first on PATH, as after `. .venv/bin/activate`; the Snakefile's default numba
    # cache (.cache/numba in the clone), so the kernels are compiled afresh
    env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CACHE_DIR", "COATGEAR_CACHE_DIR", "PYTHONPATH")}
    env.update(MPLBACKEND="Agg", VIRTUAL_ENV=str(python.parents[1]), PATH=f"{python.parent}:{env.get('PATH', '')}")
    cmd = [str(python), "-m", "snakemake", "-j", str(jobs), "all"]
    load_before = os.getloadavg()[0]
    cold = timed(cmd, clone, env)
    load_after = os.getloadavg()[0]
    noop = min(timed(cmd, clone, env) for _ in range(3))
    n_jobs = len(list((clone / "results" / "logs").rglob("*.log")))
    return {"cold_wall_s": cold[0], "cold_cpu_s": cold[1], "noop_wall_s": noop[0], "noop_cpu_s": noop[1],
            "jobs": n_jobs, "load": (load_before, load_after)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--python", default="python3", help="the system Python the README starts from")
    args = ap.parse_args()
    print(f"machine: {os.cpu_count()} cores, Python {sys.version.split()[0]}; repository HEAD of {REPO}")
    runs = []
    with tempfile.TemporaryDirectory(prefix="coatgear-bench-") as tmp:
        clone, python = install(Path(tmp), args.python)
        for i in range(args.runs):
            r = one_run(clone, python, args.jobs)
            runs.append(r)
            print(f"run {i + 1}: cold {r['cold_wall_s']:.1f} s wall, {r['cold_cpu_s']:.1f} CPU-s; "
                  f"no-op {r['noop_wall_s']:.2f} s wall, {r['noop_cpu_s']:.2f} CPU-s; {r['jobs']} job logs; "
                  f"load {r['load'][0]:.2f} -> {r['load'][1]:.2f}", flush=True)
    best = {k: min(r[k] for r in runs) for k in runs[0] if k != "load"}
    print(f"best of {len(runs)}: cold {best['cold_wall_s']:.1f} s wall (goal 30), {best['cold_cpu_s']:.1f} CPU-s "
          f"(goal 45); no-op {best['noop_wall_s']:.2f} s wall (goal 2), {best['noop_cpu_s']:.2f} CPU-s")


if __name__ == "__main__":
    main()
