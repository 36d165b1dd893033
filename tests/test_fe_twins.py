"""The FE twins (the coating series on FE stiffness, run by `snakemake -j2 fe_validation`): their plan, the
FE mesh's error carried into the response metrics, and the coating's effect compared between the models."""

from __future__ import annotations

import copy
import math

import numpy as np
import pandas as pd
import pytest

from coatgear.config.plan import FE_TWIN_SUFFIX, check_fe_twins, plan_fe_twins, plan_workflow
from coatgear.config.schema import load_config
from coatgear.report.models import AGREE, DIFFER, NO_EFFECT, UNRESOLVED, agreement, model_effects
from coatgear.stages.fe_twins import FETwinError, refined_table, stiffness_uncertainty


@pytest.fixture(scope="module")
def cfg():
    return load_config("config/config.yaml")


@pytest.fixture(scope="module")
def plan(cfg):
    return plan_workflow(cfg)


def test_each_member_of_the_coating_series_gets_an_fe_twin_that_differs_only_in_its_stiffness(plan):
    series = plan.coating_series()["cases"] + [c for s in plan.further_series().values() for c in s["cases"]]
    assert len(series) == 6  # the paper's three cases and the pair as made's three
    assert sorted(plan.fe_twins) == sorted(f"{c}{FE_TWIN_SUFFIX}" for c in series)
    for name, twin in plan.fe_twins.items():
        case = plan.cases[name.removesuffix(FE_TWIN_SUFFIX)]
        assert twin.resolved["stiffness"]["model"] == "fe" and case.resolved["stiffness"]["model"] == "builtin"
        same = {k: v for k, v in twin.resolved.items() if k != "stiffness"}
        assert same == {k: v for k, v in case.resolved.items() if k != "stiffness"}
        assert twin.stiffness_key != case.stiffness_key and twin.dynamics_key != case.dynamics_key
        # the keyed jobs can build a twin, but no twin is a case: `all`, the summary and the figures never see one
        assert plan.stiffness[twin.stiffness_key]["stiffness"]["model"] == "fe"
        assert plan.analysis[twin.analysis_key] == twin.analysis_params and name not in plan.cases
        assert name in plan.names_by_key[twin.dynamics_key]
    assert check_fe_twins(plan.fe_twins) == []


def test_the_twins_leave_the_cases_keys_alone(cfg, plan):
    """Planning the twins changes no key of a case: `all` recomputes nothing for them."""
    from coatgear.config.plan import plan_case

    for name, p in plan.cases.items():
        alone = plan_case(name, cfg)
        assert (alone.stiffness_key, alone.dynamics_key, alone.analysis_key) == \
            (p.stiffness_key, p.dynamics_key, p.analysis_key)


def test_a_series_already_on_fe_stiffness_or_too_short_has_no_twins(cfg, plan):
    fe_cfg = copy.deepcopy(cfg)
    fe_cfg["stiffness"] = {**fe_cfg["stiffness"], "model": "fe"}
    fe_plan_cases = {n: p for n, p in plan.cases.items()}
    from coatgear.config.plan import plan_case

    fe_cases = {n: plan_case(n, fe_cfg) for n in fe_plan_cases}
    assert plan_fe_twins(fe_cfg, fe_cases, "uncoated") == {}
    one = {"uncoated": plan.cases["uncoated"]}
    assert plan_fe_twins(cfg, one, "uncoated") == {}


def test_a_twin_whose_fe_mesh_cannot_be_built_is_refused_naming_the_case(cfg):
    bad = copy.deepcopy(cfg)
    bad["coating"] = {**bad["coating"], "thickness_um": 0.05}  # thinner than the FE mesh's layer rows
    problems = check_fe_twins(plan_workflow(bad).fe_twins)
    assert problems and all(p.startswith("fe_validation (the FE twin of case ") for p in problems)
    assert any("'stiff'" in p for p in problems)


def _fe_table(n=6):
    k_pair0 = np.linspace(1.0e8, 2.0e8, n)
    k_pair1 = np.where(np.arange(n) < 3, 1.5e8, 0.0)
    return pd.DataFrame({"mesh_phase": np.arange(n) / n, "n_pairs": np.where(k_pair1 > 0, 2, 1),
                         "k_pair0_N_per_m": k_pair0, "k_pair1_N_per_m": k_pair1, "k_mesh_N_per_m": k_pair0 + k_pair1})


def test_the_refined_table_is_the_fe_mesh_h_over_2_with_each_pairs_share_kept():
    table = _fe_table()
    fine_k = table["k_mesh_N_per_m"].to_numpy() * np.linspace(0.99, 1.02, len(table))
    meta = {"resolution_per_position": {"refined": {"k_mesh_N_per_m": list(fine_k)}}}
    fine = refined_table(table, meta)
    np.testing.assert_allclose(fine["k_mesh_N_per_m"], fine_k, rtol=0, atol=0)
    np.testing.assert_allclose(fine["k_pair0_N_per_m"] + fine["k_pair1_N_per_m"], fine_k, rtol=1e-15)
    share = table["k_pair0_N_per_m"] / table["k_mesh_N_per_m"]
    np.testing.assert_allclose(fine["k_pair0_N_per_m"] / fine["k_mesh_N_per_m"], share, rtol=1e-15)
    assert table["k_mesh_N_per_m"].iloc[1] != fine_k[1]  # the input is not touched
    with pytest.raises(FETwinError, match="no refined FE values"):
        refined_table(table, {"resolution": {}})
    with pytest.raises(FETwinError, match="5 positions"):
        refined_table(table, {"resolution_per_position": {"refined": {"k_mesh_N_per_m": list(fine_k[:5])}}})


def test_a_metrics_uncertainty_gains_its_change_on_the_refined_fe_table():
    m = pd.DataFrame({"W_N_p2p": [100.0], "delta_m_p2p": [7e-6]})
    r = pd.DataFrame({"W_N_p2p": [101.5], "delta_m_p2p": [7e-6]})
    out = stiffness_uncertainty(m, r, {"W_N_p2p_unc": 1e-3, "delta_m_p2p_unc": 1e-12, "gone_unc": 0.5})
    assert out["W_N_p2p_unc"] == pytest.approx(1.5 + 1e-3, rel=1e-14)
    assert out["delta_m_p2p_unc"] == 1e-12 and out["gone_unc"] == 0.5


@pytest.mark.parametrize("b, ub, f, uf, want", [
    (2.0, 0.01, 2.04, 0.01, AGREE),  # 2 % of the FE effect apart, well resolved
    (0.68, 0.001, 2.04, 0.01, DIFFER),  # the dynamic factor: a third of the FE effect
    (1.7, 0.05, 2.04, 0.05, UNRESOLVED),  # 17 % apart, but the resolution (0.3 %) reaches past a quarter
    (0.5, 0.01, 0.02, 0.01, NO_EFFECT),  # FE effect within 3× its uncertainty
    (0.5, math.nan, 2.0, 0.01, UNRESOLVED),
])
def test_the_models_agree_within_a_quarter_of_the_fe_effect_beyond_their_resolution(b, ub, f, uf, want):
    assert agreement(b, ub, f, uf) == want


def test_model_effects_sets_each_coated_modulus_beside_its_fe_twin():
    def summary(names, df_values):
        return pd.DataFrame({"case": names, "E_c_GPa": [105.0, 210.0, 420.0], "dynamic_factor": df_values,
                             "dynamic_factor_unc": [1e-6] * 3})

    bi = summary(["soft", "uncoated", "stiff"], [1.6, 1.62, 1.64])
    fe = summary(["soft@fe", "uncoated@fe", "stiff@fe"], [1.5, 1.53, 1.56])
    eff = model_effects(bi, ["soft", "uncoated", "stiff"], "uncoated", fe,
                        ["soft@fe", "uncoated@fe", "stiff@fe"], "uncoated@fe")
    assert list(eff["E_c_GPa"]) == [105.0, 420.0] and set(eff["column"]) == {"dynamic_factor"}
    stiff = eff[eff["E_c_GPa"] == 420.0].iloc[0]
    assert stiff["builtin_effect_pct"] == pytest.approx(100 * 0.02 / 1.62, rel=1e-12)
    assert stiff["fe_effect_pct"] == pytest.approx(100 * 0.03 / 1.53, rel=1e-12)
    assert stiff["fe_effect_unc_pct"] == pytest.approx(100 * 2e-6 / 1.53, rel=1e-12)
    assert stiff["agreement"] == DIFFER  # 1.23 % against 1.96 %: 37 % of the FE effect apart


def test_an_fe_effects_uncertainty_is_its_own_change_under_refinement():
    """The mesh errors of two cases meshed alike cancel in their difference: the effect's uncertainty is
    |E_h − E_h/2| plus the integrator's, not the sum of the two cases' mesh errors."""
    fe = pd.DataFrame({"case": ["uncoated@fe", "stiff@fe"], "E_c_GPa": [210.0, 420.0],
                       "k_mesh_mean_N_per_m": [3.19e8, 3.30e8], "k_mesh_mean_N_per_m_refined": [3.18e8, 3.29e8],
                       # _unc = integrator (here 1e3 N/m, for the test) + |k_h - k_h/2|
                       "k_mesh_mean_N_per_m_unc": [1e6 + 1e3, 1e6 + 1e3]})
    bi = fe.assign(case=["uncoated", "stiff"]).drop(columns=["k_mesh_mean_N_per_m_refined"])
    eff = model_effects(bi, ["uncoated", "stiff"], "uncoated", fe, ["uncoated@fe", "stiff@fe"], "uncoated@fe")
    row = eff[eff["column"] == "k_mesh_mean_N_per_m"].iloc[0]
    e_h, e_h2 = 100 * 0.11e8 / 3.19e8, 100 * 0.11e8 / 3.18e8
    assert row["fe_effect_pct"] == pytest.approx(e_h, rel=1e-12)
    assert row["fe_effect_unc_pct"] == pytest.approx(abs(e_h2 - e_h) + 100 * 2e3 / 3.19e8, rel=1e-9)
    assert row["builtin_effect_unc_pct"] == pytest.approx(100 * 2 * (1e6 + 1e3) / 3.19e8, rel=1e-12)  # summed


# --------------------------------------------------------------------------- the FE validation reads the twins' tables


@pytest.fixture(scope="module")
def fe_parts(cfg, plan):
    from coatgear.stages.fe_validation import fe_validation_parts, twin_tables

    return {p["thickness_um"]: p for p in twin_tables(fe_validation_parts(cfg["fe_validation"], plan.reference.resolved),
                                                      plan.fe_twins)}


def test_the_55um_part_reads_the_coated_twins_tables_and_no_fe_table_is_planned_twice(plan, fe_parts):
    from coatgear.stages.fe_validation import twin_computes

    keys = {n: t.stiffness_key for n, t in plan.fe_twins.items()}
    assert fe_parts[55.0]["twin_tables"] == [{"E_GPa": 105.0, "stiffness_key": keys["soft@fe"]},
                                             {"E_GPa": 420.0, "stiffness_key": keys["stiff@fe"]}]
    assert all("twin_tables" not in p for t, p in fe_parts.items() if t != 55.0)
    for p in fe_parts.values():  # what a part computes itself, no twin's stiffness job computes
        read = {e["E_GPa"] for e in p.get("twin_tables", ())}
        for E in p["moduli_GPa"]:
            if E not in read:
                assert not any(twin_computes(p, E, t.stiffness_params) for t in plan.fe_twins.values()), (p, E)
    # E_c = E_s stays the part's own: the uncoated twin's layer is 55e-6 m, the part's 55.0 * 1e-6 m, one ulp
    # apart, and gmsh meshes them differently (twin_computes)
    assert 55.0 * 1e-6 != 55e-6
    assert not twin_computes(fe_parts[55.0], 210.0, plan.fe_twins["uncoated@fe"].stiffness_params)


@pytest.mark.parametrize("change", ["modified", "fe", "torque", "plane", "poisson", "thickness", "builtin", "ingested"])
def test_a_twins_table_stands_in_only_for_the_same_computation(plan, fe_parts, change):
    from coatgear.stages.fe_validation import twin_computes

    part, sp = fe_parts[55.0], copy.deepcopy(plan.fe_twins["stiff@fe"].stiffness_params)
    assert twin_computes(part, 420.0, sp) and not twin_computes(part, 300.0, sp)
    if change == "modified":
        sp["gear_pair"]["modifications"] = {"pinion": {"tip_rounding_radius_mm": 0.2}}
    elif change == "fe":
        sp["stiffness"]["fe"] = {**sp["stiffness"]["fe"], "contact_size_um": 10.0}
    elif change == "torque":
        sp["torque_pinion_Nm"] = 61.0
    elif change == "plane":
        sp["stiffness"]["plane"] = "stress"
    elif change == "poisson":
        sp["coating"]["poisson"] = 0.25
    elif change == "thickness":
        sp["coating"]["thickness_um"] = 54.0
    elif change == "builtin":
        sp["stiffness"]["model"] = "builtin"
    else:
        sp["table"] = {"spec": {"path": "k.csv"}}
    assert not twin_computes(part, 420.0, sp)


def test_a_part_refuses_a_table_that_is_not_the_planned_twins(tmp_path, plan, fe_parts):
    from coatgear import io
    from coatgear.stages.fe_validation import FEValidationError, _twin_table

    twin = plan.fe_twins["stiff@fe"]
    entry = {"E_GPa": 420.0, "stiffness_key": twin.stiffness_key}
    table = pd.DataFrame({"mesh_phase": [0.0], "k_mesh_N_per_m": [1.0]})
    good = {"key": twin.stiffness_key, "source": "fe", "params": twin.stiffness_params, "model": {"mesh": {}}}
    io.write_table(table, tmp_path / "good.parquet", good)
    assert _twin_table(fe_parts[55.0], entry, tmp_path / "good.parquet")[1] == {"mesh": {}}
    soft = plan.fe_twins["soft@fe"]
    for name, meta in {"stale": {**good, "key": "0" * 20},
                       "other modulus": {**good, "params": soft.stiffness_params},
                       "built-in": {**good, "source": "builtin"}}.items():
        io.write_table(table, tmp_path / "bad.parquet", meta)
        with pytest.raises(FEValidationError):
            _twin_table(fe_parts[55.0], entry, tmp_path / "bad.parquet")


def test_the_dag_has_the_55um_part_wait_for_the_twins_stiffness_jobs_and_no_extra_fe_job(plan, fe_parts):
    """`snakemake --dag dot fe_validation`: the twins' stiffness jobs are the 55 um part's inputs, and the
    stiffness jobs are the cases' and the twins', once each (the validation adds none): the FE twins' by the
    rule `fe_stiffness` (which writes the stresses of their FE solution too), every other by `stiffness`."""
    import os
    import re
    import subprocess
    import sys

    from coatgear.config.keys import stage_key

    out = subprocess.run([sys.executable, "-m", "snakemake", "--dag", "dot", "--", "fe_validation"],
                         capture_output=True, text=True, env=dict(os.environ))
    assert out.returncode == 0, out.stderr[-3000:]
    nodes = {n: (rule, wc) for n, rule, wc in re.findall(r'^\s*(\d+)\[label = "(\w+)\\n\w+: (\w+)"', out.stdout, re.M)}
    edges = set(re.findall(r"^\s*(\d+) -> (\d+)", out.stdout, re.M))
    part = next(n for n, (r, wc) in nodes.items() if r == "fe_validation_part" and wc == stage_key("fe_validation",
                                                                                                   fe_parts[55.0]))
    feeds = {nodes[a][1] for a, b in edges if b == part and nodes.get(a, ("",))[0] == "fe_stiffness"}
    assert feeds == {e["stiffness_key"] for e in fe_parts[55.0]["twin_tables"]}
    stiffness = [wc for r, wc in nodes.values() if r in ("stiffness", "fe_stiffness")]
    assert sorted(stiffness) == sorted({p.stiffness_key for p in [*plan.cases.values(), *plan.fe_twins.values()]})
    fe = {wc for r, wc in nodes.values() if r == "fe_stiffness"}
    assert fe == {p.stiffness_key for p in plan.fe_twins.values()}


def test_the_gathered_tables_do_not_depend_on_the_order_of_the_parts_keys(tmp_path, fe_parts, cfg):
    """The parts come to the gather in the order of their content keys, which hash the code: the TVMS
    rows and the comparison must not follow that order (by thickness)."""
    from coatgear import io
    from coatgear.stages.fe_validation import run_fe_validation_gather

    files = {}
    for t in (55.0, 5.0):
        stats = pd.DataFrame([{"thickness_um": t, "E_c_GPa": E, **{f"{m}_{s}_N_per_m": 3e8 * (1 + E / 1e4 + t / 1e5)
                                                                   for m in ("fe", "builtin")
                                                                   for s in ("mean", "p2p", "single_max")}}
                              for E in (105.0, 210.0)])
        tvms = pd.DataFrame({"mesh_phase": [0.0, 0.5], "k_mesh_N_per_m": [t, 2 * t], "thickness_um": t})
        files[t] = (io.write_table(tvms, tmp_path / f"tvms{t:g}.parquet"), io.write_table(stats, tmp_path / f"s{t:g}.parquet"))
    out = []
    for order in ((55.0, 5.0), (5.0, 55.0)):
        d = tmp_path / "-".join(f"{t:g}" for t in order)
        d.mkdir()
        run_fe_validation_gather([fe_parts[t] for t in order], cfg["fe_validation"], [files[t][0] for t in order],
                                 [files[t][1] for t in order], d / "c.parquet", d / "t.parquet", d / "b.parquet")
        out.append([io.read_table(d / f)[0] for f in ("c.parquet", "t.parquet")])
    assert out[0][0].equals(out[1][0]) and out[0][1].equals(out[1][1])
    assert out[0][1]["thickness_um"].tolist() == [5.0, 5.0, 55.0, 55.0]
