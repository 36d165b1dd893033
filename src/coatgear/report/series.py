"""The coating's effect on a further coating series beside the paper's: the pair as made.

The paper's cases are sharp, unmodified teeth under an assumed 10 µm sine static transmission error.
A further series (config/plan.py ``further_series``; the shipped one is ``modified_*``: 0.2 mm tip
roundings, 10 µm of tip relief and the per-pair mesh force of docs/model.md §7, the excitation from the
geometry) asks the paper's question of a pair as it is made. :func:`series_effects` sets the coating's
effect on each series side by side, each against its own uncoated case, with the resolution of
:func:`coatgear.report.models.effect` (the two runs' integrator uncertainties summed); a change of sign
between the series is counted only where both effects are resolved (3× their resolution).
"""

from __future__ import annotations

import math
from typing import Mapping, Sequence

import pandas as pd

from .claims import RESOLUTION_FACTOR
from .models import QUANTITIES, effect, effect_text

SERIES_COLUMNS = ("series", "quantity", "column", "E_c_GPa", "effect_pct", "effect_unc_pct")


def series_effects(summary: pd.DataFrame, series: Mapping[str, Sequence[str]]) -> pd.DataFrame:
    """One row per series (its reference case), quantity and coated modulus: the change against the
    series' reference in %, with its resolution (columns :data:`SERIES_COLUMNS`)."""
    rows = []
    for reference, cases in series.items():
        e_ref = float(summary.loc[summary["case"] == reference, "E_c_GPa"].iloc[0])
        for column, what in QUANTITIES:
            if column not in summary.columns:
                continue
            for case in cases:
                e = float(summary.loc[summary["case"] == case, "E_c_GPa"].iloc[0])
                if e == e_ref:
                    continue
                pct, unc = effect(summary, case, reference, column)
                rows.append({"series": reference, "quantity": what, "column": column, "E_c_GPa": e,
                             "effect_pct": pct, "effect_unc_pct": unc})
    return pd.DataFrame(rows, columns=list(SERIES_COLUMNS))


def resolved(pct: float, unc: float) -> bool:
    return math.isfinite(unc) and abs(pct) > RESOLUTION_FACTOR * unc


def sign_changes(effects: pd.DataFrame, paper: str, further: str) -> tuple[int, int]:
    """(response quantities × moduli where the two series' effects are both resolved, of them those of opposite
    sign). The mesh-stiffness rows do not count: the built-in table of a modified pair is the sharp pair's."""
    response = ~effects["column"].str.startswith("k_mesh")
    a = effects[response & (effects["series"] == paper)].set_index(["column", "E_c_GPa"])
    b = effects[response & (effects["series"] == further)].set_index(["column", "E_c_GPa"])
    both, flips = 0, 0
    for key in a.index.intersection(b.index):
        ra, rb = a.loc[key], b.loc[key]
        if resolved(ra["effect_pct"], ra["effect_unc_pct"]) and resolved(rb["effect_pct"], rb["effect_unc_pct"]):
            both += 1
            flips += (ra["effect_pct"] > 0) != (rb["effect_pct"] > 0)
    return both, flips


def series_html(effects: pd.DataFrame, paper: str, labels: Mapping[str, str]) -> str:
    """The section "The coating on the pair as made": for each further series, its coating effects beside
    the paper series' (``paper``: the paper's reference case)."""
    from .html import _e, label_html

    parts = ['<h2 id="pair-as-made">The coating on the pair as made</h2>',
             "<p>The paper's question again, on the same pair as it is made: tip roundings, tip relief and every "
             "tooth pair's own contact and separation (the per-pair mesh force, docs/model.md §7), with no assumed "
             "sine transmission error: the excitation comes from the geometry. Each effect is the change against "
             "the same series' uncoated case at the paper's operating point, with the built-in stiffness; its "
             "resolution is the two runs' integrator uncertainties summed. A sign counts as changed only where "
             f"both effects exceed {RESOLUTION_FACTOR:g}× their resolution.</p>"]
    for further in [s for s in dict.fromkeys(effects["series"]) if s != paper]:
        both, flips = sign_changes(effects, paper, further)
        a = effects[effects["series"] == paper].set_index(["column", "E_c_GPa"])
        body = []
        for r in effects[effects["series"] == further].itertuples(index=False):
            key = (r.column, r.E_c_GPa)
            p = a.loc[key] if key in a.index else None
            paper_text = effect_text(p["effect_pct"], p["effect_unc_pct"]) if p is not None else "—"
            body.append(f"<tr><td>{_e(r.quantity)}</td><td class=\"num\">{r.E_c_GPa:g}</td>"
                        f"<td class=\"num\">{_e(paper_text)}</td>"
                        f"<td class=\"num\">{_e(effect_text(r.effect_pct, r.effect_unc_pct))}</td></tr>")
        head = "".join(f"<th>{h}</th>" for h in (
            "Quantity", "E<sub>c</sub> (GPa)", f"Paper's pair (against {label_html(labels.get(paper, paper))})",
            f"Pair as made (against {label_html(labels.get(further, further))})"))
        parts += [f"<h3>Series <code>{_e(further)}</code></h3>",
                  f"<p>Of {both} effects on the response resolved in both series, {flips} change sign on the pair "
                  "as made. (Its mesh-stiffness rows are those of the built-in table, which is the sharp pair's: the "
                  "per-pair model adds the modifications as separations, so they equal the paper pair's.)</p>",
                  f'<div class="scroll"><table><thead><tr>{head}</tr></thead><tbody>', *body,
                  "</tbody></table></div>"]
    return "\n".join(parts)
