"""Snakemake adapter: one normalised mesh-stiffness table (and an FE table's coating stresses)."""
from pathlib import Path

from coatgear.stages.jobserver import script_job

sm = snakemake  # noqa: F821 (injected by Snakemake)
script_job(sm.log[0], "coatgear.stages.stiffness:run_stiffness",
           sm.params.spec, sm.wildcards.skey, sm.output.table, base_dir=Path.cwd(),
           stresses_path=sm.output.get("stresses"),
           title=f"stiffness of {sm.params.cases}", facts={"key": sm.wildcards.skey, "output": sm.output.table})
