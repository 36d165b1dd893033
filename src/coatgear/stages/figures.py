"""Figure stages: every case figure of the catalogue, and every figure of one sweep."""

from __future__ import annotations

from pathlib import Path
from typing import Mapping

from .. import io
from ._spec import as_params
from .job import logger
from .summary import iso_reference


def run_case_figures(cases: str | Mapping, reference_case: str, summary_path: str | Path,
                     out_dir: str | Path) -> list[Path]:
    """Every figure of :data:`coatgear.figures.catalog.CASE_FIGURES` for the configured cases.

    ``cases[name]`` holds ``label``, ``ingested``, ``stiffness_params`` and the paths of its
    ``stiffness``, ``steady``, ``poincare`` and ``spectrum`` tables.
    """
    from ..figures.catalog import CASE_FIGURES, CaseFigureInputs

    cases = as_params(cases)
    label = {n: c["label"] for n, c in cases.items()}
    ref = cases[reference_case]
    summary, _ = io.read_table(summary_path)
    inputs = CaseFigureInputs(
        stiffness={label[n]: io.read_table(c["stiffness"])[0] for n, c in cases.items()},
        steady={label[n]: io.read_table(c["steady"])[0] for n, c in cases.items()},
        builtin=tuple(label[n] for n, c in cases.items() if not c["ingested"]),
        reference=label[reference_case],
        reference_poincare=io.read_table(ref["poincare"])[0],
        reference_spectrum=io.read_table(ref["spectrum"])[0],
        iso=iso_reference(ref["stiffness_params"]),
        summary=summary.assign(case=summary["label"]),
    )
    paths = []
    for fig in CASE_FIGURES:
        paths += fig.draw(inputs, str(Path(out_dir) / fig.stem))
        logger.info(f"  {fig.stem}")
    return paths


def run_sweep_figures(name: str, spec: str | Mapping, points_path: str | Path, poincare_path: str | Path,
                      context: str | Mapping, out_dir: str | Path) -> list[Path]:
    """Every figure the catalogue has for one sweep (``sweep_{name}_{kind}.png/.svg``)."""
    from ..figures.catalog import SweepFigureContext, sweep_figures

    spec, context = as_params(spec), as_params(context)
    ctx = SweepFigureContext(marks=tuple(tuple(m) for m in context["marks"]),
                             substrate_E_GPa=context["substrate_E_GPa"], labels=context["labels"])
    points, _ = io.read_table(points_path)
    poincare, _ = io.read_table(poincare_path)
    paths = []
    for fig, stem, _ in sweep_figures(name, spec):
        paths += fig.draw(points, poincare, ctx, str(Path(out_dir) / stem))
        logger.info(f"  {stem}")
    return paths
