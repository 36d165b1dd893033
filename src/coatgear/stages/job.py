"""Running one workflow job: its log, its timing, and one clear line for a user error.

Every Snakemake adapter calls :func:`run_job` with one stage function. The job's
log records what the job is (stage, cases, key), what the stage reported through
the ``coatgear`` logger (parameters that matter, solver statistics, progress),
every warning, and the wall and CPU time. An error a user can cause (bad input,
a diverged run) ends the job with one line on stderr naming the cases; anything
else is a bug and keeps its traceback.
"""

from __future__ import annotations

import logging
import sys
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
