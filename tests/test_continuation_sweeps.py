"""Continuation sweeps (method: continuation): planning and keys, config errors, the stage, the figures."""

import copy
import hashlib
import logging

import numpy as np
import pandas as pd
import pytest

from coatgear import io
from coatgear.config import ConfigError, plan_cases, plan_workflow, validate_config
from coatgear.config.plan import plan_sweeps, with_defaults
from coatgear.figures.catalog import sweep_figures
from coatgear.stages.continuation import BIFURCATION_COLUMNS, gather, run_continuation
from conftest import STIFFNESS_V2

BASE = {"stiffness": {"n_phase": 200, **STIFFNESS_V2},  # the folds below were located on model version 2
        "cases": {"uncoated": {"coating": {"E_GPa": 210.0}}, "soft": {"coating": {"E_GPa": 105.0}}}}
FM = {"method": "continuation", "parameter": "mesh_frequency_Hz", "start": 3500.0, "stop": 4500.0,
      "cases": ["uncoated"], "settle_mesh_periods": 60}


def cfg_with(sweeps=None, full=None, base=BASE):
    cfg = copy.deepcopy(base)
    cfg["sweeps"] = copy.deepcopy(sweeps or {})
    cfg["sweeps_full"] = copy.deepcopy(full or {})
    return validate_config(cfg)


def run_keys(cfg, name="c", section="sweeps"):
    plan = plan_workflow(cfg)
    return [r["key"] for r in plan.sweeps[section].continuation_runs[name]]


def errors_of(cfg_fn):
    with pytest.raises(ConfigError) as exc:
        cfg_fn()
    return str(exc.value)


# --------------------------------------------------------------------------- planning and keys
def test_one_job_per_case_and_modulus_shared_where_the_physics_is():
    cfg = cfg_with({"c": dict(FM, cases=["uncoated", "soft"])},
                   {"m": dict(FM, coating_E_GPa_values=[105.0, 210.0, 420.0])})
    plan = plan_workflow(cfg)
    assert sorted(plan.sweeps["sweeps"].continuation) == ["c"] and plan.sweeps["sweeps"].specs == {}
    c = plan.sweeps["sweeps"].continuation_runs["c"]
    m = plan.sweeps["sweeps_full"].continuation_runs["m"]
    assert [r["case"] for r in c] == ["uncoated", "soft"] and [r["coating_E_GPa"] for r in m] == [105.0, 210.0, 420.0]
    # E_c = 105 and 210 GPa of the map are the soft and uncoated cases: the same run keys
    assert m[0]["key"] == c[1]["key"] and m[1]["key"] == c[0]["key"] and len({r["key"] for r in m}) == 3
    assert [s for _, s, _ in sweep_figures("c", plan.sweeps["sweeps"].continuation["c"])] == [
        "sweep_c_branches", "sweep_c_multipliers"]
    assert [s for _, s, _ in sweep_figures("m", plan.sweeps["sweeps_full"].continuation["m"])] == [
        "sweep_m_bifurcation_map"]


def test_a_run_key_changes_with_its_settings_and_not_with_unrelated_config():
    base = run_keys(cfg_with({"c": FM}))
    for change in ({"arclength_step_max": 0.2}, {"rtol": 1e-10}, {"stop": 4600.0}, {"period": 2},
                   {"branch_switch": False}, {"settle_mesh_periods": 100}, {"newton_tol": 1e-8}):
        assert run_keys(cfg_with({"c": dict(FM, **change)})) != base, change
    changed_physics = copy.deepcopy(BASE)
    changed_physics["cases"]["uncoated"]["dynamics"] = {"friction_coefficient": 0.1}
    assert run_keys(cfg_with({"c": FM}, base=changed_physics)) != base
    changed_stiffness = copy.deepcopy(BASE)
    changed_stiffness["stiffness"]["n_phase"] = 240
    assert run_keys(cfg_with({"c": FM}, base=changed_stiffness)) != base
    # what the run does not use: the case's speed (replaced by start), its brute-force solver
    # settings, the label, other cases and sweeps, and the compared sweep
    unrelated = copy.deepcopy(BASE)
    unrelated["cases"]["uncoated"].update(label="renamed", operating={"speed_pinion_rad_per_s": 900.0},
                                          solver={"span_mesh_periods": 80, "samples_per_mesh_period": 128,
                                                  "initial_state": "zero"})
    unrelated["cases"]["stiff"] = {"coating": {"E_GPa": 420.0}}
    brute = {"parameter": "mesh_frequency_Hz", "values": [4000.0], "cases": ["uncoated"],
             "span_mesh_periods": 40, "transient_mesh_periods": 20}
    assert run_keys(cfg_with({"c": dict(FM, compare_with="b"), "b": brute}, base=unrelated)) == base
    # the key stays when the run is moved to sweeps_full or key order and number format change
    assert run_keys(cfg_with(full={"c": FM}), section="sweeps_full") == base
    assert run_keys(cfg_with({"c": {k: FM[k] for k in reversed(list(FM))} | {"start": 3500}})) == base


def test_coating_modulus_runs_key_on_their_nodes_and_torque_nodes_are_optional():
    coat = dict(FM, parameter="coating_E_GPa", start=105.0, stop=420.0, nodes=[100.0, 200.0, 300.0, 420.0])
    k0 = run_keys(cfg_with({"c": coat}))
    assert run_keys(cfg_with({"c": dict(coat, nodes=[100.0, 210.0, 300.0, 420.0])})) != k0
    job = next(iter(plan_workflow(cfg_with({"c": coat})).sweeps["sweeps"].continuation_jobs.values()))
    assert [n["stiffness_params"]["coating"]["E_GPa"] for n in job["nodes"]] == [100.0, 200.0, 300.0, 420.0]
    torque = dict(FM, parameter="torque_pinion_Nm", start=40.0, stop=80.0)
    job = next(iter(plan_workflow(cfg_with({"c": torque})).sweeps["sweeps"].continuation_jobs.values()))
    assert job["nodes"] is None and job["dynamics"]["operating"]["torque_pinion_Nm"] == 40.0
    job = next(iter(plan_workflow(cfg_with({"c": dict(torque, nodes=[40.0, 60.0, 80.0])})).sweeps["sweeps"]
                    .continuation_jobs.values()))
    assert [n["stiffness_params"]["torque_pinion_Nm"] for n in job["nodes"]] == [40.0, 60.0, 80.0]


def test_brute_force_specs_are_unchanged_by_the_new_keys():
    spec = with_defaults("s", {"parameter": "mesh_frequency_Hz", "values": [1000.0], "cases": ["uncoated"]})
    assert "method" not in spec and "arclength_step" not in spec and spec["rtol"] == 1e-6
    cont = with_defaults("c", FM)
    assert cont["rtol"] == 1e-9 and "span_mesh_periods" not in cont and "batch_size" not in cont
    assert with_defaults("c", dict(FM, rtol=1e-8))["rtol"] == 1e-8


# --------------------------------------------------------------------------- errors with config paths
@pytest.mark.parametrize("change, expected", [
    ({"step": 10.0}, "sweeps.c.step: only for method: brute_force"),
    ({"lyapunov": True}, "sweeps.c.lyapunov: only for method: brute_force"),
    ({"parameter": "coating_thickness_um"}, "sweeps.c.parameter=coating_thickness_um"),
    ({"stop": 3500.0}, "sweeps.c.stop=3500: equal to start"),
    ({"stop": 60000.0}, "sweeps.c.stop=60000: mesh frequency above"),
    ({"nodes": [3000.0, 5000.0]}, "sweeps.c.nodes: only for coating_E_GPa or torque_pinion_Nm"),
    ({"parameter": "coating_E_GPa", "start": 100.0, "stop": 400.0}, "sweeps.c.nodes: a coating_E_GPa continuation"),
    ({"parameter": "coating_E_GPa", "start": 100.0, "stop": 400.0, "nodes": [150.0, 400.0]},
     "sweeps.c.nodes=[150.0, 400.0]: must cover start..stop = 100..400"),
    ({"parameter": "torque_pinion_Nm", "start": 40.0, "stop": 80.0, "nodes": [40.0, 90.0, 80.0]},
     "must increase strictly"),
    ({"arclength_step": 0.5}, "sweeps.c.arclength_step=0.5: must lie within"),
    ({"period": 4, "max_period": 2}, "sweeps.c.max_period=2: below period=4"),
    ({"coating_E_GPa_values": [105.0, 105.0]}, "a modulus is given twice"),
    ({"compare_with": "nope"}, "sweeps.c.compare_with=nope: no brute-force sweep of that name in sweeps"),
    ({"cases": ["missing"]}, "sweeps.c.cases: no case named 'missing'"),
])
def test_plan_time_errors_name_the_config_path(change, expected):
    assert expected in errors_of(lambda: plan_workflow(cfg_with({"c": dict(FM, **change)})))


@pytest.mark.parametrize("change, expected", [
    ({"period": 0}, "sweeps.c.period: 0 is less than the minimum of 1"),
    ({"newton_tol": "tight"}, "sweeps.c.newton_tol"),
    ({"method": "shooting"}, "sweeps.c.method"),
    ({"stop": None}, "sweeps.c: 'stop' is a required property"),
])
def test_schema_errors_name_the_config_path(change, expected):
    spec = {k: v for k, v in dict(FM, **change).items() if v is not None}
    assert expected in errors_of(lambda: cfg_with({"c": spec}))


def test_compare_with_must_be_a_brute_force_sweep_of_the_same_parameter_and_a_common_case():
    torque = {"parameter": "torque_pinion_Nm", "values": [50.0], "cases": ["uncoated"],
              "span_mesh_periods": 40, "transient_mesh_periods": 20}
    fm_soft = dict(torque, parameter="mesh_frequency_Hz", values=[4000.0], cases=["soft"])
    for other, expected in ((torque, "it sweeps torque_pinion_Nm"), (fm_soft, "no case in common"),
                            (dict(FM), "a continuation sweep")):
        assert expected in errors_of(lambda: plan_workflow(cfg_with({"c": dict(FM, compare_with="b"), "b": other})))
    # a small sweep may not pull in a full-size one; a full-size one may compare with either
    fm = dict(fm_soft, cases=["uncoated"])
    assert "no brute-force sweep of that name in sweeps" in errors_of(
        lambda: plan_workflow(cfg_with({"c": dict(FM, compare_with="b")}, {"b": fm})))
    plan_workflow(cfg_with({"b": fm}, {"c": dict(FM, compare_with="b")}))
    assert "sweeps.b.nodes: only for method: continuation" in errors_of(
        lambda: plan_workflow(cfg_with({"b": dict(fm, nodes=[1.0, 2.0])})))


# --------------------------------------------------------------------------- the stage
@pytest.fixture(scope="module")
def run_tables(tmp_path_factory):
    """The uncoated pair continued over 3.5-4.5 kHz and a map over two moduli, gathered."""
    root = tmp_path_factory.mktemp("continuation")
    cfg = cfg_with({"c": FM, "m": dict(FM, coating_E_GPa_values=[105.0, 210.0])})
    sp = plan_sweeps(cfg, plan_cases(cfg))
    files, metas = {}, {}
    for key, job in sp.continuation_jobs.items():
        files[key] = root / f"{key}.parquet"
        metas[key] = run_continuation(job, files[key])
    out = {}
    for name in ("c", "m"):
        gather(name, sp.continuation[name], sp.continuation_runs[name], files, root / f"{name}_b.parquet",
               root / f"{name}_f.parquet")
        out[name] = (io.read_table(root / f"{name}_b.parquet")[0], io.read_table(root / f"{name}_f.parquet")[0])
    return out, metas, files, sp


@pytest.mark.slow  # run_tables
def test_the_stage_writes_a_branch_table_with_the_located_folds(run_tables):
    out, metas, files, sp = run_tables
    key = sp.continuation_runs["c"][0]["key"]
    df, meta = io.read_table(files[key])
    for col in ("branch", "parent_branch", "period", "point", "parameter", "value", "mesh_frequency_Hz", "status",
                "stability", "mu_abs_max", "bifurcation", "bifurcation_value", "delta_m_mean", "delta_m_min",
                "delta_m_max"):
        assert col in df.columns, col
    assert meta["key"] == key and meta["parameter"] == "mesh_frequency_Hz"
    folds = [b["value"] for b in meta["bifurcations"] if b["type"] == "fold"]
    # the uncoated pair's hysteresis (docs/orbits.md: folds at 3853.4 and 4286.7 Hz)
    assert len(folds) == 2 and folds[0] == pytest.approx(4286.7, abs=1.0) and folds[1] == pytest.approx(3853.4, abs=1.0)
    assert set(df["stability"].dropna()) == {"stable", "unstable"}
    branches, bif = out["c"]
    assert list(branches.columns[:3]) == ["sweep", "case", "coating_E_GPa"] and len(branches) == len(df)
    assert list(bif.columns) == BIFURCATION_COLUMNS and (bif["type"] == "fold").sum() == 2
    map_branches, map_bif = out["m"]
    assert sorted(set(map_branches["coating_E_GPa"])) == [105.0, 210.0]
    assert set(map_bif["coating_E_GPa"]) == {105.0, 210.0}


def _digest(paths):
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in paths}


def test_figures_are_byte_identical_and_small(run_tables, tmp_path):
    from coatgear.figures.continuation import bifurcation_map, branch_diagram, multiplier_diagram

    out, *_ = run_tables
    branches, _ = out["c"]
    _, map_bif = out["m"]
    compare = pd.DataFrame({"case": "uncoated", "direction": ["up", "up", "down"], "value": [3500.0, 4000.0, 4000.0],
                            "delta_m_p2p": [8e-6, 4e-5, 1e-5]})
    draws = (lambda s: branch_diagram(branches, s, labels={"uncoated": "E_c = E_s"}, compare=compare),
             lambda s: multiplier_diagram(branches, s),
             lambda s: bifurcation_map(map_bif, s, case_E_GPa={"soft": 105.0}))
    for i, draw in enumerate(draws):
        a, b = draw(tmp_path / f"a{i}"), draw(tmp_path / f"b{i}")
        assert [p.suffix for p in a] == [".png", ".svg"]
        assert list(_digest(a).values()) == list(_digest(b).values())
        assert all(1000 < p.stat().st_size < 1_000_000 for p in a)


def test_figures_name_a_missing_column(run_tables, tmp_path):
    from coatgear.figures.continuation import bifurcation_map, branch_diagram, multiplier_diagram

    out, *_ = run_tables
    branches, _ = out["c"]
    _, map_bif = out["m"]
    with pytest.raises(ValueError, match="delta_m_max"):
        branch_diagram(branches.drop(columns="delta_m_max"), tmp_path / "x")
    with pytest.raises(ValueError, match="mu_abs_max"):
        multiplier_diagram(branches.drop(columns="mu_abs_max"), tmp_path / "x")
    with pytest.raises(ValueError, match="coating_E_GPa"):
        bifurcation_map(map_bif.drop(columns="coating_E_GPa"), tmp_path / "x")
    with pytest.raises(ValueError, match="direction"):
        branch_diagram(branches, tmp_path / "x", compare=pd.DataFrame({"case": [], "value": [], "delta_m_p2p": []}))
    assert not list(tmp_path.glob("x.*"))
    assert np.isfinite(map_bif["value"]).all()


def test_a_run_that_finds_no_orbit_writes_its_one_row_and_says_so(tmp_path, caplog):
    cfg = cfg_with({"c": dict(FM, max_newton=1, newton_tol=1e-14)})
    sp = plan_sweeps(cfg, plan_cases(cfg))
    (key, job), = sp.continuation_jobs.items()
    log = logging.getLogger("coatgear")  # a job run earlier in the session may have stopped its propagation
    log.addHandler(caplog.handler)
    try:
        with caplog.at_level("INFO", logger="coatgear"):
            meta = run_continuation(job, tmp_path / "r.parquet")
    finally:
        log.removeHandler(caplog.handler)
    df, _ = io.read_table(tmp_path / "r.parquet")
    assert meta["converged_points"] == 0 and len(df) == 1 and df["status"].iloc[0] == "newton_not_converged"
    assert "warning: no periodic orbit of period 1 converged at 3500" in caplog.text
    gather("c", sp.continuation["c"], sp.continuation_runs["c"], {key: tmp_path / "r.parquet"}, tmp_path / "b.parquet",
           tmp_path / "f.parquet")
    from coatgear.figures.continuation import branch_diagram

    with pytest.raises(ValueError, match="mu_abs_max"):
        branch_diagram(io.read_table(tmp_path / "b.parquet")[0], tmp_path / "x")


def test_branch_panels_follow_the_coating_modulus():
    from coatgear.figures.continuation import _case_order

    branches = pd.DataFrame({"case": ["stiff", "stiff", "uncoated", "soft"], "coating_E_GPa": [420.0, 420.0, 210.0, 105.0]})
    assert _case_order(branches) == ["soft", "uncoated", "stiff"]
    assert _case_order(branches.drop(columns="coating_E_GPa")) == ["stiff", "uncoated", "soft"]
