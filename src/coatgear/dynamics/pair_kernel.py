"""Numba kernel of the per-pair mesh force (``mesh_model: per_pair``, docs/model.md §7).

Each tooth pair j in reach carries its own stiffness k_j(s_j) (the table's, as in the paper model),
its own no-load separation g_j = g(s_j) (:mod:`.per_pair`), its own contact state and friction:

    f_j = δ − σ_j (b + g_j),  W_j = k_j f_j + c_j ḟ_j,  c_j = c_m k_j / k_path,  ḟ_j = δ̇ − σ_j ġ_j,

σ_j = +1 in drive contact (δ ≥ b + g_j), −1 on the back flanks (δ ≤ −(b + g_j)), no force apart;
δ = y_p − y_g + v as in the paper model (v = u − e(t); e ≡ 0 unless the sine STE is asked for),
k_path the stiffness of the pairs on the theoretical path (the paper's k_mesh), so that with g ≡ 0
every term is the paper's: W = k_mesh f(δ) + c_m δ̇ (Eqs. 5, 7). Friction acts on each pair's
compressive normal force N_j = max(σ_j W_j, 0).

At most two pairs are in reach at once: slot A holds pair 0 (entered at s_start this period),
slot B pair 1, or pair −1 (touching early on the gear's tip edge), or nothing. The discrete state
is one integer ``mode``: bits 0–1 slot A's contact (0 apart, 1 drive, 2 back), bits 2–3 slot B's,
and from bit 4 the index of the interval between breakpoints (:func:`.per_pair.interval_table`),
which fixes each slot's pair, stiffness zone, separation zone and λ. Contact changes are located
events (:func:`contact_mode`); the interval changes at breakpoints (:func:`enter_interval`).
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numba.extending import overload

from .params import (
    IV_GZONE_A, IV_GZONE_B, IV_KZONE_A, IV_KZONE_B, IV_LAM_A, IV_LAM_B, IV_OFF_B, IV_ONPATH_B, IV_SRC_A, IV_SRC_B,
    IV_W, P_B, P_CM, P_CT, P_EA, P_INV_DS, P_INV_MG, P_INV_MP, P_LOA, P_MU, P_PB, P_PHE, P_PHI0, P_RBG_IG, P_RBP_IP,
    P_SSTART, P_TMESH, P_WE, PP_BP, PP_IV, PP_KZ, PP_NBP, PP_SEP, SRC_A, SRC_B, SRC_NEW, ZONE_SEP0,
)

BITS_APART, BITS_DRIVE, BITS_BACK = 0, 1, 2
CONTACT_MASK = 15
IV_SHIFT = 4
# work slots mesh_state fills beyond the paper's 11: the separation and stiffness of slots A and B, k_path,
# slot B's pair (offset +1, −1, or 0: none) and the contact bits
W_G_A, W_G_B, W_K_A, W_K_B, W_K_PATH, W_OFF_B, W_BITS = 11, 12, 13, 14, 15, 16, 17


INV_TWO_PI = 1.0 / (2.0 * np.pi)


@njit(cache=True, error_model="numpy", inline="always")
def _sdot(p):
    """ṡ = p_b/T_m, the speed of every contact point along the LOA, as p_b ω_e/2π (no division)."""
    return p[P_PB] * p[P_WE] * INV_TWO_PI


@njit(cache=True, error_model="numpy", inline="always")
def _iv(mode):
    """First p slot of the interval in ``mode``."""
    return PP_IV + IV_W * (mode >> IV_SHIFT)


@njit(cache=True, error_model="numpy", inline="always")
def _k(curve, p, kzone, s_m):
    """A pair's stiffness and dk/ds: the table's zones (as kernel.stiffness_slope_at), or a constant zone (one
    cell [k, 0, 0, 0]). No branch around the arrays (here and in the hot functions below): numba's
    reference-count pruning then drops their atomic incref/decref pairs (kernel module docstring)."""
    x = (s_m - p[PP_KZ + 2 * kzone]) * p[P_INV_DS]
    n_cells = int(p[PP_KZ + 2 * kzone + 1] + 0.5)
    i = int(np.floor(x))
    if i < 0:
        i = 0
    elif i > n_cells - 1:
        i = n_cells - 1
    f = x - i
    c0, c1, c2, c3 = curve[kzone, i, 0], curve[kzone, i, 1], curve[kzone, i, 2], curve[kzone, i, 3]
    return c0 + f * (c1 + f * (c2 + f * c3)), (c1 + f * (2.0 * c2 + 3.0 * f * c3)) * p[P_INV_DS]


@njit(cache=True, error_model="numpy", inline="always")
def _g(curve, p, gzone, s_m):
    """The separation g(s), dg/ds and d²g/ds² from its zone's cubic cell."""
    base = PP_SEP + 3 * gzone
    inv = p[base + 1]
    x = (s_m - p[base]) * inv
    n_cells = int(p[base + 2] + 0.5)
    i = int(np.floor(x))
    if i < 0:
        i = 0
    elif i > n_cells - 1:
        i = n_cells - 1
    f = x - i
    z = ZONE_SEP0 + gzone
    c0, c1, c2, c3 = curve[z, i, 0], curve[z, i, 1], curve[z, i, 2], curve[z, i, 3]
    return (c0 + f * (c1 + f * (c2 + f * c3)), (c1 + f * (2.0 * c2 + 3.0 * f * c3)) * inv,
            (2.0 * c2 + 6.0 * f * c3) * inv * inv)


@njit(cache=True, error_model="numpy", inline="always")
def _bits(delta, b, g):
    """Contact state of one pair: the dead zone of Eq. (7) widened by the pair's separation."""
    if delta >= b + g:
        return BITS_DRIVE
    if delta <= -(b + g):
        return BITS_BACK
    return BITS_APART


@njit(cache=True, error_model="numpy", inline="always")
def summary_mode(mode):
    """1 if a pair is in drive contact, −1 if one is on the back flanks, 0 with all apart (the paper's modes)."""
    bits = mode & CONTACT_MASK
    if bits & 5:
        return 1
    if bits & 10:
        return -1
    return 0


@njit(cache=True, error_model="numpy", inline="always")
def _side(bits):
    """σ of a pair's contact bits: 1 drive, −1 back side, 0 apart."""
    return 1.0 if bits == BITS_DRIVE else (-1.0 if bits == BITS_BACK else 0.0)


@njit(cache=True, error_model="numpy", inline="always")
def _pairs(p, curve, iv, s_a):
    """Both slots at pair 0's position s_a: (s_b, k_a, k_b, g_a, g'_a, g_b, g'_b), slot B evaluated always.

    An empty slot B has valid zones in the interval table and k_b = 0 here; its contact bits stay 0.
    """
    off_b = p[iv + IV_OFF_B]
    s_b = s_a + off_b * p[P_PB]
    k_a, _ = _k(curve, p, int(p[iv + IV_KZONE_A]), s_a)
    k_b, _ = _k(curve, p, int(p[iv + IV_KZONE_B]), s_b)
    g_a, dg_a, _ = _g(curve, p, int(p[iv + IV_GZONE_A]), s_a)
    g_b, dg_b, _ = _g(curve, p, int(p[iv + IV_GZONE_B]), s_b)
    return s_b, k_a, (k_b if off_b != 0.0 else 0.0), g_a, dg_a, g_b, dg_b


@njit(cache=True, error_model="numpy")
def mesh_state(t, y, p, curve, phase, mode, out):
    """The per-pair mesh quantities at time t into out[0:18] (layout of kernel.mesh_state, then W_G_A …).

    out[4], out[5]: W of slot A (pair 0) and slot B; out[7]: the stiffness of the pairs in contact;
    out[2]: f(δ) = δ ∓ b of the contact side (0 with all pairs apart), as the paper reports it.
    The friction is the constant μ's; with a lubricated model :func:`.kernel.per_pair_friction` replaces it.
    """
    iv = _iv(mode)
    # e_a = 0 without the sine STE; a branch around the call would keep the arrays' reference counting
    ea = p[P_EA]
    e = 0.0
    if ea != 0.0:
        e = ea * np.sin(p[P_WE] * t + p[P_PHE])
    delta = y[1] - y[3] + y[4]
    delta_dot = y[6] - y[8] + y[9]
    b = p[P_B]
    sdot = _sdot(p)
    s_a = p[P_SSTART] + phase * p[P_PB]
    s_b, k_a, k_b, g_a, dg_a, g_b, dg_b = _pairs(p, curve, iv, s_a)
    k_path = k_a + k_b * p[iv + IV_ONPATH_B]
    c_per_k = p[P_CM] / k_path
    sg_a = _side(mode & 3)
    sg_b = _side((mode >> 2) & 3)
    w_a = abs(sg_a) * (k_a * (delta - sg_a * (b + g_a)) + c_per_k * k_a * (delta_dot - sg_a * dg_a * sdot))
    w_b = abs(sg_b) * (k_b * (delta - sg_b * (b + g_b)) + c_per_k * k_b * (delta_dot - sg_b * dg_b * sdot))
    mu_n_a = p[P_MU] * max(sg_a * w_a, 0.0)
    mu_n_b = p[P_MU] * max(sg_b * w_b, 0.0)
    lam_a, lam_b = p[iv + IV_LAM_A], p[iv + IV_LAM_B]
    loa = p[P_LOA]
    moment_p = lam_a * mu_n_a * s_a + lam_b * mu_n_b * s_b
    moment_g = -(lam_a * mu_n_a * (loa - s_a) + lam_b * mu_n_b * (loa - s_b))
    sm = summary_mode(mode)
    off_b = p[iv + IV_OFF_B]
    out[0] = delta
    out[1] = delta_dot
    out[2] = delta - b if sm == 1 else (delta + b if sm == -1 else 0.0)
    out[3] = e
    out[4] = w_a
    out[5] = w_b
    out[6] = lam_a * mu_n_a + lam_b * mu_n_b
    out[7] = abs(sg_a) * k_a + abs(sg_b) * k_b
    out[8] = p[P_RBP_IP] * moment_p - p[P_RBG_IG] * moment_g
    out[9] = moment_p
    out[10] = moment_g
    out[W_G_A] = g_a
    out[W_G_B] = g_b if off_b != 0.0 else np.nan
    out[W_K_A] = k_a
    out[W_K_B] = k_b
    out[W_K_PATH] = k_path
    out[W_OFF_B] = off_b
    out[W_BITS] = mode & CONTACT_MASK




def mesh_state_inline(t, y, p, curve, phase, mode, out):
    """:func:`mesh_state`, inlined where numba types a call of it (the right-hand side of every step).

    An overload, so that the inlining happens after typing: an ``inline="always"`` function is inlined
    before numba prunes the branch it sits in, so the paper model's kernels (which prune the per-pair
    branch) would spend the time of inlining it into every copy of their right-hand side (measured:
    twice their compile time). As a call instead, the per-pair kernel ran 2.5x the paper's.
    """
    mesh_state(t, y, p, curve, phase, mode, out)


@overload(mesh_state_inline, inline="always", jit_options={"error_model": "numpy"})
def _mesh_state_inline(t, y, p, curve, phase, mode, out):
    return mesh_state.py_func

@njit(cache=True, error_model="numpy", inline="always")
def slot_g(p, curve, iv, q, t, nper):
    """(reachable, g, dg/ds) of slot q (0: A, 1: B) at time t."""
    phase = p[P_PHI0] + t / p[P_TMESH] - nper
    s = p[P_SSTART] + phase * p[P_PB]
    if q == 0:
        g, dg, _ = _g(curve, p, int(p[iv + IV_GZONE_A]), s)
        return True, g, dg
    off = p[iv + IV_OFF_B]
    if off == 0.0:
        return False, 0.0, 0.0
    g, dg, _ = _g(curve, p, int(p[iv + IV_GZONE_B]), s + off * p[P_PB])
    return True, g, dg


@njit(cache=True, error_model="numpy")
def contact_mode(p, curve, t, y, nper, mode):
    """``mode`` with each slot's contact state recomputed from δ at (t, y); the interval kept (one exit)."""
    iv = _iv(mode)
    delta = y[1] - y[3] + y[4]
    b = p[P_B]
    s_a = p[P_SSTART] + (p[P_PHI0] + t / p[P_TMESH] - nper) * p[P_PB]
    off_b = p[iv + IV_OFF_B]
    g_a, _, _ = _g(curve, p, int(p[iv + IV_GZONE_A]), s_a)
    g_b, _, _ = _g(curve, p, int(p[iv + IV_GZONE_B]), s_a + off_b * p[P_PB])
    bits = _bits(delta, b, g_a) | ((_bits(delta, b, g_b) << 2) if off_b != 0.0 else 0)
    y.shape, p.shape, curve.shape  # used past the branches: released at the one exit
    return ((mode >> IV_SHIFT) << IV_SHIFT) | bits


@njit(cache=True, error_model="numpy")
def enter_interval(p, curve, mode, ib, t, y, nper, fresh):
    """The mode at the start of interval ``ib`` (t a breakpoint, nper its period index).

    A slot keeps the contact state of the slot that held its pair in the interval before (slot A's
    old pair 0 becomes slot B's pair 1 across phase 0); a pair new to a slot, and every slot when
    ``fresh`` (the start of an integration), takes its state from δ there.
    """
    iv = PP_IV + IV_W * ib
    old_a, old_b = mode & 3, (mode >> 2) & 3
    delta = y[1] - y[3] + y[4]
    b = p[P_B]
    out = ib << IV_SHIFT
    src = SRC_NEW if fresh else int(p[iv + IV_SRC_A])
    if src == SRC_A:
        bits_a = old_a
    elif src == SRC_B:
        bits_a = old_b
    else:
        _, g, _ = slot_g(p, curve, iv, 0, t, nper)
        bits_a = _bits(delta, b, g)
    bits_b = 0
    if p[iv + IV_OFF_B] != 0.0:
        src = SRC_NEW if fresh else int(p[iv + IV_SRC_B])
        if src == SRC_A:
            bits_b = old_a
        elif src == SRC_B:
            bits_b = old_b
        else:
            _, g, _ = slot_g(p, curve, iv, 1, t, nper)
            bits_b = _bits(delta, b, g)
    return out | bits_a | (bits_b << 2)


@njit(cache=True, error_model="numpy")
def step_end(p, curve, t, h, y, y_new, nper, mode):
    """After an accepted step [t, t + h]: (the mode at its end, whether a dip is possible in it).

    The mode: :func:`contact_mode` at (t + h, y_new). A dip — a pair's contact boundary crossed and
    re-crossed inside the step — is possible where some pair's boundary rate δ̇ − σ ġ changes sign
    between the step's ends (the cheap first test of :func:`.kernel.in_step_dip_pp`, which locates
    it). Every step: one call, one exit and no calls inside (numba's reference-count pruning then
    drops the arrays' atomic incref/decref pairs; inlined into the driver's loop they stayed, and
    the run took 2.6x the paper model's).
    """
    iv = _iv(mode)
    pb = p[P_PB]
    sdot = _sdot(p)
    b = p[P_B]
    r_0 = y[6] - y[8] + y[9]
    r_1 = y_new[6] - y_new[8] + y_new[9]
    s_a0 = p[P_SSTART] + (p[P_PHI0] + t / p[P_TMESH] - nper) * pb
    s_a1 = p[P_SSTART] + (p[P_PHI0] + (t + h) / p[P_TMESH] - nper) * pb
    off_b = p[iv + IV_OFF_B]
    gz_a, gz_b = int(p[iv + IV_GZONE_A]), int(p[iv + IV_GZONE_B])
    _, da0, _ = _g(curve, p, gz_a, s_a0)
    ga1, da1, _ = _g(curve, p, gz_a, s_a1)
    _, db0, _ = _g(curve, p, gz_b, s_a0 + off_b * pb)
    gb1, db1, _ = _g(curve, p, gz_b, s_a1 + off_b * pb)
    delta = y_new[1] - y_new[3] + y_new[4]
    bits = _bits(delta, b, ga1) | ((_bits(delta, b, gb1) << 2) if off_b != 0.0 else 0)
    bits_a, bits_b = mode & 3, (mode >> 2) & 3
    up_a = bits_a != BITS_BACK and (r_0 - da0 * sdot) * (r_1 - da1 * sdot) < 0.0
    down_a = bits_a != BITS_DRIVE and (r_0 + da0 * sdot) * (r_1 + da1 * sdot) < 0.0
    up_b = bits_b != BITS_BACK and (r_0 - db0 * sdot) * (r_1 - db1 * sdot) < 0.0
    down_b = bits_b != BITS_DRIVE and (r_0 + db0 * sdot) * (r_1 + db1 * sdot) < 0.0
    possible = up_a or down_a or (off_b != 0.0 and (up_b or down_b))
    y.shape, y_new.shape, p.shape, curve.shape  # used past the branches: released at the one exit
    return ((mode >> IV_SHIFT) << IV_SHIFT) | bits, possible


@njit(cache=True, error_model="numpy")
def interval_of_phase(p, phase):
    """The interval holding mesh phase ``phase`` in [0, 1), right-continuous (a breakpoint starts its interval)."""
    n = int(p[PP_NBP])
    for i in range(n):
        if p[PP_BP + i] > phase:
            return i
    return 0


@njit(cache=True, error_model="numpy")
def sample_mode(p, curve, bits, phase, t, y):
    """The mode of an output sample at mesh phase ``phase`` whose contact bits the driver recorded.

    Right-continuous like the paper's samples: a sample on a breakpoint (a step's end, recorded with
    the interval before) is taken in the interval the breakpoint starts, its pairs carried over as
    the driver does there (:func:`enter_interval`).
    """
    i = interval_of_phase(p, phase)
    n = int(p[PP_NBP])
    start = p[PP_BP + i - 1] if i > 0 else p[PP_BP + n - 1]
    if abs(phase - start) < 1e-9:
        prev = i - 1 if i > 0 else n - 1
        nper = t / p[P_TMESH] - phase
        return enter_interval(p, curve, bits | (prev << IV_SHIFT), i, t, y, nper, False)
    return bits | (i << IV_SHIFT)


@njit(cache=True, error_model="numpy")
def switch_speed(p, curve, t, y, nper, mode, new_mode):
    """dh/dt of the switching surface of an event from ``mode`` to ``new_mode`` at (t, y).

    h = δ − σ (b + g_j(s_j(t))) for the first slot whose contact changed (σ = +1 for the drive
    boundary, −1 for the back one), so dh/dt = δ̇ − σ ġ_j; where several slots switch together
    their surfaces coincide (equal separations), as with the paper's STE written for every pair.
    """
    iv = _iv(mode)
    delta_dot = y[6] - y[8] + y[9]
    for q in range(2):
        old, new = (mode >> (2 * q)) & 3, (new_mode >> (2 * q)) & 3
        if old != new:
            sg = 1.0 if (old == BITS_DRIVE or new == BITS_DRIVE) else -1.0
            _, _, dg = slot_g(p, curve, iv, q, t, nper)
            return delta_dot - sg * dg * _sdot(p)
    return delta_dot


@njit(cache=True, error_model="numpy")
def clip_flags(t, y, p, curve, nper, mode, work):
    """Bit q set while slot q's Coulomb clip is active (σ_q W_q > 0): the friction kinks."""
    phase = p[P_PHI0] + t / p[P_TMESH] - nper
    mesh_state(t, y, p, curve, phase, mode, work)
    bits_a, bits_b = mode & 3, (mode >> 2) & 3
    sa = 1.0 if bits_a == BITS_DRIVE else -1.0
    sb = 1.0 if bits_b == BITS_DRIVE else -1.0
    return (1 if (bits_a != 0 and sa * work[4] > 0.0) else 0) + (2 if (bits_b != 0 and sb * work[5] > 0.0) else 0)


@njit(cache=True, error_model="numpy")
def w_coefficients(t, p, nper, mode, work, bvec, gvec):
    """b (coefficients of W in the accelerations) and g = ∂W/∂y for the variational equations.

    ``work`` holds :func:`mesh_state` at (t, y). With c_j/k_j = c_m/k_path the same for every pair,
    ∂W_j/∂y = k_j ĝ with ĝ = ∂δ/∂y + (c_m/k_path) ∂δ̇/∂y: g = k_c ĝ (k_c the pairs in contact) and
    each active clip adds μ σ_j k_j/k_c of g to the friction, as in the paper model (a lubricated model's
    entries: :func:`.variational._pair_lubricated_coefficients`, with ∂F_j/∂N_j in place of μ λ_j).
    """
    iv = _iv(mode)
    k_c = work[7]
    on = 1.0 if k_c > 0.0 else 0.0
    inv_kc = on / (k_c + (1.0 - on))
    cr = p[P_CM] / work[W_K_PATH] * k_c
    s_a = p[P_SSTART] + (p[P_PHI0] + t / p[P_TMESH] - nper) * p[P_PB]
    s_b = s_a + p[iv + IV_OFF_B] * p[P_PB]
    loa = p[P_LOA]
    sg_a, sg_b = _side(mode & 3), _side((mode >> 2) & 3)
    # ∂(μ N_j)/∂W on the active side of the clip N_j = max(σ_j W_j, 0), W_j = k_j ĝ·(state) …
    a_a = p[P_MU] * sg_a * work[W_K_A] * inv_kc if sg_a * work[4] > 0.0 else 0.0
    a_b = p[P_MU] * sg_b * work[W_K_B] * inv_kc if sg_b * work[5] > 0.0 else 0.0
    lam_a, lam_b = p[iv + IV_LAM_A], p[iv + IV_LAM_B]
    fc = lam_a * a_a + lam_b * a_b
    mc = (lam_a * a_a * (p[P_RBP_IP] * s_a + p[P_RBG_IG] * (loa - s_a))
          + lam_b * a_b * (p[P_RBP_IP] * s_b + p[P_RBG_IG] * (loa - s_b)))
    for i in range(10):
        gvec[i] = 0.0
        bvec[i] = 0.0
    gvec[1] = k_c
    gvec[3] = -k_c
    gvec[4] = k_c
    gvec[6] = cr
    gvec[8] = -cr
    gvec[9] = cr
    bvec[5] = on * fc * p[P_INV_MP]
    bvec[6] = -on * p[P_INV_MP]
    bvec[7] = -on * fc * p[P_INV_MG]
    bvec[8] = on * p[P_INV_MG]
    bvec[9] = on * (-p[P_CT] + mc)




def w_coefficients_inline(t, p, nper, mode, work, bvec, gvec):
    """:func:`w_coefficients`, inlined after typing where a call of it is typed (as :func:`mesh_state_inline`)."""
    w_coefficients(t, p, nper, mode, work, bvec, gvec)


@overload(w_coefficients_inline, inline="always", jit_options={"error_model": "numpy"})
def _w_coefficients_inline(t, p, nper, mode, work, bvec, gvec):
    return w_coefficients.py_func

@njit(cache=True, error_model="numpy")
def force_and_slope(p, curve, phase, ds_dth, mode, d, dd, v, dv):
    """Total W and dW/dθ on a step's dense output (δ = d, dδ/dθ = dd, δ̇ = v, dδ̇/dθ = dv at phase ``phase``).

    The exact derivative of the W of :func:`mesh_state` along the step: stiffness, separation and
    damping share all move with s (ds/dθ = ``ds_dth``).
    """
    bits_all = mode & CONTACT_MASK
    if bits_all == 0:
        return 0.0, 0.0
    iv = _iv(mode)
    pb = p[P_PB]
    sdot = _sdot(p)
    b = p[P_B]
    s_a = p[P_SSTART] + phase * pb
    k_a, dk_a = _k(curve, p, int(p[iv + IV_KZONE_A]), s_a)
    off_b = p[iv + IV_OFF_B]
    s_b = s_a + off_b * pb
    k_b = dk_b = 0.0
    if off_b != 0.0:
        k_b, dk_b = _k(curve, p, int(p[iv + IV_KZONE_B]), s_b)
    onpath = p[iv + IV_ONPATH_B] > 0.0
    k_path = k_a + k_b if onpath else k_a
    dk_path = (dk_a + dk_b if onpath else dk_a) * ds_dth
    cm = p[P_CM]
    w = dw = 0.0
    for q in range(2):
        bits = (mode >> (2 * q)) & 3
        if bits == BITS_APART:
            continue
        sg = 1.0 if bits == BITS_DRIVE else -1.0
        if q == 0:
            k, dk, s, gz = k_a, dk_a * ds_dth, s_a, int(p[iv + IV_GZONE_A])
        else:
            k, dk, s, gz = k_b, dk_b * ds_dth, s_b, int(p[iv + IV_GZONE_B])
        g, g1, g2 = _g(curve, p, gz, s)
        f = d - sg * (b + g)
        df = dd - sg * g1 * ds_dth
        r = v - sg * g1 * sdot
        dr = dv - sg * g2 * sdot * ds_dth
        c = cm * k / k_path
        dc = cm * (dk * k_path - k * dk_path) / (k_path * k_path)
        w += k * f + c * r
        dw += dk * f + k * df + dc * r + c * dr
    return w, dw
