"""Snakemake adapter: FE and built-in tables of one coating thickness (FE validation)."""
from coatgear.stages.jobserver import script_job

sm = snakemake  # noqa: F821 (injected by Snakemake)
script_job(sm.log[0], "coatgear.stages.fe_validation:run_fe_validation_part",
           sm.params.spec, sm.wildcards.fkey, sm.output.tvms, sm.output.stats, list(sm.input.twins),
           title=f"FE validation, {sm.params.thickness}",
           facts={"key": sm.wildcards.fkey, "output": sm.output.stats})
