"""Pipeline runs shared by the tests of one pytest run, in one process or over pytest-xdist's workers.

The base run — :data:`SMALL_CONFIG` through ``snakemake -j2 all`` — is what most workflow
tests inspect or copy (``base_run`` in tests/test_workflow.py). It starts in the background
when the first test of a run that selects one of those tests is set up (the first process to
get there starts it; the others find it started), so the other tests run meanwhile, and each
test that needs it waits for it to finish. Its first job, ``warm_numba``, compiles the numba
kernels into the session's cache (NUMBA_CACHE_DIR, tests/conftest.py), the main kernel and
the orbit kernel in two processes at once: every test process waits for that job before its
first test, so the kernels compile once per run and no two processes compile them at once.

The run is owned by the pytest run that started it: it is stopped (its process group killed)
if that run ends first, e.g. on Ctrl-C.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[1]
SNAKEFILE = REPO / "Snakefile"

# Two cases, 40 mesh periods of 32 samples: each stage, the cross-case figures (differences from
# the uncoated case) and the report; the steady window (the last 20 periods) is settled period-1.
SMALL_CONFIG = {
    "solver": {"span_mesh_periods": 40, "samples_per_mesh_period": 32},
    "stiffness": {"n_phase": 200},
    "cases": {
        "soft": {"label": "E_c = 105 GPa", "coating": {"E_GPa": 105.0}},
        "uncoated": {"label": "uncoated", "coating": {"E_GPa": 210.0}},
    },
}

TIMEOUT_S = 900

# Runs the command with its output in a log file and writes its exit status last (atomically);
# stops it when the watched process (the pytest run that owns it) is gone.
_RUNNER = r"""
import os, signal, subprocess, sys, time
status, log, owner, cmd = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4:]
with open(log, "w") as out:
    proc = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT, start_new_session=True)
    while True:
        try:
            rc = proc.wait(timeout=0.5)
            break
        except subprocess.TimeoutExpired:
            try:
                os.kill(owner, 0)
            except ProcessLookupError:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()
                sys.exit(1)
with open(status + ".tmp", "w") as f:
    f.write(str(rc))
os.replace(status + ".tmp", status)
"""


def write_config(workdir: Path, config: dict) -> None:
    (workdir / "config").mkdir(parents=True, exist_ok=True)
    (workdir / "config" / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=True))


def snakemake_env() -> dict[str, str]:
    """The environment of a test's Snakemake run: the session's caches (conftest.py), no display."""
    return dict(os.environ, MPLBACKEND="Agg")


def owner_pid() -> int:
    """The pytest run's own process: pytest-xdist's controller for a worker, else this process."""
    return os.getppid() if os.environ.get("PYTEST_XDIST_WORKER") else os.getpid()


class SharedRun:
    """One ``snakemake`` run in ``root/name`` that any test process of the run can start and wait for."""

    def __init__(self, root: Path, name: str, config: dict, *args: str):
        self.workdir = root / name
        self.config, self.args = config, args
        self._started = root / f"{name}.started"
        self._status = root / f"{name}.status"
        self._log = root / f"{name}.log"

    def start_once(self) -> None:
        """Start the run unless a process of this pytest run already has."""
        try:
            fd = os.open(self._started, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
        except FileExistsError:
            return
        os.close(fd)
        write_config(self.workdir, self.config)
        cmd = [sys.executable, "-m", "snakemake", "-s", str(SNAKEFILE), *self.args]
        subprocess.Popen([sys.executable, "-c", _RUNNER, str(self._status), str(self._log), str(owner_pid()), *cmd],
                         cwd=self.workdir, env=snakemake_env(), stdin=subprocess.DEVNULL,
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)

    def _wait(self, done) -> None:
        if not self._started.exists():
            self.start_once()
        deadline = time.monotonic() + TIMEOUT_S
        while not (done() or self._status.exists()):
            if time.monotonic() > deadline:
                raise AssertionError(f"{self.workdir}: not finished after {TIMEOUT_S} s")
            time.sleep(0.1)

    def wait_for_kernels(self) -> None:
        """Until the run's warm_numba job has compiled the kernels (or the run has ended)."""
        self._wait(lambda: any((self.workdir / "results" / "store" / "numba").glob("*.done")))

    def result(self) -> Path:
        """The finished run's directory; an AssertionError with the end of its log if it failed."""
        self._wait(lambda: False)
        rc = int(self._status.read_text())
        if rc != 0:
            log = self._log.read_text()
            raise AssertionError(f"snakemake {' '.join(self.args)} in {self.workdir} failed (exit {rc}):\n"
                                 f"{log[-6000:]}")
        return self.workdir


# The shared runs by the name of the fixture that gives each (its tests start it), from the folder
# that every process of one pytest run sees.
SHARED_RUNS = {"base_run": lambda root: SharedRun(root, "base_run", SMALL_CONFIG, "-j2", "all")}
