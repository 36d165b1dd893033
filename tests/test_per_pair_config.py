"""dynamics.mesh_model in the config: schema, conversion to SI, content keys and plan-time checks."""

import copy
import re

import pytest

from coatgear.config import ConfigError, plan_workflow, validate_config

RELIEVED = {"tip_rounding_radius_mm": 0.2,
            "tip_relief": {"amount_um": 10, "shape": "linear", "start": {"length_mm": 3.0}}}


def _paper_cfg():
    from coatgear.config import load_config
    from coatgear.config.codehash import PACKAGE_DIR

    return load_config(PACKAGE_DIR.parents[1] / "config" / "config.yaml")


def _plan(change):
    c = copy.deepcopy(_paper_cfg())
    change(c)
    return plan_workflow(validate_config(c))


def _per_pair(case, **dyn):
    def change(c):
        c["cases"][case]["dynamics"] = {"mesh_model": "per_pair", **dyn}
    return change


def test_the_paper_cases_keep_their_keys():
    """Absent, or written as paper, the mesh model leaves the dynamics parameters (hence the keys) as they were."""
    base = _plan(lambda c: None)
    paper = {n: p for n, p in base.cases.items() if not n.startswith("modified_")}  # the pair as made is per_pair
    assert sorted(paper) == ["soft", "stiff", "uncoated"]
    assert all("mesh_model" not in p.dynamics_params["dynamics"] for p in paper.values())
    explicit = _plan(lambda c: c["dynamics"].update(mesh_model="paper", per_pair_sine_ste=True))
    for name, plan in paper.items():
        assert explicit.cases[name].dynamics_key == plan.dynamics_key
        assert explicit.cases[name].analysis_key == plan.analysis_key
    assert any("per_pair_sine_ste=true: applies only with dynamics.mesh_model=per_pair" in w for w in explicit.warnings)


def test_per_pair_case_converts_with_its_modifications():
    from coatgear.config.convert_dynamics import dynamics_params
    from coatgear.tooth_modifications import TipRounding

    def change(c):
        _per_pair("stiff")(c)
        c["cases"]["stiff"]["gear_pair"] = {"modifications": {"pinion": RELIEVED, "gear": RELIEVED}}
    plans = _plan(change)
    stiff = plans.cases["stiff"]
    dyn = stiff.dynamics_params
    assert dyn["dynamics"]["mesh_model"] == "per_pair"
    assert "ste_amplitude_um" not in dyn["dynamics"]  # no sine STE: its keys do not key the run
    params = dynamics_params(dyn["operating"], dyn["dynamics"], dyn["gear_pair"])
    assert params.mesh_model == "per_pair" and not params.sine_ste and params.ste_amplitude_m == 0.0
    assert params.modifications.pinion.tip_edge == TipRounding(0.2e-3)
    assert params.modifications.gear.tip_relief.amount_m == pytest.approx(10e-6, rel=1e-15)
    assert stiff.dynamics_key != _plan(lambda c: None).cases["stiff"].dynamics_key
    # the table is the sharp pair's: said once, as a warning
    assert any(w.startswith("cases.stiff.gear_pair.modifications: the built-in stiffness table is the sharp pair's")
               for w in plans.warnings)
    # the STE amplitude does not matter without per_pair_sine_ste: same key, and a warning where the case sets it
    other = _plan(lambda c: (change(c), c["cases"]["stiff"]["dynamics"].update(ste_amplitude_um=3.0)))
    assert other.cases["stiff"].dynamics_key == stiff.dynamics_key
    assert any(re.match(r"cases\.stiff\.dynamics\.ste_amplitude_um=3: the per-pair mesh model has no sine STE", w)
               for w in other.warnings)
    sine = _plan(_per_pair("stiff", per_pair_sine_ste=True)).cases["stiff"].dynamics_params["dynamics"]
    assert sine["per_pair_sine_ste"] is True and sine["ste_amplitude_um"] == 10.0
    sine_params = dynamics_params({**dyn["operating"]}, sine, {})
    assert sine_params.sine_ste and sine_params.ste_amplitude_m == pytest.approx(10e-6, rel=1e-15)
    assert sine_params.modifications.is_unmodified


def test_paper_model_with_modifications_warns_that_it_ignores_them():
    plans = _plan(lambda c: c["cases"]["soft"].update(gear_pair={"modifications": {"pinion": RELIEVED}}))
    assert any(w.startswith("cases.soft.gear_pair.modifications: ") and "the paper's mesh model ignores them" in w
               for w in plans.warnings)


def test_an_unknown_mesh_model_is_refused():
    with pytest.raises(ConfigError, match=r"cases\.soft\.dynamics\.mesh_model: 'pairs' is not one of"):
        _plan(lambda c: c["cases"]["soft"].update(dynamics={"mesh_model": "pairs"}))


def test_modifications_the_per_pair_model_cannot_carry_are_refused_at_plan_time(paper_geometry):
    """More kinks than the per-pair model takes (a deviation table of 60 nodes on each gear), named by path."""
    g = paper_geometry
    import numpy as np

    def table(rho_lo, rho_hi, r_b):
        roll = np.rad2deg(np.linspace(rho_lo, rho_hi, 60) / r_b)
        return {"roll_angle_deg": [float(v) for v in roll], "deviation_um": [float(v) for v in 0.5 * np.sin(roll)]}

    mods = {"pinion": {"deviation": table(0.999 * g.s_start_m, 1.001 * g.s_end_m, g.base_radius_pinion_m)},
            "gear": {"deviation": table(0.999 * (g.loa_length_m - g.s_end_m), 1.001 * (g.loa_length_m - g.s_start_m),
                                        g.base_radius_gear_m)}}

    def change(c):
        _per_pair("soft")(c)
        c["cases"]["soft"]["gear_pair"] = {"modifications": mods}
    with pytest.raises(ConfigError) as err:
        _plan(change)
    assert re.search(r"cases\.soft\.gear_pair\.modifications=\{.*\}: with dynamics\.mesh_model=per_pair, put \d+ kinks "
                     r".* the per-pair dynamics takes at most 56", str(err.value)), str(err.value)
    # the paper model takes them (they enter the LTCA only)
    _plan(lambda c: c["cases"]["soft"].update(gear_pair={"modifications": mods}))


def test_per_pair_with_the_fe_stiffness_of_a_modified_pair_is_planned():
    """The FE table of a modified pair carries each pair's own stiffness (docs/fe.md §1), so the per-pair
    dynamics may take it; planning says which table and which separation enter."""
    def change(c):
        _per_pair("soft")(c)
        c["cases"]["soft"]["gear_pair"] = {"modifications": {"pinion": RELIEVED, "gear": RELIEVED}}
        c["cases"]["soft"]["stiffness"] = {"model": "fe"}
    plan = _plan(change)
    assert plan.cases["soft"].stiffness_params["stiffness"]["model"] == "fe"
    assert any(w.startswith("cases.soft.gear_pair.modifications: the FE table carries each pair's own stiffness")
               for w in plan.warnings), plan.warnings
