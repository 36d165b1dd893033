"""FE time-varying mesh stiffness of a (coated) spur pair: the public entry ``fe_stiffness_table``.

Set-up (the paper's measurement, Xiao et al. 2020 §3, in 2-D): each gear is a sector of
``teeth_per_gear`` teeth with its rim down to the bore, meshed once for the whole position
set (the active flank band of the two loaded teeth is refined for every contact position of
the mesh period).  The gear's bore is clamped; the pinion's bore is a rigid, kinematic
coupling that can only rotate (clamped in the body frame plus a rigid rotation θ_p of the
whole pinion, which is exact for small displacements).  T_p acts on that coupling.  Per
position, each tooth pair's contact is solved by :mod:`.contact` with the compliance of
both bodies' flank nodes (one sparse factorisation per body, reused for all positions).

Measured stiffness (paper Eq. (1) convention, rectilinear along the line of action):
``k_mesh = (T_p / r_bp) / (r_bp θ_p)`` and per pair ``k_j = F_j / (r_bp θ_p)`` with
``F_j = (Σ_{k∈j} p_k w_k arm_k) / r_bp`` the torque-equivalent normal force of pair j, so
Σ_j k_j = k_mesh exactly.  θ_p includes everything between the pinion bore and the gear
bore: tooth bending and shear, rim/body and fillet-foundation deflection of both gears, the
contact (Hertzian) flattening and the coating.  Nothing is subtracted.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from functools import lru_cache
import time

import numpy as np
import pandas as pd

from ...geometry import MeshGeometry
from ...tooth_modifications import FlankModifications, FlankOutline, ModificationError, PairModifications, flank_outline
from ...tooth_profile import ToothOutline, pair_outlines
from ..materials import Coating, Material, check_model_inputs
from ..table import OWN_COLUMNS, model_summary, pair_positions_m, phase_grid, table_from_pairs, with_own_stiffness
from .assemble import ElasticBody, elastic_body, facet_traction_operator
from .contact import interpolation_matrix, solve_contact
from .mesh import LAYER, SUBSTRATE, SectorMeshSizes, TriMesh, mesh_sector
from .sector import gear_sector, involute_points, sector_teeth, outward_normal_right_flank, rotate_cw
from .settings import FEModelError, FEStiffnessSettings
from .stresses import ContactLoad, body_stress_model, friction_weights

MODEL_NAME = "coatgear.fe_2d_influence_contact"
MODEL_VERSION = "1"


# --------------------------------------------------------------------------- Hertz estimates


def hertz_half_width_m(line_load_N_per_m: float, radius_1_m: float, radius_2_m: float, E1, nu1, E2, nu2) -> float:
    """Plane-strain Hertz line contact half-width a = √(4 w R / (π E*)) (Johnson 1985, eq. 4.43)."""
    R = 1.0 / (1.0 / radius_1_m + 1.0 / radius_2_m)
    Estar = 1.0 / ((1 - nu1**2) / E1 + (1 - nu2**2) / E2)
    return float(np.sqrt(4.0 * line_load_N_per_m * R / (np.pi * Estar)))


# --------------------------------------------------------------------------- per-body model


@dataclass(eq=False)
class FlankGrid:
    """Contact-grid nodes on one loaded tooth's involute, uniform in the arc length ℓ = ρ²/(2 r_b)."""

    tooth: int
    ell_m: np.ndarray
    spacing_m: float
    hat_integral_m: np.ndarray
    offset: int  # first row in the body's compliance matrix


@dataclass(eq=False)
class BodyModel:
    name: str
    outline: ToothOutline
    body: ElasticBody
    grids: dict[int, FlankGrid]
    compliance_m_per_Pa: np.ndarray  # mean normal approach at node k per unit nodal pressure at l
    n_elements: int
    timings_s: dict
    flank: FlankOutline | None = None  # the modified loaded flank; None: the sharp, generated involute
    stress: object = None  # .stresses.BodyStressModel when the stresses are asked for (build_body(stress_ops=True))

    def tooth_frame_to_body(self, tooth: int, xy: np.ndarray) -> np.ndarray:
        return rotate_cw(np.atleast_2d(xy), tooth * 2 * np.pi / self.outline.z)


def _ell(outline: ToothOutline, roll_m):
    return np.asarray(roll_m) ** 2 / (2.0 * outline.base_radius_m)


def _roll(outline: ToothOutline, ell_m):
    return np.sqrt(2.0 * outline.base_radius_m * np.asarray(ell_m))


def _active_roll_ranges(geom: MeshGeometry, name: str) -> dict[int, tuple[float, float]]:
    """Roll-length ranges of contact on the two loaded teeth over one mesh period."""
    s0, s1, s2 = geom.s_start_m, geom.s_start_m + geom.base_pitch_m, geom.s_end_m
    if name == "pinion":  # pair 1 is on the clockwise neighbour (+1): it entered one period earlier
        return {0: (s0, s1), 1: (min(s1, s2), s2)}
    L = geom.loa_length_m
    return {0: (L - s1, L - s0), -1: (L - s2, L - min(s1, s2))}


def _layer_materials(substrate: Material, coating: Coating | None, coated: bool):
    if coating is None or not coated:
        return {SUBSTRATE: (substrate.youngs_modulus_Pa, substrate.poisson_ratio),
                LAYER: (substrate.youngs_modulus_Pa, substrate.poisson_ratio)}
    return {SUBSTRATE: (substrate.youngs_modulus_Pa, substrate.poisson_ratio),
            LAYER: (coating.youngs_modulus_Pa, coating.poisson_ratio)}


def structured_layer(settings: FEStiffnessSettings, thickness_m: float) -> bool:
    """Whether the layer is meshed as a structured strip (``settings.layer_mesh``; "auto": when
    elements_through_layer isotropic elements through it would be finer than the contact band)."""
    if settings.layer_mesh == "auto":
        return thickness_m / settings.elements_through_layer < settings.contact_size_m
    return settings.layer_mesh == "structured"


def _mesh_sizes(settings: FEStiffnessSettings, thickness_m: float, module_m: float) -> SectorMeshSizes:
    near = min(settings.contact_size_m, thickness_m / settings.elements_through_layer)
    far = min(thickness_m * settings.layer_far_size_factor / settings.elements_through_layer, settings.tooth_size_m)
    if structured_layer(settings, thickness_m):
        # along the surface the strip keeps the band size on the band and ≥ 4 band sizes elsewhere
        far = min(max(far, 4.0 * settings.contact_size_m), settings.tooth_size_m)
        return SectorMeshSizes(settings.contact_size_m, near, far, settings.tooth_size_m, settings.rim_size_m,
                               settings.growth_rate, tooth_zone_m=module_m, layer_structured=True,
                               layer_through=settings.elements_through_layer, layer_along_far_m=far)
    return SectorMeshSizes(settings.contact_size_m, near, far, settings.tooth_size_m, settings.rim_size_m,
                           settings.growth_rate, tooth_zone_m=module_m)


LOADED_TEETH = {"pinion": (0, 1), "gear": (0, -1)}  # (pair 0, pair 1) tooth indices


@lru_cache(maxsize=8)
def _cached_mesh(spec, name: str, thickness_m: float, n_teeth: int, bands: tuple, sizes: SectorMeshSizes,
                 full_rim: bool, mods: FlankModifications | None = None) -> TriMesh:
    """The gear's mesh; ``mods`` (this gear's modifications) None: the sharp outline, ``bands`` in roll
    length (a sharp pair); otherwise the flank as made on every tooth (of a pair where either gear is
    modified), ``bands`` in the flank coordinate ℓ: (tooth, (lo, hi)) or (tooth, (lo, hi), fine) with
    ``fine`` True for a range meshed at the tip-rounding contact's size."""
    outline = pair_outlines(spec)[0 if name == "pinion" else 1]
    flank = None
    if mods is not None:
        from ...geometry import mesh_geometry

        flank = flank_outline(outline, mesh_geometry(spec), mods)
    try:
        if flank is None:
            sector = gear_sector(outline, sector_teeth(n_teeth, LOADED_TEETH[name]), thickness_m,
                                 {k: [tuple(b)] for k, b in bands}, full_rim=full_rim)
        else:
            normal, fine = {}, {}
            for k, b, *f in bands:
                (fine if f and f[0] else normal).setdefault(k, []).append(tuple(b))
            sector = gear_sector(outline, sector_teeth(n_teeth, LOADED_TEETH[name]), thickness_m, normal,
                                 full_rim=full_rim, flank=flank, edge_knot_m=max(2.0 * sizes.edge_contact_m, 1e-6),
                                 fine_bands=fine)
    except ModificationError as exc:
        raise FEModelError(f"modifications: {exc}") from None
    except ValueError as exc:
        raise FEModelError(f"settings.teeth_per_gear={n_teeth}: {exc}") from None
    return mesh_sector(sector, sizes)


def _flank_facets(body: ElasticBody, outline: ToothOutline, tooth: int, ell_lo: float, ell_hi: float,
                  tol_m: float = 0.2e-6) -> np.ndarray:
    """Boundary facets on the right-flank involute of ``tooth`` with ℓ in [ell_lo, ell_hi]."""
    bf = body.mesh.boundary_facets()
    v = body.mesh.facets[:, bf]
    ok = np.ones(len(bf), dtype=bool)
    for end in (0, 1):
        xy = rotate_cw(body.mesh.p[:, v[end]].T, -tooth * 2 * np.pi / outline.z)
        R = np.hypot(xy[:, 0], xy[:, 1])
        on_inv = (xy[:, 0] > 0) & (R >= outline.form_radius_m * (1 - 1e-9)) & (R <= outline.tip_radius_m * (1 + 1e-9))
        psi = outline.involute_half_angle_rad(np.maximum(R, outline.base_radius_m))
        on_inv &= np.abs(np.arctan2(xy[:, 0], xy[:, 1]) - psi) * R < tol_m
        ell = (R**2 - outline.base_radius_m**2) / (2 * outline.base_radius_m)
        ok &= on_inv & (ell >= ell_lo - 1e-12) & (ell <= ell_hi + 1e-12)
    return bf[ok]


def _ell_of_points(outline: ToothOutline, tooth: int):
    """Involute arc length ℓ = (R² − r_b²)/(2 r_b) of body-frame points (rotation invariant)."""
    rb = outline.base_radius_m

    def ell(points):
        return (np.sum(np.asarray(points) ** 2, axis=1) - rb**2) / (2 * rb)

    return ell


def _hat_weights(outline: ToothOutline, tooth: int, grid_ell: np.ndarray, spacing: float):
    """weight_fn for facet_traction_operator: hat_k(ℓ(x)) × inward normal at x (body frame)."""
    beta = tooth * 2 * np.pi / outline.z
    rb = outline.base_radius_m

    def weight(points):
        xy = rotate_cw(points, -beta)
        R2 = np.sum(xy**2, axis=1)
        roll = np.sqrt(np.maximum(R2 - rb**2, 0.0))
        ell = roll**2 / (2 * rb)
        _, tang = involute_points(outline, roll)
        inward = rotate_cw(-outward_normal_right_flank(tang), beta)
        hat = np.clip(1.0 - np.abs(ell[None, :] - grid_ell[:, None]) / spacing, 0.0, None)
        return hat[:, :, None] * inward[None, :, :]

    return weight


def _flank_compliance(body: ElasticBody, grids: dict[int, FlankGrid], ops: dict, chunk: int = 96) -> np.ndarray:
    """C = diag(1/∫φ) G K⁻¹ Gᵀ for all grid nodes of the body (one solve per node, chunked)."""
    import scipy.sparse as sp

    G = sp.vstack([ops[k] for k in grids]).tocsr()
    n = G.shape[0]
    C = np.zeros((n, n))
    # on the free DOFs only: a clamped DOF's load is dropped and its displacement is zero, so the
    # loads and G U are the same numbers without the body-sized arrays (docs/fe.md §5, cost)
    Gf = G[:, body.free_dofs].tocsr()
    GfT = Gf.T.tocsc()
    for c0 in range(0, n, chunk):
        C[:, c0:c0 + chunk] = Gf @ body.solve_free(GfT[:, c0:c0 + chunk].toarray())
    C = 0.5 * (C + C.T)
    m = np.concatenate([g.hat_integral_m for g in grids.values()])
    return C / m[:, None]


class FEModificationError(FEModelError):
    """A flank modification the FE mesh cannot represent; ``gear`` and ``item`` (as in
    :class:`coatgear.tooth_modifications.ModificationError`) let the config layer name its key."""

    def __init__(self, message: str, gear: str, item: str, reason: str):
        super().__init__(message)
        self.gear, self.item, self.reason = gear, item, reason


def pair_flanks(geom: MeshGeometry, modifications: PairModifications | None) -> tuple | None:
    """The two loaded flanks as made (:func:`coatgear.tooth_modifications.flank_outline`), or None for
    the sharp, unmodified pair (which then takes exactly the code path it always had)."""
    if modifications is None or modifications.is_unmodified:
        return None
    pin_o, gear_o = pair_outlines(geom)
    try:
        return (flank_outline(pin_o, geom, modifications.pinion), flank_outline(gear_o, geom, modifications.gear))
    except ModificationError as exc:
        raise FEModelError(f"modifications: {exc}") from None


def _nominal_frame(outline: ToothOutline, roll_m: float):
    """Point, inward normal and tangent (towards the tip) of the *generated* involute at roll ρ (tooth
    frame): the rigid-mesh contact point of both extended involutes, which the two bodies share."""
    xy, tg = involute_points(outline, np.array([roll_m]))
    return xy[0], -outward_normal_right_flank(tg)[0], tg[0]


def _profile(flank: FlankOutline, ell_c: float, span_m: float, n: int = 1201):
    """(ℓ, xy) of the flank as made around ℓ_c ± span (tooth frame), then the top land past its end."""
    lo, hi = max(ell_c - span_m, flank.ell_form_m), min(ell_c + span_m, flank.ell_end_m)
    ell = np.linspace(lo, hi, n) if hi > lo else np.array([flank.ell_end_m])
    xy, _ = flank.points(ell)
    if ell_c + span_m > flank.ell_end_m:
        r, psi = flank.land_radius_m, flank.land_half_angle_rad
        ang = np.linspace(psi, psi - 4 * span_m / r, 200)[1:]
        ell = np.concatenate([ell, flank.ell_end_m + r * (psi - ang)])
        xy = np.vstack([xy, np.column_stack([r * np.sin(ang), r * np.cos(ang)])])
    return ell, xy


def _frame_coords(xy, P, d, t, sign):
    return sign * (xy - P) @ t, (xy - P) @ d


def touching_point(geom: MeshGeometry, flanks: tuple, s_m: float, span_m: float = 0.4e-3, n_profile: int = 801,
                   n_xi: int = 4001):
    """Where a pair at LOA position s touches first: (ℓ on the pinion, ℓ on the gear, unloaded gap, ξ).

    Both flanks as made are laid into the common frame of the rigid mesh (origin at the LOA point
    of the extended involutes, ξ along the pinion's tangent, η along each body's inward normal);
    the gap η_p(ξ) + η_g(ξ) is smallest at the touching point.  On conjugate unmodified involutes
    it is ξ = 0 with zero gap; with relief it is the relief there; on a tip rounding it lies on
    the arc (the separation of :func:`coatgear.tooth_modifications.pair_separation`, measured
    along the line of action instead of the mate's normal: the same to second order in the
    mate's rotation, docs/modifications.md §3).
    """
    fp, fg = flanks
    L = geom.loa_length_m
    Pp, dp, tp = _nominal_frame(fp.outline, s_m)
    Pg, dg, tg = _nominal_frame(fg.outline, L - s_m)
    lp, xp = _profile(fp, float(_ell(fp.outline, s_m)), span_m, n_profile)
    lg, xg = _profile(fg, float(_ell(fg.outline, L - s_m)), span_m, n_profile)
    xi_p, eta_p = _frame_coords(xp, Pp, dp, tp, 1.0)
    xi_g, eta_g = _frame_coords(xg, Pg, dg, tg, -1.0)
    op, og = np.argsort(xi_p), np.argsort(xi_g)
    lo, hi = max(xi_p.min(), xi_g.min()), min(xi_p.max(), xi_g.max())
    xi = np.linspace(lo, hi, n_xi)
    gap = np.interp(xi, xi_p[op], eta_p[op]) + np.interp(xi, xi_g[og], eta_g[og])
    k = int(np.argmin(gap))
    return (float(np.interp(xi[k], xi_p[op], lp[op])), float(np.interp(xi[k], xi_g[og], lg[og])), float(gap[k]),
            float(xi[k]))


def _touched_ranges(geom: MeshGeometry, flanks: tuple, name: str):
    """ℓ ranges of the touching points on the two loaded teeth of one body over one mesh period, and,
    per tooth, the ℓ range (or None) of the touching points where either flank touches on its tip
    rounding (both bodies need the rounding contact's fine grid there)."""
    mods = PairModifications(*(f.flank_modifications for f in flanks))
    return _touched_ranges_cached(geom.spec, mods)[name]


@lru_cache(maxsize=16)
def _touched_ranges_cached(spec, mods: PairModifications, n: int = 121) -> dict:
    from ...geometry import mesh_geometry

    geom = mesh_geometry(spec)
    flanks = pair_flanks(geom, mods)
    s0, s1, s2 = geom.s_start_m, geom.s_start_m + geom.base_pitch_m, geom.s_end_m
    result = {}
    for which, name in enumerate(("pinion", "gear")):
        out, fine = {}, {}
        for j, (tooth, (a, b)) in enumerate(zip(LOADED_TEETH[name], ((s0, s1), (min(s1, s2), s2)))):
            pts = result.get(("pts", j))
            if pts is None:  # the same touching points serve both bodies
                pts = result[("pts", j)] = [touching_point(geom, flanks, float(s), n_profile=401, n_xi=2001)
                                            for s in np.linspace(a, b, n)]
            ell = [p[which] for p in pts]
            out[tooth] = (min(ell), max(ell))
            on_round = [p[which] for p in pts if any(f.edge_kind == "rounding" and p[i] > f.ell_tip_form_m
                                                     for i, f in enumerate(flanks))]
            fine[tooth] = (min(on_round), max(on_round)) if on_round else None
        result[name] = (out, fine)
    return result


def pair_edge_scales(geom: MeshGeometry, flanks: tuple, substrate: Material, torque_pinion_Nm: float,
                     settings: FEStiffnessSettings, spacing_m: float) -> tuple[float, float, float]:
    """The finest :func:`edge_scales` of the pair's roundings (both bodies share the contact)."""
    scales = [edge_scales(geom, nm, f, substrate, torque_pinion_Nm, settings, spacing_m)
              for nm, f in zip(("pinion", "gear"), flanks)]
    rounded = [sc for sc, f in zip(scales, flanks) if f.edge_kind == "rounding"]
    return min(rounded) if rounded else scales[0]


def edge_scales(geom: MeshGeometry, name: str, flank: FlankOutline, substrate: Material, torque_pinion_Nm: float,
                settings: FEStiffnessSettings, spacing_m: float) -> tuple[float, float, float]:
    """(grid spacing, element size, refined zone) on a tip rounding, from its Hertz half-width a_r at the
    full load: R = 1/(1/ρ_r + 1/ρ_mate), the mate's roll at the far end of the path (Johnson 1985, eq.
    4.43).  No rounding: the flank's spacing and size."""
    if flank is None or flank.edge_kind != "rounding":
        return spacing_m, settings.contact_size_m, 0.0
    w = torque_pinion_Nm / geom.base_radius_pinion_m / geom.spec.face_width_m
    rho_mate = geom.loa_length_m - geom.s_end_m if name == "pinion" else geom.s_start_m
    E, nu = substrate.youngs_modulus_Pa, substrate.poisson_ratio
    a_r = hertz_half_width_m(w, flank.rounding_radius_m, rho_mate, E, nu, E, nu)
    spacing = min(a_r / settings.edge_grid_per_half_width, spacing_m)
    size = min(spacing / settings.grid_min_spacing_elements, settings.contact_size_m)
    return spacing, size, 3.0 * a_r


def _check_rounding(name: str, flank: FlankOutline | None, thickness_m: float, settings: FEStiffnessSettings,
                    edge_size_m: float):
    """A rounding the mesh can represent: its radius at least 4 contact elements and 1.5 layer thicknesses
    (the layer's inner offset, radius ρ_r − t, must not fold), its own elements ≥ 0.2 µm."""
    if flank is None or flank.edge_kind != "rounding":
        return
    rr = flank.rounding_radius_m
    need = max(4.0 * settings.contact_size_m, 1.5 * thickness_m)
    if rr < need:
        reason = (f"too small for the FE mesh: it needs a radius of at least {need * 1e3:.4g} mm (4 × "
                  f"stiffness.fe.contact_size_um = {settings.contact_size_m * 1e6:g} um and 1.5 × the layer thickness "
                  f"{thickness_m * 1e6:g} um)")
        raise FEModificationError(f"{name}.tip_rounding = {rr * 1e3:.6g} mm: {reason}", name, "tip_rounding", reason)
    if edge_size_m < 0.2e-6:
        reason = (f"its contact would need elements of {edge_size_m * 1e6:.3g} um < 0.2 um "
                  f"(settings.edge_grid_per_half_width={settings.edge_grid_per_half_width:g})")
        raise FEModificationError(f"{name}.tip_rounding = {rr * 1e3:.6g} mm: {reason}", name, "tip_rounding", reason)


def _body_plan(geom: MeshGeometry, name: str, coating: Coating | None, settings: FEStiffnessSettings,
               margin_m: float, flanks: tuple | None = None, substrate: Material | None = None,
               torque_pinion_Nm: float | None = None):
    """Everything decided before meshing one body: outline, layer thickness, refined bands (ℓ ranges
    and roll ranges), mesh sizes; raises FEModelError for a layer or mesh the settings cannot make.

    ``flanks`` (:func:`pair_flanks`) None: the sharp pair, bands in roll length.  Otherwise the
    touched ranges come from :func:`touching_point`, the bands are in the flank coordinate ℓ for a
    modified gear (roll length for an unmodified one), and a tip rounding has its own sizes."""
    outline = pair_outlines(geom)[0 if name == "pinion" else 1]
    thickness = coating.thickness_m if coating is not None else settings.uncoated_layer_thickness_m
    _check_layer(thickness, settings)
    if flanks is not None:
        from dataclasses import replace as _replace

        flank = flanks[0 if name == "pinion" else 1]
        spacing, _, _ = contact_scales(geom, substrate, coating, torque_pinion_Nm, settings)
        for nm, f in zip(("pinion", "gear"), flanks):
            _check_rounding(nm, f, thickness, settings,
                            edge_scales(geom, nm, f, substrate, torque_pinion_Nm, settings, spacing)[1])
        e_spacing, e_size, e_zone = pair_edge_scales(geom, flanks, substrate, torque_pinion_Nm, settings, spacing)
        touched, fine = _touched_ranges(geom, flanks, name)
        ranges = {k: (max(lo - margin_m, flank.ell_form_m), min(hi + margin_m, flank.ell_end_m))
                  for k, (lo, hi) in touched.items()}
        fine_margin = e_zone + 4 * e_spacing  # the rounding contact's half-width a_r is e_zone / 3
        fine = {k: (max(r[0] - fine_margin, ranges[k][0]), min(r[1] + fine_margin, ranges[k][1]))
                for k, r in fine.items() if r is not None}
        bands = tuple(sorted([(k, (float(lo), float(hi))) for k, (lo, hi) in ranges.items()]
                             + [(k, (float(lo), float(hi)), True) for k, (lo, hi) in fine.items()]))
        sizes = _mesh_sizes(settings, thickness, geom.spec.module_m)
        if fine:
            sizes = _replace(sizes, edge_contact_m=e_size, edge_zone_m=e_zone)
        _check_mesh_budget(name, outline, ranges, sizes, thickness, settings)
        return outline, thickness, ranges, bands, sizes
    ell_form = float(_ell(outline, np.sqrt(max(outline.form_radius_m**2 - outline.base_radius_m**2, 0.0))))
    ell_tip = float(_ell(outline, np.sqrt(outline.tip_radius_m**2 - outline.base_radius_m**2)))
    ranges = {}
    for tooth, (r_lo, r_hi) in _active_roll_ranges(geom, name).items():
        lo = max(float(_ell(outline, r_lo)) - margin_m, ell_form)
        hi = min(float(_ell(outline, r_hi)) + margin_m, ell_tip)
        ranges[tooth] = (lo, hi)
    bands = tuple(sorted((k, (float(_roll(outline, lo)), float(_roll(outline, hi)))) for k, (lo, hi) in ranges.items()))
    sizes = _mesh_sizes(settings, thickness, geom.spec.module_m)
    _check_mesh_budget(name, outline, ranges, sizes, thickness, settings)
    return outline, thickness, ranges, bands, sizes


def check_fe_model(geom: MeshGeometry, substrate: Material, coating: Coating | None, torque_pinion_Nm: float,
                   settings: FEStiffnessSettings = FEStiffnessSettings(),
                   modifications: PairModifications | None = None) -> None:
    """Every check :func:`fe_stiffness_table` makes before it meshes (inputs, layer thickness against
    the mesh, element budget, a tip rounding the mesh can represent), without meshing: for plan time.
    Raises FEModelError (:class:`FEModificationError` for a modification)."""
    _check_inputs(geom, substrate, coating, torque_pinion_Nm, settings)
    _, _, margin = contact_scales(geom, substrate, coating, torque_pinion_Nm, settings)
    flanks = pair_flanks(geom, modifications)
    for name in ("pinion", "gear"):
        _body_plan(geom, name, coating, settings, margin, flanks, substrate, torque_pinion_Nm)


def build_body(geom: MeshGeometry, name: str, substrate: Material, coating: Coating | None,
               settings: FEStiffnessSettings, spacing_m: float, margin_m: float, flanks: tuple | None = None,
               torque_pinion_Nm: float | None = None, modifications: PairModifications | None = None,
               stress_ops: bool = False) -> BodyModel:
    """Mesh, assemble, factorise one gear and compute its flank-node compliance matrix; ``stress_ops``: keep
    what the stress recovery needs (:mod:`.stresses`: the traction operators, with the tangential one)."""
    t0 = time.perf_counter()
    outline, thickness, ranges, bands, sizes = _body_plan(geom, name, coating, settings, margin_m, flanks, substrate,
                                                          torque_pinion_Nm)
    coated = settings.coat_pinion if name == "pinion" else settings.coat_gear
    flank = None if flanks is None else flanks[0 if name == "pinion" else 1]
    mods = None if flank is None else getattr(modifications, name)
    trimesh = _cached_mesh(geom.spec, name, float(thickness), settings.teeth_per_gear, bands, sizes,
                           settings.full_rim, mods)
    t1 = time.perf_counter()
    r_bore = outline.bore_radius_m
    sag = 2.0 * settings.rim_size_m**2 / (8.0 * r_bore) + 1e-9  # chord sag of bore facets (midpoints inside)
    materials = _layer_materials(substrate, coating, coated)
    if settings.coating_region != "all":
        trimesh = _split_layer(trimesh, outline, ranges, settings.coating_region)
        materials[LAYER_OFF] = materials[SUBSTRATE]
    body = elastic_body(trimesh, materials, settings.plane, settings.element_order,
                        clamped=lambda x: np.abs(np.hypot(x[0], x[1]) - r_bore) < sag)
    t2 = time.perf_counter()
    grids, ops, ops_t, offset = {}, {}, {}, 0
    if flank is not None:
        e_spacing, _, _ = pair_edge_scales(geom, flanks, substrate, torque_pinion_Nm, settings, spacing_m)
        fine_ranges = {b[0]: b[1] for b in bands if len(b) > 2 and b[2]}
    for tooth, (lo, hi) in ranges.items():
        if flank is None:
            n = max(3, int(np.ceil((hi - lo) / spacing_m)) + 1)
            ell = np.linspace(lo, hi, n)
            h = float(ell[1] - ell[0])
            hat_int = np.full(n, h)
            hat_int[[0, -1]] = 0.5 * h
            weights, coord = _hat_weights(outline, tooth, ell, h), _ell_of_points(outline, tooth)
            facets = _flank_facets(body, outline, tooth, lo, hi)
        else:
            ell = _flank_grid(lo, hi, spacing_m, e_spacing, fine_ranges.get(tooth))
            n, h = len(ell), float(spacing_m)
            hat_int = 0.5 * (np.r_[ell[1:], ell[-1]] - np.r_[ell[0], ell[:-1]])
            weights, coord = _hat_weights_flank(flank, outline, tooth, ell), _coordinate_of_points(flank, outline, tooth)
            facets = _flank_facets_flank(body, flank, outline, tooth, lo, hi)
        grids[tooth] = FlankGrid(tooth, ell, h, hat_int, offset)
        offset += n
        if facets.size == 0:
            raise FEModelError(f"{name}: no mesh facets found on the loaded flank of tooth {tooth}")
        ops[tooth] = facet_traction_operator(body, facets, weights, coord_fn=coord, breaks=ell)
        if stress_ops:
            ops_t[tooth] = facet_traction_operator(body, facets, friction_weights(weights), coord_fn=coord, breaks=ell)
    C = _flank_compliance(body, grids, ops)
    t3 = time.perf_counter()
    stress = None
    if stress_ops:
        import scipy.sparse as sp

        stress = body_stress_model(body, sp.vstack([ops[k] for k in grids]).tocsr(),
                                   sp.vstack([ops_t[k] for k in grids]).tocsr(), trimesh.material, materials,
                                   settings.plane, coating is not None and coated, thickness)
    return BodyModel(name, outline, body, grids, C, trimesh.n_elements,
                     {"mesh_s": t1 - t0, "assemble_factorise_s": t2 - t1, "compliance_s": t3 - t2,
                      "n_dofs": body.n_dofs, "n_grid_nodes": offset}, flank, stress)


def _flank_grid(lo: float, hi: float, spacing_m: float, fine_spacing_m: float, fine: tuple | None) -> np.ndarray:
    """Contact-grid nodes in ℓ over [lo, hi]: ``spacing_m`` apart, ``fine_spacing_m`` inside ``fine`` (the
    range a tip rounding's contact reaches, on the rounding or on the mate's flank)."""
    cuts = [lo, hi] if fine is None else [lo, *sorted((max(lo, fine[0]), min(hi, fine[1]))), hi]
    parts = []
    for i, (a, b) in enumerate(zip(cuts[:-1], cuts[1:])):
        if b - a <= 1e-12:
            continue
        h = fine_spacing_m if (fine is not None and i == 1) else spacing_m
        parts.append(np.linspace(a, b, max(3 if fine is None else 2, int(np.ceil((b - a) / h)) + 1)))
    ell = np.concatenate(parts)
    return ell[np.r_[True, np.diff(ell) > 1e-12]]


def _coordinate_of_points(flank: FlankOutline, outline: ToothOutline, tooth: int):
    beta = tooth * 2 * np.pi / outline.z
    return lambda points: flank.coordinate(rotate_cw(np.asarray(points), -beta))[0]


def _flank_facets_flank(body: ElasticBody, flank: FlankOutline, outline: ToothOutline, tooth: int, ell_lo: float,
                        ell_hi: float, tol_m: float = 0.2e-6) -> np.ndarray:
    """Boundary facets on the loaded flank as made (:class:`FlankOutline`) of ``tooth`` with ℓ in [lo, hi]."""
    bf = body.mesh.boundary_facets()
    v = body.mesh.facets[:, bf]
    ok = np.ones(len(bf), dtype=bool)
    for end in (0, 1):
        xy = rotate_cw(body.mesh.p[:, v[end]].T, -tooth * 2 * np.pi / outline.z)
        ell, dist = flank.coordinate(xy)
        ok &= (xy[:, 0] > 0) & (dist < tol_m) & (ell >= ell_lo - 1e-12) & (ell <= ell_hi + 1e-12)
    return bf[ok]


def _hat_weights_flank(flank: FlankOutline, outline: ToothOutline, tooth: int, grid_ell: np.ndarray):
    """weight_fn for facet_traction_operator on a (non-uniform) grid: hat_k(ℓ(x)) × inward normal at x."""
    beta = tooth * 2 * np.pi / outline.z

    def weight(points):
        ell, _ = flank.coordinate(rotate_cw(points, -beta))
        _, n = flank.points(ell)
        inward = rotate_cw(-n, beta)
        i = np.clip(np.searchsorted(grid_ell, ell) - 1, 0, len(grid_ell) - 2)
        f = np.clip((ell - grid_ell[i]) / (grid_ell[i + 1] - grid_ell[i]), 0.0, 1.0)
        inside = (ell >= grid_ell[0] - 1e-15) & (ell <= grid_ell[-1] + 1e-15)
        hat = np.zeros((len(grid_ell), len(ell)))
        cols = np.arange(len(ell))
        hat[i[inside], cols[inside]] = 1.0 - f[inside]
        hat[i[inside] + 1, cols[inside]] += f[inside]
        return hat[:, :, None] * inward[None, :, :]

    return weight


LAYER_OFF = 2  # layer elements that keep the substrate's properties (settings.coating_region diagnostic)


def _split_layer(trimesh: TriMesh, outline: ToothOutline, ranges: dict, region: str) -> TriMesh:
    """Relabel the layer elements outside ``region`` (settings.coating_region) as LAYER_OFF.

    An element is in the loaded band when its centroid, in a loaded tooth's frame, lies on the right
    (+X, loaded) flank with involute arc length ℓ = (R² − r_b²)/(2 r_b) inside that tooth's band
    range; it is on a flank when its centroid radius is at least the form radius.
    """
    c = trimesh.nodes_m[trimesh.triangles].mean(axis=1)
    layer = trimesh.material == LAYER
    if region in ("flanks", "fillets_and_roots"):
        on_flank = np.hypot(c[:, 0], c[:, 1]) >= outline.form_radius_m
        off = layer & (~on_flank if region == "flanks" else on_flank)
        mat = trimesh.material.copy()
        mat[off] = LAYER_OFF
        return TriMesh(trimesh.nodes_m, trimesh.triangles, mat)
    keep_band = region == "loaded_band"
    in_band = np.zeros(len(c), dtype=bool)
    rb = outline.base_radius_m
    for tooth, (lo, hi) in ranges.items():
        xy = rotate_cw(c, -tooth * 2 * np.pi / outline.z)
        ell = (np.sum(xy**2, axis=1) - rb**2) / (2 * rb)
        half_pitch = np.pi / outline.z
        on_tooth = (xy[:, 0] > 0) & (np.abs(np.arctan2(xy[:, 0], xy[:, 1])) < half_pitch)
        in_band |= on_tooth & (ell >= lo) & (ell <= hi)
    off = layer & (~in_band if keep_band else in_band)
    mat = trimesh.material.copy()
    mat[off] = LAYER_OFF
    return TriMesh(trimesh.nodes_m, trimesh.triangles, mat)


def _check_mesh_budget(name, outline: ToothOutline, ranges, sizes: SectorMeshSizes, thickness_m: float,
                       settings: FEStiffnessSettings):
    """Refuse meshes that would be too large: estimated triangles of the refined band and of the layer
    along the toothed outline, each with its graded transition (≈ 2.3 L/h (t/h + 1/growth))."""
    band_m = sum(hi - lo for lo, hi in ranges.values())
    outline_m = settings.teeth_per_gear * (2.6 * (outline.tip_radius_m - outline.root_radius_m)
                                           + 2 * np.pi * outline.root_radius_m / outline.z)
    hf = sizes.layer_far_m
    if sizes.layer_structured:  # strip: 2 triangles per cell, layer_through cells through it
        h = sizes.contact_m
        n_band = 2.3 * band_m / h / sizes.growth_rate + 2 * sizes.layer_through * band_m / h
        n_outline = 2.3 * outline_m / hf / sizes.growth_rate + 2 * sizes.layer_through * outline_m / hf
    else:
        h = min(sizes.contact_m, sizes.layer_near_m)
        n_band = 2.3 * band_m / h * (thickness_m / h + 1.0 / sizes.growth_rate)
        n_outline = 2.3 * outline_m / hf * (thickness_m / hf + 1.0 / sizes.growth_rate)
    n_est = n_band + n_outline
    if sizes.edge_contact_m > 0:  # the refined part of a tip rounding (≈ 0.2 mm of arc per loaded tooth)
        he = sizes.edge_contact_m
        n_est += 2 * 2.3 * 0.2e-3 / he * (sizes.edge_zone_m / he + 1.0 / sizes.growth_rate)
    if n_est > settings.max_elements:
        raise FEModelError(f"{name}: the mesh would need about {n_est:.3g} triangles > settings.max_elements="
                           f"{settings.max_elements} (coating.thickness_m={thickness_m!r}, settings.contact_size_m="
                           f"{settings.contact_size_m!r}, settings.elements_through_layer={settings.elements_through_layer})")


def _check_layer(thickness_m: float, settings: FEStiffnessSettings):
    if not np.isfinite(thickness_m) or thickness_m <= 0:
        raise FEModelError(f"coating.thickness_m={thickness_m!r}: the FE model needs a layer thickness > 0 "
                           "(use coating=None for an uncoated pair)")
    h = thickness_m / settings.elements_through_layer
    if h < 1e-6:
        raise FEModelError(f"coating.thickness_m={thickness_m!r}: layer thinner than the mesh allows "
                           f"(settings.elements_through_layer={settings.elements_through_layer} elements through it "
                           f"would be {h:.3g} m < 1 µm; the FE model needs t ≥ {settings.elements_through_layer} µm)")
    if thickness_m > 0.5e-3:
        raise FEModelError(f"coating.thickness_m={thickness_m!r}: layer thicker than the FE model supports (0.5 mm)")


# --------------------------------------------------------------------------- contact per position


@dataclass(frozen=True)
class _Side:
    """One body's grid nodes of one pair inside the contact window (physical ξ ascending)."""

    rows: np.ndarray  # rows in the body's compliance matrix
    xi_m: np.ndarray
    eta_m: np.ndarray
    xy_m: np.ndarray  # body-frame positions
    weight_m: np.ndarray  # ∫ hat dℓ


def _contact_frame(outline: ToothOutline, tooth: int, roll_m: float):
    """Contact point, inward normal, tangent towards the tip (body frame)."""
    xy, tg = involute_points(outline, np.array([roll_m]))
    beta = tooth * 2 * np.pi / outline.z
    d = -outward_normal_right_flank(tg)
    return rotate_cw(xy, beta)[0], rotate_cw(d, beta)[0], rotate_cw(tg, beta)[0]


def _window_side(bm: BodyModel, tooth: int, roll_c: float, half_window_m: float, sign: float) -> _Side:
    g = bm.grids[tooth]
    ell_c = float(_ell(bm.outline, roll_c))
    sel = np.flatnonzero(np.abs(g.ell_m - ell_c) <= half_window_m)
    if sel.size < 3:
        raise FEModelError(f"{bm.name}: contact window at roll {roll_c:.6g} m lies outside the meshed band")
    P, d, t = _contact_frame(bm.outline, tooth, roll_c)
    xy, _ = involute_points(bm.outline, _roll(bm.outline, g.ell_m[sel]))
    xy = bm.tooth_frame_to_body(tooth, xy)
    xi = sign * (xy - P) @ t
    eta = (xy - P) @ d
    order = np.argsort(xi)
    sel = sel[order]
    return _Side(g.offset + sel, xi[order], eta[order], xy[order], g.hat_integral_m[sel])


def _depth_profile(bm: BodyModel, tooth: int, roll_c: float, sign: float, span_m: float):
    """(ξ, η) of the real outline near the contact: involute, then the tip circle beyond the tip corner."""
    o = bm.outline
    P, d, t = _contact_frame(o, tooth, roll_c)
    rb = o.base_radius_m
    roll_tip = np.sqrt(o.tip_radius_m**2 - rb**2)
    roll_form = np.sqrt(max(o.form_radius_m**2 - rb**2, 0.0))
    d_roll = 2.0 * span_m * rb / max(roll_c, 1e-4) + 2 * span_m
    rolls = np.linspace(max(roll_c - d_roll, roll_form), min(roll_c + d_roll, roll_tip), 801)
    xy, _ = involute_points(o, rolls)
    psi_tip = o.involute_half_angle_rad(o.tip_radius_m)
    ang = np.linspace(psi_tip, psi_tip - 4 * span_m / o.tip_radius_m, 200)[1:]
    tip = np.column_stack([o.tip_radius_m * np.sin(ang), o.tip_radius_m * np.cos(ang)])
    pts = bm.tooth_frame_to_body(tooth, np.vstack([xy, tip]))
    xi = sign * (pts - P) @ t
    eta = (pts - P) @ d
    order = np.argsort(xi)
    return xi[order], eta[order]


@dataclass(frozen=True)
class PositionResult:
    theta_p_rad: float
    force_N: tuple  # per pair, torque-equivalent normal force
    half_width_m: tuple
    peak_pressure_Pa: tuple
    iterations: int
    touching: tuple = ()  # modified pair: per pair (ℓ pinion, ℓ gear, unloaded gap) of the touching point
    own_stiffness_N_per_m: tuple = ()  # modified pair: per pair, its stiffness without its separation (below)
    loads: tuple = ()  # keep_loads: per pair (pinion ContactLoad, gear ContactLoad), for the stresses


def _window_side_flank(bm: BodyModel, tooth: int, roll_nominal: float, ell_c: float, half_window_m: float,
                       sign: float) -> _Side:
    """As :func:`_window_side` on a flank as made: the nodes within ±half window of the touching point ℓ_c,
    in the frame of the nominal (extended-involute) contact point."""
    g = bm.grids[tooth]
    sel = np.flatnonzero(np.abs(g.ell_m - ell_c) <= half_window_m)
    if sel.size < 3:
        raise FEModelError(f"{bm.name}: contact window at ℓ = {ell_c:.6g} m lies outside the meshed band")
    P, d, t = _contact_frame(bm.outline, tooth, roll_nominal)
    xy, _ = bm.flank.points(g.ell_m[sel])
    xy = bm.tooth_frame_to_body(tooth, xy)
    xi, eta = _frame_coords(xy, P, d, t, sign)
    order = np.argsort(xi)
    sel = sel[order]
    return _Side(g.offset + sel, xi[order], eta[order], xy[order], g.hat_integral_m[sel])


def _depth_profile_flank(bm: BodyModel, tooth: int, roll_nominal: float, ell_c: float, sign: float, span_m: float):
    """(ξ, η) of the outline as made near the touching point ℓ_c: relieved involute, tip edge, top land."""
    P, d, t = _contact_frame(bm.outline, tooth, roll_nominal)
    _, xy = _profile(bm.flank, ell_c, 2.0 * span_m, 1601)
    xi, eta = _frame_coords(bm.tooth_frame_to_body(tooth, xy), P, d, t, sign)
    order = np.argsort(xi)
    return xi[order], eta[order]


def mortar_transfer(xi_master: np.ndarray, xi_slave: np.ndarray, slave_hat_integral_m: np.ndarray,
                    samples_per_cell: int = 16):
    """Force-conserving transfer between the master's and the slave's hat functions (in ξ).

    With M[k, l] = ∫ φ_k φ_l dξ (master hat k, slave hat l), the slave's nodal pressures are
    p_l = Σ_k M[k, l] p_k / ∫φ_l (its nodal forces are the master's, so the two bodies carry the
    same load), and the slave's approach at master node k is its φ_k-weighted mean,
    Σ_l M[k, l] u_l / Σ_l M[k, l].  Pointwise interpolation (the sharp pair's transfer) aliases a
    pressure whose grid is finer on one body than on the other, as near a tip rounding, where the
    fine zones of the two flanks slide past each other.  Returns (T_gp, T_pg).
    """
    lo, hi = min(xi_master[0], xi_slave[0]), max(xi_master[-1], xi_slave[-1])
    h = min(np.min(np.diff(xi_master)), np.min(np.diff(xi_slave)))
    x = np.linspace(lo, hi, int(np.ceil((hi - lo) / h * samples_per_cell)) + 1)
    eye_m, eye_s = np.eye(len(xi_master)), np.eye(len(xi_slave))
    phi_m = np.array([np.interp(x, xi_master, e, left=0.0, right=0.0) for e in eye_m])
    phi_s = np.array([np.interp(x, xi_slave, e, left=0.0, right=0.0) for e in eye_s])
    w = np.full(len(x), x[1] - x[0])
    w[[0, -1]] *= 0.5
    M = (phi_m * w) @ phi_s.T  # (n_master, n_slave)
    T_gp = M.T / slave_hat_integral_m[:, None]
    row = M.sum(axis=1)
    T_pg = np.where(row[:, None] > 0, M / np.where(row > 0, row, 1.0)[:, None], 0.0)
    # a master node beyond the slave's nodes takes the nearest slave value (as the sharp pair's "clamp")
    far = row <= 0
    if far.any():
        T_pg[far, np.where(xi_master[far] < xi_slave[0], 0, len(xi_slave) - 1)] = 1.0
    return T_gp, T_pg


def solve_position(geom: MeshGeometry, pin: BodyModel, gear: BodyModel, s_pairs_m: list[float], torque_Nm: float,
                   half_window_m: float, keep_loads: bool = False) -> PositionResult:
    """Contact solve of all pairs in contact at one instant (shared pinion rotation θ_p).

    A modified pair (``pin.flank`` set) centres each pair's contact window on its touching point
    (:func:`touching_point`) and takes the initial gap from the flanks as made; a pair that the
    relief keeps open carries no load.  The sharp pair keeps its windows at the LOA point."""
    b = geom.spec.face_width_m
    L = geom.loa_length_m
    pin_teeth, gear_teeth = LOADED_TEETH["pinion"], LOADED_TEETH["gear"]
    blocks, touch = [], []
    for j, s in enumerate(s_pairs_m):
        if pin.flank is None:
            sp_ = _window_side(pin, pin_teeth[j], s, half_window_m, +1.0)
            sg = _window_side(gear, gear_teeth[j], L - s, half_window_m, -1.0)
            xi_g, eta_g = _depth_profile(gear, gear_teeth[j], L - s, -1.0, half_window_m)
            xi_c = 0.0
        else:
            ell_p, ell_g, gap_min, xi_c = touching_point(geom, (pin.flank, gear.flank), s)
            touch.append((ell_p, ell_g, gap_min))
            sp_ = _window_side_flank(pin, pin_teeth[j], s, ell_p, half_window_m, +1.0)
            sg = _window_side_flank(gear, gear_teeth[j], L - s, ell_g, half_window_m, -1.0)
            xi_g, eta_g = _depth_profile_flank(gear, gear_teeth[j], L - s, ell_g, -1.0, half_window_m)
        gap0 = sp_.eta_m + np.interp(sp_.xi_m, xi_g, eta_g)
        _, d_c, _ = _contact_frame(pin.outline, pin_teeth[j], s)
        arm = sp_.xy_m[:, 0] * d_c[1] - sp_.xy_m[:, 1] * d_c[0]
        arm = arm * np.sign(arm[np.argmin(np.abs(sp_.xi_m - xi_c))])
        if pin.flank is None:
            T_gp = interpolation_matrix(sp_.xi_m, sg.xi_m, "zero")  # gear nodal pressures from master
            T_pg = interpolation_matrix(sg.xi_m, sp_.xi_m, "clamp")  # gear displacement at master nodes
        else:
            T_gp, T_pg = mortar_transfer(sp_.xi_m, sg.xi_m, sg.weight_m)
        blocks.append((sp_, sg, gap0, arm, T_gp, T_pg))
    n = [len(bk[0].rows) for bk in blocks]
    C = np.zeros((sum(n), sum(n)))
    o = np.cumsum([0] + n)
    for i, (pi, gi, _, _, Tgp_i, Tpg_i) in enumerate(blocks):
        for j, (pj, gj, _, _, Tgp_j, _) in enumerate(blocks):
            Cp = pin.compliance_m_per_Pa[np.ix_(pi.rows, pj.rows)]
            Cg = gear.compliance_m_per_Pa[np.ix_(gi.rows, gj.rows)]
            C[o[i]:o[i + 1], o[j]:o[j + 1]] = Cp + Tpg_i @ Cg @ Tgp_j
    gap0 = np.concatenate([bk[2] for bk in blocks])
    arm = np.concatenate([bk[3] for bk in blocks])
    w = b * np.concatenate([bk[0].weight_m for bk in blocks])
    sol = solve_contact(C, gap0, arm, w, torque_Nm)
    r_bp = geom.base_radius_pinion_m
    own = ()
    if pin.flank is not None:
        # Each pair's own stiffness, for the per-pair mesh model (docs/model.md §7), which adds every pair's
        # separation itself: the same contact problem with each pair's gap lowered by its unloaded gap at the
        # touching point (the separation the dynamics adds back), so that every pair touches at zero load, as
        # on the sharp pair; k_j = F_j/(r_bp θ). The flanks' shape across the contact (the rounding's
        # curvature) stays. (Not the smallest nodal gap: on conjugate flanks that is the surface mesh's
        # 10 nm scatter, not a separation.)
        shift = np.concatenate([np.full(len(bk[2]), t[2]) for bk, t in zip(blocks, touch)])
        free = solve_contact(C, gap0 - shift, arm, w, torque_Nm)
        own = tuple(float(np.sum(free.pressure_Pa[o[i]:o[i + 1]] * w[o[i]:o[i + 1]] * arm[o[i]:o[i + 1]])
                          / r_bp / (r_bp * free.rigid)) for i in range(len(blocks)))
    forces, widths, peaks = [], [], []
    for i, bk in enumerate(blocks):
        sl = slice(o[i], o[i + 1])
        act = sol.active[sl]
        if act.any() and (act[0] or act[-1]):
            raise FEModelError(f"contact zone of pair {i} at s={s_pairs_m[i]:.6g} m reaches the contact window "
                               f"edge: increase settings.window_half_widths")
        forces.append(float(np.sum(sol.pressure_Pa[sl] * w[sl] * arm[sl]) / r_bp))
        xi = bk[0].xi_m[act]
        widths.append(float(0.5 * (xi.max() - xi.min())) if xi.size else 0.0)
        peaks.append(float(sol.pressure_Pa[sl].max()))
    loads = ()
    if keep_loads:  # the gear's nodal pressures by the same transfer that carried its displacement (T_gp)
        loads = tuple((ContactLoad(bk[0].rows, sol.pressure_Pa[o[i]:o[i + 1]].copy(), bk[0].xy_m),
                       ContactLoad(bk[1].rows, bk[4] @ sol.pressure_Pa[o[i]:o[i + 1]], bk[1].xy_m))
                      for i, bk in enumerate(blocks))
    return PositionResult(sol.rigid, tuple(forces), tuple(widths), tuple(peaks), sol.iterations, tuple(touch), own,
                          loads)


# --------------------------------------------------------------------------- public API


def _check_inputs(geom, substrate, coating, torque_pinion_Nm, settings):
    check_model_inputs(geom, substrate, coating, torque_pinion_Nm, settings, FEStiffnessSettings, FEModelError)


def contact_scales(geom: MeshGeometry, substrate: Material, coating: Coating | None, torque_pinion_Nm: float,
                   settings: FEStiffnessSettings) -> tuple[float, float, float]:
    """(grid spacing, half window, band margin) in m from Hertz half-widths at the pitch point, full load.

    Spacing: a_H(E_s)/grid_per_half_width, at least grid_min_spacing_elements × contact_size_m.
    Window: a_H with the softer of substrate and coating, × window_half_widths.  Band margin
    (how far the refined band and the contact grid extend beyond the contact path): the window
    for a layer of E_s/4, plus two grid cells, so one mesh and grid serve every coating modulus
    down to E_s/4 (the mesh is cached and shared between coating cases of one thickness).
    """
    w = torque_pinion_Nm / geom.base_radius_pinion_m / geom.spec.face_width_m
    s = geom.s_pitch_m
    R1, R2 = s, geom.loa_length_m - s
    E, nu = substrate.youngs_modulus_Pa, substrate.poisson_ratio
    a_s = hertz_half_width_m(w, R1, R2, E, nu, E, nu)
    Es = E if coating is None else min(E, coating.youngs_modulus_Pa)
    a_soft = hertz_half_width_m(w, R1, R2, Es, nu, Es, nu)
    spacing = max(a_s / settings.grid_per_half_width, settings.grid_min_spacing_elements * settings.contact_size_m)
    a_margin = hertz_half_width_m(w, R1, R2, 0.25 * E, nu, 0.25 * E, nu)
    return spacing, settings.window_half_widths * a_soft, settings.window_half_widths * max(a_margin, a_soft) + 2 * spacing


def fe_stiffness_table(geom: MeshGeometry, substrate: Material, coating: Coating | None, torque_pinion_Nm: float,
                       settings: FEStiffnessSettings = FEStiffnessSettings(),
                       modifications: PairModifications | None = None) -> tuple[pd.DataFrame, dict]:
    """FE mesh-stiffness table in the normalised form of :mod:`coatgear.stiffness.table`, and metadata.

    Same arguments as :func:`coatgear.stiffness.builtin.builtin_stiffness_table` except the
    settings.  ``coating=None``: uncoated pair (the layer is meshed with substrate properties).
    ``modifications`` (:class:`coatgear.tooth_modifications.PairModifications`): both bodies are
    meshed with their flanks as made (:func:`coatgear.tooth_modifications.flank_outline`), on every
    modelled tooth; None or unmodified: the sharp generated pair.
    Raises :class:`FEModelError` (a ValueError) on bad input or a failed mesh/solve.
    """
    table, meta, _ = _fe_solve(geom, substrate, coating, torque_pinion_Nm, settings, modifications, None)
    return table, meta


def fe_stiffness_and_stresses(geom: MeshGeometry, substrate: Material, coating: Coating | None,
                              torque_pinion_Nm: float, friction_coefficient: float,
                              settings: FEStiffnessSettings = FEStiffnessSettings(),
                              modifications: PairModifications | None = None):
    """:func:`fe_stiffness_table` and, from the same solution, the coating stresses of every loaded pair at
    every position, pinion and gear (:mod:`.stresses`; friction traction μ p, μ = ``friction_coefficient``).

    Returns (table, metadata, stresses DataFrame); the stresses' cost is in ``metadata["timings"]``.
    """
    if not (isinstance(friction_coefficient, (int, float)) and np.isfinite(friction_coefficient)
            and friction_coefficient >= 0):
        raise FEModelError(f"friction_coefficient={friction_coefficient!r}: must be a finite number ≥ 0")
    return _fe_solve(geom, substrate, coating, torque_pinion_Nm, settings, modifications, float(friction_coefficient))


def _fe_solve(geom, substrate, coating, torque_pinion_Nm, settings, modifications, stress_mu):
    _check_inputs(geom, substrate, coating, torque_pinion_Nm, settings)
    t0, c0 = time.perf_counter(), time.process_time()
    spacing, half_window, margin = contact_scales(geom, substrate, coating, torque_pinion_Nm, settings)
    flanks = pair_flanks(geom, modifications)
    with_stress = stress_mu is not None
    pin = build_body(geom, "pinion", substrate, coating, settings, spacing, margin, flanks, torque_pinion_Nm,
                     modifications, stress_ops=with_stress)
    gear = build_body(geom, "gear", substrate, coating, settings, spacing, margin, flanks, torque_pinion_Nm,
                      modifications, stress_ops=with_stress)
    t1 = time.perf_counter()
    phase = phase_grid(settings.n_positions)
    s0, s1 = pair_positions_m(geom, phase)
    in1 = s1 <= geom.s_end_m * (1 + 1e-12)
    k0, k1, results, stress_rows = np.zeros(len(phase)), np.zeros(len(phase)), [], []
    r_bp = geom.base_radius_pinion_m
    stress_wall = stress_cpu = 0.0
    for i in range(len(phase)):
        pairs = [float(s0[i])] + ([float(s1[i])] if in1[i] else [])
        res = solve_position(geom, pin, gear, pairs, torque_pinion_Nm, half_window, keep_loads=with_stress)
        k0[i] = res.force_N[0] / (r_bp * res.theta_p_rad)
        if in1[i]:
            k1[i] = res.force_N[1] / (r_bp * res.theta_p_rad)
        if with_stress:
            w, c = time.perf_counter(), time.process_time()
            stress_rows += position_stress_rows(geom, pin, gear, float(phase[i]), pairs, res, stress_mu)
            stress_wall, stress_cpu = stress_wall + time.perf_counter() - w, stress_cpu + time.process_time() - c
        results.append(res)
    t2 = time.perf_counter()
    table = table_from_pairs(geom, phase, k0, k1)
    if pin.flank is not None:
        own = [[r.own_stiffness_N_per_m[j] if j < len(r.own_stiffness_N_per_m) else 0.0 for r in results]
               for j in range(2)]
        table = with_own_stiffness(table, own[0], own[1])
    timings = {"total_wall_s": t2 - t0, "total_cpu_s": time.process_time() - c0, "bodies_s": t1 - t0,
               "positions_s": t2 - t1, "per_position_s": (t2 - t1) / len(phase)}
    if with_stress:
        timings.update({"stresses_wall_s": stress_wall, "stresses_cpu_s": stress_cpu})
    meta = _metadata(geom, substrate, coating, torque_pinion_Nm, settings, table, pin, gear, results, timings,
                     spacing, half_window)
    stresses = pd.DataFrame(stress_rows) if with_stress else None
    return table, meta, stresses


def position_stress_rows(geom: MeshGeometry, pin: BodyModel, gear: BodyModel, mesh_phase: float, s_pairs_m: list,
                         res: PositionResult, mu: float) -> list[dict]:
    """The stress rows (:mod:`.stresses`) of one solved position: one per loaded pair and gear."""
    from .stresses import body_displacement, contact_peaks

    L = geom.loa_length_m
    # friction along the tangent towards each tooth's own tip: −sign(s_pitch − s) on both bodies (.stresses)
    along_tip = [-mu * float(np.sign(geom.s_pitch_m - s)) for s in s_pairs_m]
    rows = []
    for gi, bm in enumerate((pin, gear)):
        loads = [ld[gi] for ld in res.loads]
        u = body_displacement(bm.body, bm.stress, loads, along_tip)
        teeth = LOADED_TEETH[bm.name]
        for j, (s, load) in enumerate(zip(s_pairs_m, loads)):
            if res.force_N[j] <= 0 or not np.any(load.pressure_Pa > 0):
                continue
            rho = s if gi == 0 else L - s
            _, _, tangent = _contact_frame(bm.outline, teeth[j], rho)
            peaks = contact_peaks(bm.body, bm.stress, u, load, tangent, -1.0 if gi == 0 else 1.0)
            rb = bm.outline.base_radius_m
            mu_p = mu * float(np.sign(geom.s_pitch_m - s))
            rows.append({"mesh_phase": mesh_phase, "pair": j, "gear": bm.name, "s_m": s, "roll_angle_rad": rho / rb,
                         "diameter_m": 2.0 * float(np.hypot(rb, rho)), "normal_force_N": float(res.force_N[j]),
                         "friction_coefficient_signed": mu_p if gi == 0 else -mu_p, **peaks})
    return rows


def _metadata(geom, substrate, coating, torque, settings, table, pin, gear, results, timings, spacing, window):
    a_all = [w for r in results for w in r.half_width_m]
    p_all = [p for r in results for p in r.peak_pressure_Pa]
    return {
        "model": MODEL_NAME,
        "model_version": MODEL_VERSION,
        "substrate": asdict(substrate),
        "coating": None if coating is None else asdict(coating),
        "torque_pinion_Nm": float(torque),
        "normal_force_N": float(torque / geom.base_radius_pinion_m),
        "settings": asdict(settings),
        "mesh": {bm.name: {"n_elements": bm.n_elements, **bm.timings_s} for bm in (pin, gear)},
        "contact_grid_spacing_m": spacing,
        "contact_half_window_m": window,
        "timings": timings,
        "per_position": {
            "theta_p_rad": [r.theta_p_rad for r in results],
            "force_N": [list(r.force_N) for r in results],
            "half_width_m": [list(r.half_width_m) for r in results],
            "peak_pressure_Pa": [list(r.peak_pressure_Pa) for r in results],
        },
        "summary": {**model_summary(table, a_all), "peak_pressure_max_Pa": float(np.max(p_all))},
        **({} if pin.flank is None else {"flanks": {bm.name: _flank_meta(bm.flank) for bm in (pin, gear)},
                                         "touching": [[list(t) for t in r.touching] for r in results]}),
    }


def _flank_meta(flank: FlankOutline) -> dict:
    return {"modified": not flank.is_unmodified, "edge": flank.edge_kind, "ell_form_m": flank.ell_form_m,
            "ell_tip_form_m": flank.ell_tip_form_m, "ell_end_m": flank.ell_end_m, "land_radius_m": flank.land_radius_m}


def uncertainty_settings(settings: FEStiffnessSettings, coating: Coating | None, factor: float = 2.0):
    """The settings of the uncertainty estimate: ``settings.refined(factor)``, except that the elements through
    the layer stop at the model's 1 µm floor (a 5 µm layer gets 5 rows, not 6)."""
    from dataclasses import replace

    fine = settings.refined(factor)
    t = coating.thickness_m if coating is not None else settings.uncoated_layer_thickness_m
    if t / fine.elements_through_layer < 1e-6:
        fine = replace(fine, elements_through_layer=max(settings.elements_through_layer, int(np.floor(t / 1e-6 + 1e-9))))
    return fine


def fe_refinement_uncertainty(table: pd.DataFrame, geom: MeshGeometry, substrate: Material, coating: Coating | None,
                              torque_pinion_Nm: float, settings: FEStiffnessSettings = FEStiffnessSettings(),
                              modifications: PairModifications | None = None, factor: float = 2.0,
                              stresses: pd.DataFrame | None = None, friction_coefficient: float | None = None) -> dict:
    """The numerical uncertainty of an FE table: its change under ``settings.refined(factor)``.

    The table on the given mesh (k_h) is the value; the same table on the mesh refined ``factor``×
    near the contact and through the layer (k_{h/2}: contact band, layer, contact grid, tip-rounding
    grid; :func:`uncertainty_settings`) is computed beside it, and the uncertainty is |k_h − k_{h/2}| per position and for each
    statistic of :func:`coatgear.stiffness.table.mesh_stiffness_statistics`.  For an error
    ∝ h^p this equals the error of k_h times (1 − 2^−p) (docs/fe.md §4: |k_h − k_{h/2}| rather
    than a Richardson extrapolation, because p is not the same at every position: the sharp
    tip corner does not converge at all).  Returns ``{"per_position_N_per_m": [...],
    "statistics": {"<statistic>_unc": ...}, "refined": {...}}``.  With ``stresses`` (the stress table of
    :func:`fe_stiffness_and_stresses` on the given mesh) and its ``friction_coefficient``, the refined
    mesh's stresses too, and ``"stresses"``: that table with an ``<column>_unc`` column |f_h − f_h/2| per
    stress column (NaN where the refined mesh has no such row).
    """
    from ..table import mesh_stiffness_statistics

    fine_settings = uncertainty_settings(settings, coating, factor)
    if stresses is None:
        fine, fine_meta = fe_stiffness_table(geom, substrate, coating, torque_pinion_Nm, fine_settings, modifications)
    else:
        fine, fine_meta, fine_stresses = fe_stiffness_and_stresses(geom, substrate, coating, torque_pinion_Nm,
                                                                   friction_coefficient, fine_settings, modifications)
    k, kf = table["k_mesh_N_per_m"].to_numpy(dtype=float), fine["k_mesh_N_per_m"].to_numpy(dtype=float)
    coarse_st, fine_st = mesh_stiffness_statistics(table), mesh_stiffness_statistics(fine)
    out = {"per_position_N_per_m": [float(v) for v in np.abs(k - kf)],
           "statistics": {f"{key}_unc": float(abs(coarse_st[key] - fine_st[key])) for key in coarse_st},
           "refined": {"factor": float(factor), "settings": asdict(fine_settings), "mesh": fine_meta["mesh"],
                       "timings": fine_meta["timings"], "k_mesh_N_per_m": [float(v) for v in kf],
                       **{c: [float(v) for v in fine[c]] for c in OWN_COLUMNS if c in fine}}}
    if stresses is not None:
        out["stresses"] = stress_uncertainty(stresses, fine_stresses)
    return out


def stress_uncertainty(stresses: pd.DataFrame, refined: pd.DataFrame) -> pd.DataFrame:
    """``stresses`` with ``<column>_unc`` = |f_h − f_h/2| per stress column of :data:`.stresses.STRESS_COLUMNS`
    (and of the contact's a and p0), rows matched by (mesh_phase, pair, gear); NaN where the refined mesh
    has no such row."""
    from .stresses import STRESS_COLUMNS

    cols = ("half_width_m", "p0_Pa", *STRESS_COLUMNS)
    keys = ["mesh_phase", "pair", "gear"]
    fine = refined[keys + list(cols)].rename(columns={c: f"{c}__fine" for c in cols})
    merged = stresses.merge(fine, on=keys, how="left", sort=False)
    out = stresses.copy()
    for c in cols:
        out[_unc_name(c)] = np.abs(merged[c].to_numpy(dtype=float) - merged[f"{c}__fine"].to_numpy(dtype=float))
    return out


def _unc_name(column: str) -> str:
    for unit in ("_Pa", "_m", "_over_a"):
        if column.endswith(unit):
            return f"{column[: -len(unit)]}_unc{unit}"
    return f"{column}_unc"
