# Continuation sweeps (method: continuation): one keyed job per case (and coating modulus), gathered per
# sweep into branches and bifurcations, and one figure job per sweep (functions: continuation_common.smk).


rule continuation:
    input:
        numba=NUMBA_STAMP,
    output:
        branches="results/store/continuation/{ckey}.parquet",
    params:
        job=lambda wc: canonical(CONT_JOBS[wc.ckey]),
        names=lambda wc: Annotation("; ".join(CONT_NAMES[wc.ckey])),
    log:
        "results/logs/continuation/{ckey}.log",
    message:
        "continuation: {params.names} [{wildcards.ckey}]"
    script:
        "../scripts/continuation.py"


rule continuation_gather:
    # Reading and labelling a few small tables: in the Snakemake process itself.
    input:
        lambda wc: [continuation_file(r["key"]) for r in CONT_RUNS[wc.csweep]],
    output:
        branches="results/sweeps/{csweep}/branches.parquet",
        bifurcations="results/sweeps/{csweep}/bifurcations.parquet",
    params:
        code=source_hash("continuation"),  # library code Snakemake cannot see
        spec=lambda wc: canonical(CONT_SPECS[wc.csweep]),
        runs=lambda wc: canonical(CONT_RUNS[wc.csweep]),
    log:
        "results/logs/continuation_gather/{csweep}.log",
    message:
        "gather continuation sweep {wildcards.csweep}"
    localrule: True
    run:
        import json

        from coatgear.stages.continuation import gather
        from coatgear.stages.job import run_job

        runs = json.loads(params.runs)
        files = {r["key"]: continuation_file(r["key"]) for r in runs}
        run_job(log[0], gather, wildcards.csweep, json.loads(params.spec), runs, files, output.branches,
                output.bifurcations, title=f"gather continuation sweep {wildcards.csweep}")


# One figure job per continuation sweep draws every continuation figure the catalogue has for it.
for _name in sorted(CONT_SPECS):

    rule:
        name:
            f"continuation_figures_{_name}"
        input:
            branches=f"results/sweeps/{_name}/branches.parquet",
            bifurcations=f"results/sweeps/{_name}/bifurcations.parquet",
            compare=compare_points(_name),
        output:
            [report(f, category="Continuation") if f.endswith(".png") else f for f in continuation_figure_files(_name)],
        params:
            code=source_hash("continuation_figures"),  # library code Snakemake cannot see
            name=_name,
            spec=canonical(CONT_SPECS[_name]),
            context=canonical(continuation_figure_context(_name)),
        log:
            f"results/logs/continuation_figures/{_name}.log",
        message:
            f"figures of continuation sweep {_name}"
        script:
            "../scripts/continuation_figures.py"
