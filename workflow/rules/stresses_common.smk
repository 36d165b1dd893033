# The coating stresses (docs/stresses.md, "The pipeline stage"): the named target
# `snakemake -j2 coating_stresses`, not part of `all`. Its specs; the rules are in stresses.smk.
# One table per case (layered Hertz stresses per mesh phase, loaded pair and flank, static and
# under the dynamic load of the case's steady response) and the figure of all cases.
from coatgear.stages.stresses import stress_case_spec
from coatgear.figures.catalog import STRESS_FIGURES

STRESS_SPECS = {
    n: {**stress_case_spec(n, p.stiffness_params, p.resolved["dynamics"]["friction_coefficient"]), "label": p.label}
    for n, p in CASES.items()
}
STRESS_FIGURE_FILES = [f"results/figures/{f.stem}.{ext}" for f in STRESS_FIGURES for ext in FIGURE_FORMATS]


def stress_outputs():
    return [f"results/stresses/{n}.parquet" for n in CASES] + STRESS_FIGURE_FILES
