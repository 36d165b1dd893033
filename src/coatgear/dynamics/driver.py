"""The one integrator driver: steps, accept/reject, breakpoints, located events, dense output.

Every integration of the gear model goes through :func:`drive`: the sampled
response with exact per-period statistics (:func:`integrate_stats`, and
:func:`integrate`, which tracks none) and the state with its variational
equations for orbit shooting (:func:`integrate_orbit`). The adaptive
Dormand–Prince 5(4) step and its error control, the breakpoints of the
discrete state (tooth entry and exit, friction reversal), the located backlash
events with their re-step, the dips through a boundary and back inside one
step, and the friction kinks exist once, here.

The mesh model is the paper's one contact mode for the mesh, or the per-pair model's contact
state per pair (:mod:`.pair_kernel`), whose events, dips and interval changes at breakpoints are
handled here too. The per-pair model's packed parameters travel as ``pp`` (None for the paper's:
:func:`per_pair_arg`), so that numba prunes the per-pair branches from the paper model's
specialisation, which compiles as fast as before. A lubricated friction model's slots travel the
same way as ``fr`` (None for the constant μ: :func:`friction_arg`, docs/friction.md "In the kernel").

What differs between the two uses is passed as one of two tuples, ``plain``
for the plain state (whose steps also record the mesh force of each stage, for the
statistics) and ``orb`` for the variational settings and step records (whose
steps integrate :func:`.variational.rhs_aug`, with saltation at events, Leine &
Nijmeijer 2004); the other is None. numba prunes a branch on ``x is not None``
when it compiles if x is None (its type is known), so each use compiles to its
own specialisation without the other's code, and neither pays for the other.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .kernel import (
    COL_EVENTS, DP_A, DP_C, ERROR_EXPONENT, MAX_FACTOR, MIN_FACTOR, MODE_APART, N_PCOL, N_POLY, N_POLY_ROWS, N_WORK,
    SAFETY,
    STATUS_DELTA, STATUS_MAX_STEPS, STATUS_NAN, STATUS_OK, STATUS_UNDERFLOW, branch_at, breakpoint_phases, delta_of,
    dense_eval, dense_sample, dip_possible, in_step_dip, in_step_dip_pp, mode_of, rhs, rhs_call, state_error,
    step_extrema, step_stats,
)
from . import pair_kernel as pk
from .params import (
    MODEL_PAPER, N_PARAMS, N_PARAMS_FRICTION, N_PARAMS_PER_PAIR, N_STATE, P_B, P_DMAX, P_H0, P_MODEL, P_PHI0, P_TMESH,
)
from . import variational as var
from .borrow import borrowed

# counters written by drive
D_ACCEPTED, D_REJECTED, D_RHS, D_EVENTS, D_T, D_MIN_EVENT_SPEED, D_N_REC, D_DIPS, D_N_OUT = range(9)
N_DRIVE_COUNTERS = 9
SWITCH_NONE, SWITCH_EVENT, SWITCH_KINK = 0, 1, 2


@njit(cache=True, error_model="numpy")
def dp_step(w_stage, var_args, t, Y, h, f0, p, curve, pp, fr, nper, in1, lam0, lam1, mode, n_aug, k_st, Y_new, Ytmp, work,
            bvec, gvec):
    """One Dormand–Prince step of size h from (t, Y) with f0 = f(t, Y); returns the scaled error norm.

    Fills the 7 stages and Y_new (the first ``n_aug`` entries). Exactly one of
    ``w_stage`` and ``var_args`` is None, and numba prunes the other's branch (see
    :func:`drive`). The plain state records the total mesh force W of stages 1 … 6
    in w_stage[1:7] (the statistics integrate W by the step's own quadrature); the
    variational state takes ``var_args`` = (sens, var_err) of :func:`integrate_orbit`.
    Small arguments on purpose: this is called every step, and a tuple argument is
    passed by value. The norm is the RMS over the 10 states; the variational state
    takes the max of that and Φ's norm (:func:`.variational.phi_error`) when
    var_err asks for it.
    """
    for i in range(n_aug):
        k_st[0, i] = f0[0, i]
    for s in range(1, 7):
        for i in range(n_aug):
            acc = 0.0
            for j in range(s):
                acc += DP_A[s, j] * k_st[j, i]
            Ytmp[i] = Y[i] + h * acc
        if w_stage is not None:
            rhs(t + DP_C[s] * h, Ytmp, p, curve, pp, fr, nper, in1, lam0, lam1, mode, work, k_st, s, True)
            w_stage[s] = work[4] + work[5]
        if var_args is not None:
            var.rhs_aug(t + DP_C[s] * h, Ytmp, p, curve, pp, fr, nper, in1, lam0, lam1, mode, n_aug, var_args[0], work,
                        bvec, gvec, k_st, s)
    for i in range(n_aug):
        Y_new[i] = Ytmp[i]
    err = state_error(h, Y, Y_new, k_st, p)
    if var_args is not None:
        if var_args[1] and n_aug > N_STATE:
            ev = var.phi_error(h, Y, Y_new, k_st, p)
            if ev > err:
                err = ev
    return err


@njit(cache=True, error_model="numpy", inline="always")
def _rhs_start(plain, orb, t, Y, p, curve, pp, fr, nper, in1, lam0, lam1, mode, n_aug, work, bvec, gvec, f0):
    """f0 = f(t, Y) at the start of a step after a breakpoint, an event or a kink."""
    if plain is not None:
        rhs_call(t, Y, p, curve, pp, fr, nper, in1, lam0, lam1, mode, work, f0, 0)
    if orb is not None:
        # row as an int64, not the literal 0: a literal would compile rhs_aug a second time
        var.rhs_aug(t, Y, p, curve, pp, fr, nper, in1, lam0, lam1, mode, n_aug, orb[0], work, bvec, gvec, f0, np.int64(0))


@njit(cache=True, error_model="numpy")
def _locate_switch(Y, h, k_st, t, p, curve, pp, fr, nper, in1, lam0, lam1, mode, flags0, theta_hi, yout, work):
    """Bisection on the dense output for the first switch in [0, θ_hi] of an accepted step.

    A backlash event (``flags0`` None): the contact mode leaves ``mode`` (per-pair:
    any pair's contact state); a friction kink: a pair's Coulomb clip flags leave
    ``flags0`` (:func:`.variational.clip_flags`; its own specialisation, which the plain
    state never compiles). Returns (θ just past the switch, the mode there).
    """
    b = p[P_B]
    t_mesh = p[P_TMESH]
    lo, hi = 0.0, theta_hi
    new_mode = mode
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        dense_eval(Y, h, k_st, mid, yout)
        mode_mid = mode
        same = True
        if flags0 is None:
            if pp is not None:
                mode_mid = pk.contact_mode(pp, curve, t + mid * h, yout, nper, mode)
            else:
                mode_mid = mode_of(delta_of(t + mid * h, yout, p), b)
            same = mode_mid == mode
        if flags0 is not None:
            same = var.clip_flags(t + mid * h, yout, p, curve, pp, fr, nper, in1, lam0, lam1, mode, work) == flags0
        if same:
            lo = mid
        else:
            hi = mid
            new_mode = mode_mid
        if (hi - lo) * h < 1e-15 * t_mesh:
            break
    return hi, new_mode


@njit(cache=True, error_model="numpy")
def drive(p, curve, pp, fr, Y0, n_aug, t_end, t_stop, max_steps, counters, plain, orb):
    """Integrate from t = 0 while t < t_stop (steps are clipped to t_end); return a STATUS_* code.

    Exactly one of ``plain`` and ``orb`` is None: numba prunes the branches on
    ``plain is not None`` and ``orb is not None`` when it compiles, so each use has
    its own specialisation without the other's code.

    ``Y0``: the initial state, 10 kernel states (``plain``) or the augmented
    state of :mod:`.variational` (``orb``; its first ``n_aug`` entries are integrated).
    ``counters`` (N_DRIVE_COUNTERS, slots D_*): accepted and rejected steps,
    right-hand-side evaluations, events, t reached, min |δ̇| at an event (orbit
    only), records, in-step dips, output samples written.

    Plain state: ``plain`` = (dt_out, n_out, states_out, mode_out, stats_from,
    period_stats, section_out): samples at k·dt_out into ``states_out`` and
    ``mode_out`` (k < n_out; the loop ends once all are written), exact statistics
    of every mesh period k ≥ ``stats_from`` into ``period_stats`` and the state at
    t = k·T_m into ``section_out`` (see :func:`integrate_stats`).

    Augmented state: ``orb`` = (sens, var_err, locate_kinks, saltation,
    detect_dips, rec_t, rec_h, rec_y, rec_k, rec_disc, Y_end), see
    :func:`integrate_orbit`.

    The per-pair model's ``mode`` holds the interval between breakpoints too: it is set
    at every breakpoint (:func:`.pair_kernel.enter_interval`); the samples' ``mode_out``
    and the statistics get each pair's contact bits and the summary mode
    (:func:`.pair_kernel.summary_mode`).
    """
    n = Y0.shape[0]
    Y_own, Y_new_own, Ytmp_own, yout_own = Y0.copy(), np.empty(n), np.empty(n), np.empty(N_STATE)
    f0_own, work_own, bvec_own, gvec_own = np.empty((1, n)), np.empty(N_WORK), np.zeros(N_STATE), np.zeros(N_STATE)
    k_st_own, w_stage_own = np.empty((7, n)), np.zeros(7)
    # from here on, views without reference counting (.borrow): the *_own arrays (kept to the end, below)
    # and the arguments outlive them, and no array leaves this function
    Y, Y_new, Ytmp, yout, f0 = borrowed(Y_own), borrowed(Y_new_own), borrowed(Ytmp_own), borrowed(yout_own), \
        borrowed(f0_own)
    work, bvec, gvec, k_st, w_stage = borrowed(work_own), borrowed(bvec_own), borrowed(gvec_own), \
        borrowed(k_st_own), borrowed(w_stage_own)
    p, curve, counters = borrowed(p), borrowed(curve), borrowed(counters)
    # the integrated width: a constant for the plain state, so its loops unroll as the floor's do
    if plain is not None:
        step_w, step_var, width = w_stage, None, N_STATE
    if orb is not None:
        step_w, step_var, width = None, (orb[0], orb[1]), n_aug
    t_mesh = p[P_TMESH]
    phi0 = p[P_PHI0]
    bps = breakpoint_phases(p, pp)
    nbp = bps.shape[0]
    b = p[P_B]
    mode = mode_of(delta_of(0.0, Y, p), b)
    fresh = True  # per-pair: the first interval takes every pair's contact from the state

    # Position in the breakpoint sequence: period index and breakpoint index.
    period = np.floor(phi0)
    ib = 0
    while ib < nbp and period + bps[ib] <= phi0:
        ib += 1
    def_next = True
    t = 0.0
    n_acc = 0
    n_rej = 0
    n_rhs = 0
    n_evt = 0
    n_rec = 0
    n_dips = 0
    min_evt_speed = np.inf
    status = STATUS_OK
    i_out = 0
    if plain is not None:
        dt_out, n_out, states_out, mode_out, stats_from, period_stats, section_out = plain
        for i in range(N_STATE):
            states_out[0, i] = Y[i]
        mode_out[0] = mode
        i_out = 1
        poly = np.empty((N_POLY_ROWS, N_POLY))
        if section_out.shape[0] > 0:
            for i in range(N_STATE):
                section_out[0, i] = Y[i]
        n_stat_rows = period_stats.shape[0]
    if orb is not None:
        fa = np.empty((1, n))
        fb = np.empty((1, n))
        max_rec = orb[5].shape[0]

    h = p[P_H0] if p[P_H0] > 0.0 else 1e-3 * t_mesh
    h_min = 1e-12 * t_mesh
    need_f0 = True
    t_bp = 0.0
    in1 = lam0 = lam1 = 0.0
    nper = 0.0
    while t < t_stop:
        if plain is not None:
            if i_out >= n_out:
                break
        if def_next:
            # next breakpoint after t, and the discrete state until then
            if ib >= nbp:
                ib = 0
                period += 1.0
            t_bp = (period + bps[ib] - phi0) * t_mesh
            prev_phase = bps[ib - 1] if ib > 0 else bps[nbp - 1] - 1.0
            mid_phase = 0.5 * (prev_phase + bps[ib])
            nper = period if mid_phase >= 0.0 else period - 1.0
            in1, lam0, lam1 = branch_at(p, mid_phase - np.floor(mid_phase))
            if pp is not None:
                mode = pk.enter_interval(pp, curve, mode, ib, t, Y, nper, fresh)
                if fresh and plain is not None:
                    mode_out[0] = mode & pk.CONTACT_MASK
                fresh = False
            def_next = False
            need_f0 = True
        if need_f0:
            _rhs_start(plain, orb, t, Y, p, curve, pp, fr, nper, in1, lam0, lam1, mode, width, work, bvec, gvec, f0)
            w_stage[0] = work[4] + work[5]
            n_rhs += 1
            need_f0 = False
        if t_bp - t < h_min:
            # an event step ended (within round-off) on the breakpoint: step over it
            t = t_bp
            ib += 1
            def_next = True
            continue
        hit_bp = False
        h_free = h  # the controller's proposal, restored after a step clipped to a breakpoint
        if t + h >= t_bp - 1e-14 * t_mesh:
            h = t_bp - t
            hit_bp = True
        if t + h > t_end:
            h = t_end - t
            hit_bp = False
        err = dp_step(step_w, step_var, t, Y, h, f0, p, curve, pp, fr, nper, in1, lam0, lam1, mode, width, k_st, Y_new,
                      Ytmp, work, bvec, gvec)
        n_rhs += 6
        if not np.isfinite(err):
            err = 1e10
        if err > 1.0:
            n_rej += 1
            h *= max(MIN_FACTOR, SAFETY * err ** ERROR_EXPONENT)
            if h < h_min:
                status = STATUS_UNDERFLOW
                break
            continue
        # Accepted. A backlash boundary crossed inside the step is an event (and, for
        # the variational state, optionally a friction kink): locate it on the dense
        # output and shorten the step to it.
        t_new = t + h
        d_new = delta_of(t_new, Y_new, p)
        dip = False
        if pp is not None:
            new_mode, dip = pk.step_end(pp, curve, t, h, Y, Y_new, nper, mode)
        else:
            new_mode = mode_of(d_new, b)
        h_used = h
        theta_hi = 1.0
        detect_dips = True
        if orb is not None:
            detect_dips = orb[4]
        if pp is not None:
            if new_mode == mode and detect_dips and dip:
                theta_hi, new_mode = in_step_dip_pp(Y, Y_new, h, k_st, t, pp, curve, nper, mode, yout)
                if new_mode != mode:
                    n_dips += 1
        elif new_mode == mode and detect_dips and dip_possible(Y, Y_new, h, k_st, b, mode):
            theta_hi, new_mode = in_step_dip(Y, Y_new, h, k_st, p, b, mode, yout)
            if new_mode != mode:
                n_dips += 1
        switch = SWITCH_NONE
        theta = 1.0
        if new_mode != mode:
            switch = SWITCH_EVENT
            theta, new_mode = _locate_switch(Y, h, k_st, t, p, curve, pp, fr, nper, in1, lam0, lam1, mode, None, theta_hi,
                                             yout, work)
        elif orb is not None:
            in_contact = mode != MODE_APART
            if pp is not None:
                in_contact = (mode & pk.CONTACT_MASK) != 0
            if orb[2] and in_contact:
                flags0 = var.clip_flags(t, Y, p, curve, pp, fr, nper, in1, lam0, lam1, mode, work)
                if var.clip_flags(t_new, Y_new, p, curve, pp, fr, nper, in1, lam0, lam1, mode, work) != flags0:
                    switch = SWITCH_KINK
                    theta, _ = _locate_switch(Y, h, k_st, t, p, curve, pp, fr, nper, in1, lam0, lam1, mode, flags0, 1.0,
                                              yout, work)
        kink = False
        event = switch == SWITCH_EVENT
        if switch != SWITCH_NONE:
            h_used = max(theta * h, h_min)
            if h_used < h:
                dp_step(step_w, step_var, t, Y, h_used, f0, p, curve, pp, fr, nper, in1, lam0, lam1, mode, width, k_st,
                        Y_new, Ytmp, work, bvec, gvec)
                n_rhs += 6
                hit_bp = False
                kink = not event
            t_new = t + h_used
            d_new = delta_of(t_new, Y_new, p)
            if event:
                n_evt += 1
        if plain is not None:
            # exact statistics of this step on its dense output
            k_per = int(np.floor((t + 0.5 * h_used) / t_mesh))
            if k_per >= stats_from and k_per < n_stat_rows:
                smode = mode
                if pp is not None:
                    smode = pk.summary_mode(mode)
                todo = step_stats(h_used, Y, k_st, p, smode, in1, poly, period_stats, k_per, w_stage)
                if todo != 0:
                    step_extrema(todo, h_used, p, curve, pp, phi0 + t / t_mesh - nper, in1, mode, poly, period_stats,
                                 k_per)
                if event:
                    period_stats[k_per, COL_EVENTS] += 1.0
            k_end = int(np.floor(t_new / t_mesh + 0.5))
            if 0 < k_end < section_out.shape[0] and abs(t_new - k_end * t_mesh) <= 1e-9 * t_mesh:
                for i in range(N_STATE):
                    section_out[k_end, i] = Y_new[i]
            # outputs in (t, t_new]; the slack keeps the last sample, whose time i·dt_out can
            # round one ulp past t_end = n_periods·T_m
            while i_out < n_out and i_out * dt_out <= t_new + 1e-9 * dt_out:
                dense_sample(Y, h_used, k_st, (i_out * dt_out - t) / h_used, states_out, i_out)
                if pp is not None:
                    mode_out[i_out] = mode & pk.CONTACT_MASK
                else:
                    mode_out[i_out] = mode
                i_out += 1
        if orb is not None:
            if max_rec > 0:
                if n_rec < max_rec:
                    var.record_step(orb[5], orb[6], orb[7], orb[8], orb[9], np.int64(n_rec), t, h_used, Y, k_st, nper, in1,
                                    lam0, lam1, mode)
                    n_rec += 1
                else:
                    status = var.STATUS_RECORD_FULL
        n_acc += 1
        factor = MAX_FACTOR if err == 0.0 else min(MAX_FACTOR, SAFETY * err ** ERROR_EXPONENT)
        for i in range(width):
            Y[i] = Y_new[i]
        if orb is not None:
            if event:
                if width > N_STATE and orb[3]:
                    speed = var.apply_saltation(t_new, Y, p, curve, pp, fr, nper, in1, lam0, lam1, mode, new_mode, width,
                                                work, fa, fb)
                    n_rhs += 2
                else:
                    speed = Y[6] - Y[8] + Y[9]
                    if pp is not None:
                        speed = pk.switch_speed(pp, curve, t_new, Y, nper, mode, new_mode)
                if abs(speed) < min_evt_speed:
                    min_evt_speed = abs(speed)
        if hit_bp:
            t = t_bp
            ib += 1
            def_next = True
        else:
            t = t_new
        if new_mode != mode:
            mode = new_mode
            need_f0 = True
        elif kink:
            need_f0 = True
        elif not hit_bp:
            for i in range(width):
                f0[0, i] = k_st[6, i]
            w_stage[0] = w_stage[6]
        if h_used == h:
            h = max(h * factor, h_free) if h < h_free else h * factor
        # health checks (δ at the end of the step: t_new == t up to the breakpoint snap)
        if not np.isfinite(d_new):
            status = STATUS_NAN
            break
        if abs(d_new) > p[P_DMAX]:
            status = STATUS_DELTA
            break
        if n_acc + n_rej >= max_steps:
            status = STATUS_MAX_STEPS
            break
    if orb is not None:
        for i in range(width):
            orb[10][i] = Y[i]
    counters[D_ACCEPTED] = n_acc
    counters[D_REJECTED] = n_rej
    counters[D_RHS] = n_rhs
    counters[D_EVENTS] = n_evt
    counters[D_T] = t
    counters[D_MIN_EVENT_SPEED] = min_evt_speed
    counters[D_N_REC] = n_rec
    counters[D_DIPS] = n_dips
    counters[D_N_OUT] = i_out
    # the arrays the views borrow, used here so that numba releases them only now (after its last use of
    # a variable it frees the array: the views would point into freed memory)
    Y_own.shape, Y_new_own.shape, Ytmp_own.shape, yout_own.shape, f0_own.shape, work_own.shape
    bvec_own.shape, gvec_own.shape, k_st_own.shape, w_stage_own.shape
    return status


def per_pair_arg(p: np.ndarray) -> np.ndarray | None:
    """The ``pp`` argument of the numba functions: the packed parameters themselves for the per-pair mesh
    model (its slots PP_* follow the paper's), None for the paper's (whose specialisation then has no
    per-pair code)."""
    return p if p.shape[0] > N_PARAMS and p[P_MODEL] != MODEL_PAPER else None


def friction_arg(p: np.ndarray) -> np.ndarray | None:
    """The ``fr`` argument of the numba functions: for a lubricated friction model the packed parameters
    themselves (the paper mesh model's slots P_FR_* follow its N_PARAMS) or, for the per-pair model, the
    view of the block of the paper's layout packed after its N_PARAMS_PER_PAIR slots (the same slots at the
    same indices: ``fr[P_FR_*]``, ``fr[P_LOA]``; writes through it change ``p``); None for the constant μ
    (whose specialisation then has none of the lubricated code: its compiled kernels are today's)."""
    if p.shape[0] == N_PARAMS_FRICTION and p[P_MODEL] == MODEL_PAPER:
        return p
    if p.shape[0] == N_PARAMS_PER_PAIR + N_PARAMS_FRICTION and p[P_MODEL] != MODEL_PAPER:
        return p[N_PARAMS_PER_PAIR:]
    return None


def integrate_stats(p, curve, y0, t_end, dt_out, n_out, max_steps, states_out, mode_out, counters,
                    stats_from, period_stats, section_out):
    """Integrate the 10 kernel states from t = 0 to t_end, writing n_out samples at k·dt_out.

    Exact statistics of every mesh period k >= stats_from: ``period_stats[k]``
    (k < period_stats.shape[0], N_PCOL columns) accumulates
    :func:`.kernel.step_stats` over the steps of period k (initialise min to +inf,
    max to −inf, the rest to 0); every mesh phase 0 is a breakpoint, so steps never
    straddle a period boundary (p[P_PHI0] must be 0). ``section_out[k]`` receives
    the kernel state at t = k·T_m (the step end there), k < section_out.shape[0].
    The integration itself — steps, events, samples — is the same as without
    statistics.

    Returns a status code (STATUS_*); counters = (accepted, rejected, rhs
    evaluations, events, last t reached, output samples written).
    """
    c = np.zeros(N_DRIVE_COUNTERS)
    status = drive(p, curve, per_pair_arg(p), friction_arg(p), np.ascontiguousarray(y0, dtype=np.float64), N_STATE,
                   float(t_end), float(t_end), int(max_steps), c,
                   (float(dt_out), int(n_out), states_out, mode_out, int(stats_from), period_stats, section_out), None)
    counters[:6] = c[[D_ACCEPTED, D_REJECTED, D_RHS, D_EVENTS, D_T, D_N_OUT]]
    return status


def integrate(p, curve, y0, t_end, dt_out, n_out, max_steps, states_out, mode_out, counters):
    """:func:`integrate_stats` without statistics or section."""
    return integrate_stats(p, curve, y0, t_end, dt_out, n_out, max_steps, states_out, mode_out, counters,
                           1 << 62, np.empty((0, N_PCOL)), np.empty((0, N_STATE)))


def integrate_orbit(p, curve, y0, n_periods, n_aug, sens, var_err, locate_kinks, saltation, detect_dips,
                    max_steps, Y_end, counters, rec_t, rec_h, rec_y, rec_k, rec_disc):
    """Integrate the state and its variational equations over ``n_periods`` mesh periods from t = 0.

    Y_end gets the final augmented state. ``n_aug`` = 10 (state only), 110 (with Φ)
    or 120 (with Φ and the parameter column, forcing sens = (a, β, c), see
    :mod:`.variational`). Φ(0) = I, s(0) = 0.

    Step records for dense output (state part only) are written while
    ``rec_t.shape[0] > 0``: start time, step size, start state, the 7 stages and
    the discrete state (n_per, in1, λ0, λ1, mode) of each accepted step.

    With ``locate_kinks`` the friction kinks (a pair's normal force N_j = max(mode·W_j, 0)
    reaching zero: the vector field is continuous but its Jacobian jumps) are
    located like events and steps end on them, with no saltation (f⁺ = f⁻):
    otherwise Φ is integrated across a Jacobian jump inside a step (measured:
    ~1e-6 error in Φ at rtol 1e-12, against ~1e-10 when located).
    With ``detect_dips`` a backlash boundary crossed and re-crossed within one step
    (δ̇ changes sign inside the step and δ's extremum lies past ±b) is an event
    too, as it always is in :func:`integrate_stats`; without it the numerical map is
    discontinuous near grazing (measured: a jump of 1e-3 in the scaled residual for
    a 1e-5 perturbation). ``saltation=False`` skips the saltation matrices (a
    negative control for tests).

    Returns a status (kernel STATUS_*, or STATUS_RECORD_FULL); counters (slots
    C_* of :mod:`.variational`): accepted, rejected, rhs evaluations, events, t
    reached, min |δ̇| at an event, records, dips.
    """
    Y = np.zeros(var.N_AUG)
    Y[:N_STATE] = y0[:N_STATE]
    if n_aug > N_STATE:
        Y[var.I_PHI:var.I_SENS] = np.eye(N_STATE).ravel()
    t_end = n_periods * float(p[P_TMESH])
    c = np.zeros(N_DRIVE_COUNTERS)
    # Python scalars of fixed types: one specialisation of drive serves every call
    status = drive(p, curve, per_pair_arg(p), friction_arg(p), Y, int(n_aug), t_end, t_end * (1.0 - 1e-15),
                   int(max_steps), c, None,
                   (sens, bool(var_err), bool(locate_kinks), bool(saltation), bool(detect_dips), rec_t, rec_h, rec_y,
                    rec_k, rec_disc, Y_end))
    counters[:var.N_COUNTERS] = c[:var.N_COUNTERS]
    return status
