# Helpers of report.smk: the case figures and the report's inputs.
from coatgear.figures.catalog import CASE_FIGURES, FRICTION_PARAMETERS, SERIES_FIGURES, series_figure_stem

PAPER_GROUP = PLAN.paper_group()  # the cases the paper's figures draw
FURTHER_SERIES = PLAN.further_series()  # reference case -> its coating series (the pair as made)


def case_figure_files():
    return [f"results/figures/{f.stem}.{ext}" for f in CASE_FIGURES for ext in FIGURE_FORMATS] + [
        f"results/figures/{series_figure_stem(r, f)}.{ext}"
        for r in FURTHER_SERIES
        for f in SERIES_FIGURES
        for ext in FIGURE_FORMATS
    ]


def series_figure_outputs():
    """The figures of one further coating series (wildcard ``series``: its reference case)."""
    return [
        report_figure(
            f"results/figures/series_{{series}}_{f.stem}.{ext}",
            "figures",
            f"series_{f.stem}",
            f.title.split(": ", 1)[1],
            "Figures",
            "Coating series",
        )
        for f in SERIES_FIGURES
        for ext in FIGURE_FORMATS
    ]


def case_figure_outputs():
    return [
        report_figure(f"results/figures/{f.stem}.{ext}", "figures", f.stem, f.title, "Figures", "Cases")
        for f in CASE_FIGURES
        for ext in FIGURE_FORMATS
    ]


def case_figure_inputs(names=None):
    return {
        name: {
            "label": CASES[name].label,
            "ingested": CASES[name].ingested,
            "stiffness_params": CASES[name].stiffness_params,
            **{w: store_path(name, w) for w in ("stiffness", "steady", "poincare", "spectrum")},
        }
        for name in (PAPER_GROUP if names is None else names)
    }


def report_figures():
    figs = [(f"results/figures/{f.stem}.png", f.title) for f in CASE_FIGURES]
    for ref in FURTHER_SERIES:
        figs += [
            (f"results/figures/{series_figure_stem(ref, f)}.png", f.title.format(series=ref)) for f in SERIES_FIGURES
        ]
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
        "further_series": {ref: s["cases"] for ref, s in FURTHER_SERIES.items()},
    }


def friction_sweeps():
    """The brute-force 1-D sweeps over the friction level (the constant μ or a friction model's coating
    factor) with two or more cases, of either section."""
    return sorted(
        n
        for n, s in ALL_SWEEP_SPECS.items()
        if s["parameter"] in FRICTION_PARAMETERS and "parameter_y" not in s and len(s["cases"]) > 1
    )


def friction_report_inputs():
    """The report's section "Modulus or friction" (report/friction.py): per friction sweep of `sweeps`, or of
    `sweeps_full` whose every batch of the current key exists (an earlier `coatgear sweep <name>` or
    `snakemake -j2 sweeps_full`), its points table, reference and coated case, each case's μ and its
    friction figure; else nothing, so the report never shows the numbers of other code or config."""
    out = {}
    for name in friction_sweeps():
        have = all(os.path.exists(batch_file(b, "points")) for b in batches_of(name))
        if not (name in SWEEPS.specs or have):
            continue
        spec = ALL_SWEEP_SPECS[name]
        reference = sweep_figure_context(name)["reference"]
        e_ref = CASES[reference].resolved["coating"]["E_GPa"]
        others = [c for c in spec["cases"] if c != reference]
        coated = max(others, key=lambda c: (abs(CASES[c].resolved["coating"]["E_GPa"] - e_ref), c))
        model = (spec.get("friction") or CASES[coated].friction_source[0] or {}).get("model", "constant")
        out[name] = {
            "points": f"results/sweeps/{name}/points.parquet",
            "poincare": f"results/sweeps/{name}/poincare.parquet",
            "parameter": spec["parameter"],
            "model": model,
            "rtol": spec["rtol"],
            "reference": reference,
            "coated": coated,
            "case_mu": {c: CASES[c].resolved["dynamics"]["friction_coefficient"] for c in spec["cases"]},
            "figures": [
                (f"results/figures/{stem}.png", title)
                for f, stem, title in sweep_figures(name, spec)
                if f.kind in ("friction", "friction_bars")
            ],
        }
    return out


def friction_report_files():
    return [
        p
        for fr in friction_report_inputs().values()
        for p in [fr["points"], fr["poincare"]] + [png for png, _ in fr["figures"]]
    ]
