"""Snakemake adapter: compile the numba kernels once into the shared cache."""
from coatgear.stages.dynamics import warm_numba
from coatgear.stages.job import run_script_job

sm = snakemake  # noqa: F821 (injected by Snakemake)
run_script_job(sm.log[0], warm_numba, title="numba warm-up")
