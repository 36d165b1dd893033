"""Built-in time-varying mesh stiffness of a (coated) spur pair: analytical potential-energy model.

Per tooth pair at LOA position s (from the pinion tangency point N_p), in series:
bending + shear + axial compression of both teeth along their generated outline
(:mod:`.energy`), fillet-foundation (gear body) deflection of both gears (the body
as an elastic ring clamped on the bore, :mod:`.body_ring`, or Sainsot et al. 2004's
fit of it) and the contact approach of both bodies (:mod:`.coating`, layered
Hertz/Weber model).  In double contact the pairs are also coupled through the body
(the neighbour's load deflects a pair's root, :func:`coupling_by_gear_m_per_N`).
The contact term is load dependent, so the normal load W = T_p / r_bp is shared so
that both pairs deflect alike (iterated to convergence); pair stiffness is the
secant value k_j = F_j / δ at that load.  See docs/stiffness.md.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
import pandas as pd

from ..geometry import MeshGeometry
from ..tooth_profile import ToothOutline, pair_outlines
from .coating import (
    coated_half_width_m,
    layered_approach_compliance_m_per_N,
    layered_contact_m_per_N,
    yang_lin_compliance_m_per_N,
)
from .materials import Coating, Material, check_model_inputs
from .energy import (
    ToothBeam,
    beam_compliances_m_per_N,
    contact_geometry,
    foundation_compliance_m_per_N,
    root_load_vector,
    tooth_beam,
)
from .body_ring import ring_flexibility, ring_foundation_coefficients
from .table import model_summary, pair_positions_m, phase_grid, table_from_pairs

MODEL_NAME = "coatgear.builtin_potential_energy"
MODEL_VERSION = "3"  # 3: the body as a clamped elastic ring (exact foundation term, coupling of neighbouring teeth)
# 2: exact layered half-plane contact (Ritz half-width) replaces the Hertz-field layer term

COMPONENTS = ("bending", "shear", "axial", "foundation", "contact", "coupling")
GEARS = ("pinion", "gear")
CONTACT_MODELS = ("layered", "hertz_field", "yang_lin")
FOUNDATION_MODELS = ("sainsot", "ring")


@dataclass(frozen=True)
class BuiltinStiffnessSettings:
    """Numerical and modelling choices of the built-in model.

    plane: "strain" (default; E' = E/(1−ν²) in bending, axial and foundation
      terms) or "stress".  The contact term is always plane strain (Hertz line contact).
    contact_model: "layered" (default: Weber's surface-to-centreline approach plus the exact
      plane-strain layered half-plane correction, half-width from the Ritz solution; load
      dependent), "hertz_field" (model version 1: the strain of the homogeneous Hertz field
      integrated through the layer, half-width from Gao's weight functions; kept for comparison)
      or "yang_lin" (Yang & Lin 1987 constant k_h with a Gao-effective modulus).
    coat_pinion / coat_gear: which gears carry the coating; coat_fillet: coating
      also on the root fillet (else only on the involute flanks).
    foundation: "sainsot" (Sainsot et al. 2004's polynomial fit) or "ring" (the exact solution of
      the same elastic ring, clamped on the bore: :mod:`.body_ring`) for the fillet-foundation term.
    body_coupling: a pair's root deflection also from the load on its neighbour's tooth, through
      the ring (:mod:`.body_ring`); the pairs then share the load as coupled springs.  Needs the
      foundation (``include_foundation``): a rigid body couples nothing.
    """

    n_phase: int = 360
    n_contact_points: int = 121
    plane: str = "strain"
    include_foundation: bool = True
    contact_model: str = "layered"
    coat_pinion: bool = True
    coat_gear: bool = True
    coat_fillet: bool = True
    shear_factor: float = 1.2
    n_profile_y: int = 2001
    load_share_rtol: float = 1e-12
    max_load_share_iter: int = 100
    foundation: str = "ring"
    body_coupling: bool = True

    @property
    def coupled_body(self) -> bool:
        """Pairs coupled through the body: the coupling is on and the body deforms at all."""
        return self.body_coupling and self.include_foundation

    def __post_init__(self):
        if not isinstance(self.n_phase, (int, np.integer)) or self.n_phase < 8:
            raise ValueError(f"settings.n_phase={self.n_phase!r}: must be an integer ≥ 8")
        if not isinstance(self.n_contact_points, (int, np.integer)) or self.n_contact_points < 3:
            raise ValueError(f"settings.n_contact_points={self.n_contact_points!r}: must be an integer ≥ 3")
        if self.plane not in ("strain", "stress"):
            raise ValueError(f"settings.plane={self.plane!r}: must be 'strain' or 'stress'")
        if self.contact_model not in CONTACT_MODELS:
            raise ValueError(f"settings.contact_model={self.contact_model!r}: must be one of {CONTACT_MODELS}")
        if not (np.isfinite(self.shear_factor) and self.shear_factor > 0):
            raise ValueError(f"settings.shear_factor={self.shear_factor!r}: must be positive")
        if not isinstance(self.n_profile_y, (int, np.integer)) or self.n_profile_y < 200:
            raise ValueError(f"settings.n_profile_y={self.n_profile_y!r}: must be an integer ≥ 200")
        if not (0 < self.load_share_rtol < 1e-3):
            raise ValueError(f"settings.load_share_rtol={self.load_share_rtol!r}: must be in (0, 1e-3)")
        if not isinstance(self.max_load_share_iter, (int, np.integer)) or self.max_load_share_iter < 1:
            raise ValueError(f"settings.max_load_share_iter={self.max_load_share_iter!r}: must be an integer ≥ 1")
        if self.foundation not in FOUNDATION_MODELS:
            raise ValueError(f"settings.foundation={self.foundation!r}: must be one of {FOUNDATION_MODELS}")
        if not isinstance(self.body_coupling, bool):
            raise ValueError(f"settings.body_coupling={self.body_coupling!r}: must be true or false")


# --------------------------------------------------------------------------- model assembly


@dataclass(frozen=True, eq=False)
class _PairModel:
    geom: MeshGeometry
    outlines: tuple[ToothOutline, ToothOutline]
    beams: tuple[ToothBeam, ToothBeam]
    bodies: tuple[tuple, tuple]  # (E_s, ν_s, E_c, ν_c, t) per gear, contact
    settings: BuiltinStiffnessSettings
    normal_force_N: float


def _layer_of(substrate: Material, coating: Coating | None, coated: bool):
    if coating is None or not coated:
        return substrate.youngs_modulus_Pa, substrate.poisson_ratio, 0.0
    return coating.youngs_modulus_Pa, coating.poisson_ratio, coating.thickness_m


def _build_model(geom, substrate, coating, torque_pinion_Nm, settings) -> _PairModel:
    check_model_inputs(geom, substrate, coating, torque_pinion_Nm, settings, BuiltinStiffnessSettings)
    outlines = pair_outlines(geom, settings.n_profile_y)
    L = geom.spec.face_width_m
    E_s, nu_s = substrate.youngs_modulus_Pa, substrate.poisson_ratio

    def plane_E(E, nu):
        return E / (1.0 - nu**2) if settings.plane == "strain" else E

    beams, bodies = [], []
    for outline, coated in zip(outlines, (settings.coat_pinion, settings.coat_gear)):
        E_c, nu_c, t = _layer_of(substrate, coating, coated)
        _check_form_circle(geom, outline)
        beams.append(
            tooth_beam(
                outline,
                L,
                plane_E(E_s, nu_s),
                E_s / (2 * (1 + nu_s)),
                plane_E(E_c, nu_c),
                E_c / (2 * (1 + nu_c)),
                t,
                coat_fillet=settings.coat_fillet,
                shear_factor=settings.shear_factor,
                foundation_coefficients=_foundation_coefficients(outline, nu_s, settings),
            )
        )
        bodies.append((E_s, nu_s, E_c, nu_c, t))
    W = torque_pinion_Nm / geom.base_radius_pinion_m
    return _PairModel(geom, outlines, tuple(beams), tuple(bodies), settings, float(W))


def _foundation_coefficients(outline: ToothOutline, nu_s: float, settings: BuiltinStiffnessSettings):
    """(L*, M*, P*, Q*) of the ring model, or None for Sainsot's polynomials."""
    if settings.foundation == "sainsot":
        return None
    return ring_foundation_coefficients(outline.bore_radius_m / outline.root_radius_m, outline.root_half_angle_rad,
                                        nu_s, settings.plane)


def coupling_by_gear_m_per_N(model: _PairModel, s_i_m, s_j_m, offset_difference) -> dict:
    """Deflection of pair i along its load line per unit load on pair j, through each gear's body (m/N).

    Pair j is ``offset_difference`` = o_i − o_j base pitches from pair i (pair o + 1 entered the mesh
    one tooth earlier; an integer or an array of them).  On the pinion the tooth of pair o sits at
    θ = o·2π/z_p, on the gear at θ = −o·2π/z_g (the gears counter-rotate), and both loads push their
    teeth in −e_θ.  Symmetric in i and j (Maxwell–Betti).  {gear: array}; zeros unless
    ``settings.coupled_body``.
    """
    s_i, s_j = np.broadcast_arrays(np.asarray(s_i_m, dtype=float), np.asarray(s_j_m, dtype=float))
    diff = np.broadcast_to(np.asarray(offset_difference, dtype=int), s_i.shape)
    out = {g: np.zeros(s_i.shape) for g in GEARS}
    if not model.settings.coupled_body:
        return out
    spec = model.geom.spec
    E_s, nu_s = model.bodies[0][0], model.bodies[0][1]
    two_mu_L = E_s / (1.0 + nu_s) * spec.face_width_m
    rolls = zip(_roll_lengths(model.geom, s_i.ravel()), _roll_lengths(model.geom, s_j.ravel()))
    for name, beam, (rho_i, rho_j), angle in zip(GEARS, model.beams, rolls,
                                                 (2 * np.pi / spec.z_pinion, -2 * np.pi / spec.z_gear)):
        o = beam.outline
        v_i = root_load_vector(beam, contact_geometry(o, rho_i))
        v_j = root_load_vector(beam, contact_geometry(o, rho_j))
        flat = out[name].reshape(-1)
        for d in np.unique(diff):
            if d == 0:
                continue
            g = ring_flexibility(o.bore_radius_m / o.root_radius_m, o.root_half_angle_rad, float(d) * angle, nu_s,
                                 model.settings.plane)
            rows = diff.ravel() == d
            flat[rows] = np.einsum("in,ij,jn->n", v_i[:, rows], g, v_j[:, rows]) / two_mu_L
    return out


def coupling_compliance_m_per_N(model: _PairModel, s_i_m, s_j_m, offset_difference) -> np.ndarray:
    """Sum over both gears of :func:`coupling_by_gear_m_per_N` (m/N)."""
    by_gear = coupling_by_gear_m_per_N(model, s_i_m, s_j_m, offset_difference)
    return by_gear["pinion"] + by_gear["gear"]


def _check_form_circle(geom: MeshGeometry, outline: ToothOutline):
    """The active flank must lie on the involute (above the form circle): no tip interference."""
    if outline.name == "pinion":
        r_low = float(geom.roll_radius_pinion_m(geom.s_start_m))
    else:
        r_low = float(geom.roll_radius_gear_m(geom.s_end_m))
    if r_low < outline.form_radius_m * (1 - 1e-12):
        raise ValueError(
            f"{outline.name}: lowest contact radius {r_low:.6g} m is below the form radius {outline.form_radius_m:.6g} m "
            "(the mating tip reaches the fillet: interference)"
        )


def _roll_lengths(geom: MeshGeometry, s_m):
    return np.asarray(s_m, dtype=float), geom.loa_length_m - np.asarray(s_m, dtype=float)


def _load_free_compliances(model: _PairModel, s_m) -> dict:
    """Bending, shear, axial, foundation of both gears and the contact geometry at positions s."""
    out = {}
    for name, beam, rho in zip(GEARS, model.beams, _roll_lengths(model.geom, s_m)):
        cg = contact_geometry(beam.outline, rho)
        b, sh, ax = beam_compliances_m_per_N(beam, cg)
        f = foundation_compliance_m_per_N(beam, cg) if model.settings.include_foundation else np.zeros_like(b)
        out[name] = {"bending": b, "shear": sh, "axial": ax, "foundation": f, "cg": cg}
    return out


def _contact_compliances(model: _PairModel, s_m, force_N, free: dict):
    """Contact compliance of both bodies and the half-width at load F (per pair)."""
    L = model.geom.spec.face_width_m
    rho_p, rho_g = _roll_lengths(model.geom, s_m)
    bp, bg = model.bodies
    if model.settings.contact_model == "layered":
        depth_p, depth_g = (free[g]["cg"].depth_to_centreline_m for g in GEARS)
        c_p, c_g, a = layered_contact_m_per_N(force_N, L, rho_p, rho_g, bp, bg, depth_p, depth_g)
        return {"pinion": c_p, "gear": c_g}, a
    a, Ep, Eg = coated_half_width_m(force_N, L, rho_p, rho_g, bp, bg)
    out = {}
    for name, body, Eeff in zip(GEARS, model.bodies, (Ep, Eg)):
        if model.settings.contact_model == "hertz_field":
            depth = free[name]["cg"].depth_to_centreline_m
            out[name] = layered_approach_compliance_m_per_N(a, depth, L, *body)
        else:
            out[name] = yang_lin_compliance_m_per_N(L, Eeff)
    return out, a


def _sum_load_free(free: dict):
    return sum(free[g][c] for g in GEARS for c in ("bending", "shear", "axial", "foundation"))


def _shared_loads(model: _PairModel, s_a, s_b, has_b, offset_b=1):
    """Load-sharing iteration for pairs a (always in contact) and b (in contact where has_b).

    Pair b is ``offset_b`` base pitches from a (o_b − o_a: +1 when b entered one tooth earlier;
    scalar or per entry).  Returns (F_a, F_b, free_a, free_b, contact_a, contact_b, a_a, a_b,
    coupling_a, coupling_b); b-arrays hold only the has_b entries.  With body coupling the pairs'
    deflections are δ_a = c_a F_a + c_ab F_b and δ_b = c_b F_b + c_ab F_a, equal in double contact;
    coupling_a = {gear: c_ab,gear F_b/F_a} is what the neighbour's load adds to pair a's secant
    compliance δ/F_a (zeros without coupling).
    """
    W = model.normal_force_N
    free_a = _load_free_compliances(model, s_a)
    free_b = _load_free_compliances(model, s_b[has_b])
    ca0, cb0 = _sum_load_free(free_a), _sum_load_free(free_b)
    offset = np.broadcast_to(np.asarray(offset_b, dtype=int), np.shape(s_a))[has_b]
    cab_by_gear = coupling_by_gear_m_per_N(model, s_a[has_b], s_b[has_b], -offset)
    c_ab = cab_by_gear["pinion"] + cab_by_gear["gear"]
    coupled = model.settings.coupled_body
    F_a = np.full(len(s_a), W)
    F_a[has_b] = W * 0.5
    settings = model.settings
    for _ in range(settings.max_load_share_iter):
        F_b = W - F_a[has_b]
        con_a, a_a = _contact_compliances(model, s_a, F_a, free_a)
        con_b, a_b = _contact_compliances(model, s_b[has_b], F_b, free_b)
        comp_a = ca0 + con_a["pinion"] + con_a["gear"]
        comp_b = cb0 + con_b["pinion"] + con_b["gear"]
        # equal deflection: F_a c_a + F_b c_ab = F_b c_b + F_a c_ab, F_a + F_b = W
        F_new = F_a.copy()
        if coupled:
            F_new[has_b] = W * (comp_b - c_ab) / (comp_a[has_b] + comp_b - 2.0 * c_ab)
        else:
            F_new[has_b] = W * comp_b / (comp_a[has_b] + comp_b)
        change = np.max(np.abs(F_new - F_a)) / W if F_a.size else 0.0
        F_a = F_new
        if change <= settings.load_share_rtol:
            break
    F_b = W - F_a[has_b]
    con_a, a_a = _contact_compliances(model, s_a, F_a, free_a)
    con_b, a_b = _contact_compliances(model, s_b[has_b], F_b, free_b)
    cpl_a = {g: np.zeros_like(s_a) for g in GEARS}
    cpl_b = {g: np.zeros_like(F_b) for g in GEARS}
    if coupled:
        for g in GEARS:
            cpl_a[g][has_b] = cab_by_gear[g] * F_b / F_a[has_b]
            cpl_b[g] = cab_by_gear[g] * F_a[has_b] / F_b
    return F_a, F_b, free_a, free_b, con_a, con_b, a_a, a_b, cpl_a, cpl_b


def _pair_frame(s, F, free, con, cpl, a, n_pairs) -> pd.DataFrame:
    cols = {"s_m": s, "n_pairs": n_pairs.astype(np.int8), "load_N": F}
    total = np.zeros_like(s)
    for g in GEARS:
        for c in COMPONENTS:
            v = con[g] if c == "contact" else cpl[g] if c == "coupling" else free[g][c]
            cols[f"c_{c}_{g}_m_per_N"] = v
            total = total + v
    cols["c_total_m_per_N"] = total
    cols["k_pair_N_per_m"] = 1.0 / total
    cols["a_m"] = a
    for g in GEARS:
        cg = free[g]["cg"]
        cols[f"r_contact_{g}_m"] = cg.radius_m
        cols[f"load_angle_{g}_rad"] = cg.load_angle_rad
    return pd.DataFrame(cols)


# --------------------------------------------------------------------------- public API


def builtin_pair_curve(
    geom: MeshGeometry,
    substrate: Material,
    coating: Coating | None,
    torque_pinion_Nm: float,
    settings: BuiltinStiffnessSettings = BuiltinStiffnessSettings(),
) -> pd.DataFrame:
    """One tooth pair's stiffness along the path of contact, at its in-mesh (load-shared) load.

    Columns: s_m, n_pairs (pairs in contact at that instant), load_N (this pair's normal
    load), c_<component>_<gear>_m_per_N for component ∈ {bending, shear, axial,
    foundation, contact, coupling (what the neighbour pair's load adds through the body)}
    and gear ∈ {pinion, gear}, c_total_m_per_N,
    k_pair_N_per_m (secant F/δ), a_m (Hertz half-width), r_contact_<gear>_m and
    load_angle_<gear>_rad.  ``settings.n_contact_points`` uniform positions from
    s_start to s_end.
    """
    model = _build_model(geom, substrate, coating, torque_pinion_Nm, settings)
    s = np.linspace(geom.s_start_m, geom.s_end_m, settings.n_contact_points)
    tol = 1e-12 * geom.base_pitch_m
    ahead = s + geom.base_pitch_m <= geom.s_end_m + tol
    behind = s - geom.base_pitch_m >= geom.s_start_m - tol
    partner = np.where(ahead, s + geom.base_pitch_m, np.where(behind, s - geom.base_pitch_m, s))
    partner = np.clip(partner, geom.s_start_m, geom.s_end_m)
    has = ahead | behind
    F, _, free, _, con, _, a, _, cpl, _ = _shared_loads(model, s, partner, has, np.where(ahead, 1, -1))
    return _pair_frame(s, F, free, con, cpl, a, 1 + has)


def builtin_stiffness_table(
    geom: MeshGeometry,
    substrate: Material,
    coating: Coating | None,
    torque_pinion_Nm: float,
    settings: BuiltinStiffnessSettings = BuiltinStiffnessSettings(),
) -> tuple[pd.DataFrame, dict]:
    """The normalised stiffness table (see :mod:`.table`) and a metadata dict.

    Both pairs are evaluated exactly at the phase-grid positions, with the load
    shared between them, and assembled with :func:`table_from_pairs` (the
    contact term depends on each pair's load, so the pairs' curves differ in
    double contact).  Metadata holds the resolved inputs and summary numbers.
    """
    model = _build_model(geom, substrate, coating, torque_pinion_Nm, settings)
    phase = phase_grid(settings.n_phase)
    s0, s1 = pair_positions_m(geom, phase)
    in1 = s1 <= geom.s_end_m * (1 + 1e-12)
    F0, F1, free0, free1, con0, con1, a0, a1, cpl0, cpl1 = _shared_loads(model, s0, np.minimum(s1, geom.s_end_m), in1)
    c0 = _sum_load_free(free0) + con0["pinion"] + con0["gear"]
    c1 = _sum_load_free(free1) + con1["pinion"] + con1["gear"]
    if settings.coupled_body:  # secant F_j/δ of the coupled pairs
        c0, c1 = c0 + cpl0["pinion"] + cpl0["gear"], c1 + cpl1["pinion"] + cpl1["gear"]
    k0 = 1.0 / c0
    k1 = np.zeros_like(k0)
    k1[in1] = 1.0 / c1
    table = table_from_pairs(geom, phase, k0, k1)
    meta = _metadata(model, substrate, coating, torque_pinion_Nm, table, np.concatenate([a0, a1]))
    return table, meta


def _metadata(model: _PairModel, substrate, coating, torque, table: pd.DataFrame, a_all) -> dict:
    outl = {}
    for o, b in zip(model.outlines, model.beams):
        outl[o.name] = {
            "root_radius_m": o.root_radius_m,
            "form_radius_m": o.form_radius_m,
            "base_radius_m": o.base_radius_m,
            "bore_radius_m": o.bore_radius_m,
            "root_half_angle_rad": o.root_half_angle_rad,
            "h_fi": o.h_fi,
            "undercut": o.undercut,
            "undercut_depth_m": o.undercut_depth_m,
            "sainsot_L_M_P_Q": [float(v) for v in b.sainsot],
        }
    return {
        "model": MODEL_NAME,
        "model_version": MODEL_VERSION,
        "substrate": asdict(substrate),
        "coating": None if coating is None else asdict(coating),
        "torque_pinion_Nm": float(torque),
        "normal_force_N": model.normal_force_N,
        "settings": asdict(model.settings),
        "teeth": outl,
        "summary": model_summary(table, a_all),
    }
