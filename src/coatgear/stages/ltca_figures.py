"""LTCA figure stage: the catalogue's LTCA figures (the Harris map) from the Harris-map table."""

from __future__ import annotations

from pathlib import Path

from .. import io
from ._catalogue import draw_catalogue


def run_ltca_figures(harris_path: str | Path, out_dir: str | Path) -> list[Path]:
    """Every figure of :data:`coatgear.figures.catalog.LTCA_FIGURES`."""
    from ..figures.catalog import LTCA_FIGURES

    return draw_catalogue(LTCA_FIGURES, io.read_table(harris_path)[0], out_dir)
