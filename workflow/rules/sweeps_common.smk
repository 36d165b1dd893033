# Helpers of sweeps.smk: the brute-force sweeps' batches, their names, paths, figures and resources.
ALL_BATCHES = {**SWEEPS.batches, **SWEEPS_FULL.batches}
ALL_CHUNKS = {**SWEEPS.chunks, **SWEEPS_FULL.chunks}
BATCH_NAMES = {}  # batch key -> "sweep case direction, n points" (several if physics is shared)
for _name, _chunks in sorted(ALL_CHUNKS.items()):
    for _c in _chunks:
        _text = f"{_name} {_c['case']} {_c['direction']}, {len(_c['labels'])} points"
        BATCH_NAMES[_c["batch"]] = f"{BATCH_NAMES[_c['batch']]}; {_text}" if _c["batch"] in BATCH_NAMES else _text


def batch_names(key):
    """The sweep chunks sharing a batch key, as a param that does not rerun the job when it changes."""
    return Annotation(BATCH_NAMES.get(key, key))


def batch_file(key, what):
    return f"results/store/sweep/{key}/{what}.parquet"


def previous_batch(wildcards):
    prev = ALL_BATCHES[wildcards.bkey].previous
    return [batch_file(prev, "points")] if prev else []


def batches_of(sweep):
    return sorted({c["batch"] for c in ALL_CHUNKS[sweep]})


def sweep_store_files(plan):
    """The batch files of a section's brute-force sweeps (targets too: a deleted one is rebuilt)."""
    return sorted({batch_file(b, w) for name in plan.specs for b in batches_of(name) for w in ("points", "poincare")})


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
    # a map marks the cases of its base case's group: the paper's, or its further series (the pair as made)
    group = next(
        (s["cases"] for s in PLAN.further_series().values() if spec["cases"][0] in s["cases"]), PLAN.paper_group()
    )
    return {
        "marks": case_marks(spec, {c: CASES[c] for c in group}),
        "labels": {c: p.label for c, p in CASES.items()},
        "substrate_E_GPa": CASES[spec["cases"][0]].resolved["substrate"]["E_GPa"],
        "case_order": order,
        "reference": reference,
        "reference_uncoated": uncoated,
    }


def sweep_batch_runtime_min(wildcards):
    # about a second per point (with its Lyapunov exponent) on one core, taken ten times over
    return 10 + len(ALL_BATCHES[wildcards.bkey].as_dict()["points"]) // 6
