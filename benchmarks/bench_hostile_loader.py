"""How fast `coatgear check` refuses a hostile config file: wall and CPU seconds, best of N.

    python benchmarks/bench_hostile_loader.py [--repeats 5]

Issue 24 asks that an alias bomb be refused within a second; the tests only guard against a
hang (tests/test_hostile_config.py, HANG_GUARD_S). The inputs are the tests' own: the alias
bomb (1e9 nodes if expanded), 3000 nested brackets, a 1.5 MB file, a recursive alias.
Prints each with the load average (other work on the machine stretches wall time).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import os
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from test_hostile_config import FILES  # noqa: E402

from coatgear import cli  # noqa: E402

INPUTS = ("bomb.yaml", "deep.yaml", "big.yaml", "recursive.yaml")


def best(repeats: int, fn) -> tuple[float, float]:
    walls, cpus = [], []
    for _ in range(repeats):
        w0, c0 = time.perf_counter(), time.process_time()
        fn()
        walls.append(time.perf_counter() - w0)
        cpus.append(time.process_time() - c0)
    return min(walls), min(cpus)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f}; best of {args.repeats}")
    print(f"{'input':18s}{'wall [s]':>10s}{'CPU [s]':>10s}  exit")
    with tempfile.TemporaryDirectory() as tmp:
        for name in INPUTS:
            path = Path(tmp) / name
            path.write_bytes(FILES[name][0])
            codes = []

            def check():
                with contextlib.redirect_stderr(io.StringIO()):
                    codes.append(cli.main(["check", str(path)]))

            wall, cpu = best(args.repeats, check)
            print(f"{name:18s}{wall:10.3f}{cpu:10.3f}  {codes[-1]}")
    print("target (issue 24): the alias bomb refused within 1 s")


if __name__ == "__main__":
    main()
