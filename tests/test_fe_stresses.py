"""Coating stresses of the gear FE model's own solution (coatgear.stiffness.fe.stresses; docs/stresses.md,
*FE stresses of the gear model*) and their report table.

The physics runs at the default contact-band mesh (12 µm elements, 8 grid nodes per Hertz half-width) with
a lighter far field: the band, and with it the contact stresses, is the default one's to the printed digits
(measured), at half the cost. Two tables, about 40 CPU-s: CI's extended step. The default run checks the
rows and the friction direction on the coarse test mesh (tests/test_fe_model.py).
"""

from __future__ import annotations

import numpy as np
import pytest

from coatgear.report.fe_stresses import DIFFER, UNRESOLVED, WITHIN, fe_stresses_html, stress_verdict
from coatgear.stiffness.builtin import Coating, Material

STEEL = Material(210e9, 0.3)
T_P = 60.0


def test_the_verdict_is_never_finer_than_the_fe_resolution():
    assert stress_verdict(1.02, 0.01) == WITHIN
    assert stress_verdict(1.04, 0.02) == UNRESOLVED  # 4 % off with a 2 % resolution: could be either
    assert stress_verdict(1.30, 0.05) == DIFFER
    assert stress_verdict(0.55, 0.20) == UNRESOLVED  # 45 % off, but the mesh moves it by 20 %
    assert stress_verdict(1.00, float("nan")) == UNRESOLVED
    html = fe_stresses_html([{"case": "stiff@fe", "gear": "pinion", "quantity": "interface_shear_max",
                              "n_rows": 9, "ratio_median": 1.01, "ratio_min": 0.98, "ratio_max": 1.04,
                              "fe_rel_unc_median": 0.004, "fe_rel_unc_max": 0.01}], {"stiff@fe": "E_c = 420 GPa"})
    assert "interface shear" in html and "1.010" in html and "0.4 %" in html and WITHIN in html


@pytest.fixture(scope="module")
def mid_settings():
    from coatgear.stiffness.fe import FEStiffnessSettings

    return FEStiffnessSettings(n_positions=8, teeth_per_gear=3, layer_far_size_factor=4.0, tooth_size_m=0.8e-3,
                               rim_size_m=3e-3, growth_rate=0.4)


def _single_contact_rows(S, g):
    """Rows of single contact away from the tip corners (the FE contact at a corner is singular)."""
    single = S.groupby(["mesh_phase", "gear"])["pair"].transform("size") == 1
    return S[single & (S["s_m"] - g.s_start_m > 1e-3) & (g.s_end_m - S["s_m"] > 1e-3)]


@pytest.mark.extended
def test_uncoated_fe_stresses_reproduce_hertz_and_mcewen_below_the_surface(paper_geometry, mid_settings):
    """The uncoated gear's own FE field under its own contact pressure: the largest von Mises stress is
    0.557 p0 at 0.70 a (plane strain, ν = 0.3, μ = 0; Johnson 1985 §4.3) within 3 %, and 0.03 a in depth plus
    a tenth of a; FE against the analytic model at the FE's own force: p0 within 3 %, the substrate von Mises
    within 5 %. The surface tension 2μp0 at the contact edge (McEwen) converges like √h (docs/stresses.md):
    on this mesh it is 40–60 % low, which the refined mesh's change must show (it is not hidden)."""
    from coatgear.stiffness.fe import fe_stiffness_and_stresses
    from coatgear.stiffness.fe.stresses import analytic_at_fe_rows

    g = paper_geometry
    _, _, S = fe_stiffness_and_stresses(g, STEEL, None, T_P, 0.0, mid_settings)
    rows = _single_contact_rows(S, g)
    assert len(rows) >= 8
    vm = rows["von_mises_substrate_max_Pa"] / rows["p0_Pa"]
    depth = rows["von_mises_substrate_depth_m"] / rows["half_width_m"]
    np.testing.assert_allclose(vm, 0.557, rtol=0.03)
    np.testing.assert_allclose(depth, 0.70, atol=0.10)
    cmp = analytic_at_fe_rows(g, STEEL, None, T_P, 0.0, rows)
    np.testing.assert_allclose(cmp["p0_ratio"], 1.0, atol=0.03)
    np.testing.assert_allclose(cmp["von_mises_substrate_max_ratio"], 1.0, atol=0.05)


@pytest.mark.extended
def test_coated_fe_stresses_against_the_analytic_layer_model(paper_geometry, mid_settings):
    """E_c = 420 GPa, 55 µm, μ = 0.1 (the paper's stiff case): the layer's von Mises and the interface shear of
    the FE solution lie within 10 % of the analytic layered-Hertz values at the FE's own force (measured: +1 to
    +9 % and −3 to +4 %), and the surface tension lies above it (measured +23 to +72 %: the whole gear's field
    carries the tooth's bending stress along the flank, 1–2 % of p0, which the half-plane has not); the friction
    direction puts the tension on the edge the traction pulls away from."""
    from coatgear.stiffness.fe import fe_stiffness_and_stresses
    from coatgear.stiffness.fe.stresses import analytic_at_fe_rows

    g = paper_geometry
    coat = Coating(55e-6, 420e9, 0.3)
    _, _, S = fe_stiffness_and_stresses(g, STEEL, coat, T_P, 0.1, mid_settings)
    rows = _single_contact_rows(S, g)
    cmp = analytic_at_fe_rows(g, STEEL, coat, T_P, 0.1, rows)
    np.testing.assert_allclose(cmp["von_mises_layer_max_ratio"], 1.0, atol=0.10)
    np.testing.assert_allclose(cmp["interface_shear_max_ratio"], 1.0, atol=0.10)
    assert (cmp["surface_tension_max_ratio"] > 1.0).all()
    assert (rows["interface_shear_max_Pa"] > 0).all() and (rows["von_mises_layer_depth_m"] <= 1.02 * 55e-6).all()
    away = (rows["s_m"] - g.s_pitch_m).abs() > 1e-3
    np.testing.assert_array_equal(np.sign(rows.loc[away, "surface_tension_x_over_a"]),
                                  -np.sign(rows.loc[away, "friction_coefficient_signed"]))


def test_the_fe_stress_figure_is_drawn_byte_identically(tmp_path):
    """The figure of the comparison table (figures/fe_stresses.py): three cases, a tip-corner row, an uncoated
    column without interface; drawn twice, the same bytes."""
    import pandas as pd

    from coatgear.figures.catalog import FE_STRESS_FIGURES

    rows = []
    for case, E in (("soft@fe", 105.0), ("uncoated@fe", 210.0), ("stiff@fe", 420.0)):
        for i, s in enumerate(np.linspace(0.011, 0.028, 12)):
            row = {"case": case, "E_c_GPa": E, "mesh_phase": i / 12, "pair": i % 2, "gear": "pinion", "s_m": s,
                   "normal_force_N": 1700.0, "near_tip_corner": i == 0}
            for q in ("half_width_m", "p0_Pa", "von_mises_layer_max_Pa", "von_mises_substrate_max_Pa",
                      "interface_shear_max_Pa", "surface_tension_max_Pa"):
                unit = "_m" if q.endswith("_m") else "_Pa"
                stem = q[: -len(unit)]
                v = np.nan if (E == 210.0 and q in ("von_mises_layer_max_Pa", "interface_shear_max_Pa")) else 5e8 + i
                row.update({f"fe_{q}": v, f"fe_{stem}_unc{unit}": 0.01 * v, f"analytic_{q}": 0.98 * v})
            rows.append(row)
    table = pd.DataFrame(rows)
    fig = FE_STRESS_FIGURES[0]
    a = fig.draw(table, str(tmp_path / "a"))
    b = fig.draw(table, str(tmp_path / "b"))
    assert [p.suffix for p in a] == [".png", ".svg"]
    assert a[0].read_bytes() == b[0].read_bytes() and a[0].stat().st_size > 20_000
