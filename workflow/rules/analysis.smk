rule analyse:
    input:
        unpack(inputs_of_analysis),
    output:
        **{p: f"results/store/analysis/{{akey}}/{p}.parquet" for p in PRODUCTS},
    params:
        spec=lambda wc: canonical(PLAN.analysis[wc.akey]),
        cases=lambda wc: names_of(wc.akey),
    log:
        "results/logs/analyse/{akey}.log",
    message:
        "analyse: {params.cases} [{wildcards.akey}]"
    script:
        "../scripts/analyse.py"


rule case_files:
    # Human-facing copies of a case's keyed store files; a file copy runs in the
    # Snakemake process itself (no interpreter start-up per job).
    input:
        lambda wc: [store_path(wc.case, w) for w in CASE_FILES],
    output:
        [f"results/cases/{{case}}/{w}.parquet" for w in CASE_FILES],
    log:
        "results/logs/case_files/{case}.log",
    message:
        "case files: {wildcards.case}"
    localrule: True
    run:
        from coatgear.stages.cases import copy_case_files

        copy_case_files(zip(input, output))
        Path(log[0]).write_text("".join(f"{a} -> {b}\n" for a, b in zip(input, output)))


rule summary:
    input:
        metrics=[store_path(c, "metrics") for c in CASES],
        stiffness=[store_path(c, "stiffness") for c in CASES],
    output:
        report("results/summary.parquet", category="Tables"),
    params:
        code=source_hash("summary"),  # library code Snakemake cannot see
        cases=canonical(case_summary_inputs()),
    log:
        "results/logs/summary.log",
    message:
        "summary of {} cases".format(len(CASES))
    script:
        "../scripts/summary.py"
