"""The coating-stress figures (their catalogue: :mod:`.catalog_stresses`).  No physics here: the tables come
from :mod:`coatgear.stages.stresses`.

- :func:`stresses_by_case_figure`: along the path of contact, per case: (a) peak interface shear, (b) peak
  layer von Mises.  Pinion flank, against its roll angle; solid: dynamic load, dashed: static load; one
  colour per case.  Each loaded tooth pair is its own line (two pairs share the load in double contact).
  The uncoated case has no layer: panel (b) shows its body's peak von Mises as the reference.
- :func:`stress_field_figure`: von Mises and τ_xz in and below the layer at the worst mesh position, per case.
- :func:`sweep_stresses_figure`: the peaks along a 1-D sweep, coated against uncoated.
- :func:`design_chart_figure`: peak interface shear over coating thickness × modulus, static and dynamic.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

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


def stress_field_figure(fields: pd.DataFrame, stem) -> list[Path]:
    """One row per case: von Mises (left) and τ_xz (right) over x/a and depth (µm), the interface dashed."""
    import numpy as np

    from .style import DOUBLE_COLUMN_IN, case_label, panel_letter, render, require

    require(fields, ["case", "label", "x_m", "depth_m", "von_mises_Pa", "tau_xz_Pa", "half_width_m", "thickness_m",
                     "roll_angle_rad"], "stress field table")
    cases = list(dict.fromkeys(fields["case"]))
    n = len(cases)

    def draw(fig, axes):
        letters = iter("abcdefghijklmnopqrstuvwxyz")
        vmax = float(fields["von_mises_Pa"].max()) / 1e6
        tmax = float(fields["tau_xz_Pa"].abs().max()) / 1e6
        for i, case in enumerate(cases):
            f = fields[fields["case"] == case]
            a, t = float(f["half_width_m"].iloc[0]), float(f["thickness_m"].iloc[0])
            xs = np.unique(f["x_m"].to_numpy())
            zs = np.unique(f["depth_m"].to_numpy())
            grid = f.sort_values(["depth_m", "x_m"])
            for j, (col, cmap, lim, name) in enumerate((("von_mises_Pa", "viridis", (0.0, vmax), r"$\sigma_\mathrm{vM}$"),
                                                        ("tau_xz_Pa", "RdBu_r", (-tmax, tmax), r"$\tau_{xz}$"))):
                ax = axes[i, j]
                panel_letter(ax, next(letters))
                z = grid[col].to_numpy().reshape(zs.size, xs.size) / 1e6
                im = ax.pcolormesh(xs / a, zs * 1e6, z, cmap=cmap, vmin=lim[0], vmax=lim[1], shading="auto",
                                   rasterized=True)
                if t > 0:
                    ax.axhline(t * 1e6, color="white" if j == 0 else "black", linestyle="--", linewidth=0.8)
                ax.invert_yaxis()
                text = case_label(str(f["label"].iloc[0]))
                text = "uncoated" if text.startswith("uncoated") else text
                ax.set_title(f"{text}: {name}" + (f", roll angle {np.degrees(float(f['roll_angle_rad'].iloc[0])):.1f}°"
                                                  if j == 0 else ""), fontsize=7, loc="right")
                ax.set_ylabel("depth (µm)")
                if i == n - 1:
                    ax.set_xlabel("x / a (rolling direction)")
                fig.colorbar(im, ax=ax, label=f"{name} (MPa)")

    return render(draw, DOUBLE_COLUMN_IN, 2.0 * n + 0.4, stem, n, 2)


def sweep_stresses_figure(table: pd.DataFrame, labels, stem) -> list[Path]:
    """Peak interface shear (a) and peak layer (uncoated: body) von Mises (b) against the swept parameter (the table's
    ``parameter``), max of both flanks; solid: dynamic load, dashed: static (the largest over the sweep: a speed
    sweep has one static load, a torque or coating sweep one per point); sweep directions up and down as markers."""
    import numpy as np

    from .style import COLORS, DOUBLE_COLUMN_IN, case_label, legend_below, panel_letter, render, require

    require(table, ["case", "direction", "value", "gear", "interface_shear_max_static_Pa", "interface_shear_max_dynamic_Pa",
                    "von_mises_layer_max_dynamic_Pa", "von_mises_substrate_max_dynamic_Pa"], "sweep stress table")
    cases = list(dict.fromkeys(table["case"]))
    markers = {"up": "^", "down": "v", "none": "o"}
    parameter = str(table["parameter"].iloc[0]) if "parameter" in table.columns and len(table) else "mesh_frequency_Hz"
    if parameter == "mesh_frequency_Hz":
        x_div, x_label = 1e3, r"mesh frequency $f_\mathrm{m}$ (kHz)"
    else:
        from .style import parameter_label

        x_div, x_label = 1.0, parameter_label(parameter)

    def draw(fig, axes):
        for col, (q, ylabel) in enumerate((("interface_shear_max", r"peak interface $|\tau_{xz}|$ (MPa)"),
                                           ("von_mises_layer_max", r"peak von Mises in the layer (MPa)"))):
            ax = axes[0, col]
            panel_letter(ax, "ab"[col])
            for i, case in enumerate(cases):
                c = table[table["case"] == case]
                label = case_label(str(labels.get(case, case)))
                qq = q
                if c[f"{q}_dynamic_Pa"].isna().all():
                    if q != "von_mises_layer_max":
                        continue
                    qq, label = "von_mises_substrate_max", label + " (body)"
                per = c.groupby(["direction", "value"], sort=True)[[f"{qq}_dynamic_Pa", f"{qq}_static_Pa"]].max()
                for d, g in per.groupby(level="direction"):
                    x = g.index.get_level_values("value").to_numpy()
                    ax.plot(x / x_div, g[f"{qq}_dynamic_Pa"].to_numpy() / 1e6, color=COLORS[i % len(COLORS)],
                            marker=markers.get(d, "o") if x.size <= 80 else None, markersize=2.5, linewidth=0.8,
                            label=(f"{label}, dynamic" + (f" ({d})" if d != "none" else "")) if col == 1 else None)
                st = per[f"{qq}_static_Pa"].to_numpy() / 1e6
                if np.nanmax(st) - np.nanmin(st) <= 1e-9 * np.nanmax(np.abs(st)):  # one static load (a speed sweep)
                    ax.axhline(float(np.nanmax(st)), color=COLORS[i % len(COLORS)], linestyle="--", linewidth=0.8,
                               label=f"{label}, static" if col == 1 else None)
                else:  # a torque or coating sweep: the static load's peak moves with the parameter
                    xs = per.index.get_level_values("value").to_numpy()
                    order = np.argsort(xs, kind="stable")
                    ax.plot(xs[order] / x_div, st[order], color=COLORS[i % len(COLORS)], linestyle="--",
                            linewidth=0.8, label=f"{label}, static" if col == 1 else None)
            if not ax.lines:  # an uncoated-only sweep has no interface
                ax.text(0.5, 0.5, "no coated case in this sweep:\nno interface", transform=ax.transAxes,
                        ha="center", va="center")
                ax.set_yticks([])
            ax.set_xlabel(x_label)
            ax.set_ylabel(ylabel)
            ax.grid(True, linewidth=0.3)
        legend_below(fig, axes[0, 1], ncols=2)

    return render(draw, DOUBLE_COLUMN_IN, 0.5 * DOUBLE_COLUMN_IN + 0.9, stem, 1, 2)


def design_chart_figure(chart: pd.DataFrame, marks, stem) -> list[Path]:
    """Peak interface shear (MPa) over thickness (µm) × coating modulus (GPa): (a) static, (b) dynamic, the
    minimum of each marked (star) and the configured cases (``marks``: (thickness_um, E_GPa, text))."""
    import numpy as np

    from .style import DOUBLE_COLUMN_IN, panel_letter, render, require

    require(chart, ["thickness_m", "E_c_Pa", "interface_shear_max_static_Pa", "interface_shear_max_dynamic_Pa"],
            "design chart table")
    ts = np.unique(chart["thickness_m"].to_numpy())
    es = np.unique(chart["E_c_Pa"].to_numpy())
    g = chart.sort_values(["E_c_Pa", "thickness_m"])
    lo = float(g[["interface_shear_max_static_Pa", "interface_shear_max_dynamic_Pa"]].min().min()) / 1e6
    hi = float(g[["interface_shear_max_static_Pa", "interface_shear_max_dynamic_Pa"]].max().max()) / 1e6

    def draw(fig, axes):
        for j, which in enumerate(("static", "dynamic")):
            ax = axes[0, j]
            panel_letter(ax, "ab"[j])
            z = g[f"interface_shear_max_{which}_Pa"].to_numpy().reshape(es.size, ts.size) / 1e6
            im = ax.pcolormesh(ts * 1e6, es / 1e9, z, cmap="viridis", vmin=lo, vmax=hi, shading="auto", rasterized=True)
            cs = ax.contour(ts * 1e6, es / 1e9, z, colors="white", linewidths=0.5)
            ax.clabel(cs, fontsize=5, fmt="%.0f")
            k = int(np.argmin(z))
            ie, it = np.unravel_index(k, z.shape)
            ax.plot(ts[it] * 1e6, es[ie] / 1e9, marker="*", color="#D55E00", markersize=9, markeredgecolor="white",
                    markeredgewidth=0.5, clip_on=False, zorder=5)
            ax.text(0.97, 0.03, f"★ lowest: {z[ie, it]:.1f} MPa at {ts[it] * 1e6:.0f} µm, {es[ie] / 1e9:.0f} GPa",
                    transform=ax.transAxes, ha="right", va="bottom", fontsize=6, color="white")
            for x, y, text in marks:
                ax.plot(x, y, marker="o", color="white", markersize=3, markeredgecolor="black", markeredgewidth=0.4)
                ax.annotate(text, (x, y), xytext=(4, -8), textcoords="offset points", fontsize=5.5, color="white")
            ax.set_xlabel("coating thickness (µm)")
            ax.set_ylabel(r"coating modulus $E_\mathrm{c}$ (GPa)")
            ax.set_title(f"{which} load", fontsize=8)
            fig.colorbar(im, ax=ax, label=r"peak interface $|\tau_{xz}|$ (MPa)")

    return render(draw, DOUBLE_COLUMN_IN, 0.45 * DOUBLE_COLUMN_IN + 0.5, stem, 1, 2)
