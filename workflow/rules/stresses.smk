# Coating stresses, part of `all` (helpers and specs: stresses_common.smk).


rule stresses_case:
    input:
        steady=lambda wc: store_path(wc.case, "steady"),
        # a sharp built-in case's load split is its stiffness table's (stages/stresses.py, stress_case_spec)
        stiffness=lambda wc: stress_split_table(wc.case),
    output:
        table="results/stresses/{case}.parquet",
        field="results/stresses/field/{case}.parquet",
    log:
        "results/logs/stresses/{case}.log",
    conda:
        "../envs/compute.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        disk_mb=100,
        runtime=10,
    params:
        spec=lambda wc: canonical(STRESS_SPECS[wc.case]),
        code=source_hash("stresses"),
    message:
        "coating stresses: {wildcards.case}"
    script:
        "../scripts/stresses_case.py"


rule stresses_sweep:
    input:
        points="results/sweeps/{sweep}/points.parquet",
        stiffness=lambda wc: [store_path(c, "stiffness") for c in ALL_SWEEP_SPECS[wc.sweep]["cases"]],
    output:
        "results/sweeps/{sweep}/stresses.parquet",
    log:
        "results/logs/stresses/sweep_{sweep}.log",
    conda:
        "../envs/compute.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        disk_mb=100,
        runtime=30,
    params:
        spec=lambda wc: canonical(stress_sweep_spec(wc.sweep)),
        stiffness=lambda wc: {c: store_path(c, "stiffness") for c in ALL_SWEEP_SPECS[wc.sweep]["cases"]},
        code=source_hash("stresses"),
    message:
        "coating stresses: sweep {wildcards.sweep}"
    script:
        "../scripts/stresses_sweep.py"


rule stresses_figures:
    input:
        stress_case_files(),
        [f"results/sweeps/{n}/stresses.parquet" for n in stress_sweeps(SWEEPS)],
    output:
        STRESS_FIGURE_FILES + stress_sweep_figure_files(stress_sweeps(SWEEPS)),
    log:
        "results/logs/stresses/figures.log",
    conda:
        "../envs/figures.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        disk_mb=100,
        runtime=10,
    params:
        tables=canonical({n: [p.label, f"results/stresses/{n}.parquet"] for n, p in STRESS_CASES.items()}),
        fields=canonical({n: f"results/stresses/field/{n}.parquet" for n in STRESS_CASES}),
        sweeps=canonical(
            {
                n: {"path": f"results/sweeps/{n}/stresses.parquet", "labels": {c: p.label for c, p in CASES.items()}}
                for n in stress_sweeps(SWEEPS)
            }
        ),
        code=source_hash("stresses_figures"),
    message:
        "coating stresses: figures"
    script:
        "../scripts/stresses_figures.py"


rule stresses_design_chart:
    input:
        steady=lambda wc: store_path(PLAN.reference.name, "steady"),
    output:
        "results/stresses/design_chart.parquet",
    log:
        "results/logs/stresses/design_chart.log",
    conda:
        "../envs/compute.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        disk_mb=100,
        runtime=30,
    params:
        spec=canonical(design_chart_spec()) if PLAN.reference.name in STRESS_CASES else "{}",
        code=source_hash("stresses"),
    message:
        "coating stresses: design chart"
    script:
        "../scripts/stresses_design_chart.py"


rule stresses_full_figures:
    input:
        [f"results/sweeps/{n}/stresses.parquet" for n in stress_sweeps(SWEEPS_FULL)],
        "results/stresses/design_chart.parquet",
    output:
        stress_sweep_figure_files(stress_sweeps(SWEEPS_FULL)) + DESIGN_CHART_FILES,
    log:
        "results/logs/stresses/figures_full.log",
    conda:
        "../envs/figures.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        disk_mb=100,
        runtime=10,
    params:
        sweeps=canonical(
            {
                n: {"path": f"results/sweeps/{n}/stresses.parquet", "labels": {c: p.label for c, p in CASES.items()}}
                for n in stress_sweeps(SWEEPS_FULL)
            }
        ),
        design=canonical({"path": "results/stresses/design_chart.parquet", "marks": design_chart_marks()}),
        code=source_hash("stresses_figures"),
    message:
        "coating stresses: figures of sweeps_full and the design chart"
    script:
        "../scripts/stresses_full_figures.py"


rule coating_stresses:
    input:
        stress_outputs(),
