"""Snakemake adapter: integrate the 6-DOF model for one dynamics key."""
from coatgear.stages.dynamics import run_dynamics
from coatgear.stages.job import run_job

sm = snakemake  # noqa: F821 (injected by Snakemake)
run_job(sm.log[0], run_dynamics, sm.params.spec, sm.wildcards.dkey, sm.input.stiffness, sm.output.response,
        cases=str(sm.params.cases), title=f"simulate {sm.params.cases}",
        facts={"key": sm.wildcards.dkey, "stiffness": sm.input.stiffness, "output": sm.output.response})
