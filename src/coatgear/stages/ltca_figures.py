"""LTCA figure stage: the catalogue's LTCA figures (the Harris map) from the Harris-map table."""

from __future__ import annotations

from pathlib import Path

from .. import io
from .job import logger


def run_ltca_figures(harris_path: str | Path, out_dir: str | Path) -> list[Path]:
    """Every figure of :data:`coatgear.figures.catalog.LTCA_FIGURES`."""
    from ..figures.catalog import LTCA_FIGURES

    table, _ = io.read_table(harris_path)
    paths = []
    for fig in LTCA_FIGURES:
        paths += fig.draw(table, str(Path(out_dir) / fig.stem))
        logger.info(f"  {fig.stem}")
    return paths
