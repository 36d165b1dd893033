"""Snakemake adapter: steady state, Poincaré, spectrum and metrics of one response."""
from coatgear.stages.analysis import run_analysis
from coatgear.stages.job import run_script_job

sm = snakemake  # noqa: F821 (injected by Snakemake)
outputs = {name: sm.output[name] for name in ("steady", "poincare", "spectrum", "metrics")}
inputs = {name: sm.input[name] for name in ("response", "periods", "section", "stiffness")}
run_script_job(sm.log[0], run_analysis, sm.params.spec, sm.wildcards.akey, inputs, outputs,
               title=f"analyse {sm.params.cases}", facts={"key": sm.wildcards.akey, "response": sm.input.response})
