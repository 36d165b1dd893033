"""Coating-stress figure stage: the catalogue's stress figures from every case's stress table."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from .. import io
from .job import logger


def run_stress_figures(tables: str | dict, out_dir: str | Path) -> list[Path]:
    """Every figure of :data:`coatgear.figures.stresses.STRESS_FIGURES`; ``tables``: {case: (label, path)}."""
    from ..figures.stresses import STRESS_FIGURES

    tables = json.loads(tables) if isinstance(tables, str) else tables
    parts = []
    for case, (label, path) in tables.items():
        t, _ = io.read_table(path)
        parts.append(t.assign(case=case, label=label))
    table = pd.concat(parts, ignore_index=True)
    paths = []
    for fig in STRESS_FIGURES:
        paths += fig.draw(table, str(Path(out_dir) / fig.stem))
        logger.info(f"  {fig.stem}")
    return paths
