"""Numba kernel: the gear model's state together with its variational equations.

The augmented state Y = (y, Φ, s) has 120 entries: the 10 kernel states y of
:mod:`.kernel` (v = u − e(t)), the 10×10 state-transition matrix Φ = ∂y(t)/∂y(0)
(row-major, Φ_ij at 10 + 10 i + j), and one parameter-sensitivity column
s = ∂y(τ)/∂λ at fixed non-dimensional time τ = t/T_m. They are integrated by the
same Dormand–Prince 5(4) pair by the same driver (:func:`.driver.drive`, through
:func:`.driver.integrate_orbit`), with the same breakpoints and located backlash
events as the plain integration, so the orbit shooting finds is the orbit the
brute-force integration computes. This module holds what the augmented state
adds: its right-hand side, its step and error norm, the saltation and the step records.

**Variational equations** (Seydel, *Practical Bifurcation and Stability
Analysis*, 3rd ed. 2010, §7.1): Φ̇ = J(t, y) Φ, Φ(0) = I. Within one discrete
state the right-hand side is linear in y except for the Coulomb clip
N_j = max(mode·W_j, 0), so J = J₀ + b(t) gᵀ: J₀ the supports and kinematics, g
= ∂W/∂y = k_mesh ∂δ/∂y + c_m ∂δ̇/∂y (zero while apart) and b the coefficient
of W in each acceleration (−1/m_p, +1/m_g, the friction force and moments of
the clip's active side, −r_bp²/I_p − r_bg²/I_g). The clip is continuous in y, so
where N_j reaches zero the vector field has a kink, not a jump: the flow stays
C¹ there and needs no correction.

**Time-triggered switches** (tooth entry at s_start, exit at s_end, friction
reversal at the pitch point — λ_j = sgn(s_P − s_j) with s_j(t) prescribed, so
in this model the reversal is a function of time only, :func:`.kernel.branch_at`)
are breakpoints at known t. The switching surface t − t_s = 0 has no component
along y, so in the saltation matrix below nᵀ = 0 for the state part: Φ is
continuous across them and the monodromy is the plain product of the segment
transition matrices (Leine & Nijmeijer, *Dynamics and Bifurcations of
Non-smooth Mechanical Systems*, 2004, §3.5).

**State-dependent switches** (backlash, Eq. 7): at δ = ±b the elastic force
k f(δ) is continuous but the mesh damping c_m δ̇ (acting only in contact) and
the friction it carries jump, so the vector field jumps from f⁻ to f⁺ on the
surface h(y) = δ ∓ b = y_p − y_g + v ∓ b = 0 (independent of t in kernel
coordinates). At the located event Φ and s are multiplied by the saltation
matrix (Leine & Nijmeijer 2004, Eq. 3.79; di Bernardo et al., *Piecewise-smooth
Dynamical Systems*, 2008, §2.5):

    S = I + (f⁺ − f⁻) nᵀ / (nᵀ f⁻),  n = ∂h/∂y,  nᵀ f⁻ = δ̇.

Here f⁺ − f⁻ is itself proportional to δ̇ (the jump is c_m δ̇ times the
coefficients b), so S stays bounded as δ̇ → 0: at grazing (di Bernardo et al.
2008, ch. 7) the discontinuity-induced bifurcation shows as a change in the
number of events per period, not as a blow-up of S.

**Parameter column.** For a parameter λ that enters the right-hand side as
∂f/∂λ = a f + β e(t) ê₉ + c ê₉ in τ-time-consistent form (see
:func:`.driver.integrate_orbit`), ds/dt = J s + a f + β e ê₉ + c ê₉. For the mesh period
(τ = t/T fixed: the breakpoints do not move) a = 1/T, β = −2ω_e²/T, c = 0; for
the pinion torque (with the gear torque at the fixed ratio) a = β = 0, c =
A_T/T_p.

**Per-pair mesh model** (:mod:`.pair_kernel`): a pair's contact boundary
h = δ − σ (b + g(s(t))) moves with the pair's separation, so it depends on t
too; the saltation's denominator is then dh/dt = nᵀ f⁻ + ∂h/∂t = δ̇ − σ ġ
(Leine & Nijmeijer 2004, §3.5, for a time-dependent switching surface), and
f⁺ − f⁻ is still proportional to it (the damping of the pair that enters or
leaves acts on its own compression rate ḟ = δ̇ − σ ġ). Since every pair's
damping is c_j = c_m k_j / k_path, J = J₀ + b gᵀ keeps its form
(:func:`.pair_kernel.w_coefficients`). The mesh-frequency column is not
available in closed form there (ġ ∝ 1/T_m at fixed τ): the continuation
differentiates the flow instead.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from . import pair_kernel as pk
from .kernel import (
    DP_E, MODE_APART, N_WORK, W_DFDN0, W_DFDN1, W_DFDT0, W_DFDT1, dense_eval, lubricated_active, mesh_state, rhs,
    stiffness_at,
)
from .params import (
    P_ATOL_V, P_ATOL_X, P_CM, P_CT, P_INV_MG, P_INV_MP, P_KB, P_CB, P_LOA, P_MU, P_PB, P_PHI0, P_RBG_IG,
    P_RBP_IP, P_RTOL, P_SSTART, P_TMESH, ZONE_DOUBLE, ZONE_LEAVING, ZONE_SINGLE, IV_OFF_B, IV_W, PP_IV,
)

N = 10  # kernel states
N_AUG = 120  # state + Φ (100) + parameter column (10)
I_PHI = 10
I_SENS = 110

# counters written by driver.integrate_orbit
C_ACCEPTED, C_REJECTED, C_RHS, C_EVENTS, C_T, C_MIN_EVENT_SPEED, C_N_REC, C_DIPS = 0, 1, 2, 3, 4, 5, 6, 7
N_COUNTERS = 8
STATUS_RECORD_FULL = 5  # the dense-output record overflowed (orbit metrics incomplete)


@njit(cache=True, error_model="numpy", inline="always")
def _w_coefficients(t, y, p, curve, pp, fr, nper, in1, lam0, lam1, mode, work, bvec, gvec):
    """b (coefficient of W in ÿ₅…ÿ₉) and g = ∂W/∂y at (t, y); mesh_state already in ``work``.

    Returns nothing; bvec[5:10] and gvec[0:10] are filled.
    """
    if pp is not None:
        pk.w_coefficients_inline(t, pp, nper, mode, work, bvec, gvec)
        if fr is not None:
            _pair_lubricated_coefficients(t, pp, nper, mode, work, bvec)
        return
    for i in range(N):
        gvec[i] = 0.0
        bvec[i] = 0.0
    if mode == MODE_APART:
        return
    km = work[7]
    cm = p[P_CM]
    gvec[1] = km
    gvec[3] = -km
    gvec[4] = km
    gvec[6] = cm
    gvec[8] = -cm
    gvec[9] = cm
    phase = p[P_PHI0] + t / p[P_TMESH] - nper
    s0 = p[P_SSTART] + phase * p[P_PB]
    s1 = s0 + p[P_PB]
    k0 = stiffness_at(curve, p, ZONE_DOUBLE if in1 > 0.0 else ZONE_SINGLE, s0)
    k1 = stiffness_at(curve, p, ZONE_LEAVING, s1) * in1
    loa = p[P_LOA]
    if fr is None:
        # ∂(μ N_j)/∂W on the active side of the clip N_j = max(mode·W_j, 0), W_j = W k_j/k_m
        a0 = p[P_MU] * mode * (k0 / km) if mode * work[4] > 0.0 else 0.0
        a1 = p[P_MU] * mode * (k1 / km) if mode * work[5] > 0.0 else 0.0
        fc = lam0 * a0 + lam1 * a1
        mc = (lam0 * a0 * (p[P_RBP_IP] * s0 + p[P_RBG_IG] * (loa - s0))
              + lam1 * a1 * (p[P_RBP_IP] * s1 + p[P_RBG_IG] * (loa - s1)))
    else:
        # lubricated: F_j = −μ_s(N_j/b) N_j depends on the state through N_j alone (nominal kinematics),
        # ∂F_j/∂W = (∂F_j/∂N_j)(∂N_j/∂W), ∂F_j/∂N_j = −(μ_s + w ∂μ_s/∂w) from mesh_state
        a0 = work[W_DFDN0] * mode * (k0 / km) if mode * work[4] > 0.0 else 0.0
        a1 = work[W_DFDN1] * mode * (k1 / km) if mode * work[5] > 0.0 else 0.0
        fc = a0 + a1
        mc = (a0 * (p[P_RBP_IP] * s0 + p[P_RBG_IG] * (loa - s0))
              + a1 * (p[P_RBP_IP] * s1 + p[P_RBG_IG] * (loa - s1)))
    bvec[5] = fc * p[P_INV_MP]
    bvec[6] = -p[P_INV_MP]
    bvec[7] = -fc * p[P_INV_MG]
    bvec[8] = p[P_INV_MG]
    bvec[9] = -p[P_CT] + mc


@njit(cache=True, error_model="numpy")
def _pair_lubricated_coefficients(t, pp, nper, mode, work, bvec):
    """The per-pair model's friction entries of b with a lubricated μ, in place of the constant μ's.

    As :func:`.pair_kernel.w_coefficients` with ∂F_j/∂N_j = −(μ_s + w ∂μ_s/∂w) (``work``'s W_DFDN*, from
    :func:`.kernel.per_pair_friction`) in place of μ λ_j: on the active side of its clip slot j adds
    ∂F_j/∂N_j σ_j k_j/k_c of g. A call, compiled only for a lubricated model.
    """
    iv = PP_IV + IV_W * (mode >> pk.IV_SHIFT)
    k_c = work[7]
    on = 1.0 if k_c > 0.0 else 0.0
    inv_kc = on / (k_c + (1.0 - on))
    s_a = pp[P_SSTART] + (pp[P_PHI0] + t / pp[P_TMESH] - nper) * pp[P_PB]
    s_b = s_a + pp[iv + IV_OFF_B] * pp[P_PB]
    loa = pp[P_LOA]
    sg_a, sg_b = pk._side(mode & 3), pk._side((mode >> 2) & 3)
    a_a = work[W_DFDN0] * sg_a * work[pk.W_K_A] * inv_kc if sg_a * work[4] > 0.0 else 0.0
    a_b = work[W_DFDN1] * sg_b * work[pk.W_K_B] * inv_kc if sg_b * work[5] > 0.0 else 0.0
    fc = a_a + a_b
    mc = (a_a * (pp[P_RBP_IP] * s_a + pp[P_RBG_IG] * (loa - s_a))
          + a_b * (pp[P_RBP_IP] * s_b + pp[P_RBG_IG] * (loa - s_b)))
    bvec[5] = on * fc * pp[P_INV_MP]
    bvec[7] = -on * fc * pp[P_INV_MG]
    bvec[9] = on * (-pp[P_CT] + mc)


@njit(cache=True, error_model="numpy")
def _pair_lubricated_flags(t, y, pp, curve, fr, nper, mode, work):
    """:func:`clip_flags` of the per-pair model with a lubricated μ: bit q while slot q's friction is on the
    active side of its kinks (:func:`.kernel.lubricated_active` at the slot's N_q and s_q)."""
    pk.clip_flags(t, y, pp, curve, nper, mode, work)  # fills work (W of each slot)
    s_a = pp[P_SSTART] + (pp[P_PHI0] + t / pp[P_TMESH] - nper) * pp[P_PB]
    s_b = s_a + work[pk.W_OFF_B] * pp[P_PB]
    n_a = max(pk._side(mode & 3) * work[4], 0.0)
    n_b = max(pk._side((mode >> 2) & 3) * work[5], 0.0)
    return (1 if lubricated_active(fr, n_a, s_a) else 0) + (2 if lubricated_active(fr, n_b, s_b) else 0)


@njit(cache=True, error_model="numpy")
def clip_flags(t, y, p, curve, pp, fr, nper, in1, lam0, lam1, mode, work):
    """Bit j set while pair j's Coulomb clip is active (mode·W_j > 0): the friction kink."""
    if pp is not None:
        if fr is not None:
            return _pair_lubricated_flags(t, y, pp, curve, fr, nper, mode, work)
        return pk.clip_flags(t, y, pp, curve, nper, mode, work)
    phase = p[P_PHI0] + t / p[P_TMESH] - nper
    mesh_state(t, y, p, curve, pp, fr, phase, in1, lam0, lam1, mode, work)
    if fr is not None:  # a lubricated model's kinks (lubricated_active): N_j = 0, Benedict–Kelley's log clip
        s0 = p[P_SSTART] + phase * p[P_PB]
        return ((1 if lubricated_active(fr, max(mode * work[4], 0.0), s0) else 0)
                + (2 if lubricated_active(fr, max(mode * work[5], 0.0), s0 + p[P_PB]) else 0))
    return (1 if mode * work[4] > 0.0 else 0) + (2 if mode * work[5] > 0.0 else 0)


@njit(cache=True, error_model="numpy")
def _state_rhs(t, Y, p, curve, pp, fr, nper, in1, lam0, lam1, mode, work, out):
    """:func:`.kernel.rhs` of the state into out[0] at an event. A call, not an inlined copy:
    every inlined copy of the right-hand side costs seconds of JIT (the helpers below
    are called for the same reason; they run at events and kinks only)."""
    rhs(t, Y, p, curve, pp, fr, nper, in1, lam0, lam1, mode, work, out, 0)


@njit(cache=True, error_model="numpy")
def rhs_aug(t, Y, p, curve, pp, fr, nper, in1, lam0, lam1, mode, n_aug, sens, work, bvec, gvec, dY, row):
    """dY/dt of the augmented state into dY[row, :n_aug] (n_aug = 10: state only)."""
    rhs(t, Y, p, curve, pp, fr, nper, in1, lam0, lam1, mode, work, dY, row)
    if n_aug == N:
        return
    _w_coefficients(t, Y, p, curve, pp, fr, nper, in1, lam0, lam1, mode, work, bvec, gvec)
    kb, cb = p[P_KB], p[P_CB]
    inv_m0 = p[P_INV_MP]
    inv_m1 = p[P_INV_MG]
    n_cols = N + 1 if n_aug == N_AUG else N
    for j in range(n_cols):
        base = I_PHI + j if j < N else I_SENS
        stride = N if j < N else 1
        # column j of Φ (or s): entries Y[base + stride·i]
        gphi = 0.0
        for k in range(N):
            gphi += gvec[k] * Y[base + stride * k]
        for i in range(5):
            dY[row, base + stride * i] = Y[base + stride * (5 + i)]
        for i in range(4):
            inv_m = inv_m0 if i < 2 else inv_m1
            dY[row, base + stride * (5 + i)] = (-cb * Y[base + stride * (5 + i)] - kb * Y[base + stride * i]) * inv_m \
                + bvec[5 + i] * gphi
        dY[row, base + stride * 9] = bvec[9] * gphi
    if n_aug == N_AUG:
        for i in range(N):
            dY[row, I_SENS + i] += sens[0] * dY[row, i]
        dY[row, I_SENS + 9] += sens[1] * work[3] + sens[2]
        if fr is not None and mode != MODE_APART:
            # a lubricated μ follows V_s, V_e ∝ 1/T_m: ∂F_j/∂T_m = (T_m ∂F_j/∂T_m)/T_m at fixed τ and state, and
            # a = sens[0] is 1/T_m for the mesh period (−T_m for the mesh frequency, −T_m² ∂/∂T_m); 0 for torque
            q0, q1 = sens[0] * work[W_DFDT0], sens[0] * work[W_DFDT1]
            phase = p[P_PHI0] + t / p[P_TMESH] - nper
            s0 = p[P_SSTART] + phase * p[P_PB]
            if pp is None:
                s1 = s0 + p[P_PB]
            else:  # the per-pair model's slots A and B: slot B one base pitch ahead (pair 1) or behind (pair −1)
                s1 = s0 + work[pk.W_OFF_B] * p[P_PB]
            loa = p[P_LOA]
            dY[row, I_SENS + 5] += (q0 + q1) * inv_m0
            dY[row, I_SENS + 7] -= (q0 + q1) * inv_m1
            dY[row, I_SENS + 9] += (q0 * (p[P_RBP_IP] * s0 + p[P_RBG_IG] * (loa - s0))
                                    + q1 * (p[P_RBP_IP] * s1 + p[P_RBG_IG] * (loa - s1)))


@njit(cache=True, error_model="numpy", inline="always")
def phi_error(h, Y, Y_new, k_st, p):
    """Scaled RMS norm of a step's error estimate over Φ, per column.

    Φ_ij x_j is measured against rtol·(x_i + |Φ_ij| x_j), x = atol/rtol, so that a
    perturbation x_j e_j is integrated to the state's tolerance; the driver's
    step takes the max of this and the state's norm when asked to (``var_err``).
    """
    rtol = p[P_RTOL]
    ev2 = 0.0
    for i in range(N):
        xi = p[P_ATOL_X] if i < 5 else p[P_ATOL_V]
        for j in range(N):
            xj = p[P_ATOL_X] if j < 5 else p[P_ATOL_V]
            q = I_PHI + N * i + j
            e = 0.0
            for s in range(7):
                e += DP_E[s] * k_st[s, q]
            r = h * e * xj / (xi + rtol * max(abs(Y[q]), abs(Y_new[q])) * xj)
            ev2 += r * r
    return np.sqrt(ev2 / (N * N))


@njit(cache=True, error_model="numpy", inline="always")
def record_step(rec_t, rec_h, rec_y, rec_k, rec_disc, k, t, h, Y, k_st, nper, in1, lam0, lam1, mode):
    """Row k of the step records: start time, size, start state, the 7 stages (state part) and discrete state."""
    rec_t[k] = t
    rec_h[k] = h
    for i in range(N):
        rec_y[k, i] = Y[i]
        for s in range(7):
            rec_k[k, s, i] = k_st[s, i]
    rec_disc[k, 0] = nper
    rec_disc[k, 1] = in1
    rec_disc[k, 2] = lam0
    rec_disc[k, 3] = lam1
    rec_disc[k, 4] = mode


@njit(cache=True, error_model="numpy", inline="always")
def apply_saltation(t, Y, p, curve, pp, fr, nper, in1, lam0, lam1, mode, new_mode, n_aug, work, fa, fb):
    """Multiply Φ (and s) by the saltation matrix of a backlash event at (t, Y); returns δ̇ there.

    S = I + (f⁺ − f⁻) nᵀ/(nᵀ f⁻), n = ∂δ/∂y, nᵀ f⁻ = δ̇ (module docstring); per-pair the
    surface's dh/dt = δ̇ − σ ġ (:func:`.pair_kernel.switch_speed`), which is returned then.
    """
    _state_rhs(t, Y, p, curve, pp, fr, nper, in1, lam0, lam1, mode, work, fa)
    _state_rhs(t, Y, p, curve, pp, fr, nper, in1, lam0, lam1, new_mode, work, fb)
    speed = fa[0, 1] - fa[0, 3] + fa[0, 4]
    if pp is not None:
        speed = pk.switch_speed(pp, curve, t, Y, nper, mode, new_mode)
    n_cols = N + 1 if n_aug == N_AUG else N
    for j in range(n_cols):
        base = I_PHI + j if j < N else I_SENS
        stride = N if j < N else 1
        nphi = Y[base + stride * 1] - Y[base + stride * 3] + Y[base + stride * 4]
        if speed != 0.0:
            c = nphi / speed
            for i in range(N):
                Y[base + stride * i] += (fb[0, i] - fa[0, i]) * c
    return speed


@njit(cache=True, error_model="numpy")
def sample_records(p, curve, pp, fr, rec_t, rec_h, rec_y, rec_k, rec_disc, n_rec, thetas, out_t, out_y, out_w):
    """Dense output at fractions ``thetas`` of every recorded step.

    out_t[k, m], out_y[k, m, :] the state, out_w[k, m, :] the mesh quantities of
    :func:`.kernel.mesh_state` (δ, δ̇, f(δ), e, W0, W1, …) at step k, fraction m.
    """
    work = np.empty(N_WORK)
    yo = np.empty(N)
    for k in range(n_rec):
        nper, in1, lam0, lam1 = rec_disc[k, 0], rec_disc[k, 1], rec_disc[k, 2], rec_disc[k, 3]
        mode = int(rec_disc[k, 4])
        for m in range(thetas.shape[0]):
            th = thetas[m]
            dense_eval(rec_y[k], rec_h[k], rec_k[k], th, yo)
            tt = rec_t[k] + th * rec_h[k]
            phase = p[P_PHI0] + tt / p[P_TMESH] - nper
            mesh_state(tt, yo, p, curve, pp, fr, phase, in1, lam0, lam1, mode, work)
            out_t[k, m] = tt
            for i in range(N):
                out_y[k, m, i] = yo[i]
            for i in range(N_WORK):
                out_w[k, m, i] = work[i]


@njit(cache=True, error_model="numpy")
def refine_extremum(p, rec_y, rec_h, rec_k, k, lo, hi, comb):
    """θ in [lo, hi] of step k where Σ comb_i ẏ_i (a state combination's rate) crosses zero.

    Bisection on the continuous extension of the velocity components; returns
    (θ, value of Σ comb_i y_i there).
    """
    yo = np.empty(N)
    dense_eval(rec_y[k], rec_h[k], rec_k[k], lo, yo)
    r_lo = 0.0
    for i in range(5):
        r_lo += comb[i] * yo[5 + i]
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        dense_eval(rec_y[k], rec_h[k], rec_k[k], mid, yo)
        r = 0.0
        for i in range(5):
            r += comb[i] * yo[5 + i]
        if (r > 0.0) == (r_lo > 0.0):
            lo = mid
            r_lo = r
        else:
            hi = mid
        if hi - lo < 1e-14:
            break
    th = 0.5 * (lo + hi)
    dense_eval(rec_y[k], rec_h[k], rec_k[k], th, yo)
    val = 0.0
    for i in range(5):
        val += comb[i] * yo[i]
    return th, val

