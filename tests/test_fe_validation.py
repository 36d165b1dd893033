"""FE building blocks against closed-form solutions (Hertz line contact, Timoshenko cantilever)."""

from __future__ import annotations

import numpy as np
import pytest

from coatgear.stiffness.fe.validation import cantilever_tip_deflection, hertz_cylinder_on_flat


@pytest.fixture(scope="module")
def hertz():
    return hertz_cylinder_on_flat(fine_size_m=8e-6, grid_spacing_m=16e-6, fine_radius_factor=1.5)


def test_hertz_half_width_and_peak_pressure_within_2_percent(hertz):
    """Cylinder R = 10 mm on a block, w = 300 kN/m, steel: a ≈ 182 µm, p0 ≈ 1.05 GPa (Johnson 1985 §4.3)."""
    assert hertz["a_fe_m"] == pytest.approx(hertz["a_hertz_m"], rel=0.02)
    assert hertz["p0_fe_Pa"] == pytest.approx(hertz["p0_hertz_Pa"], rel=0.02)
    # the largest nodal pressure itself, not only the fitted ellipse
    assert hertz["p_max_node_Pa"] == pytest.approx(hertz["p0_hertz_Pa"], rel=0.02)


def test_hertz_pressure_is_elliptical_and_balances_the_load(hertz):
    x, p = hertz["x_m"], hertz["pressure_Pa"]
    ref = hertz["p0_hertz_Pa"] * np.sqrt(np.clip(1 - (x / hertz["a_hertz_m"]) ** 2, 0, None))
    inner = np.abs(x) < 0.8 * hertz["a_hertz_m"]
    assert np.max(np.abs(p[inner] - ref[inner])) < 0.03 * hertz["p0_hertz_Pa"]  # no node-to-node oscillation
    assert np.all(p >= 0) and np.all(p[np.abs(x) > 1.15 * hertz["a_hertz_m"]] == 0)  # no tension, zone found
    assert hertz["force_check_N_per_m"] == pytest.approx(3.0e5, rel=1e-9)


@pytest.mark.parametrize("plane", ["stress", "strain"])
def test_cantilever_tip_deflection_within_1_percent_of_timoshenko(plane):
    """L/h = 10 clamped beam, parabolic end shear; Timoshenko with Cowper's κ."""
    r = cantilever_tip_deflection(plane=plane)
    assert r["applied_force_check_N_per_m"] == pytest.approx(1e4, rel=1e-12)
    assert r["tip_deflection_fe_m"] == pytest.approx(r["tip_deflection_timoshenko_m"], rel=0.01)
    # the test can fail: Euler–Bernoulli alone is 0.8 % off, the wrong plane assumption 9 %
    other = cantilever_tip_deflection(plane="strain" if plane == "stress" else "stress")
    assert abs(other["tip_deflection_fe_m"] / r["tip_deflection_timoshenko_m"] - 1) > 0.05
