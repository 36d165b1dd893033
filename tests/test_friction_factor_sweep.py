"""A sweep point's friction resolved for its own coating, the sweep over a friction model's coating factor (the
sweep `friction_lubricated` of sweeps_full), its plan-time checks, its answer "modulus or friction" and its
figures (docs/friction.md, *Modulus or friction: a lubricated model*)."""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from coatgear.config import ConfigError, read_yaml, validate_config
from coatgear.config import plan_workflow as _plan_workflow
from coatgear.config.sweep_spec import bound_problem, parameter_of, point_case

REPO = Path(__file__).resolve().parents[1]
CONFIG = REPO / "config" / "config.yaml"
OIL = {"model": "xu2007", "lubricant": {"viscosity_mPa_s": 23.2}, "roughness_um": 0.4}


def plan_workflow(cfg):
    return _plan_workflow(validate_config(cfg))


@pytest.fixture(scope="module")
def raw():
    return read_yaml(CONFIG)


def _with_sweep(raw, **spec) -> dict:
    cfg = copy.deepcopy(raw)
    cfg["sweeps"] = {"k": {"parameter": "friction_coating_factor", "values": [0.6, 1.0], "cases": ["uncoated", "stiff"],
                           "span_mesh_periods": 40, "transient_mesh_periods": 20, **spec}}
    cfg.pop("sweeps_full")
    return cfg


def _points_of(plan, name="k", section="sweeps"):
    sp = plan.sweeps[section]
    return [(c["case"], label[2], p) for c in sp.chunks[name] for label, p in zip(c["labels"],
                                                                                   sp.batches[c["batch"]].points)]


# --------------------------------------------------------------------------- planning
def test_the_shipped_lubricated_sweep_sets_the_factor_of_coated_points_only(raw):
    plan = plan_workflow(copy.deepcopy(raw))
    points = _points_of(plan, "friction_lubricated", "sweeps_full")
    uncoated = [p for case, _, p in points if case == "uncoated"]
    assert len({p["key"] for p in uncoated}) == 1  # the factor does not apply: one physics at every value
    for case, value, p in points:
        friction = p["dynamics"]["dynamics"]["friction"]
        assert friction["model"] == "xu2007" and friction["lubricant"] == {"viscosity_mPa_s": 23.2}
        assert friction["contact_modulus_GPa"] == pytest.approx(210.0 / (2 * (1 - 0.3 ** 2)))
        assert friction.get("coating_factor", 1.0) == (1.0 if case == "uncoated" else value)
    stiff = {value: p["key"] for case, value, p in points if case == "stiff"}
    assert len(set(stiff.values())) == len(stiff) == 7
    # a factor of 1 is no factor: the block as a coated case without one would have it
    at_one = [p for case, value, p in points if case == "stiff" and value == 1.0][0]
    assert "coating_factor" not in at_one["dynamics"]["dynamics"]["friction"]


def test_the_sweeps_friction_block_does_not_touch_the_cases_or_other_sweeps(raw):
    base = plan_workflow(copy.deepcopy(raw))
    cfg = copy.deepcopy(raw)
    cfg["sweeps"]["k"] = _with_sweep(raw, friction=OIL)["sweeps"]["k"]
    plan = plan_workflow(cfg)
    for name, case in plan.cases.items():
        assert (case.dynamics_key, case.resolved) == (base.cases[name].dynamics_key, base.cases[name].resolved)
    assert plan.sweeps["sweeps_full"].batches.keys() == base.sweeps["sweeps_full"].batches.keys()
    new = {b.key for chunk in plan.sweeps["sweeps"].chunks["k"] for b in [plan.sweeps["sweeps"].batches[chunk["batch"]]]}
    assert set(plan.sweeps["sweeps"].batches) - new == set(base.sweeps["sweeps"].batches)


def test_point_case_resolves_a_lubricated_cases_factor_for_each_coating(raw):
    cfg = copy.deepcopy(raw)
    cfg["dynamics"]["friction"] = {**OIL, "coating_factor": 0.7}
    plan = plan_workflow(cfg)
    uncoated = plan.cases["uncoated"]
    assert "coating_factor" not in uncoated.resolved["dynamics"]["friction"]  # the case drops it
    coated = point_case(uncoated.resolved, uncoated.friction_source, [("coating_E_GPa", 420.0)])
    assert coated["dynamics"]["friction"]["coating_factor"] == 0.7  # the point is coated: it applies
    again = point_case(uncoated.resolved, uncoated.friction_source, [("coating_E_GPa", 210.0)])
    assert again["dynamics"] == uncoated.resolved["dynamics"]  # E_c = E_s: the case itself
    assert parameter_of(coated, "friction_coating_factor") == 0.7 and parameter_of(again, "friction_coating_factor") == 1
    set_factor = point_case(plan.cases["stiff"].resolved, plan.cases["stiff"].friction_source,
                            [("friction_coating_factor", 0.5)])
    assert set_factor["dynamics"]["friction"]["coating_factor"] == 0.5
    assert plan.cases["stiff"].resolved["dynamics"]["friction"]["coating_factor"] == 0.7  # the case is untouched


def test_a_constant_model_with_a_factor_scales_the_coated_points_mu(raw):
    cfg = _with_sweep(raw, friction={"model": "constant", "coating_factor": 0.5}, values=[0.4, 1.0])
    mu = {(case, value): p["dynamics"]["dynamics"]["friction_coefficient"] for case, value, p in
          _points_of(plan_workflow(cfg))}
    assert mu == {("uncoated", 0.4): 0.067, ("uncoated", 1.0): 0.067, ("stiff", 0.4): pytest.approx(0.067 * 0.4),
                  ("stiff", 1.0): 0.067}


def test_a_factor_sweep_without_a_friction_block_is_refused_naming_the_sweep(raw):
    with pytest.raises(ConfigError) as err:
        plan_workflow(_with_sweep(raw))
    assert ("sweeps.k.parameter=friction_coating_factor: case 'uncoated' has no dynamics.friction block to set "
            "coating_factor in; give the sweep one (sweeps.k.friction) or the case") in str(err.value)


@pytest.mark.parametrize("friction, path, words", [
    ({"model": "xu2007", "roughness_um": 0.4}, "sweeps.k.friction.lubricant.viscosity_mPa_s", "model xu2007 needs it"),
    ({**OIL, "roughness_um": -1.0}, "sweeps.k.friction.roughness_um", ""),
    ({"model": "magic"}, "sweeps.k.friction.model", "'magic' is not one of"),
])
def test_a_bad_sweep_friction_block_is_refused_naming_its_path(raw, friction, path, words):
    with pytest.raises(ConfigError) as err:
        plan_workflow(_with_sweep(raw, friction=friction))
    assert path in str(err.value) and words in str(err.value)


def test_a_swept_factor_outside_the_keys_range_is_refused(raw):
    assert bound_problem("friction_coating_factor", 2.0) is None
    assert bound_problem("friction_coating_factor", 0.0) == "must be > 0 (as dynamics.friction.coating_factor of a case)"
    with pytest.raises(ConfigError, match=r"sweeps.k: point 1 friction_coating_factor = 2.5: must be <= 2"):
        plan_workflow(_with_sweep(raw, friction=OIL, values=[2.5]))


# --------------------------------------------------------------------------- the sweep stage
def test_a_batch_computes_one_physics_once(monkeypatch, tmp_path):
    from coatgear.stages import sweep as stage

    calls = []

    def run_point(table, geom, point, y0):
        calls.append(point["key"])
        row = {"mesh_frequency_Hz": 400.0, "delta_m_p2p": 1e-6, "periodicity": "period-1", "value": len(calls)}
        return row, pd.DataFrame({"point_key": [point["key"]], "n": [0], "delta_m": [0.0],
                                  "delta_dot_m_per_s": [0.0]}), np.zeros(10)

    monkeypatch.setattr(stage, "run_point", run_point)
    monkeypatch.setattr(stage, "stiffness_table", lambda params, base_dir: (None,))
    monkeypatch.setattr(stage, "mesh_geometry", lambda spec: None)
    monkeypatch.setattr(stage, "gear_pair_spec", lambda gp: None)
    point = {"stiffness_params": {"a": 1}, "dynamics": {"gear_pair": {}}}
    batch = {"key": "b", "continued": False,
             "points": [{**point, "key": "same"}, {**point, "key": "other"}, {**point, "key": "same"}]}
    stage.run_batch(batch, None, tmp_path / "p.parquet", tmp_path / "q.parquet")
    from coatgear import io

    rows, _ = io.read_table(tmp_path / "p.parquet")
    assert calls == ["same", "other"]
    assert rows["value"].tolist() == [1, 2, 1] and rows["point"].tolist() == [0, 1, 2]


# --------------------------------------------------------------------------- the answer
def _factor_points(spread: float = 0.0):
    """A coating-factor sweep's tables: the stiff pair's δ p2p falls 1.6 % with the modulus and rises with the
    friction level (+0.75 % from 1 to 0.6), x_p falls in proportion to μ; the uncoated pair does not move."""
    rows, sec = [], []
    for case in ("uncoated", "stiff"):
        for f in (0.4, 0.6, 0.8, 1.0):
            k = 1.0 if case == "uncoated" else f
            d = 7.9e-6 * (1.0 if case == "uncoated" else (1 - 0.016) * (1 + 0.01875 * (1 - f)))
            rows.append({"case": case, "value": f, "direction": "none", "parameter": "friction_coating_factor",
                         "sweep": "k", "x_p_m_p2p": 1e-7 * k, "delta_m_p2p": d, "y_p_m_p2p": 2.3e-7,
                         "dynamic_factor": 1.67 * (1 + (0.0068 if case == "stiff" else 0.0)),
                         "friction_power_W": 95.6 * k, "friction_power_W_unc": 0.3, "friction_loss_percent": k})
            for n in range(5):
                sec.append({"case": case, "value": f, "n": n, "delta_m": 1e-6 + spread * d * (n == 4)})
    return pd.DataFrame(rows), pd.DataFrame(sec)


def test_the_factor_answer_gives_the_modulus_the_friction_and_the_coating_as_bought():
    from coatgear.report.friction import coating_friction_answer, coating_friction_html

    pts, sec = _factor_points()
    ans = coating_friction_answer(pts, sec, "uncoated", "stiff", 1e-6).set_index("column")
    d = ans.loc["delta_m_p2p"]
    assert d["modulus_change_pct"] == pytest.approx(-1.6)
    assert d["friction_change_pct"] == pytest.approx(100 * 0.984 * 0.0075)  # in % of the uncoated value
    assert d["coating_change_pct"] == pytest.approx(100 * (0.984 * 1.0075 - 1))
    assert d["modulus_change_pct_unc"] == pytest.approx(100 * 1e-6 * (1 + 0.984), rel=1e-9)  # rtol × each value
    assert d["larger"] == "modulus"
    assert ans.loc["x_p_m_p2p", "friction_change_pct"] == pytest.approx(-40.0)
    assert ans.loc["x_p_m_p2p", "larger"] == "friction"
    assert ans.loc["friction_power_W", "reference_value_unc"] == pytest.approx(0.3 + 95.6e-6)  # sampling + rtol
    html = coating_friction_html("k", ans.reset_index(), {"stiff": "E_c = 420 GPa"}, "uncoated", "stiff", "xu2007")
    assert 'id="friction-k"' in html and "xu2007" in html and "Bobzin" in html
    with pytest.raises(ValueError, match="no point at factor 1 or 0.6"):
        coating_friction_answer(pts[pts["value"] != 0.6], sec, "uncoated", "stiff", 1e-6)


def test_an_unsettled_point_widens_the_resolution_until_nothing_is_decided():
    from coatgear.report.friction import coating_friction_answer, settle_resolution

    pts, sec = _factor_points(spread=0.05)  # Poincaré samples 5 % of δ p2p apart
    assert settle_resolution(sec, "stiff", 0.6, float(pts["delta_m_p2p"].iloc[5])) == pytest.approx(0.05)
    assert np.isnan(settle_resolution(sec, "stiff", 0.5, 1e-6))  # no such point
    ans = coating_friction_answer(pts, sec, "uncoated", "stiff", 1e-6).set_index("column")
    assert ans.loc["delta_m_p2p", "larger"] == "neither (within their resolutions)"


# --------------------------------------------------------------------------- figures
def test_the_factor_sweep_draws_the_friction_figures(tmp_path):
    from coatgear.figures.catalog import sweep_figures
    from coatgear.figures.sweeps import friction_bar_rows, friction_bars, friction_response

    spec = {"parameter": "friction_coating_factor", "cases": ["uncoated", "stiff"], "values": [0.6, 1.0]}
    kinds = [f.kind for f, _, _ in sweep_figures("k", spec)]
    assert "friction" in kinds and "friction_bars" in kinds
    assert "friction_bars" not in [f.kind for f, _, _ in sweep_figures("k", {**spec, "values": [0.5, 1.0]})]
    pts, _ = _factor_points()
    table, names, _ = friction_bar_rows(pts, "uncoated", "stiff", {"stiff": "E_c = 420 GPa"})
    assert table["row"].tolist() == ["uncoated@1", "stiff@1", "stiff@0.6"]
    assert names == ["uncoated, steel friction", "420 GPa, factor 1", "420 GPa, factor 0.6 (DLC-like)"]
    for draw in (lambda s: friction_response(pts, s), lambda s: friction_bars(pts, s, "uncoated", "stiff")):
        paths = draw(tmp_path / str(len(list(tmp_path.iterdir()))))
        assert {p.suffix for p in paths} == {".png", ".svg"} and all(p.stat().st_size > 1000 for p in paths)
    with pytest.raises(ValueError, match="no point of case 'stiff' at friction_coating_factor = 0.6"):
        friction_bar_rows(pts[pts["value"] != 0.6], "uncoated", "stiff")
