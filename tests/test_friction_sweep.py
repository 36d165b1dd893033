"""The friction level as a sweep parameter (plan-time checks, the sweep in sweeps_full), the `--friction` flag of
`coatgear run` and its derived case, the report's answer "modulus or friction" and the friction sweep figure."""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from checks import fake_snakemake_runs

from coatgear import cli
from coatgear.api import derive_case, parse_case_name
from coatgear.config import ConfigError, read_yaml, validate_config
from coatgear.config import plan_workflow as _plan_workflow
from coatgear.config.sweep_spec import apply_parameter, bound_problem, parameter_of

REPO = Path(__file__).resolve().parents[1]
CONFIG = REPO / "config" / "config.yaml"


def plan_workflow(cfg):
    return _plan_workflow(validate_config(cfg))


def _with_sweep(**spec) -> dict:
    cfg = read_yaml(CONFIG)
    cfg["sweeps"] = {"mu": {"parameter": "friction_coefficient", "cases": ["uncoated"], "span_mesh_periods": 40,
                            "transient_mesh_periods": 20, **spec}}
    cfg.pop("sweeps_full")
    return cfg


# --------------------------------------------------------------------------- the sweep parameter
def test_a_friction_sweep_sets_the_cases_mu_and_nothing_else():
    plan = plan_workflow(_with_sweep(values=[0.02, 0.05]))
    resolved = plan.cases["uncoated"].resolved
    swept = apply_parameter(resolved, "friction_coefficient", 0.02)
    assert swept["dynamics"]["friction_coefficient"] == 0.02 and resolved["dynamics"]["friction_coefficient"] == 0.067
    assert {k: v for k, v in swept.items() if k != "dynamics"} == {k: v for k, v in resolved.items() if k != "dynamics"}
    assert parameter_of(swept, "friction_coefficient") == 0.02
    points = [p for b in plan.sweeps["sweeps"].batches.values() for p in b.points]
    assert sorted(p["dynamics"]["dynamics"]["friction_coefficient"] for p in points) == [0.02, 0.05]
    assert len({p["key"] for p in points}) == 2  # μ is in the point's key
    assert len({str(p["stiffness_params"]) for p in points}) == 1  # one stiffness table for all


@pytest.mark.parametrize("spec, message", [
    ({"values": [0.05, 0.0]}, "sweeps.mu: point 2 friction_coefficient = 0: must be > 0 (a swept friction level)"),
    ({"start": 0.1, "step": 0.1, "stop": 0.4},
     "sweeps.mu: point 4 friction_coefficient = 0.4: must be <= 0.3 (a swept friction level)"),
    ({"values": [-0.01]}, "sweeps.mu: point 1 friction_coefficient = -0.01: must be > 0 (a swept friction level)"),
])
def test_a_friction_sweep_outside_its_range_is_refused_at_plan_time_naming_sweep_point_and_parameter(spec, message):
    with pytest.raises(ConfigError) as err:
        plan_workflow(_with_sweep(**spec))
    assert message in str(err.value)
    assert str(err.value).count("\n") <= 1  # one line


def test_the_sweep_bound_is_narrower_than_the_case_keys():
    assert bound_problem("friction_coefficient", 0.3) is None
    assert bound_problem("friction_coefficient", 0.31) == "must be <= 0.3 (a swept friction level)"
    assert "continuation follows one of" in _continuation_problem()


def _continuation_problem() -> str:
    cfg = _with_sweep(method="continuation", start=0.02, stop=0.1)
    for k in ("span_mesh_periods", "transient_mesh_periods"):
        cfg["sweeps"]["mu"].pop(k)
    with pytest.raises(ConfigError) as err:
        plan_workflow(cfg)
    return str(err.value)


def test_the_friction_sweep_of_sweeps_full_rekeys_nothing_of_all():
    """Adding the friction sweep to sweeps_full leaves every case key and every batch of `all` as it was."""
    cfg = read_yaml(CONFIG)
    assert cfg["sweeps_full"]["friction"]["parameter"] == "friction_coefficient"
    assert 0.067 in cfg["sweeps_full"]["friction"]["values"] and 0.04 in cfg["sweeps_full"]["friction"]["values"]
    without = copy.deepcopy(cfg)
    without["sweeps_full"].pop("friction")
    a, b = plan_workflow(cfg), plan_workflow(without)
    assert {n: (c.stiffness_key, c.dynamics_key, c.analysis_key) for n, c in a.cases.items()} == {
        n: (c.stiffness_key, c.dynamics_key, c.analysis_key) for n, c in b.cases.items()}
    assert sorted(a.sweeps["sweeps"].batches) == sorted(b.sweeps["sweeps"].batches)


# --------------------------------------------------------------------------- --friction
def test_derive_case_with_a_friction_coefficient():
    cfg = {"cases": {"soft": {"label": "E_c = 105 GPa", "coating": {"E_GPa": 105.0},
                              "dynamics": {"damping_ratio": 0.05}}}}
    name, entry = derive_case(cfg, "soft", friction_coefficient=0.03)
    assert name == "soft@0.03mu"
    assert entry["dynamics"] == {"damping_ratio": 0.05, "friction_coefficient": 0.03}  # the case's own kept
    assert entry["label"] == "E_c = 105 GPa, μ = 0.03"
    assert parse_case_name(name) == ("soft", {"friction_coefficient": 0.03})
    assert derive_case(cfg, name) == (name, entry)
    name2, _ = derive_case(cfg, "soft", rpm=3000, friction_coefficient=0)
    assert name2 == "soft@3000rpm,0mu"  # the tags in OVERRIDE_TAGS order; μ = 0 is frictionless


def test_a_friction_derived_case_has_the_keys_of_the_same_physics_in_the_config():
    cfg = read_yaml(CONFIG)
    name, entry = derive_case(cfg, "stiff", friction_coefficient=0.04)
    written = copy.deepcopy(cfg)
    written["cases"]["stiff_dlc"] = {"label": "DLC", "coating": {"E_GPa": 420.0},
                                     "dynamics": {"friction_coefficient": 0.04}}
    written["cases"][name] = entry
    plan = plan_workflow(written)
    a, b = plan.cases[name], plan.cases["stiff_dlc"]
    assert (a.stiffness_key, a.dynamics_key, a.analysis_key) == (b.stiffness_key, b.dynamics_key, b.analysis_key)
    assert a.stiffness_key == plan.cases["stiff"].stiffness_key and a.dynamics_key != plan.cases["stiff"].dynamics_key


def test_run_friction_flag_derives_the_case_and_refuses_a_bad_mu(tmp_path, monkeypatch, capsys):
    calls = fake_snakemake_runs(tmp_path, monkeypatch, cli,
                                {"cases": {"uncoated": {"label": "uncoated", "coating": {"E_GPa": 210.0}}}})
    assert cli.main(["run", "uncoated", "--friction", "0.03"]) == 0
    capsys.readouterr()
    assert calls[0] == {"cases": {"uncoated@0.03mu": {"label": "uncoated, μ = 0.03",
                                                      "coating": {"E_GPa": 210.0},
                                                      "dynamics": {"friction_coefficient": 0.03}}}}
    assert cli.main(["run", "uncoated", "--friction", "0.7", "-n"]) == 2
    err = capsys.readouterr().err
    assert err == ("coatgear: run: --friction (case uncoated@0.7mu): 0.7 is greater than the maximum of 0.5 "
                   "(value: 0.7)\n")
    with pytest.raises(SystemExit):
        cli.main(["run", "--help"])
    assert "--friction" in capsys.readouterr().out


# --------------------------------------------------------------------------- the report's answer and the figure
def _points() -> pd.DataFrame:
    rows = []
    for case, k in (("uncoated", 1.0), ("stiff", 1.03)):
        for mu in (0.04, 0.067, 0.1):
            rows.append({"sweep": "friction", "case": case, "direction": "none", "parameter": "friction_coefficient",
                         "value": mu, "x_p_m_p2p": 4e-6 * mu, "delta_m_p2p": 7.6e-6 / k * (1 - 0.4 * mu),
                         "dynamic_factor": 1.64 * k * (1 - 0.1 * mu), "friction_power_W": 2800.0 * mu,
                         "friction_power_W_unc": 8.0 * mu, "friction_loss_percent": 2800.0 * mu / 94.25})
    return pd.DataFrame(rows)


def test_the_answer_states_both_changes_with_their_resolutions_and_which_is_larger():
    from coatgear.report.friction import friction_answer, friction_html

    pts = _points()
    at = pts[pts["value"] == 0.067].set_index("case")
    summary = pd.DataFrame({"case": ["uncoated", "stiff"], "label": ["uncoated", "E_c = 420 GPa"]})
    for col in ("x_p_m_p2p", "delta_m_p2p", "dynamic_factor", "friction_power_W"):
        summary[col] = [at.at["uncoated", col] * (1 + 1e-6), at.at["stiff", col]]  # the case's own value
        summary[f"{col}_unc"] = [0.0, 0.0]
    ans = friction_answer(pts, summary, "uncoated", "stiff", {"uncoated": 0.067, "stiff": 0.067}).set_index("column")
    d = ans.loc["delta_m_p2p"]
    assert d["modulus_change_pct"] == pytest.approx(100 * (1 / 1.03 - 1))
    assert d["friction_change_pct"] == pytest.approx(100 * 0.4 * 0.027 / (1 - 0.4 * 0.067))
    assert d["modulus_change_pct_unc"] == pytest.approx(100 * 1e-6, rel=1e-6)  # |sweep − case| of the uncoated
    assert d["larger"] == "modulus"
    assert ans.loc["x_p_m_p2p", "larger"] == "friction"  # x_p is friction's alone
    assert ans.loc["friction_power_W", "friction_change_pct"] == pytest.approx(100 * (0.04 / 0.067 - 1))
    html = friction_html("friction", ans.reset_index(), {"uncoated": "uncoated", "stiff": "E_c = 420 GPa"},
                         "uncoated", "stiff", 0.067)
    assert html.startswith('<h2 id="friction">Modulus or friction</h2>') and "Bobzin" in html
    with pytest.raises(ValueError, match="no point at μ = 0.067 or 0.04 .*add both to its values"):
        friction_answer(pts[pts["value"] != 0.04], summary, "uncoated", "stiff", {"uncoated": 0.067, "stiff": 0.067})


def test_the_note_when_the_grid_lacks_a_compared_mu():
    """The report stage shows this note (and the figure) instead of failing when friction_answer cannot answer."""
    from coatgear.report.friction import friction_answer, friction_unanswered_html

    pts = _points()
    with pytest.raises(ValueError) as err:
        friction_answer(pts[pts["value"] != 0.067], pd.DataFrame({"case": []}), "uncoated", "stiff",
                        {"uncoated": 0.067, "stiff": 0.067})
    html = friction_unanswered_html("friction", str(err.value))
    assert html.startswith('<h2 id="friction">Modulus or friction</h2>')
    assert "cannot answer: the friction sweep has no point at μ = 0.067 or 0.04" in html


def test_the_friction_figure_draws_and_only_for_a_friction_sweep(tmp_path):
    from coatgear.figures.catalog import sweep_figures
    from coatgear.figures.sweeps import friction_response

    kinds = [f.kind for f, _, _ in sweep_figures("friction", {"parameter": "friction_coefficient",
                                                              "cases": ["uncoated", "stiff"]})]
    assert "friction" in kinds
    assert "friction" not in [f.kind for f, _, _ in sweep_figures("s", {"parameter": "mesh_frequency_Hz",
                                                                         "cases": ["uncoated", "stiff"]})]
    paths = friction_response(_points(), tmp_path / "f", labels={"stiff": "E_c = 420 GPa"})
    assert {p.suffix for p in paths} == {".png", ".svg"} and all(p.stat().st_size > 1000 for p in paths)
    with pytest.raises(ValueError, match="friction_power_W"):
        friction_response(_points().drop(columns="friction_power_W"), tmp_path / "g")


# --------------------------------------------------------------------------- end to end
@pytest.fixture(scope="session")
def base_run(shared_runs):
    """``snakemake -j2 all`` of the small config (tests/shared_runs.py), shared with tests/test_workflow.py."""
    return shared_runs["base_run"].result()


@pytest.mark.extended
def test_the_report_answers_modulus_or_friction_only_once_the_friction_sweep_is_computed(base_run, numba_cache,
                                                                                        tmp_path):
    import re

    from test_workflow import copy_run, snakemake

    from shared_runs import write_config

    workdir = tmp_path / "friction"
    copy_run(base_run, workdir)
    config = yaml.safe_load((workdir / "config" / "config.yaml").read_text())
    config["sweeps_full"] = {"friction": {"parameter": "friction_coefficient", "values": [0.04, 0.067],
                                          "cases": ["uncoated", "soft"], "span_mesh_periods": 40,
                                          "transient_mesh_periods": 20, "samples_per_mesh_period": 32}}
    write_config(workdir, config)
    report = workdir / "results" / "report.html"
    out = snakemake(workdir, numba_cache, "-j2", "all")
    assert "sweep_batch" not in out.stdout + out.stderr  # `all` does not run a sweeps_full sweep
    assert 'id="friction"' not in report.read_text()
    snakemake(workdir, numba_cache, "-j2", "sweeps_full")
    snakemake(workdir, numba_cache, "-j2", "all")
    text = report.read_text()
    assert '<h2 id="friction">Modulus or friction</h2>' in text and "Bobzin" in text
    points = pd.read_parquet(workdir / "results" / "sweeps" / "friction" / "points.parquet")
    for case in ("uncoated", "soft"):
        s = points[points["case"] == case].set_index("value")
        assert s.at[0.04, "friction_power_W"] / s.at[0.067, "friction_power_W"] == pytest.approx(0.04 / 0.067, rel=0.03)
        assert s.at[0.04, "x_p_m_p2p"] < s.at[0.067, "x_p_m_p2p"]
    log = (workdir / "results" / "logs" / "report.log").read_text()
    assert re.search(r"modulus or friction \(friction\): x_p peak-to-peak: friction", log)
    assert (workdir / "results" / "figures" / "sweep_friction_friction.png").is_file()
