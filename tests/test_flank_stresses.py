"""Coating stresses per mesh position (issue #20 phase 2): flank_stresses and the coating_stresses stage."""

import numpy as np
import pandas as pd
import pytest

from coatgear import io
from coatgear.stiffness import flank_stresses as fs
from coatgear.stiffness.contact_stress import mcewen_stress

E, NU, MU = 210e9, 0.3, 0.067
STEEL_BODY = (E, NU, E, NU, 0.0)


def test_layer_with_the_substrate_modulus_is_mcewen():
    """E_c = E_s: the layered peaks (max over layer and substrate) are the homogeneous McEwen peaks."""
    hom = fs.normalized_peaks(None, MU, E, NU, E, NU)
    lay = fs.normalized_peaks(0.6, MU, E, NU, E, NU)
    assert max(lay["vm_layer"], lay["vm_sub"]) == pytest.approx(hom["vm_sub"], rel=2e-3)
    assert lay["surf_sx"] == pytest.approx(hom["surf_sx"], rel=1e-3)
    assert hom["surf_sx"] == pytest.approx(2 * MU, rel=1e-3) and hom["surf_x"] == pytest.approx(-1.0, abs=0.01)
    # the interface stresses of the identity layer are McEwen's at z = t
    x = np.linspace(-3, 3, 601)
    m = mcewen_stress(x, 0.6, 1.0, 1.0, MU, NU)
    assert lay["if_shear"] == pytest.approx(np.abs(m.tau_xz_Pa).max(), rel=1e-4)
    assert lay["if_sz_compression"] == pytest.approx(-m.sigma_z_Pa.min(), rel=1e-4)


def test_pitch_point_half_width_and_p0_are_hertz(paper_geometry):
    g = paper_geometry
    rho_p, rho_g = g.s_pitch_m, g.loa_length_m - g.s_pitch_m
    assert rho_p == pytest.approx(g.base_radius_pinion_m * np.tan(np.arccos(g.base_radius_pinion_m / g.working_pitch_radius_pinion_m)))
    F, L = 1774.0, g.spec.face_width_m
    out, _ = fs.flank_peaks_table(g, (STEEL_BODY, STEEL_BODY), MU, L, [g.s_pitch_m], [F], [rho_p], [rho_g])
    R = rho_p * rho_g / (rho_p + rho_g)
    Estar = 1.0 / (2 * (1 - NU**2) / E)
    a = np.sqrt(4 * (F / L) * R / (np.pi * Estar))  # Johnson Eq. 4.43
    assert out["pinion"]["half_width_m"][0] == pytest.approx(a, rel=1e-6)
    assert out["pinion"]["p0_Pa"][0] == pytest.approx(2 * F / (np.pi * a * L), rel=1e-6)
    assert 85e-6 < a < 95e-6  # docs/stresses.md: a = 90.6 µm, p0 = 623 MPa
    assert out["pinion"]["friction_coefficient_signed"][0] == 0.0  # pure rolling at the pitch point


def test_uncoated_von_mises_doubles_with_four_times_the_load(paper_geometry):
    g = paper_geometry
    s = np.array([0.012, 0.02])
    rp, rg = s, g.loa_length_m - s
    one, _ = fs.flank_peaks_table(g, (STEEL_BODY, STEEL_BODY), MU, g.spec.face_width_m, s, [1000.0, 1000.0], rp, rg)
    four, _ = fs.flank_peaks_table(g, (STEEL_BODY, STEEL_BODY), MU, g.spec.face_width_m, s, [4000.0, 4000.0], rp, rg)
    for gear in ("pinion", "gear"):
        assert four[gear]["von_mises_substrate_max_Pa"] == pytest.approx(2 * one[gear]["von_mises_substrate_max_Pa"], rel=1e-9)
        assert four[gear]["von_mises_substrate_depth_m"] == pytest.approx(2 * one[gear]["von_mises_substrate_depth_m"], rel=1e-9)
        assert four[gear]["surface_tension_max_Pa"] == pytest.approx(2 * one[gear]["surface_tension_max_Pa"], rel=1e-9)


def test_surface_tensile_edge_flips_at_the_pitch_point(paper_geometry):
    g = paper_geometry
    s = g.s_pitch_m + np.array([-3e-3, 3e-3])
    out, _ = fs.flank_peaks_table(g, (STEEL_BODY, STEEL_BODY), MU, g.spec.face_width_m, s, [1500.0, 1500.0], s,
                                  g.loa_length_m - s)
    # pinion: traction along the rolling direction before the pitch point (the gear's surface is faster)
    assert list(np.sign(out["pinion"]["friction_coefficient_signed"])) == [1.0, -1.0]
    assert out["pinion"]["surface_tension_x_over_a"] == pytest.approx([-1.0, 1.0], abs=0.01)
    assert out["gear"]["surface_tension_x_over_a"] == pytest.approx([1.0, -1.0], abs=0.01)


def test_interpolated_peaks_match_a_direct_evaluation():
    body = (E, NU, 420e9, NU, 55e-6)
    tab = fs._PeakTable(body, MU, 0.55, 0.65, 3)
    direct = fs.normalized_peaks(0.6, MU, E, NU, 420e9, NU)
    got = tab(np.array([0.6]))
    for k in ("vm_layer", "vm_sub", "if_shear", "surf_sx"):
        assert got[k][0] == pytest.approx(direct[k], rel=0.01), k


def test_dynamic_force_is_the_max_per_phase():
    phase = np.arange(10) / 10
    steady = pd.DataFrame({"mesh_phase": np.tile(phase, 3), "W_N": np.concatenate([np.full(10, 1.0), np.full(10, 3.0), np.full(10, 2.0)])})
    W, method = fs.dynamic_force_by_phase(steady, phase, 1.0)
    assert np.all(W == 3.0) and "steady" in method
    W, method = fs.dynamic_force_by_phase(None, phase, 2.0, 1.5)
    assert np.all(W == 3.0) and "dynamic factor" in method


DOCUMENTED = ["mesh_phase", "pair", "gear", "s_m", "roll_angle_rad", "diameter_m", "load_share",
              "normal_force_static_N", "normal_force_dynamic_N"] + [
    f"{q}_{w}{u}" for w in ("static", "dynamic") for q, u in (
        ("half_width", "_m"), ("p0", "_Pa"), ("von_mises_layer_max", "_Pa"), ("von_mises_layer_depth", "_m"),
        ("von_mises_substrate_max", "_Pa"), ("von_mises_substrate_depth", "_m"), ("interface_shear_max", "_Pa"),
        ("interface_sigma_z_tension_max", "_Pa"), ("interface_sigma_z_compression_max", "_Pa"),
        ("surface_tension_max", "_Pa"), ("surface_tension_x", "_over_a"), ("friction_coefficient", "_signed"))]


def test_stage_writes_the_documented_table(tmp_path):
    from coatgear.config import load_config, plan_cases
    from coatgear.config.codehash import PACKAGE_DIR
    from coatgear.stages import stresses as stage

    plans = plan_cases(load_config(PACKAGE_DIR.parents[1] / "config" / "config.yaml"))
    p = plans["uncoated"]
    spec = dict(stage.stress_case_spec("uncoated", p.stiffness_params, p.resolved["dynamics"]["friction_coefficient"]),
                n_phase_stress=20)
    W0 = spec["torque_pinion_Nm"] / 0.0338289  # about the nominal force; only the ratio below matters
    phase = np.arange(360) / 360
    steady = io.write_table(pd.DataFrame({"mesh_phase": phase, "W_N": np.full(360, 1.44 * W0)}), tmp_path / "steady.parquet", {})
    # the load split the LTCA's (a sharp built-in case reads it from its stiffness table, test_stresses_pipeline.py)
    spec["load_split"] = "ltca"
    df, meta = io.read_table(stage.run_case_stresses(spec, steady, tmp_path / "s.parquet"))
    assert set(DOCUMENTED) <= set(df.columns)
    assert set(df["gear"]) == {"pinion", "gear"} and meta["n_phase"] == 20
    ratio = df["normal_force_dynamic_N"] / df["normal_force_static_N"]
    assert ratio.to_numpy() == pytest.approx(np.full(len(df), 1.44 * W0 / meta["normal_force_N"]), rel=1e-12)
    assert (df["von_mises_substrate_max_dynamic_Pa"] / df["von_mises_substrate_max_static_Pa"]).to_numpy() == \
        pytest.approx(np.sqrt(ratio.to_numpy()), rel=1e-9)
    assert df["von_mises_layer_max_static_Pa"].isna().all()  # uncoated: no layer
    assert meta["summary"]["pinion"]["von_mises_substrate_max_static_Pa"] > 0


def test_figure_draws_from_the_stage_tables(tmp_path, paper_geometry):
    from coatgear.stages.stresses_figures import run_stress_figures
    from coatgear.stiffness.materials import Material

    table, meta = fs.case_flank_stresses(paper_geometry, Material(E, NU), None, 60.0, MU, n_phase=24)
    path = io.write_table(table, tmp_path / "u.parquet", meta)
    out = run_stress_figures({"uncoated": ["uncoated", str(path)]}, tmp_path)
    assert {p.suffix for p in out} == {".png", ".svg"} and all(p.stat().st_size > 0 for p in out)


def test_registering_a_stage_in_codehash_rekeys_no_stage(tmp_path, monkeypatch):
    """codehash.py is in no stage's closure: its STAGE_MODULES entry for the stresses (or any new stage)
    changes no existing stage's code hash, so no content key of `all`."""
    from coatgear.config import codehash

    assert codehash.STAGE_MODULES["stresses"] == "coatgear.stages.stresses"
    assert codehash.STAGE_MODULES["stresses_figures"] == "coatgear.stages.stresses_figures"
    closure = {m for s in codehash.STAGE_MODULES for m in codehash.import_closure(codehash.STAGE_MODULES[s])}
    assert "coatgear.config.codehash" not in closure
    assert "coatgear.config.keys" in closure  # the sweep stage still imports the key helpers


def test_stress_figures_are_in_their_own_catalogue():
    """The stress figures live in figures/catalog_stresses.py, which only the stress-figure stage imports:
    the case and sweep figure stages (which hash figures/catalog.py) do not see them."""
    from coatgear.config import codehash
    from coatgear.figures.catalog_stresses import STRESS_FIGURES, stress_sweep_figures

    assert {f.stem for f in STRESS_FIGURES} == {"stresses_by_case", "stresses_field"}
    assert "coatgear.figures.catalog_stresses" in codehash.import_closure("coatgear.stages.stresses_figures")
    for stage in ("figures", "sweep", "continuation_figures", "report"):
        assert "coatgear.figures.catalog_stresses" not in codehash.import_closure(codehash.STAGE_MODULES[stage])
    speed = {"parameter": "mesh_frequency_Hz", "cases": ["uncoated"]}
    assert [stem for _, stem, _ in stress_sweep_figures("speed", speed)] == ["sweep_speed_stresses"]
    assert stress_sweep_figures("m", {**speed, "parameter_y": "coating_E_GPa"}) == []
    assert [stem for _, stem, _ in stress_sweep_figures("t", {**speed, "parameter": "torque_pinion_Nm"})] == \
        ["sweep_t_stresses"]  # a torque sweep: one stress body per point
    lubricated = {**speed, "parameter": "friction_coating_factor", "friction": {"model": "xu2007"}}
    assert stress_sweep_figures("k", lubricated) == []  # the stresses' traction is the constant μ


def test_a_per_pair_response_gives_each_pair_its_own_dynamic_force(paper_geometry):
    """A steady response with each pair's force (the per-pair mesh model) loads each LTCA row with its own
    pair's largest force at that phase, not with its static share of W_N; and the relieved pair as made
    takes the load split of its LTCA (its pairs carry less near the tips than the sharp pair's)."""
    from coatgear.stiffness.builtin import Material
    from coatgear.tooth_modifications import FlankModifications, PairModifications, ProfileRelief, ProfileStart

    g = paper_geometry
    phase = np.arange(720) / 720.0
    steady = pd.DataFrame({"mesh_phase": phase, "W_N": np.full(720, 3000.0), "W_pair0_N": np.full(720, 1100.0),
                           "W_pair1_N": np.full(720, 700.0), "W_pairm1_N": np.full(720, 300.0)})
    table, meta = fs.case_flank_stresses(g, Material(E, NU), None, 60.0, MU, n_phase=24, steady=steady)
    rows = table[table["gear"] == "pinion"]
    expected = rows["pair"].map({-1: 300.0, 0: 1100.0, 1: 700.0})
    np.testing.assert_allclose(rows["normal_force_dynamic_N"], expected)
    assert "each pair's own" in meta["dynamic_load"]
    shared = fs.case_flank_stresses(g, Material(E, NU), None, 60.0, MU, n_phase=24, steady=steady[["mesh_phase", "W_N"]])[0]
    shared = shared[shared["gear"] == "pinion"]
    np.testing.assert_allclose(shared["normal_force_dynamic_N"], shared["load_share"] * 3000.0)
    relief = ProfileRelief(20e-6, ProfileStart("length", 4e-3))
    made = fs.case_flank_stresses(g, Material(E, NU), None, 60.0, MU, n_phase=24,
                                  modifications=PairModifications(FlankModifications(tip_relief=relief),
                                                                  FlankModifications(tip_relief=relief)))[0]
    made = made[made["gear"] == "pinion"]
    # at phase 0 the sharp pair's entering and leaving pairs share the load; 20 um of relief keeps the
    # entering pair open, and the leaving one carries it all
    at0 = lambda t: t[t["mesh_phase"] == 0.0]
    assert len(at0(shared)) == 2 and len(at0(made)) == 1
    assert at0(made)["load_share"].iloc[0] == pytest.approx(1.0)


def test_a_lubricated_cases_traction_is_its_models_mu_at_each_rows_load(paper_geometry, tmp_path):
    """config/examples/dlc_friction.yaml (Xu et al. 2007, coating factor 0.7): the stress spec carries the
    resolved model; each row's traction is the model's |μ| at the row's own load and kinematics
    (dynamics.friction.pair_mu, what the kernel gives that pair), so the static rows match mu_along_path at
    their load shares; the DLC case's μ is its coating factor times the steel one's at the same rows; the peak
    tables' linear interpolation in μ is within 0.5 % of direct evaluation."""
    from coatgear.config import load_config, plan_cases
    from coatgear.config.codehash import PACKAGE_DIR
    from coatgear.config.convert_friction import friction_settings
    from coatgear.dynamics import friction as fr
    from coatgear.stages import stresses as stage

    plans = plan_cases(load_config(PACKAGE_DIR.parents[1] / "config" / "examples" / "dlc_friction.yaml"))
    tables = {}
    for name in ("dlc", "steel"):
        p = plans[name]
        d = p.resolved["dynamics"]
        spec = dict(stage.stress_case_spec(name, p.stiffness_params, d["friction_coefficient"], None,
                                           d.get("friction"), p.resolved["operating"]["speed_pinion_rad_per_s"]),
                    n_phase_stress=24, load_split="ltca")
        assert spec["lubricated_friction"]["friction"]["model"] == "xu2007"
        out = stage.run_case_stresses(spec, None, tmp_path / f"{name}.parquet")
        tables[name], meta = io.read_table(out)
        assert str(meta["friction_coefficient"]).startswith("per row, from the case's lubricated model")
    g = paper_geometry
    dlc, steel = tables["dlc"], tables["steel"]
    p = plans["dlc"]
    d = p.resolved["dynamics"]
    c = fr.pack(friction_settings(d, coated=True), d["friction"]["contact_modulus_GPa"] * 1e9)
    pin = dlc[dlc["gear"] == "pinion"]
    k = fr.path_kinematics(g, p.resolved["operating"]["speed_pinion_rad_per_s"], pin["s_m"].to_numpy())
    w = pin["normal_force_static_N"].to_numpy() / g.spec.face_width_m
    expect = np.array([abs(fr.pair_mu(c, *a)) for a in zip(w, k["sliding_m_per_s"], k["entraining_m_per_s"],
                                                             k["radius_m"])])
    np.testing.assert_allclose(pin["friction_coefficient_static_signed"].abs(), expect, rtol=1e-9, atol=1e-15)
    assert 0.01 < expect.max() < 0.15 and expect.min() < 0.2 * expect.max()  # it falls to ~0 at the pitch point
    # the coated case's μ is 0.7 times the steel one's under the same oil (Xu's regression has no E dependence
    # beyond the steel E* it is given), at the same loads and positions
    ratio = (dlc["friction_coefficient_static_signed"].abs() / steel["friction_coefficient_static_signed"].abs())
    np.testing.assert_allclose(ratio[steel["friction_coefficient_static_signed"] != 0], 0.7, rtol=0.02)
    # interpolation in μ against the tables built at each row's own μ (the constant path, one node each)
    body = (210e9, 0.3, 420e9, 0.3, 55e-6)
    s = pin["s_m"].to_numpy()[:6]
    F = pin["normal_force_static_N"].to_numpy()[:6]
    mu_rows = expect[:6]
    got, _ = fs.flank_peaks_table(g, (body, body), mu_rows, g.spec.face_width_m, s, F, s, g.loa_length_m - s)
    for i in range(len(s)):
        one, _ = fs.flank_peaks_table(g, (body, body), float(mu_rows[i]), g.spec.face_width_m, s[i:i + 1],
                                      F[i:i + 1], s[i:i + 1], g.loa_length_m - s[i:i + 1])
        for q in ("interface_shear_max_Pa", "von_mises_layer_max_Pa", "surface_tension_max_Pa"):
            assert got["pinion"][q][i] == pytest.approx(one["pinion"][q][0], rel=5e-3), (i, q)
