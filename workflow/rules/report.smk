rule figures:
    input:
        tables=[store_path(c, w) for c in PAPER_GROUP for w in ("stiffness", "steady", "poincare", "spectrum")],
        summary="results/summary.parquet",
    output:
        case_figure_outputs(),
    log:
        "results/logs/figures.log",
    priority: 2
    conda:
        "../envs/figures.yaml"
    threads: 1
    resources:
        mem_mb=lambda wc: 1000 + 100 * len(PAPER_GROUP),
        disk_mb=100,
        runtime=15,
    params:
        code=source_hash("figures"),  # library code Snakemake cannot see
        cases=canonical(case_figure_inputs()),
        reference=PLAN.reference.name,
        series=None,
    message:
        "figures of {} cases".format(len(PAPER_GROUP))
    script:
        "../scripts/figures.py"


rule series_figures:
    input:
        tables=lambda wc: [
            store_path(c, w)
            for c in FURTHER_SERIES[wc.series]["cases"]
            for w in ("stiffness", "steady", "poincare", "spectrum")
        ],
        summary="results/summary.parquet",
    output:
        series_figure_outputs(),
    log:
        "results/logs/series_figures_{series}.log",
    wildcard_constraints:
        series="|".join(FURTHER_SERIES) or "^$",
    priority: 2
    conda:
        "../envs/figures.yaml"
    threads: 1
    resources:
        mem_mb=lambda wc: 1000 + 100 * len(FURTHER_SERIES[wc.series]["cases"]),
        disk_mb=100,
        runtime=15,
    params:
        code=source_hash("figures"),
        cases=lambda wc: canonical(case_figure_inputs(FURTHER_SERIES[wc.series]["cases"])),
        reference=lambda wc: wc.series,
        series=lambda wc: wc.series,
    message:
        "figures of coating series {wildcards.series}"
    script:
        "../scripts/figures.py"


rule report:
    input:
        **fe_report_inputs(),  # the FE validation, only as inputs (workflow/rules/fe.smk)
        figures=[png for png, _ in report_figures()],
        sweeps=sweep_outputs(SWEEPS) + continuation_outputs(SWEEPS),
        summary="results/summary.parquet",
        stresses=[f"results/stresses/{n}.parquet" for n in STRESS_CASES],
        stress_sweeps=[f"results/sweeps/{n}/stresses.parquet" for n in stress_sweeps(SWEEPS)],
        stress_figures=[png for png, _ in stress_report_figures()],
        friction=friction_report_files(),  # the friction sweeps, only once computed (report_common.smk)
    output:
        html=report("results/report.html", caption="../report/report.rst", category="Report"),
        claims=report_table("results/claims.parquet", "claims", "Tables", "Claims", "the paper's claims"),
    log:
        "results/logs/report.log",
    conda:
        "../envs/report.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        disk_mb=50,  # the page embeds every figure
        runtime=10,
    params:
        code=source_hash("report"),  # library code Snakemake cannot see
        figures=report_figures(),
        sweep_points={name: f"results/sweeps/{name}/points.parquet" for name in sorted(SWEEPS.specs)},
        sweep_references={name: sweep_figure_context(name)["reference"] for name in sorted(SWEEPS.specs)},
        reference=canonical(reference_inputs()),
        fe_reference=canonical(fe_twin_report_reference() if FE_TWINS else None),
        friction=canonical(friction_report_inputs()),
        stresses=canonical(
            {
                "cases": {n: f"results/stresses/{n}.parquet" for n in STRESS_CASES},
                "sweeps": {n: f"results/sweeps/{n}/stresses.parquet" for n in stress_sweeps(SWEEPS)},
                "figures": stress_report_figures(),
                "without_model": sorted(set(CASES) - set(STRESS_CASES)),
            }
        ),
        provenance=canonical(
            {
                "config": PLAN.config,
                "case_keys": {
                    c: {"stiffness": p.stiffness_key, "dynamics": p.dynamics_key, "analysis": p.analysis_key}
                    for c, p in CASES.items()
                },
            }
        ),
    message:
        "report"
    script:
        "../scripts/report.py"
