"""Static contact stresses of a (coated) flank: Hertz line contact with sliding friction.

Plane strain, x along the surface, z into the body (depth ≥ 0).  Load: the Hertz (elliptical)
pressure p(x) = p0 √(1 − x²/a²) and the sliding traction q(x) = μ p(x) acting on the body in +x.
Sign conventions (Johnson, *Contact Mechanics*, 1985, §2.1): tension positive; on the surface
σ_z = −p(x), τ_xz = −q(x).  With q in +x the surface tension 2 μ p0 is at x = −a (the trailing
edge of the contact when the counterface slides in +x over the body).

(1) Homogeneous half-plane, closed form (McEwen 1949; Johnson 1985 §7.2, Eqs. 7.19–7.20 with the
    auxiliary m, n of Eq. 7.18).  In a homogeneous half-plane loaded by tractions only, the stress
    does not depend on E or ν (plane strain: σ_y = ν(σ_x + σ_z) does).

(2) Bonded layer (E_c, ν_c, thickness t) on a half-plane (E_s, ν_s): the Fourier solution of
    :mod:`coatgear.stiffness.coating` (Airy function (A + Bz)e^{−kz} + (C + Dz)e^{kz} in the layer,
    (E + Fz)e^{−kz} below; Burmister; King & O'Sullivan 1987), here for both load types:
    normal  φ = f(z) cos kx   (σ_z = −k² f cos kx, σ_x = f″ cos kx, τ_xz = k f′ sin kx),
    shear   φ = g(z) sin kx   (σ_z = −k² g sin kx, σ_x = g″ sin kx, τ_xz = −k g′ cos kx),
    with f(0) = p̂/k², f′(0) = 0 and g(0) = 0, g′(0) = q̂/k.  The load transforms are
    p̂(k) = ∫ p cos kx dx = p0 a π J1(ka)/k and q̂ = μ p̂, so with s = ka, ζ = z/a, ξ = x/a
        σ(x, z) = p0 ∫₀^∞ (J1(s)/s) [H_N(sζ, st) trig_N(sξ) + μ H_T(sζ, st) trig_T(sξ)] ds.
    The homogeneous kernels (f = (1 + kz)e^{−kz}, g = z e^{−kz}) are subtracted and replaced by the
    closed form (1): the remaining kernel ΔH decays at least like e^{−kt} (the wave reflected at
    the interface), so the k-integral is truncated at s_max = 20 a/t (e^{−20} ≈ 2e−9) and integrated
    with 6-point Gauss–Legendre panels (geometric panels at small s where ΔH varies on the scale a/t, then
    panels of width h ≤ min(1, 4 a/max|x|) resolving cos(kx)).  Accuracy (tests): refinement
    changes the field by < 1e-7 p0; the unsubtracted transform of the homogeneous kernels
    reproduces the closed form to < 1e-6 p0.

Stress outputs are NamedTuples of arrays in Pa: σ_x, σ_z, τ_xz, σ_y (plane strain), von Mises,
in-plane maximum shear (σ1 − σ3)/2 of the (x, z) plane, principal stresses σ1 ≥ σ3 in that plane.
"""

from __future__ import annotations

from functools import lru_cache
from typing import NamedTuple

import numpy as np
from scipy.special import j1

from .coating import _airy_rows

__all__ = [
    "Stresses",
    "derived_stresses",
    "mcewen_stress",
    "hertz_axis_stress",
    "layered_stress",
    "layered_stress_grid",
    "interface_stresses",
    "surface_tensile_max",
    "surface_window_a",
    "surface_line",
    "peak_von_mises",
    "peak_max_shear",
    "hertz_line_contact",
]


class Stresses(NamedTuple):
    sigma_x_Pa: np.ndarray
    sigma_z_Pa: np.ndarray
    tau_xz_Pa: np.ndarray
    sigma_y_Pa: np.ndarray
    von_mises_Pa: np.ndarray
    max_shear_Pa: np.ndarray
    sigma_1_Pa: np.ndarray
    sigma_3_Pa: np.ndarray


def derived_stresses(sigma_x, sigma_z, tau_xz, nu) -> Stresses:
    """Plane strain σ_y = ν(σ_x + σ_z), von Mises, in-plane max shear and principal stresses.

    σ_vM = √(½[(σx−σy)² + (σy−σz)² + (σz−σx)²] + 3τ²);  τ_max = √(((σx−σz)/2)² + τ²) (Tresca/2 in the
    (x, z) plane, Johnson §4.3 / §7.2); σ1,3 = (σx+σz)/2 ± τ_max.  ``nu`` broadcasts (layer/substrate).
    """
    sx, sz, txz = (np.asarray(v, dtype=float) for v in (sigma_x, sigma_z, tau_xz))
    sy = np.asarray(nu, dtype=float) * (sx + sz)
    vm = np.sqrt(0.5 * ((sx - sy) ** 2 + (sy - sz) ** 2 + (sz - sx) ** 2) + 3.0 * txz**2)
    tmax = np.sqrt((0.5 * (sx - sz)) ** 2 + txz**2)
    mean = 0.5 * (sx + sz)
    return Stresses(sx, sz, txz, sy, vm, tmax, mean + tmax, mean - tmax)


def hertz_line_contact(force_per_length_N_per_m, radius_m, Estar_Pa):
    """Hertz line contact (Johnson Eqs. 4.43–4.45): a = √(4PR/(πE*)), p0 = 2P/(πa); returns (a_m, p0_Pa)."""
    a = np.sqrt(4.0 * force_per_length_N_per_m * radius_m / (np.pi * Estar_Pa))
    return a, 2.0 * force_per_length_N_per_m / (np.pi * a)


# --------------------------------------------------------------------------- (1) homogeneous closed form


def _mn(xi, zeta):
    """Johnson Eq. 7.18 (units of a): m² , n² = ½[√((1 − ξ² + ζ²)² + 4ξ²ζ²) ± (1 − ξ² + ζ²)], sgn m = sgn ζ, sgn n = sgn ξ."""
    b = 1.0 - xi**2 + zeta**2
    r = np.sqrt(b**2 + 4.0 * xi**2 * zeta**2)
    m = np.sqrt(np.maximum(0.5 * (r + b), 0.0))
    n = np.sign(xi) * np.sqrt(np.maximum(0.5 * (r - b), 0.0))
    # r − b loses precision where b > 0 dominates: n = ξζ/m there (m n = ξ ζ exactly)
    safe = (b > 0) & (m > 0)
    n = np.where(safe, xi * zeta / np.where(safe, m, 1.0), n)
    return m, n


def mcewen_stress(x_m, depth_m, a_m, p0_Pa, mu=0.0, nu=0.3) -> Stresses:
    """Stress at (x, z) of a homogeneous half-plane under p = p0√(1−x²/a²) and q = μp in +x.

    McEwen (1949), Johnson (1985) Eqs. 7.19 (normal part = Eq. 4.49 ff.) and 7.20:
        σ_x = −(p0/a)[m(1 + (z²+n²)/(m²+n²)) − 2z] + (q0/a)[n(2 − (z²−m²)/(m²+n²)) − 2x]
        σ_z = −(p0/a) m (1 − (z²+n²)/(m²+n²))   − (q0/a) n (m²−z²)/(m²+n²)
        τ_xz = −(p0/a) n (m²−z²)/(m²+n²)         − (q0/a)[m(1 + (z²+n²)/(m²+n²)) − 2z]
    with q0 = μ p0.  Checks (tests): surface σ_z = −p, τ_xz = −q, σ_x = −p − 2q0x/a under the contact.
    """
    xi = np.asarray(x_m, dtype=float) / a_m
    zeta = np.asarray(depth_m, dtype=float) / a_m
    xi, zeta = np.broadcast_arrays(xi, zeta)
    m, n = _mn(xi, zeta)
    mn2 = m**2 + n**2
    d = np.where(mn2 > 0, mn2, 1.0)
    r1 = (zeta**2 + n**2) / d
    r2 = (m**2 - zeta**2) / d
    q0 = mu * p0_Pa
    sx = -p0_Pa * (m * (1 + r1) - 2 * zeta) + q0 * (n * (2 + r2) - 2 * xi)
    sz = -p0_Pa * m * (1 - r1) - q0 * n * r2
    txz = -p0_Pa * n * r2 - q0 * (m * (1 + r1) - 2 * zeta)
    return derived_stresses(sx, sz, txz, nu)


def hertz_axis_stress(depth_m, a_m, p0_Pa):
    """On the axis x = 0, frictionless (Johnson Eq. 4.50 / 7.19): σ_z = −p0 a/√(a²+z²),
    σ_x = −p0[(a²+2z²)/(a√(a²+z²)) − 2z/a]; returns (σ_x, σ_z)."""
    z = np.asarray(depth_m, dtype=float)
    r = np.sqrt(a_m**2 + z**2)
    return -p0_Pa * ((a_m**2 + 2 * z**2) / (a_m * r) - 2 * z / a_m), -p0_Pa * a_m / r


# --------------------------------------------------------------------------- (2) layered half-plane


def _layer_coefficients(tau, E_s, nu_s, E_c, nu_c):
    """Coefficients (n, 6, 2) for τ = kt: columns normal (f(0)=1, f′(0)=0) and shear (f(0)=0, f′(0)=1) loads.

    Unknowns as in coating._layered_ratio_direct: layer (A + B w)e^{−w}, (C + D(w−τ))e^{w−τ};
    substrate (E + F(w−τ))e^{−(w−τ)}, w = kz.  Rows: f(0), f′(0) at the surface; σ_z, τ_xz, u_x, u_z
    continuous at w = τ (the sin-kx basis of the shear load has the same continuity rows).
    """
    tau = np.atleast_1d(np.asarray(tau, dtype=float))
    Ecp, ncp = E_c / (1 - nu_c**2), nu_c / (1 - nu_c)
    Esp, nsp = E_s / (1 - nu_s**2), nu_s / (1 - nu_s)
    n, zero = len(tau), np.zeros(len(tau))
    M = np.zeros((n, 6, 6))
    fa, fa1, _, _ = _airy_rows(-1.0, ncp, Ecp, zero)
    fc, fc1, _, _ = _airy_rows(+1.0, ncp, Ecp, -tau)
    M[:, 0, 0:2], M[:, 0, 2:4] = fa, fc
    M[:, 1, 0:2], M[:, 1, 2:4] = fa1, fc1
    la = _airy_rows(-1.0, ncp, Ecp, tau)
    lc = _airy_rows(+1.0, ncp, Ecp, zero)
    ls = _airy_rows(-1.0, nsp, Esp, zero)
    for r in range(4):
        # scale the displacement rows by E′_s so the system is O(1)
        sc = 1.0 if r < 2 else Esp
        M[:, 2 + r, 0:2], M[:, 2 + r, 2:4], M[:, 2 + r, 4:6] = sc * la[r], sc * lc[r], -sc * ls[r]
    rhs = np.zeros((n, 6, 2))
    rhs[:, 0, 0] = 1.0
    rhs[:, 1, 1] = 1.0
    return np.linalg.solve(M, rhs)


#: Gauss–Legendre points per panel and the cut s_max λ of the k-integral (λ = t/a). Against 8 points and
#: s_max = 45/λ they change the peaks of normalized_peaks (E_c/E_s ∈ {0.5, 2, 3}, λ = 0.03–10) and the
#: stress field by < 2e-8 relative at a quarter of the cost.
_GL_X, _GL_W = np.polynomial.legendre.leggauss(6)
S_MAX_TIMES_LAMBDA = 20.0


def _panels(lam, xi_max, refine=1):
    """Gauss–Legendre nodes/weights in s = ka for the difference kernel (see module docstring)."""
    s_max = S_MAX_TIMES_LAMBDA / lam
    s_lo = min(0.02, 0.02 / lam, 0.5 * s_max)
    geo_top = min(1.0, s_max)
    edges = [0.0]
    e = s_lo
    while e < geo_top:
        edges.append(e)
        e *= 1.5 ** (1.0 / refine)
    edges.append(geo_top)
    h = min(1.0, 4.0 / max(xi_max, 1.0)) / refine
    n_uni = max(int(np.ceil((s_max - geo_top) / h)), 0)
    edges = np.concatenate([edges, np.linspace(geo_top, s_max, n_uni + 1)[1:]])
    # no panel longer than h (the geometric ones near s = 1 would not resolve cos(s ξ) for large ξ)
    split = [np.linspace(lo, hi, int(np.ceil((hi - lo) / h)) + 1)[:-1] for lo, hi in zip(edges[:-1], edges[1:])]
    edges = np.append(np.concatenate(split), edges[-1])
    lo, hi = edges[:-1], edges[1:]
    nodes = (0.5 * (hi - lo))[:, None] * _GL_X[None, :] + (0.5 * (hi + lo))[:, None]
    weights = (0.5 * (hi - lo))[:, None] * _GL_W[None, :]
    return nodes.ravel(), weights.ravel()


@lru_cache(maxsize=64)
def _quadrature(lam, xi_max, E_s, nu_s, E_c, nu_c, refine=1):
    """Cached per material set, t/a and x-range: nodes s, weights·J1(s)/s, coefficients (n, 6, 2)."""
    s, w = _panels(lam, xi_max, refine)
    coef = _layer_coefficients(s * lam, E_s, nu_s, E_c, nu_c)
    return s, w * j1(s) / s, coef


def _basis_rows(sign, w, e):
    """(f, f′, f″) (d/dw) of the basis (α + β w) e^{sign·w}, e = e^{sign·w}, each as its pair of rows (α, β):
    the rows of coating._airy_rows with ν′ = 0, E′ = 1, unstacked (the same products, so the same bits)."""
    return (e, w * e), (sign * e, (1.0 + sign * w) * e), (e, (2.0 * sign + w) * e)


def _depth_kernels(s, zeta, lam, coef, subtract=True):
    """Kernels (f, f′, f″) for normal and shear load at depths ζ (rows) and nodes s (columns); shape (nz, ns).

    Returns dict with 'N' and 'T' → (f, f1, f2), homogeneous kernels subtracted when ``subtract``.
    A depth in the layer (ζ ≤ t/a; the interface itself on the layer side, σ_z and τ_xz being
    continuous) needs the layer's two bases, one below it the substrate's: each row gets only its own
    (the exponentials are most of the cost), and the homogeneous kernel is the layer's first basis.
    """
    zeta = np.asarray(zeta, dtype=float)
    in_layer = zeta <= lam
    in_substrate = ~in_layer
    w = s[None, :] * zeta[:, None]
    tau = (s * lam)[None, :]
    rows_a = _basis_rows(-1.0, w, np.exp(-w))  # also the homogeneous (1 + w) e^{−w} (N) and w e^{−w} (T)
    rows_a_layer = [(r0[in_layer], r1[in_layer]) for r0, r1 in rows_a]
    w_c = np.minimum(w[in_layer] - tau, 0.0)
    rows_c = _basis_rows(+1.0, w_c, np.exp(w_c))
    w_s = np.maximum(w[in_substrate] - tau, 0.0)
    rows_s = _basis_rows(-1.0, w_s, np.exp(-w_s))
    out = {}
    for j, key in enumerate(("N", "T")):
        (a0, a1), (c0, c1), (s0, s1) = (coef[None, :, k:k + 2, j].transpose(2, 0, 1) for k in (0, 2, 4))
        ks = []
        for ra, ral, rc, rs in zip(rows_a, rows_a_layer, rows_c, rows_s):
            val = np.empty_like(w)
            val[in_layer] = (ral[0] * a0 + ral[1] * a1) + (rc[0] * c0 + rc[1] * c1)
            val[in_substrate] = rs[0] * s0 + rs[1] * s1
            if subtract:  # minus the homogeneous kernel, coefficients (1, 1) for N, (0, 1) for T
                val = val - (ra[0] + ra[1] if key == "N" else ra[1])
            ks.append(val)
        out[key] = ks
    return out


def _check_inputs(a_m, t_m):
    if not (np.isfinite(a_m) and a_m > 0):
        raise ValueError(f"contact half-width must be positive, got {a_m!r}")
    if not (np.isfinite(t_m) and t_m > 0):
        raise ValueError(f"layer thickness must be positive, got {t_m!r} (use mcewen_stress for no coating)")


def _trig_weights(s, wj, xi):
    """w_k cos(s_k ξ) and w_k sin(s_k ξ), shape (ns, nx), from the cosines and sines at the distinct |ξ|
    only: the grids are mostly symmetric about x = 0 (cos is even and sin odd to the bit, also numpy's)."""
    xi_abs, inv = np.unique(np.abs(xi), return_inverse=True)
    if xi_abs.size == xi.size:  # nothing to share
        arg = np.outer(s, xi)
        return wj[:, None] * np.cos(arg), wj[:, None] * np.sin(arg)
    arg = np.outer(s, xi_abs)
    return wj[:, None] * np.cos(arg)[:, inv], wj[:, None] * (np.sin(arg)[:, inv] * np.sign(xi))


def layered_stress_grid(x_m, depth_m, a_m, p0_Pa, mu, E_s, nu_s, E_c, nu_c, t_m, refine=1, subtract=True) -> Stresses:
    """Stress of the coated half-plane on the grid depth_m (nz) × x_m (nx); arrays of shape (nz, nx).

    σ = McEwen closed form + p0 Σ_k w_k (J1(s_k)/s_k) ΔH(s_k, ζ) trig(s_k ξ) (module docstring, (2)):
        σ_z : −Δf cos − μ Δg sin,   σ_x : Δf″ cos + μ Δg″ sin,   τ_xz : Δf′ sin − μ Δg′ cos.
    Points at z ≤ t are in the layer (ν_c), z > t in the substrate (ν_s).  ``subtract=False``
    integrates the full kernels (no closed form; converges only for z > 0; used in the tests).
    """
    _check_inputs(a_m, t_m)
    x = np.atleast_1d(np.asarray(x_m, dtype=float))
    z = np.atleast_1d(np.asarray(depth_m, dtype=float))
    if np.any(z < 0):
        raise ValueError("depth must be ≥ 0 (z into the body)")
    lam = float(t_m / a_m)
    xi, zeta = x / a_m, z / a_m
    xi_max = float(np.max(np.abs(xi))) if xi.size else 1.0
    xi_max = float(2.0 ** np.ceil(np.log2(max(xi_max, 1.0))))  # bucket for the cache
    if subtract:
        s, wj, coef = _quadrature(lam, xi_max, float(E_s), float(nu_s), float(E_c), float(nu_c), int(refine))
    else:
        s, wj, _ = _quadrature_full(xi_max, float(np.min(zeta[zeta > 0])) if np.any(zeta > 0) else 1.0, int(refine))
        coef = _layer_coefficients(s * lam, float(E_s), float(nu_s), float(E_c), float(nu_c))
    K = _depth_kernels(s, zeta, lam, coef, subtract)
    C, S = _trig_weights(s, wj, xi)
    (f, f1, f2), (g, g1, g2) = K["N"], K["T"]
    sz = -(f @ C) - mu * (g @ S)
    sx = f2 @ C + mu * (g2 @ S)
    txz = f1 @ S - mu * (g1 @ C)
    sx, sz, txz = p0_Pa * sx, p0_Pa * sz, p0_Pa * txz
    if subtract:
        hom = mcewen_stress(x[None, :], z[:, None], a_m, p0_Pa, mu)
        sx, sz, txz = sx + hom.sigma_x_Pa, sz + hom.sigma_z_Pa, txz + hom.tau_xz_Pa
    nu = np.where(z[:, None] <= t_m, nu_c, nu_s)
    return derived_stresses(sx, sz, txz, nu)


@lru_cache(maxsize=16)
def _quadrature_full(xi_max, zeta_min, refine=1):
    """Nodes for the unsubtracted kernels (decay e^{−s ζ_min}): panels to s = 40/ζ_min."""
    s, w = _panels(45.0 / 40.0 * zeta_min, xi_max, refine)
    return s, w * j1(s) / s, None


def layered_stress(x_m, depth_m, a_m, p0_Pa, mu, E_s, nu_s, E_c, nu_c, t_m, refine=1) -> Stresses:
    """Stress of the coated half-plane at broadcast points (x, z); same method as :func:`layered_stress_grid`.

    Evaluated per distinct depth (a grid row), so scattered points cost one row each.
    """
    x, z = np.broadcast_arrays(np.asarray(x_m, dtype=float), np.asarray(depth_m, dtype=float))
    shape = x.shape
    xf, zf = x.ravel(), z.ravel()
    zu, inv = np.unique(zf, return_inverse=True)
    xu, invx = np.unique(xf, return_inverse=True)
    if zu.size * xu.size <= 4 * xf.size + 4096:
        g = layered_stress_grid(xu, zu, a_m, p0_Pa, mu, E_s, nu_s, E_c, nu_c, t_m, refine)
        return Stresses(*(np.asarray(c)[inv, invx].reshape(shape) for c in g))
    parts = [layered_stress_grid(xf[i:i + 1], zf[i:i + 1], a_m, p0_Pa, mu, E_s, nu_s, E_c, nu_c, t_m, refine)
             for i in range(xf.size)]
    return Stresses(*(np.array([p[c][0, 0] for p in parts]).reshape(shape) for c in range(8)))


def interface_stresses(x_m, a_m, p0_Pa, mu, E_s, nu_s, E_c, nu_c, t_m, refine=1):
    """Interface (z = t) normal σ_z and shear τ_xz along x (continuous across the bond); returns (σ_z_Pa, τ_xz_Pa)."""
    g = layered_stress_grid(x_m, [t_m], a_m, p0_Pa, mu, E_s, nu_s, E_c, nu_c, t_m, refine)
    return g.sigma_z_Pa[0], g.tau_xz_Pa[0]


def surface_window_a(t_over_a: float) -> float:
    """Half-width, in units of a, of the surface window where the largest σ_x is sought: 3 + 3 t/a.

    A stiff, thick layer bends: its largest surface tension lies outside the contact, farther out the
    thicker the layer (E_c/E_s = 3, t/a = 2: at −5.1a; E_c/E_s = 2, μ = 0.05, t/a = 2.2–3: at −5.3a to
    −7.1a; found against an FE solution, docs/stresses.md), so a fixed ±3a window missed it.
    """
    return 3.0 + 3.0 * float(t_over_a)


def surface_line(x_range_a: float, n_inner: int = 241, outer_step_a: float = 0.05):
    """Surface points in units of a: ``n_inner`` even points on [−3, 3] (odd: x = ±1, the Hertz edges,
    are on it) and steps of ``outer_step_a`` beyond, out to ±``x_range_a``; sorted."""
    inner = np.linspace(-3.0, 3.0, n_inner)
    if x_range_a <= 3.0:
        return inner
    n_out = int(np.ceil((x_range_a - 3.0) / outer_step_a))
    outer = np.linspace(3.0, x_range_a, n_out + 1)[1:]
    return np.concatenate([-outer[::-1], inner, outer])


def surface_tensile_max(a_m, p0_Pa, mu, E_s, nu_s, E_c, nu_c, t_m, n=1201, x_range_a=None):
    """Maximum surface σ_x (tension near the trailing edge x ≈ −a, or beyond the contact over a stiff,
    thick layer) and its x; returns (σ_x_max_Pa, x_m).

    ``n`` odd points on [−3a, 3a] (they contain x = ±a, where the homogeneous field has its cusp) and
    steps of a/20 beyond, out to ±``x_range_a``·a (default :func:`surface_window_a`), refined once
    around the maximum.
    """
    if x_range_a is None:
        x_range_a = surface_window_a(t_m / a_m)
    x = a_m * surface_line(x_range_a, n)
    sx = layered_stress_grid(x, [0.0], a_m, p0_Pa, mu, E_s, nu_s, E_c, nu_c, t_m).sigma_x_Pa[0]
    i = int(np.argmax(sx))
    dx = max(np.diff(x[max(i - 1, 0):i + 2]))
    xf = np.linspace(x[i] - dx, x[i] + dx, 201)
    sxf = layered_stress_grid(xf, [0.0], a_m, p0_Pa, mu, E_s, nu_s, E_c, nu_c, t_m).sigma_x_Pa[0]
    j = int(np.argmax(sxf))
    if sxf[j] >= sx[i]:
        return float(sxf[j]), float(xf[j])
    return float(sx[i]), float(x[i])


def _peak(field, a_m, p0_Pa, mu, E_s, nu_s, E_c, nu_c, t_m, z_lo, z_hi, nx=81, nz=41, n_refine=41):
    """Max of a Stresses field on x ∈ [−2a, 2a], z ∈ [z_lo, z_hi], two-level grid (``nx`` × ``nz``, then
    ``n_refine`` × ``n_refine`` over the neighbouring cells of the coarse maximum); returns (value, x, z)."""
    x = np.linspace(-2 * a_m, 2 * a_m, nx)
    z = np.linspace(z_lo, z_hi, nz)
    v = getattr(layered_stress_grid(x, z, a_m, p0_Pa, mu, E_s, nu_s, E_c, nu_c, t_m), field)
    iz, ix = np.unravel_index(np.argmax(v), v.shape)
    dx, dz = x[1] - x[0], z[1] - z[0]
    x2 = np.linspace(x[ix] - dx, x[ix] + dx, n_refine)
    z2 = np.linspace(max(z[iz] - dz, z_lo), min(z[iz] + dz, z_hi), n_refine)
    v2 = getattr(layered_stress_grid(x2, z2, a_m, p0_Pa, mu, E_s, nu_s, E_c, nu_c, t_m), field)
    jz, jx = np.unravel_index(np.argmax(v2), v2.shape)
    return float(v2[jz, jx]), float(x2[jx]), float(z2[jz])


def peak_von_mises(a_m, p0_Pa, mu, E_s, nu_s, E_c, nu_c, t_m, depth_max_m=None, **grid):
    """Peak von Mises in the layer (0 ≤ z ≤ t) and the substrate (t < z ≤ depth_max, default t + 3a).

    Returns {"layer": (σ_vM_Pa, x_m, z_m), "substrate": (...)}.  In the substrate the search starts just
    below the interface (z = t(1 + 1e-9)), whose σ_x (and so σ_vM) jumps.  ``grid``: ``nx``, ``nz``,
    ``n_refine`` of the two-level search (:func:`_peak`).
    """
    zmax = t_m + 3 * a_m if depth_max_m is None else depth_max_m
    args = (a_m, p0_Pa, mu, E_s, nu_s, E_c, nu_c, t_m)
    return {"layer": _peak("von_mises_Pa", *args, 0.0, t_m, **grid),
            "substrate": _peak("von_mises_Pa", *args, t_m * (1 + 1e-9), zmax, **grid)}


def peak_max_shear(a_m, p0_Pa, mu, E_s, nu_s, E_c, nu_c, t_m, depth_max_m=None):
    """Peak in-plane maximum shear in layer and substrate, as :func:`peak_von_mises`."""
    zmax = t_m + 3 * a_m if depth_max_m is None else depth_max_m
    args = (a_m, p0_Pa, mu, E_s, nu_s, E_c, nu_c, t_m)
    return {"layer": _peak("max_shear_Pa", *args, 0.0, t_m),
            "substrate": _peak("max_shear_Pa", *args, t_m * (1 + 1e-9), zmax)}
