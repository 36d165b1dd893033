"""Runs shared by the tests of one pytest run, in one process or over pytest-xdist's workers.

- The numba warm-up (:func:`kernel_warm_up`): the pipeline's ``warm_numba`` compiles the main
  kernel and the orbit kernel into the session's cache (NUMBA_CACHE_DIR, tests/conftest.py),
  in two processes at once. A run of several test modules starts it with its first test,
  and every test process waits for it before its first test: the kernels compile once per
  run, two at a time, and every other process (the in-process tests, Snakemake's jobs, fresh
  interpreters) loads them.
- The base run (:data:`SHARED_RUNS`): :data:`SMALL_CONFIG` through ``snakemake -j2 all``,
  what most workflow tests inspect or copy (``base_run`` in tests/test_workflow.py). It
  starts in the background once the kernels are compiled, if the run selects one of those
  tests, and each of them waits for it to finish; the other tests run meanwhile.

The first process to get there starts each (the others find it started). A run is owned by
the pytest run that started it: it is stopped (its process group killed) if that pytest run
ends first, e.g. on Ctrl-C.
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


class Background:
    """A command in ``root/name`` that any test process of the run can start (once) and wait for."""

    def __init__(self, root: Path, name: str, cmd: list[str]):
        self.workdir = root / name
        self.cmd = cmd
        self._started = root / f"{name}.started"
        self._status = root / f"{name}.status"
        self._log = root / f"{name}.log"

    def prepare(self) -> None:
        self.workdir.mkdir(parents=True, exist_ok=True)

    def start_once(self) -> None:
        """Start the command unless a process of this pytest run already has."""
        try:
            fd = os.open(self._started, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
        except FileExistsError:
            return
        os.close(fd)
        self.prepare()
        subprocess.Popen([sys.executable, "-c", _RUNNER, str(self._status), str(self._log), str(owner_pid()),
                          *self.cmd], cwd=self.workdir, env=snakemake_env(), stdin=subprocess.DEVNULL,
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)

    def wait(self) -> int:
        """Its exit status, once it has ended (it is started if no process has yet)."""
        self.start_once()
        deadline = time.monotonic() + TIMEOUT_S
        while not self._status.exists():
            if time.monotonic() > deadline:
                raise AssertionError(f"{self.workdir}: {' '.join(self.cmd)} not finished after {TIMEOUT_S} s")
            time.sleep(0.1)
        return int(self._status.read_text())

    def log_tail(self, n: int = 6000) -> str:
        return self._log.read_text()[-n:]


def kernel_warm_up(root: Path) -> Background:
    """The pipeline's own warm-up (``warm_numba``): the main and the orbit kernel, in two processes at once."""
    code = "from coatgear.stages.dynamics import warm_numba; warm_numba()"
    return Background(root, "numba_warm_up", [sys.executable, "-c", code])


class SharedRun(Background):
    """``snakemake`` of *config* in ``root/name``, started once per pytest run."""

    def __init__(self, root: Path, name: str, config: dict, *args: str):
        super().__init__(root, name, [sys.executable, "-m", "snakemake", "-s", str(SNAKEFILE), *args])
        self.config, self.args = config, args

    def prepare(self) -> None:
        write_config(self.workdir, self.config)

    def result(self) -> Path:
        """The finished run's directory; an AssertionError with the end of its log if it failed."""
        rc = self.wait()
        if rc != 0:
            raise AssertionError(f"snakemake {' '.join(self.args)} in {self.workdir} failed (exit {rc}):\n"
                                 f"{self.log_tail()}")
        return self.workdir


# The shared runs by the name of the fixture that gives each (its tests start it), from the folder
# that every process of one pytest run sees.
SHARED_RUNS = {"base_run": lambda root: SharedRun(root, "base_run", SMALL_CONFIG, "-j2", "all")}
