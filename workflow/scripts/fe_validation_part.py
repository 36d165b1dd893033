"""Snakemake adapter: FE and built-in tables of one coating thickness (FE validation)."""
from coatgear.stages.fe_validation import run_fe_validation_part
from coatgear.stages.job import run_script_job

sm = snakemake  # noqa: F821 (injected by Snakemake)
run_script_job(sm.log[0], run_fe_validation_part, sm.params.spec, sm.wildcards.fkey, sm.output.tvms, sm.output.stats,
               title=f"FE validation, {sm.params.thickness}",
               facts={"key": sm.wildcards.fkey, "output": sm.output.stats})
