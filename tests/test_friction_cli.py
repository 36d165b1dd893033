"""`coatgear run --friction-model` (derived cases as `--friction` makes them) and the DLC example config
(config/examples/dlc_friction.yaml) planned and run through the API."""

import copy

import numpy as np
import pytest

from checks import fake_snakemake_runs

from coatgear import api, cli
from coatgear.api import derive_case, parse_case_name
from coatgear.config import codehash, plan_workflow, validate_config
from coatgear.config.schema import read_yaml

ROOT = codehash.PACKAGE_DIR.parents[1]
EXAMPLE = ROOT / "config" / "examples" / "dlc_friction.yaml"
OIL = {"lubricant": {"viscosity_mPa_s": 23.2}, "roughness_um": 0.4}


def test_derive_case_with_a_friction_model():
    cfg = {"cases": {"soft": {"label": "E_c = 105 GPa", "coating": {"E_GPa": 105.0}}}}
    name, entry = derive_case(cfg, "soft", friction_model="xu2007")
    assert name == "soft@xu2007"
    assert entry["dynamics"] == {"friction": {"model": "xu2007"}}  # the lubricant: the config's block
    assert entry["label"] == "E_c = 105 GPa, friction xu2007"
    assert parse_case_name(name) == ("soft", {"friction_model": "xu2007"})
    assert derive_case(cfg, name) == (name, entry)
    name, entry = derive_case(cfg, "soft", friction_model="benedict_kelley", viscosity_mPa_s=23.2, roughness_um=0.4,
                              rpm=3000)
    assert name == "soft@3000rpm,benedict_kelley,23.2mPas,0.4umrough"  # OVERRIDE_TAGS order
    assert entry["dynamics"]["friction"] == {"model": "benedict_kelley", **OIL}
    assert derive_case(cfg, name) == (name, entry)
    with pytest.raises(Exception, match="friction model"):
        parse_case_name("soft@magic")


def test_a_friction_model_derived_case_has_the_keys_of_the_same_physics_in_the_config():
    cfg = read_yaml(ROOT / "config" / "config.yaml")
    cfg["dynamics"]["friction"] = {"model": "constant", **OIL}  # the lubricant for every case, today's μ
    name, entry = derive_case(cfg, "stiff", friction_model="xu2007")
    written = copy.deepcopy(cfg)
    written["cases"]["stiff_xu"] = {"label": "x", "coating": {"E_GPa": 420.0},
                                    "dynamics": {"friction": {"model": "xu2007"}}}
    written["cases"][name] = entry
    plan = plan_workflow(validate_config(written))
    a, b = plan.cases[name], plan.cases["stiff_xu"]
    assert (a.stiffness_key, a.dynamics_key) == (b.stiffness_key, b.dynamics_key)
    assert a.dynamics_key != plan.cases["stiff"].dynamics_key
    # constant is the configured case itself
    n2, e2 = derive_case(cfg, "stiff", friction_model="constant")
    written["cases"][n2] = e2
    plan = plan_workflow(validate_config(written))
    assert plan.cases[n2].dynamics_key == plan.cases["stiff"].dynamics_key


def _fake_run(tmp_path, monkeypatch, config):
    return fake_snakemake_runs(tmp_path, monkeypatch, cli, config)


def test_run_friction_model_flag_derives_the_case(tmp_path, monkeypatch, capsys):
    calls = _fake_run(tmp_path, monkeypatch, {"cases": {"uncoated": {"label": "uncoated", "coating": {"E_GPa": 210.0}}}})
    assert cli.main(["run", "uncoated", "--friction-model", "xu2007", "--viscosity-mPa-s", "23.2",
                     "--roughness-um", "0.4"]) == 0
    capsys.readouterr()
    assert calls[0] == {"cases": {"uncoated@xu2007,23.2mPas,0.4umrough": {
        "label": "uncoated, friction xu2007, η₀ = 23.2 mPa s, S = 0.4 µm", "coating": {"E_GPa": 210.0},
        "dynamics": {"friction": {"model": "xu2007", **OIL}}}}}
    # no lubricant anywhere: one line naming the option
    assert cli.main(["run", "uncoated", "--friction-model", "benedict_kelley", "--roughness-um", "0.4", "-n"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("coatgear: run: --viscosity-mPa-s (case uncoated@benedict_kelley,0.4umrough): "
                          "model benedict_kelley needs it"), err
    assert cli.main(["run", "uncoated", "--friction-model", "xu2007", "--viscosity-mPa-s", "23", "--roughness-um",
                     "1.5", "-n"]) == 2
    assert capsys.readouterr().err == ("coatgear: run: --roughness-um (case uncoated@xu2007,23mPas,1.5umrough): 1.5 is "
                                       "greater than the maximum of 1.2 (value: 1.5)\n")
    with pytest.raises(SystemExit):
        cli.main(["run", "uncoated", "--friction-model", "magic"])


def test_run_friction_model_takes_the_lubricant_from_the_config(tmp_path, monkeypatch, capsys):
    calls = _fake_run(tmp_path, monkeypatch, {"dynamics": {"friction": {"model": "constant", **OIL}},
                                              "cases": {"stiff": {"label": "stiff", "coating": {"E_GPa": 420.0}}},
                                              "reference_case": "stiff"})
    assert cli.main(["run", "stiff", "--friction-model", "benedict_kelley"]) == 0
    assert calls[0]["cases"]["stiff@benedict_kelley"]["dynamics"] == {"friction": {"model": "benedict_kelley"}}


def test_dlc_example_is_valid_and_not_in_the_shipped_config():
    cfg = validate_config(read_yaml(EXAMPLE))
    plan = plan_workflow(cfg)
    dlc = plan.cases["dlc"].dynamics_params["dynamics"]["friction"]
    steel = plan.cases["steel"].dynamics_params["dynamics"]["friction"]
    assert dlc["model"] == steel["model"] == "xu2007" and dlc["coating_factor"] == 0.7
    assert "coating_factor" not in steel  # the uncoated pair: the same oil, no factor
    assert {k: v for k, v in dlc.items() if k != "coating_factor"} == steel
    shipped = read_yaml(ROOT / "config" / "config.yaml")
    assert "dlc" not in shipped["cases"] and "friction" not in shipped.get("dynamics", {})


@pytest.mark.extended
def test_dlc_example_runs_the_whole_case_through_the_api():
    """api.run_case: stiffness, dynamics, the orbit with its uncertainty, analysis (about a minute on a cold cache)."""
    out = {}
    for case in ("steel", "dlc"):
        r = api.run_case(EXAMPLE, case, solver={"span_mesh_periods": 40, "samples_per_mesh_period": 64})
        assert r.meta["params"]["friction"]["model"] == "xu2007"
        out[case] = r
    p_steel = float(out["steel"].metrics.friction_power_W.iloc[0])
    p_dlc = float(out["dlc"].metrics.friction_power_W.iloc[0])
    assert 0.0 < p_dlc < 0.8 * p_steel
