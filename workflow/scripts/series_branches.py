"""Snakemake adapter: one case of a further coating series swept up and down on its three stiffness tables."""
from coatgear.stages.jobserver import script_job

sm = snakemake  # noqa: F821 (injected by Snakemake)
script_job(sm.log[0], "coatgear.stages.series_speeds:run_series_branches", sm.params.spec, sm.output[0],
           title="series branches")
