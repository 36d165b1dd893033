"""The coating-stress figures' own catalogue (docs/stresses.md): one row per figure, as in :mod:`.catalog`.

A catalogue per target: the figure stages of the cases and sweeps hash :mod:`.catalog` (it is in their
import closure), so the stress figures are listed here, where only the stress-figure stage
(:mod:`coatgear.stages.stresses_figures`) reads them: adding or changing one reruns that stage alone.
The workflow, the report and ``check_outputs`` read the stress figure lists from this module.

- :data:`STRESS_FIGURES` — across the configured cases: ``draw(inputs, stem)`` with :class:`StressFigureInputs`;
- :data:`STRESS_SWEEP_FIGURES` — per sweep with stresses (:func:`sweep_has_stresses`):
  ``draw(table, labels, stem)``, ``table`` the sweep's stress table (:func:`coatgear.stages.stresses.run_sweep_stresses`);
- :data:`DESIGN_CHART_FIGURES` — the thickness/modulus design chart (``snakemake -j2 sweeps_full``):
  ``draw(chart, marks, stem)``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable, Mapping

if TYPE_CHECKING:  # the Snakefile reads the catalogue at plan time: no pandas there
    import pandas as pd


@dataclass(frozen=True)
class StressFigureInputs:
    """Every case's stress table (concatenated, with ``case`` and ``label``) and stress field at its worst position
    (concatenated likewise, with the position's ``thickness_m``, ``half_width_m``, ``roll_angle_rad``)."""

    tables: pd.DataFrame
    fields: pd.DataFrame


@dataclass(frozen=True)
class StressFigure:
    stem: str
    title: str
    draw: Callable[[StressFigureInputs, str], list]


def _by_case(d: StressFigureInputs, stem):
    from .stresses import stresses_by_case_figure

    return stresses_by_case_figure(d.tables, stem)


def _field(d: StressFigureInputs, stem):
    from .stresses import stress_field_figure

    return stress_field_figure(d.fields, stem)


STRESS_FIGURES = (
    StressFigure("stresses_by_case",
                 "Coating stresses along the path of contact: peak interface shear and peak layer von Mises against "
                 "the pinion roll angle, static and dynamic load, per case (docs/stresses.md)", _by_case),
    StressFigure("stresses_field",
                 "Stress field in and below the layer at the worst mesh position (pinion flank, dynamic load): von "
                 "Mises and shear stress τ_xz, per case (docs/stresses.md)", _field),
)


#: The swept parameters whose 1-D sweeps have stresses. Not a lubricated model's coating factor: the stresses'
#: traction is the constant μ (docs/stresses.md).
STRESS_SWEEP_PARAMETERS = ("mesh_frequency_Hz", "torque_pinion_Nm", "coating_E_GPa", "coating_thickness_um",
                           "friction_coefficient")


def sweep_has_stresses(spec: Mapping) -> bool:
    """A 1-D brute-force sweep of a parameter of :data:`STRESS_SWEEP_PARAMETERS` with the constant μ: the points of
    one stress body, torque and μ share one LTCA and one set of peak tables (a speed sweep's are one such group
    per case; docs/stresses.md)."""
    lubricated = (spec.get("friction") or {}).get("model", "constant") != "constant"
    return (spec.get("method", "brute_force") != "continuation" and "parameter_y" not in spec
            and spec["parameter"] in STRESS_SWEEP_PARAMETERS and not lubricated)


@dataclass(frozen=True)
class StressSweepFigure:
    kind: str  # file stem: sweep_{name}_{kind}
    title: str  # with {name}
    draw: Callable[[pd.DataFrame, Mapping, str], list]


def _sweep_stresses(table, labels, stem):
    from .stresses import sweep_stresses_figure

    return sweep_stresses_figure(table, labels, stem)


STRESS_SWEEP_FIGURES = (
    StressSweepFigure("stresses", "Sweep '{name}': peak interface shear and peak von Mises in the layer (uncoated: "
                      "in the body) against {x}, static and dynamic load, per case", _sweep_stresses),
)


def stress_sweep_figures(name: str, spec: Mapping) -> list[tuple[StressSweepFigure, str, str]]:
    """(figure, file stem, title) of every stress figure of a sweep (none if it has no stresses)."""
    if not sweep_has_stresses(spec):
        return []
    x = {"mesh_frequency_Hz": "mesh frequency", "torque_pinion_Nm": "pinion torque", "coating_E_GPa": "coating modulus",
         "coating_thickness_um": "coating thickness", "friction_coefficient": "friction coefficient"}[spec["parameter"]]
    return [(f, f"sweep_{name}_{f.kind}", f.title.format(name=name, x=x)) for f in STRESS_SWEEP_FIGURES]


@dataclass(frozen=True)
class DesignChartFigure:
    stem: str
    title: str
    draw: Callable[[pd.DataFrame, list, str], list]


def _design(chart, marks, stem):
    from .stresses import design_chart_figure

    return design_chart_figure(chart, marks, stem)


DESIGN_CHART_FIGURES = (
    DesignChartFigure("stresses_design_chart",
                      "Design chart: peak interface shear over coating thickness and modulus at the paper's load, "
                      "static and dynamic, with its minimum (docs/stresses.md)", _design),
)
