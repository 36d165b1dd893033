"""The figure catalogue: one row per figure, naming its file stem, its title and its draw function.

Adding a figure is one draw function (in :mod:`.paper`, :mod:`.sweeps` or :mod:`.continuation`) plus one
row here; the workflow, the report and ``check_outputs`` read their figure lists
from this catalogue.

- :data:`CASE_FIGURES` — across the configured cases: ``draw(inputs, stem)`` with
  :class:`CaseFigureInputs`;
- :data:`SWEEP_FIGURES` — per sweep: ``draw(points, poincare, context, stem)`` with
  :class:`SweepFigureContext`; ``applies(spec)`` says whether a sweep has it;
- :data:`CONTINUATION_FIGURES` — per continuation sweep (``method: continuation``):
  ``draw(inputs, stem)`` with :class:`ContinuationFigureInputs`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Callable, Mapping

if TYPE_CHECKING:  # the Snakefile reads the catalogue at plan time, where pandas would cost 0.4 s
    import pandas as pd

FIGURE_FORMATS = ("png", "svg")


@dataclass(frozen=True)
class CaseFigureInputs:
    """Everything the case figures draw from, keyed by (typeset) case label.

    Cases are in the order of the varied parameter (coating modulus, then thickness; see
    :func:`order_cases`). ``difference_reference`` is the label of the case the cross-case
    figures draw differences from (:func:`difference_reference`), ``difference_text`` how
    they name it.
    """

    stiffness: Mapping[str, pd.DataFrame]
    steady: Mapping[str, pd.DataFrame]
    builtin: tuple  # labels of the cases with a built-in (model) stiffness table
    reference: str  # label of the reference case
    reference_poincare: pd.DataFrame
    reference_spectrum: pd.DataFrame
    iso: object  # coatgear.stiffness.iso6336.IsoStiffness of the reference pair
    summary: pd.DataFrame  # one row per case, 'case' holding the label
    difference_reference: str | None = None
    difference_text: str | None = None

    @property
    def reference_steady(self) -> pd.DataFrame:
        return self.steady[self.reference]


@dataclass(frozen=True)
class CaseFigure:
    stem: str
    title: str
    draw: Callable[[CaseFigureInputs, str], list]


def _fig5(d: CaseFigureInputs, stem):
    from .paper import fig5_stiffness_validation

    ref = {d.reference: d.stiffness[d.reference]} if d.reference in d.builtin else {
        k: d.stiffness[k] for k in d.builtin}
    ingested = {k: v for k, v in d.stiffness.items() if k not in d.builtin}
    return fig5_stiffness_validation(ref, d.iso, ingested or None, stem)


def _fig6(d: CaseFigureInputs, stem):
    from .paper import fig6_stiffness_by_coating

    return fig6_stiffness_by_coating(d.stiffness, None, stem)


def _four_panel(signal: str, what: str):
    def draw(d: CaseFigureInputs, stem):
        from .paper import four_panel

        return four_panel(d.reference_steady, d.reference_poincare, d.reference_spectrum, signal,
                          f"{what}: {d.reference}", stem)
    return draw


def _overlay(column: str, ylabel: str):
    def draw(d: CaseFigureInputs, stem):
        from .paper import overlay_time

        return overlay_time(d.steady, column, ylabel, stem, reference=d.difference_reference,
                            reference_text=d.difference_text)
    return draw


def _fig14(d: CaseFigureInputs, stem):
    from .paper import metrics_bars

    return metrics_bars(d.summary, stem, reference=d.difference_reference, reference_text=d.difference_text)


def order_cases(cases: Mapping[str, Mapping]) -> list[str]:
    """Case names in the order of the varied parameter: coating modulus, then thickness, then name.

    ``cases[name]`` holds ``E_c_GPa`` and ``thickness_um`` (an uncoated or ingested case by its
    configured values); figures and legends then read 105, 210, 420 GPa, not the keys' order.
    """
    return sorted(cases, key=lambda n: (float(cases[n]["E_c_GPa"]), float(cases[n]["thickness_um"]), n))


def is_uncoated(case: Mapping, rel_tol: float = 1e-3) -> bool:
    """True if the coating modulus equals the substrate's (E_c = E_s within ``rel_tol``)."""
    e_s = float(case["E_s_GPa"])
    return abs(float(case["E_c_GPa"]) - e_s) <= rel_tol * e_s


def difference_reference(cases: Mapping[str, Mapping], configured: str) -> tuple[str, bool]:
    """(name, uncoated?) of the case the cross-case figures draw their differences from.

    The uncoated pair (E_c = E_s, :func:`is_uncoated`): the configured ``reference_case`` if
    it is uncoated, else the first uncoated case in :func:`order_cases` order. When no case
    is uncoated, the configured ``reference_case`` (and the figures name it, not "uncoated").
    """
    uncoated = [n for n in order_cases(cases) if is_uncoated(cases[n])]
    if configured in uncoated:
        return configured, True
    if uncoated:
        return uncoated[0], True
    return configured, False


CASE_FIGURES = (
    CaseFigure("fig05_stiffness_validation",
               "Fig. 5 analogue: built-in mesh stiffness against ISO 6336-1 (and ingested tables)", _fig5),
    CaseFigure("fig06_stiffness_by_coating",
               "Fig. 6 analogue: mesh stiffness vs pinion rotation for each coating case", _fig6),
    CaseFigure("fig07_x_p_reference", "Fig. 7 analogue: pinion OLOA vibration x_p of the reference case",
               _four_panel("x_p", "pinion, OLOA")),
    CaseFigure("fig08_x_p_by_case", "Fig. 8 analogue: x_p across coating cases", _overlay("x_p_m", "$x_p$")),
    CaseFigure("fig09_y_p_reference", "Fig. 9 analogue: pinion LOA vibration y_p of the reference case",
               _four_panel("y_p", "pinion, LOA")),
    CaseFigure("fig10_y_p_by_case", "Fig. 10 analogue: y_p across coating cases", _overlay("y_p_m", "$y_p$")),
    CaseFigure("fig11_delta_reference", "Fig. 11 analogue: dynamic transmission error of the reference case",
               _four_panel("delta", "DTE")),
    CaseFigure("fig12_delta_by_case", "Fig. 12 analogue: DTE across coating cases",
               _overlay("delta_m", r"DTE $\delta$")),
    CaseFigure("fig13_mesh_force_by_case", "Fig. 13 analogue: dynamic mesh force across coating cases",
               _overlay("W_N", "Mesh force $W$")),
    CaseFigure("fig14_metrics_by_case", "Summary: vibration metrics across coating cases", _fig14),
)

#: The cross-case figures again for each further coating series (config/plan.py ``further_series``: the
#: pair as made), with the differences from that series' own uncoated case. File stem
#: ``series_{reference}_{stem}``; ``{series}`` in the title is the series' name (its reference case).
SERIES_FIGURES = (
    CaseFigure("delta_by_case", "Coating series {series}: DTE across its coating cases", _overlay("delta_m", r"DTE $\delta$")),
    CaseFigure("mesh_force_by_case", "Coating series {series}: dynamic mesh force across its coating cases",
               _overlay("W_N", "Mesh force $W$")),
    CaseFigure("metrics_by_case", "Coating series {series}: vibration metrics across its coating cases", _fig14),
)


def series_figure_stem(reference: str, figure: CaseFigure) -> str:
    return f"series_{reference}_{figure.stem}"


@dataclass(frozen=True)
class SweepFigureContext:
    """What a sweep figure needs besides its tables."""

    marks: tuple = ()  # (x, y, label) of configured cases on a map's axes
    substrate_E_GPa: float = 210.0  # the uncoated reference of a coating map
    labels: Mapping[str, str] = field(default_factory=dict)  # case key -> label
    case_order: tuple = ()  # case keys by coating modulus, then thickness (panels and legends in this order)
    reference: str = ""  # the case the others' changes are drawn against (difference_reference)
    reference_uncoated: bool = True


@dataclass(frozen=True)
class SweepFigure:
    kind: str  # file stem: sweep_{name}_{kind}
    title: str  # with {name}, {x}, {y}
    applies: Callable[[Mapping], bool]
    draw: Callable[[pd.DataFrame, pd.DataFrame, SweepFigureContext, str], list]


def _is_map(spec) -> bool:
    return "parameter_y" in spec


def in_case_order(points: pd.DataFrame, order) -> pd.DataFrame:
    """The rows with the cases in ``order`` (others after them); the sweep figures draw cases in row order."""
    rank = {c: i for i, c in enumerate(order)}
    key = points["case"].astype(str).map(lambda c: rank.get(c, len(rank)))
    return points.iloc[key.argsort(kind="stable")]


def _bifurcation(points, poincare, ctx, stem):
    from .sweeps import bifurcation_diagram

    return bifurcation_diagram(in_case_order(points, ctx.case_order), poincare, stem, labels=ctx.labels)


def _frequency_response(points, poincare, ctx, stem):
    from .sweeps import frequency_response

    return frequency_response(in_case_order(points, ctx.case_order), stem, labels=ctx.labels)


def _periodicity(points, poincare, ctx, stem):
    from .sweeps import periodicity_map

    return periodicity_map(in_case_order(points, ctx.case_order), stem, labels=ctx.labels)


def mark_text(label: str) -> str:
    """A case's label shortened for a mark on a map whose axes already give E_c ('105 GPa', 'uncoated')."""
    import re

    from .style import case_label

    text = case_label(label)
    if text.startswith("uncoated ("):
        return "uncoated"
    return re.sub(r"^\$E_\\mathrm\{c\}\$ = ", "", text)


def _marks(ctx: SweepFigureContext) -> list:
    return [(x, y, mark_text(ctx.labels.get(name, name))) for x, y, name in ctx.marks]


def _map(metric: str):
    def draw(points, poincare, ctx, stem):
        from .sweeps import design_map

        return design_map(points, metric, stem, marks=_marks(ctx))
    return draw


def _map_change(points, poincare, ctx, stem):
    from .sweeps import change_against_uncoated_pct, design_map

    e_s = ctx.substrate_E_GPa
    points = points.assign(delta_p2p_change_pct=change_against_uncoated_pct(points, "delta_m_p2p", e_s))
    return design_map(points, "delta_p2p_change_pct", stem, marks=_marks(ctx),
                      metric_label=r"Change of $\delta_{pp}$ from uncoated (%)",
                      diverging=True)


def _coating_change(points, poincare, ctx, stem):
    from .style import case_label
    from .sweeps import coating_change

    ref = ctx.reference or (ctx.case_order[0] if ctx.case_order else str(points["case"].iloc[0]))
    text = "uncoated" if ctx.reference_uncoated else case_label(ctx.labels.get(ref, ref))
    return coating_change(in_case_order(points, ctx.case_order), ref, stem, labels=ctx.labels, reference_text=text)


def _friction(points, poincare, ctx, stem):
    from .sweeps import friction_response

    return friction_response(in_case_order(points, ctx.case_order), stem, labels=ctx.labels)


#: The swept parameters that set the friction level: the constant μ, a friction model's coating factor.
FRICTION_PARAMETERS = ("friction_coefficient", "friction_coating_factor")

def _friction_bars(points, poincare, ctx, stem):
    from .sweeps import friction_bars

    order = [c for c in ctx.case_order if c in set(points["case"].astype(str))] or sorted(set(points["case"]))
    ref = ctx.reference if ctx.reference in order else order[0]
    coated = [c for c in order if c != ref][-1]  # the stiffest other case (case_order runs by E_c)
    return friction_bars(points, stem, ref, coated, labels=ctx.labels)


def _has_friction_levels(spec: Mapping) -> bool:
    """A 1-D sweep of a friction level with two cases or more, whose grid holds the reference and DLC-like levels."""
    from ..friction_levels import FRICTION_LEVELS

    if _is_map(spec) or spec["parameter"] not in FRICTION_PARAMETERS or len(spec["cases"]) < 2 or "values" not in spec:
        return False
    return all(any(abs(v - level) <= 1e-9 for v in spec["values"]) for level in FRICTION_LEVELS[spec["parameter"]])


SWEEP_FIGURES = (
    SweepFigure("bifurcation", "Sweep '{name}': bifurcation diagram, Poincaré samples of δ vs {x}",
                lambda s: not _is_map(s), _bifurcation),
    SweepFigure("frequency_response", "Sweep '{name}': frequency-response curves",
                lambda s: not _is_map(s) and s["parameter"] == "mesh_frequency_Hz", _frequency_response),
    SweepFigure("periodicity", "Sweep '{name}': periodicity and largest Lyapunov exponent vs {x}",
                lambda s: not _is_map(s), _periodicity),
    SweepFigure("coating_change", "Sweep '{name}': change of peak-to-peak DTE and dynamic factor against the "
                "reference case (the uncoated pair) vs {x}", lambda s: not _is_map(s) and len(s["cases"]) > 1,
                _coating_change),
    SweepFigure("friction", "Sweep '{name}': peak-to-peak x_p and DTE, dynamic factor and mean friction power "
                "vs {x}, dotted at the paper's μ = 0.067 (a sweep of μ) or at a coating factor of 1", lambda s:
                not _is_map(s) and s["parameter"] in FRICTION_PARAMETERS, _friction),
    SweepFigure("friction_bars", "Sweep '{name}': Fig. 14 with the coating's friction: the metrics of the uncoated "
                "and the coated pair at the reference friction level, and at a DLC-like level (the paper's μ = 0.067 "
                "and 0.04, or a coating factor of 1 and 0.6), each with its change from the uncoated pair",
                _has_friction_levels, _friction_bars),
    SweepFigure("map_delta_p2p", "Design map '{name}': peak-to-peak DTE over {x} × {y}", _is_map,
                _map("delta_m_p2p")),
    SweepFigure("map_dynamic_factor", "Design map '{name}': dynamic factor over {x} × {y}", _is_map,
                _map("dynamic_factor")),
    SweepFigure("map_delta_p2p_change", "Design map '{name}': change of peak-to-peak DTE against the uncoated pair",
                lambda s: _is_map(s) and s["parameter"] == "coating_E_GPa", _map_change),
)


@dataclass(frozen=True)
class ContinuationFigureInputs:
    """The tables of a continuation sweep (``method: continuation``) and what its figures label."""

    branches: pd.DataFrame  # results/sweeps/{name}/branches.parquet
    bifurcations: pd.DataFrame  # results/sweeps/{name}/bifurcations.parquet
    compare: pd.DataFrame | None = None  # points of the brute-force sweep named by compare_with
    labels: Mapping[str, str] = field(default_factory=dict)  # case key -> label
    substrate_E_GPa: float = 210.0
    case_E_GPa: Mapping[str, float] = field(default_factory=dict)  # configured case label -> E_c


@dataclass(frozen=True)
class ContinuationFigure:
    kind: str  # file stem: sweep_{name}_{kind}
    title: str  # with {name}, {x}
    applies: Callable[[Mapping], bool]
    draw: Callable[[ContinuationFigureInputs, str], list]


def _is_e_map(spec) -> bool:
    return spec.get("coating_E_GPa_values") is not None


def _branches(d: ContinuationFigureInputs, stem):
    from .continuation import branch_diagram

    return branch_diagram(d.branches, stem, labels=d.labels, compare=d.compare)


def _multipliers(d: ContinuationFigureInputs, stem):
    from .continuation import multiplier_diagram

    return multiplier_diagram(d.branches, stem, labels=d.labels)


def _bifurcation_map(d: ContinuationFigureInputs, stem):
    from .continuation import bifurcation_map

    return bifurcation_map(d.bifurcations, stem, labels=d.labels, substrate_E_GPa=d.substrate_E_GPa,
                           case_E_GPa=d.case_E_GPa)


CONTINUATION_FIGURES = (
    ContinuationFigure("branches", "Continuation '{name}': periodic orbits (max and min δ) vs {x}, stable solid, "
                       "unstable dashed, with the located bifurcations", lambda s: not _is_e_map(s), _branches),
    ContinuationFigure("multipliers", "Continuation '{name}': leading Floquet multiplier |μ| vs {x}",
                       lambda s: not _is_e_map(s), _multipliers),
    ContinuationFigure("bifurcation_map", "Continuation '{name}': located folds, period doublings and grazings "
                       "over coating modulus E_c and {x}", _is_e_map, _bifurcation_map),
)


#: a swept parameter in the words of a caption (plain text: the report typesets f_m as f<sub>m</sub>)
CAPTION_PARAMETERS = {"mesh_frequency_Hz": "mesh frequency f_m (Hz)", "torque_pinion_Nm": "pinion torque T_p (N m)",
                      "coating_E_GPa": "coating modulus E_c (GPa)", "coating_thickness_um": "coating thickness (µm)",
                      "friction_coefficient": "friction coefficient μ",
                      "friction_coating_factor": "coating friction factor μ_coated/μ_steel"}


def sweep_figures(name: str, spec: Mapping) -> list[tuple[SweepFigure | ContinuationFigure, str, str]]:
    """(figure, file stem, title) of every figure a sweep has (a continuation sweep's from CONTINUATION_FIGURES)."""
    x = CAPTION_PARAMETERS.get(spec["parameter"], spec["parameter"])
    y = CAPTION_PARAMETERS.get(spec.get("parameter_y") or "", spec.get("parameter_y") or "")
    rows = CONTINUATION_FIGURES if spec.get("method") == "continuation" else SWEEP_FIGURES
    return [(f, f"sweep_{name}_{f.kind}", f.title.format(name=name, x=x, y=y))
            for f in rows if f.applies(spec)]


@dataclass(frozen=True)
class FEValidationInputs:
    """The gathered tables of the FE-validation stage (``snakemake -j2 fe_validation``)."""

    comparison: pd.DataFrame  # results/fe_validation/comparison.parquet
    tvms: pd.DataFrame  # results/fe_validation/tvms.parquet
    curves: pd.DataFrame  # results/fe_validation/builtin_curves.parquet
    tvms_moduli_GPa: tuple
    thickness_um: float
    substrate_E_GPa: float


@dataclass(frozen=True)
class FEValidationFigure:
    stem: str
    title: str
    draw: Callable[[FEValidationInputs, str], list]


def _fe_validation(d: FEValidationInputs, stem):
    from .fe_validation import fe_validation_figure

    return fe_validation_figure(d.comparison, d.tvms, d.curves, d.tvms_moduli_GPa, d.thickness_um,
                                d.substrate_E_GPa, stem)


FE_VALIDATION_FIGURES = (
    FEValidationFigure("fig05_fe_validation",
                       "Fig. 5, FE variant: built-in mesh stiffness against the 2-D FE model (TVMS, coating effect "
                       "against E_c and thickness)", _fe_validation),
)


@dataclass(frozen=True)
class FEStressFigure:
    """A figure of the FE stress comparison (``snakemake -j2 fe_validation``): ``draw(compared_table, stem)``."""

    stem: str
    title: str
    draw: Callable[[object, str], list]


def _fe_stresses(compared, stem):
    from .fe_stresses import fe_stresses_figure

    return fe_stresses_figure(compared, stem)


FE_STRESS_FIGURES = (
    FEStressFigure("fe_stresses", "Coating stresses along the path of contact: the gear FE model's own solution "
                                  "against the analytic model (pinion flank)", _fe_stresses),
)


@dataclass(frozen=True)
class LTCAFigure:
    """A figure of the named target ``snakemake -j2 ltca``: ``draw(harris_table, stem)``."""

    stem: str
    title: str
    draw: Callable[[pd.DataFrame, str], list]


def _harris_map(table, stem):
    from .ltca import harris_map_figure

    return harris_map_figure(table, stem)


LTCA_FIGURES = (
    LTCAFigure("ltca_harris_map",
               "Harris map: peak-to-peak loaded static TE and mean secant stiffness against torque for several amounts "
               "of long tip relief, per case (built-in LTCA, docs/modifications.md)", _harris_map),
)
