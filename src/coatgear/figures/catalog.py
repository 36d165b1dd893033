"""The figure catalogue: one row per figure, naming its file stem, its title and its draw function.

Adding a figure is one draw function (in :mod:`.paper` or :mod:`.sweeps`) plus one
row here; the workflow, the report and ``check_outputs`` read their figure lists
from this catalogue.

- :data:`CASE_FIGURES` — across the configured cases: ``draw(inputs, stem)`` with
  :class:`CaseFigureInputs`;
- :data:`SWEEP_FIGURES` — per sweep: ``draw(points, poincare, context, stem)`` with
  :class:`SweepFigureContext`; ``applies(spec)`` says whether a sweep has it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Mapping

import pandas as pd

FIGURE_FORMATS = ("png", "svg")


@dataclass(frozen=True)
class CaseFigureInputs:
    """Everything the case figures draw from, keyed by case label (cases in configured order)."""

    stiffness: Mapping[str, pd.DataFrame]
    steady: Mapping[str, pd.DataFrame]
    builtin: tuple  # labels of the cases with a built-in (model) stiffness table
    reference: str  # label of the reference case
    reference_poincare: pd.DataFrame
    reference_spectrum: pd.DataFrame
    iso: object  # coatgear.stiffness.iso6336.IsoStiffness of the reference pair
    summary: pd.DataFrame  # one row per case, 'case' holding the label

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

        return overlay_time(d.steady, column, ylabel, stem)
    return draw


def _fig14(d: CaseFigureInputs, stem):
    from .paper import metrics_bars

    return metrics_bars(d.summary, stem)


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
               _overlay("W_N", "mesh force $W$")),
    CaseFigure("fig14_metrics_by_case", "Summary: vibration metrics across coating cases", _fig14),
)


@dataclass(frozen=True)
class SweepFigureContext:
    """What a sweep figure needs besides its tables."""

    marks: tuple = ()  # (x, y, label) of configured cases on a map's axes
    substrate_E_GPa: float = 210.0  # the uncoated reference of a coating map
    labels: Mapping[str, str] = field(default_factory=dict)  # case key -> label


@dataclass(frozen=True)
class SweepFigure:
    kind: str  # file stem: sweep_{name}_{kind}
    title: str  # with {name}, {x}, {y}
    applies: Callable[[Mapping], bool]
    draw: Callable[[pd.DataFrame, pd.DataFrame, SweepFigureContext, str], list]


def _is_map(spec) -> bool:
    return "parameter_y" in spec


def _bifurcation(points, poincare, ctx, stem):
    from .sweeps import bifurcation_diagram

    return bifurcation_diagram(points, poincare, stem, labels=ctx.labels)


def _frequency_response(points, poincare, ctx, stem):
    from .sweeps import frequency_response

    return frequency_response(points, stem, labels=ctx.labels)


def _periodicity(points, poincare, ctx, stem):
    from .sweeps import periodicity_map

    return periodicity_map(points, stem, labels=ctx.labels)


def _map(metric: str):
    def draw(points, poincare, ctx, stem):
        from .sweeps import design_map

        return design_map(points, metric, stem, marks=list(ctx.marks))
    return draw


def _map_change(points, poincare, ctx, stem):
    from .sweeps import change_against_uncoated_pct, design_map

    e_s = ctx.substrate_E_GPa
    points = points.assign(delta_p2p_change_pct=change_against_uncoated_pct(points, "delta_m_p2p", e_s))
    return design_map(points, "delta_p2p_change_pct", stem, marks=list(ctx.marks),
                      metric_label=f"Change of $\\delta_{{pp}}$ vs $E_c$ = {e_s:g} GPa (%)", diverging=True)


SWEEP_FIGURES = (
    SweepFigure("bifurcation", "Sweep '{name}': bifurcation diagram, Poincaré samples of δ vs {x}",
                lambda s: not _is_map(s), _bifurcation),
    SweepFigure("frequency_response", "Sweep '{name}': frequency-response curves",
                lambda s: not _is_map(s) and s["parameter"] == "mesh_frequency_Hz", _frequency_response),
    SweepFigure("periodicity", "Sweep '{name}': periodicity and largest Lyapunov exponent vs {x}",
                lambda s: not _is_map(s), _periodicity),
    SweepFigure("map_delta_p2p", "Design map '{name}': peak-to-peak DTE over {x} × {y}", _is_map,
                _map("delta_m_p2p")),
    SweepFigure("map_dynamic_factor", "Design map '{name}': dynamic factor over {x} × {y}", _is_map,
                _map("dynamic_factor")),
    SweepFigure("map_delta_p2p_change", "Design map '{name}': change of peak-to-peak DTE against the uncoated pair",
                lambda s: _is_map(s) and s["parameter"] == "coating_E_GPa", _map_change),
)


def sweep_figures(name: str, spec: Mapping) -> list[tuple[SweepFigure, str, str]]:
    """(figure, file stem, title) of every figure a sweep has."""
    x = spec["parameter"].replace("_", " ")
    y = (spec.get("parameter_y") or "").replace("_", " ")
    return [(f, f"sweep_{name}_{f.kind}", f.title.format(name=name, x=x, y=y))
            for f in SWEEP_FIGURES if f.applies(spec)]
