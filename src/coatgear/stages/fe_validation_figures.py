"""FE-validation figure stage: the catalogue's FE-validation figures from the gathered tables."""

from __future__ import annotations

from pathlib import Path

from .. import io
from ._catalogue import draw_catalogue


def run_fe_validation_figures(comparison_path: str | Path, tvms_path: str | Path, curves_path: str | Path,
                              out_dir: str | Path) -> list[Path]:
    """Every figure of :data:`coatgear.figures.catalog.FE_VALIDATION_FIGURES`."""
    from ..figures.catalog import FE_VALIDATION_FIGURES, FEValidationInputs

    comparison, meta = io.read_table(comparison_path)
    inputs = FEValidationInputs(comparison=comparison, tvms=io.read_table(tvms_path)[0],
                                curves=io.read_table(curves_path)[0],
                                tvms_moduli_GPa=tuple(meta["fe_validation"]["tvms_moduli_GPa"]),
                                thickness_um=float(meta["thickness_um"]), substrate_E_GPa=float(meta["substrate_E_GPa"]))
    return draw_catalogue(FE_VALIDATION_FIGURES, inputs, out_dir)
