"""The reproduction report: the paper's claims beside the computed values, figures, provenance.

:func:`paper_claims` turns the per-case summaries into one row per claim of Xiao et al.
(Coatings 2020, §3–5) with a verdict computed from the numbers — 'reproduced', 'partly',
'not reproduced' or 'not comparable' — and a sentence explaining it.  :mod:`.html` writes them
into the report.

Inputs of :func:`paper_claims`
------------------------------
``summary`` — one row per case: the columns of the analysis 'metrics' product
(:func:`coatgear.analysis.metrics`) plus ``case`` (str) and ``E_c_GPa`` (coating elastic
modulus; the uncoated case has E_c = E_s = 210 GPa).  The claims read, per case::

    x_p_m_mean, x_p_m_min, x_p_m_max, x_p_m_p2p, y_p_m_mean, y_p_m_p2p,
    delta_m_mean, delta_m_min, delta_m_max, f_delta_m_mean, f_delta_m_min, f_delta_m_max,
    W_N_mean, W_N_p2p, nominal_force_N (optional),
    x_p_periodicity, y_p_periodicity, delta_periodicity,
    delta_m_peak{1,2,3}_order, delta_m_peak{1,2,3}_amp

(all SI: m, N; see :data:`METRIC_COLUMNS`, the one place these names live).
:func:`summary_table` builds it from the metrics products.

``stiffness_summary`` — one row per case: ``case``, ``E_c_GPa``, ``k_mean_N_per_m``
(mean mesh stiffness over a mesh period), and optionally ``k_min_N_per_m``,
``k_max_N_per_m``, ``k_p2p_N_per_m``.  :func:`stiffness_summary` builds it from the
stiffness tables.

A claim whose inputs are missing (column absent, NaN, fewer than two moduli) gets the
verdict 'not comparable' with the reason, never an exception.
"""

from __future__ import annotations

import math
from typing import Callable, Mapping

import numpy as np
import pandas as pd


VERDICTS = ("reproduced", "partly", "not reproduced", "not comparable")
CLAIM_COLUMNS = ("claim", "paper_value", "computed_value", "verdict", "explanation")

#: Logical quantity -> column of the summary table (analysis 'metrics' product names).
METRIC_COLUMNS = {
    "x_p_mean": "x_p_m_mean", "x_p_min": "x_p_m_min", "x_p_max": "x_p_m_max", "x_p_p2p": "x_p_m_p2p",
    "y_p_mean": "y_p_m_mean", "y_p_p2p": "y_p_m_p2p",
    "delta_mean": "delta_m_mean", "delta_min": "delta_m_min", "delta_max": "delta_m_max",
    "f_delta_mean": "f_delta_m_mean", "f_delta_min": "f_delta_m_min", "f_delta_max": "f_delta_m_max",
    "W_mean": "W_N_mean", "W_p2p": "W_N_p2p", "W_nominal": "nominal_force_N",
    "x_p_label": "x_p_periodicity", "y_p_label": "y_p_periodicity", "delta_label": "delta_periodicity",
    **{f"peak{j}_order": f"delta_m_peak{j}_order" for j in (1, 2, 3)},
    **{f"peak{j}_amp": f"delta_m_peak{j}_amp" for j in (1, 2, 3)},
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


class NotComparable(Exception):
    """A claim cannot be judged from the inputs (the message says why)."""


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
    """A finite number of the summary row by logical key (METRIC_COLUMNS); NotComparable if absent."""
    col = METRIC_COLUMNS.get(key, key)
    if col not in row or row[col] is None or (isinstance(row[col], float) and math.isnan(row[col])):
        raise NotComparable(f"the summary has no value for '{col}'")
    return float(row[col])


def _label(row, key: str) -> str:
    col = METRIC_COLUMNS[key]
    if col not in row or not isinstance(row[col], str):
        raise NotComparable(f"the summary has no periodicity label '{col}'")
    return row[col]


def _by_modulus(df: pd.DataFrame, column: str, what: str) -> pd.DataFrame:
    """Rows sorted by E_c (stable), with a finite ``column``; NotComparable below two moduli."""
    col = METRIC_COLUMNS.get(column, column)
    for c in ("E_c_GPa", col):
        if c not in df.columns:
            raise NotComparable(f"the {what} has no column '{c}'")
    d = df[np.isfinite(df["E_c_GPa"].astype(float)) & np.isfinite(df[col].astype(float))]
    d = d.sort_values("E_c_GPa", kind="mergesort")
    if d["E_c_GPa"].nunique() < 2:
        raise NotComparable(f"the {what} has fewer than two coating moduli with a value of '{col}'")
    return d


def _trend(values: np.ndarray, sign: int) -> str:
    """'monotone' if every step goes in direction ``sign``, 'overall' if only first→last,
    'flat' if nothing changes (relative 1e-9), else 'opposite'."""
    steps = np.diff(values) * sign
    if np.all(np.abs(np.diff(values)) <= 1e-9 * np.max(np.abs(values))):
        return "flat"
    if np.all(steps > 0):
        return "monotone"
    return "overall" if (values[-1] - values[0]) * sign > 0 else "opposite"


def _fmt_series(d: pd.DataFrame, col: str, scale: float, unit: str, digits: int = 4) -> str:
    vals = ", ".join(f"{v * scale:.{digits}g}" for v in d[col].astype(float))
    mods = ", ".join(f"{e:g}" for e in d["E_c_GPa"].astype(float))
    return f"{vals} {unit} at E_c = {mods} GPa"


def _result(computed: str, verdict: str, explanation: str) -> dict:
    """What a judge returns: the computed value, the verdict and the sentence explaining it."""
    if verdict not in VERDICTS:
        raise ValueError(f"verdict {verdict!r} is not one of {VERDICTS}")
    return {"computed_value": computed, "verdict": verdict, "explanation": explanation}


# --------------------------------------------------------------------------- trend claims
def _trend_claim(df: pd.DataFrame, column: str, sign: int, scale: float,
                 unit: str, what: str, why: str) -> dict:
    d = _by_modulus(df, column, what)
    col = METRIC_COLUMNS.get(column, column)
    kind = _trend(d[col].to_numpy(dtype=float), sign)
    word = "rises" if sign > 0 else "falls"
    verdict, text = {
        "monotone": ("reproduced", f"It {word} at every step of E_c over the {len(d)} cases."),
        "overall": ("partly", f"It {word} from the softest to the stiffest coating but not at every step."),
        "flat": ("not reproduced", "It does not change with E_c."),
        "opposite": ("not reproduced", f"It does not {word[:-1]} with E_c: the stiffest coating is not "
                                       f"{'above' if sign > 0 else 'below'} the softest."),
    }[kind]
    return _result(_fmt_series(d, col, scale, unit), verdict, f"{text} {why}".strip())


def claim_stiffness_rises(summary, stiff, ref, opts) -> dict:
    out = _trend_claim(stiff, "k_mean_N_per_m", +1, 1e-8, "×10⁸ N/m (mean)",
                       "stiffness summary", "Compared on the mean mesh stiffness over a mesh period.")
    if out["verdict"] == "reproduced":
        for col in ("k_min_N_per_m", "k_max_N_per_m"):
            if col in stiff.columns and _trend(_by_modulus(stiff, col, "stiffness summary")[col].to_numpy(float), +1) != "monotone":
                out.update(verdict="partly", explanation=out["explanation"] + f" But {col} does not rise at every step.")
    return out


def claim_increments(summary, stiff, ref, opts) -> dict:
    d = _by_modulus(stiff, "k_mean_N_per_m", "stiffness summary")
    e = d["E_c_GPa"].to_numpy(float)
    k = d["k_mean_N_per_m"].to_numpy(float)
    elasticity = np.log(k[1:] / k[:-1]) / np.log(e[1:] / e[:-1])
    per_doubling = (k[1:] - k[:-1]) / np.log2(e[1:] / e[:-1])
    computed = ("d ln k/d ln E_c = " + ", ".join(f"{x:.3g}" for x in elasticity)
                + "; Δk per doubling of E_c = " + ", ".join(f"{x * 1e-6:.3g}" for x in per_doubling) + " ×10⁶ N/m")
    if np.any(per_doubling <= 0):
        return _result(computed, "not reproduced",
                      "The mean stiffness does not rise at every step of E_c, so there is no increment to compare.")
    if np.max(elasticity) >= PROPORTIONAL_ELASTICITY:
        return _result(computed, "not reproduced",
                      f"d ln k/d ln E_c reaches {np.max(elasticity):.3g} (at least {PROPORTIONAL_ELASTICITY:g}) on "
                      "some interval: the stiffness there grows nearly in proportion to E_c.")
    if per_doubling.size < 2:
        return _result(computed, "reproduced",
                      "The stiffness grows far more slowly than E_c (the substrate carries most of the "
                      "compliance); with two moduli the evenness of the increments cannot be checked.")
    ratio = float(per_doubling.max() / per_doubling.min())
    if ratio <= EVEN_INCREMENT_RATIO:
        return _result(computed, "reproduced",
                      f"The stiffness grows far more slowly than E_c, and the increments per doubling agree "
                      f"within a factor {ratio:.2g}.")
    return _result(computed, "partly",
                  f"The stiffness grows far more slowly than E_c, but the increments per doubling differ by a "
                  f"factor {ratio:.2g} (more than {EVEN_INCREMENT_RATIO:g}), so they are not 'about the same'.")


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
                  text + " Labels come from the periodicity classifier (repeat tolerance 1e-3 of the peak-to-peak).")


def claim_superharmonics(summary, stiff, ref, opts) -> dict:
    orders = [_value(ref, f"peak{j}_order") for j in (1, 2, 3)]
    amps = [_value(ref, f"peak{j}_amp") for j in (1, 2, 3)]
    integer = all(abs(o - round(o)) < 1e-6 and round(o) >= 1 for o in orders)
    top3 = integer and sorted(int(round(o)) for o in orders) == [1, 2, 3]
    computed = "largest spectral peaks of δ at mesh orders " + ", ".join(f"{o:.3g}" for o in orders) \
        + " (" + ", ".join(f"{a * 1e6:.3g}" for a in amps) + " µm)"
    if top3:
        verdict, text = "reproduced", "The three largest peaks are the mesh frequency and its 2nd and 3rd harmonics."
    elif integer:
        verdict, text = "partly", "The largest peaks are all superharmonics of the mesh frequency, but not orders 1–3."
    else:
        verdict, text = "not reproduced", "A non-integer mesh order (sub-harmonic or non-harmonic content) is among the three largest peaks."
    return _result(computed, verdict,
                  text + " Judged on δ, the one coordinate whose peaks the metrics record (the paper states it for x_p "
                         "and, with orders 1–2, for δ).")


def claim_x_p_symmetric(summary, stiff, ref, opts) -> dict:
    mean, lo, hi, p2p = (_value(ref, k) for k in ("x_p_mean", "x_p_min", "x_p_max", "x_p_p2p"))
    offset = abs(mean) / (0.5 * p2p) if p2p > 0 else math.inf
    force = opts["support_stiffness_N_per_m"] * mean
    mu_w = opts["friction_coefficient"] * _value(ref, "W_mean")
    computed = f"mean {mean * 1e6:.3g} µm, range {lo * 1e6:.3g} to {hi * 1e6:.3g} µm (|mean| = {offset:.2g} × half p2p)"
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
               f"bearing carries ({bound}). The paper's Eq. (4) as printed has inconsistent signs (design notes "
               f"§3 items 1–2); a model whose friction dissipates need not give a symmetric x_p.")
    return _result(computed, verdict, text + why)


def claim_y_p_level(summary, stiff, ref, opts) -> dict:
    mean = _value(ref, "y_p_mean") * 1e6
    w = _value(ref, "W_mean")
    kb = opts["support_stiffness_N_per_m"]
    static_um = w / kb * 1e6
    computed = f"mean y_p = {mean:.3g} µm (static estimate W̄/k_b = {static_um:.3g} µm in magnitude)"
    if abs(mean - PAPER_Y_P_MEAN_UM) <= Y_P_TOL_UM:
        verdict, text = "reproduced", "The mean LOA displacement matches the paper's level."
    elif abs(abs(mean) - PAPER_Y_P_MEAN_UM) <= Y_P_TOL_UM:
        verdict, text = "partly", "The magnitude matches the paper's level; the sign is a matter of axis convention."
    else:
        verdict, text = "not reproduced", "The mean LOA displacement is far from the paper's level."
    why = (f" The level is set by the bearing: with k_b = {kb:.3g} N/m the static deflection under "
           f"W̄ = {w:.4g} N is {static_um:.3g} µm, negative by our convention (the mesh force pushes the pinion along −y).")
    if abs(static_um - PAPER_Y_P_MEAN_UM) > Y_P_TOL_UM:
        why += (f" A mean of {PAPER_Y_P_MEAN_UM:g} µm would need k_b ≈ {w / (PAPER_Y_P_MEAN_UM * 1e-6):.2g} N/m, so the "
                f"paper's value is not consistent with its own Table 3 support stiffness (design notes §3 item 6); "
                f"the paper case keeps the paper's k_b.")
    return _result(computed, verdict, text + why)


def _range_match(lo: float, hi: float) -> str:
    plo, phi = PAPER_DTE_RANGE_UM
    if abs(lo - plo) <= DTE_TOL_UM and abs(hi - phi) <= DTE_TOL_UM:
        return "match"
    return "overlap" if (lo < phi and hi > plo) else "apart"


def claim_dte_range(summary, stiff, ref, opts) -> dict:
    f_lo, f_hi = _value(ref, "f_delta_min") * 1e6, _value(ref, "f_delta_max") * 1e6
    d_lo, d_hi = _value(ref, "delta_min") * 1e6, _value(ref, "delta_max") * 1e6
    f_kind, d_kind = _range_match(f_lo, f_hi), _range_match(d_lo, d_hi)
    computed = f"elastic deflection f(δ): {f_lo:.3g}–{f_hi:.3g} µm; δ = b + f: {d_lo:.3g}–{d_hi:.3g} µm"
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
           "(2b = 20 µm read from the garbled Table 3; design notes §3 item 5), so both are reported.")
    return _result(computed, verdict, text + why)


def claim_force_level(summary, stiff, ref, opts) -> dict:
    w = _value(ref, "W_mean")
    rel = abs(w - PAPER_W_MEAN_N) / PAPER_W_MEAN_N
    try:
        nominal = f" The static value T_p/r_bp is {_value(ref, 'W_nominal'):.4g} N."
    except NotComparable:
        nominal = ""
    computed = f"mean W = {w:.4g} N ({rel * 100:.2g} % from 1750 N)"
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
                  text + nominal + " Friction makes the mean differ slightly from the static value.")


# --------------------------------------------------------------------------- E_c trends of the response
def _why_not_falling(result: dict, stiff: pd.DataFrame, what: str) -> dict:
    """Add the likely cause when an amplitude does not fall with E_c: the stiffness jumps grow."""
    if result["verdict"] == "reproduced" or "k_p2p_N_per_m" not in stiff.columns:
        return result
    k = _by_modulus(stiff, "k_p2p_N_per_m", "stiffness_summary")
    if _trend(k["k_p2p_N_per_m"].to_numpy(dtype=float), +1) not in ("monotone", "overall"):
        return result
    result["explanation"] += (
        f" A stiffer coating also raises the peak-to-peak of the mesh stiffness "
        f"({_fmt_series(k, 'k_p2p_N_per_m', 1e-8, '×10⁸ N/m')}), so the parametric excitation at each "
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


def paper_claims(summary: pd.DataFrame, stiffness_summary: pd.DataFrame, reference_case: str, *,
                 support_stiffness_N_per_m: float = 6.56e7, friction_coefficient: float = 0.067) -> pd.DataFrame:
    """One row per claim of the paper: claim, paper_value, computed_value, verdict, explanation.

    ``summary`` and ``stiffness_summary`` are described in the module docstring;
    ``reference_case`` names the summary row of the paper's operating point (the uncoated
    pair, E_c = E_s) used by the single-case claims.  ``support_stiffness_N_per_m`` (k_b)
    and ``friction_coefficient`` (μ) only enter the explanations' static estimates.
    Raises ValueError if ``reference_case`` is not a case of ``summary``.
    """
    if "case" not in summary.columns or reference_case not in set(summary["case"]):
        raise ValueError(f"reference_case={reference_case!r} is not a case of the summary "
                         f"(cases: {list(summary.get('case', []))})")
    ref = summary[summary["case"] == reference_case].iloc[0]
    opts = {"support_stiffness_N_per_m": float(support_stiffness_N_per_m),
            "friction_coefficient": float(friction_coefficient)}
    rows = []
    for title, paper_value, judge in CLAIMS:
        try:
            result = judge(summary, stiffness_summary, ref, opts)
        except NotComparable as why:
            result = _result("—", "not comparable", f"Cannot be judged: {why}.")
        rows.append({"claim": title, "paper_value": paper_value, **result})
    return pd.DataFrame(rows, columns=list(CLAIM_COLUMNS))




def claims_from_summary(summary: pd.DataFrame, reference_case: str, support_stiffness_N_per_m: float,
                        friction_coefficient: float) -> pd.DataFrame:
    """:func:`paper_claims` from the summary table (one row per case, as the summary stage writes it).

    An ingested table carries no coating model, so only built-in cases (and the
    reference) speak to the E_c trends.
    """
    summary = summary[(summary["stiffness_source"] == "builtin") | (summary["case"] == reference_case)]
    stiffness = pd.DataFrame({
        "case": summary["case"], "E_c_GPa": summary["E_c_GPa"], "k_mean_N_per_m": summary["k_mesh_mean_N_per_m"],
        "k_min_N_per_m": summary["k_mesh_min_N_per_m"], "k_max_N_per_m": summary["k_mesh_max_N_per_m"],
        "k_p2p_N_per_m": summary["k_mesh_p2p_N_per_m"]})
    return paper_claims(summary, stiffness, reference_case, support_stiffness_N_per_m=support_stiffness_N_per_m,
                        friction_coefficient=friction_coefficient)
