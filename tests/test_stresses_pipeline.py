"""Coating stresses in the pipeline's answer (issue #20, phase 3): dynamic stress factor, sweep points,
design chart, strengths and safety factors, plan-time checks, the report section."""

import copy

import numpy as np
import pandas as pd
import pytest

from coatgear import io
from coatgear.config import ConfigError, plan_workflow, read_yaml, validate_config
from coatgear.config.codehash import PACKAGE_DIR
from coatgear.stiffness import flank_stresses as fs
from coatgear.stiffness.materials import Coating, Material

E, NU, MU = 210e9, 0.3, 0.067
CONFIG = PACKAGE_DIR.parents[1] / "config" / "config.yaml"


def _steady(W, n=360, periods=2):
    phase = np.tile(np.arange(n) / n, periods)
    return pd.DataFrame({"mesh_phase": phase, "W_N": np.full(phase.size, W)})


@pytest.mark.parametrize("coating", [None, Coating(55e-6, 420e9, NU)], ids=["uncoated", "stiff"])
def test_dynamic_stress_factor_of_a_doubled_load_is_hertzian(paper_geometry, coating):
    """W_dyn = 2 W0 at every phase: p0 ∝ √F (Johnson Eq. 4.45 with a ∝ √F, Eq. 4.43), so the stress
    factor is √2, not 2; for the coated flank t/a changes with a, so only approximately."""
    W0 = 60.0 / paper_geometry.base_radius_pinion_m
    table, meta = fs.case_flank_stresses(paper_geometry, Material(E, NU), coating, 60.0, MU, n_phase=24,
                                         steady=_steady(2.0 * W0), n_lambda=3)
    assert meta["dynamic_load_factor"] == pytest.approx(2.0, rel=1e-9)
    p0 = table["p0_dynamic_Pa"] / table["p0_static_Pa"]
    s = meta["summary"]["pinion"]
    if coating is None:
        assert p0.to_numpy() == pytest.approx(np.full(len(table), np.sqrt(2.0)), rel=1e-9)
        for q in ("von_mises_substrate_max", "surface_tension_max"):
            assert s[f"{q}_dynamic_stress_factor"] == pytest.approx(np.sqrt(2.0), rel=1e-9)
        assert s["interface_shear_max_dynamic_stress_factor"] is None  # no interface
    else:
        # p0 = 2F/(πaL): the ratio is 2 a_st/a_dyn exactly, and a grows faster than √F (t/a falls, so the
        # stiff layer's effective compliance S(1 + λΔ′) rises towards the substrate's): p0 grows less than √2,
        # by 5-6 % at 55 µm (the Ritz half-width; the gear FE model's own contact agrees, docs/stresses.md)
        a = table["half_width_static_m"] / table["half_width_dynamic_m"]
        assert p0.to_numpy() == pytest.approx(2.0 * a.to_numpy(), rel=1e-12)
        assert np.all(p0.to_numpy() < np.sqrt(2.0)) and np.all(p0.to_numpy() > 1.25)
        for q in ("interface_shear_max", "von_mises_layer_max"):
            f = s[f"{q}_dynamic_stress_factor"]
            assert abs(f - np.sqrt(2.0)) < 0.25 and abs(f - 2.0) > 0.4, (q, f)  # measured 1.24 (layer von Mises)
        # the stiff layer's surface tension depends strongly on t/a (docs/stresses.md): still well below 2
        assert s["surface_tension_max_dynamic_stress_factor"] < 1.8


def test_a_flank_without_load_has_no_stress(paper_geometry):
    """Under the dynamic load the teeth can separate (W ≤ 0): no contact, zero stress, and the tables still build."""
    g = paper_geometry
    s = np.array([0.012, 0.02])
    body = (E, NU, 420e9, NU, 55e-6)
    out, _ = fs.flank_peaks_table(g, (body, body), MU, g.spec.face_width_m, s, [0.0, 1500.0], s, g.loa_length_m - s,
                                  n_lambda=2)
    assert out["pinion"]["p0_Pa"][0] == 0.0 and out["pinion"]["interface_shear_max_Pa"][0] == 0.0
    assert out["pinion"]["interface_shear_max_Pa"][1] > 0


def test_sweep_peaks_equal_the_case_table_for_the_same_load(paper_geometry):
    """One LTCA and one set of tables for many loads gives the per-case function's peaks."""
    W0 = 60.0 / paper_geometry.base_radius_pinion_m
    c = Coating(55e-6, 105e9, NU)
    W = np.full(360, 1.3 * W0)
    # with a point near resonance (5 W0) in the same call, the t/a range of the shared table is wide: its
    # nodes follow the range (NODES_PER_EFOLD), so the other points' peaks keep their accuracy
    static, (dyn, _) = fs.sweep_flank_peaks(paper_geometry, Material(E, NU), c, 60.0, MU, [W, 5.0 * W], n_phase=24,
                                            n_lambda=3)
    _, meta = fs.case_flank_stresses(paper_geometry, Material(E, NU), c, 60.0, MU, n_phase=24, steady=_steady(1.3 * W0),
                                     n_lambda=3)
    s = meta["summary"]["pinion"]
    for q in ("interface_shear_max", "von_mises_layer_max"):
        assert static["pinion"][q] == pytest.approx(s[f"{q}_static_Pa"], rel=0.01)
        assert dyn["pinion"][q] == pytest.approx(s[f"{q}_dynamic_Pa"], rel=0.01)


def _sweep_stress_run(tmp_path, cfg, parameter, values, periods=None):
    """run_sweep_stresses on a 1-D sweep of ``stiff`` planned from the shipped config (8 re-simulated periods from
    the static state stand in for the steady orbit: the static stresses do not depend on them); ``periods``:
    each point's period (0: none), else period 1."""
    from coatgear.config.stiffness_models import stiffness_table
    from coatgear.stages import stresses as stage

    c = copy.deepcopy(cfg)
    c.pop("sweeps_full")
    c["sweeps"] = {"s": {"parameter": parameter, "values": values, "cases": ["stiff"], "span_mesh_periods": 40,
                         "transient_mesh_periods": 20}}
    plan = plan_workflow(validate_config(c))
    sp, case = plan.sweeps["sweeps"], plan.cases["stiff"]
    cspec = dict(stage.stress_case_spec("stiff", case.stiffness_params, MU), n_phase_stress=12)
    spec = {"cases": {"stiff": cspec}, "points": stage.sweep_point_dynamics(sp.chunks["s"], sp.batches)}
    own = stage.sweep_point_stiffness(sp.chunks["s"], sp.batches, {"stiff": case.stiffness_params})
    if own:
        spec["point_stiffness"] = own
    table = io.write_table(stiffness_table(case.stiffness_params)[0], tmp_path / "k.parquet", {})
    rows = [{"sweep": "s", "case": "stiff", "direction": "none", "parameter": parameter, "index": i, "value": v,
             "point_key": f"p{i}", "dynamic_factor": 1.0, **{f"final_state_{k}": 0.0 for k in range(10)},
             "period": n, "periodicity": f"period-{n}" if n else "unsettled"}
            for i, (v, n) in enumerate(zip(values, periods or [1] * len(values)))]
    points = io.write_table(pd.DataFrame(rows), tmp_path / "points.parquet", {})
    out, _ = io.read_table(stage.run_sweep_stresses(spec, points, {"stiff": table}, tmp_path / "st.parquet"))
    pin = out[out["gear"] == "pinion"].set_index("value")
    return pin, own, cspec, plan


def test_a_torque_sweeps_stresses_follow_the_load_and_meet_the_case_at_its_torque(tmp_path, cfg, paper_geometry):
    pin, own, cspec, plan = _sweep_stress_run(tmp_path, cfg, "torque_pinion_Nm", [30.0, 60.0, 120.0])
    assert sorted(float(p["torque_pinion_Nm"]) for p in own.values()) == [30.0, 120.0]  # 60 N m is the case's
    case = plan.cases["stiff"].resolved
    static, _ = fs.sweep_flank_peaks(paper_geometry, Material(E, NU), Coating(55e-6, 420e9, NU), 60.0, MU, [],
                                     n_phase=12)
    for q in ("interface_shear_max", "von_mises_layer_max", "surface_tension_max"):
        # the same LTCA and body; the peak tables span other loads here (their nodes follow the t/a range)
        assert pin.loc[60.0, f"{q}_static_Pa"] == pytest.approx(static["pinion"][q], rel=1e-3)
        # a Hertz pressure grows as √W: 4× the torque is less than 4× and more than the same stress
        lo, mid, hi = (pin.loc[t, f"{q}_static_Pa"] for t in (30.0, 60.0, 120.0))
        assert lo < mid < hi < 4.0 * lo
    assert case["coating"]["E_GPa"] == 420.0


def test_a_sweep_points_dynamic_load_is_a_whole_number_of_its_period_or_a_long_record_without_one():
    from coatgear.stages.stresses import SWEEP_STRESS_PERIODS, UNSETTLED_STRESS_PERIODS, stress_record_periods

    assert [stress_record_periods(n) for n in (1, 2, 4, 8, 6, 3, 16)] == [8, 8, 8, 8, 12, 9, 16]
    for none in (0, -1, float("nan"), None, 2.5):
        assert stress_record_periods(none) == UNSETTLED_STRESS_PERIODS > SWEEP_STRESS_PERIODS


def test_a_friction_sweeps_interface_shear_grows_with_mu_at_one_load(tmp_path, cfg):
    # the second point has no period (an unsettled or chaotic point): its load is taken over the long record
    pin, own, _, _ = _sweep_stress_run(tmp_path, cfg, "friction_coefficient", [0.02, 0.1], periods=[1, 0])
    assert pin["re_simulated_mesh_periods"].tolist() == [8, 64]
    assert pin["periodicity"].tolist() == ["period-1", "unsettled"]
    assert own == {}  # μ changes neither the stiffness nor the body: one group per μ, the case's table
    assert pin.loc[0.1, "interface_shear_max_static_Pa"] > pin.loc[0.02, "interface_shear_max_static_Pa"]
    assert pin.loc[0.1, "surface_tension_max_static_Pa"] > pin.loc[0.02, "surface_tension_max_static_Pa"]
    assert pin.loc[0.1, "p0_max_static_Pa"] == pytest.approx(pin.loc[0.02, "p0_max_static_Pa"], rel=1e-12)


def test_safety_factor_is_strength_over_peak():
    peaks = {"interface_shear_max": 150e6, "von_mises_layer_max": np.nan}
    assert fs.safety_factors(peaks, {"interface_shear_Pa": 300e6, "layer_von_mises_Pa": 1e9}) == {"interface_shear": 2.0}
    assert fs.safety_factors(peaks, None) == {}


def test_design_chart_reproduces_the_case_value_and_has_an_interior_ridge(paper_geometry):
    """The chart's peak interface shear at (55 µm, 420 GPa) is the case table's; over thickness it rises from a
    thin layer (the interface near the surface, where τ_xz → μp) to a ridge near t ≈ 0.4 a and falls again."""
    W0 = 60.0 / paper_geometry.base_radius_pinion_m
    W = np.full(360, W0)
    ts = [5e-6, 35e-6, 55e-6, 150e-6]
    chart = fs.design_chart(paper_geometry, Material(E, NU), [Coating(t, 420e9, NU) for t in ts], 60.0, MU, W,
                            n_phase=24, nodes_per_efold=2)
    _, meta = fs.case_flank_stresses(paper_geometry, Material(E, NU), Coating(55e-6, 420e9, NU), 60.0, MU, n_phase=24,
                                     n_lambda=3)
    tau = chart["interface_shear_max_static_Pa"].to_numpy()
    assert tau[2] == pytest.approx(meta["summary"]["pinion"]["interface_shear_max_static_Pa"], rel=0.01)
    assert tau[0] < tau[1] and tau[3] < tau[1]
    assert chart["interface_shear_max_dynamic_Pa"].to_numpy() == pytest.approx(tau, rel=1e-12)  # W_dyn = W0


# --------------------------------------------------------------------------- config: strengths


@pytest.fixture(scope="module")
def cfg():
    return read_yaml(CONFIG)


def _problems(c):
    with pytest.raises(ConfigError) as exc:
        plan_workflow(validate_config(c))
    return str(exc.value)


@pytest.mark.parametrize("strength, expected", [
    ({"interface_shear": 300}, r"cases\.soft\.coating\.strength\.interface_shear: unknown key; did you mean interface_shear_MPa"),
    ({"interface_shear_MPa": 0}, r"cases\.soft\.coating\.strength\.interface_shear_MPa: 0\.0 is less than or equal to the minimum of 0"),
    ({"layer_von_mises_MPa": -5}, r"cases\.soft\.coating\.strength\.layer_von_mises_MPa: -5\.0 is less than or equal"),
    ({"layer_von_mises_MPa": "900 MPa"}, r"cases\.soft\.coating\.strength\.layer_von_mises_MPa: '900 MPa' is not of type 'number'"),
    ({}, r"cases\.soft\.coating\.strength: \{\} should be non-empty"),
])
def test_bad_strength_is_one_line_naming_its_path(cfg, strength, expected):
    c = copy.deepcopy(cfg)
    c["cases"]["soft"]["coating"]["strength"] = strength
    text = _problems(c)
    assert len(text.splitlines()) == 2, text  # the heading and one problem
    assert pytest.importorskip("re").search(expected, text), text


def test_a_strength_on_an_ingested_case_is_refused_at_plan_time(cfg, tmp_path, paper_geometry):
    from coatgear.stiffness.example_table import write_example_table

    spec = write_example_table(tmp_path / "k.csv", paper_geometry)
    c = copy.deepcopy(cfg)
    c["cases"]["table"] = {"stiffness_table": dict(spec), "coating": {"strength": {"interface_shear_MPa": 300.0}}}
    text = _problems(c)
    assert "cases.table.coating.strength: case 'table' takes its stiffness from an ingested table " \
           "(cases.table.stiffness_table), which has no stress model" in text
    c["cases"]["table"].pop("coating")  # without a strength the case plans (it just gets no stresses)
    plan_workflow(validate_config(c), tmp_path.parent)


def test_a_strength_leaves_every_content_key_alone(cfg):
    """The strength is the stress stage's alone: the case's stiffness, dynamics and analysis keys are unchanged."""
    c = copy.deepcopy(cfg)
    c["cases"]["stiff"]["coating"]["strength"] = {"interface_shear_MPa": 300.0, "layer_von_mises_MPa": 4000.0}
    before = plan_workflow(validate_config(copy.deepcopy(cfg))).cases["stiff"]
    after = plan_workflow(validate_config(c)).cases["stiff"]
    assert (before.stiffness_key, before.dynamics_key, before.analysis_key) == \
        (after.stiffness_key, after.dynamics_key, after.analysis_key)
    from coatgear.config.convert_strength import strength_Pa

    assert strength_Pa(after.resolved["coating"]["strength"]) == {"interface_shear_Pa": 300e6,
                                                                   "layer_von_mises_Pa": 4000e6}


# --------------------------------------------------------------------------- stages and report


@pytest.mark.extended
def test_case_stage_writes_safety_factors_and_the_worst_field(tmp_path, cfg):
    from coatgear.stages import stresses as stage

    p = plan_workflow(validate_config(copy.deepcopy(cfg))).cases["stiff"]
    spec = dict(stage.stress_case_spec("stiff", p.stiffness_params, MU, {"interface_shear_Pa": 400e6}), n_phase_stress=12)
    W0 = 60.0 / 0.0338289
    steady = io.write_table(_steady(1.2 * W0), tmp_path / "steady.parquet", {})
    from coatgear.config.stiffness_models import stiffness_table

    assert spec["load_split"] == "stiffness_table"  # a sharp built-in case: its table's load split
    k_table, k_meta = stiffness_table(p.stiffness_params)
    table = io.write_table(k_table, tmp_path / "k.parquet", k_meta)
    out = stage.run_case_stresses(spec, steady, tmp_path / "s.parquet", tmp_path / "f.parquet", stiffness_path=table)
    _, meta = io.read_table(out)
    s = meta["summary"]["pinion"]
    assert s["safety_factor_interface_shear_dynamic"] == pytest.approx(400e6 / s["interface_shear_max_dynamic_Pa"])
    assert "safety_factor_layer_von_mises_dynamic" not in s  # no layer strength given
    field, fmeta = io.read_table(tmp_path / "f.parquet")
    # the field holds the worst row's peak interface shear at z = t (the max over x of |τ_xz| there, to the grid)
    t = fmeta["position"]["thickness_m"]
    at_t = field[np.isclose(field["depth_m"], field["depth_m"].unique()[np.argmin(abs(field["depth_m"].unique() - t))])]
    assert at_t["tau_xz_Pa"].abs().max() == pytest.approx(s["interface_shear_max_dynamic_Pa"], rel=0.05)


def test_report_section_shows_the_numbers_in_MPa():
    from coatgear.report.stresses import stresses_html

    summary = {"pinion": {"interface_shear_max_static_Pa": 155.4e6, "interface_shear_max_dynamic_Pa": 163.9e6,
                          "interface_shear_max_dynamic_stress_factor": 163.9 / 155.4,
                          "interface_shear_max_dynamic_diameter_m": 0.0748,
                          "interface_shear_max_dynamic_roll_angle_rad": np.radians(26.9),
                          "safety_factor_interface_shear_static": 2.0, "safety_factor_interface_shear_dynamic": 1.9}}
    text = stresses_html({"soft": summary}, {"soft": "E_c = 105 GPa"}, {"soft": 1.63}, {}, [])
    assert '<h2 id="stresses">Coating stresses</h2>' in text
    assert "155.4 / 163.9, 1.05" in text and "1.63" in text and "d = 74.8 mm, roll angle 26.9°" in text
    assert "2.00 / 1.90" in text


def test_coatgear_sweep_computes_the_stresses_of_a_sweep_that_has_them(cfg):
    from coatgear.cli import sweep_targets

    plan = plan_workflow(validate_config(copy.deepcopy(cfg)))
    for name, has in (("speed", True), ("torque", True), ("friction", True), ("friction_lubricated", False),
                      ("coating_map", False)):
        assert (f"results/sweeps/{name}/stresses.parquet" in sweep_targets(plan, name)) is has, name


def test_a_sharp_pairs_load_split_from_its_builtin_table_is_the_ltcas(paper_geometry, tmp_path):
    """The stress stage of a sharp built-in case reads the load split from the case's stiffness table instead of
    solving the LTCA again (stages/stresses.py, load_split): the same rows, positions, curvatures and pair labels,
    the shares to 1e-12, and the stress table to 1e-9; a modified pair, another phase grid or a table of another
    model is refused."""
    from coatgear.stages.stresses import _load_split_table
    from coatgear.stiffness.builtin import builtin_stiffness_table
    from coatgear.tooth_modifications import FlankModifications, PairModifications, TipRounding

    g, sub, coat = paper_geometry, Material(E, NU), Coating(55e-6, 420e9, NU)
    table, _ = builtin_stiffness_table(g, sub, coat, 60.0)
    ltca = fs._MeshRows(g, sub, coat, 60.0, n_phase=90)
    read = fs._MeshRows(g, sub, coat, 60.0, n_phase=90, table=table)
    for name in ("ri", "pair", "mesh_phase", "s", "Rp", "Rg"):
        np.testing.assert_array_equal(getattr(read, name), getattr(ltca, name), err_msg=name)
    np.testing.assert_allclose(read.share, ltca.share, rtol=1e-12)
    assert read.W0 == ltca.W0
    a, _ = fs.case_flank_stresses(g, sub, coat, 60.0, MU, n_phase=90)
    b, _ = fs.case_flank_stresses(g, sub, coat, 60.0, MU, n_phase=90, table=table)
    cols = [c for c in a.columns if a[c].dtype.kind == "f"]
    np.testing.assert_allclose(b[cols].to_numpy(), a[cols].to_numpy(), rtol=1e-9)
    rounded = PairModifications(FlankModifications(tip_edge=TipRounding(0.2e-3)), FlankModifications())
    with pytest.raises(ValueError, match="modified pair is its LTCA's"):
        fs._MeshRows(g, sub, coat, 60.0, table=table, modifications=rounded)
    with pytest.raises(ValueError, match="phases, not the grid"):
        fs._MeshRows(g, sub, coat, 60.0, table=table.iloc[::2])
    path = io.write_table(table, tmp_path / "fe.parquet", {"source": "fe"})
    with pytest.raises(ValueError, match="source is 'fe'"):
        _load_split_table({"case": "x", "load_split": "stiffness_table"}, path)
    assert _load_split_table({"case": "x", "load_split": "ltca"}, None) is None


def test_a_lubricated_cases_sweep_points_take_the_models_mu_at_their_own_speed(tmp_path, cfg):
    """A speed sweep of a case with a lubricated model (Xu et al. 2007): each point is a group of its own, its
    traction the model's μ at that point's speed (the entraining velocity changes the film), not the constant
    friction_coefficient: the static peaks of the same load differ between the two speeds."""
    c = copy.deepcopy(cfg)
    c["cases"]["stiff"]["dynamics"] = {"friction": {"model": "xu2007", "lubricant": {"viscosity_mPa_s": 23.2},
                                                    "roughness_um": 0.4}}
    pin, own, _, plan = _sweep_stress_run(tmp_path, c, "mesh_frequency_Hz", [200.0, 2000.0])
    assert plan.cases["stiff"].resolved["dynamics"]["friction"]["model"] == "xu2007"
    lo, hi = (pin.loc[f, "surface_tension_max_static_Pa"] for f in (200.0, 2000.0))
    assert lo != pytest.approx(hi, rel=1e-3)
    assert pin.loc[200.0, "p0_max_static_Pa"] == pytest.approx(pin.loc[2000.0, "p0_max_static_Pa"], rel=1e-12)
