"""The report's "Coating stresses" section: per case and flank the peak stresses in MPa, static and under the
dynamic load, the dynamic stress factor beside the dynamic factor, where on the flank, safety factors where
the case gives a strength (docs/stresses.md), a line per 1-D sweep, and the stress figures."""

from __future__ import annotations

import math
from typing import Mapping, Sequence

import pandas as pd

from ..numbers import format_significant
from .html import _e, _figure_html, _finite, label_html

#: (summary quantity, heading (HTML)) of the table's stress columns
QUANTITIES = (("interface_shear_max", "Interface |τ<sub>xz</sub>|"),
              ("von_mises_layer_max", "von Mises, layer"),
              ("von_mises_substrate_max", "von Mises, substrate"),
              ("surface_tension_max", "Surface tension σ<sub>x</sub>"))


def _at_value(parameter: str):
    """A sweep point's parameter value in the report's words (HTML): f<sub>m</sub> = 4.5 kHz, T<sub>p</sub> = 90 N·m."""
    words = {"mesh_frequency_Hz": ("f<sub>m</sub>", 1e3, " kHz"), "torque_pinion_Nm": ("T<sub>p</sub>", 1.0, " N·m"),
             "coating_E_GPa": ("E<sub>c</sub>", 1.0, " GPa"), "coating_thickness_um": ("t<sub>c</sub>", 1.0, " µm"),
             "friction_coefficient": ("μ", 1.0, "")}
    symbol, div, unit = words.get(parameter, (_e(parameter), 1.0, ""))
    return lambda v: f"{symbol} = {float(v) / div:.3g}{unit}"


def _sig(v, sig: int) -> str:
    """``v`` to ``sig`` significant digits by the one digits rule (:func:`coatgear.numbers.format_significant`;
    these stresses have no numerical uncertainty of their own: they are functions of the case's tables)."""
    return format_significant(v, sig)


def _mpa(v) -> str:
    return _sig(v / 1e6, 4) if _finite(v) else "—"


def _num(v, sig=3) -> str:
    return _sig(v, sig)


def _where(d: Mapping) -> str:
    for q in ("interface_shear_max", "von_mises_substrate_max"):
        dia, roll = d.get(f"{q}_dynamic_diameter_m"), d.get(f"{q}_dynamic_roll_angle_rad")
        if _finite(dia) and _finite(d.get(f"{q}_dynamic_Pa")):
            return f"d = {dia * 1e3:.1f} mm, roll angle {math.degrees(roll):.1f}°"
    return "—"


def stresses_html(cases: Mapping[str, Mapping], labels: Mapping[str, str], dynamic_factors: Mapping[str, float],
                  sweeps: Mapping[str, pd.DataFrame], figures: Sequence[tuple[str, bytes]],
                  without_model: Sequence[str] = (), first_figure: int = 1) -> str:
    """``cases``: case → its stress table's metadata summary (gear → quantities, :func:`coatgear.stiffness.
    flank_stresses.summarize` with safety factors); ``dynamic_factors``: case → W_max/W_0 of the summary;
    ``sweeps``: sweep → its stress table; ``figures``: (title, PNG bytes)."""
    strength = any(k.startswith("safety_factor_") for s in cases.values() for d in s.values() for k in d)
    head = ["Case", "Flank"] + [f"{h}: static / dynamic (MPa), factor" for _, h in QUANTITIES]
    head += ["Dynamic factor W<sub>max</sub>/W<sub>0</sub>", "Where (dynamic peak)"]
    if strength:
        head += ["Safety factor, interface: static / dynamic", "Safety factor, layer: static / dynamic"]
    rows = []
    for case, summary in cases.items():
        for gear in sorted(summary, key=lambda g: g != "pinion"):
            d = summary[gear]
            cells = [f"<td>{label_html(labels.get(case, case))}<br><code>{_e(case)}</code></td>", f"<td>{_e(gear)}</td>"]
            for q, _ in QUANTITIES:
                st, dy, f = d.get(f"{q}_static_Pa"), d.get(f"{q}_dynamic_Pa"), d.get(f"{q}_dynamic_stress_factor")
                cells.append(f'<td class="num">{_e(_mpa(st))} / {_e(_mpa(dy))}, {_e(_num(f))}</td>'
                             if _finite(dy) else "<td>—</td>")
            cells += [f'<td class="num">{_e(_num(dynamic_factors.get(case)))}</td>', f"<td>{_e(_where(d))}</td>"]
            if strength:
                for k in ("interface_shear", "layer_von_mises"):
                    st, dy = d.get(f"safety_factor_{k}_static"), d.get(f"safety_factor_{k}_dynamic")
                    cells.append(f'<td class="num">{_e(_num(st))} / {_e(_num(dy))}</td>' if _finite(dy) else "<td>—</td>")
            rows.append("<tr>" + "".join(cells) + "</tr>")
    table = (f'<div class="scroll"><table class="stresses"><thead><tr>{"".join(f"<th>{h}</th>" for h in head)}'
             f'</tr></thead><tbody>\n' + "\n".join(rows) + "\n</tbody></table></div>")
    note = ("<p>The analytic layered-contact stresses of each loaded pair along the path of contact "
            "(bonded layer on a half-plane, Hertz pressure with the friction traction μp, built-in load sharing; "
            "docs/stresses.md), peak over the mesh. <i>Static</i>: the nominal torque; <i>dynamic</i>: the "
            "largest normal mesh force of the steady orbit at each mesh phase. The factor is dynamic over static: "
            "a stress grows like the square root of the load (the half-width grows with it), and the largest "
            "total force comes in double contact, so it stays well below W<sub>max</sub>/W<sub>0</sub>. The "
            "uncoated pair has no layer or interface (—); its substrate column is the body's peak.</p>")
    parts = ['<h2 id="stresses">Coating stresses</h2>', note, table]
    if not strength:
        parts.append('<p class="note">No case gives a coating strength (<code>coating.strength</code>), so no safety '
                     "factor is shown; literature ranges for DLC are in docs/stresses.md.</p>")
    if without_model:
        parts.append(f'<p class="note">No stresses for {_e(", ".join(without_model))}: the stiffness comes from an '
                     "ingested table, which has no stress model.</p>")
    for name, t in sorted(sweeps.items()):
        lines = []
        at = _at_value(str(t["parameter"].iloc[0]) if "parameter" in t.columns and len(t) else "mesh_frequency_Hz")
        for case, c in t.groupby("case", sort=False):
            q = "interface_shear_max" if c["interface_shear_max_dynamic_Pa"].notna().any() else "von_mises_substrate_max"
            i = c[f"{q}_dynamic_Pa"].idxmax()
            text = (f"{label_html(labels.get(case, case))}: largest dynamic "
                    f"{'interface shear' if q == 'interface_shear_max' else 'body von Mises'} "
                    f"{_e(_mpa(c.loc[i, f'{q}_dynamic_Pa']))} MPa at {at(c.loc[i, 'value'])} "
                    f"({_e(c.loc[i, 'direction'])}), factor {_e(_num(c.loc[i, f'{q}_dynamic_stress_factor']))} "
                    f"(static {_e(_mpa(c.loc[i, f'{q}_static_Pa']))} MPa)")
            for k in ("interface_shear", "layer_von_mises"):
                col = f"safety_factor_{k}_dynamic"
                if col in c.columns and c[col].notna().any():
                    j = c[col].idxmin()
                    text += (f"; lowest safety factor ({k.replace('_', ' ')}) {_e(_num(c.loc[j, col]))} at "
                             f"{at(c.loc[j, 'value'])}")
            lines.append(f"<li>{text}</li>")
        parts.append(f'<div class="sweep"><h3>Sweep {_e(name)}</h3><ul>{"".join(lines)}</ul></div>')
    parts += [_figure_html(t, p, f"stress-figure-{first_figure + i}") for i, (t, p) in enumerate(figures)]
    return "\n".join(parts)
