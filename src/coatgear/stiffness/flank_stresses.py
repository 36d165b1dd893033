"""Coating stresses per mesh position: the layered Hertz field of every loaded pair, pinion and gear.

For one case, at ``n_phase`` phases of the LTCA grid (:func:`coatgear.stiffness.ltca.builtin_ltca`)
and for every loaded pair j:

- normal load F_j = (load share)_j · W (static) or (load share)_j · W_dyn(φ) (dynamic, below);
- radii of curvature ρ_p = s, ρ_g = N_pN_g − s (roll distances along the line of action; the
  LTCA's ``curvature_*_m``, which also cover a tip rounding), R = ρ_pρ_g/(ρ_p + ρ_g);
- half-width a of the coated contact (:func:`coatgear.stiffness.coating.layered_half_width_m`: the Ritz
  solution of the exact layered half-plane, the built-in stiffness model's contact, Hertz with the
  effective compliances S_i(1 + λΔ′(λ)) of both bodies at their λ = t/a) and p0 = 2F/(πaL) (Johnson
  Eq. 4.45: the pressure is taken elliptical on the layered body);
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

from .contact_stress import interface_stresses, layered_stress_grid, mcewen_stress, surface_line, surface_window_a

__all__ = ["normalized_peaks", "flank_peaks_table", "case_flank_stresses", "sweep_flank_peaks", "dynamic_force_by_phase",
           "stress_field", "worst_row", "safety_factors", "summarize", "PEAK_KEYS"]

#: the two-level peak search of the normalised tables (:func:`coatgear.stiffness.contact_stress.peak_von_mises`):
#: 25 × 13 then 13 × 13 points change the peaks by < 3e-4 against 81 × 41 then 41 × 41 (E_c/E_s = 0.5, 2;
#: t/a = 0.3–1.2) at a third of the cost; interface and surface on 241 points of [−3a, 3a] (< 3e-4)
PEAK_GRID = {"nx": 25, "nz": 13, "n_refine": 13}
#: nodes of a peak table per e-fold of t/a (linear interpolation in log t/a: < 0.5 % on the paper's cases,
#: whose t/a spans a factor ≈ 2.2 along the mesh), and the lightest row (fraction of the largest load) the
#: table spans
NODES_PER_EFOLD = 4
LOAD_FLOOR = 0.05
N_LINE = 241
#: a lubricated case's μ varies along the path: its peak tables are built at this many |μ| evenly over the
#: rows' range and interpolated linearly in μ (measured against direct evaluation: tests/test_flank_stresses.py)
MU_NODES = 3

PEAK_KEYS = ("vm_layer", "vm_layer_depth", "vm_sub", "vm_sub_depth", "if_shear", "if_sz_tension", "if_sz_compression",
             "surf_sx", "surf_x")


def normalized_peaks(lam, mu, E_s, nu_s, E_c, nu_c, interface_only=False):
    """Peaks / p0 (depths and x / a) of the layered Hertz field at t/a = ``lam`` (None: homogeneous McEwen).

    Returns a dict over PEAK_KEYS.  Uses contact_stress.peak_von_mises, interface_stresses and
    surface_tensile_max with a = 1, p0 = 1 (the field scales as p0 and a: tested there).
    ``interface_only``: only the interface keys (the others NaN; the design chart's, a tenth of the cost).
    """
    if interface_only and lam is not None:
        sz, txz = interface_stresses(np.linspace(-3.0, 3.0, N_LINE), 1.0, 1.0, mu, E_s, nu_s, E_c, nu_c, lam)
        out = dict.fromkeys(PEAK_KEYS, np.nan)
        out.update({"if_shear": float(np.abs(txz).max()), "if_sz_tension": float(max(sz.max(), 0.0)),
                    "if_sz_compression": float(-min(sz.min(), 0.0))})
        return out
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
    # The searches of contact_stress.peak_von_mises (layer: 0 ≤ z ≤ t, substrate: t < z ≤ t + 3a, each a
    # coarse grid refined around its maximum), interface_stresses and surface_tensile_max, with their
    # grids merged into fewer transforms: one coarse grid for both von Mises searches, one pair of lines
    # for the surface (z = 0) and the interface (z = t).  Every point is computed as it would be alone.
    args = (1.0, 1.0, mu, E_s, nu_s, E_c, nu_c, lam)
    nx, nz, nr = PEAK_GRID["nx"], PEAK_GRID["nz"], PEAK_GRID["n_refine"]
    x = np.linspace(-2.0, 2.0, nx)
    zs = (np.linspace(0.0, lam, nz), np.linspace(lam * (1 + 1e-9), lam + 3.0, nz))
    vm = layered_stress_grid(x, np.concatenate(zs), *args).von_mises_Pa
    found = []
    for k, z in enumerate(zs):
        v = vm[k * nz:(k + 1) * nz]
        iz, ix = np.unravel_index(np.argmax(v), v.shape)
        dx, dz = x[1] - x[0], z[1] - z[0]
        x2 = np.linspace(x[ix] - dx, x[ix] + dx, nr)
        z2 = np.linspace(max(z[iz] - dz, z[0]), min(z[iz] + dz, z[-1]), nr)
        v2 = layered_stress_grid(x2, z2, *args).von_mises_Pa
        jz, _ = np.unravel_index(np.argmax(v2), v2.shape)
        found.append((float(v2.max()), float(z2[jz])))
    # the surface out to surface_window_a(t/a): a stiff, thick layer's tension lies beyond the contact
    xs = surface_line(surface_window_a(lam), N_LINE)
    line = layered_stress_grid(xs, [0.0, lam], *args)
    sx, sz, txz = line.sigma_x_Pa[0], line.sigma_z_Pa[1], line.tau_xz_Pa[1]
    i = int(np.argmax(sx))
    dxs = max(np.diff(xs[max(i - 1, 0):i + 2]))
    xf = np.linspace(xs[i] - dxs, xs[i] + dxs, 41)
    sxf = layered_stress_grid(xf, [0.0], *args).sigma_x_Pa[0]
    j = int(np.argmax(sxf))
    st, xst = (float(sxf[j]), float(xf[j])) if sxf[j] >= sx[i] else (float(sx[i]), float(xs[i]))
    return {"vm_layer": found[0][0], "vm_layer_depth": found[0][1], "vm_sub": found[1][0],
            "vm_sub_depth": found[1][1], "if_shear": float(np.abs(txz).max()),
            "if_sz_tension": float(max(sz.max(), 0.0)), "if_sz_compression": float(-min(sz.min(), 0.0)),
            "surf_sx": st, "surf_x": xst}


class _PeakTable:
    """normalized_peaks of one flank (μ ≥ 0) on a log grid of t/a, interpolated (module docstring)."""

    def __init__(self, body, mu, lam_lo, lam_hi, n_lambda, interface_only=False):
        E_s, nu_s, E_c, nu_c, t = body
        # the design chart asks the interface shear at depth t of an uncoated body too (E_c = E_s: the
        # McEwen field there, by the identity the tests check)
        self.coated = t > 0 and (interface_only or not (E_c == E_s and nu_c == nu_s))
        mu = abs(mu)
        if not self.coated:
            self.const = normalized_peaks(None, mu, E_s, nu_s, E_s, nu_s)
            return
        lo, hi = np.log(lam_lo * 0.98), np.log(lam_hi * 1.02)
        self.loglam = np.linspace(lo, hi, n_lambda) if hi > lo + 1e-9 else np.array([lo])
        rows = [normalized_peaks(float(np.exp(l)), mu, E_s, nu_s, E_c, nu_c, interface_only) for l in self.loglam]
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


def flank_peaks_table(geom, bodies, mu, face_width_m, s_m, force_N, R_p_m, R_g_m, n_lambda=3, tables=None):
    """Per (row, flank) peaks in Pa and m for loads ``force_N`` at LOA positions ``s_m`` (1-D arrays).

    ``mu``: the Coulomb coefficient of every row, or one |μ| per row (a lubricated model: the tables are then
    built at :data:`MU_NODES` values of μ and interpolated linearly in it).  Returns (dict gear → dict of
    arrays, tables).  ``tables``: reuse the interpolation tables (built over the t/a range of these rows if
    None).
    """
    from .coating import layered_half_width_m

    F = np.asarray(force_N, dtype=float)
    # a row without load (the teeth apart under the dynamic load: W ≤ 0 on this flank) has no contact and no
    # stress: a = p0 = 0 there, and it takes no part in the t/a range of the tables
    loaded = F > 0
    a = np.zeros(F.shape)
    if loaded.any():
        # every row at once: the fixed point a → E*_eff(t/a) → a runs until the slowest row has converged
        a[loaded] = np.asarray(layered_half_width_m(F[loaded], face_width_m, np.asarray(R_p_m, dtype=float)[loaded],
                                                    np.asarray(R_g_m, dtype=float)[loaded], bodies[0], bodies[1]),
                               dtype=float).reshape(-1)
    a_safe = np.where(loaded, a, 1.0)
    p0 = np.where(loaded, 2.0 * F / (np.pi * a_safe * face_width_m), 0.0)
    mu_rows, mu_nodes = _friction_rows(mu, F.shape, loaded)
    mu_p = mu_rows * np.sign(geom.s_pitch_m - np.asarray(s_m))
    out = {}
    if tables is None:
        tables = {}
    for gi, (name, body, sign) in enumerate(zip(("pinion", "gear"), bodies, (1.0, -1.0))):
        t = body[4]
        lam = t / a_safe if t > 0 else np.ones_like(a)
        # the table spans the rows that carry at least LOAD_FLOOR of the largest load (a lighter row has
        # a → 0, t/a → ∞ and a negligible stress: it takes the table's end value, np.interp clamps),
        # with NODES_PER_EFOLD nodes per e-fold of t/a and at least n_lambda
        on = lam[loaded & (F >= LOAD_FLOOR * F.max())] if loaded.any() else np.ones(1)
        lo, hi = float(on.min()), float(on.max())
        n = max(n_lambda, int(np.ceil(NODES_PER_EFOLD * np.log(hi / lo))) + 1)
        by_node = []
        for m_k in mu_nodes:
            key = (*(float(b) for b in body), float(m_k))  # pinion and gear share a table when their bodies are equal
            if key not in tables:
                tables[key] = _PeakTable(body, m_k, lo, hi, n)
            by_node.append(tables[key](lam))
        nv = by_node[0] if len(by_node) == 1 else _interpolate_in_mu(by_node, mu_nodes, mu_rows)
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


def _friction_rows(mu, shape, loaded):
    """(|μ| of every row, the μ nodes of the peak tables): one node for a constant μ, else :data:`MU_NODES`
    over the loaded rows' range."""
    m = np.asarray(mu, dtype=float)
    if m.ndim == 0:
        return np.full(shape, float(m)), np.array([float(m)])
    m = np.abs(np.broadcast_to(m, shape)).astype(float)
    span = m[loaded] if loaded.any() else m
    lo, hi = float(span.min()), float(span.max())
    if hi - lo <= 1e-9 * max(hi, 1e-12):
        return m, np.array([lo])
    return m, np.linspace(lo, hi, MU_NODES)


def _interpolate_in_mu(by_node, nodes, mu_rows):
    """Each row's peaks linearly between the two μ nodes around its μ (clamped at the ends)."""
    pos = np.interp(mu_rows, nodes, np.arange(len(nodes), dtype=float))
    i0 = np.clip(np.floor(pos).astype(int), 0, len(nodes) - 2)
    f = pos - i0
    rows = np.arange(mu_rows.size)
    out = {}
    for k in by_node[0]:
        V = np.stack([np.broadcast_to(v[k], mu_rows.shape) for v in by_node])
        out[k] = (1.0 - f) * V[i0, rows] + f * V[i0 + 1, rows]
    return out


class _MeshRows:
    """The loaded pairs of one case at the kept LTCA phases: positions, curvatures, load shares (static W0), on
    the flanks as made (``modifications``: a relieved pair carries less, a rounded tip touches off the path).

    ``table``: the case's built-in stiffness table of the sharp pair (the same body, torque and settings), whose
    per-pair split is the LTCA's of the sharp pair (docs/modifications.md §3: to 1e-9; measured 4e-15 on the
    paper's stiff case) and whose radii of curvature are the involutes' s and N_pN_g − s: read from it, the
    LTCA is not solved again (a third of the stresses' cost of a case). Refused on a modified pair."""

    def __init__(self, geom, substrate, coating, torque_pinion_Nm, settings=None, n_phase=40, modifications=None,
                 table=None):
        from ..tooth_modifications import PairModifications
        from .builtin import BuiltinStiffnessSettings, _build_model
        from .ltca import PAIR_OFFSETS, builtin_ltca

        settings = BuiltinStiffnessSettings() if settings is None else settings
        self.n_full = settings.n_phase
        self.step = max(int(round(self.n_full / n_phase)), 1)
        self.rows_i = np.arange(0, self.n_full, self.step)
        self.bodies = _build_model(geom, substrate, coating, torque_pinion_Nm, settings).bodies
        if table is not None:
            self._from_table(geom, torque_pinion_Nm, table, modifications)
            return
        res = builtin_ltca(geom, substrate, coating, torque_pinion_Nm,
                           PairModifications() if modifications is None else modifications, settings=settings)
        self.W0 = res.normal_force_N
        sel_i, sel_j = np.nonzero(res.load_N[self.rows_i] > 0)
        self.ri = self.rows_i[sel_i]
        self.s = res.s_m[self.ri, sel_j]
        self.Rp, self.Rg = res.curvature_pinion_m[self.ri, sel_j], res.curvature_gear_m[self.ri, sel_j]
        self.share = res.load_share[self.ri, sel_j]
        self.mesh_phase = res.mesh_phase[self.ri]
        self.pair = np.array(PAIR_OFFSETS)[sel_j].astype(np.int8)

    def _from_table(self, geom, torque_pinion_Nm, table, modifications):
        from .table import pair_positions_m, phase_grid

        if modifications is not None and not modifications.is_unmodified:
            raise ValueError("the load split of a modified pair is its LTCA's, not the sharp stiffness table's")
        phase = table["mesh_phase"].to_numpy(dtype=float)
        if len(phase) != self.n_full or not np.allclose(phase, phase_grid(self.n_full), rtol=0, atol=1e-12):
            raise ValueError(f"the stiffness table has {len(phase)} phases, not the grid of stiffness.n_phase = "
                             f"{self.n_full}")
        k = table["k_mesh_N_per_m"].to_numpy(dtype=float)
        shares = np.stack([table["k_pair0_N_per_m"].to_numpy(dtype=float) / k,
                           table["k_pair1_N_per_m"].to_numpy(dtype=float) / k], axis=1)
        s_all = np.stack(pair_positions_m(geom, phase), axis=1)
        self.W0 = float(torque_pinion_Nm / geom.base_radius_pinion_m)
        sel_i, sel_j = np.nonzero(shares[self.rows_i] > 0)
        self.ri = self.rows_i[sel_i]
        self.s = s_all[self.ri, sel_j]
        self.Rp, self.Rg = self.s.copy(), geom.loa_length_m - self.s
        self.share = shares[self.ri, sel_j]
        self.mesh_phase = phase[self.ri]
        self.pair = sel_j.astype(np.int8)  # the table's pairs 0 and 1 are the LTCA's offsets 0 and +1


#: The per-pair model's response columns ``W_<tag>_N`` of each LTCA pair offset (dynamics/simulate.py).
PAIR_FORCE_TAGS = {-1: "pairm1", 0: "pair0", 1: "pair1"}


def case_flank_stresses(geom, substrate, coating, torque_pinion_Nm, mu, settings=None, n_phase=40, steady=None,
                        dynamic_factor=None, n_lambda=3, modifications=None, table=None):
    """The coating-stress table of one case (module docstring): one row per phase × loaded pair × gear;
    ``modifications``: the load split of the flanks as made (the LTCA's), else the sharp pair's. ``mu``: the
    constant μ, or a function (s_m, normal_force_N) → |μ| per row (a lubricated model, at each row's own
    position and static or dynamic load). ``steady``
    with each pair's force (``W_pair0_N``, ``W_pair1_N``, ``W_pairm1_N``: the per-pair mesh model) gives each
    loaded pair its own dynamic force; else each pair carries its static share of the dynamic ``W_N``. ``table``:
    the sharp pair's built-in stiffness table, whose load split replaces the LTCA (:class:`_MeshRows`).

    Returns (DataFrame, metadata dict).  Static and dynamic columns (suffix ``_static`` / ``_dynamic``).
    """
    from .table import phase_grid

    if not callable(mu) and not (np.isfinite(mu) and mu >= 0):
        raise ValueError(f"friction coefficient must be ≥ 0, got {mu!r}")
    m = _MeshRows(geom, substrate, coating, torque_pinion_Nm, settings, n_phase, modifications, table)
    W0 = m.W0
    W_dyn_full, method = dynamic_force_by_phase(steady, phase_grid(m.n_full), W0, dynamic_factor)
    s, Rp, Rg, share = m.s, m.Rp, m.Rg, m.share
    L = geom.spec.face_width_m
    F_st, F_dy = share * W0, share * W_dyn_full[m.ri]
    if steady is not None and len(steady) and all(f"W_{t}_N" in steady.columns for t in PAIR_FORCE_TAGS.values()):
        # the per-pair mesh model: each pair's own dynamic force, not its static share of the mesh force
        for j, tag in PAIR_FORCE_TAGS.items():
            rows = m.pair == j
            if rows.any():
                own = steady[["mesh_phase", f"W_{tag}_N"]].rename(columns={f"W_{tag}_N": "W_N"})
                W_j, _ = dynamic_force_by_phase(own, phase_grid(m.n_full), W0)
                F_dy[rows] = np.maximum(W_j[m.ri[rows]], 0.0)
        method = "max over steady periods of each pair's own W_j per mesh phase (per-pair mesh model)"
    # one interpolation table over the t/a range of static and dynamic loads; a lubricated model's μ of each
    # row at its own load (``mu`` callable)
    s2, F2 = np.concatenate([s, s]), np.concatenate([F_st, F_dy])
    mu_rows = np.abs(np.asarray(mu(s2, F2), dtype=float)) if callable(mu) else mu
    both, tables = flank_peaks_table(geom, m.bodies, mu_rows, L, s2, F2, np.concatenate([Rp, Rp]),
                                     np.concatenate([Rg, Rg]), n_lambda)
    n = s.size
    frames = []
    for gear, rb, rho in (("pinion", geom.base_radius_pinion_m, s), ("gear", geom.base_radius_gear_m, geom.loa_length_m - s)):
        cols = {"mesh_phase": m.mesh_phase, "pair": m.pair,
                "gear": gear, "s_m": s, "roll_angle_rad": rho / rb, "diameter_m": 2.0 * np.hypot(rb, rho),
                "radius_of_curvature_pinion_m": Rp, "radius_of_curvature_gear_m": Rg, "load_share": share,
                "normal_force_static_N": F_st, "normal_force_dynamic_N": F_dy}
        for k, v in both[gear].items():
            v = np.asarray(v)
            cols[_suffix(k, "static")] = v[:n]
            cols[_suffix(k, "dynamic")] = v[n:]
        frames.append(pd.DataFrame(cols))
    table = pd.concat(frames, ignore_index=True)
    meta = {"n_phase": int(m.rows_i.size), "phase_step_of_ltca_grid": m.step, "normal_force_N": W0,
            "dynamic_load": method, "n_lambda": n_lambda,
            "friction_coefficient": (f"per row, from the case's lubricated model ({float(np.min(mu_rows)):.4g} to "
                                     f"{float(np.max(mu_rows)):.4g})") if callable(mu) else mu,
            "dynamic_load_factor": float(np.max(W_dyn_full) / W0), "summary": summarize(table)}
    return table, meta


def sweep_flank_peaks(geom, substrate, coating, torque_pinion_Nm, mu, dynamic_forces, settings=None, n_phase=40,
                      n_lambda=3, modifications=None, table=None):
    """Peaks over the mesh, per flank, for several dynamic loads of one stress body (the points of a speed sweep).

    ``dynamic_forces``: one array per point of W_dyn at the ``stiffness.n_phase`` grid phases (from
    :func:`dynamic_force_by_phase`).  One LTCA and one set of interpolation tables serve every point
    (the body, torque and μ are the same; only the load differs; ``table`` and ``mu``, a constant or a
    function of (s_m, normal_force_N): as :func:`case_flank_stresses`).
    Returns (static, [dynamic per point]),
    each a dict gear → dict over :data:`SUMMARY_COLUMNS` of the peak value (Pa, NaN where the flank
    has no layer), plus ``p0_max`` (Pa).
    """
    if not callable(mu) and not (np.isfinite(mu) and mu >= 0):
        raise ValueError(f"friction coefficient must be ≥ 0, got {mu!r}")
    m = _MeshRows(geom, substrate, coating, torque_pinion_Nm, settings, n_phase, modifications, table)
    F = [m.share * m.W0] + [m.share * np.asarray(w, dtype=float)[m.ri] for w in dynamic_forces]
    k = len(F)
    s_all, F_all = np.tile(m.s, k), np.concatenate(F)
    mu_rows = np.abs(np.asarray(mu(s_all, F_all), dtype=float)) if callable(mu) else mu
    out, _ = flank_peaks_table(geom, m.bodies, mu_rows, geom.spec.face_width_m, s_all, F_all,
                               np.tile(m.Rp, k), np.tile(m.Rg, k), n_lambda)
    n = m.s.size
    peaks = []
    for i in range(k):
        d = {}
        for gear in ("pinion", "gear"):
            g = {q: _nanmax(out[gear][f"{q}_Pa"][i * n:(i + 1) * n]) for q in SUMMARY_COLUMNS}
            g["p0_max"] = float(np.max(out[gear]["p0_Pa"][i * n:(i + 1) * n]))
            d[gear] = g
        peaks.append(d)
    return peaks[0], peaks[1:]


def _nanmax(v):
    v = np.asarray(v, dtype=float)
    return float(np.nanmax(v)) if np.any(np.isfinite(v)) else float("nan")


def stress_field(body, a_m, p0_Pa, mu, nx=81, nz=49, depth_over_a=2.0):
    """The stress field of one flank under one Hertz load: von Mises and τ_xz on x ∈ [−2a, 2a], z ∈ [0, t + ``depth_over_a``·a].

    ``body`` = (E_s, ν_s, E_c, ν_c, t); t = 0 or E_c = E_s, ν_c = ν_s: the homogeneous McEwen field.
    μ < 0: friction in −x.  Returns a long DataFrame (x_m, depth_m, von_mises_Pa, tau_xz_Pa, max_shear_Pa).
    """
    from .contact_stress import layered_stress_grid

    E_s, nu_s, E_c, nu_c, t = body
    x = np.linspace(-2.0 * a_m, 2.0 * a_m, nx)
    z = np.linspace(0.0, t + depth_over_a * a_m, nz)
    if t > 0 and not (E_c == E_s and nu_c == nu_s):
        f = layered_stress_grid(x, z, a_m, p0_Pa, mu, E_s, nu_s, E_c, nu_c, t)
    else:
        f = mcewen_stress(x[None, :], z[:, None], a_m, p0_Pa, mu, nu_s)
    X, Z = np.meshgrid(x, z)
    return pd.DataFrame({"x_m": X.ravel(), "depth_m": Z.ravel(), "von_mises_Pa": np.asarray(f.von_mises_Pa).ravel(),
                         "tau_xz_Pa": np.asarray(f.tau_xz_Pa).ravel(), "max_shear_Pa": np.asarray(f.max_shear_Pa).ravel()})


def worst_row(table: pd.DataFrame, which: str = "dynamic"):
    """The row of a case's stress table with the largest peak interface shear (coated) or body von Mises (uncoated)."""
    col = f"interface_shear_max_{which}_Pa"
    if table[col].isna().all():
        col = f"von_mises_substrate_max_{which}_Pa"
    return table.loc[table[col].idxmax()], col


def design_chart(geom, substrate, coatings, torque_pinion_Nm, mu, dynamic_force, settings=None, n_phase=120,
                 nodes_per_efold=4):
    """Peak interface shear over the mesh (max of both flanks), static and under ``dynamic_force``, per coating.

    ``coatings``: Coating layers (thickness, modulus, ν) of the chart; ``dynamic_force``: W_dyn at the
    ``stiffness.n_phase`` grid phases (one load history for every coating: the reference case's steady
    orbit, docs/stresses.md).  The normalised interface shear depends only on t/a, the materials and μ,
    so one table per material serves every thickness (log-spaced t/a, ``nodes_per_efold`` per e-fold).
    Returns a DataFrame: thickness_m, E_c_Pa, interface_shear_max_{static,dynamic}_Pa, their roll angle
    (pinion), p0 max.
    """
    from .coating import layered_half_width_m

    L = geom.spec.face_width_m
    prepared = []
    for c in coatings:
        m = _MeshRows(geom, substrate, c, torque_pinion_Nm, settings, n_phase)
        F = np.concatenate([m.share * m.W0, m.share * np.asarray(dynamic_force, dtype=float)[m.ri]])
        Rp, Rg = np.tile(m.Rp, 2), np.tile(m.Rg, 2)
        a = np.asarray(layered_half_width_m(F, L, Rp, Rg, m.bodies[0], m.bodies[1]), dtype=float)
        prepared.append((c, m, F, a))
    tables = {}
    for c, m, F, a in prepared:  # t/a range per material over every thickness
        key = (c.youngs_modulus_Pa, c.poisson_ratio)
        lam = c.thickness_m / a
        lo, hi = tables.get(key, (np.inf, 0.0))
        tables[key] = (min(lo, float(lam.min())), max(hi, float(lam.max())))
    for key, (lo, hi) in list(tables.items()):
        n = max(int(np.ceil(np.log(hi / lo) * nodes_per_efold)) + 1, 3)
        body = (substrate.youngs_modulus_Pa, substrate.poisson_ratio, key[0], key[1], 1.0)
        tables[key] = _PeakTable(body, mu, lo, hi, n, interface_only=True)
    rows = []
    for c, m, F, a in prepared:
        p0 = 2.0 * F / (np.pi * a * L)
        v = tables[(c.youngs_modulus_Pa, c.poisson_ratio)](c.thickness_m / a)["if_shear"] * p0
        n = m.s.size
        row = {"thickness_m": c.thickness_m, "E_c_Pa": c.youngs_modulus_Pa, "poisson_c": c.poisson_ratio}
        for which, part in (("static", slice(0, n)), ("dynamic", slice(n, 2 * n))):
            i = int(np.argmax(v[part]))
            row[f"interface_shear_max_{which}_Pa"] = float(v[part][i])
            row[f"interface_shear_max_{which}_roll_angle_rad"] = float(m.s[i] / geom.base_radius_pinion_m)
            row[f"p0_max_{which}_Pa"] = float(p0[part].max())
        row["interface_shear_dynamic_stress_factor"] = row["interface_shear_max_dynamic_Pa"] / row[
            "interface_shear_max_static_Pa"]
        rows.append(row)
    return pd.DataFrame(rows)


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
        for q in SUMMARY_COLUMNS:
            st, dy = d[f"{q}_static_Pa"], d[f"{q}_dynamic_Pa"]
            d[f"{q}_dynamic_stress_factor"] = None if st is None or dy is None else dy / st
        out[gear] = d
    return out


def safety_factors(peaks: dict, strength: dict | None) -> dict:
    """Strength over peak stress: ``interface_shear`` over the peak interface |τ_xz|, ``layer_von_mises`` over the
    peak von Mises in the layer (``peaks``: quantity → Pa, e.g. :func:`summarize` or :func:`sweep_flank_peaks`
    rows with the suffix already chosen).  Missing strength or stress: no entry."""
    out = {}
    for name, q in (("interface_shear", "interface_shear_max"), ("layer_von_mises", "von_mises_layer_max")):
        limit = (strength or {}).get(f"{name}_Pa")
        value = peaks.get(q)
        if limit is not None and value is not None and np.isfinite(value) and value > 0:
            out[name] = float(limit) / float(value)
    return out
