"""The coating's effect on the response under the two stiffness models, built-in and FE.

The FE validation runs the coating series again on FE stiffness (its FE twins,
stages/fe_twins.py). :func:`model_effects` sets the coating's effect under each model side by
side: for each coated modulus and quantity, the change against the same model's uncoated case
in %, with its numerical resolution, and whether the two models agree within a quarter of the FE
effect (the criterion of docs/fe.md §6). A difference is judged only where it is resolved: the
verdict is never finer than the two runs' summed uncertainties allow.
"""

from __future__ import annotations

import math
from typing import Sequence

import pandas as pd

from ..numbers import format_uncertain
from .claims import RESOLUTION_FACTOR

#: (summary column, what it is) in the order shown.
QUANTITIES = (
    ("dynamic_factor", "dynamic factor W_max/W_0"),
    ("W_N_p2p", "mesh-force peak-to-peak"),
    ("delta_m_p2p", "δ peak-to-peak"),
    ("y_p_m_p2p", "y_p peak-to-peak"),
    ("x_p_m_p2p", "x_p peak-to-peak"),
    ("k_mesh_mean_N_per_m", "mean mesh stiffness"),
    ("k_mesh_p2p_N_per_m", "mesh stiffness peak-to-peak"),
)
AGREEMENT = 0.25  # the models agree when their effects differ by at most a quarter of the FE effect
AGREE, DIFFER, UNRESOLVED, NO_EFFECT = ("agree", "differ", "not resolved", "FE effect not resolved")
EFFECT_COLUMNS = ("quantity", "column", "E_c_GPa", "builtin_effect_pct", "builtin_effect_unc_pct",
                  "fe_effect_pct", "fe_effect_unc_pct", "difference_over_fe_effect", "agreement")


def _row(summary: pd.DataFrame, case: str) -> pd.Series:
    return summary[summary["case"] == case].iloc[0]


def effect(summary: pd.DataFrame, case: str, reference: str, column: str) -> tuple[float, float]:
    """(change in %, its uncertainty in %) of ``column`` of ``case`` against ``reference``.

    With the values on the refined FE table (``<column>_refined``, stages/fe_twins.py) the FE mesh's
    part of the uncertainty is the effect's own change under refinement, |E_h − E_h/2|: both cases are
    meshed alike, so most of each one's mesh error cancels in their difference (the coating's effect on
    the mean stiffness moves by 0.04 points under refinement where each mean moves by 0.3 %, docs/fe.md
    §4). The rest of each case's ``_unc`` (the integrator's) is added. Without them, the two cases'
    uncertainties are summed."""
    row, ref = _row(summary, case), _row(summary, reference)
    base = float(ref[column])
    effect = 100.0 * (float(row[column]) - base) / abs(base)
    unc = [float(r.get(f"{column}_unc", math.nan)) for r in (row, ref)]
    fine = f"{column}_refined"
    if fine not in summary.columns:
        return effect, 100.0 * sum(unc) / abs(base)
    f_row, f_ref = float(row[fine]), float(ref[fine])
    mesh = abs(100.0 * (f_row - f_ref) / abs(f_ref) - effect)
    rest = sum(max(u - abs(float(r[column]) - float(r[fine])), 0.0) for u, r in zip(unc, (row, ref)))
    return effect, mesh + 100.0 * rest / abs(base)


def agreement(builtin_pct: float, builtin_unc: float, fe_pct: float, fe_unc: float) -> str:
    """'agree' if the effects differ by at most AGREEMENT × |FE effect| beyond their resolution, 'differ'
    if by more than that beyond it, else 'not resolved'; 'FE effect not resolved' when the FE effect
    itself is within its resolution (a quarter of it is then no criterion)."""
    res_fe = RESOLUTION_FACTOR * fe_unc
    if not math.isfinite(res_fe) or abs(fe_pct) <= res_fe:
        return NO_EFFECT
    diff, tol = abs(fe_pct - builtin_pct), AGREEMENT * abs(fe_pct)
    res = RESOLUTION_FACTOR * (builtin_unc + fe_unc)
    if not math.isfinite(res):
        return UNRESOLVED
    if diff + res <= tol:
        return AGREE
    if diff - res > tol:
        return DIFFER
    return UNRESOLVED


def model_effects(builtin: pd.DataFrame, builtin_series: Sequence[str], builtin_reference: str,
                  fe: pd.DataFrame, fe_series: Sequence[str], fe_reference: str) -> pd.DataFrame:
    """One row per quantity and coated modulus (columns :data:`EFFECT_COLUMNS`). ``builtin`` and
    ``fe`` are summary tables; each series lists its cases, which are matched by E_c."""
    fe_by_modulus = {float(_row(fe, c)["E_c_GPa"]): c for c in fe_series}
    e_ref = float(_row(builtin, builtin_reference)["E_c_GPa"])
    rows = []
    for column, what in QUANTITIES:
        if column not in builtin.columns or column not in fe.columns:
            continue
        for case in builtin_series:
            e = float(_row(builtin, case)["E_c_GPa"])
            if e == e_ref or e not in fe_by_modulus:
                continue
            b, ub = effect(builtin, case, builtin_reference, column)
            f, uf = effect(fe, fe_by_modulus[e], fe_reference, column)
            rows.append({"quantity": what, "column": column, "E_c_GPa": e, "builtin_effect_pct": b,
                         "builtin_effect_unc_pct": ub, "fe_effect_pct": f, "fe_effect_unc_pct": uf,
                         "difference_over_fe_effect": (b - f) / abs(f) if f else math.nan,
                         "agreement": agreement(b, ub, f, uf)})
    return pd.DataFrame(rows, columns=list(EFFECT_COLUMNS))


def effect_text(pct: float, unc: float) -> str:
    """A signed effect in % with its uncertainty, under the one digits rule."""
    text = format_uncertain(pct, unc if math.isfinite(unc) and unc > 0 else None)
    return f"{'+' if pct > 0 else ''}{text} %"


def _comparison_cells(r) -> str:
    """The cells of one compared effect: E_c, the two effects, their relative difference, the verdict."""
    from .html import _e

    ratio = "—" if not math.isfinite(r.difference_over_fe_effect) else f"{r.difference_over_fe_effect:+.2f}"
    return (f"<td class=\"num\">{r.E_c_GPa:g}</td>"
            f"<td class=\"num\">{_e(effect_text(r.builtin_effect_pct, r.builtin_effect_unc_pct))}</td>"
            f"<td class=\"num\">{_e(effect_text(r.fe_effect_pct, r.fe_effect_unc_pct))}</td>"
            f"<td class=\"num\">{_e(ratio)}</td><td>{_e(r.agreement)}</td>")


def model_effects_html(effects: pd.DataFrame, series: str | None = None) -> str:
    """The table of :func:`model_effects` with its reading, for the report's FE section: of the paper's
    coating series, or of the further series whose reference case is ``series`` (the pair as made)."""
    from .html import _e

    body = [f"<tr><td>{_e(r.quantity)}</td>{_comparison_cells(r)}</tr>" for r in effects.itertuples(index=False)]
    counts = effects["agreement"].value_counts()
    summary = ", ".join(f"{n} {v}" for v, n in counts.sort_index().items())
    head = "".join(f"<th>{h}</th>" for h in ("Quantity", "E<sub>c</sub> (GPa)", "Effect, built-in stiffness",
                                               "Effect, FE stiffness", "(built-in − FE) / |FE|", "Models"))
    if series is not None:
        return "\n".join([
            f'<h3 id="model-dependence-{_e(series)}">The coating\'s effect on the pair as made (series '
            f'<code>{_e(series)}</code>) under both stiffness models</h3>',
            "<p>The series' cases again with the FE stiffness table of the flanks as made (tip roundings and "
            "relief meshed; each pair's own stiffness, docs/fe.md §1), all else equal, in the per-pair mesh "
            "model, at the paper's operating point. Resolution and criterion as above: the models agree when "
            f"their effects differ by at most {AGREEMENT:g} of the FE effect, beyond {RESOLUTION_FACTOR:g}× the "
            f"summed resolutions. Here: {_e(summary)}. The stiffness rows set the built-in table (the sharp "
            "pair's: the per-pair model adds the separations) beside the FE table of the flanks as made, whose "
            "k_mesh holds the relief; their peak-to-peak values are different quantities.</p>",
            f'<div class="scroll"><table><thead><tr>{head}</tr></thead><tbody>', *body, "</tbody></table></div>",
        ])
    return "\n".join([
        '<h3 id="model-dependence">The coating\'s effect on the vibration under both stiffness models</h3>',
        "<p>The paper's three cases again with the FE stiffness table (same pair, coating, load and dynamics), "
        "each effect the change against the same model's uncoated case at the paper's operating point. The FE "
        "effects' resolution includes the FE mesh: the effect's own change when the dynamics is rerun on the "
        "2× refined FE tables, plus the integrator's uncertainty. The models agree when their effects "
        f"differ by at most {AGREEMENT:g} of the FE effect, beyond {RESOLUTION_FACTOR:g}× the summed "
        "resolutions; the claims above are judged under both models and read "
        "<span class=\"verdict model-dependent\">model-dependent</span> where their verdicts differ. "
        f"Here: {_e(summary)}. An FE effect is not resolved when it moves by more than a third of itself "
        "under the 2× refinement; on a sharp-tipped pair the singular contact at the tip corner does that "
        "(docs/fe.md §4 and §5.4).</p>",
        f'<div class="scroll"><table><thead><tr>{head}</tr></thead><tbody>', *body, "</tbody></table></div>",
    ])


def speed_effects_html(effects: pd.DataFrame, series: str, fold_free_Hz: Sequence[float]) -> str:
    """The comparison across speed of a further series (stages/series_speeds.py): counts per quantity and
    modulus, then every row."""
    from .html import _e

    lines = []
    for (what, e), g in effects.groupby(["quantity", "E_c_GPa"], sort=False):
        counts = g["agreement"].value_counts().sort_index()
        lines.append(f"<li>{_e(what)}, {e:g} GPa: " + _e(", ".join(f"{n} {v}" for v, n in counts.items())) + "</li>")
    body = [f"<tr><td class=\"num\">{r.mesh_frequency_Hz:g}</td><td>{_e(r.quantity)}</td>{_comparison_cells(r)}</tr>"
            for r in effects.itertuples(index=False)]
    head = "".join(f"<th>{h}</th>" for h in ("Mesh frequency (Hz)", "Quantity", "E<sub>c</sub> (GPa)",
                                               "Effect, built-in", "Effect, FE", "(built-in − FE) / |FE|", "Models"))
    speeds = sorted(set(effects["mesh_frequency_Hz"]))
    return "\n".join([
        f'<h3 id="model-dependence-speed-{_e(series)}">… and across speed</h3>',
        f"<p>Every case of series <code>{_e(series)}</code> swept up and down the speed sweep's mesh frequencies "
        "on the built-in, the FE and the 2× refined FE table, each point from the previous one's final state. "
        f"{len(fold_free_Hz)} speeds are away from the folds (one period-1 branch there and at both neighbours, "
        "for every case and table); the effects are compared at "
        f"{len(speeds)} of them, evenly spread: {_e(', '.join(f'{f:g}' for f in speeds))} Hz. A point's "
        "resolution is rtol plus its distance from settled; the FE effect adds its change under refinement. "
        f"Criterion as above ({AGREEMENT:g} of the FE effect beyond {RESOLUTION_FACTOR:g}× the summed "
        "resolutions).</p>",
        "<ul>", *lines, "</ul>",
        f'<div class="scroll"><table><thead><tr>{head}</tr></thead><tbody>', *body, "</tbody></table></div>",
    ])
