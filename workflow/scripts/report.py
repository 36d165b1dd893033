"""Snakemake adapter: claims.parquet and report.html."""
from pathlib import Path

from coatgear.figures.catalog import FE_STRESS_FIGURES, FE_VALIDATION_FIGURES
from coatgear.stages.jobserver import script_job

sm = snakemake  # noqa: F821 (injected by Snakemake)
fe_titles = {f"{f.stem}.png": f.title for f in (*FE_VALIDATION_FIGURES, *FE_STRESS_FIGURES)}
fe_figures = [(png, fe_titles[Path(png).name]) for png in getattr(sm.input, "fe_figures", [])]
fe_stress_figures = [(png, fe_titles[Path(png).name]) for png in getattr(sm.input, "fe_stress_figures", [])]
script_job(sm.log[0], "coatgear.stages.report:run_report", sm.input.summary, [tuple(f) for f in sm.params.figures],
           dict(sm.params.sweep_points), sm.params.reference, sm.params.provenance, sm.output.html,
           sm.output.claims, title="report",
           fe_comparison=getattr(sm.input, "fe_comparison", None), fe_figures=fe_figures,
           fe_summary=getattr(sm.input, "fe_summary", None), fe_reference=sm.params.fe_reference,
           sweep_references=dict(sm.params.sweep_references), stresses=sm.params.stresses,
           friction=sm.params.friction, series_speeds=list(getattr(sm.input, "series_speeds", [])),
           fe_stresses=getattr(sm.input, "fe_stresses", None), fe_stress_figures=fe_stress_figures)
