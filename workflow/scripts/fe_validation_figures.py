"""Snakemake adapter: the FE-validation figure (Fig. 5, FE variant)."""
from pathlib import Path

from coatgear.stages.fe_validation_figures import run_fe_validation_figures
from coatgear.stages.job import run_script_job

sm = snakemake  # noqa: F821 (injected by Snakemake)
run_script_job(sm.log[0], run_fe_validation_figures, sm.input.comparison, sm.input.tvms, sm.input.builtin_curves,
               Path(sm.output[0]).parent, title="FE validation: figure")
