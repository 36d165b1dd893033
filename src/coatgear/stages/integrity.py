"""Integrity of the results: every file the pipeline writes has a checksum record; nothing untrusted is used.

Writers record each file's sha256, size and modification time beside it
(:func:`coatgear.io.record_checksum`, in a hidden ``.checksums/`` folder). Before a
run (a dry run too), :func:`set_aside_untrusted` moves every planned output that
was truncated, edited or left without a record into ``results/quarantine/``, so
Snakemake recomputes it (a deleted one is missing and recomputed anyway): a
corrupted store file is never copied or read onward, and a hand-edited table is
kept for its author, not lost. ``python -m coatgear.check_outputs`` checks a finished ``results/`` in full.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Iterable

from ..io import checksum_record_path, integrity_problem


def untrusted(paths: Iterable[str | Path], full: bool = False) -> list[tuple[Path, str]]:
    """(path, problem) of every file that exists, or is recorded, and cannot be trusted."""
    out = []
    for p in map(Path, paths):
        problem = integrity_problem(p, full=full)
        if problem is not None and problem != "missing":
            out.append((p, problem))
    return out


def set_aside_untrusted(paths: Iterable[str | Path], root: str | Path, quarantine: str | Path) -> list[str]:
    """Move the untrusted files among *paths* (under *root*) into *quarantine*; one line for each."""
    lines = []
    for p, problem in untrusted(paths):
        record = checksum_record_path(p)
        if problem == "deleted":
            lines.append(f"{p} was deleted: recomputing it")
        else:
            target = Path(quarantine) / p.relative_to(root)
            target.parent.mkdir(parents=True, exist_ok=True)
            os.replace(p, target)
            lines.append(f"{p} {problem}: moved to {target}, recomputing it")
        if record.exists():
            record.unlink()
    return lines
