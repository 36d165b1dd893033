"""Contact, subsurface and interface stresses of the coated flanks from the gear FE model's own solution.

At every mesh position the FE stiffness model (:mod:`.model`) solves the contact of each tooth pair on
the two meshed gears. Its nodal contact pressures are the load of this module. Per position:

1. **Loads.** Each body's nodal load is Gᵀp + μ G_tᵀ(s_j p), where G is the body's traction operator
   (hat × inward normal, the operator of its compliance matrix) and G_t the same with the unit tangent
   towards the tip. s_j = −sign(s_pitch − s_j) is the friction direction on pair j: on the driving pinion
   friction points away from the pitch point and on the driven gear towards it, and in both cases that
   is −sign(s_pitch − s) along the tangent towards the tooth's own tip (Coulomb, μ =
   ``dynamics.friction_coefficient``; the convention of :mod:`coatgear.stiffness.flank_stresses`).
   The friction traction is added to the frictionless contact solution, as in the analytic model: it does
   not change the pressure (Johnson 1985 §7.1, exact for elastically similar bodies).
2. **Displacements.** One pair of triangular solves per body with the body's factorisation.
3. **Stresses.** In the triangles around each contact, the P2 strain is linear on a triangle, so the
   stress is evaluated exactly at its three vertices and averaged at each vertex over the triangles of
   one material (layer and substrate separately at the interface; the method of
   :mod:`.layered_halfplane`, verified there against Johnson's Hertz field).
4. **Peaks** in the local frame of the contact (x along the rolling direction, z into the body), with the
   windows of the analytic model (:func:`coatgear.stiffness.flank_stresses.normalized_peaks`):
   von Mises in the layer (|x| ≤ 2a) and in the substrate (|x| ≤ 2a, depth ≤ t + 3a), interface |τ_xz|
   and σ_z (mean of the layer-side and substrate-side nodal values, |x| ≤ 3a), surface σ_x on the layer
   (|x| ≤ (3 + 3t/a)a, :func:`coatgear.stiffness.contact_stress.surface_window_a`). a is the FE contact's
   half-length (half the span of the nodes that carry pressure); an uncoated flank (or one the settings
   leave uncoated) has NaN layer and interface columns, and its substrate columns are the body's peaks.

The stress field is the whole body's: it contains the tooth's bending and the neighbouring pair's load,
which the analytic half-plane has not (docs/stresses.md, *FE stresses of the gear model*).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from ..contact_stress import derived_stresses, surface_window_a
from .mesh import SUBSTRATE

#: the stress columns of an FE row (Pa, m, or x/a), named as the analytic table's static columns
STRESS_COLUMNS = ("von_mises_layer_max_Pa", "von_mises_layer_depth_m", "von_mises_substrate_max_Pa",
                  "von_mises_substrate_depth_m", "interface_shear_max_Pa", "interface_sigma_z_tension_max_Pa",
                  "interface_sigma_z_compression_max_Pa", "surface_tension_max_Pa", "surface_tension_x_over_a")


@dataclass(frozen=True)
class ContactLoad:
    """One pair's contact on one body: grid rows, nodal pressures (Pa) and their body-frame positions."""

    rows: np.ndarray
    pressure_Pa: np.ndarray
    xy_m: np.ndarray


@dataclass(eq=False)
class BodyStressModel:
    """What the stress recovery of one body needs beside its :class:`~.model.BodyModel`."""

    traction_op: object  # sparse (n_grid, n_dofs): hat × inward normal
    friction_op: object  # sparse (n_grid, n_dofs): hat × unit tangent towards the tip
    element_material: np.ndarray  # (n_tri,) mesh material ids
    element_lame: np.ndarray  # (2, n_tri) λ, μ
    element_nu: np.ndarray  # (n_tri,) Poisson's ratio
    coated: bool  # the layer elements carry the coating (else the layer is the substrate)
    layer_thickness_m: float
    boundary_nodes: np.ndarray  # bool (n_nodes,)
    centroids_m: np.ndarray  # (2, n_tri)


def friction_weights(normal_weight_fn):
    """weight_fn of the tangential traction: the hat × inward normal of ``normal_weight_fn`` turned to the
    unit tangent towards the tip (inward = (−t_y, t_x) for a right flank traversed root → tip)."""

    def weight(points):
        w = normal_weight_fn(points)
        return np.stack([w[..., 1], -w[..., 0]], axis=-1)

    return weight


def body_stress_model(body, traction_op, friction_op, element_material, materials: dict, plane: str, coated: bool,
                      layer_thickness_m: float) -> BodyStressModel:
    """Per-element Lamé constants and mesh facts of one factorised body (``materials``: id → (E, ν))."""
    from .assemble import lame_parameters

    n_tri = body.mesh.t.shape[1]
    lame, nu = np.zeros((2, n_tri)), np.zeros(n_tri)
    for mat, (E, v) in materials.items():
        sel = element_material == mat
        lame[0, sel], lame[1, sel] = lame_parameters(E, v, plane)
        nu[sel] = v
    boundary = np.zeros(body.mesh.p.shape[1], dtype=bool)
    boundary[body.mesh.boundary_nodes()] = True
    centroids = body.mesh.p[:, body.mesh.t].mean(axis=1)
    return BodyStressModel(traction_op, friction_op, np.asarray(element_material), lame, nu, coated,
                           float(layer_thickness_m), boundary, centroids)


def body_displacement(body, model: BodyStressModel, loads: list[ContactLoad], friction_signed: list[float]):
    """Displacements (n_dofs,) of one body under its pairs' contact pressures and their friction."""
    n_grid = model.traction_op.shape[0]
    p, q = np.zeros(n_grid), np.zeros(n_grid)
    for load, mu in zip(loads, friction_signed):
        p[load.rows] += load.pressure_Pa
        q[load.rows] += mu * load.pressure_Pa
    f = model.traction_op.T @ p
    if np.any(q):
        f = f + model.friction_op.T @ q
    return body.solve(np.asarray(f).ravel())


def _vertex_stresses(body, model: BodyStressModel, u, elements):
    """(σ_xx, σ_yy, τ_xy) (3, n_el, 3) at the three vertices of ``elements`` (body frame)."""
    from skfem import Basis

    Xv = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    vb = Basis(body.mesh, body.basis.elem, quadrature=(Xv, np.ones(3) / 6.0), elements=elements)
    g = vb.interpolate(u).grad  # (2 comp, 2 deriv, n_el, 3)
    lam, mu = model.element_lame[0, elements][:, None], model.element_lame[1, elements][:, None]
    tr = g[0, 0] + g[1, 1]
    return np.stack([lam * tr + 2 * mu * g[0, 0], lam * tr + 2 * mu * g[1, 1], mu * (g[0, 1] + g[1, 0])])


def _nodal(tri, stress, sel):
    """Stresses averaged at each vertex over the triangles ``sel``: {vertex: (3,)} as arrays (nodes, values)."""
    t, s = tri[:, sel], stress[:, sel, :]
    nodes = np.unique(t)
    idx = np.searchsorted(nodes, t)
    acc, cnt = np.zeros((3, nodes.size)), np.zeros(nodes.size)
    for j in range(3):
        np.add.at(cnt, idx[j], 1.0)
        for c in range(3):
            np.add.at(acc[c], idx[j], s[c, :, j])
    return nodes, acc / cnt


def _rotate(stress, x_dir, z_dir):
    """Body-frame (σ_xx, σ_yy, τ_xy) (3, n) into the contact frame (σ_x, σ_z, τ_xz)."""
    sxx, syy, sxy = stress

    def comp(a, b):
        return a[0] * b[0] * sxx + a[1] * b[1] * syy + (a[0] * b[1] + a[1] * b[0]) * sxy

    return np.stack([comp(x_dir, x_dir), comp(z_dir, z_dir), comp(x_dir, z_dir)])


def _peak(values, where):
    if not np.any(where):
        return np.nan, -1
    i = np.flatnonzero(where)[int(np.argmax(values[where]))]
    return float(values[i]), int(i)


def contact_peaks(body, model: BodyStressModel, u, load: ContactLoad, tangent_to_tip, rolling_sign: float) -> dict:
    """The peaks of one contact on one body (module docstring, step 4), with the FE contact's a and p0.

    ``tangent_to_tip``: the flank's unit tangent towards the tip at the contact (body frame);
    ``rolling_sign`` +1 when the rolling direction x is that tangent (the gear), −1 when it is the opposite
    (the pinion: the contact climbs its flank, so its surface moves towards its root).
    """
    on = load.pressure_Pa > 0
    p = load.pressure_Pa
    centre = (p[on, None] * load.xy_m[on]).sum(axis=0) / p[on].sum()
    tg = np.asarray(tangent_to_tip, float) / np.linalg.norm(tangent_to_tip)
    # the local tangent: the chord of the loaded span (parallel to the tangent at its middle on a circle), so
    # that a contact on a tip rounding, whose normal turns, is read in its own frame
    loaded = load.xy_m[on][np.argsort(load.xy_m[on] @ tg)]
    if len(loaded) >= 2:
        chord = loaded[-1] - loaded[0]
        tg = chord / np.linalg.norm(chord)
    x_dir = rolling_sign * tg
    z_dir = np.array([-tg[1], tg[0]])  # inward normal of a right flank
    xi = (load.xy_m - centre) @ x_dir
    spacing = float(np.median(np.diff(np.sort(xi))))
    # the half-width of the pressure's second moment: ∫ξ²p/∫p = a²/4 for Hertz' ellipse (exact there, and
    # finer than the grid; the span of the loaded nodes is a only to a grid cell)
    a = max(2.0 * float(np.sqrt(np.sum(p * xi**2) / np.sum(p))), spacing)
    t = model.layer_thickness_m
    coated = model.coated
    lam = t / a
    x_surf = surface_window_a(lam) if coated else 3.0
    reach = max(x_surf, 2.0) * a + 2 * spacing
    depth_reach = (t if coated else 0.0) + 3.0 * a + 2 * spacing
    rel = model.centroids_m - centre[:, None]
    cx, cz = rel.T @ x_dir, rel.T @ z_dir
    elements = np.flatnonzero((np.abs(cx) <= reach) & (cz >= -2 * spacing) & (cz <= depth_reach))
    stress = _vertex_stresses(body, model, u, elements)
    tri = body.mesh.t[:, elements]
    mat = model.element_material[elements]
    xy = body.mesh.p
    out = {"half_width_m": a, "p0_Pa": float(p.max())}

    def frame(nodes):
        r = xy[:, nodes] - centre[:, None]
        return r.T @ x_dir, r.T @ z_dir

    # the flank's surface near the contact: the mesh boundary inside the window (the flank, and the top
    # land or tip edge where the contact is near the tip; the tooth's other boundaries are millimetres away)
    surface_nodes = np.unique(tri[model.boundary_nodes[tri]])
    tree = cKDTree(xy[:, surface_nodes].T)

    def depth(nodes):
        return tree.query(xy[:, nodes].T)[0]

    layer_sel = (mat != SUBSTRATE) if coated else np.zeros(mat.size, dtype=bool)
    sub_sel = ~layer_sel
    nu_of = model.element_nu[elements]
    out_cols = dict.fromkeys(STRESS_COLUMNS, np.nan)
    parts = {}
    for name, sel in (("layer", layer_sel), ("substrate", sub_sel)):
        if not sel.any():
            continue
        nodes, s = _nodal(tri, stress, sel)
        s = _rotate(s, x_dir, z_dir)
        d = derived_stresses(s[0], s[1], s[2], float(nu_of[sel][0]))
        nx, nz = frame(nodes)
        parts[name] = (nodes, s, d, nx, nz)
    if coated and "layer" in parts:
        nodes, s, d, nx, nz = parts["layer"]
        v, i = _peak(d.von_mises_Pa, np.abs(nx) <= 2 * a)
        out_cols["von_mises_layer_max_Pa"] = v
        out_cols["von_mises_layer_depth_m"] = float(depth(nodes[[i]])[0]) if i >= 0 else np.nan
        on_surface = np.isin(nodes, surface_nodes) & (np.abs(nx) <= x_surf * a)
        v, i = _peak(s[0], on_surface)
        out_cols["surface_tension_max_Pa"], out_cols["surface_tension_x_over_a"] = v, (nx[i] / a if i >= 0 else np.nan)
        if "substrate" in parts:
            sn, ss = parts["substrate"][0], parts["substrate"][1]
            common, il, is_ = np.intersect1d(nodes, sn, return_indices=True)
            cx_, _ = frame(common)
            win = np.abs(cx_) <= 3 * a
            tau = 0.5 * (s[2, il] + ss[2, is_])
            sz = 0.5 * (s[1, il] + ss[1, is_])
            if win.any():
                out_cols["interface_shear_max_Pa"] = float(np.abs(tau[win]).max())
                out_cols["interface_sigma_z_tension_max_Pa"] = float(max(sz[win].max(), 0.0))
                out_cols["interface_sigma_z_compression_max_Pa"] = float(-min(sz[win].min(), 0.0))
    if "substrate" in parts:
        nodes, s, d, nx, nz = parts["substrate"]
        dep = depth(nodes)
        v, i = _peak(d.von_mises_Pa, (np.abs(nx) <= 2 * a) & (dep <= (t if coated else 0.0) + 3 * a))
        out_cols["von_mises_substrate_max_Pa"] = v
        out_cols["von_mises_substrate_depth_m"] = float(dep[i]) if i >= 0 else np.nan
        if not coated:
            on_surface = np.isin(nodes, surface_nodes) & (np.abs(nx) <= x_surf * a)
            v, i = _peak(s[0], on_surface)
            out_cols["surface_tension_max_Pa"] = v
            out_cols["surface_tension_x_over_a"] = nx[i] / a if i >= 0 else np.nan
    out.update(out_cols)
    return out


#: the compared quantities: FE column → the analytic table's column of the same quantity
COMPARED = {"half_width_m": "half_width_m", "p0_Pa": "p0_Pa", "von_mises_layer_max_Pa": "von_mises_layer_max_Pa",
            "von_mises_substrate_max_Pa": "von_mises_substrate_max_Pa",
            "interface_shear_max_Pa": "interface_shear_max_Pa", "surface_tension_max_Pa": "surface_tension_max_Pa"}


def analytic_at_fe_rows(geom, substrate, coating, torque_pinion_Nm: float, mu: float, rows, settings=None,
                        corner_half_widths: float = 3.0):
    """The analytic layered-Hertz peaks (:func:`coatgear.stiffness.flank_stresses.flank_peaks_table`, the
    built-in model's bodies) at the FE rows' own positions and normal forces, on the sharp pair (radii of
    curvature s and N_pN_g − s), beside the FE values: one DataFrame row per FE row, with
    ``near_tip_corner`` where the contact lies within ``corner_half_widths`` analytic half-widths of either
    tip corner (the FE contact there is the corner's, singular; docs/fe.md §4)."""
    import pandas as pd

    from ..builtin import BuiltinStiffnessSettings, _build_model
    from ..flank_stresses import flank_peaks_table

    bodies = _build_model(geom, substrate, coating, torque_pinion_Nm,
                          BuiltinStiffnessSettings() if settings is None else settings).bodies
    L, b = geom.loa_length_m, geom.spec.face_width_m
    frames = []
    for gear in ("pinion", "gear"):
        sub = rows[rows["gear"] == gear].reset_index(drop=True)
        if sub.empty:
            continue
        s = sub["s_m"].to_numpy(dtype=float)
        peaks, _ = flank_peaks_table(geom, bodies, mu, b, s, sub["normal_force_N"].to_numpy(dtype=float), s, L - s)
        an = peaks[gear]
        out = sub[["mesh_phase", "pair", "gear", "s_m", "normal_force_N"]].copy()
        a = np.asarray(an["half_width_m"], dtype=float)
        out["near_tip_corner"] = ((s - geom.s_start_m) < corner_half_widths * a) | (
            (geom.s_end_m - s) < corner_half_widths * a)
        for fe_col, an_col in COMPARED.items():
            unit = "_m" if fe_col.endswith("_m") else "_Pa"
            stem = fe_col[: -len(unit)]
            out[f"fe_{fe_col}"] = sub[fe_col].to_numpy(dtype=float)
            unc = f"{stem}_unc{unit}"
            out[f"fe_{stem}_unc{unit}"] = sub[unc].to_numpy(dtype=float) if unc in sub else np.nan
            out[f"analytic_{fe_col}"] = np.asarray(an[an_col], dtype=float)
            with np.errstate(invalid="ignore", divide="ignore"):
                out[f"{stem}_ratio"] = out[f"fe_{fe_col}"] / out[f"analytic_{fe_col}"]
        frames.append(out)
    return pd.concat(frames, ignore_index=True)


def comparison_summary(compared) -> list[dict]:
    """Per gear and quantity, over the rows away from the tip corners: the FE/analytic ratio's median and
    range, and the FE's relative refinement uncertainty (median and largest)."""
    rows = []
    ok = compared[~compared["near_tip_corner"]]
    for gear, g in ok.groupby("gear", sort=False):
        for fe_col in COMPARED:
            unit = "_m" if fe_col.endswith("_m") else "_Pa"
            stem = fe_col[: -len(unit)]
            r = g[f"{stem}_ratio"].to_numpy(dtype=float)
            fin = np.isfinite(r)
            if not fin.any():
                continue
            rel = (g[f"fe_{stem}_unc{unit}"] / g[f"fe_{fe_col}"]).to_numpy(dtype=float)[fin]
            rows.append({"gear": gear, "quantity": stem, "n_rows": int(fin.sum()),
                         "ratio_median": float(np.median(r[fin])), "ratio_min": float(r[fin].min()),
                         "ratio_max": float(r[fin].max()),
                         "fe_rel_unc_median": float(np.nanmedian(rel)) if np.isfinite(rel).any() else np.nan,
                         "fe_rel_unc_max": float(np.nanmax(rel)) if np.isfinite(rel).any() else np.nan})
    return rows
