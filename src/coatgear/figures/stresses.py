"""Coating stresses along the path of contact, per case: (a) peak interface shear, (b) peak layer von Mises.

Pinion flank, against its roll angle; solid: dynamic load, dashed: static load; one colour per case.
Each loaded tooth pair is its own line (two pairs share the load in double contact).  The uncoated
case has no layer: panel (b) shows its body's peak von Mises as the reference.  No physics here:
the tables come from :func:`coatgear.stages.stresses.run_case_stresses`.

The catalogue of this target's figures, :data:`STRESS_FIGURES`, is kept here and not in
:mod:`.catalog`: the `all` target's figure and sweep stages hash the catalogue's source, so an
entry there would rekey them (and `all`'s outputs must not change for a named target).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Callable

if TYPE_CHECKING:  # the Snakefile reads STRESS_FIGURES at plan time: no pandas or matplotlib there
    import pandas as pd


def stresses_by_case_figure(table: pd.DataFrame, stem) -> list[Path]:
    import numpy as np

    from .style import COLORS, DOUBLE_COLUMN_IN, case_label, legend_below, panel_letter, render, require

    require(table, ["case", "label", "gear", "pair", "roll_angle_rad", "interface_shear_max_static_Pa",
                    "interface_shear_max_dynamic_Pa", "von_mises_layer_max_static_Pa", "von_mises_layer_max_dynamic_Pa",
                    "von_mises_substrate_max_static_Pa", "von_mises_substrate_max_dynamic_Pa"], "stress table")
    t = table[table["gear"] == "pinion"]
    cases = list(dict.fromkeys(t["case"]))

    def draw(fig, axes):
        for col, (q, ylabel) in enumerate((("interface_shear_max", r"peak interface $|\tau_{xz}|$ (MPa)"),
                                           ("von_mises_layer_max", r"peak von Mises in the layer (MPa)"))):
            ax = axes[0, col]
            panel_letter(ax, "ab"[col])
            for i, case in enumerate(cases):
                c = t[t["case"] == case]
                label = case_label(str(c["label"].iloc[0]))
                for which, ls in (("dynamic", "-"), ("static", "--")):
                    colname = f"{q}_{which}_Pa"
                    if c[colname].isna().all():
                        if q != "von_mises_layer_max":
                            continue
                        colname = f"von_mises_substrate_max_{which}_Pa"  # uncoated: the body's peak
                        label_c = label + " (body)"
                    else:
                        label_c = label
                    first = True
                    for _, p in c.groupby("pair"):
                        p = p.sort_values("roll_angle_rad")
                        ax.plot(np.degrees(p["roll_angle_rad"]), p[colname] / 1e6, color=COLORS[i % len(COLORS)],
                                linestyle=ls, linewidth=0.9,
                                label=f"{label_c}, {which}" if first and col == 1 else None)
                        first = False
            ax.set_xlabel(r"pinion roll angle (deg)")
            ax.set_ylabel(ylabel)
            ax.grid(True, linewidth=0.3)
        legend_below(fig, axes[0, 1], ncols=2)

    return render(draw, DOUBLE_COLUMN_IN, 0.5 * DOUBLE_COLUMN_IN + 0.6, stem, 1, 2)


@dataclass(frozen=True)
class StressFigure:
    """A figure of the named target ``snakemake -j2 coating_stresses``: ``draw(stress_table, stem)``
    (every case's stress table, concatenated, with columns ``case`` and ``label``)."""

    stem: str
    title: str
    draw: Callable[[pd.DataFrame, str], list]


STRESS_FIGURES = (
    StressFigure("stresses_by_case",
                 "Coating stresses along the path of contact: peak interface shear and peak layer von Mises against "
                 "the pinion roll angle, static and dynamic load, per case (docs/stresses.md)", stresses_by_case_figure),
)
