"""What the figure stages of one table share: draw every figure of a catalogue tuple into a folder."""

from __future__ import annotations

from pathlib import Path

from .job import logger


def draw_catalogue(figures, data, out_dir: str | Path) -> list[Path]:
    """``fig.draw(data, <out_dir>/<fig.stem>)`` for each figure of ``figures`` (a catalogue tuple of
    :mod:`coatgear.figures.catalog`); returns every file written."""
    paths = []
    for fig in figures:
        paths += fig.draw(data, str(Path(out_dir) / fig.stem))
        logger.info(f"  {fig.stem}")
    return paths
