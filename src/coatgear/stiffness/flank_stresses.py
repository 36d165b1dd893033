"""Coating stresses per mesh position: the layered Hertz field of every loaded pair, pinion and gear.

For one case, at ``n_phase`` phases of the LTCA grid (:func:`coatgear.stiffness.ltca.builtin_ltca`)
and for every loaded pair j:

- normal load F_j = (load share)_j · W (static) or (load share)_j · W_dyn(φ) (dynamic, below);
- radii of curvature ρ_p = s, ρ_g = N_pN_g − s (roll distances along the line of action; the
  LTCA's ``curvature_*_m``, which also cover a tip rounding), R = ρ_pρ_g/(ρ_p + ρ_g);
- half-width a of the coated contact (:func:`coatgear.stiffness.coating.coated_half_width_m`: Hertz
  with the Gao-effective plane moduli of both bodies at their t/a, Johnson 1985 Eq. 4.43 with E*_eff)
  and p0 = 2F/(πaL) (Johnson Eq. 4.45: the pressure is taken Hertzian on the layered body);
- per flank the peaks of :mod:`.contact_stress`: von Mises in layer and substrate (value, depth),
  interface (z = t) max |τ_xz|, max tensile and compressive σ_z, surface σ_x max and its x/a.

Friction direction.  x is the rolling direction of both surfaces (the direction in which the
surface material moves through the contact; the same for both flanks).  The surface speeds are
v_p = ω_p ρ_p and v_g = ω_g ρ_g, ω_p r_bp = ω_g r_bg.  Friction on a flank acts along the
counterface's velocity relative to it: on the pinion μ_p = μ sign(v_g − v_p) = μ sign(s_pitch − s),
on the gear μ_g = −μ_p (Coulomb, μ = ``dynamics.friction_coefficient``).  With traction μ p in +x the surface tension sits at x = −a (contact_stress), so
the pinion's tensile edge is the inlet edge (x = −a) before the pitch point (its dedendum,
negative sliding) and the outlet edge (x = +a) after it; the gear's the opposite.  At the pitch
point μ = 0.

Normalised peaks.  For a Hertz load the field divided by p0 depends only on t/a, μ and the
materials (and mirroring x swaps the sign of μ, leaving every peak value unchanged).  So each
flank's peaks are computed directly at ``n_lambda`` values of t/a spanning the case's range and
interpolated (linearly in log t/a; values and depths / a) — this keeps a case at a few seconds
whatever the number of phases (a direct evaluation costs ≈ 0.1–0.5 s per pair, flank and load).  Uncoated flank: the homogeneous
McEwen field (Johnson Eqs. 7.18–7.20), whose normalised peaks are constants; its "layer" and
"interface" columns are NaN and the substrate columns hold the body's peaks.

Dynamic load.  W_dyn(φ) = max over the steady mesh periods of the total normal mesh force W at
mesh phase φ (the steady table's ``W_N`` against ``mesh_phase``, binned to the nearest phase of
this grid), shared by the static LTCA load shares.  Without a steady table: W_dyn = W · W_max/W_0
(the case's dynamic factor) at every phase.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .contact_stress import (
    interface_stresses,
    mcewen_stress,
    peak_von_mises,
    surface_tensile_max,
)

__all__ = ["normalized_peaks", "flank_peaks_table", "case_flank_stresses", "dynamic_force_by_phase", "PEAK_KEYS"]

PEAK_KEYS = ("vm_layer", "vm_layer_depth", "vm_sub", "vm_sub_depth", "if_shear", "if_sz_tension", "if_sz_compression",
             "surf_sx", "surf_x")


def normalized_peaks(lam, mu, E_s, nu_s, E_c, nu_c):
    """Peaks / p0 (depths and x / a) of the layered Hertz field at t/a = ``lam`` (None: homogeneous McEwen).

    Returns a dict over PEAK_KEYS.  Uses contact_stress.peak_von_mises, interface_stresses and
    surface_tensile_max with a = 1, p0 = 1 (the field scales as p0 and a: tested there).
    """
    if lam is None:
        x = np.linspace(-2.0, 2.0, 161)
        z = np.linspace(0.0, 3.0, 121)
        vm = mcewen_stress(x[None, :], z[:, None], 1.0, 1.0, mu, nu_s).von_mises_Pa
        iz, _ = np.unravel_index(np.argmax(vm), vm.shape)
        xs = np.linspace(-3.0, 3.0, 1201)
        sx = mcewen_stress(xs, 0.0, 1.0, 1.0, mu, nu_s).sigma_x_Pa
        return {"vm_layer": np.nan, "vm_layer_depth": np.nan, "vm_sub": float(vm.max()), "vm_sub_depth": float(z[iz]),
                "if_shear": np.nan, "if_sz_tension": np.nan, "if_sz_compression": np.nan,
                "surf_sx": float(sx.max()), "surf_x": float(xs[np.argmax(sx)])}
    args = (1.0, 1.0, mu, E_s, nu_s, E_c, nu_c, lam)
    pv = peak_von_mises(*args)
    sz, txz = interface_stresses(np.linspace(-3.0, 3.0, 601), *args)
    st, xst = surface_tensile_max(*args, n=601)
    return {"vm_layer": pv["layer"][0], "vm_layer_depth": pv["layer"][2], "vm_sub": pv["substrate"][0],
            "vm_sub_depth": pv["substrate"][2], "if_shear": float(np.abs(txz).max()),
            "if_sz_tension": float(max(sz.max(), 0.0)), "if_sz_compression": float(-min(sz.min(), 0.0)),
            "surf_sx": st, "surf_x": xst}


class _PeakTable:
    """normalized_peaks of one flank (μ ≥ 0) on a log grid of t/a, interpolated (module docstring)."""

    def __init__(self, body, mu, lam_lo, lam_hi, n_lambda):
        E_s, nu_s, E_c, nu_c, t = body
        self.coated = t > 0 and not (E_c == E_s and nu_c == nu_s)
        mu = abs(mu)
        if not self.coated:
            self.const = normalized_peaks(None, mu, E_s, nu_s, E_s, nu_s)
            return
        lo, hi = np.log(lam_lo * 0.98), np.log(lam_hi * 1.02)
        self.loglam = np.linspace(lo, hi, n_lambda) if hi > lo + 1e-9 else np.array([lo])
        rows = [normalized_peaks(float(np.exp(l)), mu, E_s, nu_s, E_c, nu_c) for l in self.loglam]
        self.vals = {k: np.array([r[k] for r in rows]) for k in PEAK_KEYS}

    def __call__(self, lam):
        lam = np.asarray(lam, dtype=float)
        if not self.coated:
            return {k: np.full(lam.shape, v) for k, v in self.const.items()}
        if self.loglam.size == 1:
            return {k: np.full(lam.shape, v[0]) for k, v in self.vals.items()}
        return {k: np.interp(np.log(lam), self.loglam, v) for k, v in self.vals.items()}


def dynamic_force_by_phase(steady: pd.DataFrame | None, mesh_phase, static_force_N, dynamic_factor=None):
    """W_dyn at each ``mesh_phase``: max over steady periods of W_N in the phase's bin (nearest grid phase).

    ``steady`` None: static force × ``dynamic_factor`` (the simple version).  Returns (W_dyn_N, method).
    """
    phase = np.asarray(mesh_phase, dtype=float)
    if steady is None or len(steady) == 0:
        f = 1.0 if dynamic_factor is None else float(dynamic_factor)
        return np.full(phase.shape, static_force_N * f), "static force × dynamic factor"
    sp = np.mod(steady["mesh_phase"].to_numpy(dtype=float), 1.0)
    W = steady["W_N"].to_numpy(dtype=float)
    n = phase.size
    # nearest grid phase (periodic); grid phases are k/n here
    idx = np.mod(np.rint((sp - phase[0]) * n).astype(int), n)
    out = np.full(n, -np.inf)
    np.maximum.at(out, idx, W)
    if np.any(~np.isfinite(out)):  # a bin without samples: interpolate periodically
        ok = np.isfinite(out)
        out[~ok] = np.interp(phase[~ok], phase[ok], out[ok], period=1.0)
    return out, "max over steady periods of W_N per mesh phase"


def flank_peaks_table(geom, bodies, mu, face_width_m, s_m, force_N, R_p_m, R_g_m, n_lambda=7, tables=None):
    """Per (row, flank) peaks in Pa and m for loads ``force_N`` at LOA positions ``s_m`` (1-D arrays).

    Returns (dict gear → dict of arrays, tables).  ``tables``: reuse the interpolation tables
    (built over the t/a range of these rows if None).
    """
    from .coating import coated_half_width_m

    F = np.asarray(force_N, dtype=float)
    a = np.array([coated_half_width_m(f, face_width_m, rp, rg, bodies[0], bodies[1])[0]
                  for f, rp, rg in zip(F, R_p_m, R_g_m)])
    p0 = 2.0 * F / (np.pi * a * face_width_m)
    mu_p = mu * np.sign(geom.s_pitch_m - np.asarray(s_m))
    out = {}
    if tables is None:
        tables = {}
    for gi, (name, body, sign) in enumerate(zip(("pinion", "gear"), bodies, (1.0, -1.0))):
        t = body[4]
        lam = t / a if t > 0 else np.ones_like(a)
        key = tuple(float(b) for b in body)  # pinion and gear share a table when their bodies are equal
        if key not in tables:
            tables[key] = _PeakTable(body, mu, float(lam.min()), float(lam.max()), n_lambda)
        nv = tables[key](lam)
        mu_g = sign * mu_p
        flip = np.where(mu_g < 0, -1.0, 1.0)  # mirror x for friction in −x
        nofric = mu_g == 0
        res = {"half_width_m": a, "p0_Pa": p0, "friction_coefficient_signed": mu_g,
               "von_mises_layer_max_Pa": nv["vm_layer"] * p0, "von_mises_layer_depth_m": nv["vm_layer_depth"] * a,
               "von_mises_substrate_max_Pa": nv["vm_sub"] * p0, "von_mises_substrate_depth_m": nv["vm_sub_depth"] * a,
               "interface_shear_max_Pa": nv["if_shear"] * p0, "interface_sigma_z_tension_max_Pa": nv["if_sz_tension"] * p0,
               "interface_sigma_z_compression_max_Pa": nv["if_sz_compression"] * p0,
               "surface_tension_max_Pa": nv["surf_sx"] * p0,
               "surface_tension_x_over_a": np.where(nofric, np.nan, flip * nv["surf_x"])}
        out[name] = res
    return out, tables


def case_flank_stresses(geom, substrate, coating, torque_pinion_Nm, mu, settings=None, n_phase=40, steady=None,
                        dynamic_factor=None, n_lambda=7):
    """The coating-stress table of one case (module docstring): one row per phase × loaded pair × gear.

    Returns (DataFrame, metadata dict).  Static and dynamic columns (suffix ``_static`` / ``_dynamic``).
    """
    from .builtin import BuiltinStiffnessSettings, _build_model
    from .ltca import PAIR_OFFSETS, builtin_ltca
    from .table import phase_grid

    if not (np.isfinite(mu) and mu >= 0):
        raise ValueError(f"friction coefficient must be ≥ 0, got {mu!r}")
    settings = BuiltinStiffnessSettings() if settings is None else settings
    n_full = settings.n_phase
    step = max(int(round(n_full / n_phase)), 1)
    res = builtin_ltca(geom, substrate, coating, torque_pinion_Nm, settings=settings)
    rows_i = np.arange(0, n_full, step)
    bodies = _build_model(geom, substrate, coating, torque_pinion_Nm, settings).bodies
    W0 = res.normal_force_N
    W_dyn_full, method = dynamic_force_by_phase(steady, phase_grid(n_full), W0, dynamic_factor)
    sel_i, sel_j = np.nonzero(res.load_N[rows_i] > 0)
    ri = rows_i[sel_i]
    s = res.s_m[ri, sel_j]
    Rp, Rg = res.curvature_pinion_m[ri, sel_j], res.curvature_gear_m[ri, sel_j]
    share = res.load_share[ri, sel_j]
    L = geom.spec.face_width_m
    F_st, F_dy = share * W0, share * W_dyn_full[ri]
    # one interpolation table over the t/a range of static and dynamic loads
    both, tables = flank_peaks_table(geom, bodies, mu, L, np.concatenate([s, s]), np.concatenate([F_st, F_dy]),
                                     np.concatenate([Rp, Rp]), np.concatenate([Rg, Rg]),
                                     n_lambda)
    n = s.size
    frames = []
    for gear, rb, rho in (("pinion", geom.base_radius_pinion_m, s), ("gear", geom.base_radius_gear_m, geom.loa_length_m - s)):
        cols = {"mesh_phase": res.mesh_phase[ri], "pair": np.array(PAIR_OFFSETS)[sel_j].astype(np.int8),
                "gear": gear, "s_m": s, "roll_angle_rad": rho / rb, "diameter_m": 2.0 * np.hypot(rb, rho),
                "radius_of_curvature_pinion_m": Rp, "radius_of_curvature_gear_m": Rg, "load_share": share,
                "normal_force_static_N": F_st, "normal_force_dynamic_N": F_dy}
        for k, v in both[gear].items():
            v = np.asarray(v)
            cols[_suffix(k, "static")] = v[:n]
            cols[_suffix(k, "dynamic")] = v[n:]
        frames.append(pd.DataFrame(cols))
    table = pd.concat(frames, ignore_index=True)
    meta = {"n_phase": int(rows_i.size), "phase_step_of_ltca_grid": step, "normal_force_N": W0,
            "dynamic_load": method, "friction_coefficient": mu, "n_lambda": n_lambda, "summary": summarize(table)}
    return table, meta


def _suffix(name, which):
    for unit in ("_Pa", "_m", "_over_a", "_signed"):
        if name.endswith(unit):
            return f"{name[: -len(unit)]}_{which}{unit}"
    return f"{name}_{which}"


SUMMARY_COLUMNS = ("von_mises_layer_max", "von_mises_substrate_max", "interface_shear_max", "surface_tension_max")


def summarize(table: pd.DataFrame) -> dict:
    """Per gear and load: the peak over the mesh of the main quantities (Pa) and where (roll angle, diameter)."""
    out = {}
    for gear, g in table.groupby("gear", sort=False):
        d = {}
        for which in ("static", "dynamic"):
            for q in SUMMARY_COLUMNS:
                col = g[f"{q}_{which}_Pa"]
                if col.notna().any():
                    i = col.idxmax()
                    d[f"{q}_{which}_Pa"] = float(col[i])
                    d[f"{q}_{which}_roll_angle_rad"] = float(g.loc[i, "roll_angle_rad"])
                    d[f"{q}_{which}_diameter_m"] = float(g.loc[i, "diameter_m"])
                else:
                    d[f"{q}_{which}_Pa"] = None
        out[gear] = d
    return out
