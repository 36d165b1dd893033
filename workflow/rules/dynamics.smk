rule warm_numba:
    # Compile the kernels once into the shared cache before simulations fan out.
    output:
        touch(NUMBA_STAMP),
    log:
        "results/logs/warm_numba.log",
    priority: 3  # the longest job, and every simulation waits for it
    conda:
        "../envs/compute.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        disk_mb=100,  # the compiled kernels in .cache/numba (under 1 MB)
        runtime=15,
    params:
        # a planned per-pair case: its kernels too (a change reruns the warm-up, not the cases)
        per_pair=any(p.resolved["dynamics"].get("mesh_model") == "per_pair" for p in CASES.values()),
    message:
        "compiling the numba kernels (or loading them from the cache)"
    script:
        "../scripts/warm_numba.py"


rule simulate:
    input:
        stiffness=stiffness_of_dynamics,
        numba=NUMBA_STAMP,
    output:
        **{w: f"results/store/dynamics/{{dkey}}/{w}.parquet" for w in DYNAMICS_PRODUCTS},
    log:
        "results/logs/simulate/{dkey}.log",
    priority: 2  # the cases' chain to the case figures (the longest job after the warm-up) first
    conda:
        "../envs/compute.yaml"
    threads: 1
    resources:
        mem_mb=simulate_mem_mb,
        disk_mb=simulate_disk_mb,
        runtime=30,
    params:
        spec=lambda wc: canonical(PLAN.dynamics[wc.dkey]),
        cases=lambda wc: names_of(wc.dkey),
    message:
        "simulate: {params.cases} [{wildcards.dkey}]"
    script:
        "../scripts/simulate.py"
