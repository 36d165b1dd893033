"""Sweeps: point values, keys that survive range extension, batching, continuation."""

import copy

import numpy as np
import pytest

from coatgear import io
from coatgear.config import ConfigError, plan_cases, validate_config
from coatgear.config.plan import plan_sweeps, with_defaults
from coatgear.config.sweep_spec import apply_parameter
from coatgear.config.sweeps import plan_sweep, sweep_values
from coatgear.analysis import combined_label
from coatgear.stages.sweep import gather, run_batch


def plan_all(cfg, plans):
    plan = plan_sweeps(cfg, plans)
    return plan.specs, plan.batches, plan.chunks


def batch_files(batches, root):
    return {k: {"points": root / k / "points.parquet", "poincare": root / k / "poincare.parquet"} for k in batches}


BASE = {"solver": {"span_mesh_periods": 40}, "stiffness": {"n_phase": 200},
        "cases": {"uncoated": {"coating": {"E_GPa": 210.0}}}}


def sweep(**kw):
    spec = {"parameter": "mesh_frequency_Hz", "start": 1000.0, "step": 500.0, "stop": 3000.0, "cases": ["uncoated"],
            "span_mesh_periods": 40, "transient_mesh_periods": 20, "batch_size": 2}
    spec.update(kw)
    return with_defaults("s", spec)


@pytest.fixture(scope="module")
def plans():
    return plan_cases(validate_config(copy.deepcopy(BASE)))


def test_values_step_form_is_inclusive_and_stable():
    assert sweep_values({"start": 1.0, "step": 0.5, "stop": 3.0}) == [1.0, 1.5, 2.0, 2.5, 3.0]
    assert sweep_values({"start": 1.0, "step": 0.5, "stop": 4.0})[:5] == [1.0, 1.5, 2.0, 2.5, 3.0]
    assert sweep_values({"values": [3, 1]}) == [3.0, 1.0]


def test_apply_parameter(plans):
    r = plans["uncoated"].resolved
    out = apply_parameter(r, "mesh_frequency_Hz", 1600.0)
    assert out["operating"]["speed_pinion_rad_per_s"] == pytest.approx(2 * np.pi * 1600 / 16)
    out = apply_parameter(r, "torque_pinion_Nm", 120.0)
    assert out["operating"]["torque_gear_Nm"] == pytest.approx(180.0)
    assert apply_parameter(r, "coating_E_GPa", 420.0)["coating"]["E_GPa"] == 420.0
    assert r["coating"]["E_GPa"] == 210.0  # the case itself is not changed


def test_case_solver_settings_the_sweep_overrides_do_not_rekey_its_points():
    keys = lambda cfg: {b.key for b in plan_sweep("s", sweep(), plan_cases(validate_config(cfg)))[0]}  # noqa: E731
    base = keys(copy.deepcopy(BASE))
    for solver in ({"rtol": 1e-9}, {"samples_per_mesh_period": 512}, {"span_mesh_periods": 80},
                   {"initial_state": "zero"}):
        cfg = copy.deepcopy(BASE)
        cfg["cases"]["uncoated"]["solver"] = solver
        assert keys(cfg) == base, solver  # the sweep sets these itself
    cfg = copy.deepcopy(BASE)
    cfg["cases"]["uncoated"]["solver"] = {"max_abs_delta_m": 5e-4}  # used by the points: it must rekey them
    assert keys(cfg).isdisjoint(base)


def test_a_point_runs_with_the_solver_its_key_names(plans):
    batches, _ = plan_sweep("s", sweep(rtol=1e-7, samples_per_mesh_period=48), plans)
    solver = batches[0].points[0]["dynamics"]["solver"]
    assert solver["rtol"] == 1e-7 and solver["samples_per_mesh_period"] == 48 and solver["span_mesh_periods"] == 40
    assert solver["initial_state"] == "static"


def test_extending_range_keeps_existing_batches(plans):
    keys = lambda spec: {b.key for b in plan_sweep("s", spec, plans)[0]}  # noqa: E731
    base = keys(sweep(start=1000.0, stop=5000.0))  # 9 points, batches of 2 on the absolute grid
    for changed in (sweep(start=1000.0, stop=6000.0), sweep(start=500.0, stop=5000.0)):
        # every batch away from the moved edge is kept; only the edge batch is redone
        assert len(base - keys(changed)) <= 1 and len(base & keys(changed)) >= len(base) - 1


def test_continuation_chains_batches_and_downward_order(plans):
    batches, chunks = plan_sweep("s", sweep(continuation=True), plans)
    up = [c for c in chunks if c.direction == "up"]
    down = [c for c in chunks if c.direction == "down"]
    assert [lb[2] for c in up for lb in c.labels] == [1000.0, 1500.0, 2000.0, 2500.0, 3000.0]
    assert [lb[2] for c in down for lb in c.labels] == [3000.0, 2500.0, 2000.0, 1500.0, 1000.0]
    by_key = {b.key: b for b in batches}
    assert by_key[up[0].batch].previous is None and by_key[up[1].batch].previous == up[0].batch
    # the same value reached from two directions is two different points
    assert by_key[up[0].batch].points[0]["key"] != by_key[down[-1].batch].points[-1]["key"]


def test_identical_physics_shares_batches_but_keeps_every_row(plans, tmp_path):
    """Two sweeps with the same points, and a thickness sweep of an uncoated pair (all one physics)."""
    cfg = validate_config(copy.deepcopy(BASE))
    same = {"parameter": "mesh_frequency_Hz", "values": [1000.0, 2000.0], "cases": ["uncoated"],
            "span_mesh_periods": 30, "transient_mesh_periods": 10, "batch_size": 1}
    thick = {"parameter": "coating_thickness_um", "values": [10.0, 20.0, 30.0], "cases": ["uncoated"],
             "span_mesh_periods": 30, "transient_mesh_periods": 10, "batch_size": 1}
    cfg["sweeps"] = {"a": same, "b": dict(same), "t": thick}
    specs, batches, chunks = plan_all(cfg, plans)
    assert len(batches) == 3  # a and b share two batches; t's three points are one physics
    for b in batches.values():
        run_batch(b.as_dict(), None, tmp_path / b.key / "points.parquet", tmp_path / b.key / "poincare.parquet")
    for name, n in (("a", 2), ("b", 2), ("t", 3)):
        gather(name, specs[name], chunks[name], batch_files(batches, tmp_path), tmp_path / f"{name}.parquet",
               tmp_path / f"{name}_p.parquet")
        points, _ = io.read_table(tmp_path / f"{name}.parquet")
        assert len(points) == n and set(points["sweep"]) == {name}
    t, _ = io.read_table(tmp_path / "t.parquet")
    assert list(t["value"]) == [10.0, 20.0, 30.0] and t["delta_m_p2p"].nunique() == 1


def test_sweep_errors(plans):
    with pytest.raises(ConfigError, match="sweeps.s.cases: no case named 'nope'"):
        plan_sweep("s", sweep(cases=["nope"]), plans)
    with pytest.raises(ConfigError, match="transient_mesh_periods"):
        sweep(transient_mesh_periods=39)
    bad = copy.deepcopy(BASE)
    bad["sweeps"] = {"s": {"parameter": "colour", "cases": ["uncoated"], "values": [1.0]}}
    with pytest.raises(ConfigError, match="sweeps.s.parameter"):
        validate_config(bad)


def test_combined_label():
    assert combined_label("quasi-periodic", 0.2) == "chaotic"
    assert combined_label("period-2", -0.1) == "period-2"
    assert combined_label("period-2", 0.05) == "period-2"  # an observed period wins over a finite-time λ
    assert combined_label("quasi-periodic", -0.2) == "unsettled"
    assert combined_label("quasi-periodic", 0.001) == "quasi-periodic"
    assert combined_label("chaotic", float("nan")) == "chaotic"


def test_batch_runs_and_continuation_starts_from_previous_state(plans, tmp_path):
    spec = sweep(continuation=True, lyapunov=True, lyapunov_periods=10)
    batches, chunks = plan_sweep("s", spec, plans)
    by_key = {b.key: b for b in batches}
    first, second = [by_key[c.batch] for c in chunks if c.direction == "up"][:2]
    run_batch(first.as_dict(), None, tmp_path / "a.parquet", tmp_path / "a_p.parquet")
    run_batch(second.as_dict(), tmp_path / "a.parquet", tmp_path / "b.parquet", tmp_path / "b_p.parquet")
    a, _ = io.read_table(tmp_path / "a.parquet")
    b, _ = io.read_table(tmp_path / "b.parquet")
    assert list(a["point"]) == [0, 1] and list(b["point"]) == [0, 1]
    assert (a["lle_per_period"] < 0).all() and (a["periodicity"] == "period-1").all()
    assert a["f_nat_3_Hz"].iloc[0] > 5000.0
    sec, _ = io.read_table(tmp_path / "a_p.parquet")
    assert len(sec) == 2 * 20 and set(sec["n"]) == set(range(20, 40))
    # without the previous state the first point of the second batch starts from static equilibrium
    run_batch(dict(second.as_dict(), continued=False), None, tmp_path / "c.parquet", tmp_path / "c_p.parquet")
    c, _ = io.read_table(tmp_path / "c.parquet")
    fs = [f"final_state_{i}" for i in range(10)]
    assert not np.allclose(b[fs].to_numpy()[0], c[fs].to_numpy()[0], rtol=0, atol=1e-15)


def test_a_sweep_point_and_a_case_with_the_same_physics_get_the_same_metrics(plans):
    """run_point (a sweep point) and the cases' analysis of the same run: one analysis, one set of labels."""
    from coatgear.analysis import analyse, analyse_response
    from coatgear.config.convert import gear_pair_spec
    from coatgear.config.convert_dynamics import dynamics_params, solver_settings
    from coatgear.config.stiffness_models import stiffness_table
    from coatgear.dynamics.simulate import run
    from coatgear.geometry import mesh_geometry
    from coatgear.stages.sweep import run_point

    batches, _ = plan_sweep("s", sweep(values=[2000.0], span_mesh_periods=60, transient_mesh_periods=30,
                                       samples_per_mesh_period=32), plans)
    point = batches[0].points[0]
    table = stiffness_table(point["stiffness_params"])[0]
    geom = mesh_geometry(gear_pair_spec(point["dynamics"]["gear_pair"]))
    row, _, _ = run_point(table, geom, point, None)
    dyn = point["dynamics"]
    case = run(table, geom, dynamics_params(dyn["operating"], dyn["dynamics"]), solver_settings(dyn["solver"]))
    products = analyse_response(case.response, 32, case.meta["mesh_frequency_Hz"], case.meta["nominal_force_N"],
                                transient_periods=30, periods=case.periods, section=case.section)
    case_row = products["metrics"].iloc[0]
    sweep_row = analyse(case, 30)
    for key in ("delta_m_p2p", "delta_m_mean", "delta_m_rms", "W_N_max", "dynamic_factor", "y_p_m_p2p",
                "frac_teeth_apart", "frac_back_contact", "settled", "delta_periodicity", "x_p_periodicity"):
        assert row[key] == case_row[key] == sweep_row[key], key
