"""Figure stage of a continuation sweep: every continuation figure the catalogue has for it."""

from __future__ import annotations

from pathlib import Path
from typing import Mapping

from .. import io
from ._spec import as_params
from .job import logger


def run_figures(name: str, spec: str | Mapping, branches_path: str | Path, bifurcations_path: str | Path,
                compare_path: str | Path | None, context: str | Mapping, out_dir: str | Path) -> list[Path]:
    """Every continuation figure the catalogue has for one sweep (``sweep_{name}_{kind}.png/.svg``).

    ``compare_path``: the points of the brute-force sweep named by ``compare_with`` (or None).
    """
    from ..figures.catalog import ContinuationFigureInputs, sweep_figures

    spec, context = as_params(spec), as_params(context)
    inputs = ContinuationFigureInputs(
        branches=io.read_table(branches_path)[0], bifurcations=io.read_table(bifurcations_path)[0],
        compare=io.read_table(compare_path)[0] if compare_path else None,
        labels=context["labels"], substrate_E_GPa=context["substrate_E_GPa"],
        case_E_GPa=context["case_E_GPa"])
    paths = []
    for fig, stem, _ in sweep_figures(name, spec):
        paths += fig.draw(inputs, str(Path(out_dir) / stem))
        logger.info(f"  {stem}")
    return paths
