rule stiffness:
    output:
        table="results/store/stiffness/{skey}.parquet",
    log:
        "results/logs/stiffness/{skey}.log",
    wildcard_constraints:
        skey=TABLE_ONLY_STIFFNESS,
    conda:
        "../envs/compute.yaml"
    threads: 1
    resources:
        mem_mb=stiffness_mem_mb,
        disk_mb=100,
        runtime=stiffness_runtime_min,
    params:
        spec=lambda wc: canonical(PLAN.stiffness[wc.skey]),
        cases=lambda wc: names_of(wc.skey),
    message:
        "stiffness: {params.cases} [{wildcards.skey}]"
    script:
        "../scripts/stiffness.py"


rule fe_stiffness:
    # An FE table's job also writes the coating stresses of its own solution (stages/stiffness.py).
    output:
        table="results/store/stiffness/{skey}.parquet",
        stresses="results/store/fe_stresses/{skey}.parquet",
    log:
        "results/logs/stiffness/{skey}.log",
    wildcard_constraints:
        skey=FE_STRESS_STIFFNESS,
    conda:
        "../envs/compute.yaml"
    threads: 1
    resources:
        mem_mb=stiffness_mem_mb,
        disk_mb=100,
        runtime=stiffness_runtime_min,
    params:
        spec=lambda wc: canonical(PLAN.stiffness[wc.skey]),
        cases=lambda wc: names_of(wc.skey),
    message:
        "FE stiffness and stresses: {params.cases} [{wildcards.skey}]"
    script:
        "../scripts/stiffness.py"
