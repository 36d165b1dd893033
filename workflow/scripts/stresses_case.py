"""Snakemake adapter: one case's coating stresses per mesh phase, pair and flank, and its worst-position field."""
from coatgear.stages.jobserver import script_job

sm = snakemake  # noqa: F821 (injected by Snakemake)
script_job(sm.log[0], "coatgear.stages.stresses:run_case_stresses", sm.params.spec, sm.input.steady, sm.output.table,
           sm.output.field, stiffness_path=sm.input.get("stiffness") or None,
           title=f"coating stresses of {sm.wildcards.case}", facts={"output": sm.output.table})
