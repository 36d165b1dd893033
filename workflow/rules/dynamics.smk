rule warm_numba:
    # Compile the kernels once into the shared cache before simulations fan out.
    output:
        touch(NUMBA_STAMP),
    log:
        "results/logs/warm_numba.log",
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
    params:
        spec=lambda wc: canonical(PLAN.dynamics[wc.dkey]),
        cases=lambda wc: names_of(wc.dkey),
    log:
        "results/logs/simulate/{dkey}.log",
    message:
        "simulate: {params.cases} [{wildcards.dkey}]"
    script:
        "../scripts/simulate.py"
