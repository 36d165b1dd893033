"""The paper's claims beside the computed values, each with its numerical resolution and a verdict.

:func:`paper_claims` turns the per-case summaries into one row per claim of Xiao et al.
(Coatings 2020, §3–5): the computed value with its numerical uncertainty, the resolution
the verdict rests on, the verdict — 'reproduced', 'partly', 'not reproduced', 'not resolved'
(the computed difference is within the numerical resolution) or 'not applicable' (the
configured cases cannot speak to it) — the cases it used, and a sentence explaining it.

Inputs of :func:`paper_claims`
------------------------------
``summary`` — one row per case: the columns of the analysis 'metrics' product plus
``case`` (str) and ``E_c_GPa`` (coating modulus; the uncoated case has E_c = E_s). A
metric ``m`` may come with ``m_unc``, its absolute numerical uncertainty (same unit;
:func:`coatgear.analysis.uncertainty.metric_uncertainty`). The claims read, per case::

    x_p_m_mean, x_p_m_min, x_p_m_max, x_p_m_p2p, y_p_m_mean, y_p_m_p2p,
    delta_m_mean, delta_m_min, delta_m_max, f_delta_m_mean, f_delta_m_min, f_delta_m_max,
    W_N_mean, W_N_p2p, nominal_force_N (optional),
    x_p_periodicity, y_p_periodicity, delta_periodicity,
    x_p_m_peak{1,2,3}_order, x_p_m_peak{1,2,3}_amp, delta_m_peak{1,2,3}_order, delta_m_peak{1,2,3}_amp

(all SI: m, N; see :data:`METRIC_COLUMNS`, the one place these names live).

``stiffness_summary`` — one row per case: ``case``, ``E_c_GPa``, ``k_mean_N_per_m`` (mean
mesh stiffness over a mesh period), optionally ``k_min_N_per_m``, ``k_max_N_per_m``,
``k_p2p_N_per_m``, each optionally with ``_unc``.

Both hold the cases a trend is judged on: the coating series (cases that differ from
the reference only in E_c, one per modulus; :meth:`coatgear.config.plan.WorkflowPlan.coating_series`).
A claim whose inputs are absent, or with fewer than two moduli, is 'not applicable' with
the reason. A NaN where a number is needed is an error (:class:`ClaimInputError`), never a
verdict.

Under both stiffness models
---------------------------
Where the FE validation has run the coating series again on FE stiffness (its *FE twins*),
:func:`merge_model_verdicts` sets each claim's verdict under the built-in model beside its
verdict under FE: a claim whose verdicts differ reads 'model-dependent', with both values and
both resolutions; one whose verdicts agree keeps it and says so with the FE value.

Resolution
----------
A trend step counts only if it exceeds :data:`RESOLUTION_FACTOR` times the sum of the two
cases' uncertainties. A trend is 'reproduced' only if every step counts and goes the
claimed way; 'not resolved' if a step does not count and none counts against it.
"""

from __future__ import annotations

import math
from typing import Callable, Mapping

import numpy as np
import pandas as pd

from ..numbers import (format_percent, format_row, format_significant, format_uncertain, format_uncertainty,
                       unit_text)


VERDICTS = ("reproduced", "partly", "not reproduced", "not resolved", "not applicable", "model-dependent")
MODEL_DEPENDENT = "model-dependent"  # judged under both stiffness models with different verdicts
CLAIM_COLUMNS = ("claim", "paper_value", "computed_value", "resolution", "verdict", "explanation", "cases")
RESOLUTION_FACTOR = 3.0  # a difference counts only above 3x the combined numerical uncertainty

#: Logical quantity -> column of the summary table (analysis 'metrics' product names).
METRIC_COLUMNS = {
    "x_p_mean": "x_p_m_mean", "x_p_min": "x_p_m_min", "x_p_max": "x_p_m_max", "x_p_p2p": "x_p_m_p2p",
    "y_p_mean": "y_p_m_mean", "y_p_p2p": "y_p_m_p2p",
    "delta_mean": "delta_m_mean", "delta_min": "delta_m_min", "delta_max": "delta_m_max",
    "f_delta_mean": "f_delta_m_mean", "f_delta_min": "f_delta_m_min", "f_delta_max": "f_delta_m_max",
    "W_mean": "W_N_mean", "W_p2p": "W_N_p2p", "W_nominal": "nominal_force_N",
    "x_p_label": "x_p_periodicity", "y_p_label": "y_p_periodicity", "delta_label": "delta_periodicity",
    **{f"{b}_peak{j}_{q}": f"{b}_m_peak{j}_{q}" for b in ("x_p", "delta") for j in (1, 2, 3) for q in ("order", "amp")},
}

# The paper's numbers (Xiao et al. 2020, §3–4) and the tolerances of the verdicts.
PAPER_Y_P_MEAN_UM = 4.8
PAPER_DTE_RANGE_UM = (4.5, 9.0)
PAPER_W_MEAN_N = 1750.0
Y_P_TOL_UM = 1.0  # |ȳ_p − 4.8 µm| for 'reproduced'
DTE_TOL_UM = 1.5  # each end of the DTE range
W_RTOL_REPRODUCED = 0.03
W_RTOL_PARTLY = 0.10
SYMMETRY_TOL = 0.10  # |mean| / (p2p / 2) for 'symmetric about 0'
PROPORTIONAL_ELASTICITY = 0.5  # d ln k / d ln E_c at or above this counts as 'proportional'
EVEN_INCREMENT_RATIO = 2.0  # max/min increment per doubling of E_c for 'about the same'


class NotApplicable(Exception):
    """A claim cannot be judged from the inputs (the message says why)."""


class ClaimInputError(ValueError):
    """A number a claim needs is NaN: a broken upstream result, not a verdict."""


# --------------------------------------------------------------------------- input tables
def summary_table(metrics_by_case: Mapping[str, pd.DataFrame], E_c_GPa: Mapping[str, float]) -> pd.DataFrame:
    """The ``summary`` input of :func:`paper_claims`: one metrics row per case plus case, E_c_GPa."""
    rows = []
    for case, m in metrics_by_case.items():
        row = m.iloc[[0]].copy()
        row.insert(0, "E_c_GPa", float(E_c_GPa[case]))
        row.insert(0, "case", case)
        rows.append(row)
    return pd.concat(rows, ignore_index=True)


def stiffness_summary(tables: Mapping[str, pd.DataFrame], E_c_GPa: Mapping[str, float]) -> pd.DataFrame:
    """The ``stiffness_summary`` input: mean, min, max, peak-to-peak of k_mesh per case (N/m)."""
    rows = []
    for case, t in tables.items():
        k = t["k_mesh_N_per_m"].to_numpy(dtype=float)
        rows.append({"case": case, "E_c_GPa": float(E_c_GPa[case]), "k_mean_N_per_m": float(k.mean()),
                     "k_min_N_per_m": float(k.min()), "k_max_N_per_m": float(k.max()),
                     "k_p2p_N_per_m": float(np.ptp(k))})
    return pd.DataFrame(rows)


# --------------------------------------------------------------------------- small helpers
def _value(row: pd.Series | Mapping, key: str) -> float:
    """A number of the summary row by logical key (METRIC_COLUMNS); NotApplicable if absent."""
    col = METRIC_COLUMNS.get(key, key)
    if col not in row or row[col] is None:
        raise NotApplicable(f"the summary has no value for '{col}'")
    value = float(row[col])
    if not math.isfinite(value):
        raise ClaimInputError(f"case {row.get('case', '?')!r}: '{col}' is {value}")
    return value


def _uncertainty(row, key: str) -> float:
    """The numerical uncertainty of a metric (``<column>_unc``); NaN if the summary has none."""
    col = f"{METRIC_COLUMNS.get(key, key)}_unc"
    return float(row[col]) if col in row and row[col] is not None else math.nan


def _label(row, key: str) -> str:
    col = METRIC_COLUMNS[key]
    if col not in row or not isinstance(row[col], str):
        raise NotApplicable(f"the summary has no periodicity label '{col}'")
    return row[col]


def _by_modulus(df: pd.DataFrame, column: str, what: str) -> pd.DataFrame:
    """Rows sorted by E_c; NotApplicable below two moduli, ClaimInputError on a NaN value."""
    col = METRIC_COLUMNS.get(column, column)
    for c in ("E_c_GPa", col):
        if c not in df.columns:
            raise NotApplicable(f"the {what} has no column '{c}'")
    bad = df[~np.isfinite(df[col].astype(float))]
    if len(bad):
        raise ClaimInputError(f"case {bad['case'].iloc[0]!r}: '{col}' is {bad[col].iloc[0]}")
    d = df.sort_values("E_c_GPa", kind="mergesort")
    if d["E_c_GPa"].nunique() < 2 or len(d) != d["E_c_GPa"].nunique():
        raise NotApplicable(f"the coating series has {d['E_c_GPa'].nunique()} distinct moduli; a trend needs two "
                            f"or more cases differing only in E_c")
    return d


def _uncertainties(d: pd.DataFrame, col: str) -> np.ndarray:
    unc = f"{col}_unc"
    return d[unc].to_numpy(dtype=float) if unc in d.columns else np.full(len(d), np.nan)


def _trend(values: np.ndarray, uncertainties: np.ndarray, sign: int) -> str:
    """'monotone' if every step counts and goes the way of ``sign``; 'unresolved' if a step does
    not count and none counts against; 'overall' if a step counts against but first→last counts
    the right way; else 'opposite'. A step counts above RESOLUTION_FACTOR × (u_i + u_i+1); with
    no uncertainty (NaN) no step counts."""
    steps = np.diff(values)
    res = RESOLUTION_FACTOR * (uncertainties[:-1] + uncertainties[1:])
    counts = np.abs(steps) > res  # False for NaN resolution
    right = steps * sign > 0
    if np.all(counts & right):
        return "monotone"
    if not np.any(counts & ~right):
        return "unresolved"
    whole = (values[-1] - values[0]) * sign
    return "overall" if whole > RESOLUTION_FACTOR * (uncertainties[0] + uncertainties[-1]) else "opposite"


def _resolution_text(d: pd.DataFrame, col: str, scale: float, unit: str) -> str:
    """The steps of a trend, each as its effect in % of the softer case beside the resolution it must exceed."""
    v, u = d[col].to_numpy(dtype=float), _uncertainties(d, col)
    if not np.all(np.isfinite(u)):
        return "no numerical uncertainty estimate: no step can count"
    steps = np.diff(v)
    res = RESOLUTION_FACTOR * (u[:-1] + u[1:])
    parts = []
    for s, r, base in zip(steps, res, v[:-1]):
        pct = f" = {format_percent(100.0 * s / base)} (resolution ±{format_uncertainty(100.0 * r / abs(base))} %)" \
            if base != 0 else f" (resolution ±{format_uncertainty(r * scale)})"
        parts.append(f"{format_significant(s * scale, signed=True)}{pct}")
    return (f"steps of {unit_text(unit)}: {'; '.join(parts)}; a step counts above {RESOLUTION_FACTOR:g}× the "
            f"summed uncertainties")


def _pm(value: float, uncertainty: float, scale: float) -> str:
    """One value ± its uncertainty under the one digits rule."""
    return format_uncertain(value * scale, uncertainty * scale if math.isfinite(uncertainty) else None)


def _fmt_series(d: pd.DataFrame, col: str, scale: float, unit: str) -> str:
    """The values of a series by E_c, under the one digits rule (coatgear.numbers)."""
    uncs = _uncertainties(d, col) * scale
    vals = ", ".join(format_row(d[col].astype(float).to_numpy() * scale, uncs))
    mods = ", ".join(f"{e:g}" for e in d["E_c_GPa"].astype(float))
    return f"{vals} {unit_text(unit)} at E_c = {mods} GPa".replace("  ", " ")


def _result(computed: str, verdict: str, explanation: str, resolution: str = "") -> dict:
    """What a judge returns: the computed value, its resolution, the verdict and the sentence explaining it."""
    if verdict not in VERDICTS:
        raise ValueError(f"verdict {verdict!r} is not one of {VERDICTS}")
    return {"computed_value": computed, "resolution": resolution, "verdict": verdict, "explanation": explanation}


def _tolerance_verdict(deviation: float, uncertainty: float, tolerances: tuple, verdicts: tuple) -> str:
    """Verdict of a level claim: the first tolerance the deviation is within; 'not resolved' if the
    numerical uncertainty is not well below that tolerance's margin."""
    for tol, verdict in zip(tolerances, verdicts):
        if deviation <= tol:
            margin = tol - deviation
            return verdict if not math.isfinite(uncertainty) or RESOLUTION_FACTOR * uncertainty < margin else \
                "not resolved"
    return verdicts[-1]


# --------------------------------------------------------------------------- trend claims
def _trend_claim(df: pd.DataFrame, column: str, sign: int, scale: float,
                 unit: str, what: str, why: str) -> dict:
    d = _by_modulus(df, column, what)
    col = METRIC_COLUMNS.get(column, column)
    kind = _trend(d[col].to_numpy(dtype=float), _uncertainties(d, col), sign)
    word = "rises" if sign > 0 else "falls"
    verdict, text = {
        "monotone": ("reproduced", f"It {word} at every step of E_c over the {len(d)} cases, each step well "
                                   f"beyond the numerical resolution."),
        "overall": ("partly", f"It {word} from the softest to the stiffest coating but not at every step."),
        "unresolved": ("not resolved", f"Some step of E_c changes it by less than the numerical resolution, so "
                                       f"whether it {word} there cannot be told from these runs."),
        "opposite": ("not reproduced", f"It does not {word[:-1]} with E_c: the stiffest coating is not "
                                       f"{'above' if sign > 0 else 'below'} the softest beyond the resolution."),
    }[kind]
    return _result(_fmt_series(d, col, scale, unit), verdict, f"{text} {why}".strip(),
                   _resolution_text(d, col, scale, unit))


def claim_stiffness_rises(summary, stiff, ref, opts) -> dict:
    out = _trend_claim(stiff, "k_mean_N_per_m", +1, 1e-6, "N/µm (mean)",
                       "stiffness summary", "Compared on the mean mesh stiffness over a mesh period.")
    if out["verdict"] == "reproduced":
        for col in ("k_min_N_per_m", "k_max_N_per_m"):
            if col not in stiff.columns:
                continue
            d = _by_modulus(stiff, col, "stiffness summary")
            kind = _trend(d[col].to_numpy(float), _uncertainties(d, col), +1)
            if kind != "monotone":
                # an unresolved step is not a step the wrong way (e.g. the FE's singular sharp-corner value)
                what = ("is not resolved at every step (a step is within its numerical uncertainty: "
                        f"{_resolution_text(d, col, 1e-6, 'N/µm')})") if kind == "unresolved" else \
                    "does not rise at every step"
                out.update(verdict="partly", explanation=out["explanation"] + f" But {col} {what}.")
    return out


def claim_increments(summary, stiff, ref, opts) -> dict:
    d = _by_modulus(stiff, "k_mean_N_per_m", "stiffness summary")
    e = d["E_c_GPa"].to_numpy(float)
    k = d["k_mean_N_per_m"].to_numpy(float)
    elasticity = np.log(k[1:] / k[:-1]) / np.log(e[1:] / e[:-1])
    per_doubling = (k[1:] - k[:-1]) / np.log2(e[1:] / e[:-1])
    computed = ("d ln k/d ln E_c = " + ", ".join(f"{x:.3g}" for x in elasticity)
                + "; Δk per doubling of E_c = " + ", ".join(f"{x * 1e-6:.3g}" for x in per_doubling) + " N/µm")
    resolution = _resolution_text(d, "k_mean_N_per_m", 1e-6, "N/µm (mean)")
    kind = _trend(k, _uncertainties(d, "k_mean_N_per_m"), +1)
    if kind == "unresolved":
        return _result(computed, "not resolved", "A step of the mean stiffness is within the numerical "
                       "resolution, so the increments cannot be compared.", resolution)
    if np.any(per_doubling <= 0):
        return _result(computed, "not reproduced",
                      "The mean stiffness does not rise at every step of E_c, so there is no increment to compare.",
                      resolution)
    if np.max(elasticity) >= PROPORTIONAL_ELASTICITY:
        return _result(computed, "not reproduced",
                      f"d ln k/d ln E_c reaches {np.max(elasticity):.3g} (at least {PROPORTIONAL_ELASTICITY:g}) on "
                      "some interval: the stiffness there grows nearly in proportion to E_c.", resolution)
    if per_doubling.size < 2:
        return _result(computed, "reproduced",
                      "The stiffness grows far more slowly than E_c (the substrate carries most of the "
                      "compliance); with two moduli the evenness of the increments cannot be checked.", resolution)
    ratio = float(per_doubling.max() / per_doubling.min())
    if ratio <= EVEN_INCREMENT_RATIO:
        return _result(computed, "reproduced",
                      f"The stiffness grows far more slowly than E_c, and the increments per doubling differ "
                      f"by {100 * (ratio - 1):.2g} % (the larger is {ratio:.4g} times the smaller; at most "
                      f"{EVEN_INCREMENT_RATIO:g} counts as 'about the same').", resolution)
    return _result(computed, "partly",
                  f"The stiffness grows far more slowly than E_c, but the increments per doubling differ by a "
                  f"factor {ratio:.2g} (more than {EVEN_INCREMENT_RATIO:g}), so they are not 'about the same'.",
                  resolution)


# --------------------------------------------------------------------------- reference-case claims
def claim_period_one(summary, stiff, ref, opts) -> dict:
    labels = {b: _label(ref, f"{b}_label") for b in ("x_p", "y_p", "delta")}
    n_one = sum(v == "period-1" for v in labels.values())
    computed = ", ".join(f"{b}: {v}" for b, v in labels.items())
    verdict = "reproduced" if n_one == 3 else ("partly" if n_one else "not reproduced")
    text = {"reproduced": "The Poincaré sections of x_p, y_p and δ at whole mesh periods each repeat after one period.",
            "partly": "Only some of the coordinates repeat after one mesh period at the Poincaré section.",
            "not reproduced": "None of x_p, y_p, δ repeats after one mesh period at the Poincaré section."}[verdict]
    return _result(computed, verdict,
                  text + " Labels come from the periodicity classifier, after the settle check.",
                  "Poincaré points repeat within 1e-3 of the coordinate's peak-to-peak")


def _peaks(ref, base: str) -> tuple[list[float], list[float]]:
    return ([_value(ref, f"{base}_peak{j}_order") for j in (1, 2, 3)],
            [_value(ref, f"{base}_peak{j}_amp") for j in (1, 2, 3)])


def claim_superharmonics(summary, stiff, ref, opts) -> dict:
    orders, amps = _peaks(ref, "x_p")
    integer = all(abs(o - round(o)) < 1e-6 and round(o) >= 1 for o in orders)
    top3 = integer and sorted(int(round(o)) for o in orders) == [1, 2, 3]
    computed = ("largest spectral peaks of x_p at mesh orders " + ", ".join(f"{o:.3g}" for o in orders)
                + " (" + ", ".join(f"{a * 1e6:.3g}" for a in amps) + " µm)")
    try:
        d_orders, d_amps = _peaks(ref, "delta")
        computed += ("; of δ at " + ", ".join(f"{o:.3g}" for o in d_orders)
                     + " (" + ", ".join(f"{a * 1e6:.3g}" for a in d_amps) + " µm)")
    except NotApplicable:
        pass
    if top3:
        verdict, text = "reproduced", "The three largest peaks of x_p are the mesh frequency and its 2nd and 3rd harmonics."
    elif integer:
        verdict, text = "partly", "The largest peaks of x_p are all superharmonics of the mesh frequency, but not orders 1–3."
    else:
        verdict, text = "not reproduced", ("A non-integer mesh order (sub-harmonic or non-harmonic content) is among "
                                           "the three largest peaks of x_p.")
    return _result(computed, verdict, text + " Judged on x_p, as the paper states it; δ is shown beside it.",
                   "spectral bins of 1/M mesh orders over the M steady periods; orders are exact for a periodic record")


def claim_x_p_symmetric(summary, stiff, ref, opts) -> dict:
    mean, lo, hi, p2p = (_value(ref, k) for k in ("x_p_mean", "x_p_min", "x_p_max", "x_p_p2p"))
    offset = abs(mean) / (0.5 * p2p) if p2p > 0 else math.inf
    force = opts["support_stiffness_N_per_m"] * mean
    mu_w = opts["friction_coefficient"] * _value(ref, "W_mean")
    u_mean = _uncertainty(ref, "x_p_mean")
    computed = (f"mean {_pm(mean, u_mean, 1e6)} µm, range {lo * 1e6:.3g} to {hi * 1e6:.3g} µm "
                f"(|mean| = {offset:.2g} × half p2p)")
    resolution = f"numerical ±{format_uncertainty(u_mean * 1e6)} µm on the mean; symmetric means |mean| ≤ {SYMMETRY_TOL:g} × half p2p"
    if offset <= SYMMETRY_TOL:
        verdict, text = "reproduced", "x_p oscillates about zero."
    elif lo < 0.0 < hi:
        verdict, text = "partly", "x_p crosses zero but its mean is offset from it."
    else:
        verdict, text = "not reproduced", "x_p does not even cross zero: it oscillates about an offset."
    bound = f"k_b·x̄_p = {force:.3g} N against the bound μW̄ = {mu_w:.3g} N"
    if verdict == "reproduced":
        why = f" The mean OLOA force the bearing carries is small ({bound})."
    else:
        why = (f" In our sign-consistent model the friction μλW changes sign at the pitch point but the approach "
               f"and recess arcs differ in length and load, so it has a nonzero mean over a mesh period that the "
               f"bearing carries ({bound}). The paper's Eq. (4) as printed has inconsistent signs (docs/model.md, "
               f"friction); a model whose friction dissipates need not give a symmetric x_p.")
    return _result(computed, verdict, text + why, resolution)


def claim_y_p_level(summary, stiff, ref, opts) -> dict:
    mean = _value(ref, "y_p_mean") * 1e6
    w = _value(ref, "W_mean")
    kb = opts["support_stiffness_N_per_m"]
    static_um = w / kb * 1e6
    u = _uncertainty(ref, "y_p_mean") * 1e6
    computed = f"mean y_p = {_pm(mean, u, 1.0)} µm (static estimate W̄/k_b = {static_um:.3g} µm in magnitude)"
    resolution = f"numerical ±{format_uncertainty(u)} µm; tolerance ±{Y_P_TOL_UM:g} µm"
    if abs(mean - PAPER_Y_P_MEAN_UM) <= Y_P_TOL_UM:
        verdict, text = "reproduced", "The mean LOA displacement matches the paper's level."
    elif abs(abs(mean) - PAPER_Y_P_MEAN_UM) <= Y_P_TOL_UM:
        verdict, text = "partly", "The magnitude matches the paper's level; the sign is a matter of axis convention."
    else:
        verdict, text = "not reproduced", "The mean LOA displacement is far from the paper's level."
    why = (f" The level is set by the bearing: with k_b = {kb * 1e-6:.3g} N/µm the static deflection under "
           f"W̄ = {w:.4g} N is {static_um:.3g} µm, negative by our convention (the mesh force pushes the pinion along −y).")
    if abs(static_um - PAPER_Y_P_MEAN_UM) > Y_P_TOL_UM:
        k_needed = format_significant(w / PAPER_Y_P_MEAN_UM, 2)
        why += (f" A mean of {PAPER_Y_P_MEAN_UM:g} µm would need k_b ≈ {k_needed} N/µm, so the "
                f"paper's value is not consistent with its own Table 3 support stiffness (docs/model.md, "
                f"paper errata); the paper case keeps the paper's k_b.")
    return _result(computed, verdict, text + why, resolution)


def _range_match(lo: float, hi: float) -> str:
    plo, phi = PAPER_DTE_RANGE_UM
    if abs(lo - plo) <= DTE_TOL_UM and abs(hi - phi) <= DTE_TOL_UM:
        return "match"
    return "overlap" if (lo < phi and hi > plo) else "apart"


def claim_dte_range(summary, stiff, ref, opts) -> dict:
    f_lo, f_hi = _value(ref, "f_delta_min") * 1e6, _value(ref, "f_delta_max") * 1e6
    d_lo, d_hi = _value(ref, "delta_min") * 1e6, _value(ref, "delta_max") * 1e6
    f_kind, d_kind = _range_match(f_lo, f_hi), _range_match(d_lo, d_hi)
    u = max(_uncertainty(ref, k) for k in ("f_delta_min", "f_delta_max", "delta_min", "delta_max")) * 1e6
    computed = f"elastic deflection f(δ): {f_lo:.4g}–{f_hi:.4g} µm; δ = b + f: {d_lo:.4g}–{d_hi:.4g} µm"
    resolution = f"numerical ±{format_uncertainty(u)} µm at each end; tolerance ±{DTE_TOL_UM:g} µm"
    if "match" in (f_kind, d_kind):
        verdict = "reproduced"
        which = "f(δ)" if f_kind == "match" else "δ"
        text = f"The range of {which} matches the paper's within {DTE_TOL_UM:g} µm at both ends."
    elif "overlap" in (f_kind, d_kind):
        verdict, text = "partly", "The computed range overlaps the paper's but its ends differ by more than " \
                                  f"{DTE_TOL_UM:g} µm."
    else:
        verdict, text = "not reproduced", "Neither f(δ) nor δ comes near the paper's range."
    why = (" The paper's numbers fit the elastic mesh deflection F/k(t), not δ, which includes the backlash b "
           "(2b = 20 µm read from the garbled Table 3; docs/model.md), so both are reported.")
    return _result(computed, verdict, text + why, resolution)


def claim_force_level(summary, stiff, ref, opts) -> dict:
    w = _value(ref, "W_mean")
    rel = abs(w - PAPER_W_MEAN_N) / PAPER_W_MEAN_N
    try:
        nominal = f" The static value T_p/r_bp is {_value(ref, 'W_nominal'):.4g} N."
    except NotApplicable:
        nominal = ""
    u = _uncertainty(ref, "W_mean")
    computed = f"mean W = {_pm(w, u, 1.0)} N ({rel * 100:.2g} % from 1750 N)"
    resolution = f"numerical ±{format_uncertainty(u)} N; tolerances {W_RTOL_REPRODUCED:.0%} and {W_RTOL_PARTLY:.0%}"
    if rel <= W_RTOL_REPRODUCED:
        verdict = "reproduced"
    elif rel <= W_RTOL_PARTLY:
        verdict = "partly"
    else:
        verdict = "not reproduced"
    text = {"reproduced": f"The mean mesh force is within {W_RTOL_REPRODUCED:.0%} of the paper's level.",
            "partly": f"The mean mesh force is within {W_RTOL_PARTLY:.0%} but not {W_RTOL_REPRODUCED:.0%} of the paper's level.",
            "not reproduced": f"The mean mesh force is more than {W_RTOL_PARTLY:.0%} from the paper's level."}[verdict]
    return _result(computed, verdict,
                  text + nominal + " Friction makes the mean differ slightly from the static value.", resolution)


# --------------------------------------------------------------------------- E_c trends of the response
def _why_not_falling(result: dict, stiff: pd.DataFrame, what: str) -> dict:
    """Add the likely cause when an amplitude does not fall with E_c: the stiffness jumps grow."""
    if result["verdict"] in ("reproduced", "not resolved") or "k_p2p_N_per_m" not in stiff.columns:
        return result
    k = _by_modulus(stiff, "k_p2p_N_per_m", "stiffness_summary")
    if _trend(k["k_p2p_N_per_m"].to_numpy(dtype=float), _uncertainties(k, "k_p2p_N_per_m"), +1) not in (
            "monotone", "overall"):
        return result
    result["explanation"] += (
        f" A stiffer coating also raises the peak-to-peak of the mesh stiffness "
        f"({_fmt_series(k, 'k_p2p_N_per_m', 1e-6, 'N/µm')}), so the parametric excitation at each "
        f"contact switch grows; well below the mesh resonances, as at the paper's 400 Hz, {what} follows it.")
    return result


def claim_force_amplitude(summary, stiff, ref, opts) -> dict:
    res = _trend_claim(summary, "W_p2p", -1, 1.0, "N peak-to-peak", "summary",
                       "Amplitude is read as the peak-to-peak of W over the steady record.")
    return _why_not_falling(res, stiff, "the mesh-force fluctuation")


def claim_x_p_amplitude(summary, stiff, ref, opts) -> dict:
    res = _trend_claim(summary, "x_p_p2p", -1, 1e6, "µm peak-to-peak", "summary",
                       "Amplitude is read as the peak-to-peak of x_p over the steady record.")
    return _why_not_falling(res, stiff, "x_p, driven only by the friction μλW,")


def claim_y_p_amplitude(summary, stiff, ref, opts) -> dict:
    return _trend_claim(summary, "y_p_p2p", -1, 1e6, "µm peak-to-peak", "summary",
                        "Amplitude is read as the peak-to-peak of y_p over the steady record.")


def claim_dte_moves_down(summary, stiff, ref, opts) -> dict:
    return _trend_claim(summary, "delta_mean", -1, 1e6, "µm (mean δ)", "summary",
                        "Judged on the mean of δ; a stiffer mesh deflects less under the same mean load.")


#: (claim, the paper's value, judge) in report order.  A judge takes
#: (summary, stiffness_summary, reference row, options) and returns _result(...).
#: The judges in SERIES_JUDGES read the coating series; the others the reference case.
CLAIMS: tuple[tuple[str, str, Callable], ...] = (
    ("Mesh stiffness rises with the coating modulus E_c (§3, Fig. 6)", "rises with E_c", claim_stiffness_rises),
    ("Stiffness increments are not proportional to E_c (§3)",
     "doubling E_c does not double k; the increase is about the same per doubling", claim_increments),
    ("Period-1 motion at the paper's operating point (§4, Figs. 7c, 9c, 11c; §5)", "one-period motion",
     claim_period_one),
    ("Many superharmonics; the first three harmonics dominate (§4, Figs. 7d, 9d, 11d)",
     "orders 1, 2, 3 highest (x_p); 1, 2 for δ", claim_superharmonics),
    ("x_p is symmetric about 0 (§4, Fig. 7a)", "symmetric about x_p = 0", claim_x_p_symmetric),
    ("y_p fluctuates around 4.8 µm (§4, Fig. 9a)", f"≈ {PAPER_Y_P_MEAN_UM:g} µm", claim_y_p_level),
    ("DTE fluctuates between 4.5 and 9 µm (§4, Fig. 11a)",
     f"{PAPER_DTE_RANGE_UM[0]:g}–{PAPER_DTE_RANGE_UM[1]:g} µm", claim_dte_range),
    ("Mesh force fluctuates around 1750 N (§4, Fig. 13)", f"≈ {PAPER_W_MEAN_N:g} N", claim_force_level),
    ("Mesh-force amplitude falls as E_c rises (§4, Fig. 13; §5)", "decreases with E_c", claim_force_amplitude),
    ("x_p amplitude falls as E_c rises (§4, Fig. 8; §5)", "decreases with E_c", claim_x_p_amplitude),
    ("y_p amplitude falls as E_c rises (§4, Fig. 10; §5)", "decreases with E_c", claim_y_p_amplitude),
    ("The DTE curve moves down as E_c rises (§4, Fig. 12; §5)", "moves down with E_c", claim_dte_moves_down),
)


SERIES_JUDGES = (claim_stiffness_rises, claim_increments, claim_force_amplitude, claim_x_p_amplitude,
                 claim_y_p_amplitude, claim_dte_moves_down)


def paper_claims(summary: pd.DataFrame, stiffness_summary: pd.DataFrame, reference_case: str, *,
                 series: Mapping | None = None, support_stiffness_N_per_m: float = 6.56e7,
                 friction_coefficient: float = 0.067) -> pd.DataFrame:
    """One row per claim of the paper (columns :data:`CLAIM_COLUMNS`).

    ``summary`` and ``stiffness_summary`` are described in the module docstring;
    ``reference_case`` names the summary row of the paper's operating point (the uncoated
    pair, E_c = E_s) used by the single-case claims. ``series`` (``{"cases": [...],
    "left_out": {name: reason}}``, as planned) selects the rows the E_c trends are judged
    on; without it every row is taken. ``support_stiffness_N_per_m`` (k_b) and
    ``friction_coefficient`` (μ) only enter the explanations' static estimates.
    Raises ValueError if ``reference_case`` is not a case of ``summary``, and
    :class:`ClaimInputError` where a needed number is NaN.
    """
    if "case" not in summary.columns or reference_case not in set(summary["case"]):
        raise ValueError(f"reference_case={reference_case!r} is not a case of the summary "
                         f"(cases: {list(summary.get('case', []))})")
    ref = summary[summary["case"] == reference_case].iloc[0]
    members = list(series["cases"]) if series else list(summary["case"])
    left_out = dict(series.get("left_out", {})) if series else {}
    in_series = summary[summary["case"].isin(members)]
    stiff_series = stiffness_summary[stiffness_summary["case"].isin(members)]
    note = "".join(f" Case {n!r} is left out of the series: {why}." for n, why in sorted(left_out.items()))
    opts = {"support_stiffness_N_per_m": float(support_stiffness_N_per_m),
            "friction_coefficient": float(friction_coefficient)}
    rows = []
    for title, paper_value, judge in CLAIMS:
        trend = judge in SERIES_JUDGES
        try:
            result = judge(in_series, stiff_series, ref, opts) if trend else judge(summary, stiffness_summary, ref,
                                                                                    opts)
        except NotApplicable as why:
            result = _result("—", "not applicable", f"Cannot be judged: {why}.")
        if trend:
            result["explanation"] += note
        used = ", ".join(c for c in in_series.sort_values("E_c_GPa", kind="mergesort")["case"]) if trend \
            else reference_case
        rows.append({"claim": title, "paper_value": paper_value, **result, "cases": used})
    return pd.DataFrame(rows, columns=list(CLAIM_COLUMNS))


def merge_model_verdicts(builtin: pd.DataFrame, fe: pd.DataFrame, models: tuple[str, str] = ("built-in", "FE")
                         ) -> pd.DataFrame:
    """Each claim judged under two stiffness models: ``builtin`` and ``fe`` are :func:`paper_claims`
    tables of the same claims (the cases and their FE twins). A claim whose verdicts differ gets
    the verdict 'model-dependent', and its computed value, resolution and explanation give each
    model's in turn; one whose verdicts agree keeps the first table's row, its explanation ending
    with the second model's value. A ``verdicts`` column reads "built-in: …; FE: …" in every row.
    """
    if list(builtin["claim"]) != list(fe["claim"]):
        raise ValueError("the two claims tables do not hold the same claims in the same order")
    a, b = models
    rows = []
    for (_, r1), (_, r2) in zip(builtin.iterrows(), fe.iterrows()):
        row = r1.to_dict()
        row["verdicts"] = f"{a}: {r1['verdict']}; {b}: {r2['verdict']}"
        if r1["verdict"] == r2["verdict"]:
            if r2["computed_value"] != r1["computed_value"]:
                row["explanation"] = f"{r1['explanation']} The {b} stiffness gives the same verdict: {r2['computed_value']}."
        else:
            row.update(
                verdict=MODEL_DEPENDENT,
                computed_value=f"{a}: {r1['computed_value']}. {b}: {r2['computed_value']}",
                resolution=" | ".join(f"{m}: {r['resolution']}" for m, r in ((a, r1), (b, r2)) if r["resolution"]),
                explanation=(f"The verdict depends on the stiffness model: {r1['verdict']} with the {a} stiffness, "
                             f"{r2['verdict']} with the {b} stiffness. {a}: {r1['explanation']} {b}: {r2['explanation']}"),
            )
        row["cases"] = f"{r1['cases']}; {r2['cases']}"
        rows.append(row)
    return pd.DataFrame(rows, columns=list(CLAIM_COLUMNS) + ["verdicts"])


#: Summary columns (as the summary stage writes them) -> stiffness_summary columns.
_STIFFNESS_COLUMNS = {"k_mesh_mean_N_per_m": "k_mean_N_per_m", "k_mesh_min_N_per_m": "k_min_N_per_m",
                      "k_mesh_max_N_per_m": "k_max_N_per_m", "k_mesh_p2p_N_per_m": "k_p2p_N_per_m"}


def claims_from_summary(summary: pd.DataFrame, reference_case: str, series: Mapping, support_stiffness_N_per_m: float,
                        friction_coefficient: float) -> pd.DataFrame:
    """:func:`paper_claims` from the summary table (one row per case, as the summary stage writes it)."""
    stiffness = summary[["case", "E_c_GPa"]].copy()
    for src, dst in _STIFFNESS_COLUMNS.items():
        stiffness[dst] = summary[src]
        if f"{src}_unc" in summary.columns:
            stiffness[f"{dst}_unc"] = summary[f"{src}_unc"]
    return paper_claims(summary, stiffness, reference_case, series=series,
                        support_stiffness_N_per_m=support_stiffness_N_per_m, friction_coefficient=friction_coefficient)
