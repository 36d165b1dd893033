"""A case's metrics from its converged periodic orbit instead of the trimmed transient.

After the long run (:func:`coatgear.dynamics.simulate.run`) has settled onto a
period-n attractor (the periodicity labels of its Poincaré section, n ≤ 8), the
orbit is found by Newton shooting from the run's end state
(:func:`coatgear.dynamics.orbits.find_periodic_orbit`: P^n(y) − y = 0 with the
monodromy matrix from the variational equations; Seydel 2010, §7.3). One orbit,
n mesh periods from its phase-0 state, is then integrated by the same kernel as
the run, with the exact per-period statistics on the Dormand–Prince dense output
(:func:`coatgear.dynamics.driver.integrate_stats`): extrema located on the
continuous extension, means and RMS integrated exactly, contact fractions from
located event times. The metrics row is therefore that of one exact period of
the attractor — no transient left in the window, no output grid in the values.
The harmonic amplitudes of δ and x_p come from the DFT of the orbit sampled on a
fixed internal grid (:data:`ORBIT_SAMPLES_PER_PERIOD`, independent of the case's
``samples_per_mesh_period``), the record repeated once so that every harmonic
is a separate spectral line (the same peak search as the transient's record).

The Floquet multipliers (eigenvalues of the monodromy matrix) say how stable the
orbit is. A transient ends on an attractor, so an unstable orbit found from its
end state means something went wrong (Newton left the basin, or a bug): it is
reported and the transient statistics are kept. They are also kept when the
response is not period-n with n ≤ 8 (quasi-periodic, chaotic, unsettled) or when
Newton does not converge.

Numerical uncertainty of an orbit metric m (tolerance proportionality of the
adaptive method; Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.4): the orbit is
re-shot from the converged one at rtol/10 and rtol/100 (one period each: cheap).
With d₁ = |m(rtol) − m(rtol/10)|, d₂ = |m(rtol/10) − m(rtol/100)| and the observed
rate r = min(d₂/d₁, 0.9) per tenth of the tolerance, the error of m(rtol) extrapolated
geometrically is d₁ + d₂/(1 − r) (d₁ alone misses the error of the rtol/10 orbit), and

    u(m) = 3 · (d₁ + d₂/(1 − r)) + 1e-12·|m|      (1e-12 absolute for the contact fractions)

The factor 3 is Roache's safety factor for an error estimate whose order of
convergence is not established (Roache, *Verification and Validation in
Computational Science and Engineering*, 1998, §5.6): near contact loss it is not
(a located event or friction kink moves with the step sequence). The floor covers
metrics that agree to the last bits. Measured against an rtol 1e-11 orbit for the
three paper moduli at 0.4, 4.5 and 6.5 kHz (period-1 and period-2, with and without
contact loss): the actual error is 0.23–0.63 u, 0.33 u where the convergence is clean.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np
import pandas as pd

from .metrics import PERIODICITY_BASES, STAT_COLUMNS
from .summary import SPECTRAL_COLUMNS, analyse_run, spectral_metrics

#: Newton tolerance of the shooting: ‖P^n(y) − y‖∞ and the last step below this many
#: state scales (x_scale = max(W₀/k_mean, b, 0.1 µm) for displacements, × ω_e for velocities;
#: 1e-13 m and 1e-13 m × ω_e at the paper's point, a hundredth of the solver's atol at rtol 1e-6).
NEWTON_TOL = 1e-8
NEWTON_MAX_ITER = 12
#: Longest period shot for (as the periodicity labels: period-1 … period-8).
MAX_PERIOD = 8
#: Internal sampling of the orbit for its harmonic amplitudes (the case's output grid plays no part).
#: Aliasing error on the paper's point, against 8192: 1e-9 relative on δ's, 2e-8 on x_p's third harmonic
#: (5e-7 and 1e-5 at 512; a 64-sample record's δ h1 is 4e-4 off).
ORBIT_SAMPLES_PER_PERIOD = 2048
#: Largest distance of the orbit's phase-0 (δ, δ̇) from the run's end state, relative to the
#: run's p2p of δ (and 2π f_m times it for δ̇): beyond it Newton went to another orbit than the attractor.
SAME_ATTRACTOR_REL = 1e-2
#: Tolerance factors of the uncertainty orbits (see the module docstring).
RTOL_FACTORS = (0.1, 0.01)
#: Largest convergence rate per tenth of the tolerance assumed (a slower or no observed convergence counts as this).
MAX_RATE = 0.9
#: Factor on the extrapolated error (Roache's for an estimate whose order of convergence is not established).
SAFETY_FACTOR = 3.0
ROUNDOFF_REL = 1e-12
FRACTION_FLOOR = 1e-12

#: Metrics the orbit replaces: statistics of every signal, force ratios, contact fractions, spectral columns.
ORBIT_METRICS = tuple(f"{c}_{s}" for c in STAT_COLUMNS for s in ("mean", "min", "max", "p2p", "rms")) + (
    "dynamic_factor", "W_mean_over_nominal", "frac_teeth_apart", "frac_back_contact",
    "frac_double_contact") + SPECTRAL_COLUMNS
N_MULTIPLIERS = 10
SOURCE_ORBIT, SOURCE_TRANSIENT = "orbit", "transient"


@dataclass
class OrbitAnalysis:
    """What the orbit step decided for one case.

    ``source`` is ``"orbit"`` or ``"transient"`` and ``reason`` says why in one
    sentence; with the orbit, ``metrics`` (values of :data:`ORBIT_METRICS`) and
    ``uncertainty`` (metric → u, its unit) replace the transient's. ``columns`` are
    the orbit columns of the metrics table, filled in either case (NaN / "" where no
    orbit converged). ``suspicious`` is True for an unstable orbit from a settled run.
    """

    source: str
    reason: str
    columns: dict
    metrics: dict = field(default_factory=dict)
    uncertainty: dict = field(default_factory=dict)
    suspicious: bool = False
    integrations: int = 0  # variational n-period integrations spent (Newton, all tolerances)


def steady_period(row: dict) -> tuple[int, str]:
    """The period n of the run's steady response from its periodicity labels, or (0, why not).

    δ, x_p and y_p must each be labelled ``period-k``; n is the least common multiple
    (in practice they agree), and must not exceed :data:`MAX_PERIOD`.
    """
    periods = []
    for base in PERIODICITY_BASES:
        label = str(row.get(f"{base}_periodicity", ""))
        k = int(label.removeprefix("period-")) if label.removeprefix("period-").isdigit() else 0
        if k <= 0:
            return 0, f"the run's {base} Poincaré section is {label!r}, not period-n with n <= {MAX_PERIOD}"
        periods.append(k)
    n = math.lcm(*periods)
    if n > MAX_PERIOD:
        return 0, f"the run's periods {periods} give n = {n} > {MAX_PERIOD}"
    return n, ""


def empty_columns() -> dict:
    """The orbit columns when no orbit converged."""
    cols = {"metrics_source": SOURCE_TRANSIENT, "metrics_source_reason": "", "orbit_period": 0,
            "orbit_newton_iterations": -1, "orbit_residual": np.nan, "orbit_stability": "",
            "floquet_mu_abs_max": np.nan}
    for i in range(1, N_MULTIPLIERS + 1):
        cols[f"floquet_mu_{i}_re"] = np.nan
        cols[f"floquet_mu_{i}_im"] = np.nan
    return cols


def _orbit_columns(orb) -> dict:
    cols = empty_columns()
    cols.update(orbit_period=int(orb.n_periods), orbit_newton_iterations=int(orb.iterations),
                orbit_residual=float(orb.residual))
    if orb.converged:  # the multipliers of a point that is not an orbit would mean nothing
        mu = np.asarray(orb.multipliers)
        cols.update(orbit_stability=orb.stability, floquet_mu_abs_max=float(np.max(np.abs(mu))))
        for i, m in enumerate(mu[:N_MULTIPLIERS], start=1):
            cols[f"floquet_mu_{i}_re"] = float(m.real)
            cols[f"floquet_mu_{i}_im"] = float(m.imag)
    return cols


def orbit_statistics(p: np.ndarray, curve: np.ndarray, y0_physical: np.ndarray, n_periods: int,
                     nominal_force_N: float, max_steps: int, spectral: bool = True) -> dict:
    """Values of :data:`ORBIT_METRICS` over one orbit of n mesh periods from its phase-0 state.

    Integrated by :func:`coatgear.dynamics.simulate.run_kernel_stats` with every period
    tracked (exact statistics on the dense output, :func:`~coatgear.analysis.analyse_run`
    over the n periods); spectral columns from the orbit sampled at
    :data:`ORBIT_SAMPLES_PER_PERIOD`, repeated once (2n whole periods: exact bins);
    without ``spectral`` those are left out (and not sampled).
    """
    from ..dynamics.kernel import P_TMESH, STATUS_OK
    from ..dynamics.simulate import periods_frame, response_frame, run_kernel_stats, section_frame

    spp = ORBIT_SAMPLES_PER_PERIOD if spectral else 1
    status, states, modes, _, _, pstats, section = run_kernel_stats(p, curve, y0_physical, n_periods, spp,
                                                                    max_steps, 0)
    if status != STATUS_OK:
        raise FloatingPointError(f"the orbit's integration stopped (kernel status {status})")
    t_mesh = p[P_TMESH]
    row = analyse_run(periods_frame(pstats, t_mesh, 0), section_frame(section, t_mesh), 1.0 / t_mesh,
                      nominal_force_N, 0, n_periods)
    if not spectral:
        return {k: row[k] for k in ORBIT_METRICS if k not in SPECTRAL_COLUMNS}
    one = response_frame(p, curve, states[:-1], modes[:-1], spp)[["delta_m", "x_p_m"]]
    twice = pd.concat([one, one], ignore_index=True)
    twice.insert(0, "t_s", np.arange(len(twice)) * (t_mesh / spp))
    row.update(spectral_metrics(twice, 2 * n_periods, 1.0 / t_mesh))
    return {k: row[k] for k in ORBIT_METRICS}


def _shoot(table, geom, params, solver, y_guess_physical, n_periods):
    from ..dynamics import orbits as ob
    from ..dynamics.params import pack

    p, curve = pack(geom, params, solver, table)
    orb = ob.find_periodic_orbit(p, curve, ob.to_kernel(p, y_guess_physical), n_periods, tol=NEWTON_TOL,
                                 max_iter=NEWTON_MAX_ITER, max_steps=solver.max_steps)
    return p, curve, orb


def orbit_uncertainty(values: dict[str, list[float]]) -> dict[str, float]:
    """u per metric from its values at rtol, rtol/10, rtol/100 (formula in the module docstring)."""
    out = {}
    for key, (m1, m10, m100) in values.items():
        floor = FRACTION_FLOOR if key.startswith("frac_") else ROUNDOFF_REL * abs(m1)
        d1, d10 = abs(m1 - m10), abs(m10 - m100)
        rate = min(d10 / d1, MAX_RATE) if d1 > 0 else MAX_RATE
        out[key] = SAFETY_FACTOR * (d1 + d10 / (1.0 - rate)) + floor
    return out


def case_orbit(table, geom, params, solver, end_state_physical: np.ndarray, transient_row: dict,
               nominal_force_N: float) -> OrbitAnalysis:
    """Shoot the period-n orbit from a run's end state and, if it holds, its metrics and uncertainty.

    ``table``, ``geom``, ``params``, ``solver`` as for :func:`coatgear.dynamics.simulate.run`;
    ``end_state_physical`` the run's state at its last mesh-period boundary (physical
    u, u̇; ``meta["final_state"]``); ``transient_row`` its metrics row
    (:func:`~coatgear.analysis.analyse_run`: its periodicity labels give n, its p2p of δ
    the scale of the same-attractor check). Never raises for a failed orbit: the result says ``"transient"``
    and why.
    """
    n, why = steady_period(transient_row)
    if n == 0:
        out = OrbitAnalysis(SOURCE_TRANSIENT, why, empty_columns())
        out.columns["metrics_source_reason"] = why
        return out
    from ..dynamics.kernel import P_TMESH

    y_end = np.asarray(end_state_physical, dtype=float)
    p, curve, orb = _shoot(table, geom, params, solver, y_end, n)
    cols = _orbit_columns(orb)
    spent = orb.integrations

    def fallback(reason: str, suspicious: bool = False) -> OrbitAnalysis:
        cols.update(metrics_source=SOURCE_TRANSIENT, metrics_source_reason=reason)
        return OrbitAnalysis(SOURCE_TRANSIENT, reason, cols, suspicious=suspicious, integrations=spent)

    if not orb.converged:
        return fallback(f"Newton shooting for the period-{n} orbit did not converge ({orb.status}, scaled "
                        f"residual {orb.residual:.3g} after {orb.iterations} iterations, tolerance {NEWTON_TOL:g})")
    mu_max = cols["floquet_mu_abs_max"]
    if orb.stability == "unstable":
        return fallback(f"the period-{n} orbit found from the run's end state is unstable (|mu|max = {mu_max:.6g}): "
                        "a settled run ends on an attractor, so this is a bug or Newton left the attractor",
                        suspicious=True)
    if orb.stability != "stable":
        return fallback(f"the period-{n} orbit is {orb.stability} (|mu|max = {mu_max:.6g}): too close to a "
                        "bifurcation for one orbit to stand for the response")
    y_orb = orb.physical_state(p)
    # same attractor: the orbit's (δ, δ̇) at phase 0 against the run's end, relative to the run's p2p
    gap = [abs((y_orb[1] - y_orb[3] + y_orb[4]) - (y_end[1] - y_end[3] + y_end[4])),
           abs((y_orb[6] - y_orb[8] + y_orb[9]) - (y_end[6] - y_end[8] + y_end[9]))]
    # δ̇'s scale: the rate of a mesh-frequency oscillation of that p2p (2π f_m · p2p)
    p2p = float(transient_row["delta_m_p2p"])
    scale = [p2p, 2.0 * np.pi / p[P_TMESH] * p2p]
    rel = max(g / s if s > 0 else (0.0 if g == 0 else np.inf) for g, s in zip(gap, scale))
    if not rel <= SAME_ATTRACTOR_REL:
        return fallback(f"the period-{n} orbit lies {rel:.3g} p2p from the run's end state: Newton went to "
                        "another orbit than the run's attractor")
    try:
        values = {k: [v] for k, v in orbit_statistics(p, curve, y_orb, n, nominal_force_N,
                                                      solver.max_steps).items()}
        for factor in RTOL_FACTORS:
            fine = replace(solver, rtol=solver.rtol * factor)
            p_f, curve_f, orb_f = _shoot(table, geom, params, fine, y_orb, n)
            spent += orb_f.integrations
            if not orb_f.converged:
                return fallback(f"the period-{n} orbit converged at rtol {solver.rtol:g} but not at "
                                f"{fine.rtol:g} ({orb_f.status}): no uncertainty for it")
            for k, v in orbit_statistics(p_f, curve_f, orb_f.physical_state(p_f), n, nominal_force_N,
                                         fine.max_steps, spectral=False).items():
                values[k].append(v)
    except FloatingPointError as exc:
        return fallback(f"the period-{n} orbit could not be integrated: {exc}")
    metrics = {k: v[0] for k, v in values.items()}
    uncertainty = orbit_uncertainty({k: v for k, v in values.items() if k not in SPECTRAL_COLUMNS})
    reason = (f"stable period-{n} orbit, Newton converged in {orb.iterations} iterations (scaled residual "
              f"{orb.residual:.2g} < {NEWTON_TOL:g}), |mu|max = {mu_max:.6g}")
    cols.update(metrics_source=SOURCE_ORBIT, metrics_source_reason=reason)
    return OrbitAnalysis(SOURCE_ORBIT, reason, cols, metrics, uncertainty, integrations=spent)


__all__ = ["OrbitAnalysis", "case_orbit", "orbit_statistics", "orbit_uncertainty", "steady_period",
           "empty_columns", "ORBIT_METRICS", "NEWTON_TOL", "MAX_PERIOD"]
