# Config validation, the plan (content key of every stage), wildcard constraints, and every helper
# function the rules use (the rule files hold rules only). Everything is resolved once, here, by
# coatgear.config; rules read the plan.
import re
import sys
from pathlib import Path

from coatgear.config import ConfigError, plan_workflow, read_yaml, validate_config
from coatgear.config.codehash import source_hash
from coatgear.config.sweep_spec import parameter_of
from coatgear.figures.catalog import CASE_FIGURES, FIGURE_FORMATS, sweep_figures
from coatgear.io import canonical_json
from coatgear.stages.job import Annotation


def _plan():
    for path in workflow.configfiles:  # Snakemake's own loader keeps the last of a duplicated key
        read_yaml(path)
    # stiffness-table paths are relative to the working directory
    return plan_workflow(validate_config(config), Path.cwd())


try:
    PLAN = _plan()
except ConfigError as exc:
    sys.stderr.write(f"coatgear: {exc}\n")
    sys.exit(1)
for _warning in PLAN.warnings:
    sys.stderr.write(f"coatgear: warning: {_warning}\n")

CASES = PLAN.cases
SWEEPS = PLAN.sweeps["sweeps"]
SWEEPS_FULL = PLAN.sweeps["sweeps_full"]
ALL_SWEEP_SPECS = {**SWEEPS.specs, **SWEEPS_FULL.specs}
ALL_BATCHES = {**SWEEPS.batches, **SWEEPS_FULL.batches}
ALL_CHUNKS = {**SWEEPS.chunks, **SWEEPS_FULL.chunks}
DYNAMICS_PRODUCTS = ("response", "periods", "section")
PRODUCTS = ("steady", "poincare", "spectrum", "metrics")
CASE_FILES = ("stiffness", "response", "periods") + PRODUCTS
NUMBA_STAMP = f"results/store/numba/{source_hash('dynamics')}.done"


BATCH_NAMES = {}  # batch key -> "sweep case direction, n points" (several if physics is shared)
for _name, _chunks in sorted(ALL_CHUNKS.items()):
    for _c in _chunks:
        _text = f"{_name} {_c['case']} {_c['direction']}, {len(_c['labels'])} points"
        BATCH_NAMES[_c["batch"]] = f"{BATCH_NAMES[_c['batch']]}; {_text}" if _c["batch"] in BATCH_NAMES else _text


wildcard_constraints:
    skey="[0-9a-f]{20}",
    dkey="[0-9a-f]{20}",
    akey="[0-9a-f]{20}",
    bkey="[0-9a-f]{20}",
    case="|".join(CASES),
    sweep="|".join(sorted(ALL_SWEEP_SPECS)) or "no-sweeps",


def canonical(value):
    """Job params as canonical (key-sorted) JSON: the config's key order never reruns a job."""
    return canonical_json(value)


def names_of(key):
    """The cases (or sweep chunks) sharing a key, as a param that does not rerun the job when it changes."""
    return Annotation(PLAN.names_by_key.get(key) or BATCH_NAMES.get(key, key))


def store_path(case, what):
    """Keyed store file behind results/cases/{case}/{what}.parquet."""
    p = CASES[case]
    if what == "stiffness":
        return f"results/store/stiffness/{p.stiffness_key}.parquet"
    if what in DYNAMICS_PRODUCTS:
        return f"results/store/dynamics/{p.dynamics_key}/{what}.parquet"
    return f"results/store/analysis/{p.analysis_key}/{what}.parquet"


def case_files():
    return [f"results/cases/{c}/{w}.parquet" for c in CASES for w in CASE_FILES]


def store_files():
    """Every keyed store file of the cases and of the small sweeps (targets too: a deleted one is rebuilt)."""
    files = {store_path(c, w) for c in CASES for w in CASE_FILES + DYNAMICS_PRODUCTS}
    files |= {batch_file(b, w) for name in SWEEPS.specs for b in batches_of(name) for w in ("points", "poincare")}
    return sorted(files)


def case_figure_files():
    return [f"results/figures/{f.stem}.{ext}" for f in CASE_FIGURES for ext in FIGURE_FORMATS]


def stiffness_of_dynamics(wildcards):
    return f"results/store/stiffness/{PLAN.dynamics[wildcards.dkey]['stiffness_key']}.parquet"


def inputs_of_analysis(wildcards):
    dkey = PLAN.analysis[wildcards.akey]["dynamics_key"]
    skey = PLAN.dynamics[dkey]["stiffness_key"]
    return {
        **{w: f"results/store/dynamics/{dkey}/{w}.parquet" for w in DYNAMICS_PRODUCTS},
        "stiffness": f"results/store/stiffness/{skey}.parquet",
    }


def batch_file(key, what):
    return f"results/store/sweep/{key}/{what}.parquet"


def previous_batch(wildcards):
    prev = ALL_BATCHES[wildcards.bkey].previous
    return [batch_file(prev, "points")] if prev else []


def batches_of(sweep):
    return sorted({c["batch"] for c in ALL_CHUNKS[sweep]})


def sweep_figure_files(name):
    return [
        f"results/figures/{stem}.{ext}"
        for _, stem, _ in sweep_figures(name, ALL_SWEEP_SPECS[name])
        for ext in FIGURE_FORMATS
    ]


def sweep_outputs(plan):
    out = []
    for name in sorted(plan.specs):
        out += [f"results/sweeps/{name}/points.parquet", f"results/sweeps/{name}/poincare.parquet"]
        out += sweep_figure_files(name)
    return out


def sweep_figure_context(name):
    spec = ALL_SWEEP_SPECS[name]
    from coatgear.config.sweeps import case_marks
    from coatgear.figures.catalog import difference_reference, order_cases

    varied = {
        c: {
            "E_c_GPa": CASES[c].resolved["coating"]["E_GPa"],
            "thickness_um": CASES[c].resolved["coating"]["thickness_um"],
            "E_s_GPa": CASES[c].resolved["substrate"]["E_GPa"],
        }
        for c in spec["cases"]
    }
    order = order_cases(varied)
    configured = PLAN.reference.name if PLAN.reference.name in varied else order[0]
    reference, uncoated = difference_reference(varied, configured)
    return {
        "marks": case_marks(spec, CASES),
        "labels": {c: p.label for c, p in CASES.items()},
        "substrate_E_GPa": CASES[spec["cases"][0]].resolved["substrate"]["E_GPa"],
        "case_order": order,
        "reference": reference,
        "reference_uncoated": uncoated,
    }


def case_summary_inputs():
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
        for name, p in CASES.items()
    }


def case_figure_inputs():
    return {
        name: {
            "label": p.label,
            "ingested": p.ingested,
            "stiffness_params": p.stiffness_params,
            **{w: store_path(name, w) for w in ("stiffness", "steady", "poincare", "spectrum")},
        }
        for name, p in CASES.items()
    }


def report_figures():
    figs = [(f"results/figures/{f.stem}.png", f.title) for f in CASE_FIGURES]
    for specs in (SWEEPS.specs, SWEEPS.continuation):  # brute-force and continuation sweeps of `all`
        for name in sorted(specs):
            figs += [(f"results/figures/{stem}.png", title) for _, stem, title in sweep_figures(name, specs[name])]
    return figs


def reference_inputs():
    dyn = PLAN.reference.resolved["dynamics"]
    return {
        "name": PLAN.reference.name,
        "support_stiffness_N_per_m": dyn["support_stiffness_N_per_m"],
        "friction_coefficient": dyn["friction_coefficient"],
        "series": PLAN.coating_series(),
    }


# Continuation sweeps (method: continuation): their plan, names, wildcard constraints and paths.
CONT_SPECS = {**SWEEPS.continuation, **SWEEPS_FULL.continuation}  # name -> spec with defaults
CONT_JOBS = {**SWEEPS.continuation_jobs, **SWEEPS_FULL.continuation_jobs}  # run key -> job
CONT_RUNS = {**SWEEPS.continuation_runs, **SWEEPS_FULL.continuation_runs}  # name -> [{key, case, coating_E_GPa}]


def _run_text(name, run):
    e = run["coating_E_GPa"]
    return f"{name} {run['case']}" + ("" if e is None else f" at E_c = {e:g} GPa")


CONT_NAMES = {}  # run key -> "sweep case[ at E_c]; ..." (several if physics is shared)
for _name in sorted(CONT_RUNS):
    for _run in CONT_RUNS[_name]:
        CONT_NAMES.setdefault(_run["key"], []).append(_run_text(_name, _run))


wildcard_constraints:
    ckey="[0-9a-f]{20}",
    csweep="|".join(re.escape(n) for n in sorted(CONT_SPECS)) or "no-continuation-sweeps",


def continuation_file(key):
    return f"results/store/continuation/{key}.parquet"


def continuation_figure_files(name):
    return [
        f"results/figures/{stem}.{ext}"
        for _, stem, _ in sweep_figures(name, CONT_SPECS[name])
        for ext in FIGURE_FORMATS
    ]


def continuation_outputs(plan):
    """The labelled tables and figures of a section's continuation sweeps (with their store files)."""
    out = sorted({continuation_file(r["key"]) for name in plan.continuation for r in CONT_RUNS[name]})
    for name in sorted(plan.continuation):
        out += [f"results/sweeps/{name}/branches.parquet", f"results/sweeps/{name}/bifurcations.parquet"]
        out += continuation_figure_files(name)
    return out


def compare_points(name):
    """The points of the brute-force sweep a continuation sweep is compared with (none without compare_with)."""
    other = CONT_SPECS[name].get("compare_with")
    return [f"results/sweeps/{other}/points.parquet"] if other else []


def continuation_figure_context(name):
    spec = CONT_SPECS[name]
    return {
        "labels": {c: CASES[c].label for c in spec["cases"]},
        "substrate_E_GPa": CASES[spec["cases"][0]].resolved["substrate"]["E_GPa"],
        "case_E_GPa": {p.label: parameter_of(p.resolved, "coating_E_GPa") for p in CASES.values() if not p.ingested},
    }


def check_integrity():
    """Before a run: set aside every planned output that was edited, truncated or left unrecorded."""
    from coatgear.stages.integrity import set_aside_untrusted

    if workflow.remote_exec or workflow.subprocess_exec:  # a job on a cluster node parses this file too
        return
    full_batches = {
        batch_file(b, w) for name in SWEEPS_FULL.specs for b in batches_of(name) for w in ("points", "poincare")
    }
    planned = store_files() + case_files() + case_figure_files() + sweep_outputs(SWEEPS) + sweep_outputs(SWEEPS_FULL)
    planned += sorted(full_batches)
    planned += ["results/summary.parquet", "results/report.html", "results/claims.parquet"]
    planned += continuation_outputs(SWEEPS) + continuation_outputs(SWEEPS_FULL)
    for line in set_aside_untrusted(planned, "results", "results/quarantine"):
        sys.stderr.write(f"coatgear: {line}\n")


check_integrity()


# Report entries (snakemake --report): every figure (PNG and SVG) and table with its caption,
# workflow/report/<group>/<name>.rst, read relative to the rule file that calls these.
def report_figure(path, group, name, title, category, subcategory):
    """A figure output marked for the report, with the caption of its kind and its title as a label."""
    return report(
        path,
        caption=f"../report/{group}/{name}.rst",
        category=category,
        subcategory=subcategory,
        labels={"name": title, "format": Path(path).suffix[1:].upper()},
    )


def report_table(path, name, category, subcategory, title):
    """A Parquet table marked for the report, with its caption (workflow/report/tables/<name>.rst)."""
    return report(
        path,
        caption=f"../report/tables/{name}.rst",
        category=category,
        subcategory=subcategory,
        labels={"name": title, "format": "Parquet"},
    )


def case_figure_outputs():
    return [
        report_figure(f"results/figures/{f.stem}.{ext}", "figures", f.stem, f.title, "Figures", "Cases")
        for f in CASE_FIGURES
        for ext in FIGURE_FORMATS
    ]


def sweep_figure_outputs(name):
    """The figures of one sweep (brute-force or continuation), captioned by figure kind."""
    spec = ALL_SWEEP_SPECS.get(name) or CONT_SPECS[name]
    group = "continuation" if spec.get("method") == "continuation" else "sweeps"
    return [
        report_figure(f"results/figures/{stem}.{ext}", group, figure.kind, title, "Sweeps", name)
        for figure, stem, title in sweep_figures(name, spec)
        for ext in FIGURE_FORMATS
    ]


# Resources of the jobs (executors read them; a cluster profile may still override them with
# set-resources). Measured on the default config: every job peaks at 130-430 MB resident and
# writes at most a few tens of MB; memory and disk below scale with what a job holds.
def response_mb(dkey):
    """Raw size of a dynamics key's response table, MB (as limits.max_response_MB counts it)."""
    from coatgear.config.limits import response_MB

    return response_MB(PLAN.dynamics[dkey])


def is_fe_stiffness(skey):
    return PLAN.stiffness[skey]["stiffness"]["model"] == "fe"


def stiffness_mem_mb(wildcards):
    # the FE model's factorised stiffness matrices take a few GB at the default mesh
    return 8000 if is_fe_stiffness(wildcards.skey) else 1000


def stiffness_runtime_min(wildcards):
    return 30 if is_fe_stiffness(wildcards.skey) else 10


def simulate_mem_mb(wildcards):
    # the response in memory, its packed arrays and the Parquet writer's copy
    return int(1000 + 4 * response_mb(wildcards.dkey))


def simulate_disk_mb(wildcards):
    return int(100 + 2 * response_mb(wildcards.dkey))


def analyse_mem_mb(wildcards):
    return int(1000 + 4 * response_mb(PLAN.analysis[wildcards.akey]["dynamics_key"]))


def analyse_disk_mb(wildcards):
    return int(100 + response_mb(PLAN.analysis[wildcards.akey]["dynamics_key"]))


def case_files_disk_mb(wildcards):
    # copies of the case's store files: the response and the analysis products
    return int(100 + 2 * response_mb(CASES[wildcards.case].dynamics_key))


def sweep_batch_runtime_min(wildcards):
    # about a second per point (with its Lyapunov exponent) on one core, taken ten times over
    return 10 + len(ALL_BATCHES[wildcards.bkey].as_dict()["points"]) // 6
