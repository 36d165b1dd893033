"""Figure stages: every case figure of the catalogue, and every figure of one sweep."""

from __future__ import annotations

from pathlib import Path
from typing import Mapping

from .. import io
from ._spec import as_params
from .job import logger
from .summary import iso_reference


def run_case_figures(cases: str | Mapping, reference_case: str, summary_path: str | Path,
                     out_dir: str | Path, series: str | None = None) -> list[Path]:
    """Every figure of :data:`coatgear.figures.catalog.CASE_FIGURES` for the configured cases, or with
    ``series`` (a further coating series' reference case) those of
    :data:`~coatgear.figures.catalog.SERIES_FIGURES` for its cases (``series_{series}_{stem}``).

    ``cases[name]`` holds ``label``, ``ingested``, ``stiffness_params`` and the paths of its
    ``stiffness``, ``steady``, ``poincare`` and ``spectrum`` tables. The cases are drawn in
    the order of coating modulus, then thickness (from the summary), labelled with
    :func:`coatgear.figures.style.case_label`; the cross-case figures draw their differences
    from the uncoated case (:func:`coatgear.figures.catalog.difference_reference`).
    """
    from ..figures.catalog import (CASE_FIGURES, SERIES_FIGURES, CaseFigureInputs, difference_reference, order_cases,
                                   series_figure_stem)
    from ..figures.style import case_label

    cases = as_params(cases)
    summary, _ = io.read_table(summary_path)
    by_name = summary.set_index("case")
    varied = {n: {"E_c_GPa": by_name.at[n, "E_c_GPa"], "thickness_um": by_name.at[n, "coating_thickness_um"],
                  "E_s_GPa": c["stiffness_params"]["substrate"]["E_GPa"]} for n, c in cases.items()}
    order = order_cases(varied)
    label = {n: case_label(cases[n]["label"]) for n in order}
    diff_ref, uncoated = difference_reference(varied, reference_case)
    ref = cases[reference_case]
    inputs = CaseFigureInputs(
        stiffness={label[n]: io.read_table(cases[n]["stiffness"])[0] for n in order},
        steady={label[n]: io.read_table(cases[n]["steady"])[0] for n in order},
        builtin=tuple(label[n] for n in order if not cases[n]["ingested"]),
        reference=label[reference_case],
        reference_poincare=io.read_table(ref["poincare"])[0],
        reference_spectrum=io.read_table(ref["spectrum"])[0],
        iso=iso_reference(ref["stiffness_params"]),
        summary=by_name.loc[order].reset_index().assign(case=[label[n] for n in order]),
        difference_reference=label[diff_ref],
        difference_text="uncoated" if uncoated else label[diff_ref],
    )
    logger.info(f"  cases in order: {', '.join(order)}; differences from {diff_ref!r}"
                + ("" if uncoated else " (no case is uncoated: the configured reference_case)"))
    paths = []
    for fig in CASE_FIGURES if series is None else SERIES_FIGURES:
        stem = fig.stem if series is None else series_figure_stem(series, fig)
        paths += fig.draw(inputs, str(Path(out_dir) / stem))
        logger.info(f"  {stem}")
    return paths


def run_sweep_figures(name: str, spec: str | Mapping, points_path: str | Path, poincare_path: str | Path,
                      context: str | Mapping, out_dir: str | Path) -> list[Path]:
    """Every figure the catalogue has for one sweep (``sweep_{name}_{kind}.png/.svg``)."""
    from ..figures.catalog import SweepFigureContext, sweep_figures

    spec, context = as_params(spec), as_params(context)
    ctx = SweepFigureContext(marks=tuple(tuple(m) for m in context["marks"]),
                             substrate_E_GPa=context["substrate_E_GPa"], labels=context["labels"],
                             case_order=tuple(context.get("case_order", ())),
                             reference=context.get("reference", ""),
                             reference_uncoated=context.get("reference_uncoated", True))
    points, _ = io.read_table(points_path)
    poincare, _ = io.read_table(poincare_path)
    paths = []
    for fig, stem, _ in sweep_figures(name, spec):
        paths += fig.draw(points, poincare, ctx, str(Path(out_dir) / stem))
        logger.info(f"  {stem}")
    return paths


#: What the case figures read of each case.
FIGURE_PRODUCTS = ("stiffness", "steady", "poincare", "spectrum", "metrics")


def run_compare_figures(plans: Mapping, reference: str, results_dir: str | Path, out_dir: str | Path) -> list[Path]:
    """The case figures of just these computed cases (``plans``: name -> case plan), into ``out_dir``.

    The same drawing as the workflow's ``figures`` job (:func:`run_case_figures`) over a summary of these
    cases (:func:`coatgear.stages.summary.run_summary`, written beside them), from the keyed store under
    ``results_dir``: nothing is computed, and a case that is not computed is the caller's to refuse.
    """
    from .store import store_file
    from .summary import run_summary

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    files = {n: {w: str(store_file(results_dir, p, w)) for w in FIGURE_PRODUCTS} for n, p in plans.items()}
    summary = run_summary({n: {"label": p.label, "E_c_GPa": p.resolved["coating"]["E_GPa"], "ingested": p.ingested,
                               "thickness_um": p.resolved["coating"]["thickness_um"],
                               "stiffness_params": p.stiffness_params, "metrics": files[n]["metrics"],
                               "stiffness": files[n]["stiffness"],
                               "keys": {"stiffness": p.stiffness_key, "dynamics": p.dynamics_key,
                                        "analysis": p.analysis_key}}
                           for n, p in plans.items()}, out_dir / "summary.parquet")
    cases = {n: {"label": p.label, "ingested": p.ingested, "stiffness_params": p.stiffness_params,
                 **{w: files[n][w] for w in ("stiffness", "steady", "poincare", "spectrum")}}
             for n, p in plans.items()}
    return run_case_figures(cases, reference, summary, out_dir)
