"""Further coating series beside the paper's (config/plan.py further_series; the shipped one is the pair as
made, ``modified_*``): planning, the report's comparison of the coating's effect, the tick labels."""

from __future__ import annotations

import copy

import pandas as pd
import pytest

from coatgear.config import load_config, plan_workflow
from coatgear.config.codehash import PACKAGE_DIR
from coatgear.report.series import series_effects, series_html, sign_changes


@pytest.fixture(scope="module")
def cfg():
    return load_config(PACKAGE_DIR / "config" / "config.yaml")


def test_the_pair_as_made_is_a_further_series_with_its_own_uncoated_reference(cfg):
    plan = plan_workflow(cfg)
    assert plan.further_series() == {"modified_uncoated": {"cases": ["modified_soft", "modified_uncoated",
                                                                     "modified_stiff"],
                                                           "E_c_GPa": [105.0, 210.0, 420.0]}}
    assert sorted(plan.paper_group()) == ["soft", "stiff", "uncoated"]
    assert plan.coating_series()["cases"] == ["soft", "uncoated", "stiff"]  # the paper's claims: its own cases
    # a group without an uncoated member, an FE case or a single case is no series
    c = copy.deepcopy(cfg)
    del c["cases"]["modified_uncoated"]
    assert plan_workflow(c).further_series() == {}
    c = copy.deepcopy(cfg)
    c["cases"]["modified_stiff"]["stiffness"] = {"model": "fe"}
    assert plan_workflow(c).further_series()["modified_uncoated"]["cases"] == ["modified_soft", "modified_uncoated"]


def _summary():
    rows = []
    for case, e, df, w in (("a", 105.0, 1.00, 10.0), ("ref", 210.0, 1.02, 10.5), ("c", 420.0, 1.03, 11.0),
                           ("m_a", 105.0, 1.10, 20.0), ("m_ref", 210.0, 1.05, 20.2), ("m_c", 420.0, 1.06, 20.0)):
        rows.append({"case": case, "label": case, "E_c_GPa": e, "dynamic_factor": df, "dynamic_factor_unc": 1e-6,
                     "W_N_p2p": w, "W_N_p2p_unc": 0.2})
    return pd.DataFrame(rows)


def test_series_effects_are_against_each_series_own_reference_and_a_sign_counts_where_resolved():
    effects = series_effects(_summary(), {"ref": ["a", "ref", "c"], "m_ref": ["m_a", "m_ref", "m_c"]})
    df = effects[(effects["column"] == "dynamic_factor")].set_index(["series", "E_c_GPa"])["effect_pct"]
    assert df[("ref", 105.0)] == pytest.approx(100 * (1.00 / 1.02 - 1))
    assert df[("m_ref", 105.0)] == pytest.approx(100 * (1.10 / 1.05 - 1))  # not against the paper's reference
    w = effects[(effects["column"] == "W_N_p2p")].set_index(["series", "E_c_GPa"])
    assert w.loc[("m_ref", 420.0), "effect_unc_pct"] == pytest.approx(100 * 0.4 / 20.2)
    # dynamic factor: both resolved, 105 GPa flips (−1.96 % against +4.76 %); W p2p on the pair as made is
    # within 3x its resolution (±2 %) at both moduli, so it cannot count
    assert sign_changes(effects, "ref", "m_ref") == (2, 1)
    html = series_html(effects, "ref", {"ref": "uncoated", "m_ref": "as made, uncoated"})
    assert "Of 2 effects on the response resolved in both series, 1 change sign" in html and "m_ref" in html
    # mesh-stiffness rows never count (a modified pair's built-in table is the sharp pair's)
    stiff = pd.concat([effects, effects.assign(column="k_mesh_mean_N_per_m", effect_pct=-effects["effect_pct"])])
    assert sign_changes(stiff, "ref", "m_ref") == (2, 1)


def test_tick_labels_of_a_series_drop_what_its_labels_share():
    from coatgear.figures.paper import short_case_labels
    from coatgear.figures.style import case_label

    made = [case_label(x) for x in ("modified, E_c = 105 GPa", "modified, E_c = E_s = 210 GPa",
                                    "modified, E_c = 420 GPa")]
    assert short_case_labels(made) == ["105 GPa", "uncoated", "420 GPa"]
    paper = [case_label(x) for x in ("E_c = 105 GPa", "E_c = E_s = 210 GPa", "E_c = 420 GPa")]
    assert short_case_labels(paper) == ["105 GPa", "uncoated", "420 GPa"]
    speeds = [case_label(x) for x in ("E_c = E_s = 210 GPa", "E_c = E_s = 210 GPa, 3000 rpm")]
    assert short_case_labels(speeds) == ["uncoated", "3000 rpm"]


def _branches(p2p_up, p2p_down, periodicity=None):
    """Synthetic branches of one case and table: δ p2p per grid index up and down."""
    from coatgear.stages.series_speeds import QUANTITIES

    rows = []
    for direction, values in (("up", p2p_up), ("down", p2p_down)):
        for i, v in enumerate(values):
            rows.append({"direction": direction, "index": i, "mesh_frequency_Hz": 500.0 * (i + 1),
                         **{c: v for c, _ in QUANTITIES}, "settle_spread": 0.0,
                         "periodicity": (periodicity or {}).get((direction, i), "period-1")})
    return pd.DataFrame(rows)


def test_speeds_away_from_the_folds_have_one_period_1_branch_there_and_at_both_neighbours():
    from coatgear.stages.series_speeds import fold_free_indices, pick_evenly

    up = [1.0, 1.0, 1.0, 2.0, 1.0, 1.0, 1.0, 1.0, 1.0]
    down = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]  # index 3: the sweeps disagree (a jump)
    b = pd.concat([_branches(up, down).assign(case="a", table="fe"),
                   _branches(down, down, {("up", 6): "period-2"}).assign(case="b", table="builtin")])
    # 3 has two branches, 6 is period-2 on one sweep: they and their neighbours are out; the ends never count
    assert fold_free_indices(b) == [1]
    assert pick_evenly(list(range(1, 38)), 10) == [1, 5, 9, 13, 17, 21, 25, 29, 33, 37]
    assert pick_evenly([1, 2], 10) == [1, 2]


def test_speed_effects_add_the_fe_mesh_change_to_the_fe_resolution():
    from coatgear.stages.series_speeds import speed_effects

    parts = []
    for case, scale in (("ref", 1.0), ("hard", 1.02)):
        for table, extra in (("builtin", 1.0), ("fe", 1.0), ("fe_refined", 1.01)):
            v = [scale * (extra if case == "hard" else 1.0)] * 3
            parts.append(_branches(v, v).assign(case=case, table=table))
    effects = speed_effects(pd.concat(parts), "ref", {"ref": 210.0, "hard": 420.0}, [1], rtol=1e-6)
    row = effects[effects["column"] == "delta_m_p2p"].iloc[0]
    assert row["builtin_effect_pct"] == pytest.approx(2.0) and row["fe_effect_pct"] == pytest.approx(2.0)
    # + |E_h − E_h/2|: the refined FE effect is 1.02 · 1.01 − 1 = 3.02 %
    assert row["fe_effect_unc_pct"] == pytest.approx(100 * (1e-6 * 2.02) + 1.02, rel=1e-6)
    assert row["agreement"] == "FE effect not resolved"  # equal effects, but 3 × 1.02 % of FE mesh change exceeds it
    assert row["mesh_frequency_Hz"] == 1000.0
