"""Static contact stresses (coatgear.stiffness.contact_stress): published values and exact identities.

Units: a = 1, p0 = 1 unless stated (the fields are linear in p0 and scale with a).
Sign convention: tension positive, z into the body, surface σ_z = −p, τ_xz = −q, q = μp acting in +x.
"""


import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from coatgear.stiffness.contact_stress import (
    hertz_axis_stress,
    interface_stresses,
    layered_stress,
    layered_stress_grid,
    mcewen_stress,
    peak_von_mises,
    surface_tensile_max,
)

E = 210e9
STIFF = (E, 0.3, 2.0 * E, 0.25)  # (E_s, ν_s, E_c, ν_c)
SOFT = (E, 0.3, 0.5 * E, 0.35)


def _fields(s):
    return s.sigma_x_Pa, s.sigma_z_Pa, s.tau_xz_Pa


# --------------------------------------------------------------------------- homogeneous (McEwen / Hertz)


def test_axis_formulas_johnson():
    """Axis x = 0, frictionless: σ_z = −p0 a/√(a²+z²), σ_x = −p0[(a²+2z²)/(a√(a²+z²)) − 2z/a] (Johnson Eq. 4.50)."""
    z = np.linspace(0.0, 5.0, 51) * 2e-4
    s = mcewen_stress(0.0, z, 2e-4, 1.3e9, 0.0)
    sx, sz = hertz_axis_stress(z, 2e-4, 1.3e9)
    assert np.allclose(s.sigma_z_Pa, -1.3e9 * 2e-4 / np.sqrt(4e-8 + z**2), rtol=0, atol=1e-6 * 1.3e9)
    assert np.allclose(s.sigma_x_Pa, sx, rtol=0, atol=1e-6 * 1.3e9)
    assert np.allclose(s.sigma_z_Pa, sz, rtol=0, atol=1e-6 * 1.3e9)
    assert np.allclose(s.tau_xz_Pa, 0.0, atol=1e-12)


@pytest.mark.parametrize("mu", [0.0, 0.2])
def test_surface_tractions(mu):
    """Surface under the contact: σ_z = −p, τ_xz = −μp, σ_x = −p − 2μp0 x/a; outside: σ_z = τ_xz = 0 (Johnson Eq. 7.19/7.20)."""
    x = np.linspace(-0.999, 0.999, 201)
    p = np.sqrt(1 - x**2)
    s = mcewen_stress(x, 0.0, 1.0, 1.0, mu)
    assert np.max(np.abs(s.sigma_z_Pa + p)) < 1e-12
    assert np.max(np.abs(s.tau_xz_Pa + mu * p)) < 1e-12
    assert np.max(np.abs(s.sigma_x_Pa + p + 2 * mu * x)) < 1e-12
    xo = np.concatenate([np.linspace(-5, -1.001, 50), np.linspace(1.001, 5, 50)])
    so = mcewen_stress(xo, 0.0, 1.0, 1.0, mu)
    assert np.max(np.abs(so.sigma_z_Pa)) < 1e-12 and np.max(np.abs(so.tau_xz_Pa)) < 1e-12


def test_hertz_peaks_johnson():
    """Johnson §4.3 / Fig. 4.6: max in-plane shear 0.300 p0 at z = 0.786 a; max von Mises (plane strain,
    ν = 0.3) 0.557 p0 at z = 0.70 a (issue #20: within 2 %), both on the axis."""
    tau = minimize_scalar(lambda z: -mcewen_stress(0.0, z, 1.0, 1.0).max_shear_Pa, bounds=(0.2, 2), method="bounded")
    assert -tau.fun == pytest.approx(0.300, abs=0.0006) and tau.x == pytest.approx(0.786, abs=0.002)
    vm = minimize_scalar(lambda z: -mcewen_stress(0.0, z, 1.0, 1.0, nu=0.3).von_mises_Pa, bounds=(0.2, 2), method="bounded")
    assert -vm.fun == pytest.approx(0.557, rel=0.02) and vm.x == pytest.approx(0.70, abs=0.01)
    # the axis is the maximum of the whole field
    x, z = np.linspace(-1, 1, 81), np.linspace(0.0, 2, 81)
    assert mcewen_stress(x[None, :], z[:, None], 1.0, 1.0).max_shear_Pa.max() <= -tau.fun + 1e-9


@pytest.mark.parametrize("mu", [0.05, 0.1, 0.3])
def test_trailing_edge_tension_mcewen(mu):
    """Surface σ_x at x = −a is +2μp0 (tension; McEwen 1949, Johnson §7.2), and it is the surface maximum."""
    assert mcewen_stress(-1.0, 0.0, 1.0, 1.0, mu).sigma_x_Pa == pytest.approx(2 * mu, abs=1e-12)
    x = np.linspace(-3, 3, 6001)
    sx = mcewen_stress(x, 0.0, 1.0, 1.0, mu).sigma_x_Pa
    assert sx.max() == pytest.approx(2 * mu, abs=1e-12) and x[np.argmax(sx)] == pytest.approx(-1.0, abs=1e-9)


def test_friction_moves_max_to_surface():
    """Johnson §7.2 (Smith & Liu 1953): with friction the maximum moves up and forward and reaches the
    surface at μ ≈ 0.3.  Here: von Mises (plane strain, ν = 0.3) is subsurface at μ = 0.25 and at the
    surface at μ = 0.3; the in-plane max shear (whose surface value is exactly μp0) at μ ≈ 0.375."""
    x, z = np.linspace(-1.5, 1.5, 301), np.linspace(0, 1, 201)

    def loc(mu, field):
        v = getattr(mcewen_stress(x[None, :], z[:, None], 1.0, 1.0, mu), field)
        iz, ix = np.unravel_index(np.argmax(v), v.shape)
        return z[iz], x[ix], v[iz, ix]

    depths = [loc(mu, "max_shear_Pa")[0] for mu in (0.0, 0.1, 0.2, 0.3, 0.37)]
    assert all(np.diff(depths) < 0) and depths[0] == pytest.approx(0.785, abs=0.006) and depths[-1] > 0.05
    z38, _, v38 = loc(0.38, "max_shear_Pa")
    assert z38 == 0.0 and v38 == pytest.approx(0.38, abs=1e-9)
    assert loc(0.25, "von_mises_Pa")[0] > 0.3
    assert loc(0.30, "von_mises_Pa")[0] == 0.0
    assert loc(0.2, "max_shear_Pa")[1] > 0.3  # moves forward (+x, the direction of the traction)


# --------------------------------------------------------------------------- layered half-plane


def test_fourier_transform_of_hertz_load():
    """The unsubtracted transform (p̂ = p0 a π J1(ka)/k, q̂ = μp̂, homogeneous kernels) reproduces the
    closed form at depth to 1e-6 p0: checks the load transforms and the sign conventions of both load cases."""
    x, z = np.linspace(-2.5, 2.5, 41), np.linspace(0.05, 2.0, 25)
    for mu in (0.0, 0.3):
        h = mcewen_stress(x[None, :], z[:, None], 1.0, 1.0, mu)
        g = layered_stress_grid(x, z, 1.0, 1.0, mu, E, 0.3, E, 0.3, 0.5, subtract=False)
        for a, b in zip(_fields(g), _fields(h)):
            assert np.max(np.abs(a - b)) < 1e-6


@pytest.mark.parametrize("mat,lam", [(STIFF, 0.2), (SOFT, 1.0), (STIFF, 2.0)])
def test_subtraction_matches_direct_integration(mat, lam):
    """Closed form + difference kernel = the full kernels integrated directly (z > 0), to 1e-6 p0."""
    x, z = np.linspace(-2, 2, 21), np.linspace(0.05, 3.0, 30)
    g1 = layered_stress_grid(x, z, 1.0, 1.0, 0.2, *mat, lam)
    g2 = layered_stress_grid(x, z, 1.0, 1.0, 0.2, *mat, lam, subtract=False)
    for a, b in zip(_fields(g1), _fields(g2)):
        assert np.max(np.abs(a - b)) < 1e-6


def test_identity_layer_equals_substrate():
    """E_c = E_s, ν_c = ν_s: the closed form everywhere, surface and interface included (≤ 1e-6 p0)."""
    x, z = np.linspace(-3, 3, 61), np.concatenate([[0.0], np.linspace(0.01, 3, 40), [0.3]])
    g = layered_stress_grid(x, z, 1.0, 1.0, 0.15, E, 0.3, E, 0.3, 0.3)
    h = mcewen_stress(x[None, :], z[:, None], 1.0, 1.0, 0.15)
    for a, b in zip(g, h):
        assert np.max(np.abs(a - b)) < 1e-6


def test_quadrature_converged():
    """Halving the panels (twice the nodes) changes the field by < 1e-7 p0."""
    x, z = np.linspace(-2, 2, 31), np.linspace(0, 1.5, 31)
    for mat, lam in ((STIFF, 0.2), (SOFT, 1.0)):
        g1 = layered_stress_grid(x, z, 1.0, 1.0, 0.1, *mat, lam)
        g2 = layered_stress_grid(x, z, 1.0, 1.0, 0.1, *mat, lam, refine=2)
        for a, b in zip(_fields(g1), _fields(g2)):
            assert np.max(np.abs(a - b)) < 1e-7


def test_thick_and_thin_layer_limits():
    """t ≫ a: the coat-material homogeneous field near the surface (error ∝ a/t);
    t ≪ a: the substrate's field below the layer (error ∝ t/a); both = McEwen (material-independent)."""
    x, z = np.linspace(-2, 2, 17), np.linspace(0, 2, 9)
    h = mcewen_stress(x[None, :], z[:, None], 1.0, 1.0, 0.1)

    def err(lam, zz=z, hh=h):
        g = layered_stress_grid(x, zz, 1.0, 1.0, 0.1, *STIFF, lam)
        return max(np.max(np.abs(a - b)) for a, b in zip(_fields(g), _fields(hh)))

    e20, e80 = err(20.0), err(80.0)
    assert e20 < 0.03 and e80 < e20 / 3
    zb = np.linspace(0.1, 2, 6)
    hb = mcewen_stress(x[None, :], zb[:, None], 1.0, 1.0, 0.1)
    e1, e2 = err(0.04, zb, hb), err(0.01, zb, hb)
    assert e1 < 0.05 and e2 < e1 / 3


def test_thin_layer_membrane_stress():
    """t ≪ a: in the layer σ_z, τ_xz are the surface tractions and ε_x is the substrate's surface strain,
    so σ_x,c = E′_c[ε_x,s + ν_c(1+ν_c)σ_z/E_c] (plane strain), ε_x,s from the McEwen surface field."""
    Es, ns, Ec, nc = STIFF
    x = np.linspace(-0.5, 0.5, 5)
    h = mcewen_stress(x, 0.0, 1.0, 1.0, 0.1)
    ex = ((1 - ns**2) * h.sigma_x_Pa - ns * (1 + ns) * h.sigma_z_Pa) / Es
    sxc = Ec / (1 - nc**2) * (ex + nc * (1 + nc) * h.sigma_z_Pa / Ec)
    errs = []
    for lam in (0.02, 0.005):
        g = layered_stress_grid(x, [0.0], 1.0, 1.0, 0.1, *STIFF, lam)
        errs.append(np.max(np.abs(g.sigma_x_Pa[0] - sxc)))
    assert errs[1] < 0.02 and errs[1] < errs[0] / 2.5  # O(t/a)
    assert np.max(np.abs(sxc - h.sigma_x_Pa)) > 0.3  # the check is not trivial: the layer's σ_x differs


@pytest.mark.parametrize("mat", [STIFF, SOFT])
def test_interface_continuity_and_strain_compatibility(mat):
    """Across z = t: σ_z, τ_xz continuous; σ_x jumps so that ε_x = [(1−ν²)σ_x − ν(1+ν)σ_z]/E is continuous."""
    Es, ns, Ec, nc = mat
    t = 0.4
    x = np.linspace(-2, 2, 41)
    above = layered_stress_grid(x, [t], 1.0, 1.0, 0.2, *mat, t)  # z = t is the layer side
    below = layered_stress_grid(x, [t * (1 + 1e-12)], 1.0, 1.0, 0.2, *mat, t)
    assert np.max(np.abs(above.sigma_z_Pa - below.sigma_z_Pa)) < 1e-8
    assert np.max(np.abs(above.tau_xz_Pa - below.tau_xz_Pa)) < 1e-8
    ec = ((1 - nc**2) * above.sigma_x_Pa - nc * (1 + nc) * above.sigma_z_Pa) / Ec
    es = ((1 - ns**2) * below.sigma_x_Pa - ns * (1 + ns) * below.sigma_z_Pa) / Es
    assert np.max(np.abs(ec - es)) * Es < 1e-8
    assert np.max(np.abs(above.sigma_x_Pa - below.sigma_x_Pa)) > 0.05  # a real jump
    sz, txz = interface_stresses(x, 1.0, 1.0, 0.2, *mat, t)
    assert np.allclose(sz, above.sigma_z_Pa[0]) and np.allclose(txz, above.tau_xz_Pa[0])


def test_equilibrium_resultants():
    """∫σ_z dx = −P = −πp0a/2 and ∫τ_xz dx = −μP at any depth (layer: 0.5 a, substrate: 1.5 a; t = a).

    Trapezoid on x ∈ [−60a, 60a] (within 5e-4 p0a) plus the tails: the closed-form part integrated to 1e5 a; the layer's
    correction decays like 1/x² in τ_xz (its shear-load kernel is O(|k|) at small k) and like 1/x³ in σ_z
    (normal-load kernel O(k²), shear-load kernel O(k|k|)): tail ≈ L (Δf(L) + Δf(−L))/(power − 1)."""
    mu, P, L = 0.2, np.pi / 2, 60.0
    x = np.linspace(-L, L, 3001)
    depths = (0.5, 1.5)
    grid = layered_stress_grid(x, depths, 1.0, 1.0, mu, *STIFF, 1.0)
    for i, depth in enumerate(depths):
        _check_resultants(x, xt := np.geomspace(L, 1e5, 4001), L, depth, mu, P,
                          grid.sigma_z_Pa[i], grid.tau_xz_Pa[i])


def _check_resultants(x, xt, L, depth, mu, P, sigma_z, tau_xz):
    h = mcewen_stress(x, depth, 1.0, 1.0, mu)
    ht, hmt = mcewen_stress(xt, depth, 1.0, 1.0, mu), mcewen_stress(-xt, depth, 1.0, 1.0, mu)
    for f, fh, tail, power, target in (
        (sigma_z, h.sigma_z_Pa, ht.sigma_z_Pa + hmt.sigma_z_Pa, 3, -P),
        (tau_xz, h.tau_xz_Pa, ht.tau_xz_Pa + hmt.tau_xz_Pa, 2, -mu * P),
    ):
        d = f - fh  # the layer's correction decays like 1/x^power: ∫_L^∞ = L d(L)/(power − 1)
        total = np.trapezoid(f, x) + L * (d[0] + d[-1]) / (power - 1) + np.trapezoid(tail, xt)
        assert total == pytest.approx(target, abs=5e-4)


def test_pointwise_equals_grid_and_units():
    """layered_stress at scattered points = the grid; the field scales with p0 and with a (x/a, z/a)."""
    a, p0, t = 3e-4, 1.2e9, 1e-4
    x, z = np.linspace(-2 * a, 2 * a, 9), np.linspace(0, 2 * a, 7)
    g = layered_stress_grid(x, z, a, p0, 0.1, *STIFF, t)
    X, Z = np.meshgrid(x, z)
    rng = np.random.default_rng(1)
    idx = rng.permutation(X.size)[:20]
    pt = layered_stress(X.ravel()[idx], Z.ravel()[idx], a, p0, 0.1, *STIFF, t)
    assert np.allclose(pt.von_mises_Pa, g.von_mises_Pa.ravel()[idx], rtol=1e-12)
    gu = layered_stress_grid(x / a, z / a, 1.0, 1.0, 0.1, *STIFF, t / a)
    assert np.allclose(g.sigma_x_Pa, p0 * gu.sigma_x_Pa, rtol=0, atol=1e-9 * p0)


def test_helpers_and_stiff_coating_trends():
    """Helpers agree with the field; a thin stiff layer raises the trailing-edge tension above 2μp0 and a
    soft one lowers it (membrane limit, see test_thin_layer_membrane_stress); identity layer → 2μp0 at x = −a;
    identity peak von Mises = the Hertz 0.557 p0 at 0.70 a."""
    mu = 0.1
    s_id, x_id = surface_tensile_max(1.0, 1.0, mu, E, 0.3, E, 0.3, 0.5)
    assert s_id == pytest.approx(2 * mu, abs=1e-6) and x_id == pytest.approx(-1.0, abs=0.01)
    s_stiff, x_stiff = surface_tensile_max(1.0, 1.0, mu, *STIFF, 0.05, n=601, x_range_a=1.5)
    s_soft, _ = surface_tensile_max(1.0, 1.0, mu, *SOFT, 0.05, n=601, x_range_a=1.5)
    assert s_stiff > 1.15 * s_id and s_soft < 0.85 * s_id and x_stiff == pytest.approx(-1.0, abs=0.01)
    pk = peak_von_mises(1.0, 1.0, mu, *STIFF, 0.5)
    v, xv, zv = pk["layer"]
    assert 0.0 <= zv <= 0.5
    assert layered_stress(xv, zv, 1.0, 1.0, mu, *STIFF, 0.5).von_mises_Pa == pytest.approx(v, rel=1e-12)
    pk_id = peak_von_mises(1.0, 1.0, 0.0, E, 0.3, E, 0.3, 0.5)
    assert pk_id["substrate"][0] == pytest.approx(0.557, rel=0.005)
    assert pk_id["substrate"][2] == pytest.approx(0.70, abs=0.02)


def test_bad_input():
    with pytest.raises(ValueError, match="thickness"):
        layered_stress_grid([0.0], [0.0], 1.0, 1.0, 0.0, *STIFF, 0.0)
    with pytest.raises(ValueError, match="half-width"):
        layered_stress_grid([0.0], [0.0], -1.0, 1.0, 0.0, *STIFF, 0.1)
    with pytest.raises(ValueError, match="depth"):
        layered_stress_grid([0.0], [-0.1], 1.0, 1.0, 0.0, *STIFF, 0.1)


@pytest.mark.parametrize("mat,lam", [(STIFF, 0.3), (SOFT, 1.5)])
def test_layered_surface_tractions(mat, lam):
    """Coated surface: σ_z = −p, τ_xz = −μp under the contact and 0 outside (the boundary rows of the 6×6
    system), to 1e-6 p0, while σ_x differs from the homogeneous −p − 2μp0x/a."""
    mu = 0.2
    x = np.linspace(-2.5, 2.5, 101)
    p = np.sqrt(np.clip(1 - x**2, 0, None))
    g = layered_stress_grid(x, [0.0], 1.0, 1.0, mu, *mat, lam)
    assert np.max(np.abs(g.sigma_z_Pa[0] + p)) < 1e-6
    assert np.max(np.abs(g.tau_xz_Pa[0] + mu * p)) < 1e-6
    assert np.max(np.abs(g.sigma_x_Pa[0] - mcewen_stress(x, 0.0, 1.0, 1.0, mu).sigma_x_Pa)) > 0.05


@pytest.mark.parametrize("mat", [STIFF, SOFT])
def test_same_system_as_coating_module(mat):
    """The normal-load coefficients give the surface compliance ratio R(kt) of
    coating.layered_surface_ratio (its own 6×6 solve, used by the stiffness model) to 1e-9
    (2e-10 at kt = 0.02, where that solve loses digits; ~1e-15 above kt = 1)."""
    from coatgear.stiffness.coating import _airy_rows, layered_surface_ratio
    from coatgear.stiffness.contact_stress import _layer_coefficients

    Es, ns, Ec, nc = mat
    tau = np.geomspace(0.02, 30.0, 40)
    c = _layer_coefficients(tau, *mat)[:, :, 0]
    Ecp, ncp = Ec / (1 - nc**2), nc / (1 - nc)
    uza = _airy_rows(-1.0, ncp, Ecp, np.zeros_like(tau))[3]
    uzc = _airy_rows(+1.0, ncp, Ecp, -tau)[3]
    R = (np.sum(uza * c[:, 0:2], -1) + np.sum(uzc * c[:, 2:4], -1)) * Es / (1 - ns**2) / 2.0
    assert np.allclose(R, layered_surface_ratio(tau, *mat), rtol=1e-9, atol=0)


def test_the_surface_tension_of_a_stiff_thick_layer_beyond_the_contact_is_found():
    """E_c/E_s = 3, t/a = 2, μ = 0.1: the largest surface σ_x is 0.0477 p0 at x ≈ −5.06a (FE of the coated
    half-plane, docs/stresses.md, *Against FE*); a fixed ±3a window returned a compression (−0.0005 p0)."""
    from coatgear.stiffness.flank_stresses import normalized_peaks

    s, x = surface_tensile_max(1.0, 1.0, 0.1, 210e9, 0.3, 630e9, 0.3, 2.0)
    assert s == pytest.approx(0.0477, abs=3e-4) and x == pytest.approx(-5.06, abs=0.05)
    narrow, _ = surface_tensile_max(1.0, 1.0, 0.1, 210e9, 0.3, 630e9, 0.3, 2.0, x_range_a=3.0)
    assert narrow < 0.0  # the old window's edge value: what the wider window fixes
    peaks = normalized_peaks(2.0, 0.1, 210e9, 0.3, 630e9, 0.3)
    assert peaks["surf_sx"] == pytest.approx(s, rel=2e-3) and peaks["surf_x"] == pytest.approx(x, abs=0.05)
