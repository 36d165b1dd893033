"""Snakemake adapter: one normalised mesh-stiffness table."""
from pathlib import Path

from coatgear.stages.job import run_script_job
from coatgear.stages.stiffness import run_stiffness

sm = snakemake  # noqa: F821 (injected by Snakemake)
run_script_job(sm.log[0], run_stiffness, sm.params.spec, sm.wildcards.skey, sm.output.table, base_dir=Path.cwd(),
               title=f"stiffness of {sm.params.cases}", facts={"key": sm.wildcards.skey, "output": sm.output.table})
