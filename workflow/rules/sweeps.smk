# Parameter sweeps: batched, content-addressed points; continuation chains batch to batch.


rule sweep_batch:
    input:
        previous=previous_batch,
        numba=NUMBA_STAMP,
    output:
        points="results/store/sweep/{bkey}/points.parquet",
        poincare="results/store/sweep/{bkey}/poincare.parquet",
    params:
        batch=lambda wc: canonical(ALL_BATCHES[wc.bkey].as_dict()),
        names=lambda wc: names_of(wc.bkey),
    log:
        "results/logs/sweep_batch/{bkey}.log",
    message:
        "sweep batch: {params.names} [{wildcards.bkey}]"
    script:
        "../scripts/sweep_batch.py"


rule sweep_gather:
    # Reading and concatenating a few small tables: in the Snakemake process itself.
    input:
        points=lambda wc: [batch_file(b, "points") for b in batches_of(wc.sweep)],
        poincare=lambda wc: [batch_file(b, "poincare") for b in batches_of(wc.sweep)],
    output:
        points="results/sweeps/{sweep}/points.parquet",
        poincare="results/sweeps/{sweep}/poincare.parquet",
    params:
        code=source_hash("sweep"),  # library code Snakemake cannot see
        spec=lambda wc: canonical(ALL_SWEEP_SPECS[wc.sweep]),
        chunks=lambda wc: canonical(ALL_CHUNKS[wc.sweep]),
    log:
        "results/logs/sweep_gather/{sweep}.log",
    message:
        "gather sweep {wildcards.sweep}"
    localrule: True
    run:
        import json

        from coatgear.stages.job import run_job
        from coatgear.stages.sweep import gather

        files = {b: {"points": p, "poincare": q}
                 for b, p, q in zip(batches_of(wildcards.sweep), input.points, input.poincare)}
        run_job(log[0], gather, wildcards.sweep, json.loads(params.spec), json.loads(params.chunks), files,
                output.points, output.poincare, title=f"gather sweep {wildcards.sweep}")


# One figure job per sweep draws every figure the catalogue has for it.
for _sweep in sorted(ALL_SWEEP_SPECS):

    rule:
        name:
            f"sweep_figures_{_sweep}"
        input:
            points=f"results/sweeps/{_sweep}/points.parquet",
            poincare=f"results/sweeps/{_sweep}/poincare.parquet",
        output:
            [report(f, category="Sweeps") if f.endswith(".png") else f for f in sweep_figure_files(_sweep)],
        params:
            code=source_hash("figures"),  # library code Snakemake cannot see
            name=_sweep,
            spec=canonical(ALL_SWEEP_SPECS[_sweep]),
            context=canonical(sweep_figure_context(_sweep)),
        log:
            f"results/logs/sweep_figures/{_sweep}.log",
        message:
            f"figures of sweep {_sweep}"
        script:
            "../scripts/sweep_figures.py"


rule sweeps_full:
    # The full-size sweeps: snakemake -j2 sweeps_full
    input:
        sweep_outputs(SWEEPS_FULL),
        continuation_outputs(SWEEPS_FULL),
