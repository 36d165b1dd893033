"""Largest Lyapunov exponent by Benettin's two-trajectory method with renormalisation.

Benettin, Galgani, Giorgilli, Strelcyn (1980), Meccanica 15:9. A reference and a
perturbed trajectory are advanced together over intervals τ; after each interval
the separation d (in a scaled norm) is measured, ln(d/d₀) accumulated, and the
perturbed state pulled back to distance d₀ along the current separation. The
exponent is the accumulated log growth over the time after the transient.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from . import driver, kernel
from .params import N_STATE, P_ATOL_V, P_ATOL_X, P_TMESH


@dataclass(frozen=True)
class LyapunovResult:
    exponent_per_unit: float  # per unit of τ's time (per second if τ in s)
    exponent_per_interval: float
    log_growth: np.ndarray  # ln(d/d₀) of each renormalisation interval after the transient


def benettin(advance: Callable[[np.ndarray], np.ndarray], y0: np.ndarray, tau: float, n_intervals: int,
             scale: np.ndarray | None = None, d0: float = 1e-6, n_transient: int = 0) -> LyapunovResult:
    """Largest Lyapunov exponent of the flow advanced by ``advance`` (one step of length τ).

    ``scale`` divides each state component before taking the Euclidean norm (so
    displacements and velocities weigh alike); the first perturbation is along
    the fixed direction (1, 1, …)/√n, so the result is reproducible.
    """
    y = np.asarray(y0, dtype=float).copy()
    scale = np.ones_like(y) if scale is None else np.asarray(scale, dtype=float)
    direction = np.ones_like(y) / np.sqrt(y.size)
    z = y + d0 * direction * scale
    logs = np.empty(n_intervals)
    for i in range(n_transient + n_intervals):
        y_next, z_next = advance(y), advance(z)
        sep = (z_next - y_next) / scale
        d = float(np.sqrt(np.dot(sep, sep)))
        if not np.isfinite(d) or d == 0.0:
            raise FloatingPointError(f"benettin: separation became {d} after {i + 1} intervals")
        if i >= n_transient:
            logs[i - n_transient] = np.log(d / d0)
        y, z = y_next, y_next + (d0 / d) * sep * scale
    per_interval = float(np.mean(logs))
    return LyapunovResult(per_interval / tau, per_interval, logs)


def gear_advance(p: np.ndarray, curve: np.ndarray, max_steps: int):
    """advance(y) for the gear model: integrate one mesh period from a period boundary.

    ``y`` is in the kernel's coordinates (v = u − e(t), see :mod:`.kernel`).

    The model is T_m-periodic (stiffness, contact switching and e(t) = e_a
    sin(2π t/T_m + φ_e)), so every period can start at t = 0.
    """
    t_mesh = float(p[P_TMESH])
    states = np.empty((2, N_STATE))
    modes = np.empty(2, dtype=np.int8)
    counters = np.zeros(6)
    # integrate_stats with no tracked period is driver.integrate; called directly it is the
    # specialisation simulate() and run() already compiled into the cache
    no_stats, no_section = np.empty((0, kernel.N_PCOL)), np.empty((0, N_STATE))

    def advance(y: np.ndarray) -> np.ndarray:
        status = driver.integrate_stats(p, curve, np.ascontiguousarray(y), t_mesh, t_mesh, 2, max_steps, states, modes,
                                        counters, 1 << 62, no_stats, no_section)
        if status != kernel.STATUS_OK:
            raise FloatingPointError(f"gear_advance: integration status {status}")
        return states[1].copy()

    return advance


def gear_lyapunov(p: np.ndarray, curve: np.ndarray, y0: np.ndarray, n_periods: int, n_transient: int = 0,
                  d0_rel: float = 1e-5, max_steps: int = 10_000_000) -> LyapunovResult:
    """Largest Lyapunov exponent of the gear model, renormalised every mesh period.

    The norm scales displacements by their absolute tolerance scale and
    velocities by theirs (atol_x, atol_v of the packed parameters), so d₀ =
    d0_rel / rtol of those scales: far above the integration noise at the
    solver's tolerance, far below the amplitude of the motion.
    """
    scale = np.r_[np.full(5, p[P_ATOL_X]), np.full(5, p[P_ATOL_V])] / p[kernel.P_RTOL]
    y0_kernel = np.empty(N_STATE)  # kernel coordinates; e(t) is T_m-periodic, so they restart at t = 0
    kernel.to_kernel_state(p, 0.0, np.ascontiguousarray(y0, dtype=float), y0_kernel)
    return benettin(gear_advance(p, curve, max_steps), y0_kernel, float(p[P_TMESH]), n_periods, scale=scale,
                    d0=d0_rel, n_transient=n_transient)
