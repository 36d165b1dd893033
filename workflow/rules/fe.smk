# FE against the built-in stiffness model (docs/fe.md §5): `snakemake -j2 fe_validation`.
# Plan, keys and the report's inputs: fe_common.smk.


rule fe_validation_part:
    input:
        twins=lambda wc: fe_part_twin_tables(wc.fkey),
    output:
        tvms=fe_part_file("{fkey}", "tvms"),
        stats=fe_part_file("{fkey}", "stats"),
    log:
        "results/logs/fe_validation/{fkey}.log",
    wildcard_constraints:
        fkey="[0-9a-f]{20}",
    conda:
        "../envs/compute.yaml"
    threads: 1
    resources:
        mem_mb=4000,  # a 5 µm strip: ~230k DOFs per gear and its Cholesky factor
        disk_mb=100,
        runtime=60,
    params:
        spec=lambda wc: canonical(FE_PARTS[wc.fkey]),
        thickness=lambda wc: Annotation(f"{FE_PARTS[wc.fkey]['thickness_um']:g} um"),
    message:
        "FE validation, {params.thickness} [{wildcards.fkey}]"
    script:
        "../scripts/fe_validation_part.py"


rule fe_validation_gather:
    input:
        tvms=[fe_part_file(k, "tvms") for k in sorted(FE_PARTS)],
        stats=[fe_part_file(k, "stats") for k in sorted(FE_PARTS)],
    output:
        **FE_GATHERED,
    log:
        "results/logs/fe_validation/gather.log",
    conda:
        "../envs/compute.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        disk_mb=100,
        runtime=15,
    params:
        parts=canonical([FE_PARTS[k] for k in sorted(FE_PARTS)]),
        section=canonical(FE_SECTION),
        code=source_hash("fe_validation"),
    message:
        "FE validation: comparison table"
    script:
        "../scripts/fe_validation_gather.py"


rule fe_twin_summary:
    # The coating series on FE stiffness (stages/fe_twins.py): the report judges each claim under both models.
    input:
        metrics=[store_path(t, "metrics") for t in FE_TWINS],
        stiffness=[store_path(t, "stiffness") for t in FE_TWINS],
    output:
        "results/fe_validation/summary.parquet",
    log:
        "results/logs/fe_validation/twins.log",
    conda:
        "../envs/compute.yaml"
    threads: 1
    resources:
        mem_mb=lambda wc: 1000 + 4 * max(response_mb(p.dynamics_key) for p in FE_TWINS.values()),
        disk_mb=lambda wc: 100 + 2 * max(response_mb(p.dynamics_key) for p in FE_TWINS.values()),
        runtime=15,
    params:
        code=source_hash("fe_twins"),
        cases=canonical(fe_twin_inputs()),
    message:
        "FE validation: the coating series on FE stiffness, {} cases".format(len(FE_TWINS))
    script:
        "../scripts/fe_twin_summary.py"


rule fe_validation_figures:
    input:
        **FE_GATHERED,
    output:
        FE_FIGURES,
    log:
        "results/logs/fe_validation/figures.log",
    conda:
        "../envs/figures.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        disk_mb=100,
        runtime=10,
    params:
        code=source_hash("fe_validation_figures"),
    message:
        "FE validation: figure"
    script:
        "../scripts/fe_validation_figures.py"


rule fe_validation:
    input:
        fe_validation_outputs(),
        "results/report.html",
