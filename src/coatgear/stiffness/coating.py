"""Where a surface coating enters the tooth-pair compliance.

(a) Contact.  A Hertzian line contact (Johnson, *Contact Mechanics*, 1985, §4.3) on a layered body.  Two ingredients:

    * the contact half-width ``a`` uses an effective plane-strain modulus of each
      layered body from the weight-function model of Gao, Chiu & Lee (1992),
      Int. J. Solids Struct. 29:2471:
      E*_eff = E*_s + (E*_c − E*_s) I0(t/a),
      I0(ξ) = (2/π) atan ξ + [(1−2ν) ξ ln((1+ξ²)/ξ²) − ξ/(1+ξ²)] / (2π(1−ν)),
      ν the weighted Poisson ratio ν_s + (ν_c − ν_s) I1(ξ),
      I1(ξ) = (2/π) atan ξ + (ξ/π) ln((1+ξ²)/ξ²).
      (Gao's functions were derived for an axisymmetric punch of radius a; we use
      them with the Hertz half-width, an approximation.)  a and E*_eff are solved
      together by fixed-point iteration.
    * the approach of the surface towards the tooth centreline (the point where the
      beam deflection is measured; Weber 1949, Weber & Banaschek 1953, used by
      Cornell 1981 and Sainsot et al. 2004) is the integral of the normal strain
      along the load axis through the Hertz stress field (Johnson §4.3: stresses on
      the axis x = 0 of a Hertzian line contact):
      σ_z = −p0 a/√(a²+z²),  σ_x = −p0[(a²+2z²)/(a√(a²+z²)) − 2z/a],
      ε_z = [(1−ν²)σ_z − ν(1+ν)σ_x]/E (plane strain).
      Integrated in closed form from the surface to depth d:
      δ(d) = (2F/(πL)) (1−ν²)/E · g_ν(d/a),
      g_ν(ζ) = asinh ζ − (ν/(1−ν)) ζ(√(1+ζ²) − ζ),
      which for d ≫ a is Weber's ln(2d/a) − ν/(2(1−ν)).  With a coating of
      thickness t the strain in 0 < z < t uses (E_c, ν_c), below it (E_s, ν_s):
      δ = (2F/(πL)) [S_s g_νs(d/a) + (S_c g_νc(t/a) − S_s g_νs(t/a))],  S = (1−ν²)/E.
      The stress field is kept Hertzian (the layer's load spreading is neglected:
      a compliance-weighted, "uniform stress" bound for the layer).  Written so that
      E_c = E_s (or t = 0) gives the homogeneous result exactly.

(b) Tooth body.  Each slice of the tooth perpendicular to its centreline is a
    transformed (composite) section: substrate core, coating of horizontal width
    w = t √(1 + (dh/dy)²) (the layer thickness t measured normal to the surface,
    cut by the slice) on both flanks:
    EI = (2L/3)[E_s h³ + (E_c − E_s)(h³ − (h−w)³)],
    EA = 2L[E_s h + (E_c − E_s) w],   GA = 2L[G_s h + (G_c − G_s) w].
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np


def gao_weight_I1(xi):
    """Gao et al. (1992) Poisson-ratio weight I1(ξ), ξ = t/a; I1(0) = 0, I1(∞) = 1."""
    xi = np.asarray(xi, dtype=float)
    safe = np.where(xi > 0, xi, 1.0)
    val = (2 / np.pi) * np.arctan(safe) + (safe / np.pi) * np.log1p(1.0 / safe**2)
    return np.where(xi > 0, val, 0.0)


def gao_weight_I0(xi, nu):
    """Gao et al. (1992) shear-modulus weight I0(ξ, ν), ξ = t/a; I0(0) = 0, I0(∞) = 1."""
    xi = np.asarray(xi, dtype=float)
    safe = np.where(xi > 0, xi, 1.0)
    val = (2 / np.pi) * np.arctan(safe) + (
        (1 - 2 * nu) * safe * np.log1p(1.0 / safe**2) - safe / (1 + safe**2)
    ) / (2 * np.pi * (1 - nu))
    return np.where(xi > 0, val, 0.0)


def effective_plane_modulus_Pa(xi, E_s, nu_s, E_c, nu_c):
    """Gao-weighted plane-strain modulus E*_eff of a coated half-space at ξ = t/a."""
    nu_w = nu_s + (nu_c - nu_s) * gao_weight_I1(xi)
    Es_star, Ec_star = E_s / (1 - nu_s**2), E_c / (1 - nu_c**2)
    return Es_star + (Ec_star - Es_star) * gao_weight_I0(xi, nu_w)


def approach_shape_g(zeta, nu):
    """g_ν(ζ) = asinh ζ − (ν/(1−ν)) ζ(√(1+ζ²) − ζ): ∫ε_z dz on the axis, in units of p0 a (1−ν²)/E.

    ζ(√(1+ζ²) − ζ) is evaluated as ζ/(√(1+ζ²) + ζ) to avoid cancellation.
    """
    zeta = np.asarray(zeta, dtype=float)
    return np.arcsinh(zeta) - (nu / (1 - nu)) * zeta / (np.sqrt(1 + zeta**2) + zeta)


def hertz_half_width_m(force_N, face_width_m, curvature_radius_1_m, curvature_radius_2_m, Estar_1_Pa, Estar_2_Pa):
    """Line-contact half-width a = √(4 P R / (π E*)) (Johnson §4.3), P = F/L per unit length.

    1/R = 1/R1 + 1/R2, 1/E* = 1/E*_1 + 1/E*_2 with E*_i plane-strain moduli.
    """
    R = curvature_radius_1_m * curvature_radius_2_m / (curvature_radius_1_m + curvature_radius_2_m)
    Estar = 1.0 / (1.0 / Estar_1_Pa + 1.0 / Estar_2_Pa)
    return np.sqrt(4.0 * (force_N / face_width_m) * R / (np.pi * Estar))


def coated_half_width_m(force_N, face_width_m, R1_m, R2_m, body1, body2, n_iter: int = 60, rtol: float = 1e-13):
    """Hertz half-width with Gao-effective moduli of both (possibly coated) bodies.

    ``body`` = (E_s, ν_s, E_c, ν_c, t). Fixed-point iteration a → E*_eff(t/a) → a,
    started from the substrate-only half-width; returns (a, E*_eff1, E*_eff2).
    """

    def estar(body, a):
        E_s, nu_s, E_c, nu_c, t = body
        return effective_plane_modulus_Pa(t / a, E_s, nu_s, E_c, nu_c)

    a = hertz_half_width_m(force_N, face_width_m, R1_m, R2_m, body1[0] / (1 - body1[1] ** 2), body2[0] / (1 - body2[1] ** 2))
    for _ in range(n_iter):
        e1, e2 = estar(body1, a), estar(body2, a)
        a_new = hertz_half_width_m(force_N, face_width_m, R1_m, R2_m, e1, e2)
        done = np.max(np.abs(a_new - a) / a_new) <= rtol
        a = a_new
        if done:
            break
    return a, estar(body1, a), estar(body2, a)


def layered_approach_compliance_m_per_N(a_m, depth_m, face_width_m, E_s, nu_s, E_c, nu_c, t_m):
    """Contact compliance δ/F of one body: surface-to-centreline approach through a coated layer.

    δ/F = (2/(πL)) [S_s g_νs(d/a) + (S_c g_νc(t/a) − S_s g_νs(t/a))],  t clipped to d.
    Exactly the homogeneous value when (E_c, ν_c) = (E_s, ν_s) or t = 0.
    """
    S_s, S_c = (1 - nu_s**2) / E_s, (1 - nu_c**2) / E_c
    t_eff = np.minimum(t_m, depth_m)
    layer = S_c * approach_shape_g(t_eff / a_m, nu_c) - S_s * approach_shape_g(t_eff / a_m, nu_s)
    return (2.0 / (np.pi * face_width_m)) * (S_s * approach_shape_g(depth_m / a_m, nu_s) + layer)


def yang_lin_compliance_m_per_N(face_width_m, Estar_eff_Pa):
    """Load-independent Hertz compliance per body, half of Yang & Lin (1987) 1/k_h = 4(1−ν²)/(πEL).

    With a coating, E* is the Gao-effective plane modulus at the operating half-width.
    """
    return 2.0 / (np.pi * face_width_m * Estar_eff_Pa)


def coating_slice_width_m(half_thickness_m, slope, thickness_m, mask=None):
    """Horizontal width w of the coating cut by a slice: t √(1 + (dh/dy)²), clipped to h (0 outside mask)."""
    w = np.minimum(thickness_m * np.sqrt(1.0 + slope**2), half_thickness_m)
    if mask is not None:
        w = np.where(mask, w, 0.0)
    return w


def composite_section(half_thickness_m, w_m, face_width_m, E_s, G_s, E_c, G_c):
    """Transformed-section EI, EA, GA of a symmetric slice (coating of width w on both flanks)."""
    h = half_thickness_m
    core = h - w_m
    outer3 = h**3 - core**3
    EI = (2.0 * face_width_m / 3.0) * (E_s * h**3 + (E_c - E_s) * outer3)
    EA = 2.0 * face_width_m * (E_s * h + (E_c - E_s) * w_m)
    GA = 2.0 * face_width_m * (G_s * h + (G_c - G_s) * w_m)
    return EI, EA, GA


# --------------------------------------------------------------------------- exact layered half-plane (plane strain)


def _airy_rows(sign: float, nu_ratio: float, Eprime: float, w):
    """Coefficient rows of f, f', u_x, u_z for the Airy basis (a + b w) e^{sign·w} (k = 1).

    φ = f(z) cos kx: σ_zz = −k² f cos kx, σ_xz = k f′ sin kx, and (plane strain, E′ = E/(1−ν²),
    ν′ = ν/(1−ν)) u_x = (f″ + ν′k² f) sin kx /(k E′), u_z = (f‴/k² − (2 + ν′) f′) cos kx / E′
    (the z-integration constant is fixed by the shear-strain compatibility).
    """
    w = np.asarray(w, dtype=float)
    e = np.exp(sign * w)[..., None]
    one = np.ones_like(w)
    f = np.stack([one, w], -1) * e
    f1 = np.stack([sign * one, 1.0 + sign * w], -1) * e
    f2 = np.stack([one, 2.0 * sign + w], -1) * e
    f3 = np.stack([sign * one, 3.0 + sign * w], -1) * e
    return f, f1, (f2 + nu_ratio * f) / Eprime, (f3 - (2.0 + nu_ratio) * f1) / Eprime


def _layered_ratio_direct(tau, E_s, nu_s, E_c, nu_c):
    """R(τ) by a 6×6 solve per τ = k t (see :func:`layered_surface_ratio`); accurate for τ ≳ 1e-2."""
    tau = np.atleast_1d(np.asarray(tau, dtype=float))
    Ecp, ncp = E_c / (1 - nu_c**2), nu_c / (1 - nu_c)
    Esp, nsp = E_s / (1 - nu_s**2), nu_s / (1 - nu_s)
    n, zero = len(tau), np.zeros(len(tau))
    M, rhs = np.zeros((n, 6, 6)), np.zeros((n, 6))
    # layer: (A + B z) e^{−z} [0:2] and (C + D(z−τ)) e^{z−τ} [2:4]; substrate (E + F(z−τ)) e^{−(z−τ)} [4:6]
    fa, fa1, _, uza0 = _airy_rows(-1.0, ncp, Ecp, zero)
    fc, fc1, _, uzc0 = _airy_rows(+1.0, ncp, Ecp, -tau)
    M[:, 0, 0:2], M[:, 0, 2:4], rhs[:, 0] = fa, fc, 1.0  # σ_zz(0) = −p̂ with p̂ = k² (unit)
    M[:, 1, 0:2], M[:, 1, 2:4] = fa1, fc1  # σ_xz(0) = 0
    la = _airy_rows(-1.0, ncp, Ecp, tau)
    lc = _airy_rows(+1.0, ncp, Ecp, zero)
    ls = _airy_rows(-1.0, nsp, Esp, zero)
    for r in range(4):  # continuity of σ_zz, σ_xz, u_x, u_z at z = t
        M[:, 2 + r, 0:2], M[:, 2 + r, 2:4], M[:, 2 + r, 4:6] = la[r], lc[r], -ls[r]
    x = np.linalg.solve(M, rhs[..., None])[..., 0]
    uz0 = np.einsum("nj,nj->n", uza0, x[:, 0:2]) + np.einsum("nj,nj->n", uzc0, x[:, 2:4])
    return uz0 * Esp / 2.0


def layered_surface_ratio(tau, E_s, nu_s, E_c, nu_c):
    """Surface compliance of a bonded layer on a half-plane relative to the bare substrate, R(τ), τ = k t.

    Plane strain, normal pressure p̂ cos kx on a layer (E_c, ν_c, thickness t) perfectly bonded to a
    half-plane (E_s, ν_s): the surface normal displacement is R(kt) · 2p̂/(E*_s k)
    (E*_s = E_s/(1−ν_s²); homogeneous: Johnson 1985 §2.6).  Airy stress function
    (A + Bz)e^{−kz} + (C + Dz)e^{kz} in the layer and (E + Fz)e^{−kz} in the substrate; free
    shear and the pressure on the surface, continuity of tractions and displacements at z = t
    (Burmister's two-layer system; the plane problem of King & O'Sullivan 1987,
    Int. J. Solids Struct. 23:581).  R(0) = 1, R(∞) = E*_s/E*_c.  For τ < 0.01 (where the
    6×6 system loses precision: R − 1 is a difference of O(1) terms) R − 1 is continued by its
    cubic Taylor polynomial through τ = 0.01, 0.02, 0.04 (slope at 0 within 0.1 % of the thin-layer
    limit, tested).
    """
    tau = np.atleast_1d(np.asarray(tau, dtype=float))
    out = np.empty_like(tau)
    big = tau >= 0.01
    out[big] = _layered_ratio_direct(np.minimum(tau[big], 60.0), E_s, nu_s, E_c, nu_c)
    if np.any(~big):
        knots = np.array([0.01, 0.02, 0.04])
        r = _layered_ratio_direct(knots, E_s, nu_s, E_c, nu_c) - 1.0
        c = np.linalg.solve(np.vander(knots, 4)[:, :3], r)  # R − 1 = c0 τ³ + c1 τ² + c2 τ
        out[~big] = 1.0 + np.polyval(np.append(c, 0.0), tau[~big])
    return out


#: log(t/a) grid of the tabulated layer correction, and the quadrature in log(ka)
_LOG_LAMBDA = np.linspace(np.log(1e-3), np.log(1e2), 241)
_LOG_KA = np.linspace(np.log(1e-5), np.log(400.0), 1201)  # 3001 points change Δ by < 2e-7


@lru_cache(maxsize=64)
def _layer_correction_table(E_s, nu_s, E_c, nu_c):
    """(Δ, λ dΔ/dλ) on the λ = t/a grid ``_LOG_LAMBDA`` (see :func:`layer_correction`)."""
    from scipy.special import j1

    ka = np.exp(_LOG_KA)
    hertz = 2.0 * j1(ka) / ka  # Fourier transform of the Hertz (elliptical) pressure / P
    log_tau = np.linspace(np.log(1e-6), np.log(60.0), 1601)
    R = layered_surface_ratio(np.exp(log_tau), E_s, nu_s, E_c, nu_c) - 1.0
    delta = np.empty(len(_LOG_LAMBDA))
    for i, ll in enumerate(_LOG_LAMBDA):
        r = np.interp(_LOG_KA + ll, log_tau, R)  # R(ka · t/a); beyond 60 it is the limit value
        delta[i] = np.trapezoid(hertz**2 * r, _LOG_KA)
    return delta, np.gradient(delta, _LOG_LAMBDA)


def layer_correction(lam, E_s, nu_s, E_c, nu_c):
    """Pressure-weighted extra approach of a coated body, Δ(λ), λ = t/a, and λ dΔ/dλ.

    For a Hertz (elliptical) pressure of half-width a and load P per unit length, the
    pressure-weighted mean surface approach of the coated body exceeds the bare substrate's by
    (2 S_s P / π) Δ(t/a),  S_s = (1 − ν_s²)/E_s, with
    Δ(λ) = ∫₀^∞ [2 J₁(ka)/(ka)]² (R(kaλ) − 1) d(ka)/(ka)  (Parseval; R from
    :func:`layered_surface_ratio`).  Δ(0) = 0 and Δ = 0 when the layer is the substrate;
    thick layers: Δ → (S_c/S_s − 1)(ln λ + const).  Tabulated once per material set on
    λ ∈ [1e-3, 100]; below, Δ ∝ λ; above, Δ grows like its last log-slope.
    """
    delta, slope = _layer_correction_table(float(E_s), float(nu_s), float(E_c), float(nu_c))
    ll = np.log(np.asarray(lam, dtype=float))
    lo, hi = _LOG_LAMBDA[0], _LOG_LAMBDA[-1]
    d = np.interp(ll, _LOG_LAMBDA, delta)
    s = np.interp(ll, _LOG_LAMBDA, slope)
    small = ll < lo
    d = np.where(small, delta[0] * np.exp(ll - lo), d)
    s = np.where(small, d, s)  # Δ ∝ λ: λ dΔ/dλ = Δ
    d = np.where(ll > hi, delta[-1] + slope[-1] * (ll - hi), d)
    return d, s


def layered_contact_m_per_N(force_N, face_width_m, R1_m, R2_m, body1, body2, depth1_m, depth2_m,
                            n_iter: int = 80, rtol: float = 1e-12):
    """Contact compliance δ_i/F of both bodies of a line contact of two coated bodies, and the half-width a.

    A Ritz (variational) solution of the layered contact: the pressure is taken elliptical
    (Hertz) with the half-width a that makes the total complementary energy stationary,
    Π(a) = ½ P² c(a) + P a²/(8R) (P = F/L; c the pressure-weighted compliance; the second term the
    work of the initial gap x²/(2R)).  With c_i = (2 S_i/π)[g_ν(d_i/a) − ¼ + Δ_i(t_i/a)] per body
    (Weber's approach to depth d along the load axis, its pressure-weighted mean lying
    (2 S P/π)/4 below the centre value, plus the layer term of :func:`layer_correction`),
    dΠ/da = 0 gives
        a² = (4 P R/π) Σ_i S_i (1 + λ_i Δ_i′(λ_i)),     λ_i = t_i/a,
    i.e. Hertz with effective compliances S_i,eff = S_i(1 + λΔ′) (homogeneous: Hertz exactly;
    thick layer: the coating's S_c).  The approach is the mean gap closure
    δ = P Σ c_i + a²/(8R); its gap part is shared between the bodies in proportion to S_i,eff.
    Homogeneous bodies give Weber's centreline approach (2 S P/π) g_ν(d/a) exactly.
    ``body`` = (E_s, ν_s, E_c, ν_c, t); the layer is clipped to the depth d.
    """
    P = np.asarray(force_N, dtype=float) / face_width_m
    R = R1_m * R2_m / (R1_m + R2_m)
    bodies = []
    for (E_s, nu_s, E_c, nu_c, t), d in ((body1, depth1_m), (body2, depth2_m)):
        S = (1 - nu_s**2) / E_s
        layered = t > 0 and not (E_c == E_s and nu_c == nu_s)
        bodies.append((S, nu_s, np.minimum(t, d), d, layered, (E_s, nu_s, E_c, nu_c)))

    def terms(a):
        out = []
        for S, nu, t, d, layered, mat in bodies:
            dl, sl = layer_correction(t / a, *mat) if layered else (0.0, 0.0)
            out.append((S * (approach_shape_g(d / a, nu) - 0.25 + dl), S * (1.0 + sl)))
        return out

    a = _ritz_half_width(P, R, bodies[0][0] + bodies[1][0], lambda a: [s for _, s in terms(a)], n_iter, rtol)
    tt = terms(a)
    S_eff = tt[0][1] + tt[1][1]
    gap = a**2 / (8.0 * R)
    out = [(2.0 / (np.pi * face_width_m)) * c + gap * s / S_eff / np.asarray(force_N, dtype=float) for c, s in tt]
    return out[0], out[1], a


def _ritz_half_width(P, R, S_sum, effective_compliances, n_iter, rtol):
    """The fixed point a² = (4 P R/π) Σ_i S_i,eff(a) of :func:`layered_contact_m_per_N`, from the bare
    substrates' Hertz half-width (``S_sum`` = Σ S_i); ``effective_compliances(a)``: [S_i,eff]."""
    a = np.sqrt(4.0 * P * R * S_sum / np.pi)
    for _ in range(n_iter):
        S_eff = sum(effective_compliances(a))
        a_new = np.sqrt(4.0 * P * R * S_eff / np.pi)
        done = np.max(np.abs(a_new - a) / a_new) <= rtol
        a = a_new
        if done:
            break
    return a


def layered_half_width_m(force_N, face_width_m, R1_m, R2_m, body1, body2, n_iter: int = 80, rtol: float = 1e-12):
    """The half-width of the line contact of two coated bodies by the Ritz solution of
    :func:`layered_contact_m_per_N` (the elliptical pressure that makes the complementary energy of the exact
    layered half-plane stationary: Hertz with S_i,eff = S_i (1 + λ Δ′(λ)), λ = t/a), without the approach.

    The contact model of the built-in stiffness (``contact_model: layered``); the coating stresses use it too
    (:mod:`coatgear.stiffness.flank_stresses`). Uncoated: Hertz exactly. ``body`` = (E_s, ν_s, E_c, ν_c, t).
    """
    P = np.asarray(force_N, dtype=float) / face_width_m
    R = R1_m * R2_m / (R1_m + R2_m)
    bodies = []
    for E_s, nu_s, E_c, nu_c, t in (body1, body2):
        bodies.append(((1 - nu_s**2) / E_s, t, t > 0 and not (E_c == E_s and nu_c == nu_s), (E_s, nu_s, E_c, nu_c)))

    def effective(a):
        return [S * (1.0 + layer_correction(t / a, *mat)[1]) if layered else S for S, t, layered, mat in bodies]

    return _ritz_half_width(P, R, bodies[0][0] + bodies[1][0], effective, n_iter, rtol)
