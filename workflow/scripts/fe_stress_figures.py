"""Snakemake adapter: the figure of the gear FE model's coating stresses against the analytic ones."""
from pathlib import Path

from coatgear.stages.jobserver import script_job

sm = snakemake  # noqa: F821 (injected by Snakemake)
script_job(sm.log[0], "coatgear.stages.fe_stress_figures:run_fe_stress_figures", sm.input[0], Path(sm.output[0]).parent,
           title="FE validation: coating-stress figure")
