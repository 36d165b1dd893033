"""Snakemake adapter: every case figure of the catalogue."""
from pathlib import Path

from coatgear.stages.jobserver import script_job

sm = snakemake  # noqa: F821 (injected by Snakemake)
script_job(sm.log[0], "coatgear.stages.figures:run_case_figures", sm.params.cases, sm.params.reference,
           sm.input.summary, Path(sm.output[0]).parent, sm.params.series, title="case figures")
