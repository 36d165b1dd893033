"""Snakemake adapter: every figure of one sweep."""
from pathlib import Path

from coatgear.stages.figures import run_sweep_figures
from coatgear.stages.job import run_script_job

sm = snakemake  # noqa: F821 (injected by Snakemake)
run_script_job(sm.log[0], run_sweep_figures, sm.params.name, sm.params.spec, sm.input.points, sm.input.poincare,
               sm.params.context, Path(sm.output[0]).parent, title=f"figures of sweep {sm.params.name}")
