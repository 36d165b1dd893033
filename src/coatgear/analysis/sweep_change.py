"""The change between cases along a brute-force sweep, where both runs are one orbit.

A sweep point of a case and the point of the reference case at the same swept value and
direction are compared only where they are one orbit changed by the coating. They are not
where their periodicity labels differ, where one keeps tooth contact and the other loses
it, or where either case has two coexisting orbits at that value: its up and down sweeps
differ by more than :data:`COEXISTING_REL` in δ's peak-to-peak or the dynamic factor (the
hysteresis of a fold pair of the backlash nonlinearity). Across a fold pair the two cases
can sit on different orbits, and their ratio then says nothing about the coating.
Pure functions on a sweep's ``points`` table (docs/outputs.md, "Sweep tables").
"""

from __future__ import annotations

import pandas as pd

#: Up- and down-sweep δ_pp (or dynamic factor) of one case differing by more than this fraction
#: of the larger: two coexisting orbits there (hysteresis).
COEXISTING_REL = 0.05


def coexisting(points: pd.DataFrame) -> pd.Series:
    """Per row: its case has two orbits at its value (up and down δ_pp or W_max/W_0 differ)."""
    key = points["case"].astype(str) + "\0" + points["value"].astype(float).astype(str)
    out = pd.Series(False, index=points.index)
    for col in ("delta_m_p2p", "dynamic_factor"):
        m = points[col].astype(float)
        lo, hi = m.groupby(key).transform("min"), m.groupby(key).transform("max")
        out |= (hi - lo) > COEXISTING_REL * hi
    return out


def change_against_case(points: pd.DataFrame, reference: str, metric: str) -> pd.DataFrame:
    """Every other case's 100 (m / m_ref − 1) against ``reference`` at the same direction and value.

    Columns ``case``, ``direction``, ``value``, ``change_pct`` and ``comparable`` (the two runs
    are one orbit, see the module docstring). Rows without a reference point are left out;
    a reference not in the table raises ValueError.
    """
    required = ["case", "direction", "value", "periodicity", "frac_teeth_apart", "delta_m_p2p", "dynamic_factor",
                metric]
    missing = [c for c in dict.fromkeys(required) if c not in points.columns]
    if missing:
        raise ValueError(f"points is missing column(s) {missing}")
    cases = points["case"].astype(str)
    if reference not in set(cases):
        raise ValueError(f"reference case {reference!r} is not in the sweep (cases: {sorted(set(cases))})")
    keys = ["direction", "value"]
    points = points.assign(case=cases, direction=points["direction"].astype(str), coexisting=coexisting(points))
    ref = points[points["case"] == reference][keys + ["periodicity", "frac_teeth_apart", "coexisting", metric]]
    ref = ref.rename(columns={"periodicity": "ref_periodicity", "frac_teeth_apart": "ref_apart",
                              "coexisting": "ref_coexisting", metric: "ref_metric"})
    both = points[points["case"] != reference].merge(ref, on=keys, how="inner")
    comparable = ((both["periodicity"].astype(str) == both["ref_periodicity"].astype(str))
                  & ((both["frac_teeth_apart"] > 0) == (both["ref_apart"] > 0))
                  & ~both["coexisting"] & ~both["ref_coexisting"])
    return pd.DataFrame({"case": both["case"], "direction": both["direction"], "value": both["value"],
                         "change_pct": 100.0 * (both[metric] / both["ref_metric"] - 1.0),
                         "comparable": comparable.to_numpy()})
