"""The FE validation's coating-stress table: the gear FE model's own stresses against the analytic ones.

Rows of :func:`coatgear.stiffness.fe.stresses.comparison_summary` per case (stages/fe_stresses.py). A
quantity's verdict compares the FE/analytic ratio with the FE's own resolution (its change on the 2×
refined mesh): within 5 % (the criterion issue #20 sets for the coated half-plane), differs (the
difference exceeds 5 % and three times the FE's resolution), or not resolved.
"""

from __future__ import annotations

import math
from typing import Mapping, Sequence

from .claims import RESOLUTION_FACTOR

TOLERANCE = 0.05
QUANTITY_NAMES = {"half_width": "contact half-width a", "p0": "peak pressure p<sub>0</sub>",
                  "von_mises_layer_max": "von Mises in the layer", "von_mises_substrate_max": "von Mises in the substrate",
                  "interface_shear_max": "interface shear |τ<sub>xz</sub>|",
                  "surface_tension_max": "surface tension σ<sub>x</sub>"}
WITHIN, DIFFER, UNRESOLVED = "within 5 %", "differ", "not resolved"


def stress_verdict(ratio_median: float, rel_unc_median: float) -> str:
    """within 5 % / differ / not resolved, from the median FE/analytic ratio and the FE's relative resolution."""
    if not math.isfinite(ratio_median):
        return UNRESOLVED
    diff = abs(ratio_median - 1.0)
    unc = rel_unc_median if math.isfinite(rel_unc_median) else math.inf
    if diff + unc <= TOLERANCE:
        return WITHIN
    if diff > TOLERANCE and diff > RESOLUTION_FACTOR * unc:
        return DIFFER
    return UNRESOLVED


def fe_stresses_html(summary: Sequence[Mapping], labels: Mapping[str, str],
                     figures: Sequence[tuple[str, bytes]] = ()) -> str:
    """The subsection of the FE validation: per case, gear and quantity, FE over analytic (median and range
    over the positions away from the tip corners), the FE's resolution and the verdict; ``figures``: (title,
    PNG bytes) shown after the table."""
    from .html import _e, _figure_html, label_html

    body = []
    for r in summary:
        verdict = stress_verdict(r["ratio_median"], r["fe_rel_unc_median"])
        unc = r["fe_rel_unc_median"]
        body.append(
            f"<tr><td>{label_html(labels.get(r['case'], r['case']))}</td><td>{_e(r['gear'])}</td>"
            f"<td>{QUANTITY_NAMES.get(r['quantity'], _e(r['quantity']))}</td>"
            f"<td class=\"num\">{r['ratio_median']:.3f}</td>"
            f"<td class=\"num\">{r['ratio_min']:.3f} – {r['ratio_max']:.3f}</td>"
            f"<td class=\"num\">{'–' if not math.isfinite(unc) else f'{100 * unc:.1f} %'}</td>"
            f"<td>{_e(verdict)}</td></tr>")
    return "\n".join([
        '<h3 id="fe-stresses">Coating stresses: the gear FE model against the analytic model</h3>',
        "<p>The FE twins' stiffness jobs also recover the stresses of their own solution: the FE contact "
        "pressure of each pair, with the friction traction μp added, in the whole meshed gear (tooth bending "
        "included). The analytic model (the section <a href=\"#stresses\">Coating stresses</a>) is evaluated "
        "at the FE's own pair force and position. Ratios are FE over analytic, median and range over the mesh "
        "positions away from the tip corners (within three half-widths of a tip corner the FE contact is the "
        "corner's, which is singular). The analytic half-width is the Ritz solution of the exact layered "
        "half-plane, the built-in stiffness model's own contact. Resolution: the FE value's change on the 2× refined mesh, median "
        "over the rows. Verdict: within 5 % when the difference and the resolution together stay under 5 %; "
        "differ when the difference exceeds 5 % and three times the resolution.</p>",
        "<div class=\"scroll\"><table><thead><tr><th>case</th><th>flank</th><th>quantity</th>"
        "<th>FE / analytic</th><th>range</th><th>FE resolution</th><th>verdict</th></tr></thead><tbody>",
        *body,
        "</tbody></table></div>",
        *[_figure_html(t, p) for t, p in figures],
    ])
