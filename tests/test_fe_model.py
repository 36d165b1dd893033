"""FE mesh-stiffness table of the paper's pair (coarse settings to keep the run short).

The default-mesh numbers (and the 2× mesh-convergence study) are in docs/fe.md and
benchmarks/bench_fe.py; here the same code runs on a coarse mesh.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from scipy.optimize import brentq
import pytest

from coatgear.stiffness.builtin import Coating, Material
from coatgear.stiffness.fe import FEModelError, FEStiffnessSettings, fe_stiffness_and_stresses, fe_stiffness_table
from coatgear.stiffness.iso6336 import iso6336_for_geometry
from coatgear.stiffness.table import validate_table

pytestmark = pytest.mark.slow  # the four FE tables of the module fixtures

STEEL = Material(210e9, 0.3)
T_P = 60.0
COARSE = FEStiffnessSettings(n_positions=8, teeth_per_gear=3, contact_size_m=20e-6, elements_through_layer=2,
                             layer_far_size_factor=4.0, tooth_size_m=0.8e-3, rim_size_m=3e-3, growth_rate=0.4,
                             grid_per_half_width=4.0)


MU = 0.1


@pytest.fixture(scope="module")
def uncoated_with_stresses(paper_geometry):
    """The uncoated table with the stresses of its own solution (μ = 0.1); the coated fixture's tables come
    from fe_stiffness_table, so the E_c = E_s test below also checks that the stresses change no table bit."""
    return fe_stiffness_and_stresses(paper_geometry, STEEL, None, T_P, MU, COARSE)


@pytest.fixture(scope="module")
def uncoated(uncoated_with_stresses):
    return uncoated_with_stresses[:2]


@pytest.fixture(scope="module")
def coated(paper_geometry):
    return {E: fe_stiffness_table(paper_geometry, STEEL, Coating(55e-6, E, 0.3), T_P, COARSE)[0]
            for E in (105e9, 210e9, 420e9)}


def test_table_contract_and_pair_sum(uncoated, paper_geometry):
    table, meta = uncoated
    validate_table(table, "fe", paper_geometry)
    k = table["k_pair0_N_per_m"] + table["k_pair1_N_per_m"]
    np.testing.assert_allclose(table["k_mesh_N_per_m"], k, rtol=1e-14)
    assert (table["k_pair1_N_per_m"][table["n_pairs"] == 1] == 0).all()
    # the load is shared by the contact solve: per-pair torque-equivalent forces sum to T_p / r_bp
    W = T_P / paper_geometry.base_radius_pinion_m
    for forces in meta["per_position"]["force_N"]:
        assert sum(forces) == pytest.approx(W, rel=1e-9)
        assert all(f > 0 for f in forces)


def test_coating_with_substrate_modulus_reproduces_uncoated(uncoated, coated):
    np.testing.assert_allclose(coated[210e9]["k_mesh_N_per_m"], uncoated[0]["k_mesh_N_per_m"], rtol=1e-10)
    np.testing.assert_allclose(coated[210e9]["k_pair1_N_per_m"], uncoated[0]["k_pair1_N_per_m"], rtol=1e-10)


def test_fe_stress_rows_are_every_loaded_pair_on_both_flanks_with_the_friction_of_its_side(uncoated_with_stresses,
                                                                                          paper_geometry):
    """One row per position, loaded pair and flank, at the FE's own pair force; the uncoated flank has no layer
    columns; friction points away from the pitch point on the driving pinion and towards it on the driven gear
    (flank_stresses' sign: μ_p = μ sign(s_pitch − s), μ_g = −μ_p), and the surface tension sits at the edge the
    traction pulls away from (x < 0 for traction along +x, McEwen): on the coarse test mesh too, away from the
    pitch point and the tip corners. The stresses cost a few per cent of the table (docs/stresses.md)."""
    table, meta, S = uncoated_with_stresses
    g = paper_geometry
    forces = meta["per_position"]["force_N"]
    assert len(S) == 2 * sum(len(f) for f in forces)
    for gear in ("pinion", "gear"):
        rows = S[S["gear"] == gear]
        got = rows.groupby("mesh_phase", sort=True)["normal_force_N"].apply(list).tolist()
        assert got == [list(f) for f in forces]
    assert S["von_mises_layer_max_Pa"].isna().all() and S["interface_shear_max_Pa"].isna().all()
    assert (S["von_mises_substrate_max_Pa"] > 0).all() and (S["surface_tension_max_Pa"] > 0).all()
    mu_p = MU * np.sign(g.s_pitch_m - S["s_m"])
    np.testing.assert_array_equal(S["friction_coefficient_signed"], np.where(S["gear"] == "pinion", mu_p, -mu_p))
    away = ((S["s_m"] - g.s_pitch_m).abs() > 1e-3) & (S["s_m"] - g.s_start_m > 0.5e-3) & (g.s_end_m - S["s_m"] > 0.5e-3)
    assert away.sum() >= 8
    np.testing.assert_array_equal(np.sign(S.loc[away, "surface_tension_x_over_a"]),
                                  -np.sign(S.loc[away, "friction_coefficient_signed"]))
    t = meta["timings"]
    assert 0 < t["stresses_wall_s"] < 0.2 * t["total_wall_s"]


def test_stiffness_rises_with_coating_modulus_at_every_position(coated):
    soft, same, hard = (coated[E]["k_mesh_N_per_m"].to_numpy() for E in (105e9, 210e9, 420e9))
    assert np.all(soft < same) and np.all(same < hard)
    # a few per cent, not tens (design notes: contact-dominated effect of a 55 µm layer)
    assert 0.005 < 1 - soft.mean() / same.mean() < 0.15
    assert 0.005 < hard.mean() / same.mean() - 1 < 0.15


def test_uncoated_against_iso_6336(uncoated, paper_geometry):
    table, meta = uncoated
    iso = iso6336_for_geometry(paper_geometry, torque_pinion_N_m=T_P, youngs_modulus_pinion_Pa=210e9)
    r_mean = meta["summary"]["k_mesh_mean_N_per_m"] / iso.c_gamma_alpha_N_per_m
    r_single = meta["summary"]["k_single_pair_max_N_per_m"] / iso.c_prime_N_per_m
    assert 0.7 <= r_mean <= 1.5, r_mean
    assert 0.7 <= r_single <= 1.5, r_single


def test_bad_inputs_raise_one_clear_error(paper_geometry):
    with pytest.raises(FEModelError, match="coating.thickness_m"):
        fe_stiffness_table(paper_geometry, STEEL, Coating(1e-6, 105e9, 0.3), T_P, COARSE)
    with pytest.raises(FEModelError, match="settings.teeth_per_gear"):
        fe_stiffness_table(paper_geometry, STEEL, None, T_P, replace(COARSE, teeth_per_gear=20))
    with pytest.raises(FEModelError, match="settings.plane"):
        FEStiffnessSettings(plane="axisymmetric")
    with pytest.raises(FEModelError, match="settings.max_elements"):
        fe_stiffness_table(paper_geometry, STEEL, Coating(5e-6, 105e9, 0.3), T_P, replace(COARSE, max_elements=10_000))
    with pytest.raises(FEModelError, match="torque_pinion_Nm"):
        fe_stiffness_table(paper_geometry, STEEL, None, -1.0, COARSE)
    assert issubclass(FEModelError, ValueError)


def test_gmsh_is_quiet_and_finalised(paper_geometry, capfd):
    import gmsh

    from coatgear.stiffness.fe.mesh import mesh_outline

    m = mesh_outline("square", [("line", (0, 0), (1, 0)), ("line", (1, 0), (1, 1)), ("line", (1, 1), (0, 1)),
                                ("line", (0, 1), (0, 0))], None, 0.3, 0.3, 0.3, 0.3)
    out, err = capfd.readouterr()
    assert m.n_elements > 4 and out == "" and err == ""
    assert not gmsh.isInitialized()
    with pytest.raises(FEModelError, match="gmsh"):
        mesh_outline("bad", [("line", (0, 0), (1, 0)), ("arc", (1, 0), (0, 0), (0, 2)), ("line", (0, 2), (0, 0))],
                     None, 0.3, 0.3, 0.3, 0.3)
    out, err = capfd.readouterr()
    assert out == "" and err == ""
    assert not gmsh.isInitialized()


def test_thin_layer_is_meshed_as_a_structured_strip(paper_geometry):
    """t = 5 µm meshes (structured strip) with 3 element rows through the layer under the contact band."""
    from coatgear.stiffness.fe.mesh import LAYER
    from coatgear.stiffness.fe.model import _body_plan, _cached_mesh, contact_scales, structured_layer
    from coatgear.stiffness.fe.sector import involute_points

    settings = replace(COARSE, elements_through_layer=3)
    coat = Coating(5e-6, 420e9, 0.3)
    assert structured_layer(settings, 5e-6) and not structured_layer(settings, 150e-6)
    _, _, margin = contact_scales(paper_geometry, STEEL, coat, T_P, settings)
    outline, t, ranges, bands, sizes = _body_plan(paper_geometry, "pinion", coat, settings, margin)
    mesh = _cached_mesh(paper_geometry.spec, "pinion", t, settings.teeth_per_gear, bands, sizes, settings.full_rim)
    # layer nodes near the middle of tooth 0's loaded band: their depths below the flank
    roll_mid = float(np.mean(dict(bands)[0]))
    P, tangent = involute_points(outline, np.array([roll_mid]))
    normal_in = np.array([-tangent[0, 1], tangent[0, 0]])  # the outward normal turned: inward
    nodes = np.unique(mesh.triangles[mesh.material == LAYER])
    d = mesh.nodes_m[nodes] - P[0]
    along, depth = d @ tangent[0], d @ normal_in
    near = np.abs(along) < 0.6 * settings.contact_size_m
    levels = np.unique(np.round(depth[near] / (t / 3)))
    assert near.sum() >= 4 and list(levels) == [0.0, 1.0, 2.0, 3.0], depth[near]
    tri = mesh.nodes_m[mesh.triangles[mesh.material == LAYER]]
    e1, e2 = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    area = 0.5 * np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])
    assert area.min() > 0 and mesh.n_elements < settings.max_elements


def test_too_thin_fe_layer_is_refused_at_plan_time_naming_case_and_setting():
    from pathlib import Path

    from coatgear.config import ConfigError, plan_workflow, read_yaml, validate_config

    root = Path(__file__).resolve().parents[1]
    cfg = read_yaml(root / "config" / "config.yaml")
    cfg["sweeps"] = {}
    cfg["cases"]["thin_fe"] = {"label": "2 um FE", "coating": {"E_GPa": 420.0, "thickness_um": 2.0},
                               "stiffness": {"model": "fe"}}
    with pytest.raises(ConfigError) as err:
        plan_workflow(validate_config(cfg), root)
    text = str(err.value)
    assert "cases.thin_fe" in text and "elements_through_layer=3" in text and "thinner than the mesh allows" in text
    assert "Traceback" not in text and text.count("thin_fe") == 1


def test_fe_validation_comparison_is_relative_to_the_same_thickness_and_model():
    import pandas as pd

    from coatgear.stages.fe_validation import comparison_table

    rows = []
    for t, scale in ((5.0, 1.0), (55.0, 2.0)):  # the E_s row of each thickness is its own reference
        for E, fe, bi in ((210.0, 100.0, 90.0), (420.0, 104.0, 93.0)):
            rows.append({"thickness_um": t, "E_c_GPa": E,
                         **{f"fe_{s}_N_per_m": scale * fe for s in ("mean", "p2p", "single_max")},
                         **{f"builtin_{s}_N_per_m": scale * bi for s in ("mean", "p2p", "single_max")}})
    section = {"thickness_um": 55.0, "thickness_moduli_GPa": [420.0]}
    comp = comparison_table(pd.DataFrame(rows), 210.0, section)
    hard = comp[comp["E_c_GPa"] == 420.0]
    np.testing.assert_allclose(hard["fe_mean_effect_pct"], 4.0)
    np.testing.assert_allclose(hard["builtin_mean_effect_pct"], 100 * (93 / 90 - 1))
    np.testing.assert_allclose(hard["mean_effect_diff_over_fe_effect"], (100 * (93 / 90 - 1) - 4.0) / 4.0)
    np.testing.assert_allclose(comp.loc[comp["E_c_GPa"] == 210.0, "fe_mean_effect_pct"], 0.0)
    assert list(comp["in_modulus_sweep"]) == [False, False, True, True]
    with pytest.raises(ValueError, match="E_c = E_s"):
        comparison_table(pd.DataFrame(rows[1:2]), 210.0, section)


@pytest.mark.extended  # ≈ 13 CPU-s (a table of its own mesh): CI's extended step; the default run keeps the FE
# outline and touching gap of rounded tips (tests/test_fe_modifications.py)
def test_coarse_fe_table_with_rounded_tips(uncoated, paper_geometry):
    """Rounded tips (0.2 mm, both gears) on the coarse test mesh: the table contract holds; the entering pair at
    phase 0 touches on the gear's rounding with the LTCA's gap and carries less than on the sharp corner; away from
    the tips the table is the sharp pair's; the contact half-width on the rounding is Hertz's at the FE's own
    pair force (Johnson 1985 eq. 4.43, R = 1/(1/ρ_r + 1/ρ_p))."""
    from coatgear.stiffness.fe.model import hertz_half_width_m
    from coatgear.tooth_modifications import FlankModifications, PairModifications, TipRounding, pair_separation, resolve_pair

    g = paper_geometry
    ROUND = FlankModifications(tip_edge=TipRounding(0.2e-3))
    sharp = uncoated[0]
    # 2 nodes per rounding half-width instead of 4 keeps the test short (the default mesh: docs/fe.md §4)
    table, meta = fe_stiffness_table(g, STEEL, None, T_P, replace(COARSE, edge_grid_per_half_width=2.0),
                                     PairModifications(ROUND, ROUND))
    validate_table(table, "fe rounded", g)
    W = T_P / g.base_radius_pinion_m
    for forces in meta["per_position"]["force_N"]:
        assert sum(forces) == pytest.approx(W, rel=1e-9)
    gap0 = meta["touching"][0][0][2]
    assert gap0 == pytest.approx(pair_separation(g, resolve_pair(g, PairModifications(ROUND, ROUND)),
                                                 np.array([g.s_start_m])).gap_m[0], rel=1e-2)
    k0, k0_sharp = table["k_pair0_N_per_m"].to_numpy(), sharp["k_pair0_N_per_m"].to_numpy()
    assert k0[0] < 0.85 * k0_sharp[0]
    mid = slice(1, len(table))
    np.testing.assert_allclose(table["k_mesh_N_per_m"].to_numpy()[mid], sharp["k_mesh_N_per_m"].to_numpy()[mid],
                               rtol=1e-2)
    F0 = meta["per_position"]["force_N"][0][0]
    a_fe = meta["per_position"]["half_width_m"][0][0]
    ell_p = meta["touching"][0][0][0]
    rho_p = np.sqrt(2 * g.base_radius_pinion_m * ell_p)
    a_hertz = hertz_half_width_m(F0 / g.spec.face_width_m, 0.2e-3, rho_p, 210e9, 0.3, 210e9, 0.3)
    spacing = a_hertz / 2.0  # about the rounding's grid spacing (at the full load; this pair carries less)
    assert abs(a_fe - a_hertz) < 1.5 * spacing, (a_fe, a_hertz)  # the active zone's extent: ± a grid spacing
    # each pair's own stiffness (the per-pair model's, docs/fe.md §1): the pair's secant without its separation.
    # Where no pair has a gap it is the table's own k_pair; at phase 0 the entering pair's 1.05 um gap is taken
    # out, so it is stiffer there; and linear springs of these stiffnesses closing the FE's own touching gaps
    # carry the torque at the FE's rigid approach
    own = table[["k_pair0_own_N_per_m", "k_pair1_own_N_per_m"]].to_numpy()
    np.testing.assert_allclose(own[mid], table[["k_pair0_N_per_m", "k_pair1_N_per_m"]].to_numpy()[mid], rtol=1e-5)
    assert own[0, 0] > 1.2 * k0[0]
    for i, theta in enumerate(meta["per_position"]["theta_p_rad"]):
        gaps = np.array([t[2] for t in meta["touching"][i]] + [0.0])[:2]
        delta = brentq(lambda d: np.sum(own[i] * np.maximum(d - gaps, 0.0)) - W, 0.0, 1e-3)
        assert delta == pytest.approx(g.base_radius_pinion_m * theta, rel=2e-3), i


def test_a_second_modulus_on_one_mesh_reuses_the_substrate_matrix_and_gives_the_same_bits():
    """elastic_body keeps the mesh's bases and its region matrices (assemble._mesh_bases): a body of another
    layer modulus on the same mesh reuses the substrate's matrix, and its solves are bit for bit those of a
    body assembled from nothing; the compliance solve on the free DOFs equals the full one."""
    from coatgear.stiffness.fe import assemble
    from coatgear.stiffness.fe.mesh import LAYER, SUBSTRATE, TriMesh, mesh_outline

    L, h = 20e-3, 4e-3
    beam = mesh_outline("beam", [("line", (0.0, -h / 2), (L, -h / 2)), ("line", (L, -h / 2), (L, h / 2)),
                                 ("line", (L, h / 2), (0.0, h / 2)), ("line", (0.0, h / 2), (0.0, -h / 2))],
                        None, 1e-3, 1e-3, 1e-3, 0.3)
    top = beam.nodes_m[beam.triangles].mean(axis=1)[:, 1] > h / 4
    mesh = TriMesh(beam.nodes_m, beam.triangles, np.where(top, LAYER, SUBSTRATE))

    def body(E_layer):
        return assemble.elastic_body(mesh, {SUBSTRATE: (210e9, 0.3), LAYER: (E_layer, 0.3)}, "strain", 2,
                                     clamped=lambda p: p[0] < 1e-12)

    load = np.random.default_rng(1).standard_normal((body(105e9).n_dofs, 3))
    sub_key = (SUBSTRATE, *map(float, assemble.lame_parameters(210e9, 0.3, "strain")))
    sub_K = assemble._mesh_bases(mesh, 2)[3][sub_key]
    u_reused = body(420e9).solve(load)
    assert assemble._mesh_bases(mesh, 2)[3][sub_key] is sub_K  # the substrate's matrix was not assembled again
    assemble._MESH_BASES.clear()
    fresh = body(420e9)
    assert np.array_equal(u_reused, fresh.solve(load))
    assert np.array_equal(fresh.solve_free(load[fresh.free_dofs]), fresh.solve(load)[fresh.free_dofs])
    assert not np.array_equal(u_reused, body(105e9).solve(load))  # the layer's modulus does count
