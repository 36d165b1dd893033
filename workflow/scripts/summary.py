"""Snakemake adapter: one row of metrics per case."""
from coatgear.stages.job import run_script_job
from coatgear.stages.summary import run_summary

sm = snakemake  # noqa: F821 (injected by Snakemake)
run_script_job(sm.log[0], run_summary, sm.params.cases, sm.output[0], title="summary")
