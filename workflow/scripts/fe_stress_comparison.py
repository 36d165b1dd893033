"""Snakemake adapter: the FE twins' coating stresses against the analytic ones."""
from coatgear.stages.jobserver import script_job

sm = snakemake  # noqa: F821 (injected by Snakemake)
script_job(sm.log[0], "coatgear.stages.fe_stresses:run_fe_stress_comparison", sm.params.cases, list(sm.input),
           sm.output[0], title="FE stresses against the analytic ones")
