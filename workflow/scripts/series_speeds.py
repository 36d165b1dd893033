"""Snakemake adapter: the coating's effect on a further coating series under both stiffness models, across speed."""
from coatgear.stages.jobserver import script_job

sm = snakemake  # noqa: F821 (injected by Snakemake)
script_job(sm.log[0], "coatgear.stages.series_speeds:run_series_speeds", sm.params.spec, list(sm.input),
           sm.output.speeds, sm.output.branches, title="series speeds")
