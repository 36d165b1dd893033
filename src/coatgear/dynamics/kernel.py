"""Numba kernels: the 6-DOF right-hand side and an adaptive Dormand–Prince 5(4) driver.

Pure functions on arrays and scalars. ``p`` is the packed parameter array
(slots ``P_*`` in :mod:`.params`), ``curve`` one tooth pair's stiffness as
cubic splines on a uniform grid in the LOA position s, one per contact zone.
The discrete state of the model — which pairs are in contact, the friction direction of each pair (both change at known
times: *breakpoints*) and the backlash region (changes at located *events*) —
is held fixed over each step, so every step integrates a smooth vector field.

The kernel integrates v = u − e(t) instead of u = r_bp θ_p − r_bg θ_g: then
δ = y_p − y_g + v needs no trigonometry, and the static transmission error
enters only as the known forcing −ë = ω_e² e(t) of the v equation (one sine per
right-hand side instead of a sine and a cosine). :func:`to_kernel_state` and
:func:`from_kernel_state` convert at the boundary; everything outside the
kernel sees u.

Exact per-period statistics (:func:`integrate_stats`): over every accepted step
of a tracked mesh period the kernel finds the minimum and maximum of each
metric signal on the step's continuous extension — the order-4 dense output of
Dormand & Prince (Shampine 1986; Hairer, Nørsett & Wanner, *Solving ODEs I*,
§II.6) — at the step ends (one-sided limits: the discrete state is the step's
own) and at the interior stationary points (sign changes of the derivative,
refined on the polynomial), and integrates the signal and its square over the
step: in closed form on the same polynomial for the signals linear in the state,
by the step's own 5th-order quadrature of the stage values for the mesh force W.
Extrema, means and RMS are then independent of the output grid.

Cost per step (the statistics run on every step of a tracked period): the
polynomial signals are computed four at a time in vector registers (:mod:`.lanes`,
lane by lane the same IEEE sums as the scalar formulas, so the same bits), and the
functions called every step (:func:`step_stats`, :func:`dip_possible`,
:func:`dense_sample`) make no calls and have one exit: numba's reference-count
pruning then removes every array argument's atomic incref/decref pair, which a
function with calls inside branches keeps (two atomic operations per array and
call). The rare interior searches are the separate :func:`step_extrema`.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numba.extending import overload

from .lanes import (
    add_rows4, dense_coefficients_intrinsic, dense_sample_intrinsic, lane, lanes4, search_bits4, signal_terms_intrinsic,
    store4_2d,
)
from . import friction as fric
from . import pair_kernel as pk
from .params import (
    P_AT, P_B, P_CB, P_CM, P_CT, P_DMAX, P_EA, P_H0, P_KB, P_LOA,
    P_MU, P_PB, P_PHE, P_PHI0, P_RTOL, P_SEND, P_SPITCH,
    P_SSTART, P_TMESH, P_WE, P_ATOL_X, P_ATOL_V, N_STATE,
    P_INV_MP, P_INV_MG, P_INV_DS, P_RBP_IP, P_RBG_IG, P_ZORIGIN, P_ZCELLS,
    ZONE_DOUBLE, ZONE_SINGLE, ZONE_LEAVING, PP_BP, PP_NBP, P_FR_OMEGA_P, P_FR_OMEGA_G, P_FR_INV_B, P_FR_C,
)

# Dormand & Prince (1980) RK5(4)7M tableau, as in Hairer, Nørsett & Wanner, Table II.5.2.
DP_C = np.array([0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0, 1.0])
DP_A = np.array([
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [1 / 5, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3 / 40, 9 / 40, 0.0, 0.0, 0.0, 0.0],
    [44 / 45, -56 / 15, 32 / 9, 0.0, 0.0, 0.0],
    [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729, 0.0, 0.0],
    [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656, 0.0],
    [35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84],
])
DP_B = np.array([35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0.0])
# Error weights: 5th-order minus embedded 4th-order solution.
DP_E = np.array([-71 / 57600, 0.0, 71 / 16695, -71 / 1920, 17253 / 339200, -22 / 525, 1 / 40])
# Continuous extension of order 4 (Shampine 1986), coefficients of θ, θ², θ³, θ⁴.
DP_P = np.array([
    [1.0, -8048581381 / 2820520608, 8663915743 / 2820520608, -12715105075 / 11282082432],
    [0.0, 0.0, 0.0, 0.0],
    [0.0, 131558114200 / 32700410799, -68118460800 / 10900136933, 87487479700 / 32700410799],
    [0.0, -1754552775 / 470086768, 14199869525 / 1410260304, -10690763975 / 1880347072],
    [0.0, 127303824393 / 49829197408, -318862633887 / 49829197408, 701980252875 / 199316789632],
    [0.0, -282668133 / 205662961, 2019193451 / 616988883, -1453857185 / 822651844],
    [0.0, 40617522 / 29380423, -110615467 / 29380423, 69997945 / 29380423],
])

SAFETY, MIN_FACTOR, MAX_FACTOR = 0.9, 0.2, 10.0
ERROR_EXPONENT = -1.0 / 5.0

STATUS_OK, STATUS_NAN, STATUS_DELTA, STATUS_UNDERFLOW, STATUS_MAX_STEPS = 0, 1, 2, 3, 4

N_WORK = 24  # entries mesh_state fills (the paper model 11, the per-pair model 18: pair_kernel.W_*; lubricated 6 more)
# a lubricated friction model fills 6 more, in both mesh models (mesh_state): per pair j = 0, 1 (the per-pair
# model's slots A and B)
W_DFDN0, W_DFDN1 = 18, 19  # ∂F_j/∂N_j = −(μ_s + w ∂μ_s/∂w): the variational equations' coefficient
W_MU0, W_MU1 = 20, 21  # μ_s of each pair (signed as V_s; 0 out of contact)
W_DFDT0, W_DFDT1 = 22, 23  # T_m ∂F_j/∂T_m at fixed τ and state, through V_s, V_e ∝ 1/T_m (parameter column)

# Contact modes of the backlash dead zone, Eq. (7).
MODE_DRIVE, MODE_APART, MODE_BACK = 1, 0, -1

# --- exact per-period statistics (integrate_stats) --------------------------
# Metric signals. The first N_POLY are linear in the state, so on a step each is
# the quartic dense polynomial; f(δ) (Eq. 7) and W (Eq. 5, total normal force)
# depend on the contact mode and the stiffness as well.
SIG_XP, SIG_YP, SIG_XG, SIG_YG, SIG_DELTA, SIG_XP_DOT, SIG_YP_DOT, SIG_DELTA_DOT, SIG_F, SIG_W = range(10)
N_SIG = 10
N_POLY = 8
# Columns of one period's row: per signal (min, max, ∫x dt, ∫x² dt), then times.
ST_MIN, ST_MAX, ST_INT, ST_INT2 = 0, 1, 2, 3
COL_T_APART = 4 * N_SIG  # s with the teeth apart (mode 0)
COL_T_BACK = COL_T_APART + 1  # s in back-side contact
COL_T_DOUBLE = COL_T_APART + 2  # s with two pairs in the contact zone
COL_T_TRACKED = COL_T_APART + 3  # s integrated (= T_m for a complete period)
COL_EVENTS = COL_T_APART + 4  # backlash events located in the period
N_PCOL = COL_T_APART + 5
# Interior nodes on [0, 1] (3-point Gauss–Legendre) at which the derivative's sign is
# checked between the step ends; GL_W is kept for callers that integrate on them.
GL_X = np.array([0.5 - 0.5 * np.sqrt(0.6), 0.5, 0.5 + 0.5 * np.sqrt(0.6)])
GL_W = np.array([5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0])
N_NODES = GL_X.shape[0] + 2  # with the two step ends
# ∫₀¹ θ^(i+j) dθ = 1/(i+j+1): ∫ p² of p = Σ a_i θ^i is aᵀ H a
HILBERT5 = 1.0 / (np.arange(5)[:, None] + np.arange(5)[None, :] + 1.0)
# step_stats' scratch: the coefficients a0 … a4 in θ (rows) of the N_POLY polynomial signals (columns)
N_POLY_ROWS = 5
ROOT_ITER = 60


@njit(cache=True, error_model="numpy", inline="always")
def stiffness_at(curve, p, zone, s_m):
    """Pair stiffness at s from the spline of one zone (see params.pair_curve_from_table).

    Beyond a zone's first or last node the end cell's cubic is extrapolated: the
    zone ends at a breakpoint less than one cell away.
    """
    x = (s_m - p[P_ZORIGIN + zone]) * p[P_INV_DS]
    n_cells = int(p[P_ZCELLS + zone])
    i = int(np.floor(x))
    if i < 0:
        i = 0
    elif i > n_cells - 1:
        i = n_cells - 1
    f = x - i
    c = curve[zone, i]
    return c[0] + f * (c[1] + f * (c[2] + f * c[3]))


@njit(cache=True, error_model="numpy", inline="always")
def branch_at(p, phase):
    """Discrete state at a mesh phase in [0, 1): (pair 1 in contact, λ0, λ1).

    λ_j = sgn(s_P − s_j) (Eq. 2): +1 before the pitch point, where the pinion
    surface is the slower one and friction drives it forward.
    """
    s0 = p[P_SSTART] + phase * p[P_PB]
    s1 = s0 + p[P_PB]
    in1 = 1.0 if s1 < p[P_SEND] else 0.0
    lam0 = 1.0 if s0 < p[P_SPITCH] else -1.0
    lam1 = 1.0 if s1 < p[P_SPITCH] else -1.0
    return in1, lam0, lam1


@njit(cache=True, error_model="numpy", inline="always")
def dead_zone(delta_m, b_m, mode):
    """f(δ) of Eq. (7) on the branch of the given contact mode."""
    if mode == MODE_DRIVE:
        return delta_m - b_m
    if mode == MODE_BACK:
        return delta_m + b_m
    return 0.0


# The lubricated models inlined into :func:`lubricated_friction`, which the right-hand side inlines after
# typing (:func:`lubricated_friction_inline`): code inlined with ``inline="always"`` into the right-hand side
# itself would be processed in the constant model's specialisation too before its branch is pruned
# (measured: +30 % JIT for the plain kernels, +70 % for the orbit's), while a typed inline in a pruned
# branch is never compiled there.
_xu2007_inline = njit(cache=True, error_model="numpy", inline="always")(fric.xu2007_from_constants.py_func)
_benedict_kelley_inline = njit(cache=True, error_model="numpy", inline="always")(
    fric.benedict_kelley_derivatives.py_func)


@njit(cache=True, error_model="numpy", inline="always")
def _lubricated_pair(model, factor, c0, c1, c2, omega_p, omega_g, inv_b, loa, n_N, s_m):
    """One pair's (F_j, ∂F_j/∂N_j, μ_s, T_m ∂F_j/∂T_m); see :func:`lubricated_friction`."""
    if not n_N > 0.0:
        return 0.0, 0.0, 0.0, 0.0
    rho_g = loa - s_m
    u_p = omega_p * s_m
    u_g = omega_g * rho_g
    v_s = u_p - u_g
    v_e = 0.5 * (u_p + u_g)
    w = n_N * inv_b
    if model == fric.MODEL_XU2007:  # c0…c2: Xu's case constants (friction.xu2007_case_constants)
        mu, d_w, d_vs, d_ve = _xu2007_inline(w, v_s, v_e, s_m * rho_g / loa, c0, c1, c2)
    else:  # Benedict–Kelley; c0…c2: viscosity, roughness factor C_R, sliding scale
        mu, d_w, d_vs, d_ve = _benedict_kelley_inline(w, v_s, v_e, c0, c1, c2)
    mu, d_w, d_vs, d_ve = factor * mu, factor * d_w, factor * d_vs, factor * d_ve
    return -mu * n_N, -(mu + w * d_w), mu, n_N * (v_s * d_vs + v_e * d_ve)


@njit(cache=True, error_model="numpy")
def lubricated_friction(model, factor, c0, c1, c2, omega_p, omega_g, inv_b, loa, n0_N, s0_m, n1_N, s1_m):
    """Both pairs' friction from a lubricated model: (F_j, ∂F_j/∂N_j, μ_s, T_m ∂F_j/∂T_m) of pair 0, then pair 1.

    F_j = −μ_s N_j is the friction force on the pinion along x (docs/model.md §2), μ_s the model's
    (:func:`.friction.pair_mu_derivatives`: Benedict & Kelley 1961; Xu et al. 2007, J. Mech. Des.
    129:58–68) times the coating factor, of the pair's load per unit width w = N_j/b and of its
    kinematics at s_j from the *nominal* rotation, as λ_j: ρ_p = s, ρ_g = N_pN_g − s,
    V_s = ω_p ρ_p − ω_g ρ_g, V_e = (ω_p ρ_p + ω_g ρ_g)/2, R = ρ_p ρ_g/N_pN_g. sgn(μ_s) = sgn(V_s) =
    −λ_j within a step, so F_j has the constant model's direction and its power −μ_s N_j V_s ≤ 0;
    μ_s is continuous through the pitch point (both models vanish there). The state enters only
    through N_j: ∂F_j/∂N_j = −(μ_s + w ∂μ_s/∂w). V_s, V_e ∝ ω_p ∝ 1/T_m, so at fixed τ
    T_m ∂F_j/∂T_m = N_j (V_s ∂μ_s/∂V_s + V_e ∂μ_s/∂V_e) (the mesh-period column of the continuation).
    Scalars only (the model's packed constants c0…c2 read by :func:`mesh_state`); the kernels inline it
    (:func:`lubricated_friction_inline`).
    """
    f0, d0, m0, t0 = _lubricated_pair(model, factor, c0, c1, c2, omega_p, omega_g, inv_b, loa, n0_N, s0_m)
    f1, d1, m1, t1 = _lubricated_pair(model, factor, c0, c1, c2, omega_p, omega_g, inv_b, loa, n1_N, s1_m)
    return f0, d0, m0, t0, f1, d1, m1, t1


def lubricated_friction_inline(model, factor, c0, c1, c2, omega_p, omega_g, inv_b, loa, n0_N, s0_m, n1_N, s1_m):
    """:func:`lubricated_friction`, inlined after typing where the right-hand side calls it.

    As a call it cost the lubricated kernels 2.4x the constant μ's per right-hand side, and not for
    its arithmetic: a call can fail, and its error exit keeps numba's reference-count pruning from
    removing the atomic incref/decref pair of every array argument of the function around it
    (:func:`.driver.dp_step`: 9 arrays at entry, 6 more per stage). Typed inlining leaves no call,
    and, unlike ``inline="always"``, happens after numba has pruned the constant model's
    ``fr is None`` branch, so that model's kernels never see this code (see
    :func:`.pair_kernel.mesh_state_inline`). Only the plain integrator's stages inline it
    (``inline_friction`` of :func:`mesh_state`): each copy costs compile time (the per-pair plain kernel
    +12 CPU-s), and the orbit kernel's right-hand side, which keeps refcounts of its own, gains little.
    """
    return lubricated_friction(model, factor, c0, c1, c2, omega_p, omega_g, inv_b, loa, n0_N, s0_m, n1_N, s1_m)


@overload(lubricated_friction_inline, inline="always", jit_options={"error_model": "numpy"})
def _lubricated_friction_inline(model, factor, c0, c1, c2, omega_p, omega_g, inv_b, loa, n0_N, s0_m, n1_N, s1_m):
    return lubricated_friction.py_func


# its body inlined before typing, into per_pair_friction (itself inlined after typing: one typed inline, not two)
_lubricated_friction_body = njit(cache=True, error_model="numpy", inline="always")(lubricated_friction.py_func)


@njit(cache=True, error_model="numpy")
def lubricated_active(fr, n_N, s_m):
    """Whether a pair's lubricated friction force is on the active side of its kink (the variational clip flags).

    F_j(N_j) is continuous with a jump in ∂F_j/∂N_j where it switches on: at N_j = 0 and, for
    Benedict–Kelley, where the logarithm's argument 29.66 w/(ν₀ √(V_s² + v²) V_r²) reaches 1 (the clip
    max(0, ·) of :func:`.friction.benedict_kelley_derivatives`). The orbit integration locates both.
    """
    if not n_N > 0.0:
        return False
    c = P_FR_C
    if int(fr[c + fric.F_MODEL]) != fric.MODEL_BENEDICT_KELLEY:
        return True
    u_p = fr[P_FR_OMEGA_P] * s_m
    u_g = fr[P_FR_OMEGA_G] * (fr[P_LOA] - s_m)
    v_s = u_p - u_g
    v = fr[c + fric.F_BK_SCALE]
    v_r = u_p + u_g
    w = n_N * fr[P_FR_INV_B]
    return fric.BK_CONSTANT_SI * w > fr[c + fric.F_VISCOSITY_PA_S] * np.sqrt(v_s * v_s + v * v) * v_r * v_r


@njit(cache=True, error_model="numpy", inline="always")
def _friction_constants(fr):
    """(model, factor, c0, c1, c2, ω_p, ω_g, 1/b) of the packed lubricated model (the arguments of
    :func:`lubricated_friction` but the pairs' loads and positions)."""
    c = P_FR_C
    model = int(fr[c + fric.F_MODEL])
    if model == fric.MODEL_XU2007:
        c0, c1, c2 = fr[c + fric.F_XU_LNK], fr[c + fric.F_XU_LGNU], fr[c + fric.F_XU_CP]
    else:
        c0, c1, c2 = fr[c + fric.F_VISCOSITY_PA_S], fr[c + fric.F_BK_CR], fr[c + fric.F_BK_SCALE]
    return model, fr[c + fric.F_FACTOR], c0, c1, c2, fr[P_FR_OMEGA_P], fr[P_FR_OMEGA_G], fr[P_FR_INV_B]


@njit(cache=True, error_model="numpy")
def per_pair_friction(pp, fr, phase, mode, out):
    """The per-pair model's friction from a lubricated model, in place of the constant μ's in ``out``.

    ``out`` holds :func:`.pair_kernel.mesh_state` at the state. Each slot's pair (A at s_a, B at s_b,
    either of which may lie off the theoretical path) gets μ_j from its own compressive normal force
    N_j = max(σ_j W_j, 0) and the nominal kinematics at s_j (:func:`lubricated_friction`, as the paper
    model's pairs); F_j = −μ_s N_j has the direction λ_j of the interval (sgn μ_s = sgn V_s = −λ_j).
    Overwrites the friction force, its term of ü and its moments (out[6], out[8:11]) and fills the
    slots W_DFDN*, W_MU*, W_DFDT* (j = 0 slot A, 1 slot B). A call, or inlined after typing
    (:func:`per_pair_friction_inline`; :func:`mesh_state`'s ``inline_friction``): the constant model's
    right-hand side, whose ``fr is None`` prunes it, never compiles it.
    """
    model, factor, c0, c1, c2, om_p, om_g, inv_b = _friction_constants(fr)
    loa = pp[P_LOA]
    s_a = pp[P_SSTART] + phase * pp[P_PB]
    s_b = s_a + out[pk.W_OFF_B] * pp[P_PB]
    n_a = max(pk._side(mode & 3) * out[4], 0.0)  # σ = 0 apart (and for an empty slot B)
    n_b = max(pk._side((mode >> 2) & 3) * out[5], 0.0)
    (f_a, out[W_DFDN0], out[W_MU0], out[W_DFDT0], f_b, out[W_DFDN1], out[W_MU1],
     out[W_DFDT1]) = _lubricated_friction_body(model, factor, c0, c1, c2, om_p, om_g, inv_b, loa, n_a, s_a, n_b,
                                               s_b)
    moment_p = f_a * s_a + f_b * s_b
    moment_g = -(f_a * (loa - s_a) + f_b * (loa - s_b))
    out[6] = f_a + f_b
    out[8] = pp[P_RBP_IP] * moment_p - pp[P_RBG_IG] * moment_g
    out[9] = moment_p
    out[10] = moment_g


def per_pair_friction_inline(pp, fr, phase, mode, out):
    """:func:`per_pair_friction`, inlined after typing where the right-hand side calls it (as
    :func:`lubricated_friction_inline`, and for the same reason: a call keeps the refcounts)."""
    per_pair_friction(pp, fr, phase, mode, out)


@overload(per_pair_friction_inline, inline="always", jit_options={"error_model": "numpy"})
def _per_pair_friction_inline(pp, fr, phase, mode, out):
    return per_pair_friction.py_func


@njit(cache=True, error_model="numpy", inline="always")
def mesh_state(t, y, p, curve, pp, fr, phase, in1, lam0, lam1, mode, out, inline_friction=None):
    """Mesh quantities at time t: fills out[0:11] (the per-pair model out[0:N_WORK]).

    out = (δ, δ̇, f(δ), e, W0, W1, F_friction, k_mesh, friction term of ü,
    friction moment on the pinion, on the gear).
    δ = y_p − y_g + v (Eq. 8 with v = r_bp θ_p − r_bg θ_g − e(t)); per pair
    W_j = k_j f(δ) + (k_j/k_m) c_m δ̇ (Eq. 5, total damping c_m of Eq. 6 shared by
    stiffness, acting only in contact). With ``pp`` (the per-pair model's packed
    parameters, None for the paper's: numba compiles each model on its own) this is
    :func:`.pair_kernel.mesh_state`, for which ``mode`` encodes every pair. With ``fr`` (the packed
    parameters of a lubricated friction model, slots P_FR_*; None for the constant μ, whose
    specialisation then has none of its code) μ_j is evaluated per pair (:func:`lubricated_friction`;
    per-pair :func:`per_pair_friction`) and out[18:24] get its slots W_DFDN*, W_MU*, W_DFDT*. The
    lubricated friction is a call, or, with ``inline_friction`` not None (the plain integrator's every
    stage), inlined after typing: the call costs the refcounts of the function around it
    (:func:`lubricated_friction_inline`), each inlined copy its compile time.
    """
    if pp is not None:
        pk.mesh_state_inline(t, y, pp, curve, phase, mode, out)
        if fr is not None:
            if inline_friction is None:
                per_pair_friction(pp, fr, phase, mode, out)
            else:
                per_pair_friction_inline(pp, fr, phase, mode, out)
        return
    e = p[P_EA] * np.sin(p[P_WE] * t + p[P_PHE])
    delta = y[1] - y[3] + y[4]
    delta_dot = y[6] - y[8] + y[9]
    s0 = p[P_SSTART] + phase * p[P_PB]
    s1 = s0 + p[P_PB]
    # pair 0 is in its double-contact zone exactly while pair 1 is in contact
    k0 = stiffness_at(curve, p, ZONE_DOUBLE if in1 > 0.0 else ZONE_SINGLE, s0)
    k1 = stiffness_at(curve, p, ZONE_LEAVING, s1) * in1
    k_mesh = k0 + k1
    f = dead_zone(delta, p[P_B], mode)
    w_total = 0.0
    if mode != MODE_APART:
        w_total = k_mesh * f + p[P_CM] * delta_dot
    w0 = w_total * (k0 / k_mesh)
    w1 = w_total - w0
    # Coulomb friction acts on the compressive normal force N_j ≥ 0: W_j in drive
    # contact, −W_j on the back flanks, none under the damping-induced tension just
    # before separation. With F_j = μ λ_j N_j its power is −μ N_j |v_j| ≤ 0 always.
    if fr is None:
        f0 = lam0 * (p[P_MU] * max(mode * w0, 0.0))
        f1 = lam1 * (p[P_MU] * max(mode * w1, 0.0))
    else:  # μ_j of each pair from its load and nominal kinematics (pair 1 carries nothing out of contact)
        model, factor, c0, c1, c2, om_p, om_g, inv_b = _friction_constants(fr)
        loa = p[P_LOA]
        n0, n1 = max(mode * w0, 0.0), max(mode * w1, 0.0)
        if inline_friction is None:
            (f0, out[W_DFDN0], out[W_MU0], out[W_DFDT0], f1, out[W_DFDN1], out[W_MU1],
             out[W_DFDT1]) = lubricated_friction(model, factor, c0, c1, c2, om_p, om_g, inv_b, loa, n0, s0, n1, s1)
        else:
            (f0, out[W_DFDN0], out[W_MU0], out[W_DFDT0], f1, out[W_DFDN1], out[W_MU1],
             out[W_DFDT1]) = lubricated_friction_inline(model, factor, c0, c1, c2, om_p, om_g, inv_b, loa, n0, s0,
                                                        n1, s1)
    friction = f0 + f1
    # Friction moments in each gear's sense of rotation: arms s_j on the pinion,
    # N_pN_g − s_j on the gear (docs/model.md, Eq. M5).
    moment_p = f0 * s0 + f1 * s1
    moment_g = -(f0 * (p[P_LOA] - s0) + f1 * (p[P_LOA] - s1))
    out[0] = delta
    out[1] = delta_dot
    out[2] = f
    out[3] = e
    out[4] = w0
    out[5] = w1
    out[6] = friction
    out[7] = k_mesh
    out[8] = p[P_RBP_IP] * moment_p - p[P_RBG_IG] * moment_g
    out[9] = moment_p
    out[10] = moment_g


@njit(cache=True, error_model="numpy", inline="always")
def rhs(t, y, p, curve, pp, fr, period_index, in1, lam0, lam1, mode, work, dydt, row, inline_friction=None):
    """dy/dt of the 10-state model (docs/model.md, Eqs. M1–M5) into dydt[row].

    y = (x_p, y_p, x_g, y_g, v, ẋ_p, ẏ_p, ẋ_g, ẏ_g, v̇), v = u − e(t). ``inline_friction``: see
    :func:`mesh_state`.
    """
    phase = p[P_PHI0] + t / p[P_TMESH] - period_index
    mesh_state(t, y, p, curve, pp, fr, phase, in1, lam0, lam1, mode, work, inline_friction)
    w_total = work[4] + work[5]
    friction = work[6]
    kb, cb = p[P_KB], p[P_CB]
    for i in range(5):
        dydt[row, i] = y[5 + i]
    dydt[row, 5] = (friction - cb * y[5] - kb * y[0]) * p[P_INV_MP]
    dydt[row, 6] = (-w_total - cb * y[6] - kb * y[1]) * p[P_INV_MP]
    dydt[row, 7] = (-friction - cb * y[7] - kb * y[2]) * p[P_INV_MG]
    dydt[row, 8] = (w_total - cb * y[8] - kb * y[3]) * p[P_INV_MG]
    # v̈ = ü − ë, and −ë = ω_e² e for e = e_a sin(ω_e t + φ_e)
    dydt[row, 9] = p[P_AT] - p[P_CT] * w_total + work[8] + p[P_WE] * p[P_WE] * work[3]


@njit(cache=True, error_model="numpy")
def rhs_call(t, y, p, curve, pp, fr, period_index, in1, lam0, lam1, mode, work, dydt, row):
    """:func:`rhs` as a call, not inlined: for the drivers' once-per-breakpoint f0 (compile time)."""
    rhs(t, y, p, curve, pp, fr, period_index, in1, lam0, lam1, mode, work, dydt, row)


@njit(cache=True, error_model="numpy", inline="always")
def state_error(h, y, y_new, k_stages, p):
    """Scaled RMS norm of a step's error estimate over the 10 states (Hairer, Nørsett & Wanner, II.4)."""
    err2 = 0.0
    rtol = p[P_RTOL]
    for i in range(N_STATE):
        e = 0.0
        for s in range(7):
            e += DP_E[s] * k_stages[s, i]
        atol = p[P_ATOL_X] if i < 5 else p[P_ATOL_V]
        scale = atol + rtol * max(abs(y[i]), abs(y_new[i]))
        r = h * e / scale
        err2 += r * r
    return np.sqrt(err2 / N_STATE)


@njit(cache=True, error_model="numpy")
def dense_eval(y, h, k_stages, theta, out):
    """Continuous extension of the first out.shape[0] states at t + θh (4th order, Shampine 1986)."""
    q0 = theta
    q1 = theta * theta
    q2 = q1 * theta
    q3 = q2 * theta
    for i in range(out.shape[0]):
        acc = 0.0
        for s in range(7):
            acc += k_stages[s, i] * (DP_P[s, 0] * q0 + DP_P[s, 1] * q1 + DP_P[s, 2] * q2 + DP_P[s, 3] * q3)
        out[i] = y[i] + h * acc


# :func:`dense_eval` of the 10 states into out[row] (arguments y, h, k_stages, θ, out, row): the same
# sums, four states a lane (0-3, 4-7, 6-9), for the output samples.
dense_sample = dense_sample_intrinsic(DP_P)


@njit(cache=True, error_model="numpy", inline="always")
def stiffness_slope_at(curve, p, zone, s_m):
    """Pair stiffness and its slope dk/ds at s, from the same spline cell as :func:`stiffness_at`."""
    x = (s_m - p[P_ZORIGIN + zone]) * p[P_INV_DS]
    n_cells = int(p[P_ZCELLS + zone])
    i = int(np.floor(x))
    if i < 0:
        i = 0
    elif i > n_cells - 1:
        i = n_cells - 1
    f = x - i
    c0, c1, c2, c3 = curve[zone, i, 0], curve[zone, i, 1], curve[zone, i, 2], curve[zone, i, 3]
    return c0 + f * (c1 + f * (c2 + f * c3)), (c1 + f * (2.0 * c2 + 3.0 * f * c3)) * p[P_INV_DS]


@njit(cache=True, error_model="numpy", inline="always")
def poly_val(poly, sig, th):
    """Value of polynomial signal ``sig`` at θ on the current step (coefficients a0 … a4 in θ: poly[0:5, sig])."""
    return poly[0, sig] + th * (poly[1, sig] + th * (poly[2, sig] + th * (poly[3, sig] + th * poly[4, sig])))


@njit(cache=True, error_model="numpy", inline="always")
def poly_der(poly, sig, th):
    """d/dθ of :func:`poly_val`."""
    return poly[1, sig] + th * (2.0 * poly[2, sig] + th * (3.0 * poly[3, sig] + th * 4.0 * poly[4, sig]))


@njit(cache=True, error_model="numpy", inline="always")
def poly_der2(poly, sig, th):
    """d²/dθ² of :func:`poly_val`."""
    return 2.0 * poly[2, sig] + th * (6.0 * poly[3, sig] + th * 12.0 * poly[4, sig])


@njit(cache=True, error_model="numpy")
def force_at(p, curve, pp, poly, th, h, phase_t, in1, mode):
    """Total normal mesh force W (Eq. 5, as :func:`mesh_state`) and dW/dθ on the dense output.

    δ from the position polynomial, δ̇ from the velocity polynomial (the states the
    right-hand side would see); the derivative is the exact derivative of this W(θ).
    """
    t_mesh = p[P_TMESH]
    if pp is not None:
        return pk.force_and_slope(pp, curve, phase_t + th * h / t_mesh, p[P_PB] * h / t_mesh, mode,
                                  poly_val(poly, SIG_DELTA, th), poly_der(poly, SIG_DELTA, th),
                                  poly_val(poly, SIG_DELTA_DOT, th), poly_der(poly, SIG_DELTA_DOT, th))
    if mode == MODE_APART:
        return 0.0, 0.0
    s0 = p[P_SSTART] + (phase_t + th * h / t_mesh) * p[P_PB]
    if in1 > 0.0:
        k0, dk0 = stiffness_slope_at(curve, p, ZONE_DOUBLE, s0)
        k1, dk1 = stiffness_slope_at(curve, p, ZONE_LEAVING, s0 + p[P_PB])
    else:
        k0, dk0 = stiffness_slope_at(curve, p, ZONE_SINGLE, s0)
        k1, dk1 = 0.0, 0.0
    k_mesh = k0 + k1
    dk_dth = (dk0 + dk1) * p[P_PB] * h / t_mesh
    d = poly_val(poly, SIG_DELTA, th)
    f = d - p[P_B] if mode == MODE_DRIVE else d + p[P_B]
    cm = p[P_CM]
    w = k_mesh * f + cm * poly_val(poly, SIG_DELTA_DOT, th)
    dw = dk_dth * f + k_mesh * poly_der(poly, SIG_DELTA, th) + cm * poly_der(poly, SIG_DELTA_DOT, th)
    return w, dw


@njit(cache=True, error_model="numpy")
def poly_stationary(poly, sig, a, b, ga):
    """Root of d/dθ poly in [a, b] (derivative ga at a, opposite sign at b): safeguarded Newton."""
    x = 0.5 * (a + b)
    for _ in range(ROOT_ITER):
        g = poly_der(poly, sig, x)
        if g == 0.0:
            return x
        if (g > 0.0) == (ga > 0.0):
            a = x
        else:
            b = x
        g2 = poly_der2(poly, sig, x)
        x_new = x - g / g2 if g2 != 0.0 else 0.5 * (a + b)
        if not (a < x_new < b):
            x_new = 0.5 * (a + b)
        if abs(x_new - x) < 1e-14 or b - a < 1e-14:
            return x_new
        x = x_new
    return x


@njit(cache=True, error_model="numpy")
def force_stationary(p, curve, pp, poly, h, phase_t, in1, mode, a, b, ga, gb):
    """Root of dW/dθ in [a, b] with ga, gb of opposite signs: Illinois regula falsi."""
    side = 0
    x = a
    x_old = b
    for _ in range(ROOT_ITER):
        x = b - gb * (b - a) / (gb - ga)
        if not (a < x < b):
            x = 0.5 * (a + b)
        if abs(x - x_old) < 1e-13:
            return x
        x_old = x
        _, gx = force_at(p, curve, pp, poly, x, h, phase_t, in1, mode)
        if gx == 0.0 or b - a < 1e-13:
            return x
        if (gx > 0.0) == (gb > 0.0):
            b, gb = x, gx
            if side == -1:
                ga *= 0.5
            side = -1
        else:
            a, ga = x, gx
            if side == 1:
                gb *= 0.5
            side = 1
    return x


# Dense-output coefficients of θ … θ⁴ of the states i0 … i0 + 3: h Σ_s k_s P[s, j] (Shampine 1986), per
# lane the scalar sum over the stages in order (stage 1 has P[1] = 0 and is left out).
_dense_coefficients4 = dense_coefficients_intrinsic(DP_P)


@njit(cache=True, error_model="numpy", inline="always")
def _store_coefficients(poly, row, a, b, c):
    """Row ``row`` of the signals' coefficients from those of the states 0-3 (a), 4-7 (b), 6-9 (c)."""
    store4_2d(poly, row, 0, a)
    store4_2d(poly, row, 4, lanes4(lane(a, 1) - lane(a, 3) + lane(b, 0), lane(b, 1), lane(b, 2),
                                   lane(c, 0) - lane(c, 2) + lane(c, 3)))


# Step terms of four polynomial signals (coefficients poly[0:5, col:col + 4]), a lane each: a0, a1, the
# min and max of the step ends, the reach Σ|a_j| (|p(θ) − a0| ≤ Σ|a_j| on [0, 1]), the slope bound
# 2|a2| + 3|a3| + 4|a4|, ∫₀¹ p dθ and ∫₀¹ p² dθ = aᵀ H a (H the 5×5 Hilbert matrix), each summed in
# the order of the scalar formula.
_signal_terms4 = signal_terms_intrinsic(HILBERT5)


@njit(cache=True, error_model="numpy")
def step_stats(h, y, k_stages, p, mode, in1, poly, stats, k, w_stage):
    """Add one accepted step [t, t + h] to row k of the period statistics (columns ST_*, COL_*).

    Per signal: min and max over the step's dense output — at both ends, with this
    step's discrete state (the one-sided limits at breakpoints and events), and at
    every interior zero of the derivative (:func:`step_extrema`) — and the
    integrals ∫x dt, ∫x² dt. For the signals linear in the state the dense output
    is a quartic in θ: integrals in closed form. For W (``w_stage``: W at the 7
    stages, stage 0 at (t, y)) the integrals are the step's own Dormand–Prince
    quadrature h Σ b_s W_s, h Σ b_s W_s² — the 5th-order solution of z′ = W,
    z′ = W² integrated along (so as accurate as the state).

    Returns the searches of interior extrema still to do, as the bit mask that
    :func:`step_extrema` takes (bit ``sig`` for polynomial signal sig, bit N_POLY
    for W): only where the step could reach beyond the period's running extremes.
    ``poly`` (N_POLY_ROWS, N_POLY) is scratch: the coefficients a0 … a4 of the
    polynomial signals (column = signal), which the search reads. No calls here
    (the search is the caller's second call): numba's reference-count pruning then
    removes every array's incref/decref pair, two atomic operations per array and
    step otherwise.
    """
    sh = 0.0
    if mode != MODE_APART:
        sh = -p[P_B] if mode == MODE_DRIVE else p[P_B]
    # dense output y(θ) = y + h Σ_s k_s Σ_j P[s, j] θ^(j+1), four states a lane:
    # states 0-3 are the signals x_p … y_g; 4-7 and 6-9 give δ = y_p − y_g + v, ẋ_p, ẏ_p, δ̇
    a1, a2, a3, a4 = _dense_coefficients4(h, k_stages, 0)
    b1, b2, b3, b4 = _dense_coefficients4(h, k_stages, 4)
    c1, c2, c3, c4 = _dense_coefficients4(h, k_stages, 6)
    poly[0, SIG_XP] = y[0]
    poly[0, SIG_YP] = y[1]
    poly[0, SIG_XG] = y[2]
    poly[0, SIG_YG] = y[3]
    poly[0, SIG_DELTA] = y[1] - y[3] + y[4]
    poly[0, SIG_XP_DOT] = y[5]
    poly[0, SIG_YP_DOT] = y[6]
    poly[0, SIG_DELTA_DOT] = y[6] - y[8] + y[9]
    _store_coefficients(poly, 1, a1, b1, c1)
    _store_coefficients(poly, 2, a2, b2, c2)
    _store_coefficients(poly, 3, a3, b3, c3)
    _store_coefficients(poly, 4, a4, b4, c4)
    a0a, a1a, lo_a, hi_a, reach_a, slope_a, i1_a, i2_a = _signal_terms4(poly, 0)
    a0b, a1b, lo_b, hi_b, reach_b, slope_b, i1_b, i2_b = _signal_terms4(poly, 4)
    # min and max are exact: the ends now and the interior extrema later give the same extremes
    min_a, max_a = add_rows4(stats, k, 4 * SIG_XP, lo_a, hi_a, i1_a, i2_a, h)
    min_b, max_b = add_rows4(stats, k, 4 * SIG_DELTA, lo_b, hi_b, i1_b, i2_b, h)
    # search the interior only where the step could reach beyond the period's running
    # extremes and is not monotone
    out_a, free_a = search_bits4(a0a, a1a, reach_a, slope_a, min_a, max_a)
    out_b, free_b = search_bits4(a0b, a1b, reach_b, slope_b, min_b, max_b)
    reach_out = out_a | (out_b << 4)
    if mode != MODE_APART:
        # δ's extremes matter also where they could move those of f(δ) = δ ∓ b (a margin
        # far above the round-off of the bound: skipping never changes an extreme)
        cf = 4 * SIG_F
        a0 = lane(a0b, 0)
        r = lane(reach_b, 0) + 1e-12 * (abs(a0) + lane(reach_b, 0))
        if (a0 + sh - r < stats[k, cf + ST_MIN]) | (a0 + sh + r > stats[k, cf + ST_MAX]):
            reach_out |= 1 << SIG_DELTA
    todo = reach_out & (free_a | (free_b << 4))
    # f(δ) of Eq. (7): δ ∓ b on the step's contact branch, 0 apart
    c = 4 * SIG_F
    if mode == MODE_APART:
        f_lo = f_hi = f_i1 = f_i2 = 0.0
    else:
        d_i1 = lane(i1_b, 0)
        f_lo, f_hi = lane(lo_b, 0) + sh, lane(hi_b, 0) + sh
        f_i1 = d_i1 + sh
        f_i2 = lane(i2_b, 0) + 2.0 * sh * d_i1 + sh * sh
    stats[k, c + ST_MIN] = min(stats[k, c + ST_MIN], f_lo)
    stats[k, c + ST_MAX] = max(stats[k, c + ST_MAX], f_hi)
    stats[k, c + ST_INT] += h * f_i1
    stats[k, c + ST_INT2] += h * f_i2
    # W: integrals from the stages; extrema at the ends (stage 0 and 6 are (t, y) and (t + h, y_new))
    # and, where the stage values come within their own spread of the running extremes, at
    # interior stationary points
    c = 4 * SIG_W
    w_i1 = w_i2 = 0.0
    w_slo = w_shi = w_stage[0]
    for s in range(7):
        ws = w_stage[s]
        w_i1 += DP_B[s] * ws
        w_i2 += DP_B[s] * ws * ws
        w_slo = min(w_slo, ws)
        w_shi = max(w_shi, ws)
    spread = w_shi - w_slo
    if mode != MODE_APART and (w_slo - spread < stats[k, c + ST_MIN] or w_shi + spread > stats[k, c + ST_MAX]):
        todo |= 1 << N_POLY
    stats[k, c + ST_MIN] = min(stats[k, c + ST_MIN], min(w_stage[0], w_stage[6]))
    stats[k, c + ST_MAX] = max(stats[k, c + ST_MAX], max(w_stage[0], w_stage[6]))
    stats[k, c + ST_INT] += h * w_i1
    stats[k, c + ST_INT2] += h * w_i2
    stats[k, COL_T_TRACKED] += h
    if mode == MODE_APART:
        stats[k, COL_T_APART] += h
    elif mode == MODE_BACK:
        stats[k, COL_T_BACK] += h
    if in1 > 0.0:
        stats[k, COL_T_DOUBLE] += h
    # every array is used once more here, past the branches: numba releases each at the one exit
    y.shape, k_stages.shape, p.shape, poly.shape, stats.shape, w_stage.shape
    return todo


@njit(cache=True, error_model="numpy")
def step_extrema(todo, h, p, curve, pp, phase_t, in1, mode, poly, stats, k):
    """The interior extrema of one step that :func:`step_stats` left to do (bit mask ``todo``), into row k.

    A polynomial signal's: the zeros of its derivative found as sign changes between
    the ends and the Gauss nodes, refined on the polynomial (:func:`poly_stationary`);
    δ's count for f(δ) = δ ∓ b too. W's: W on the dense output at the Gauss nodes and
    θ = 1 and at the zeros of dW/dθ between them (:func:`force_stationary`).
    ``poly`` holds the step's coefficients as step_stats left them; ``phase_t`` is the
    mesh phase at t on the step's branch (as in :func:`rhs`). ``mode`` is the model's own
    (the per-pair model's encodes every pair; f(δ) follows its :func:`.pair_kernel.summary_mode`).
    """
    smode = mode
    if pp is not None:
        smode = pk.summary_mode(mode)
    sh = 0.0
    if smode != MODE_APART:
        sh = -p[P_B] if smode == MODE_DRIVE else p[P_B]
    for sig in range(N_POLY):
        if not todo & (1 << sig):
            continue
        c = 4 * sig
        lo = np.inf
        hi = -np.inf
        g_prev = poly[1, sig]
        th_prev = 0.0
        for j in range(GL_X.shape[0] + 1):
            th = GL_X[j] if j < GL_X.shape[0] else 1.0
            g = poly_der(poly, sig, th)
            if (g > 0.0 and g_prev < 0.0) or (g < 0.0 and g_prev > 0.0):
                x = poly_stationary(poly, sig, th_prev, th, g_prev)
                v = poly_val(poly, sig, x)
                lo = min(lo, v)
                hi = max(hi, v)
            g_prev, th_prev = g, th
        stats[k, c + ST_MIN] = min(stats[k, c + ST_MIN], lo)
        stats[k, c + ST_MAX] = max(stats[k, c + ST_MAX], hi)
        if sig == SIG_DELTA and smode != MODE_APART:
            cf = 4 * SIG_F
            stats[k, cf + ST_MIN] = min(stats[k, cf + ST_MIN], lo + sh)
            stats[k, cf + ST_MAX] = max(stats[k, cf + ST_MAX], hi + sh)
    if todo & (1 << N_POLY):
        c = 4 * SIG_W
        w_lo = np.inf
        w_hi = -np.inf
        w_prev, g_prev = force_at(p, curve, pp, poly, 0.0, h, phase_t, in1, mode)
        th_prev = 0.0
        for j in range(GL_X.shape[0] + 1):
            th = GL_X[j] if j < GL_X.shape[0] else 1.0
            w, g = force_at(p, curve, pp, poly, th, h, phase_t, in1, mode)
            w_lo = min(w_lo, w)
            w_hi = max(w_hi, w)
            if (g > 0.0 and g_prev < 0.0) or (g < 0.0 and g_prev > 0.0):
                x = force_stationary(p, curve, pp, poly, h, phase_t, in1, mode, th_prev, th, g_prev, g)
                wx, _ = force_at(p, curve, pp, poly, x, h, phase_t, in1, mode)
                w_lo = min(w_lo, wx)
                w_hi = max(w_hi, wx)
            th_prev, g_prev = th, g
        stats[k, c + ST_MIN] = min(stats[k, c + ST_MIN], w_lo)
        stats[k, c + ST_MAX] = max(stats[k, c + ST_MAX], w_hi)


@njit(cache=True, error_model="numpy", inline="always")
def delta_of(t, y, p):
    """δ = y_p − y_g + v (kernel state; t kept for the event-function signature)."""
    return y[1] - y[3] + y[4]


@njit(cache=True, error_model="numpy", inline="always")
def mode_of(delta_m, b_m):
    """Contact mode of the dead zone, Eq. (7)."""
    if delta_m >= b_m:
        return MODE_DRIVE
    if delta_m <= -b_m:
        return MODE_BACK
    return MODE_APART


@njit(cache=True, error_model="numpy")
def dip_possible(y, y_new, h, k_stages, b, mode):
    """Whether δ may cross a backlash boundary and back inside one accepted step (see :func:`in_step_dip`).

    Only if δ̇ changes sign in the step, and a boundary of another mode lies within
    δ's reach. On the step δ is the dense output's quartic δ0 + h Σ_j c_j θ^j, so it
    stays within R = h Σ|c_j| of δ0: if no boundary of another mode lies that near
    (with a margin far above the round-off between the two ways of evaluating it),
    the extremum cannot be in another mode (most sign changes of δ̇ are oscillations
    well inside the contact). One exit and no calls: numba's reference-count pruning
    then removes the arrays' atomic incref/decref pairs (this runs every step).
    """
    r0 = y[6] - y[8] + y[9]  # δ̇ = ẏ_p − ẏ_g + v̇ at the step's start and end
    r1 = y_new[6] - y_new[8] + y_new[9]
    possible = r0 * r1 < 0.0
    if possible:
        reach = 0.0
        for j in range(4):
            c = 0.0
            for s in range(7):
                c += (k_stages[s, 1] - k_stages[s, 3] + k_stages[s, 4]) * DP_P[s, j]
            reach += abs(c)
        d0 = y[1] - y[3] + y[4]
        reach = h * reach * (1.0 + 1e-9) + 1e-12 * abs(d0)
        if mode == MODE_DRIVE:
            possible = not d0 - reach > b
        elif mode == MODE_BACK:
            possible = not d0 + reach < -b
        else:
            possible = not (d0 - reach > -b and d0 + reach < b)
    y.shape, y_new.shape, k_stages.shape  # used past the branch: released at the one exit
    return possible


@njit(cache=True, error_model="numpy")
def in_step_dip(y, y_new, h, k_stages, p, b, mode, yout):
    """(θ, mode) of a backlash boundary crossed and re-crossed inside one accepted step.

    Both step ends may lie in the same contact mode while δ dips past ±b and back in
    between (near grazing). Then δ̇ changes sign in the step; where that dip is
    possible (:func:`dip_possible`) the extremum is located on the dense output by
    bisection, and if δ there lies in another mode, the step must end before it:
    returns θ of the extremum and that mode (else (1, mode)).
    """
    if not dip_possible(y, y_new, h, k_stages, b, mode):
        return 1.0, mode
    r0 = y[6] - y[8] + y[9]
    lo, hi = 0.0, 1.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        dense_eval(y, h, k_stages, mid, yout)
        if (yout[6] - yout[8] + yout[9]) * r0 > 0.0:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-13:
            break
    theta = 0.5 * (lo + hi)
    dense_eval(y, h, k_stages, theta, yout)
    mode_ext = mode_of(yout[1] - yout[3] + yout[4], b)
    return (theta, mode_ext) if mode_ext != mode else (1.0, mode)


@njit(cache=True, error_model="numpy")
def in_step_dip_pp(y, y_new, h, k_stages, t, p, curve, nper, mode, yout):
    """The per-pair :func:`in_step_dip`: (θ, mode) of a pair's contact boundary crossed and re-crossed in a step.

    A pair's boundary is h = δ − σ (b + g(s(t))) (σ = +1 drive, −1 back side); a dip needs its rate
    δ̇ − σ ġ to change sign between the step's ends, and the boundary within reach of δ's quartic
    (h Σ|c_j|, as :func:`dip_possible`) plus g's change over the step. Then the rate's zero is found
    by bisection on the dense output; if the contact there differs, returns θ of the earliest such
    extremum and the mode there (else (1, mode)).
    """
    t_mesh = p[P_TMESH]
    sdot = p[P_PB] * p[P_WE] * pk.INV_TWO_PI
    b = p[P_B]
    r_0 = y[6] - y[8] + y[9]
    r_1 = y_new[6] - y_new[8] + y_new[9]
    d0 = y[1] - y[3] + y[4]
    iv = pk.PP_IV + pk.IV_W * (mode >> pk.IV_SHIFT)
    best_th, best_mode = 1.0, mode
    reach = -1.0
    for q in range(2):
        ok0, g0, dg0 = pk.slot_g(p, curve, iv, q, t, nper)
        if not ok0:
            continue
        _, g1, dg1 = pk.slot_g(p, curve, iv, q, t + h, nper)
        bits = (mode >> (2 * q)) & 3
        for side in (1.0, -1.0):
            if (bits == pk.BITS_DRIVE and side < 0.0) or (bits == pk.BITS_BACK and side > 0.0):
                continue
            ra = r_0 - side * dg0 * sdot
            rb = r_1 - side * dg1 * sdot
            if not ra * rb < 0.0:
                continue
            if reach < 0.0:
                reach = 0.0
                for j in range(4):
                    c = 0.0
                    for s in range(7):
                        c += (k_stages[s, 1] - k_stages[s, 3] + k_stages[s, 4]) * DP_P[s, j]
                    reach += abs(c)
                reach = h * reach * (1.0 + 1e-9) + 1e-12 * abs(d0)
            gr = abs(g1 - g0) + abs(dg1 - dg0) * sdot * h + 1e-12 * (abs(g0) + b)
            hv = d0 - side * (b + g0)
            if bits != pk.BITS_APART:
                possible = hv * side - reach - gr <= 0.0  # in contact: the margin could close
            else:
                possible = hv * side + reach + gr >= 0.0  # apart: the boundary could be reached
            if not possible:
                continue
            lo, hi = 0.0, 1.0
            for _ in range(60):
                mid = 0.5 * (lo + hi)
                dense_eval(y, h, k_stages, mid, yout)
                _, _, dgm = pk.slot_g(p, curve, iv, q, t + mid * h, nper)
                if (yout[6] - yout[8] + yout[9] - side * dgm * sdot) * ra > 0.0:
                    lo = mid
                else:
                    hi = mid
                if hi - lo < 1e-13:
                    break
            theta = 0.5 * (lo + hi)
            if theta < best_th:
                dense_eval(y, h, k_stages, theta, yout)
                m = pk.contact_mode(p, curve, t + theta * h, yout, nper, mode)
                if m != mode:
                    best_th, best_mode = theta, m
    return best_th, best_mode


@njit(cache=True, error_model="numpy")
def breakpoint_phases(p, pp):
    """Sorted mesh phases in [0, 1) where the discrete state changes.

    0: a new pair enters at s_start; ε − 1: the older pair leaves at s_end;
    the phase at which a pair passes the pitch point (friction reverses). The
    per-pair model adds the phases at which a pair passes a kink of its separation
    or the end of its reach, sorted when packed (:func:`.per_pair.breakpoint_phases`).
    """
    if pp is not None:
        return pp[PP_BP:PP_BP + int(pp[PP_NBP] + 0.5)].copy()
    eps_minus_1 = (p[P_SEND] - p[P_SSTART]) / p[P_PB] - 1.0
    pitch = (p[P_SPITCH] - p[P_SSTART]) / p[P_PB]
    pitch = pitch - np.floor(pitch)
    # three values: sorted by hand (np.sort would compile numba's quicksort, seconds of JIT)
    a, b, c = 0.0, eps_minus_1, pitch
    if a > b:
        a, b = b, a
    if b > c:
        b, c = c, b
    if a > b:
        a, b = b, a
    raw = (a, b, c)
    out = np.empty(3)
    n = 0
    for v in raw:
        if v >= 0.0 and v < 1.0 and (n == 0 or v - out[n - 1] > 1e-12):
            out[n] = v
            n += 1
    return out[:n]


@njit(cache=True, error_model="numpy")
def mesh_outputs(p, curve, pp, fr, t_out, phase_out, states, modes, derived):
    """Mesh quantities at the output samples (one row each, N_WORK columns as mesh_state).

    ``states`` are physical (u, u̇) rows, as :func:`from_kernel_state` leaves them.

    ``phase_out`` is the exact mesh phase of each sample in [0, 1); the
    discrete state is taken right-continuous (a pair that enters at a sample
    is in contact at it). ``modes``: the driver's ``mode_out`` (the per-pair
    model's: each pair's contact bits).
    """
    work = np.empty(N_WORK)
    y_kernel = np.empty(N_STATE)
    for k in range(t_out.shape[0]):
        ph = phase_out[k]
        in1, lam0, lam1 = branch_at(p, ph)
        to_kernel_state(p, t_out[k], states[k], y_kernel)
        mode = np.int64(modes[k])
        if pp is not None:  # the samples carry each pair's contact bits; the interval follows from the phase
            mode = pk.sample_mode(pp, curve, mode, ph, t_out[k], y_kernel)
        mesh_state(t_out[k], y_kernel, p, curve, pp, fr, ph, in1, lam0, lam1, mode, work)
        for j in range(N_WORK):
            derived[k, j] = work[j]


@njit(cache=True, error_model="numpy")
def to_kernel_state(p, t, y_u, out):
    """(…, u, …, u̇) → (…, v, …, v̇) at time t."""
    arg = p[P_WE] * t + p[P_PHE]
    for i in range(N_STATE):
        out[i] = y_u[i]
    out[4] = y_u[4] - p[P_EA] * np.sin(arg)
    out[9] = y_u[9] - p[P_EA] * p[P_WE] * np.cos(arg)


@njit(cache=True, error_model="numpy")
def from_kernel_state(p, t_out, states):
    """In place, rows of kernel states at times t_out → physical (u, u̇)."""
    for k in range(t_out.shape[0]):
        arg = p[P_WE] * t_out[k] + p[P_PHE]
        states[k, 4] += p[P_EA] * np.sin(arg)
        states[k, 9] += p[P_EA] * p[P_WE] * np.cos(arg)
