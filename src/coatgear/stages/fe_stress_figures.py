"""FE stress figure stage: the catalogue's figures of the gear FE model's coating stresses against the analytic ones."""

from __future__ import annotations

from pathlib import Path

from .. import io
from ._catalogue import draw_catalogue


def run_fe_stress_figures(compared_path: str | Path, out_dir: str | Path) -> list[Path]:
    """Every figure of :data:`coatgear.figures.catalog.FE_STRESS_FIGURES` from the comparison table
    (:func:`coatgear.stages.fe_stresses.run_fe_stress_comparison`)."""
    from ..figures.catalog import FE_STRESS_FIGURES

    return draw_catalogue(FE_STRESS_FIGURES, io.read_table(compared_path)[0], out_dir)
