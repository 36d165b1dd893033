rule stiffness:
    output:
        table="results/store/stiffness/{skey}.parquet",
    params:
        spec=lambda wc: canonical(PLAN.stiffness[wc.skey]),
        cases=lambda wc: names_of(wc.skey),
    log:
        "results/logs/stiffness/{skey}.log",
    message:
        "stiffness: {params.cases} [{wildcards.skey}]"
    script:
        "../scripts/stiffness.py"
