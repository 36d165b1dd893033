# Helpers of analysis.smk: each case's analysis, its human-facing copies and the summary's inputs.
PRODUCTS = ("steady", "poincare", "spectrum", "metrics")
CASE_FILES = ("stiffness", "response", "periods") + PRODUCTS


def inputs_of_analysis(wildcards):
    dkey = PLAN.analysis[wildcards.akey]["dynamics_key"]
    skey = PLAN.dynamics[dkey]["stiffness_key"]
    return {
        **{w: f"results/store/dynamics/{dkey}/{w}.parquet" for w in DYNAMICS_PRODUCTS},
        "stiffness": f"results/store/stiffness/{skey}.parquet",
    }


def store_path(case, what):
    """Keyed store file behind results/cases/{case}/{what}.parquet (or of an FE twin, fe_common.smk)."""
    p = CASES[case] if case in CASES else PLAN.fe_twins[case]
    if what == "stiffness":
        return f"results/store/stiffness/{p.stiffness_key}.parquet"
    if what in DYNAMICS_PRODUCTS:
        return f"results/store/dynamics/{p.dynamics_key}/{what}.parquet"
    return f"results/store/analysis/{p.analysis_key}/{what}.parquet"


def case_store_files():
    """Every keyed store file of the cases (targets too: a deleted one is rebuilt)."""
    return sorted({store_path(c, w) for c in CASES for w in CASE_FILES + DYNAMICS_PRODUCTS})


def case_files():
    return [f"results/cases/{c}/{w}.parquet" for c in CASES for w in CASE_FILES]


def case_summary_inputs(cases=None):
    return {
        name: {
            "label": p.label,
            "E_c_GPa": p.resolved["coating"]["E_GPa"],
            "ingested": p.ingested,
            "thickness_um": p.resolved["coating"]["thickness_um"],
            "stiffness_params": p.stiffness_params,
            "metrics": store_path(name, "metrics"),
            "stiffness": store_path(name, "stiffness"),
            "keys": {"stiffness": p.stiffness_key, "dynamics": p.dynamics_key, "analysis": p.analysis_key},
        }
        for name, p in (CASES if cases is None else cases).items()
    }


def analyse_mem_mb(wildcards):
    return int(1000 + 4 * response_mb(PLAN.analysis[wildcards.akey]["dynamics_key"]))


def analyse_disk_mb(wildcards):
    return int(100 + response_mb(PLAN.analysis[wildcards.akey]["dynamics_key"]))


def case_files_disk_mb(wildcards):
    # copies of the case's store files: the response and the analysis products
    return int(100 + 2 * response_mb(CASES[wildcards.case].dynamics_key))
