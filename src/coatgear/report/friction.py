"""The report's answer to "which matters more at the paper's operating point: the coating's modulus or its
friction?", from a sweep over the friction level (docs/friction.md, *Modulus or friction*): the constant μ
(:func:`friction_answer`), or a lubricated model's coating factor (:func:`coating_friction_answer`).

Two changes of each quantity (x_p and δ peak-to-peak, dynamic factor, mean friction power), in % of the
reference value, the uncoated pair at the paper's μ:

(a) the coating's modulus: uncoated → the sweep's coated case, both at the reference μ;
(b) the coating's friction: the reference μ → a DLC-like lower μ, each case.

Resolution of a sweep point's value: the sweep runs the case's physics again with its own span, transient and
output grid, so at the reference μ its value is compared with the case's (from the converged orbit, with the
case's ``_unc``): u = |sweep − case| + u_case, the same u taken for every point of that case (the point's own
``_unc``, the sampling resolution of the friction power, added where there is one). A change's resolution is
100 (u_a + u_b)/|reference|. One change is larger than another only if their magnitudes differ by more than the
sum of their resolutions.
"""

from __future__ import annotations

import math
from typing import Mapping

import numpy as np
import pandas as pd

from ..friction_levels import DLC_COATING_FACTOR, DLC_FRICTION_COEFFICIENT, DLC_SOURCE

#: (column, quantity, unit, factor to the shown unit).
QUANTITIES = (("x_p_m_p2p", "x_p peak-to-peak", "µm", 1e6), ("delta_m_p2p", "δ peak-to-peak", "µm", 1e6),
              ("dynamic_factor", "dynamic factor W_max/W_0", "", 1.0),
              ("friction_power_W", "mean friction power P_f", "W", 1.0))
MATCH_TOL = 1e-9  # a grid value is "the" μ within this


def _point(points: pd.DataFrame, case: str, mu: float) -> pd.Series | None:
    rows = points[(points["case"].astype(str) == case) & (np.abs(points["value"].to_numpy(dtype=float) - mu)
                                                          <= MATCH_TOL)]
    return rows.iloc[0] if len(rows) else None


def _resolution(points: pd.DataFrame, summary: pd.DataFrame, case: str, mu_case: float, col: str) -> float:
    """u of a sweep value of ``case`` (module docstring); NaN if the case is not at a swept μ or not in the summary."""
    at = _point(points, case, mu_case)
    row = summary[summary["case"] == case]
    if at is None or row.empty:
        return math.nan
    case_value, case_unc = float(row[col].iloc[0]), float(row.get(f"{col}_unc", pd.Series([0.0])).iloc[0])
    own = float(at[f"{col}_unc"]) if f"{col}_unc" in at.index else 0.0
    return abs(float(at[col]) - case_value) + (case_unc if math.isfinite(case_unc) else 0.0) + own


def _larger(a: float, ua: float, b: float, ub: float) -> str:
    """Which of change (a), the modulus, and (b), the friction, is larger: by more than their summed resolutions."""
    if not (math.isfinite(ua) and math.isfinite(ub)) or abs(abs(a) - abs(b)) <= ua + ub:
        return "neither (within their resolutions)"
    return "modulus" if abs(a) > abs(b) else "friction"


def _change(col: str, a, b, ua: float, ub: float, over: float) -> tuple[float, float]:
    """(change of ``col`` from point a to point b, its resolution), both in % of ``over``."""
    return 100.0 * (float(b[col]) - float(a[col])) / abs(over), 100.0 * (ua + ub) / abs(over)


def _answer_row(col, name, unit, factor, base, u_ref, modulus, friction, **more) -> dict:
    """One quantity's row of an answer: its reference value, change (a) and (b) with their resolutions, which of the
    two is larger, and ``more`` (the third change)."""
    (a, ua), (b, ub) = modulus, friction
    return {"column": col, "quantity": name, "unit": unit, "reference_value": base * factor,
            "reference_value_unc": u_ref * factor, "modulus_change_pct": a, "modulus_change_pct_unc": ua,
            "friction_change_pct": b, "friction_change_pct_unc": ub, **more, "larger": _larger(a, ua, b, ub)}


def _answer_table(answer: pd.DataFrame, head: str, changes) -> tuple[str, str]:
    """(the table's HTML, the sentence on which changes the vibration more) of an answer; ``changes``: its change
    columns in the order of ``head``, each with its ``_unc``."""
    from html import escape

    from ..numbers import format_percent, format_uncertain

    rows = []
    for _, r in answer.iterrows():
        unit = f" {escape(r['unit'])}" if r["unit"] else ""
        cells = "".join(f"<td>{escape(format_percent(r[c], r[f'{c}_unc']))}</td>" for c in changes)
        rows.append(f"<tr><td>{escape(r['quantity'])}</td><td>"
                    f"{escape(format_uncertain(r['reference_value'], r['reference_value_unc']))}{unit}</td>"
                    f"{cells}<td>{escape(r['larger'])}</td></tr>")
    verdict = answer[answer["column"] != "friction_power_W"]["larger"].unique()
    if len(verdict) == 1 and verdict[0] in ("modulus", "friction"):
        words = {"modulus": "the coating's modulus", "friction": "the coating's friction"}[verdict[0]]
        text = f"For every vibration quantity of the table, {words} changes it more."
    else:
        text = "The vibration quantities do not agree on which changes them more; see the last column."
    return f"<table>{head}{''.join(rows)}</table>", text


def friction_answer(points: pd.DataFrame, summary: pd.DataFrame, reference: str, coated: str,
                    case_mu: Mapping[str, float], mu_low: float = DLC_FRICTION_COEFFICIENT) -> pd.DataFrame:
    """One row per quantity: the reference value, change (a) and changes (b) of both cases with their
    resolutions (all in %), and which of (a) and (b, uncoated) is larger ('modulus', 'friction' or 'neither'
    when they do not differ by more than their resolutions). ``case_mu``: each case's configured μ; the
    reference μ is the reference case's."""
    mu_ref = float(case_mu[reference])
    out = []
    for col, name, unit, factor in QUANTITIES:
        ref_pt, coat_pt = _point(points, reference, mu_ref), _point(points, coated, mu_ref)
        ref_low, coat_low = _point(points, reference, mu_low), _point(points, coated, mu_low)
        if ref_pt is None or coat_pt is None or ref_low is None or coat_low is None:
            raise ValueError(f"the friction sweep has no point at μ = {mu_ref:g} or {mu_low:g} for {reference!r} "
                             f"and {coated!r}: add both to its values")
        u_ref = _resolution(points, summary, reference, mu_ref, col)
        u_coat = _resolution(points, summary, coated, float(case_mu.get(coated, mu_ref)), col)
        base = float(ref_pt[col])
        a, ua = _change(col, ref_pt, coat_pt, u_ref, u_coat, base)
        b, ub = _change(col, ref_pt, ref_low, u_ref, u_ref, base)
        bc, ubc = _change(col, coat_pt, coat_low, u_coat, u_coat, float(coat_pt[col]))
        out.append(_answer_row(col, name, unit, factor, base, u_ref, (a, ua), (b, ub),
                               friction_change_coated_pct=bc, friction_change_coated_pct_unc=ubc))
    return pd.DataFrame(out)


def friction_html(name: str, answer: pd.DataFrame, labels: Mapping[str, str], reference: str, coated: str,
                  mu_ref: float, mu_low: float = DLC_FRICTION_COEFFICIENT, figures=()) -> str:
    """The report's section "Modulus or friction" (every text escaped); ``figures``: (title, PNG bytes)."""
    from html import escape

    from .html import _figure_html

    ref_l, coat_l = escape(str(labels.get(reference, reference))), escape(str(labels.get(coated, coated)))
    head = ("<tr><th>quantity</th><th>uncoated at μ = {r:g}</th><th>(a) modulus: {ref} → {coat} at μ = {r:g}</th>"
            "<th>(b) friction: μ = {r:g} → {lo:g}, {ref}</th><th>(b) friction: μ = {r:g} → {lo:g}, {coat}</th>"
            "<th>larger: (a) or (b)</th></tr>").format(r=mu_ref, lo=mu_low, ref=ref_l, coat=coat_l)
    table, summary_text = _answer_table(answer, head, ("modulus_change_pct", "friction_change_pct",
                                                      "friction_change_coated_pct"))
    figs = "\n".join(_figure_html(t, data) for t, data in figures)
    return "\n".join([
        '<h2 id="friction">Modulus or friction</h2>',
        f"<p>From the sweep <code>{escape(name)}</code> over the friction level μ at the paper's operating point. "
        f"(a) is the change from the uncoated pair to {coat_l}, both at the paper's μ = {mu_ref:g}; (b) the change "
        f"from μ = {mu_ref:g} to a DLC-like μ = {mu_low:g} ({escape(DLC_SOURCE)}), each case at its modulus. "
        "Changes in % of the value at μ = {r:g} of the same case ((a): of the uncoated pair), ± their numerical "
        "resolution: the sweep's value against the case's own computation at the paper's μ (converged orbit), "
        "and for the friction power also its sampling resolution. {s}</p>".format(r=mu_ref, s=escape(summary_text)),
        table,
        figs,
    ])


def friction_unanswered_html(name: str, why: str, figures=()) -> str:
    """The section when the sweep cannot answer (its grid lacks a compared μ): why, and its figure."""
    from html import escape

    from .html import _figure_html

    return "\n".join(['<h2 id="friction">Modulus or friction</h2>',
                      f"<p>The sweep <code>{escape(name)}</code> cannot answer: {escape(why)}.</p>",
                      *[_figure_html(t, data) for t, data in figures]])


def settle_resolution(poincare: pd.DataFrame, case: str, value: float, p2p: float) -> float:
    """Relative resolution of a brute-force sweep point that no case computes: how far its steady part is from
    settled, the spread of its Poincaré samples of δ over its analysed periods over its δ peak-to-peak
    (0 on a settled period-1 orbit, of order 1 on a period-n or chaotic one). NaN without samples."""
    rows = poincare[(poincare["case"].astype(str) == case)
                    & (np.abs(poincare["value"].to_numpy(dtype=float) - value) <= MATCH_TOL)]
    delta = rows["delta_m"].to_numpy(dtype=float)
    if delta.size == 0 or not p2p > 0.0:
        return math.nan
    return float(delta.max() - delta.min()) / p2p


def coating_friction_answer(points: pd.DataFrame, poincare: pd.DataFrame, reference: str, coated: str, rtol: float,
                            factor_low: float = DLC_COATING_FACTOR) -> pd.DataFrame:
    """One row per quantity, from a sweep of a lubricated model's coating factor (a factor of 1 is the coated
    flank with steel's friction): (a) the modulus, ``reference`` → ``coated`` at factor 1; (b) the coating's
    friction, ``coated`` at factor 1 → ``factor_low``; (a+b) the coating as bought, ``reference`` →
    ``coated`` at ``factor_low``; all in % of the reference's value, with their resolutions, and which of
    (a) and (b) is larger. The factor does not apply to the uncoated reference (one physics at every factor).

    A point's resolution is relative: the sweep's integration tolerance ``rtol`` plus
    :func:`settle_resolution`, times the value, plus the point's own ``_unc`` (the friction power's sampling).
    A change's resolution is the sum of its two points'.
    """
    out = []
    for col, name, unit, factor in QUANTITIES:
        ref, c1, c_low = _point(points, reference, 1.0), _point(points, coated, 1.0), _point(points, coated, factor_low)
        if ref is None or c1 is None or c_low is None:
            raise ValueError(f"the coating-factor sweep has no point at factor 1 or {factor_low:g} for {reference!r} "
                             f"and {coated!r}: add both to its values")

        def u(case, pt):
            rel = rtol + settle_resolution(poincare, case, float(pt["value"]), float(pt["delta_m_p2p"]))
            own = float(pt[f"{col}_unc"]) if f"{col}_unc" in pt.index else 0.0
            return rel * abs(float(pt[col])) + own

        base = float(ref[col])
        u_ref, u_c1, u_low = u(reference, ref), u(coated, c1), u(coated, c_low)
        a, ua = _change(col, ref, c1, u_ref, u_c1, base)
        b, ub = _change(col, c1, c_low, u_c1, u_low, base)
        ab, uab = _change(col, ref, c_low, u_ref, u_low, base)
        out.append(_answer_row(col, name, unit, factor, base, u_ref, (a, ua), (b, ub),
                               coating_change_pct=ab, coating_change_pct_unc=uab))
    return pd.DataFrame(out)


def coating_friction_html(name: str, answer: pd.DataFrame, labels: Mapping[str, str], reference: str, coated: str,
                          model: str, factor_low: float = DLC_COATING_FACTOR, figures=()) -> str:
    """The section "Modulus or friction" of a coating-factor sweep (every text escaped); see
    :func:`coating_friction_answer`."""
    from html import escape

    from .html import _figure_html

    ref_l, coat_l = escape(str(labels.get(reference, reference))), escape(str(labels.get(coated, coated)))
    head = (f"<tr><th>quantity</th><th>{ref_l}</th><th>(a) modulus: {ref_l} → {coat_l}, factor 1</th>"
            f"<th>(b) coating friction: factor 1 → {factor_low:g}, {coat_l}</th>"
            f"<th>(a+b) coated as bought: {ref_l} → {coat_l}, factor {factor_low:g}</th>"
            "<th>larger: (a) or (b)</th></tr>")
    table, summary_text = _answer_table(answer, head, ("modulus_change_pct", "friction_change_pct",
                                                      "coating_change_pct"))
    figs = "\n".join(_figure_html(t, data) for t, data in figures)
    return "\n".join([
        f'<h2 id="friction-{escape(name)}">Modulus or friction, lubricated ({escape(model)})</h2>',
        f"<p>From the sweep <code>{escape(name)}</code> over the coating friction factor of the friction model "
        f"{escape(model)} (μ of the coated pair over μ of steel under the same oil; the uncoated pair has no "
        f"factor). A DLC-like factor is {factor_low:g} ({escape(DLC_SOURCE)}). Changes in % of the value of "
        f"{ref_l}, ± their numerical resolution: the integration tolerance plus how far each point is from "
        f"settled (the spread of its Poincaré samples of δ), and for the friction power its sampling resolution. "
        f"{escape(summary_text)}</p>",
        table,
        figs,
    ])
