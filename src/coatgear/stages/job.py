"""Running one workflow job: its log, its timing, and one clear line for a user error.

Every Snakemake adapter calls :func:`run_script_job` (:func:`run_job`, then the end of
its process) with one stage function. The job's
log records what the job is (stage, cases, key), what the stage reported through
the ``coatgear`` logger (parameters that matter, solver statistics, progress),
every warning, and the wall and CPU time. An error a user can cause (bad input,
a diverged run) ends the job with one line on stderr naming the cases; anything
else is a bug and keeps its traceback.
"""

from __future__ import annotations

import logging
import os
import sys
import threading
import time
import traceback
import warnings
from pathlib import Path

from .._version import __version__

logger = logging.getLogger("coatgear")

# (module, class) of the errors a user can cause. Looked up in sys.modules: a job
# that never imported a module cannot have raised its error, and importing it
# here would cost the job numba or pandas it does not use.
_USER_ERRORS = (
    ("coatgear.config.schema", "ConfigError"),
    ("coatgear.dynamics.simulate", "DynamicsError"),
    ("coatgear.geometry", "GeometryError"),
    ("coatgear.stiffness.table", "StiffnessTableError"),
)


def is_user_error(exc: BaseException) -> bool:
    types = [ValueError, FileNotFoundError, IsADirectoryError]
    types += [getattr(sys.modules[m], c) for m, c in _USER_ERRORS if m in sys.modules]
    return isinstance(exc, tuple(types))


def _format_fact(value) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def run_job(log_path: str | Path, fn, *args, title: str, facts: dict | None = None, **kwargs):
    """Run ``fn(*args, **kwargs)`` as one job, logging to *log_path*; returns its result."""
    path = Path(log_path)
    path.parent.mkdir(parents=True, exist_ok=True)
    handler = logging.FileHandler(path, mode="w", encoding="utf-8")
    handler.setFormatter(logging.Formatter("%(message)s"))
    logger.addHandler(handler)
    logger.setLevel(logging.INFO)
    logger.propagate = False
    wall0, cpu0 = time.perf_counter(), time.process_time()
    logger.info(f"coatgear {__version__}: {title}")
    for k, v in (facts or {}).items():
        logger.info(f"  {k}: {_format_fact(v)}")
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            try:
                result = fn(*args, **kwargs)
            finally:
                for w in caught:
                    logger.info(f"warning: {w.category.__name__}: {w.message} ({w.filename}:{w.lineno})")
    except Exception as exc:
        if not is_user_error(exc):
            logger.info(traceback.format_exc())
            raise
        message = f"coatgear: {title}: {exc}"
        logger.info(message + "\n" + traceback.format_exc())
        sys.stderr.write(message + "\n")
        sys.exit(1)
    finally:
        logger.info(f"wall {time.perf_counter() - wall0:.3f} s, CPU {time.process_time() - cpu0:.3f} s")
        logger.removeHandler(handler)
        handler.close()
    return result


def run_script_job(log_path: str | Path, fn, *args, title: str, facts: dict | None = None, **kwargs):
    """:func:`run_job` in a process of its own (a Snakemake ``script:`` job), then end that process.

    Once the stage has returned, every file it wrote is closed and renamed into place and
    its log handler is closed. What remains is the interpreter's teardown — freeing
    numba's compiled code and the module state of pandas, pyarrow and matplotlib — which
    changes no file and costs 0.2–0.5 CPU-s per job (about 6 of a cold ``all``'s CPU
    seconds), so the process ends with ``os._exit(0)`` after logging and the standard
    streams are flushed. A failure leaves as :func:`run_job` leaves. Not for code that
    shares its process: a ``run:`` rule, a test, the CLI.
    """
    if threading.current_thread() is not threading.main_thread():
        raise RuntimeError("run_script_job ends its process: call it from a script job's main thread only")
    run_job(log_path, fn, *args, title=title, facts=facts, **kwargs)
    logging.shutdown()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(0)


class Annotation:
    """A job parameter that names a job without determining its output (e.g. the cases sharing a key).

    Snakemake compares job parameters of builtin types only when it decides what to
    rerun, so wrapping the case names in this class means that adding a case with
    the same physics, or renaming one, reruns nothing.
    """

    def __init__(self, text: str):
        self.text = text

    def __str__(self) -> str:
        return self.text

    def __format__(self, spec: str) -> str:
        return format(self.text, spec)
