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


rule fe_stress_comparison:
    # The FE twins' coating stresses of their own solution against the analytic ones (stages/fe_stresses.py).
    input:
        [f"results/store/fe_stresses/{c['stiffness_key']}.parquet" for c in FE_STRESS_CASES],
    output:
        "results/fe_validation/stresses.parquet",
    log:
        "results/logs/fe_validation/stresses.log",
    conda:
        "../envs/compute.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        disk_mb=50,
        runtime=10,
    params:
        code=source_hash("fe_stresses"),
        cases=canonical(FE_STRESS_CASES),
    message:
        "FE validation: the gear model's coating stresses against the analytic ones"
    script:
        "../scripts/fe_stress_comparison.py"


rule fe_stress_figures:
    input:
        "results/fe_validation/stresses.parquet",
    output:
        FE_STRESS_FIGURE_FILES,
    log:
        "results/logs/fe_validation/stress_figures.log",
    conda:
        "../envs/figures.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        disk_mb=50,
        runtime=10,
    params:
        code=source_hash("fe_stress_figures"),
    message:
        "FE validation: coating-stress figure"
    script:
        "../scripts/fe_stress_figures.py"


rule series_branches:
    # One case of a further series (the pair as made) swept up and down on its built-in, FE and refined FE
    # tables (stages/series_speeds.py).
    input:
        builtin=lambda wc: SERIES_SPEEDS[wc.series]["cases"][wc.case]["tables"]["builtin"],
        fe=lambda wc: SERIES_SPEEDS[wc.series]["cases"][wc.case]["tables"]["fe"],
    output:
        "results/fe_validation/series_{series}/{case}_branches.parquet",
    log:
        "results/logs/fe_validation/series_{series}_{case}.log",
    wildcard_constraints:
        series="|".join(SERIES_SPEEDS) or "^$",
    conda:
        "../envs/compute.yaml"
    threads: 1
    resources:
        mem_mb=1500,
        disk_mb=50,
        runtime=30,
    params:
        code=source_hash("series_speeds"),
        spec=lambda wc: canonical(SERIES_SPEEDS[wc.series]["cases"][wc.case]),
    message:
        "FE validation: the pair as made ({wildcards.series}), {wildcards.case} across speed"
    script:
        "../scripts/series_branches.py"


rule series_speeds:
    input:
        lambda wc: [
            f"results/fe_validation/series_{wc.series}/{c}_branches.parquet" for c in SERIES_SPEEDS[wc.series]["cases"]
        ],
    output:
        speeds="results/fe_validation/series_{series}_speeds.parquet",
        branches="results/fe_validation/series_{series}_branches.parquet",
    log:
        "results/logs/fe_validation/series_{series}_speeds.log",
    wildcard_constraints:
        series="|".join(SERIES_SPEEDS) or "^$",
    conda:
        "../envs/compute.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        disk_mb=50,
        runtime=10,
    params:
        code=source_hash("series_speeds"),
        spec=lambda wc: canonical({k: v for k, v in SERIES_SPEEDS[wc.series].items() if k != "cases"}),
    message:
        "FE validation: the pair as made ({wildcards.series}), the coating's effect across speed"
    script:
        "../scripts/series_speeds.py"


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
