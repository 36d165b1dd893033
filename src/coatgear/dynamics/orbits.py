"""Periodic orbits of the gear model by Newton shooting, their Floquet multipliers and metrics.

The model is non-autonomous with period T_m (mesh stiffness, contact switching,
STE), so a period-n orbit is a fixed point of the n-fold stroboscopic map
P^n: y(0) ↦ y(nT_m) taken at mesh phase 0 (Seydel 2010, §7.3; Kuznetsov,
*Elements of Applied Bifurcation Theory*, 3rd ed. 2004, §1.5). Newton on
F(y₀) = P^n(y₀) − y₀ uses DF = M − I with the monodromy matrix M = Φ(nT_m)
from the variational equations (:mod:`.variational`: exact composition over
the time-triggered breakpoints, saltation matrices at the backlash events,
Leine & Nijmeijer 2004). The unknowns are the 10 kernel states (v = u − e(t),
:mod:`.kernel`) scaled by their tolerance scales.

Well-posedness: the kernel integrates the *relative* torsional coordinate; the
gear pair's common rotation is prescribed (docs/model.md §2), so there is no
free rigid-body coordinate and no neutral multiplier. The two OLOA
coordinates are tied to the supports (multipliers ≈ e^(−k_b T/c_b) and
e^(−c_b T/m)), the relative rotation to the mesh spring while in contact.

Floquet multipliers are the eigenvalues of M; a multiplier leaving the unit
circle through +1 is a fold (cyclic fold), through −1 a period doubling, as a
complex pair a Neimark–Sacker bifurcation (Kuznetsov 2004, §4.4; for gear
pairs with backlash see Kahraman & Singh, JSV 1990, and Theodossiades &
Natsiavas, JSV 2000).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import driver, kernel, pair_kernel as pk, variational as var
from .params import P_ATOL_V, P_ATOL_X, P_AT, P_B, P_FR_OMEGA_G, P_FR_OMEGA_P, P_RTOL, P_TMESH, P_WE, N_STATE

SENS_NONE = np.zeros(3)


# --- parameter hooks ---------------------------------------------------------

def with_mesh_frequency(p: np.ndarray, mesh_frequency_Hz: float) -> np.ndarray:
    """Packed parameters at another mesh frequency (T_m, ω_e and the velocity tolerance scale).

    Mirrors :func:`.params.pack`: T_m = 1/f_m, ω_e = 2π f_m, atol_v ∝ ω_e.
    """
    q = p.copy()
    q[P_TMESH] = 1.0 / mesh_frequency_Hz
    q[P_WE] = 2.0 * np.pi * mesh_frequency_Hz
    q[P_ATOL_V] = p[P_ATOL_V] * q[P_WE] / p[P_WE]
    fr_p, fr_q = driver.friction_arg(p), driver.friction_arg(q)  # the per-pair model's: a view of its tail
    if fr_q is not None:  # a lubricated model's nominal speeds ∝ f_m
        fr_q[P_FR_OMEGA_P] = fr_p[P_FR_OMEGA_P] * q[P_WE] / p[P_WE]
        fr_q[P_FR_OMEGA_G] = fr_p[P_FR_OMEGA_G] * q[P_WE] / p[P_WE]
    return q


def with_torque(p: np.ndarray, torque_pinion_Nm: float, torque_pinion_ref_Nm: float) -> np.ndarray:
    """Packed parameters at another pinion torque (gear torque at the fixed ratio): A_T ∝ T_p.

    The tolerance scales and c_m are kept (c_m comes from the stiffness table,
    which for the built-in model also depends on torque: rebuild the table with
    a ``system_of`` hook in :func:`.continuation.continue_orbits` for that).
    """
    q = p.copy()
    q[P_AT] = p[P_AT] * torque_pinion_Nm / torque_pinion_ref_Nm
    return q


def mesh_period_sensitivity(p: np.ndarray) -> np.ndarray:
    """Forcing (a, β, c) of the column ∂y(τ)/∂T_m at fixed τ = t/T_m (see :mod:`.variational`).

    With τ time dy/dτ = T f(τT, y): ∂/∂T = f + T ∂f/∂T|_τ, and of f only the STE
    forcing ω_e² e(t) of the v equation depends on T at fixed τ (ω_e = 2π/T).
    """
    t_m = p[P_TMESH]
    return np.array([1.0 / t_m, -2.0 * p[P_WE] ** 2 / t_m, 0.0])


def torque_sensitivity(p: np.ndarray, torque_pinion_Nm: float) -> np.ndarray:
    """Forcing (a, β, c) of ∂y/∂T_p: A_T/T_p on the v equation."""
    return np.array([0.0, 0.0, p[P_AT] / torque_pinion_Nm])


def state_scale(p: np.ndarray) -> np.ndarray:
    """Scale of each kernel state (atol/rtol): displacements by x_scale, velocities by x_scale·ω_e."""
    return np.r_[np.full(5, p[P_ATOL_X]), np.full(5, p[P_ATOL_V])] / p[P_RTOL]


def to_kernel(p: np.ndarray, y_physical: np.ndarray) -> np.ndarray:
    """Physical (u, u̇) state at t = 0 → kernel (v, v̇)."""
    out = np.empty(N_STATE)
    kernel.to_kernel_state(p, 0.0, np.ascontiguousarray(y_physical, dtype=float), out)
    return out


def to_physical(p: np.ndarray, y_kernel: np.ndarray) -> np.ndarray:
    """Kernel (v, v̇) state at a period boundary → physical (u, u̇)."""
    out = np.array(y_kernel, dtype=float).reshape(1, N_STATE)
    kernel.from_kernel_state(p, np.zeros(1), out)
    return out[0]


# --- the flow ------------------------------------------------------------------

@dataclass
class Flow:
    """Result of one integration over n mesh periods from phase 0 (kernel coordinates)."""

    status: int
    y_end: np.ndarray
    monodromy: np.ndarray | None
    sensitivity: np.ndarray | None
    n_events: int
    min_event_speed_m_per_s: float
    accepted_steps: int
    records: tuple | None = None


EMPTY_REC = (np.zeros(0), np.zeros(0), np.zeros((0, 10)), np.zeros((0, 7, 10)), np.zeros((0, 5)))


def flow(p: np.ndarray, curve: np.ndarray, y0: np.ndarray, n_periods: int = 1, variational: bool = True,
         sens: np.ndarray | None = None, var_error_control: bool = True, record: bool = False,
         max_steps: int = 2_000_000, max_records: int | None = None, locate_kinks: bool = True,
         saltation: bool = True, detect_dips: bool = True) -> Flow:
    """Integrate state (and Φ, and the parameter column if ``sens`` is given) over n periods.

    With ``record`` every accepted step's dense-output data is kept (buffer of
    ``max_records`` steps, by default 2000 per period, enlarged and rerun if it
    overflows).
    """
    if record and max_records is None:
        max_records = 2000 * int(n_periods)
    while True:
        fl = _flow(p, curve, y0, n_periods, variational, sens, var_error_control, record, max_steps, max_records,
                   locate_kinks, saltation, detect_dips)
        if not (record and fl.status == var.STATUS_RECORD_FULL):
            return fl
        max_records *= 4


def _flow(p, curve, y0, n_periods, variational, sens, var_error_control, record, max_steps, max_records,
          locate_kinks, saltation, detect_dips):
    n_aug = var.N if not variational else (var.N_AUG if sens is not None else var.N_AUG - var.N)
    sens_arr = np.zeros(3) if sens is None else np.asarray(sens, dtype=float)
    rec = EMPTY_REC
    if record:
        rec = (np.empty(max_records), np.empty(max_records), np.empty((max_records, 10)),
               np.empty((max_records, 7, 10)), np.empty((max_records, 5)))
    Y = np.empty(var.N_AUG)
    counters = np.zeros(var.N_COUNTERS)
    status = driver.integrate_orbit(p, curve, np.ascontiguousarray(y0, dtype=float), int(n_periods), n_aug, sens_arr,
                                 var_error_control, locate_kinks, saltation, detect_dips, max_steps, Y, counters, *rec)
    mono = Y[var.I_PHI:var.I_SENS].reshape(10, 10).copy() if n_aug > var.N else None
    s_col = Y[var.I_SENS:].copy() if n_aug == var.N_AUG else None
    n_rec = int(counters[var.C_N_REC])
    records = tuple(a[:n_rec] for a in rec) if record else None
    return Flow(int(status), Y[:10].copy(), mono, s_col, int(counters[var.C_EVENTS]),
                float(counters[var.C_MIN_EVENT_SPEED]), int(counters[var.C_ACCEPTED]), records)


def settle(p: np.ndarray, curve: np.ndarray, y0: np.ndarray, n_periods: int) -> np.ndarray:
    """Kernel state after n periods of plain integration (a transient before shooting)."""
    f = flow(p, curve, y0, n_periods, variational=False)
    if f.status != kernel.STATUS_OK:
        raise FloatingPointError(f"settle: integration status {f.status}")
    return f.y_end


# --- Floquet -------------------------------------------------------------------

def floquet_multipliers(monodromy: np.ndarray) -> np.ndarray:
    """Eigenvalues of the monodromy matrix, by decreasing modulus."""
    mu = np.linalg.eigvals(monodromy)
    return mu[np.argsort(-np.abs(mu), kind="stable")]


def stability_label(multipliers: np.ndarray, tol: float = 1e-6) -> str:
    """'stable' if all |μ| < 1 − tol, 'unstable' if any |μ| > 1 + tol, else 'critical'."""
    m = np.max(np.abs(multipliers))
    if m < 1.0 - tol:
        return "stable"
    if m > 1.0 + tol:
        return "unstable"
    return "critical"


def crossing_type(mu: complex, imag_tol: float = 1e-7) -> str:
    """How a multiplier on the unit circle crosses: 'fold' (+1), 'period_doubling' (−1), 'neimark_sacker'."""
    if abs(mu.imag) > imag_tol * max(1.0, abs(mu)):
        return "neimark_sacker"
    return "fold" if mu.real > 0 else "period_doubling"


# --- shooting ------------------------------------------------------------------

STATUS_TEXT = {0: "converged", 1: "newton_not_converged", 2: "integration_failed"}


@dataclass
class PeriodicOrbit:
    """A converged (or not) period-n orbit; ``y0`` in kernel coordinates at mesh phase 0."""

    y0: np.ndarray
    n_periods: int
    converged: bool
    status: str
    iterations: int
    residual: float  # ‖P^n(y₀) − y₀‖∞ in scaled units
    monodromy: np.ndarray | None
    multipliers: np.ndarray | None
    n_events: int = 0
    min_event_speed_m_per_s: float = np.inf
    integrations: int = 0  # variational integrations of n periods spent
    extra: dict = field(default_factory=dict)

    @property
    def stability(self) -> str:
        return stability_label(self.multipliers) if self.multipliers is not None else "unknown"

    def physical_state(self, p: np.ndarray) -> np.ndarray:
        """The orbit's state at mesh phase 0 in physical coordinates (u, u̇)."""
        return to_physical(p, self.y0)


def find_periodic_orbit(p: np.ndarray, curve: np.ndarray, y_guess: np.ndarray, n_periods: int = 1,
                        tol: float = 1e-8, max_iter: int = 12, var_error_control: bool = True,
                        max_steps: int = 2_000_000) -> PeriodicOrbit:
    """Newton shooting for a period-n orbit from a kernel-coordinate guess.

    Solves D⁻¹(P^n(y) − y) = 0 (D the state scales), Newton step
    (M − I) Δy = −(P^n(y) − y). Converged when the scaled residual and the last
    scaled step are both below ``tol`` (a final evaluation at the converged
    point gives M and the multipliers). A run that does not converge in
    ``max_iter`` iterations or whose integration fails is returned with
    ``converged=False`` and its status; never an exception for those.
    """
    y = np.array(y_guess, dtype=float)
    scale = state_scale(p)
    last_step = np.inf
    n_int = 0
    for it in range(max_iter + 1):
        fl = flow(p, curve, y, n_periods, variational=True, var_error_control=var_error_control,
                  max_steps=max_steps)
        n_int += 1
        if fl.status != kernel.STATUS_OK:
            return PeriodicOrbit(y, n_periods, False, "integration_failed", it, np.nan, None, None,
                                 integrations=n_int)
        r = (fl.y_end - y) / scale
        res = float(np.max(np.abs(r)))
        if res < tol and last_step < 10 * tol or res < 0.01 * tol:
            mu = floquet_multipliers(fl.monodromy)
            return PeriodicOrbit(y, n_periods, True, "converged", it, res, fl.monodromy, mu, fl.n_events,
                                 fl.min_event_speed_m_per_s, n_int)
        if it == max_iter:
            break
        jac = (fl.monodromy - np.eye(10)) * (scale[None, :] / scale[:, None])
        try:
            dz = np.linalg.solve(jac, -r)
        except np.linalg.LinAlgError:
            break
        last_step = float(np.max(np.abs(dz)))
        y = y + dz * scale
    mu = floquet_multipliers(fl.monodromy) if fl.monodromy is not None else None
    return PeriodicOrbit(y, n_periods, False, "newton_not_converged", max_iter, res, fl.monodromy, mu,
                         integrations=n_int)


def monodromy_fd(p: np.ndarray, curve: np.ndarray, y0: np.ndarray, n_periods: int = 1,
                 rel_step: float = 1e-6) -> np.ndarray:
    """Central finite-difference monodromy (events re-located in every run): a cross-check only."""
    scale = state_scale(p)
    m = np.empty((10, 10))
    for j in range(10):
        dy = np.zeros(10)
        dy[j] = rel_step * scale[j]
        fp = flow(p, curve, y0 + dy, n_periods, variational=False)
        fm = flow(p, curve, y0 - dy, n_periods, variational=False)
        m[:, j] = (fp.y_end - fm.y_end) / (2 * dy[j])
    return m


# --- orbit metrics on the dense output ---------------------------------------

GL_X = np.array([0.5 - np.sqrt(15) / 10, 0.5, 0.5 + np.sqrt(15) / 10])
GL_W = np.array([5 / 18, 8 / 18, 5 / 18])
SUB = np.linspace(0.0, 1.0, 9)
# state combinations whose extrema are located on the continuous extension: δ, x_p, y_p
COMB = {"delta_m": np.array([0.0, 1.0, 0.0, -1.0, 1.0]), "x_p_m": np.array([1.0, 0, 0, 0, 0]),
        "y_p_m": np.array([0.0, 1.0, 0, 0, 0])}


def orbit_metrics(p: np.ndarray, curve: np.ndarray, y0: np.ndarray, n_periods: int,
                  n_harmonics: int = 4) -> dict:
    """Mean, min and max of δ, f(δ), W, x_p, y_p and harmonic amplitudes of δ over one orbit.

    The orbit is integrated once more (state only) with every step recorded;
    means and Fourier coefficients by 3-point Gauss–Legendre quadrature on
    each step's continuous extension; extrema of δ, x_p, y_p where their rate
    (a combination of velocity states) changes sign, located by bisection on
    the continuous extension; extrema of W on 9 samples per step, both ends
    included (W jumps at breakpoints and events). Harmonic amplitudes are
    returned at mesh orders j/n, j = 1 … n_harmonics·n (key
    ``delta_harmonic_amp_m``: list, entry j−1 at order j/n).
    """
    fl = flow(p, curve, y0, n_periods, variational=False, record=True)
    if fl.status != kernel.STATUS_OK:
        return {"metrics_status": f"integration status {fl.status}"}
    rt, rh, ry, rk, rd = fl.records
    n_rec = rt.shape[0]
    span = n_periods * p[P_TMESH]
    out = {}
    # quadrature samples
    gt, gy, gw = (np.empty((n_rec, 3)), np.empty((n_rec, 3, 10)), np.empty((n_rec, 3, kernel.N_WORK)))
    var.sample_records(p, curve, driver.per_pair_arg(p), driver.friction_arg(p), rt, rh, ry, rk, rd, n_rec, GL_X, gt, gy, gw)
    wq = rh[:, None] * GL_W[None, :] / span
    st, sy, sw = (np.empty((n_rec, SUB.size)), np.empty((n_rec, SUB.size, 10)),
                  np.empty((n_rec, SUB.size, kernel.N_WORK)))
    var.sample_records(p, curve, driver.per_pair_arg(p), driver.friction_arg(p), rt, rh, ry, rk, rd, n_rec, SUB, st, sy, sw)
    delta_q = gw[:, :, 0]
    quantities = {"delta_m": (delta_q, sw[:, :, 0]), "f_delta_m": (gw[:, :, 2], sw[:, :, 2]),
                  "W_N": (gw[:, :, 4] + gw[:, :, 5], sw[:, :, 4] + sw[:, :, 5]),
                  "x_p_m": (gy[:, :, 0], sy[:, :, 0]), "y_p_m": (gy[:, :, 1], sy[:, :, 1])}
    for name, (q_gl, q_sub) in quantities.items():
        out[f"{name}_mean"] = float(np.sum(wq * q_gl))
        out[f"{name}_min"] = float(q_sub.min())
        out[f"{name}_max"] = float(q_sub.max())
    # exact extrema of state combinations: rate sign changes between sub-samples
    for name, comb in COMB.items():
        rate = np.einsum("kmi,i->km", sy[:, :, 5:10], comb)
        lo_v, hi_v = out[f"{name}_min"], out[f"{name}_max"]
        ks, ms = np.nonzero(np.sign(rate[:, :-1]) * np.sign(rate[:, 1:]) < 0)
        for k, m in zip(ks, ms):
            _, val = var.refine_extremum(p, ry, rh, rk, int(k), SUB[m], SUB[m + 1], comb)
            lo_v, hi_v = min(lo_v, val), max(hi_v, val)
        out[f"{name}_min"], out[f"{name}_max"] = float(lo_v), float(hi_v)
    # f(δ) is non-decreasing in δ (Eq. 7), so its extrema are those of δ mapped through it (the per-pair
    # model's is not a function of δ alone: the pairs' separations decide the contact; its samples stand)
    b = p[P_B]
    pp = driver.per_pair_arg(p)
    if pp is None:
        out["f_delta_m_min"] = float(kernel_dead_zone(out["delta_m_min"], b))
        out["f_delta_m_max"] = float(kernel_dead_zone(out["delta_m_max"], b))
    out["delta_m_p2p"] = out["delta_m_max"] - out["delta_m_min"]
    # harmonics of δ at orders j/n of the mesh frequency
    j = np.arange(1, n_harmonics * n_periods + 1)
    phase = 2.0 * np.pi * gt[:, :, None] * j[None, None, :] / span
    c = np.sum(wq[:, :, None] * delta_q[:, :, None] * np.exp(-1j * phase), axis=(0, 1))
    out["delta_harmonic_amp_m"] = (2.0 * np.abs(c)).tolist()
    modes = rd[:, 4].astype(np.int64)
    if pp is not None:  # each pair's contact bits: any drive (1), any back (-1), all apart (0)
        bits = modes & pk.CONTACT_MASK
        modes = np.where(bits & 5, 1, np.where(bits & 10, -1, 0))
    out["frac_teeth_apart"] = float(np.sum(rh[modes == 0]) / span)
    out["frac_back_contact"] = float(np.sum(rh[modes == -1]) / span)
    out["n_events"] = fl.n_events
    out["min_event_speed_m_per_s"] = fl.min_event_speed_m_per_s
    out["metrics_status"] = "ok"
    return out


def kernel_dead_zone(delta_m: float, b_m: float) -> float:
    """f(δ) of Eq. (7) for a scalar (drive side above b, back side below −b)."""
    if delta_m >= b_m:
        return delta_m - b_m
    if delta_m <= -b_m:
        return delta_m + b_m
    return 0.0


def grazing_gap(p: np.ndarray, curve: np.ndarray, y0: np.ndarray, n_periods: int) -> float:
    """Signed distance of δ's extrema from the contact boundaries: the grazing test function.

    For every local extremum δ* of δ over the orbit, d = δ* − b at minima in
    drive contact (positive while the teeth stay in contact) and likewise for
    the other boundary/extremum pairs; returns the d of smallest |d| with sign
    (+) when the extremum stays on its side and (−) when the orbit crosses.
    A sign change along a branch is a grazing bifurcation (di Bernardo et al.
    2008, ch. 7): a contact-loss (or back-contact) interval is born. The per-pair
    model's boundaries are each pair's (:func:`_grazing_gap_per_pair`).
    """
    fl = flow(p, curve, y0, n_periods, variational=False, record=True)
    rt, rh, ry, rk, rd = fl.records
    n_rec = rt.shape[0]
    st, sy, sw = (np.empty((n_rec, SUB.size)), np.empty((n_rec, SUB.size, 10)),
                  np.empty((n_rec, SUB.size, kernel.N_WORK)))
    pp = driver.per_pair_arg(p)
    var.sample_records(p, curve, pp, driver.friction_arg(p), rt, rh, ry, rk, rd, n_rec, SUB, st, sy, sw)
    if pp is not None:
        return _grazing_gap_per_pair(p, rd, st, sw)
    b = p[P_B]
    comb = COMB["delta_m"]
    rate = np.einsum("kmi,i->km", sy[:, :, 5:10], comb)
    ks, ms = np.nonzero(np.sign(rate[:, :-1]) * np.sign(rate[:, 1:]) < 0)
    best = np.inf
    for k, m in zip(ks, ms):
        _, d = var.refine_extremum(p, ry, rh, rk, int(k), SUB[m], SUB[m + 1], comb)
        is_min = rate[k, m] < 0
        # distance to the boundary the extremum approaches
        # + while the extremum stays on its side of the nearest boundary, − once it crossed
        if is_min:
            cands = [d - b if d > 0 else d + b]
        else:
            cands = [b - d if d > 0 else -b - d]
        for g in cands:
            if abs(g) < abs(best):
                best = g
    return float(best)


def _grazing_gap_per_pair(p: np.ndarray, rec_disc: np.ndarray, st: np.ndarray, sw: np.ndarray) -> float:
    """:func:`grazing_gap` of the per-pair model from the sampled steps (times st, mesh quantities sw).

    Every pair has two boundary functions, h = δ − (b + g) (drive) and δ + (b + g) (back side), g its
    separation. Along each pair's samples (a pair is a tooth: period index minus its slot's offset), the
    local extrema of each h, refined by the parabola through the sample and its neighbours, give
    d = h* at minima and −h* at maxima: positive while the extremum stays on its side, negative once the
    orbit crosses. Returns the d of smallest |d| (inf without extrema).
    """
    b = p[P_B]
    nper = np.repeat(rec_disc[:, 0], st.shape[1])
    t = st.ravel()
    delta = sw[:, :, 0].ravel()
    off_b = sw[:, :, pk.W_OFF_B].ravel()
    best = np.inf
    for g_col, tooth in ((pk.W_G_A, nper), (pk.W_G_B, nper - off_b)):
        g = sw[:, :, g_col].ravel()
        keep = np.isfinite(g) if g_col == pk.W_G_A else (off_b != 0) & np.isfinite(g)
        for k in np.unique(tooth[keep]):
            sel = keep & (tooth == k)
            order = np.argsort(t[sel], kind="stable")
            tt, dd, gg = t[sel][order], delta[sel][order], g[sel][order]
            uniq = np.r_[True, np.diff(tt) > 0]  # steps share their end samples
            tt, dd, gg = tt[uniq], dd[uniq], gg[uniq]
            for h in (dd - (b + gg), dd + (b + gg)):
                if h.size < 3:
                    continue
                dh = np.diff(h)
                for i in np.flatnonzero(dh[:-1] * dh[1:] < 0) + 1:
                    c = h[i - 1] - 2.0 * h[i] + h[i + 1]
                    x = 0.5 * (h[i - 1] - h[i + 1]) / c if c != 0.0 else 0.0
                    v = h[i] - 0.25 * (h[i - 1] - h[i + 1]) * x
                    d = v if dh[i - 1] < 0 else -v
                    if abs(d) < abs(best):
                        best = d
    return float(best)
