"""FE of the coated half-plane under the Hertz load against Johnson (1985) and the Fourier solution (issue #20).

The FE (coatgear.stiffness.fe.layered_halfplane: gmsh-graded P2 triangles, Flamant far field) is
independent of the transform of contact_stress; the two share only the load and the conventions.
Default run: the uncoated Hertz peaks and one coated point on the coarse mesh (a few seconds); the
12-point grid of the issue with its 2× refinement is `extended` (benchmarks/bench_layered_fe.py prints
the same table: docs/stresses.md, *Verification against FE*).
"""

from __future__ import annotations

import numpy as np
import pytest

from coatgear.stiffness.contact_stress import mcewen_stress
from coatgear.stiffness.fe.assemble import lame_parameters
from coatgear.stiffness.fe.layered_halfplane import (PEAK_QUANTITIES, compare_layered, fe_peaks, flamant_displacement,
                                                      solve_layered_halfplane)

A_M, P0_PA, E_PA = 1e-4, 1e9, 210e9
#: element sizes of the default run's FE: twice the default (h = a/10 at the contact, a/10⁵ at its edges)
COARSE = 2.0


def test_flamant_displacement_differentiates_to_the_flamant_stress():
    """The far-field displacement the FE prescribes: its strains give Flamant's stresses (Johnson Eq. 2.16)."""
    E, nu, P, Q = E_PA, 0.3, 1e5, 3e4
    lam, mu = lame_parameters(E, nu, "strain")
    h = 1e-6
    for x, z in [(0.3, 1.0), (-2.0, 0.5), (1.5, 0.1), (-0.2, 2.0)]:
        def u(x, z):
            return np.array(flamant_displacement(x, z, P, Q, E, nu))
        dx, dz = (u(x + h, z) - u(x - h, z)) / (2 * h), (u(x, z + h) - u(x, z - h)) / (2 * h)
        exx, ezz, gxz = dx[0], dz[1], dz[0] + dx[1]
        fe = np.array([lam * (exx + ezz) + 2 * mu * exx, lam * (exx + ezz) + 2 * mu * ezz, mu * gxz])
        r4 = (x * x + z * z) ** 2
        ref = -(2 / np.pi) * np.array([P * x * x * z + Q * x**3, P * z**3 + Q * x * z * z,
                                       P * x * z * z + Q * x * x * z]) / r4
        np.testing.assert_allclose(fe, ref, rtol=1e-6)
    # the surface settlement of Johnson Eq. 2.19b: u_z = −2(1−ν²)P/(πE) ln|x| + C
    xs = np.array([0.5, 2.0])
    uz = flamant_displacement(xs, 0.0, P, 0.0, E, nu)[1]
    assert uz[1] - uz[0] == pytest.approx(-2 * (1 - nu**2) * P / (np.pi * E) * np.log(4.0), rel=1e-12)


@pytest.fixture(scope="module")
def uncoated():
    """Homogeneous FE, frictionless and with μ = 0.1, coarse mesh."""
    return {mu: solve_layered_halfplane(A_M, P0_PA, mu, E_PA, 0.3, size_scale=COARSE) for mu in (0.0, 0.1)}


def test_uncoated_fe_reproduces_johnson_hertz_peaks(uncoated):
    """Johnson §4.3: τ_max 0.300 p0 at 0.786a, von Mises (ν = 0.3) 0.557 p0 at 0.70a; McEwen: surface
    σ_x = 2μp0 at x = −a.  Issue #20: the peaks within 2 % (locations to the mesh's resolution, h = a/10)."""
    pk = fe_peaks(uncoated[0.0])
    tmax, x_t, z_t = pk["max_shear"]
    vm, x_v, z_v = pk["von_mises"]
    assert tmax / P0_PA == pytest.approx(0.300, rel=0.02)
    assert vm / P0_PA == pytest.approx(0.557, rel=0.02)
    assert abs(x_t) <= 0.1 * A_M and z_t / A_M == pytest.approx(0.786, abs=0.05)
    assert abs(x_v) <= 0.1 * A_M and z_v / A_M == pytest.approx(0.70, abs=0.05)
    st, x_s, _ = fe_peaks(uncoated[0.1])["surface_tension"]
    assert st / P0_PA == pytest.approx(2 * 0.1, rel=0.02)
    assert x_s / A_M == pytest.approx(-1.0, abs=1e-3)  # at the edge vertex or its neighbour outside


def test_uncoated_fe_field_matches_mcewen_everywhere_near_the_contact(uncoated):
    """Not only the peaks: the nodal stresses near the contact (|x| ≤ 3a, z ≤ 2a) are McEwen's to 1e-3 p0
    in the median (edge vertices x = ±a excepted: the field's square-root edge, resolved separately)."""
    sol = uncoated[0.1]
    V, cnt = sol.nodal([0])
    X, Z = sol.nodes_m
    near = (cnt > 0) & (np.abs(X) <= 3 * A_M) & (Z <= 2 * A_M) & (np.abs(np.abs(X) - A_M) + Z > 0.05 * A_M)
    ref = mcewen_stress(X[near], Z[near], A_M, P0_PA, 0.1)
    for fe, an in zip(V[:, near], (ref.sigma_x_Pa, ref.sigma_z_Pa, ref.tau_xz_Pa)):
        err = np.abs(fe - an) / P0_PA
        assert np.median(err) < 1e-3
        assert err.max() < 1e-2


def _check_row(row, tol_pct):
    for q in PEAK_QUANTITIES:
        assert abs(row[q]["difference_pct"]) < tol_pct, (q, row[q])


def test_coated_fe_matches_analytic_one_point():
    """E_c/E_s = 2, t/a = 0.5, μ = 0.1 on the coarse mesh: interface shear, layer von Mises and surface
    tension within the issue's 5 % (measured: 0.2 %, so 1 % guards against a regression of either side)."""
    row = compare_layered(2.0, 0.5, 0.1, refine=False, size_scale=COARSE)
    _check_row(row, 5.0)
    _check_row(row, 1.0)


GRID = [(e, t) for e in (0.5, 2.0, 3.0) for t in (0.2, 0.5, 1.0, 2.0)]


@pytest.mark.extended
@pytest.mark.parametrize("E_ratio,t_over_a", GRID)
def test_coated_fe_matches_analytic_grid(E_ratio, t_over_a):
    """Issue #20's grid, μ = 0.1: analytic and FE within 5 %, and the FE's own 2× refinement uncertainty
    well below that (so the agreement is not a coarse mesh's accident)."""
    row = compare_layered(E_ratio, t_over_a, 0.1)
    _check_row(row, 5.0)
    for q in PEAK_QUANTITIES:
        assert row[q]["fe_uncertainty"] < 0.01 * row[q]["analytic"], (q, row[q])
