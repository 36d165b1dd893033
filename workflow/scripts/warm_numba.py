"""Snakemake adapter: compile the numba kernels once into the shared cache."""
from coatgear.stages.jobserver import script_job

sm = snakemake  # noqa: F821 (injected by Snakemake)
script_job(sm.log[0], "coatgear.stages.dynamics:warm_numba", sm.params.per_pair, title="numba warm-up")
