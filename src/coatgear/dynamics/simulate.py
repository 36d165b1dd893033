"""Public entry of the dynamics stage: from a stiffness table to a response table."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..geometry import MeshGeometry
from ..stiffness.table import validate_table
from . import driver, kernel
from . import pair_kernel as pk
from .params import (
    N_STATE, STATE_NAMES, DynamicsParams, SolverSettings, mesh_period_s, pack,
)

_STATUS_TEXT = {
    kernel.STATUS_NAN: "the state became NaN/inf",
    kernel.STATUS_DELTA: "|delta| exceeded max_abs_delta_m",
    kernel.STATUS_UNDERFLOW: "the step size fell below 1e-12 mesh periods",
    kernel.STATUS_MAX_STEPS: "the step budget max_steps was exhausted",
}

RESPONSE_UNITS = {
    "t_s": "s", "mesh_phase": "1", "delta_m": "m (DTE, Eq. 8)", "delta_dot_m_per_s": "m/s",
    "f_delta_m": "m (elastic mesh deflection f(delta), Eq. 7)", "e_m": "m (STE, Eq. 9)",
    "W_pair0_N": "N", "W_pair1_N": "N", "W_N": "N (total normal mesh force)",
    "F_fric_N": "N (friction on the pinion along x)", "k_mesh_N_per_m": "N/m",
    "M_fric_pinion_Nm": "N*m (friction moment on the pinion, positive along its rotation)",
    "M_fric_gear_Nm": "N*m (friction moment on the gear, positive along its rotation)",
    "n_pairs": "1", "contact_state": "1 (1 drive, 0 apart, -1 back side)",
}
#: the per-pair model's response adds these (pair −1: the next pair, touching before s_start on a tip edge)
PER_PAIR_UNITS = {
    "W_pairm1_N": "N", "g_pair0_m": "m (no-load separation of pair 0)", "g_pair1_m": "m (NaN: out of reach)",
    "g_pairm1_m": "m (NaN: out of reach)", "contact_pair0": "1 (1 drive, 0 apart, -1 back side)",
    "contact_pair1": "1", "contact_pairm1": "1", "n_pairs_contact": "1 (pairs in contact)",
}


class DynamicsError(RuntimeError):
    """A run that diverged or could not finish; the message names the case."""


@dataclass(frozen=True)
class RunStats:
    accepted_steps: int
    rejected_steps: int
    rhs_evaluations: int
    backlash_events: int

    def as_dict(self) -> dict:
        return {"accepted_steps": self.accepted_steps, "rejected_steps": self.rejected_steps,
                "rhs_evaluations": self.rhs_evaluations, "backlash_events": self.backlash_events}


def default_span_mesh_periods(geom: MeshGeometry, params: DynamicsParams) -> int:
    """The paper's span 100π/ω_p in whole mesh periods (800 for z_p = 16)."""
    t_span = 100.0 * np.pi / params.speed_pinion_rad_per_s
    return int(round(t_span / mesh_period_s(geom, params)))


def static_initial_state(p: np.ndarray, k_mean_N_per_m: float, params: DynamicsParams) -> np.ndarray:
    """Static-equilibrium estimate: supports carry W₀ = T_p/r_bp, mesh deflects W₀/k_mm."""
    from .params import P_RBP, P_EA, P_PHE
    w0 = params.torque_pinion_Nm / p[P_RBP]
    y0 = np.zeros(N_STATE)
    y0[1] = -w0 / params.support_stiffness_N_per_m
    y0[3] = w0 / params.support_stiffness_N_per_m
    delta0 = params.backlash_half_m + w0 / k_mean_N_per_m
    y0[4] = delta0 - y0[1] + y0[3] + p[P_EA] * np.sin(p[P_PHE])
    return y0


def run_kernel(p, curve, y0, n_periods, samples_per_period, max_steps):
    """Call the numba integrator; returns (status, states, modes, stats, t_reached).

    ``y0`` and the returned states are physical (u, u̇); the conversion to the
    kernel's v = u − e(t) happens here.
    """
    status, states, modes, stats, t_reached, _, _ = run_kernel_stats(p, curve, y0, n_periods, samples_per_period,
                                                                     max_steps, None)
    return status, states, modes, stats, t_reached


def run_kernel_stats(p, curve, y0, n_periods, samples_per_period, max_steps, stats_from_period):
    """:func:`run_kernel` plus the exact per-period statistics and the Poincaré states.

    Returns (status, states, modes, stats, t_reached, period_stats, section):
    ``period_stats`` (n_periods, kernel.N_PCOL), NaN rows before
    ``stats_from_period`` (None: no statistics, an empty array), ``section``
    the physical states at t = k·T_m, k = 0 … n_periods.
    """
    if p[kernel.P_PHI0] != 0.0:
        raise ValueError("the per-period statistics need the mesh phase 0 at t = 0")
    t_mesh = p[kernel.P_TMESH]
    n_out = n_periods * samples_per_period + 1
    dt_out = t_mesh / samples_per_period
    states = np.zeros((n_out, N_STATE))
    modes = np.zeros(n_out, dtype=np.int8)
    counters = np.zeros(6)
    y0_kernel = np.empty(N_STATE)
    kernel.to_kernel_state(p, 0.0, np.ascontiguousarray(y0, dtype=float), y0_kernel)
    if stats_from_period is None:
        period_stats = np.empty((0, kernel.N_PCOL))
        section = np.empty((0, N_STATE))
        first = 1 << 62  # never reached: no statistics
    else:
        first = int(stats_from_period)
        if not 0 <= first < n_periods:
            raise ValueError(f"stats_from_period={stats_from_period}: needs 0 <= it < {n_periods}")
        period_stats = np.full((n_periods, kernel.N_PCOL), np.nan)
        period_stats[first:] = 0.0
        for sig in range(kernel.N_SIG):
            period_stats[first:, 4 * sig + kernel.ST_MIN] = np.inf
            period_stats[first:, 4 * sig + kernel.ST_MAX] = -np.inf
        section = np.full((n_periods + 1, N_STATE), np.nan)
    status = driver.integrate_stats(p, curve, y0_kernel, n_periods * t_mesh, dt_out, n_out, max_steps, states, modes,
                                    counters, first, period_stats, section)
    stats = RunStats(int(counters[0]), int(counters[1]), int(counters[2]), int(counters[3]))
    if status == kernel.STATUS_OK and int(counters[5]) != n_out:
        raise RuntimeError(f"coatgear internal error: {int(counters[5])} of {n_out} output samples written")
    kernel.from_kernel_state(p, np.arange(n_out) * dt_out, states)
    if section.shape[0]:
        if status == kernel.STATUS_OK and not np.all(np.isfinite(section)):
            raise RuntimeError("coatgear internal error: a mesh-period boundary was not a step end")
        # δ = y_p − y_g + v and δ̇ from the kernel state, before u = v + e(t) is restored
        delta = np.column_stack([section[:, 1] - section[:, 3] + section[:, 4],
                                 section[:, 6] - section[:, 8] + section[:, 9]])
        kernel.from_kernel_state(p, np.arange(n_periods + 1) * t_mesh, section)
        section = np.hstack([section, delta])
    return status, states, modes, stats, float(counters[4]), period_stats, section


def simulate(table: pd.DataFrame, geom: MeshGeometry, params: DynamicsParams = DynamicsParams(),
             solver: SolverSettings = SolverSettings(), case: str = "case",
             y0: np.ndarray | None = None) -> tuple[pd.DataFrame, dict]:
    """Integrate the 6-DOF model over whole mesh periods; return (response, metadata).

    ``y0`` (10 states) overrides ``solver.initial_state``, e.g. to continue a sweep
    from the previous point's final state. Without the exact per-period
    statistics; :func:`run` gives those too.
    """
    result = run(table, geom, params, solver, case=case, y0=y0, stats_from_period=None)
    return result.response, result.meta


#: The signals whose exact per-period statistics :func:`run` returns (response column names).
PERIOD_SIGNALS = ("x_p_m", "y_p_m", "x_g_m", "y_g_m", "delta_m", "x_p_dot_m_per_s", "y_p_dot_m_per_s",
                  "delta_dot_m_per_s", "f_delta_m", "W_N")
_SIGNAL_UNITS = {"x_p_m": "m", "y_p_m": "m", "x_g_m": "m", "y_g_m": "m", "delta_m": "m", "f_delta_m": "m",
                 "x_p_dot_m_per_s": "m/s", "y_p_dot_m_per_s": "m/s", "delta_dot_m_per_s": "m/s", "W_N": "N"}


def period_units() -> dict[str, str]:
    """Unit of every column of the per-period statistics table of :func:`run`."""
    units = {"n": "1 (mesh period index from t = 0)", "t_start_s": "s"}
    for name in PERIOD_SIGNALS:
        u = _SIGNAL_UNITS[name]
        units.update({f"{name}_min": u, f"{name}_max": u, f"{name}_integral": f"{u}*s",
                      f"{name}_sq_integral": f"({u})^2*s"})
    units.update({"t_apart_s": "s", "t_back_s": "s", "t_double_s": "s", "t_tracked_s": "s",
                  "backlash_events": "1"})
    return units


@dataclass(frozen=True)
class RunResult:
    """What one integration produces (see :func:`run`).

    ``response``: the sampled response table (None if not requested);
    ``periods``: exact statistics of every tracked mesh period, one row each
    (columns :func:`period_units`: per signal of :data:`PERIOD_SIGNALS` the min and
    max over the period on the dense output, ∫x dt and ∫x² dt over the period;
    the time with the teeth apart, in back contact, with two pairs in the zone);
    ``section``: the Poincaré section, the state at every t = n·T_m, n = 0 … N
    (columns as :func:`coatgear.analysis.poincare`); ``meta``: as :func:`simulate`.
    """

    response: pd.DataFrame | None
    periods: pd.DataFrame
    section: pd.DataFrame
    meta: dict


def run(table: pd.DataFrame, geom: MeshGeometry, params: DynamicsParams = DynamicsParams(),
        solver: SolverSettings = SolverSettings(), case: str = "case", y0: np.ndarray | None = None,
        stats_from_period: int | None = 0, keep_response: bool = True) -> RunResult:
    """Integrate like :func:`simulate` and return the exact per-period statistics too.

    ``stats_from_period``: first mesh period whose statistics are tracked (earlier
    rows of ``periods`` are absent); None tracks none (then ``periods`` and
    ``section`` are empty). Tracking costs extra time only in the tracked periods.
    ``keep_response=False`` skips the sampled response table (output one sample per
    mesh period internally): what a sweep point needs is in ``periods`` and
    ``section``. The trajectory does not depend on either option.
    """
    validate_table(table, f"case {case!r}: stiffness table", geom)
    p, curve = pack(geom, params, solver, table)
    k_mean = float(table["k_mesh_N_per_m"].mean())
    n_periods = solver.span_mesh_periods or default_span_mesh_periods(geom, params)
    n_per = solver.samples_per_mesh_period if keep_response else 1
    if y0 is None:
        y0 = static_initial_state(p, k_mean, params) if solver.initial_state == "static" else np.zeros(N_STATE)
    status, states, modes, stats, t_reached, pstats, section = run_kernel_stats(
        p, curve, y0, n_periods, n_per, solver.max_steps, stats_from_period)
    if status != kernel.STATUS_OK:
        raise DynamicsError(
            f"case {case!r}: integration stopped at t={t_reached:.6g} s of {n_periods * p[kernel.P_TMESH]:.6g} s: "
            f"{_STATUS_TEXT[status]} (rtol={solver.rtol}, max_abs_delta_m={p[kernel.P_DMAX]:.6g}"
            f"{'' if p[kernel.P_DMAX] == solver.max_abs_delta_m else ' (per_pair: b + the separation reach)'}, "
            f"accepted steps {stats.accepted_steps}, rejected {stats.rejected_steps})"
        )
    response = response_frame(p, curve, states, modes, n_per) if keep_response else None
    units = RESPONSE_UNITS if params.mesh_model == "paper" else {**RESPONSE_UNITS, **PER_PAIR_UNITS}
    meta = {
        "case": case, "stage": "dynamics", "params": params.as_dict(), "solver": solver.as_dict(),
        "span_mesh_periods": n_periods, "samples_per_mesh_period": n_per,
        "mesh_period_s": p[kernel.P_TMESH], "mesh_frequency_Hz": 1.0 / p[kernel.P_TMESH],
        "mesh_damping_N_s_per_m": p[kernel.P_CM], "k_mean_N_per_m": k_mean,
        "nominal_force_N": params.torque_pinion_Nm / geom.base_radius_pinion_m,
        "final_state": states[-1].tolist(), "stats": stats.as_dict(), "units": units,
    }
    if stats_from_period is not None:
        meta["stats_from_period"] = int(stats_from_period)
    return RunResult(response, periods_frame(pstats, p[kernel.P_TMESH], stats_from_period),
                     section_frame(section, p[kernel.P_TMESH]), meta)


def periods_frame(pstats: np.ndarray, t_mesh_s: float, first: int | None) -> pd.DataFrame:
    """The kernel's per-period statistics rows as a table (columns :func:`period_units`)."""
    first = 0 if first is None else int(first)
    rows = pstats[first:]
    n = np.arange(first, first + rows.shape[0], dtype=np.int64)
    cols = {"n": n, "t_start_s": n * t_mesh_s}
    names = (("_min", kernel.ST_MIN), ("_max", kernel.ST_MAX), ("_integral", kernel.ST_INT),
             ("_sq_integral", kernel.ST_INT2))
    for sig, name in enumerate(PERIOD_SIGNALS):
        for suffix, off in names:
            cols[name + suffix] = rows[:, 4 * sig + off]
    cols.update({"t_apart_s": rows[:, kernel.COL_T_APART], "t_back_s": rows[:, kernel.COL_T_BACK],
                 "t_double_s": rows[:, kernel.COL_T_DOUBLE], "t_tracked_s": rows[:, kernel.COL_T_TRACKED],
                 "backlash_events": rows[:, kernel.COL_EVENTS].astype(np.int64)})
    return pd.DataFrame(cols)


def section_frame(section: np.ndarray, t_mesh_s: float) -> pd.DataFrame:
    """Physical states at t = n·T_m as a Poincaré table (columns of analysis.poincare)."""
    n = np.arange(section.shape[0], dtype=np.int64)
    cols = {"n": n, "t_s": n * t_mesh_s}
    for b, (disp, vel) in (("x_p", (0, 5)), ("y_p", (1, 6)), ("x_g", (2, 7)), ("y_g", (3, 8)), ("u", (4, 9))):
        cols[STATE_NAMES[disp]] = section[:, disp]
        cols[STATE_NAMES[vel]] = section[:, vel]
    if section.shape[1] > N_STATE:  # δ and δ̇ (columns 10, 11, from run_kernel_stats)
        cols["delta_m"] = section[:, N_STATE]
        cols["delta_dot_m_per_s"] = section[:, N_STATE + 1]
    return pd.DataFrame(cols)


def response_frame(p, curve, states, modes, samples_per_period) -> pd.DataFrame:
    """States plus mesh quantities at each output sample, as the response table."""
    n_out = states.shape[0]
    idx = np.arange(n_out)
    t = idx * (p[kernel.P_TMESH] / samples_per_period)
    phase = (idx % samples_per_period) / samples_per_period
    derived = np.empty((n_out, kernel.N_WORK))
    pp = driver.per_pair_arg(p)
    kernel.mesh_outputs(p, curve, pp, driver.friction_arg(p), t, phase, states, modes, derived)
    s1 = p[kernel.P_SSTART] + (phase + 1.0) * p[kernel.P_PB]
    cols = {"t_s": t, "mesh_phase": phase}
    cols.update({name: states[:, i] for i, name in enumerate(STATE_NAMES)})
    per_pair = pp is not None
    w_pair1 = derived[:, 5]
    contact = modes.astype(np.int8)
    if per_pair:  # slot B is pair 1 or pair −1 (pair_kernel); modes are each pair's contact bits
        off_b = derived[:, pk.W_OFF_B]
        w_pair1 = np.where(off_b > 0, derived[:, 5], 0.0)
        bits = derived[:, pk.W_BITS].astype(np.int64)  # at a breakpoint: carried over to the interval it starts
        contact = np.where(bits & 5, 1, np.where(bits & 10, -1, 0)).astype(np.int8)
    cols.update({
        "delta_m": derived[:, 0], "delta_dot_m_per_s": derived[:, 1], "f_delta_m": derived[:, 2],
        "e_m": derived[:, 3], "W_pair0_N": derived[:, 4], "W_pair1_N": w_pair1,
        "W_N": derived[:, 4] + derived[:, 5], "F_fric_N": derived[:, 6], "k_mesh_N_per_m": derived[:, 7],
        "M_fric_pinion_Nm": derived[:, 9], "M_fric_gear_Nm": derived[:, 10],
        "n_pairs": np.where(s1 < p[kernel.P_SEND], 2, 1).astype(np.int8),
        "contact_state": contact,
    })
    if driver.friction_arg(p) is not None:  # a lubricated model: each pair's μ_s (signed as V_s; 0 out of contact)
        cols.update({"mu_pair0": derived[:, kernel.W_MU0], "mu_pair1": derived[:, kernel.W_MU1]})
    if per_pair:
        side = lambda b: np.where(b == pk.BITS_DRIVE, 1, np.where(b == pk.BITS_BACK, -1, 0)).astype(np.int8)
        c_a, c_b = side(bits & 3), side((bits >> 2) & 3)
        cols.update({
            "W_pairm1_N": np.where(off_b < 0, derived[:, 5], 0.0), "g_pair0_m": derived[:, pk.W_G_A],
            "g_pair1_m": np.where(off_b > 0, derived[:, pk.W_G_B], np.nan),
            "g_pairm1_m": np.where(off_b < 0, derived[:, pk.W_G_B], np.nan),
            "contact_pair0": c_a, "contact_pair1": np.where(off_b > 0, c_b, 0).astype(np.int8),
            "contact_pairm1": np.where(off_b < 0, c_b, 0).astype(np.int8),
            "n_pairs_contact": ((c_a != 0).astype(np.int8) + (c_b != 0)).astype(np.int8),
        })
        if "mu_pair1" in cols:  # slot B's μ by the pair it holds, as its W and contact columns
            cols["mu_pairm1"] = np.where(off_b < 0, cols["mu_pair1"], 0.0)
            cols["mu_pair1"] = np.where(off_b > 0, cols["mu_pair1"], 0.0)
    return pd.DataFrame(cols)
