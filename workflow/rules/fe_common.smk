# FE validation (docs/fe.md §5): its parts, keys and the report's optional inputs; the rules are in fe.smk.
# The named target `snakemake -j2 fe_validation`.
# Too slow for `all` (one FE table is ~20 s); `all` runs it only when fe_validation.report is true.
# One keyed job per coating thickness (content key: parameters + code, like every stiffness stage),
# then a gather job and the figure. The report shows the validation only with these files as its
# inputs (see fe_report_inputs), so it can never show FE numbers of other code or config.
from coatgear.config.keys import stage_key
from coatgear.config.plan import FE_TWIN_SUFFIX, check_fe_twins
from coatgear.stages.fe_stresses import fe_stress_cases
from coatgear.stages.fe_validation import check_fe_validation, fe_validation_parts, twin_tables
from coatgear.figures.catalog import FE_STRESS_FIGURES, FE_VALIDATION_FIGURES

FE_SECTION = PLAN.config["fe_validation"]
FE_TWINS = PLAN.fe_twins  # the coating series on FE stiffness: the report's verdicts under both models
# A part reads the FE tables the twins' stiffness jobs compute anyway (the same computation; their
# keys are in its parameters, so in its content key, and their files are its inputs).
FE_PARTS = {
    stage_key("fe_validation", p): p
    for p in twin_tables(fe_validation_parts(FE_SECTION, PLAN.reference.resolved), FE_TWINS)
}
# The targets: Snakemake 9 sets workflow.dag_settings only after the Snakefile is parsed, so the command
# line is read too (else the first `snakemake fe_validation` wrote the report without its FE section).
FE_REQUESTED = "fe_validation" in (
    tuple(getattr(getattr(workflow, "dag_settings", None), "targets", None) or ()) + tuple(sys.argv[1:])
)
if FE_REQUESTED or FE_SECTION["report"]:  # plan-time check, only when the FE validation is planned to run
    _fe_problems = check_fe_validation(list(FE_PARTS.values())) + check_fe_twins(FE_TWINS)
    if _fe_problems:
        sys.stderr.write("coatgear: invalid configuration:\n  " + "\n  ".join(_fe_problems) + "\n")
        sys.exit(1)
FE_GATHERED = {w: f"results/fe_validation/{w}.parquet" for w in ("comparison", "tvms", "builtin_curves")}


def _series_speeds():
    """Each further series with FE twins (the pair as made): its speed comparison's spec
    (stages/series_speeds.py; the speeds of the config's brute-force sweep ``speed``)."""
    from coatgear.config.sweeps import series_speed_points

    out = {}
    for ref, series in PLAN.further_series().items():
        cases = series["cases"]
        if not all(c + FE_TWIN_SUFFIX in FE_TWINS for c in cases):
            continue
        pts = series_speed_points(CASES, cases, PLAN.config.get("sweeps", {}).get("speed"))
        out[ref] = {
            "reference": ref,
            "moduli": {c: CASES[c].resolved["coating"]["E_GPa"] for c in cases},
            "mesh_frequency_Hz": pts["mesh_frequency_Hz"],
            "rtol": pts["cases"][cases[0]][0]["dynamics"]["solver"]["rtol"],
            "cases": {
                c: {
                    "case": c,
                    "points": pts["cases"][c],
                    "mesh_frequency_Hz": pts["mesh_frequency_Hz"],
                    "tables": {
                        "builtin": store_path(c, "stiffness"),
                        "fe": store_path(c + FE_TWIN_SUFFIX, "stiffness"),
                    },
                }
                for c in cases
            },
        }
    return out


SERIES_SPEEDS = _series_speeds()
FE_TWIN_SUMMARY = "results/fe_validation/summary.parquet" if FE_TWINS else None
FE_STRESS_CASES = fe_stress_cases(FE_TWINS)  # the sharp twins' FE stresses against the analytic ones
FE_STRESS_COMPARISON = "results/fe_validation/stresses.parquet" if FE_STRESS_CASES else None
FE_STRESS_FIGURE_FILES = [f"results/figures/{f.stem}.{ext}" for f in FE_STRESS_FIGURES for ext in FIGURE_FORMATS]
FE_FIGURES = [f"results/figures/{f.stem}.{ext}" for f in FE_VALIDATION_FIGURES for ext in FIGURE_FORMATS]


def fe_part_file(key, what):
    return f"results/store/fe_validation/{key}/{what}.parquet"


def fe_part_twin_tables(key):
    """The FE twins' stiffness tables the part ``key`` reads, in the order of its ``twin_tables``."""
    return [f"results/store/stiffness/{e['stiffness_key']}.parquet" for e in FE_PARTS[key].get("twin_tables", ())]


def series_speed_files(ref):
    return {w: f"results/fe_validation/series_{ref}_{w}.parquet" for w in ("speeds", "branches")}


def fe_validation_outputs():
    return (
        list(FE_GATHERED.values())
        + FE_FIGURES
        + ([FE_TWIN_SUMMARY] if FE_TWINS else [])
        + ([FE_STRESS_COMPARISON] + FE_STRESS_FIGURE_FILES if FE_STRESS_CASES else [])
        + [f for ref in SERIES_SPEEDS for f in series_speed_files(ref).values()]
    )


def fe_twin_inputs():
    """The summary stage's entries of the FE twins, with each twin's dynamics and analysis spec (for
    the rerun on the refined FE table, stages/fe_twins.py)."""
    entries = case_summary_inputs(FE_TWINS)
    return {
        name: {
            **entries[name],
            "dynamics_spec": PLAN.dynamics[p.dynamics_key],
            "analysis_spec": PLAN.analysis[p.analysis_key],
        }
        for name, p in FE_TWINS.items()
    }


def fe_twin_report_reference():
    """The FE twins' reference case and coating series, in the report's ``reference`` form."""
    from coatgear.config.plan import FE_TWIN_SUFFIX, coating_series, without_notes_for

    name = PLAN.reference.name + FE_TWIN_SUFFIX
    further = {  # each further series' twins (the pair as made): its reference and cases
        ref: {"reference": ref + FE_TWIN_SUFFIX, "cases": [c + FE_TWIN_SUFFIX for c in s["cases"]]}
        for ref, s in PLAN.further_series().items()
        if ref + FE_TWIN_SUFFIX in FE_TWINS
    }
    members = {c for s in further.values() for c in s["cases"]}
    series = without_notes_for(coating_series(FE_TWINS, name), members)
    return {"name": name, "series": series, "further_series": further}


def fe_report_inputs():
    """The FE tables and figure the report shows: when configured (fe_validation.report), when the
    target fe_validation is requested, or when every part of the current key already exists (built
    by an earlier `snakemake -j2 fe_validation`); else nothing."""
    have = (
        all(os.path.exists(fe_part_file(k, "stats")) for k in FE_PARTS)
        and all(os.path.exists(store_path(t, "metrics")) for t in FE_TWINS)
        and all(os.path.exists(series_speed_files(ref)["speeds"]) for ref in SERIES_SPEEDS)
    )
    if not (FE_SECTION["report"] or FE_REQUESTED or have):
        return {}
    return {
        "fe_comparison": FE_GATHERED["comparison"],
        "fe_figures": [f"results/figures/{f.stem}.png" for f in FE_VALIDATION_FIGURES],
        **({"fe_summary": FE_TWIN_SUMMARY} if FE_TWINS else {}),
        **(
            {
                "fe_stresses": FE_STRESS_COMPARISON,
                "fe_stress_figures": [f"results/figures/{f.stem}.png" for f in FE_STRESS_FIGURES],
            }
            if FE_STRESS_CASES
            else {}
        ),
        **({"series_speeds": [series_speed_files(ref)["speeds"] for ref in SERIES_SPEEDS]} if SERIES_SPEEDS else {}),
    }
