"""The gear FE model's coating stresses against the analytic ones, along the path of contact (docs/stresses.md).

One column per compared case (by E_c), three rows: the peak contact pressure p0, the largest von Mises stress
(in the layer of a coated flank, in the body of an uncoated one) and the largest interface shear |τ_xz|, on
the pinion flank against the LOA position s. FE values as points with their refinement uncertainty
|f_h − f_h/2| as error bars, the analytic model at the same force and position as a line; rows at a tip corner
(singular in the FE) hollow. No physics here: the table is :mod:`coatgear.stages.fe_stresses`'s.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from .style import COLORS, DOUBLE_COLUMN_IN, panel_letter, render, require

ROWS = (("p0_Pa", "$p_0$ (MPa)"),
        ("von_mises_layer_max_Pa", "von Mises, layer (MPa)"),
        ("interface_shear_max_Pa", "interface $|\\tau_{xz}|$ (MPa)"))


def fe_stresses_figure(compared: pd.DataFrame, stem) -> list[Path]:
    """The figure of the module docstring from ``results/fe_validation/stresses.parquet``."""
    require(compared, ["case", "E_c_GPa", "gear", "s_m", "near_tip_corner", "fe_p0_Pa", "analytic_p0_Pa"],
            "FE stress comparison")
    pin = compared[compared["gear"] == "pinion"]
    cases = sorted(pin["case"].unique(), key=lambda c: float(pin.loc[pin["case"] == c, "E_c_GPa"].iloc[0]))

    def column(q, sub):
        """The FE and analytic columns of row quantity q; an uncoated flank's von Mises is the substrate's."""
        if q == "von_mises_layer_max_Pa" and sub["fe_von_mises_layer_max_Pa"].isna().all():
            q = "von_mises_substrate_max_Pa"
        stem_ = q[: -len("_Pa")]
        return sub[f"fe_{q}"], sub[f"fe_{stem_}_unc_Pa"], sub[f"analytic_{q}"], q

    def draw(fig, axes):
        letters = iter("abcdefghi")
        for j, case in enumerate(cases):
            sub = pin[pin["case"] == case].sort_values("s_m")
            E = float(sub["E_c_GPa"].iloc[0])
            uncoated = sub["fe_von_mises_layer_max_Pa"].isna().all()  # an uncoated flank has no layer columns
            name = "uncoated" if uncoated else f"$E_c$ = {E:g} GPa"
            s_mm = sub["s_m"].to_numpy() * 1e3
            for i, (q, label) in enumerate(ROWS):
                ax = axes[i, j]
                panel_letter(ax, next(letters))
                fe, unc, an, used = column(q, sub)
                if fe.isna().all():
                    ax.text(0.5, 0.5, "no layer, no interface", ha="center", va="center", transform=ax.transAxes,
                            fontsize="small", color="0.4")
                    ax.set_xticks([]), ax.set_yticks([])
                    continue
                corner = sub["near_tip_corner"].to_numpy()
                # each pair's rows as a line of its own (the two pairs' positions overlap in s)
                for pair, g in sub.assign(_an=an.to_numpy()).groupby("pair"):
                    ax.plot(g["s_m"] * 1e3, g["_an"] / 1e6, color=COLORS[0], linewidth=0.9,
                            label="analytic (layered Hertz, Ritz half-width)" if pair == sub["pair"].min() else None)
                ok = ~corner
                ax.errorbar(s_mm[ok], fe.to_numpy()[ok] / 1e6, yerr=unc.to_numpy()[ok] / 1e6, color=COLORS[1],
                            linestyle="none", marker="o", markersize=2.4, elinewidth=0.6, capsize=0,
                            label="FE (gear model), ± |h − h/2|")
                if corner.any():
                    ax.plot(s_mm[corner], fe.to_numpy()[corner] / 1e6, color=COLORS[1], linestyle="none",
                            marker="o", markersize=2.4, markerfacecolor="none", markeredgewidth=0.6,
                            label="FE at a tip corner (singular)")
                if i == 0:
                    ax.set_title(name, fontsize="small")
                if i == len(ROWS) - 1 or (i == 1 and uncoated):
                    ax.set_xlabel("LOA position $s$ (mm)")
                if j == 0:
                    ax.set_ylabel(label)
                if used == "von_mises_substrate_max_Pa":
                    ax.text(0.03, 0.9, "uncoated: in the body", transform=ax.transAxes, fontsize="x-small",
                            color="0.3", va="top")
        handles, labels = axes[0, 0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="outside lower center", ncols=3, fontsize="x-small")

    return render(draw, DOUBLE_COLUMN_IN, 0.62 * DOUBLE_COLUMN_IN, stem, nrows=len(ROWS), ncols=max(len(cases), 1))
