"""Snakemake adapter: the FE twins' summary (the coating series on FE stiffness)."""
from coatgear.stages.jobserver import script_job

sm = snakemake  # noqa: F821 (injected by Snakemake)
script_job(sm.log[0], "coatgear.stages.fe_twins:run_fe_twin_summary", sm.params.cases, sm.output[0],
           title="FE twins' summary")
