"""``dynamics.friction``: schema, plan-time checks, conversion, and the keys it must not move."""

import copy

import pytest

from coatgear.config import ConfigError, codehash, plan_workflow, validate_config
from coatgear.config.convert_friction import friction_settings
from coatgear.config.schema import read_yaml

REPO_CONFIG = codehash.PACKAGE_DIR.parents[1] / "config" / "config.yaml"
XU = {"model": "xu2007", "roughness_um": 0.3, "lubricant": {"viscosity_mPa_s": 22.0}}


@pytest.fixture(scope="module")
def raw():
    return read_yaml(REPO_CONFIG)


def all_keys(plan):
    out = {n: (p.stiffness_key, p.dynamics_key, p.analysis_key) for n, p in plan.cases.items()}
    for section, sweeps in plan.sweeps.items():
        out[section] = (sorted(sweeps.batches), sorted(sweeps.continuation_jobs))
    return out


def problems(raw, edit):
    c = copy.deepcopy(raw)
    edit(c)
    with pytest.raises(ConfigError) as exc:
        plan_workflow(validate_config(c))
    return str(exc.value).removeprefix("invalid configuration:\n  ").split("\n  ")


def test_shipped_config_has_no_friction_block_and_constant_mu(raw):
    cfg = validate_config(copy.deepcopy(raw))
    assert "friction" not in cfg["dynamics"]  # no default: the paper's cases are untouched
    assert cfg["dynamics"]["friction_coefficient"] == 0.067
    for plan in plan_workflow(cfg).cases.values():
        assert "friction" not in plan.dynamics_params["dynamics"]


def test_writing_the_constant_model_moves_no_key(raw):
    # the same physics as the shipped config: every case, sweep batch and continuation run keeps its key
    before = all_keys(plan_workflow(validate_config(copy.deepcopy(raw))))
    for edit in (lambda c: c["dynamics"].update(friction={"model": "constant"}),
                 lambda c: c["cases"]["stiff"].setdefault("dynamics", {}).update(friction={"model": "constant"})):
        c = copy.deepcopy(raw)
        edit(c)
        assert all_keys(plan_workflow(validate_config(c))) == before


def test_a_sweep_point_takes_the_coating_factor_of_its_own_coating(raw):
    # an uncoated case ignores its coating factor, so its keys stay; the coating map's points from it are
    # coated except at E_c = E_s, and take the factor there as a coated case would (sweep_spec.point_case)
    before = all_keys(plan_workflow(validate_config(copy.deepcopy(raw))))
    c = copy.deepcopy(raw)
    c["cases"]["uncoated"].setdefault("dynamics", {}).update(friction={"model": "constant", "coating_factor": 0.5})
    plan = plan_workflow(validate_config(c))
    after = all_keys(plan)
    assert {n: after[n] for n in plan.cases} == {n: before[n] for n in plan.cases}
    sweeps = plan.sweeps["sweeps"]
    mu = {}
    for chunk in sweeps.chunks["coating_map"]:
        for (_, _, e_c, _), point in zip(chunk["labels"], sweeps.batches[chunk["batch"]].points):
            mu[e_c] = point["dynamics"]["dynamics"]["friction_coefficient"]
    assert mu[210.0] == 0.067
    assert {e: m for e, m in mu.items() if e != 210.0} == {e: 0.067 * 0.5 for e in mu if e != 210.0}


@pytest.mark.parametrize("friction, path, words", [
    ({"model": "magic"}, "dynamics.friction.model", "'magic' is not one of"),
    ({"model": "xu2007", "roughness_um": 0.3}, "dynamics.friction.lubricant.viscosity_mPa_s", "model xu2007 needs it"),
    ({"model": "benedict_kelley", "lubricant": {"viscosity_mPa_s": 22}}, "dynamics.friction.roughness_um",
     "model benedict_kelley needs it"),
    ({**XU, "lubricant": {"viscosity_mPa_s": 0}}, "dynamics.friction.lubricant.viscosity_mPa_s", "minimum of 0"),
    ({**XU, "roughness_um": -0.1}, "dynamics.friction.roughness_um", "-0.1"),
    ({**XU, "roughness_um": 1.3}, "dynamics.friction.roughness_um", "1.3"),
    ({}, "dynamics.friction.model", "missing; a friction block names its model: constant, benedict_kelley, xu2007"),
    ({"roughness_um": 0.3}, "dynamics.friction.model", "missing"),
])
def test_bad_friction_input_is_one_line_naming_the_path(raw, friction, path, words):
    found = problems(raw, lambda c: c["dynamics"].update(friction=friction))
    assert len(found) == 1 and found[0].startswith((path + ":", path + "="))
    assert words in found[0]


@pytest.mark.parametrize("model", ["benedict_kelley", "xu2007"])
def test_a_lubricated_model_is_planned_with_the_coating_factor_where_it_applies(raw, model):
    c = copy.deepcopy(raw)
    c["dynamics"]["friction"] = {**XU, "model": model, "coating_factor": 0.7}
    plan = plan_workflow(validate_config(c))
    estar = 210.0 / (2 * (1 - 0.3**2))  # GPa: two steel flanks (the substrate's)
    for name, case in plan.cases.items():
        friction = case.dynamics_params["dynamics"]["friction"]
        assert friction["model"] == model and friction["contact_modulus_GPa"] == pytest.approx(estar, rel=1e-15)
        # the factor only on the coated pairs: the uncoated case's block is the steel pair's
        uncoated = case.resolved["coating"]["E_GPa"] == case.resolved["substrate"]["E_GPa"]
        assert friction.get("coating_factor") == (None if uncoated else 0.7), name
    before = all_keys(plan_workflow(validate_config(copy.deepcopy(raw))))
    assert all(all_keys(plan)[n][1] != before[n][1] for n in plan.cases)  # a new physics: new dynamics keys
    assert all(all_keys(plan)[n][0] == before[n][0] for n in plan.cases)  # the same stiffness


@pytest.mark.parametrize("model", ["benedict_kelley", "xu2007"])
def test_a_lubricated_model_with_the_per_pair_mesh_model_plans(raw, model):
    """No longer refused: the per-pair kernel evaluates the lubricated μ per pair (docs/friction.md)."""
    from coatgear.config.convert_dynamics import dynamics_params

    c = copy.deepcopy(raw)
    c["cases"]["stiff"].setdefault("dynamics", {}).update(mesh_model="per_pair",
                                                          friction={**XU, "model": model, "coating_factor": 0.7})
    plan = plan_workflow(validate_config(c)).cases["stiff"]
    dyn = plan.dynamics_params
    params = dynamics_params(dyn["operating"], dyn["dynamics"], dyn["gear_pair"])
    assert params.mesh_model == "per_pair" and params.lubricated and params.friction.model == model
    assert params.friction.coating_factor == 0.7 and params.contact_modulus_Pa > 0.0


def test_a_constant_model_with_a_coating_factor_is_that_friction_coefficient(raw):
    c = copy.deepcopy(raw)
    c["cases"]["stiff"].setdefault("dynamics", {}).update(friction={"model": "constant", "coating_factor": 0.5})
    c["cases"]["stiff_half"] = {"label": "x", "coating": {"E_GPa": 420.0},
                                "dynamics": {"friction_coefficient": 0.067 * 0.5}}
    plan = plan_workflow(validate_config(c))
    assert "friction" not in plan.cases["stiff"].dynamics_params["dynamics"]
    assert plan.cases["stiff"].dynamics_key == plan.cases["stiff_half"].dynamics_key


def test_conversion_to_si():
    dyn = {"friction_coefficient": 0.05, "friction": {**XU, "coating_factor": 0.6}}
    s = friction_settings(dyn, coated=True)
    assert (s.model, s.mu0, s.coating_factor) == ("xu2007", 0.05, 0.6)
    assert s.viscosity_Pa_s == pytest.approx(0.022, rel=1e-15) and s.roughness_m == pytest.approx(0.3e-6, rel=1e-15)
    assert friction_settings(dyn, coated=False).coating_factor == 1.0
    bare = friction_settings({"friction_coefficient": 0.067}, coated=True)
    assert (bare.model, bare.mu0, bare.coating_factor) == ("constant", 0.067, 1.0)


def test_check_names_a_missing_lubricant_in_one_line(raw, tmp_path, capsys):
    import yaml

    from coatgear import cli

    c = copy.deepcopy(raw)
    c["dynamics"]["friction"] = {"model": "xu2007", "roughness_um": 0.3}
    path = tmp_path / "xu.yaml"
    path.write_text(yaml.safe_dump(c))
    assert cli.main(["check", str(path)]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and "dynamics.friction.lubricant.viscosity_mPa_s: model xu2007 needs it" in err[0]
    c["dynamics"]["friction"] = XU
    path.write_text(yaml.safe_dump(c))
    assert cli.main(["check", str(path)]) == 0
