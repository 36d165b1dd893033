"""Configuration validation and the content keys of the stages."""

import copy
import shutil

import pytest

from coatgear.config import ConfigError, codehash, load_config, plan_cases, validate_config
from coatgear.config.codehash import STAGE_MODULES, source_hash

REPO_CONFIG = codehash.PACKAGE_DIR.parents[1] / "config" / "config.yaml"


@pytest.fixture(scope="module")
def cfg():
    return load_config(REPO_CONFIG)


def test_paper_config_resolves_with_defaults(cfg):
    assert cfg["dynamics"]["mass_pinion_kg"] == 0.676  # filled from the schema
    plans = plan_cases(cfg)
    assert sorted(plans) == ["modified_soft", "modified_stiff", "modified_uncoated", "soft", "stiff", "uncoated"]
    assert plans["soft"].resolved["coating"]["E_GPa"] == 105.0
    assert plans["soft"].resolved["operating"] == plans["stiff"].resolved["operating"]
    assert len({p.dynamics_key for p in plans.values()}) == 6
    # the pair as made: the paper's pair with tip roundings and relief, in the per-pair mesh model
    made = plans["modified_stiff"].resolved
    assert made["dynamics"]["mesh_model"] == "per_pair" and "mesh_model" not in plans["stiff"].resolved["dynamics"]
    assert made["gear_pair"]["modifications"]["pinion"]["tip_rounding_radius_mm"] == 0.2
    assert {k: v for k, v in made["gear_pair"].items() if k != "modifications"} == plans["stiff"].resolved["gear_pair"]


def test_keys_ignore_names_and_irrelevant_parameters(cfg):
    c = copy.deepcopy(cfg)
    c["cases"]["renamed"] = c["cases"].pop("uncoated")
    c["cases"]["thin_uncoated"] = {"coating": {"E_GPa": 210.0, "thickness_um": 5.0}}
    plans = plan_cases(c)
    base = plan_cases(cfg)["uncoated"]
    assert plans["renamed"].analysis_key == base.analysis_key
    # E_c = E_s: the coating thickness cannot matter, so it shares the uncoated key
    assert plans["thin_uncoated"].stiffness_key == base.stiffness_key


def test_dynamic_change_keeps_the_stiffness_key(cfg):
    c = copy.deepcopy(cfg)
    c["cases"]["soft"]["dynamics"] = {"damping_ratio": 0.1}
    a, b = plan_cases(cfg)["soft"], plan_cases(c)["soft"]
    assert a.stiffness_key == b.stiffness_key and a.dynamics_key != b.dynamics_key


def test_every_error_is_listed():
    bad = {"dynamics": {"friction_coefficient": -1}, "solver": {"rtol": "tight"},
           "cases": {"a": {"coating": {"E_GPa": 0}}, "b": {"operating": {"speed_rpm": 3000}}}}
    with pytest.raises(ConfigError) as err:
        validate_config(bad)
    text = str(err.value)
    for field in ("dynamics.friction_coefficient", "solver.rtol", "cases.a.coating.E_GPa", "cases.b.operating",
                  "reference_case"):
        assert field in text
    assert "speed_rpm" in text and "-1" in text


def test_missing_table_file_names_the_case(cfg, tmp_path):
    c = copy.deepcopy(cfg)
    c["cases"]["fe"] = {"stiffness_table": {"path": "nowhere.csv"}}
    with pytest.raises(ConfigError, match=r"cases.fe.stiffness_table.path.*nowhere.csv"):
        plan_cases(c, tmp_path)


def _hashes_after_editing(tmp_path, monkeypatch, relative: str | None) -> dict:
    """Every stage's code hash in a copy of the package, after appending a comment to one file."""
    copy_dir = tmp_path / "coatgear"
    if not copy_dir.exists():
        shutil.copytree(codehash.PACKAGE_DIR, copy_dir, ignore=shutil.ignore_patterns("__pycache__"))
    monkeypatch.setattr(codehash, "PACKAGE_DIR", copy_dir)
    if relative:
        f = copy_dir / relative
        f.write_text(f.read_text() + "\n# changed\n")
    caches = (codehash.source_hash, codehash.direct_imports, codehash.module_file)
    for c in caches:
        c.cache_clear()
    try:
        return {s: source_hash(s) for s in STAGE_MODULES}
    finally:
        for c in caches:
            c.cache_clear()


@pytest.mark.parametrize("relative, expected", [
    ("report/claims.py", {"report", "series_speeds"}),  # the agreement criterion of the pair as made across speed
    ("figures/paper.py", {"figures", "continuation_figures", "fe_validation_figures", "ltca_figures",
                          "fe_stress_figures"}),  # the catalogue imports it
    ("figures/catalog_stresses.py", {"stresses_figures"}),  # the stress figures' own catalogue
    ("config/codehash.py", set()),  # the registry of stages is in no stage's closure
    ("dynamics/kernel.py", {"dynamics", "analysis", "sweep", "continuation", "stresses", "fe_twins", "series_speeds"}),  # analysis re-runs at rtol/10; the sweep stresses re-run a few periods; the FE twins on the refined FE table; the pair as made across speed
    ("stiffness/coating.py", {"stiffness", "sweep", "continuation", "fe_validation", "ltca", "stresses",
                              "series_speeds", "fe_stresses"}),  # the FE stresses' comparison: the analytic ones
    ("analysis/spectrum.py", {"analysis", "sweep", "fe_twins", "series_speeds"}),
    ("_version.py", set(STAGE_MODULES)),  # the version is written into every table
    ("__init__.py", set()),  # the front door shapes no bytes
    ("check_outputs.py", set()),
])
def test_code_hash_covers_exactly_the_imported_code(tmp_path, monkeypatch, relative, expected):
    before = _hashes_after_editing(tmp_path, monkeypatch, None)
    after = _hashes_after_editing(tmp_path, monkeypatch, relative)
    assert {s for s in before if before[s] != after[s]} == expected


def test_code_hash_excludes_the_test_oracle_and_the_example_writer():
    closure = {m for s in STAGE_MODULES for m in codehash.import_closure(STAGE_MODULES[s])}
    assert "coatgear.stages.stiffness" in closure and "coatgear.dynamics.kernel" in closure
    assert not any("reference" in m and "dynamics" in m for m in closure)
    assert "coatgear.stiffness.example_table" not in closure


def test_import_cache_gives_the_same_hashes(tmp_path, monkeypatch):
    expected = {s: source_hash(s) for s in STAGE_MODULES}
    monkeypatch.setenv("COATGEAR_CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(codehash, "_CACHE", None)
    for _ in range(2):  # the first run fills the cache on disk, the second reads it
        for c in (codehash.source_hash, codehash.direct_imports):
            c.cache_clear()
        assert {s: source_hash(s) for s in STAGE_MODULES} == expected
        monkeypatch.setattr(codehash, "_CACHE", None)
    assert (tmp_path / "imports-v1.json").is_file()


def test_schema_is_package_data():
    from coatgear.config.schema import SCHEMA_PATH

    assert SCHEMA_PATH.is_file() and not SCHEMA_PATH.is_symlink()
    assert SCHEMA_PATH.parent == codehash.PACKAGE_DIR / "config"


def test_unbalanced_torques_are_rejected(cfg):
    c = copy.deepcopy(cfg)
    c["cases"]["soft"]["operating"] = {"torque_gear_Nm": 120.0}
    with pytest.raises(ConfigError, match=r"cases.soft.operating.torque_gear_Nm=120.0.*90"):
        plan_cases(c)
    c["cases"]["soft"]["operating"] = {"torque_pinion_Nm": 80.0, "torque_gear_Nm": 120.0}
    assert plan_cases(c)["soft"].resolved["operating"]["torque_gear_Nm"] == 120.0


def test_config_reference_is_generated_from_the_schema():
    from coatgear.config.reference import reference_markdown

    readme = (codehash.PACKAGE_DIR.parents[1] / "config" / "README.md").read_text()
    assert readme == reference_markdown(), "run: python -m coatgear.config > config/README.md"


# --- refused while planning, by config path, value and allowed range (issue: bad input) -----------------

def _plan_error(cfg, change) -> str:
    from coatgear.config import plan_workflow

    c = copy.deepcopy(cfg)
    change(c)
    with pytest.raises(ConfigError) as err:
        plan_workflow(validate_config(c))
    return str(err.value)


@pytest.mark.parametrize("change, expected", [
    (lambda c: c["cases"]["soft"].update(solver={"span_mesh_periods": 10**9}),
     r"cases.soft.solver.span_mesh_periods: 1000000000 is greater than the maximum of 10000000"),
    (lambda c: c["cases"]["soft"].update(solver={"span_mesh_periods": 10**6, "samples_per_mesh_period": 4096}),
     r"cases.soft.solver.span_mesh_periods=1000000: .* MB\), above limits.max_response_MB=4000"),
    (lambda c: c["cases"]["soft"].update(operating={"speed_pinion_rad_per_s": 1e7}),
     r"cases.soft.operating.speed_pinion_rad_per_s=1e\+07: mesh frequency 2.546e\+07 Hz is above 50000 Hz.*"
     r"allowed: 3.92699 to 19635 rad/s"),
    (lambda c: c["cases"]["soft"].update(operating={"torque_pinion_Nm": 6000.0, "torque_gear_Nm": 9000.0}),
     r"cases.soft.operating.torque_pinion_Nm=6000: nominal line load 8868 N/mm is above 5000 N/mm"),
    (lambda c: c["cases"]["soft"].update(gear_pair={"tip_diameter_pinion_mm": 60.0, "shift_pinion": -2.0}),
     r"cases.soft.gear_pair.tip_diameter_pinion_mm=60: the pinion's tip circle lies inside its base circle \(d_b = 67.6579 mm\)"),
    (lambda c: c["cases"]["soft"].update(gear_pair={"tip_diameter_pinion_mm": 95.0}),
     r"cases.soft.gear_pair.tip_diameter_pinion_mm=95: the pinion's teeth come to a point at a diameter of 89.4602 mm"),
    (lambda c: c["cases"].update({"x" * 65: {}}), r"cases: 'x{65}' does not match"),
    (lambda c: c["sweeps"]["speed"].update(stop=60000.0),
     r"sweeps.speed.stop=60000: mesh frequency above 50000 Hz"),
])
def test_plan_refuses_by_config_path(cfg, change, expected):
    import re

    assert re.search(expected, _plan_error(cfg, change))


def test_a_huge_sweep_is_refused_from_its_point_count_without_building_it(cfg):
    # 3.8e12 points: a plan that enumerated them would run out of memory, not refuse
    text = _plan_error(cfg, lambda c: c["sweeps"]["speed"].update(step=1e-8))
    assert "sweeps.speed.step: the sweep has 3800000000004 points" in text and "limits.max_sweep_points=200000" in text


def test_every_plan_error_at_once(cfg):
    def change(c):
        c["cases"]["soft"].update(operating={"speed_pinion_rad_per_s": 1e7})
        c["cases"]["stiff"].update(gear_pair={"tip_diameter_pinion_mm": 95.0})

    text = _plan_error(cfg, change)
    assert "cases.soft.operating.speed_pinion_rad_per_s" in text and "cases.stiff.gear_pair" in text


def test_unusual_but_valid_values_are_warned(cfg):
    from coatgear.config import plan_workflow

    c = copy.deepcopy(cfg)
    c["cases"]["soft"]["operating"] = {"speed_pinion_rad_per_s": 9000.0}  # 22.9 kHz mesh frequency
    plan = plan_workflow(validate_config(c))
    assert any("cases.soft.operating.speed_pinion_rad_per_s=9000" in w for w in plan.warnings)


def test_duplicate_yaml_keys_are_refused(tmp_path):
    f = tmp_path / "c.yaml"
    f.write_text("cases:\n  soft:\n    coating: {E_GPa: 105.0}\n  soft:\n    coating: {E_GPa: 420.0}\n")
    with pytest.raises(ConfigError, match=r"c.yaml:4: key 'soft' is given twice \(first on line 2\)"):
        load_config(f)


def test_table_spec_typo_and_directory_are_refused_while_planning(cfg, tmp_path):
    (tmp_path / "t.csv").write_text("angle_deg,k\n0,1\n")
    c = copy.deepcopy(cfg)
    c["cases"]["fe"] = {"stiffness_table": {"path": "t.csv", "absicssa": "angle_deg"}}
    with pytest.raises(ConfigError, match=r"cases.fe.stiffness_table.*absicssa"):
        plan_cases(validate_config(c), tmp_path)
    (tmp_path / "d").mkdir()
    c["cases"]["fe"] = {"stiffness_table": {"path": "d"}}
    with pytest.raises(ConfigError, match=r"cases.fe.stiffness_table.path: 'd' is a directory"):
        plan_cases(validate_config(c), tmp_path)


def test_numbers_are_normalised_so_format_does_not_change_keys(cfg):
    c = copy.deepcopy(cfg)
    c["cases"]["soft"]["coating"] = {"E_GPa": "1.05e2"}  # as `snakemake --config` passes it
    c["solver"]["samples_per_mesh_period"] = 256.0
    a, b = plan_cases(validate_config(c))["soft"], plan_cases(cfg)["soft"]
    assert a.dynamics_key == b.dynamics_key


def test_stiffness_key_covers_only_the_selected_models_settings(cfg):
    c = copy.deepcopy(cfg)
    c["stiffness"]["fe"] = {"n_positions": 80}  # not used by the built-in model
    assert plan_cases(validate_config(c))["soft"].stiffness_key == plan_cases(cfg)["soft"].stiffness_key
    c["cases"]["soft"]["stiffness"] = {"model": "fe"}
    fe = plan_cases(validate_config(c))["soft"]
    assert fe.stiffness_key != plan_cases(cfg)["soft"].stiffness_key
    assert fe.stiffness_params["stiffness"] == {"model": "fe", "plane": "strain",
                                                "fe": validate_config(c)["stiffness"]["fe"]}


def test_the_builtin_body_settings_are_keyed_validated_and_reach_the_model(cfg):
    """stiffness.foundation / body_coupling (docs/stiffness.md §2.1): in the built-in key, refused by path."""
    from coatgear.config.stiffness_models import builtin_settings

    c = copy.deepcopy(cfg)
    c["cases"]["soft"]["stiffness"] = {"foundation": "sainsot", "body_coupling": False}
    v2 = plan_cases(validate_config(c))["soft"]
    assert v2.stiffness_key != plan_cases(cfg)["soft"].stiffness_key
    settings = builtin_settings(v2.stiffness_params["stiffness"])
    assert (settings.foundation, settings.body_coupling) == ("sainsot", False)
    default = builtin_settings(plan_cases(cfg)["soft"].stiffness_params["stiffness"])
    assert (default.foundation, default.body_coupling) == ("ring", True)
    for bad, message in (({"foundation": "weber"}, r"stiffness.foundation: 'weber' is not one of"),
                         ({"body_coupling": "yes"}, r"stiffness.body_coupling: 'yes' is not of type 'boolean'")):
        c = copy.deepcopy(cfg)
        c["stiffness"] = {**c.get("stiffness", {}), **bad}
        with pytest.raises(ConfigError, match=message):
            validate_config(c)


def test_the_coating_series_leaves_out_twins_and_other_operating_points(cfg):
    from coatgear.config import plan_workflow

    c = copy.deepcopy(cfg)
    c["cases"]["twin"] = {"coating": {"E_GPa": 420.0}}
    c["cases"]["fast"] = {"operating": {"speed_pinion_rad_per_s": 300.0}}
    c["cases"]["thin"] = {"coating": {"E_GPa": 300.0, "thickness_um": 20.0}}
    series = plan_workflow(validate_config(c)).coating_series()
    assert series["cases"] == ["soft", "uncoated", "stiff"] and series["E_c_GPa"] == [105.0, 210.0, 420.0]
    assert "'stiff' already has E_c = 420" in series["left_out"]["twin"]
    assert "more than the coating modulus" in series["left_out"]["fast"]
    assert "more than the coating modulus" in series["left_out"]["thin"]


def test_an_fe_stiffness_key_carries_the_stresses_friction_and_the_builtin_key_does_not(cfg):
    """The FE table's job also writes the stresses of its own solution (stages/stiffness.py), under the case's
    constant μ: so μ is in the FE key (two μ, two jobs), and in no built-in key (its stresses are the stress
    stage's)."""
    c = copy.deepcopy(cfg)
    c["cases"]["soft"]["stiffness"] = {"model": "fe"}
    c["cases"]["rough"] = {"coating": {"E_GPa": 105.0}, "stiffness": {"model": "fe"},
                           "dynamics": {"friction_coefficient": 0.1}}
    cases = plan_cases(validate_config(c))
    assert cases["soft"].stiffness_params["stresses"] == {
        "friction_coefficient": cases["soft"].resolved["dynamics"]["friction_coefficient"]}
    assert cases["rough"].stiffness_params["stresses"] == {"friction_coefficient": 0.1}
    assert cases["rough"].stiffness_key != cases["soft"].stiffness_key
    assert "stresses" not in cases["stiff"].stiffness_params
