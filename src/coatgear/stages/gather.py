"""The gather rules (``sweep_gather``, ``continuation_gather``) as one call each.

Both run in a thread of the Snakemake process (``run:`` rules with ``force-use-threads``
in ``profiles/default``): reading and labelling a few small tables costs less than
starting an interpreter for them. Each function takes the rule's parameters as the
canonical JSON the rule carries and its inputs as Snakemake lists them, and runs the
stage's ``gather`` as one logged job (:func:`coatgear.stages.job.run_job`): forked from
the job server where the run has one (:func:`coatgear.stages.jobserver.run_in_server`, so
the Snakemake process never imports the sweep stage, pandas and pyarrow: 0.7 CPU-s), else here.

A module of its own, imported by no stage: the content keys of sweep batches and
continuation runs hash :mod:`.sweep` and :mod:`.continuation`, which these wrappers
must not rekey.
"""

from __future__ import annotations

import json
import threading
from pathlib import Path
from typing import Sequence

from . import jobserver
from .job import run_job

# Jobs in threads of one process share the "coatgear" logger (and the warnings filter):
# one gather at a time keeps each job's log to its own lines. A gather takes well under a second.
_ONE_AT_A_TIME = threading.Lock()


def _gather(log_path, fn_ref: str, *args, title: str) -> None:
    if jobserver.run_in_server(log_path, fn_ref, *args, title=title):
        return
    fn = jobserver.resolve(fn_ref)
    with _ONE_AT_A_TIME:
        run_job(log_path, fn, *args, title=title)


def sweep_gather_job(sweep: str, spec_json: str, chunks_json: str, points: Sequence[str], poincare: Sequence[str],
                     out_points: str | Path, out_poincare: str | Path, log_path: str | Path) -> None:
    """One sweep's batches into ``points.parquet`` and ``poincare.parquet`` (:func:`.sweep.gather`).

    ``points`` and ``poincare`` are the batches' tables, ``<batch key>/points.parquet`` and
    ``<batch key>/poincare.parquet`` (the rule's inputs).
    """
    files = {Path(p).parent.name: {"points": str(p)} for p in points}
    for q in poincare:
        files[Path(q).parent.name]["poincare"] = str(q)
    _gather(log_path, "coatgear.stages.sweep:gather", sweep, json.loads(spec_json), json.loads(chunks_json), files,
            out_points, out_poincare, title=f"gather sweep {sweep}")


def continuation_gather_job(sweep: str, spec_json: str, runs_json: str, run_files: Sequence[str],
                            out_branches: str | Path, out_bifurcations: str | Path, log_path: str | Path) -> None:
    """A continuation sweep's runs into ``branches.parquet`` and ``bifurcations.parquet`` (:func:`.continuation.gather`).

    ``run_files`` are the runs' branch tables, each named ``<run key>.parquet`` (a run that
    two entries of the sweep share is one file).
    """
    files = {Path(path).stem: str(path) for path in run_files}
    _gather(log_path, "coatgear.stages.continuation:gather", sweep, json.loads(spec_json), json.loads(runs_json),
            files, out_branches, out_bifurcations, title=f"gather continuation sweep {sweep}")
