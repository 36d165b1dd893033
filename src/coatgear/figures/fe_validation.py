"""Fig. 5, FE variant: the built-in mesh-stiffness model against the 2-D FE model (docs/fe.md).

The paper validated its FE model against KISSsoft (its Fig. 5); here the built-in model is
validated against FE: (a) TVMS against mesh phase, FE points over built-in curves, for the
paper's coating cases; (b) the coating effect on the mean mesh stiffness against E_c;
(c) the same against the coating thickness.  The built-in model of version 1 (the
Hertz-field layer term, ``contact_model="hertz_field"``) is drawn dotted beside the current one.
No physics here: the tables come from :mod:`coatgear.stages.fe_validation`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from .style import COLORS, DOUBLE_COLUMN_IN, display_scale, panel_letter, render, require


def fe_validation_figure(comparison: pd.DataFrame, tvms: pd.DataFrame, curves: pd.DataFrame,
                         tvms_moduli_GPa, thickness_um: float, substrate_E_GPa: float, stem) -> list[Path]:
    """Three panels (see the module docstring); ``comparison``, ``tvms`` and ``curves`` are the
    gathered tables of the FE-validation stage."""
    require(comparison, ["thickness_um", "E_c_GPa", "fe_mean_effect_pct", "in_modulus_sweep", "in_thickness_sweep"],
            "FE comparison table")
    require(tvms, ["mesh_phase", "k_mesh_N_per_m", "thickness_um", "E_c_GPa", "model"], "FE TVMS table")
    require(curves, ["sweep", "contact_model", "thickness_um", "E_c_GPa", "mean_effect_pct"], "built-in curves")
    scale, unit = display_scale("k_mesh_N_per_m")

    def draw(fig, axes):
        ax = axes[0, 0]
        panel_letter(ax, "a")
        for i, E in enumerate(tvms_moduli_GPa):
            sel = np.isclose(tvms["E_c_GPa"], E) & np.isclose(tvms["thickness_um"], thickness_um)
            bi = tvms[sel & (tvms["model"] == "builtin")].sort_values("mesh_phase")
            fe = tvms[sel & (tvms["model"] == "fe")].sort_values("mesh_phase")
            name = "uncoated" if np.isclose(E, substrate_E_GPa) else f"$E_c$ = {E:g} GPa"
            ax.plot(bi["mesh_phase"], bi["k_mesh_N_per_m"] * scale, color=COLORS[i], linewidth=0.9,
                    label=f"built-in, {name}")
            ax.plot(fe["mesh_phase"], fe["k_mesh_N_per_m"] * scale, color=COLORS[i], linestyle="none", marker="o",
                    markersize=2.6, markerfacecolor="none", markeredgewidth=0.7, label=f"FE, {name}")
        ax.set_xlabel("Mesh phase (mesh periods)")
        ax.set_ylabel(f"Mesh stiffness $k_m$ ({unit})")
        ax.set_title(f"{thickness_um:g} µm coating", fontsize="small")
        ax.legend(fontsize="x-small", ncols=2, loc="upper center", bbox_to_anchor=(0.5, -0.2))

        ax = axes[0, 1]
        panel_letter(ax, "b")
        cm = curves[curves["sweep"] == "modulus"]
        for model, style, label in (("layered", "-", "built-in (layered half-plane)"),
                                    ("hertz_field", ":", "built-in, v1's Hertz-field contact")):
            c = cm[cm["contact_model"] == model].sort_values("E_c_GPa")
            ax.plot(c["E_c_GPa"], c["mean_effect_pct"], color=COLORS[0], linestyle=style, linewidth=0.9, label=label)
        pts = comparison[comparison["in_modulus_sweep"]]
        ax.plot(pts["E_c_GPa"], pts["fe_mean_effect_pct"], color=COLORS[1], linestyle="none", marker="o",
                markersize=3.5, label="FE")
        ax.axhline(0.0, color="0.6", linewidth=0.5)
        ax.axvline(substrate_E_GPa, color="0.6", linewidth=0.5)
        ax.set_xlabel("Coating modulus $E_c$ (GPa)")
        ax.set_ylabel("Change of mean $k_m$ vs uncoated (%)")
        ax.set_title(f"{thickness_um:g} µm coating", fontsize="small")
        ax.legend(fontsize="x-small", loc="upper center", bbox_to_anchor=(0.5, -0.2))

        ax = axes[0, 2]
        panel_letter(ax, "c")
        ct = curves[curves["sweep"] == "thickness"]
        pts = comparison[comparison["in_thickness_sweep"]]
        for i, E in enumerate(sorted(ct["E_c_GPa"].unique())):
            for model, style in (("layered", "-"), ("hertz_field", ":")):
                c = ct[(ct["contact_model"] == model) & np.isclose(ct["E_c_GPa"], E)].sort_values("thickness_um")
                ax.plot(c["thickness_um"], c["mean_effect_pct"], color=COLORS[2 + i], linestyle=style, linewidth=0.9)
            p = pts[np.isclose(pts["E_c_GPa"], E)]
            ax.plot(p["thickness_um"], p["fe_mean_effect_pct"], color=COLORS[2 + i], linestyle="none", marker="o",
                    markersize=3.5, label=f"$E_c$ = {E:g} GPa: FE (points), built-in (line)")
        ax.plot([], [], color="0.3", linestyle=":", linewidth=0.9, label="built-in, v1's Hertz-field contact")
        ax.axhline(0.0, color="0.6", linewidth=0.5)
        ax.set_xscale("log")
        ax.set_xlabel("Coating thickness (µm)")
        ax.set_ylabel("Change of mean $k_m$ vs uncoated (%)")
        ax.legend(fontsize="x-small", loc="upper center", bbox_to_anchor=(0.5, -0.2))

    return render(draw, DOUBLE_COLUMN_IN, 3.6, stem, ncols=3)
