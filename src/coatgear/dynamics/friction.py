"""Friction coefficient of a lubricated tooth pair from its kinematics and load (docs/friction.md).

Three models of μ for one pair at one instant, as numba functions of SI scalars
(no Python objects, ``cache=True``) so the kernel can call them per pair:

- ``constant``: μ = μ₀, today's Coulomb coefficient (Xiao et al. 2020: 0.067);
- ``benedict_kelley``: Benedict & Kelley (1961), ASLE Trans. 4:59–70, as used in gear
  dynamics (He, Gunda & Singh 2007, J. Sound Vib. 301:927–949; compared in Xu, Kahraman,
  Anderson & Maddock 2007, ASME J. Mech. Des. 129:58–68);
- ``xu2007``: the EHL-based regression of Xu et al. (2007), their regression formula and coefficient table.

Every function returns the *signed* coefficient μ_s = sgn(V_s)·abs(μ), odd in the sliding
velocity V_s = u_p − u_g (pinion surface velocity minus gear surface velocity along the
flank, both perpendicular to the line of action): the friction force on the pinion flank
is −μ_s N along the pinion's surface motion, so its power −abs(μ_s) N abs(V_s) is never positive.
``*_derivatives`` return (μ_s, ∂μ_s/∂w, ∂μ_s/∂V_s, ∂μ_s/∂V_e) for the variational equations.

Arguments in SI: w the normal load per unit face width (N/m), V_s the sliding velocity and
V_e = (u_p + u_g)/2 the entraining velocity (m/s), R = ρ_p ρ_g/(ρ_p + ρ_g) the effective
radius of curvature (m), η₀ the dynamic viscosity at the inlet temperature and ambient
pressure (Pa s), S the surface roughness (m), E* the contact modulus
1/((1 − ν₁²)/E₁ + (1 − ν₂²)/E₂) (Pa). The regressions were fitted in other units (lbf/in,
in/s and cP for Benedict–Kelley; GPa, mPa s and µm for Xu): each formula converts to its
own units at its one place below, and nowhere else.

A coated flank multiplies μ by a coating factor (``FrictionSettings.coating_factor``),
applied by :func:`pack` into the packed slots, never inside the formulas.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

# --- Benedict & Kelley (1961) ----------------------------------------------------------
# Imperial original: μ = 0.0127 C_R log10(3.17e8 W / (ν₀ V_s V_r²)), W in lbf/in, ν₀ in cP,
# V_s and V_r (the *sum* of the two rolling velocities) in in/s; C_R = 50/(50 − S_avg), S_avg the
# average roughness in µin. In SI (w in N/m, V in m/s, ν₀ still in cP): 3.17e8 · (0.0254 m)³ /
# (4.4482216152605 N / 0.0254 m) = 29.663, the "29.66" of the SI form used in gear dynamics.
LBF_N = 4.4482216152605
INCH_M = 0.0254
BK_COEFFICIENT = 0.0127
BK_CONSTANT_IMPERIAL = 3.17e8
BK_CONSTANT_SI_CP = BK_CONSTANT_IMPERIAL * INCH_M**3 / (LBF_N / INCH_M)  # = 29.663, w N/m, V m/s, ν₀ cP
BK_CONSTANT_SI = BK_CONSTANT_SI_CP * 1e-3  # ν₀ in Pa s (1 cP = 1e-3 Pa s)
BK_ROUGHNESS_LIMIT_M = 50.0e-6 * INCH_M  # C_R = 50/(50 − S_avg[µin]) diverges at 50 µin = 1.27 µm

#: Sliding-speed scale of the Benedict–Kelley regularisation, m/s (docs/friction.md, "Near the
#: pitch point"): below it the logarithm is held at its value for this speed and the coefficient
#: turns with tanh(V_s/v). 0.05 m/s is under 2 % of the paper pair's largest sliding speed at
#: 1500 rpm and about 0.2 mm of the line of action either side of the pitch point.
BK_SLIDING_SCALE_M_PER_S = 0.05

# --- Xu, Kahraman, Anderson & Maddock (2007): the regression and its coefficients ------
# μ = e^f P_h^b2 |SR|^b3 V_e^b6 ν₀^b7 R^b8,
# f = b1 + b4 |SR| P_h log10(ν₀) + b5 e^(−|SR| P_h log10 ν₀) + b9 e^S,
# P_h in GPa, V_e in m/s, ν₀ in mPa s (cP), R in m, S in µm; SR = V_s/V_e.
XU_B = (-8.916465, 1.03303, 1.036077, -0.354068, 2.812084, -0.100601, 0.752755, -0.390958, 0.620305)

MODEL_IDS = {"constant": 0, "benedict_kelley": 1, "xu2007": 2}
MODEL_CONSTANT, MODEL_BENEDICT_KELLEY, MODEL_XU2007 = 0, 1, 2

# packed slots of one pair's friction model (:func:`pack`)
F_MODEL, F_MU0, F_FACTOR, F_VISCOSITY_PA_S, F_ROUGHNESS_M, F_ESTAR_PA, F_BK_SCALE, F_BK_CR = range(8)
F_XU_LNK, F_XU_LGNU, F_XU_CP = 8, 9, 10  # xu2007_case_constants, computed once by pack
N_FRICTION = 11

_LN10 = math.log(10.0)


@njit(cache=True, error_model="numpy")
def constant_mu(mu0, sliding_m_per_s):
    """μ_s = μ₀ sgn(V_s): the Coulomb coefficient of Xiao et al. (2020) Eq. (1), sign following V_s.

    At V_s = +0 the sign is +1 (−1 at −0): the kernel holds the friction direction of a step fixed
    (λ_j from the pitch-point breakpoints), so it takes abs(μ) = μ₀ and never asks for a sign at zero.
    """
    return math.copysign(mu0, sliding_m_per_s)


@njit(cache=True, error_model="numpy")
def benedict_kelley_roughness_factor(roughness_m):
    """C_R = 50/(50 − S_avg) with S_avg in µin (Benedict & Kelley 1961) = 1.27 µm/(1.27 µm − S)."""
    return BK_ROUGHNESS_LIMIT_M / (BK_ROUGHNESS_LIMIT_M - roughness_m)


@njit(cache=True, error_model="numpy")
def benedict_kelley_derivatives(load_N_per_m, sliding_m_per_s, entraining_m_per_s, viscosity_Pa_s,
                                roughness_factor, scale_m_per_s):
    """Benedict & Kelley (1961) in SI, regularised: (μ_s, ∂μ_s/∂w, ∂μ_s/∂V_s, ∂μ_s/∂V_e).

    μ_s = tanh(V_s/v) · 0.0127 C_R · max(0, log10(29.663 w / (ν₀[cP] V_eff V_r²))),
    V_r = 2 V_e (the sum of the rolling velocities), V_eff = √(V_s² + v²).

    The published formula diverges (log of 1/V_s) at the pitch point and turns negative where
    ν₀ V_s V_r² outgrows 29.663 w (light load, fast sliding). V_eff bounds it by its value at
    V_s = v; tanh makes it odd and continuous through V_s = 0 (a sliding friction coefficient
    vanishes with the sliding, as the EHL traction curve does at small slide-to-roll ratio);
    the max keeps the friction dissipative. For abs(V_s) ≫ v both factors are 1 to within
    (v/V_s)²: the published formula.
    """
    if load_N_per_m <= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    v = scale_m_per_s
    v_eff2 = sliding_m_per_s * sliding_m_per_s + v * v
    v_r = 2.0 * entraining_m_per_s
    arg = BK_CONSTANT_SI * load_N_per_m / (viscosity_Pa_s * math.sqrt(v_eff2) * v_r * v_r)
    if arg <= 1.0:
        return 0.0, 0.0, 0.0, 0.0
    g = math.log10(arg)
    c = BK_COEFFICIENT * roughness_factor
    t = math.tanh(sliding_m_per_s / v)
    mu = t * c * g
    d_w = t * c / (load_N_per_m * _LN10)
    d_vs = c * ((1.0 - t * t) / v * g - t * sliding_m_per_s / (v_eff2 * _LN10))
    d_ve = -2.0 * t * c / (entraining_m_per_s * _LN10)  # ∂/∂V_r = −2/(V_r ln 10), V_r = 2 V_e
    return mu, d_w, d_vs, d_ve


@njit(cache=True, error_model="numpy", inline="always")  # a thin wrapper: no call of its own
def benedict_kelley_mu(load_N_per_m, sliding_m_per_s, entraining_m_per_s, viscosity_Pa_s, roughness_factor,
                       scale_m_per_s):
    """μ_s of :func:`benedict_kelley_derivatives` alone."""
    return benedict_kelley_derivatives(load_N_per_m, sliding_m_per_s, entraining_m_per_s, viscosity_Pa_s,
                                       roughness_factor, scale_m_per_s)[0]


@njit(cache=True, error_model="numpy")
def hertz_pressure_Pa(load_N_per_m, radius_m, estar_Pa):
    """Maximum Hertz pressure of a line contact, p₀ = √(w E*/(π R)) (Johnson 1985, Eq. 4.45)."""
    if load_N_per_m <= 0.0:
        return 0.0
    return math.sqrt(load_N_per_m * estar_Pa / (math.pi * radius_m))


@njit(cache=True, error_model="numpy")
def xu2007_case_constants(viscosity_Pa_s, roughness_m, estar_Pa):
    """The factors of Xu's μ that are fixed for a case: (ln K, log10 ν₀, c_P), ν₀ in mPa s, S in µm (the
    regression's units), E* in Pa: K = e^(b1 + b9 e^S) ν₀^b7 c_P^b2 collects them, c_P = √(E*/π)·1e-9 is
    P_h's constant factor, P_h = c_P √(w/R) in GPa."""
    nu = viscosity_Pa_s * 1e3  # mPa s
    b1, b2, b7, b9 = XU_B[0], XU_B[1], XU_B[6], XU_B[8]
    ln_c_p = 0.5 * math.log(estar_Pa / math.pi) - 9.0 * _LN10
    return (b1 + b9 * math.exp(roughness_m * 1e6) + b7 * math.log(nu) + b2 * ln_c_p, math.log10(nu),
            math.sqrt(estar_Pa / math.pi) * 1e-9)


@njit(cache=True, error_model="numpy")
def xu2007_from_constants(load_N_per_m, sliding_m_per_s, entraining_m_per_s, radius_m, ln_k, lg_nu, c_p):
    """Xu's (μ_s, ∂μ_s/∂w, ∂μ_s/∂V_s, ∂μ_s/∂V_e) from :func:`xu2007_case_constants`.

    The product of powers is summed as logarithms, μ = exp(ln K + b4 q + b5 e^(−q) + (b2/2) ln(w/R)
    + b3 ln abs(SR) + b6 ln V_e + b8 ln R), q = abs(SR) P_h log10 ν₀, P_h = c_P √(w/R): four logarithms,
    two exponentials and a square root per evaluation instead of five powers.
    """
    ve = entraining_m_per_s
    a = abs(sliding_m_per_s)
    if a == 0.0 or load_N_per_m <= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    b2, b3, b4, b5, b6, b8 = XU_B[1], XU_B[2], XU_B[3], XU_B[4], XU_B[5], XU_B[7]
    ln_ve, ln_r = math.log(ve), math.log(radius_m)
    ln_x = math.log(a) - ln_ve
    ln_w_r = math.log(load_N_per_m) - ln_r
    x = a / ve
    p = c_p * math.sqrt(load_N_per_m / radius_m)  # P_h in GPa
    q = x * p * lg_nu
    e = math.exp(-q)
    mu = math.exp(ln_k + b4 * q + b5 * e + 0.5 * b2 * ln_w_r + b3 * ln_x + b6 * ln_ve + b8 * ln_r)
    s = math.copysign(1.0, sliding_m_per_s)
    g = (b4 - b5 * e) * q  # q ∂(b4 q + b5 e^(−q))/∂q
    d_w = s * mu * (g + b2) / (2.0 * load_N_per_m)  # ∂/∂ln w through ln P_h = ½ ln w + …
    d_vs = mu * (g + b3) / a  # ∂/∂ln|V_s|, and ∂|V_s|/∂V_s = sgn(V_s)
    d_ve = s * mu * (b6 - g - b3) / ve  # ln|SR| = ln|V_s| − ln V_e
    return s * mu, d_w, d_vs, d_ve


@njit(cache=True, error_model="numpy")
def xu2007_derivatives(load_N_per_m, sliding_m_per_s, entraining_m_per_s, radius_m, viscosity_Pa_s, roughness_m,
                       estar_Pa):
    """Xu et al. (2007), their regression: (μ_s, ∂μ_s/∂w, ∂μ_s/∂V_s, ∂μ_s/∂V_e).

    μ = e^f P_h^b2 abs(SR)^b3 V_e^b6 ν₀^b7 R^b8,
    f = b1 + b4 abs(SR) P_h log10 ν₀ + b5 e^(−abs(SR) P_h log10 ν₀) + b9 e^S,
    with P_h = √(w E*/(πR)) in GPa, SR = V_s/V_e, ν₀ in mPa s, S in µm, V_e in m/s, R in m;
    μ_s = sgn(V_s) μ. Since b3 > 1, μ ∝ abs(SR)^1.036 → 0 as V_s → 0: the regression is
    already bounded, continuous and odd there (and so is ∂μ_s/∂V_s ∝ abs(SR)^0.036), so it needs
    no regularisation; none is added. ∂μ_s/∂w ∝ w^(b2/2 − 1) is unbounded as w → 0; the
    friction force μ w and its derivative are not (returned 0 at w = 0).
    """
    ln_k, lg_nu, c_p = xu2007_case_constants(viscosity_Pa_s, roughness_m, estar_Pa)
    return xu2007_from_constants(load_N_per_m, sliding_m_per_s, entraining_m_per_s, radius_m, ln_k, lg_nu, c_p)


@njit(cache=True, error_model="numpy", inline="always")  # a thin wrapper: no call of its own
def xu2007_mu(load_N_per_m, sliding_m_per_s, entraining_m_per_s, radius_m, viscosity_Pa_s, roughness_m, estar_Pa):
    """μ_s of :func:`xu2007_derivatives` alone."""
    return xu2007_derivatives(load_N_per_m, sliding_m_per_s, entraining_m_per_s, radius_m, viscosity_Pa_s,
                              roughness_m, estar_Pa)[0]


@njit(cache=True, error_model="numpy")
def pair_mu_derivatives(c, load_N_per_m, sliding_m_per_s, entraining_m_per_s, radius_m):
    """One pair's (μ_s, ∂μ_s/∂w, ∂μ_s/∂V_s, ∂μ_s/∂V_e) from the packed model *c* (:func:`pack`),
    the coating factor applied."""
    model = int(c[F_MODEL])
    k = c[F_FACTOR]
    if model == MODEL_BENEDICT_KELLEY:
        mu, dw, dvs, dve = benedict_kelley_derivatives(load_N_per_m, sliding_m_per_s, entraining_m_per_s,
                                                       c[F_VISCOSITY_PA_S], c[F_BK_CR], c[F_BK_SCALE])
    elif model == MODEL_XU2007:
        mu, dw, dvs, dve = xu2007_from_constants(load_N_per_m, sliding_m_per_s, entraining_m_per_s, radius_m,
                                                 c[F_XU_LNK], c[F_XU_LGNU], c[F_XU_CP])
    else:
        mu, dw, dvs, dve = constant_mu(c[F_MU0], sliding_m_per_s), 0.0, 0.0, 0.0
    return k * mu, k * dw, k * dvs, k * dve


@njit(cache=True, error_model="numpy", inline="always")  # a thin wrapper: no call of its own
def pair_mu(c, load_N_per_m, sliding_m_per_s, entraining_m_per_s, radius_m):
    """One pair's μ_s from the packed model *c*, the coating factor applied."""
    return pair_mu_derivatives(c, load_N_per_m, sliding_m_per_s, entraining_m_per_s, radius_m)[0]


# --- at the edge: settings, packing, and μ along the path of contact (pure Python) ---------


@dataclass(frozen=True)
class FrictionSettings:
    """A case's friction model in SI (converted from ``dynamics.friction`` by config/convert_friction.py).

    ``coating_factor`` multiplies μ of a coated pair (both flanks coated, as the stiffness
    model assumes); 1 for an uncoated pair.
    """

    model: str = "constant"
    mu0: float = 0.067  # constant model: μ₀ (dynamics.friction_coefficient)
    viscosity_Pa_s: float = 0.0  # η₀ at the operating temperature, ambient pressure
    roughness_m: float = 0.0  # S: RMS roughness (xu2007) or average roughness (benedict_kelley)
    coating_factor: float = 1.0
    bk_sliding_scale_m_per_s: float = BK_SLIDING_SCALE_M_PER_S


def pack(settings: FrictionSettings, estar_Pa: float) -> np.ndarray:
    """The packed array of one friction model (slots ``F_*``) for :func:`pair_mu`."""
    c = np.zeros(N_FRICTION)
    c[F_MODEL] = MODEL_IDS[settings.model]
    c[F_MU0] = settings.mu0
    c[F_FACTOR] = settings.coating_factor
    c[F_VISCOSITY_PA_S] = settings.viscosity_Pa_s
    c[F_ROUGHNESS_M] = settings.roughness_m
    c[F_ESTAR_PA] = estar_Pa
    c[F_BK_SCALE] = settings.bk_sliding_scale_m_per_s
    if settings.model == "benedict_kelley":
        if not 0.0 <= settings.roughness_m < BK_ROUGHNESS_LIMIT_M:
            raise ValueError(f"roughness_m={settings.roughness_m}: Benedict-Kelley's roughness factor needs "
                             f"0 <= S < {BK_ROUGHNESS_LIMIT_M} m (50 µin)")
        c[F_BK_CR] = BK_ROUGHNESS_LIMIT_M / (BK_ROUGHNESS_LIMIT_M - settings.roughness_m)
    if settings.model == "xu2007":
        c[F_XU_LNK], c[F_XU_LGNU], c[F_XU_CP] = xu2007_case_constants(settings.viscosity_Pa_s, settings.roughness_m,
                                                                      estar_Pa)
    return c


def contact_modulus_Pa(E1_Pa: float, nu1: float, E2_Pa: float, nu2: float) -> float:
    """E* = 1/((1 − ν₁²)/E₁ + (1 − ν₂²)/E₂) (Johnson 1985, §4.2)."""
    return 1.0 / ((1.0 - nu1**2) / E1_Pa + (1.0 - nu2**2) / E2_Pa)


def path_kinematics(geom, speed_pinion_rad_per_s: float, s_m) -> dict:
    """Rigid-body kinematics of a spur pair at line-of-action positions *s* (from N_p, m).

    ρ_p = s, ρ_g = N_pN_g − s (the flanks' radii of curvature, docs/model.md Eq. 3); u_p = ω_p ρ_p,
    u_g = ω_g ρ_g with ω_g = ω_p r_bp/r_bg; V_s = u_p − u_g (zero at the pitch point, negative
    before it); V_e = (u_p + u_g)/2; SR = V_s/V_e; R = ρ_p ρ_g/(ρ_p + ρ_g).
    """
    s = np.asarray(s_m, dtype=float)
    w_p = speed_pinion_rad_per_s
    w_g = w_p * geom.base_radius_pinion_m / geom.base_radius_gear_m
    rho_p, rho_g = s, geom.loa_length_m - s
    u_p, u_g = w_p * rho_p, w_g * rho_g
    v_s, v_e = u_p - u_g, 0.5 * (u_p + u_g)
    return {"s_m": s, "rho_pinion_m": rho_p, "rho_gear_m": rho_g, "sliding_m_per_s": v_s,
            "entraining_m_per_s": v_e, "slide_to_roll": v_s / v_e, "radius_m": rho_p * rho_g / (rho_p + rho_g)}


def quasi_static_load_share(geom, s_m) -> np.ndarray:
    """Share of the normal force a pair carries at *s* under equal-stiffness sharing: 1 in single
    contact ([s_end − p_b, s_start + p_b]), ½ in double contact. A stand-in for the stiffness
    table's share, enough to show μ along the path (the kernel will use its own W_j)."""
    s = np.asarray(s_m, dtype=float)
    single = (s >= geom.s_single_begin_m - 1e-12) & (s <= geom.s_single_end_m + 1e-12)
    return np.where(single, 1.0, 0.5)


def mu_along_path(geom, settings: FrictionSettings, speed_pinion_rad_per_s: float, torque_pinion_Nm: float,
                  estar_Pa: float, s_m=None, n: int = 41, load_share=None):
    """μ (signed, coating factor applied) along the path of contact of a spur pair, with its inputs.

    The normal force W = T_p/r_bp is shared by :func:`quasi_static_load_share` unless *load_share*
    (an array like *s*) is given; w = share · W / b. Returns a dict of arrays: the kinematics of
    :func:`path_kinematics`, ``load_N_per_m``, ``hertz_pressure_Pa`` and ``mu``.
    """
    if s_m is None:
        s_m = np.linspace(geom.s_start_m, geom.s_end_m, n)
    out = path_kinematics(geom, speed_pinion_rad_per_s, s_m)
    share = quasi_static_load_share(geom, out["s_m"]) if load_share is None else np.asarray(load_share, float)
    w = share * torque_pinion_Nm / geom.base_radius_pinion_m / geom.spec.face_width_m
    c = pack(settings, estar_Pa)
    out["load_N_per_m"] = w
    out["hertz_pressure_Pa"] = np.sqrt(w * estar_Pa / (np.pi * out["radius_m"]))
    out["mu"] = np.array([pair_mu(c, wi, vs, ve, r) for wi, vs, ve, r in
                          zip(w, out["sliding_m_per_s"], out["entraining_m_per_s"], out["radius_m"])])
    return out
