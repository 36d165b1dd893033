# The coating stresses (docs/stresses.md, "The pipeline stage"), part of `all`: one table and one stress
# field per case, a table per 1-D sweep, their figures; the design chart is in `sweeps_full`. Specs and
# file lists here; the rules are in stresses.smk. The stages' code hashes are codehash.STAGE_MODULES's
# "stresses" and "stresses_figures", the figures those of figures/catalog_stresses.py.
from coatgear.figures.catalog_stresses import DESIGN_CHART_FIGURES, STRESS_FIGURES, stress_sweep_figures
from coatgear.stages.stresses import sweep_point_dynamics, sweep_point_stiffness, stress_case_spec
from coatgear.config.convert_strength import strength_Pa

# Cases with a stress model: not those whose stiffness comes from an ingested table (docs/stresses.md).
STRESS_CASES = {n: p for n, p in CASES.items() if not p.ingested}
STRESS_SPECS = {
    n: {
        **stress_case_spec(
            n,
            p.stiffness_params,
            p.resolved["dynamics"]["friction_coefficient"],
            strength_Pa(p.resolved["coating"].get("strength")),
            p.resolved["dynamics"].get("friction"),  # a lubricated model (resolved), else the constant mu
            p.resolved["operating"]["speed_pinion_rad_per_s"],
        ),
        "label": p.label,
    }
    for n, p in STRESS_CASES.items()
}
STRESS_FIGURE_FILES = [f"results/figures/{f.stem}.{ext}" for f in STRESS_FIGURES for ext in FIGURE_FORMATS]
DESIGN_CHART_FILES = [f"results/figures/{f.stem}.{ext}" for f in DESIGN_CHART_FIGURES for ext in FIGURE_FORMATS]
# The design chart's grid: the thickness range of issue #20 and the moduli of the paper's DLC range
DESIGN_THICKNESS_UM = [5.0 * i for i in range(1, 31)]  # 5, 10, ..., 150 um
DESIGN_E_GPA = [60.0, 105.0, 150.0, 210.0, 315.0, 420.0, 525.0, 660.0]


def stress_sweeps(plan):
    """The sweeps of a section that have stresses (1-D brute-force sweeps of cases with a stress model,
    catalog_stresses.sweep_has_stresses)."""
    return sorted(
        n
        for n, spec in plan.specs.items()
        if stress_sweep_figures(n, spec) and all(c in STRESS_CASES for c in spec["cases"])
    )


def stress_sweep_spec(name):
    spec = ALL_SWEEP_SPECS[name]
    out = {
        "cases": {c: STRESS_SPECS[c] for c in spec["cases"]},
        "points": sweep_point_dynamics(ALL_CHUNKS[name], ALL_BATCHES),
    }
    own = sweep_point_stiffness(ALL_CHUNKS[name], ALL_BATCHES, {c: CASES[c].stiffness_params for c in spec["cases"]})
    if own:  # a torque or coating sweep: the points' own stress bodies and loads (a speed sweep has none)
        out["point_stiffness"] = own
    return out


def stress_sweep_figure_files(names):
    return [
        f"results/figures/{stem}.{ext}"
        for n in names
        for _, stem, _ in stress_sweep_figures(n, ALL_SWEEP_SPECS[n])
        for ext in FIGURE_FORMATS
    ]


def stress_case_files():
    return [f"results/stresses/{n}.parquet" for n in STRESS_CASES] + [
        f"results/stresses/field/{n}.parquet" for n in STRESS_CASES
    ]


def stress_outputs():
    """The stress outputs of `all`: case tables and fields, the speed sweeps' tables, their figures."""
    names = stress_sweeps(SWEEPS)
    return (
        stress_case_files()
        + [f"results/sweeps/{n}/stresses.parquet" for n in names]
        + (STRESS_FIGURE_FILES if STRESS_CASES else [])
        + stress_sweep_figure_files(names)
    )


def stress_full_outputs():
    """The stress outputs of `sweeps_full`: its speed sweeps' tables and figures, and the design chart."""
    names = stress_sweeps(SWEEPS_FULL)
    chart = (
        ["results/stresses/design_chart.parquet"] + DESIGN_CHART_FILES if PLAN.reference.name in STRESS_CASES else []
    )
    return [f"results/sweeps/{n}/stresses.parquet" for n in names] + stress_sweep_figure_files(names) + chart


def stress_report_figures():
    """(PNG, title) of the stress figures the report shows: the cases' and those of `all`'s speed sweeps."""
    figs = [(f"results/figures/{f.stem}.png", f.title) for f in STRESS_FIGURES] if STRESS_CASES else []
    for n in stress_sweeps(SWEEPS):
        figs += [
            (f"results/figures/{stem}.png", title) for _, stem, title in stress_sweep_figures(n, ALL_SWEEP_SPECS[n])
        ]
    return figs


def design_chart_spec():
    ref = PLAN.reference
    return {
        "case": STRESS_SPECS[ref.name],
        "thickness_um": DESIGN_THICKNESS_UM,
        "E_GPa": DESIGN_E_GPA,
        "poisson": ref.resolved["coating"]["poisson"],
    }


def design_chart_marks():
    """(thickness, modulus, text) of the coated cases, on the chart's axes."""
    return [
        [p.resolved["coating"]["thickness_um"], p.resolved["coating"]["E_GPa"], n]
        for n, p in sorted(STRESS_CASES.items())
        if p.stiffness_params["coating"] is not None
    ]


def stress_split_table(case):
    """The case's stiffness table when its stresses read their load split from it, else no input."""
    return store_path(case, "stiffness") if STRESS_SPECS[case]["load_split"] == "stiffness_table" else []
