"""Plain-Python reference of the same equations for scipy's ``solve_ivp``.

Written independently of the numba kernel (from docs/model.md, Eqs. M1–M5) so
the two can check each other: the tests compare them on the full nonlinear case
and the benchmark times scipy's RK45 against the kernel. Breakpoints (contact
entry/exit, pitch point) split the integration into smooth segments; backlash
boundaries are terminal events of ``solve_ivp``.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline

from coatgear.geometry import MeshGeometry
from coatgear.dynamics.params import DynamicsParams, mesh_damping_N_s_per_m, mesh_period_s


class ReferenceModel:
    """The 6-DOF model with a Python right-hand side."""

    def __init__(self, table, geom: MeshGeometry, params: DynamicsParams):
        self.g, self.prm = geom, params
        n_phase = len(table)
        k0 = table["k_pair0_N_per_m"].to_numpy(float)
        k1 = table["k_pair1_N_per_m"].to_numpy(float)
        m = int(np.count_nonzero(table["n_pairs"].to_numpy() >= 2))
        ds = geom.base_pitch_m / n_phase
        # one spline per contact zone, extrapolated to the zone's ends (docs/model.md §3)
        self.splines = [
            CubicSpline(geom.s_start_m + ds * np.arange(m), k0[:m], bc_type="not-a-knot"),
            CubicSpline(geom.s_start_m + ds * np.arange(m, n_phase), k0[m:], bc_type="not-a-knot"),
            CubicSpline(geom.s_start_m + geom.base_pitch_m + ds * np.arange(m), k1[:m], bc_type="not-a-knot"),
        ]
        self.t_mesh = mesh_period_s(geom, params)
        self.c_mesh = mesh_damping_N_s_per_m(float(table["k_mesh_N_per_m"].mean()), geom, params)
        self.rhs_calls = 0

    def k_pair(self, zone, s):
        return float(self.splines[zone](s))

    def breakpoints(self, t_end):
        """Times of contact entry/exit and pitch-point passage up to t_end."""
        g = self.g
        phases = {0.0, (g.s_end_m - g.s_start_m) / g.base_pitch_m - 1.0,
                  ((g.s_pitch_m - g.s_start_m) / g.base_pitch_m) % 1.0}
        n = int(np.ceil(t_end / self.t_mesh)) + 1
        times = sorted({(k + ph) * self.t_mesh for k in range(n) for ph in phases})
        return [t for t in times if 0.0 < t < t_end] + [t_end]

    def rhs(self, t, y, mode, period, in1, lam):
        """dy/dt with the discrete state (mode, pairs in contact, λ) held fixed."""
        self.rhs_calls += 1
        g, q = self.g, self.prm
        xp, yp, xg, yg, u, vxp, vyp, vxg, vyg, vu = y
        we = 2 * np.pi / self.t_mesh
        e = q.ste_amplitude_m * np.sin(we * t + q.ste_phase_rad)
        edot = q.ste_amplitude_m * we * np.cos(we * t + q.ste_phase_rad)
        delta = yp - yg + u - e
        ddot = vyp - vyg + vu - edot
        phase = t / self.t_mesh - period
        s = [g.s_start_m + (phase + j) * g.base_pitch_m for j in (0, 1)]
        k = [self.k_pair(0 if in1 else 1, s[0]), self.k_pair(2, s[1]) if in1 else 0.0]
        km = k[0] + k[1]
        b = q.backlash_half_m
        f = {1: delta - b, 0: 0.0, -1: delta + b}[mode]
        w_total = km * f + self.c_mesh * ddot if mode != 0 else 0.0
        w = [w_total * k[0] / km, w_total * k[1] / km]
        # friction on the compressive normal force only (drive: W, back flanks: −W)
        normal = [max(mode * wj, 0.0) for wj in w]
        mu = q.friction_coefficient
        fric = sum(mu * lam[j] * normal[j] for j in (0, 1))
        rbp, rbg = g.base_radius_pinion_m, g.base_radius_gear_m
        ip, ig = q.inertia_pinion_kg_m2, q.inertia_gear_kg_m2
        # θ_p, θ_g equations combined into u = r_bp θ_p − r_bg θ_g
        acc_p = (q.torque_pinion_Nm - rbp * w_total + sum(mu * lam[j] * normal[j] * s[j] for j in (0, 1))) / ip
        acc_g = (rbg * w_total - q.torque_gear_Nm
                 - sum(mu * lam[j] * normal[j] * (g.loa_length_m - s[j]) for j in (0, 1))) / ig
        kb, cb, mp, mg = q.support_stiffness_N_per_m, q.support_damping_N_s_per_m, q.mass_pinion_kg, q.mass_gear_kg
        return np.array([
            vxp, vyp, vxg, vyg, vu,
            (fric - cb * vxp - kb * xp) / mp,
            (-w_total - cb * vyp - kb * yp) / mp,
            (-fric - cb * vxg - kb * xg) / mg,
            (w_total - cb * vyg - kb * yg) / mg,
            rbp * acc_p - rbg * acc_g,
        ])

    def discrete_state(self, t_mid):
        g = self.g
        period = np.floor(t_mid / self.t_mesh)
        phase = t_mid / self.t_mesh - period
        s0 = g.s_start_m + phase * g.base_pitch_m
        s1 = s0 + g.base_pitch_m
        lam = [1.0 if s0 < g.s_pitch_m else -1.0, 1.0 if s1 < g.s_pitch_m else -1.0]
        return period, s1 < g.s_end_m, lam

    def mode_of(self, t, y):
        d = y[1] - y[3] + y[4] - self.prm.ste_amplitude_m * np.sin(2 * np.pi / self.t_mesh * t + self.prm.ste_phase_rad)
        b = self.prm.backlash_half_m
        return 1 if d >= b else (-1 if d <= -b else 0)

    def solve(self, y0, t_end, t_eval, method="DOP853", rtol=1e-11, atol=None):
        """Integrate from 0 to t_end; returns the states at t_eval (shape n × 10)."""
        t_eval = np.asarray(t_eval, float)
        out = np.full((t_eval.size, 10), np.nan)
        t0, y = 0.0, np.asarray(y0, float)
        mode = self.mode_of(0.0, y)
        b = self.prm.backlash_half_m
        for t_bp in self.breakpoints(t_end):
            while t0 < t_bp:
                period, in1, lam = self.discrete_state(0.5 * (t0 + t_bp))
                events = []
                for level, direction in ((b, -1 if mode == 1 else 1), (-b, 1 if mode == -1 else -1)):
                    ev = (lambda lv: (lambda t, yy, *a: yy[1] - yy[3] + yy[4] - self.prm.ste_amplitude_m
                                      * np.sin(2 * np.pi / self.t_mesh * t + self.prm.ste_phase_rad) - lv))(level)
                    ev.terminal, ev.direction = True, direction
                    events.append(ev)
                sol = solve_ivp(self.rhs, (t0, t_bp), y, method=method, rtol=rtol, atol=atol if atol is not None else 1e-3 * rtol,
                                args=(mode, period, in1, lam), events=events, dense_output=True)
                t_stop = sol.t[-1]
                sel = (t_eval >= t0) & (t_eval <= t_stop)
                if np.any(sel):
                    out[sel] = sol.sol(t_eval[sel]).T
                t0, y = t_stop, sol.y[:, -1]
                if sol.status == 1:  # backlash event: step just past it and switch the mode
                    new = self.mode_of(t0 + 1e-12 * self.t_mesh, y)
                    mode = new if new != mode else (0 if mode != 0 else (1 if y[6] - y[8] + y[9] > 0 else -1))
            t0 = t_bp
        return out
