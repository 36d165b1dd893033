"""The pipeline's stages: one function per workflow rule, the only code that takes file paths.

Each stage reads its inputs, calls the library, and writes Parquet (or figures,
or the report) atomically, with its key and resolved parameters in the metadata.
The Snakemake adapters in ``workflow/scripts/`` call them through
:func:`coatgear.stages.jobserver.script_job` (forked from the job server of a local run, else
:func:`coatgear.stages.job.run_script_job` in the script's own process); they are just as
usable without Snakemake.

- :mod:`.stiffness` — one normalised mesh-stiffness table per stiffness key;
- :mod:`.dynamics` — one response per dynamics key (and the numba warm-up);
- :mod:`.analysis` — steady state, Poincaré section, spectrum, metrics per analysis key;
- :mod:`.cases` — the human-facing copies under ``results/cases/{case}/``;
- :mod:`.sweep` — one batch of sweep points, and a sweep's batches gathered;
- :mod:`.gather` — the gather rules (sweep batches, continuation runs) as one call each;
- :mod:`.summary`, :mod:`.figures`, :mod:`.report` — across cases.

Modules are imported on use, so a job loads only what it runs (no numba in the
stiffness job, no matplotlib outside the figure jobs).
"""
