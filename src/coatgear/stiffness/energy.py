"""Potential-energy (Ishikawa / Yang & Lin / Tian) compliances of one tooth along its REAL outline.

The tooth is a cantilever of variable section clamped at the root circle
(fillet/root junction y_f = r_f cos θ_f), with half-thickness h(y) from
:mod:`coatgear.tooth_profile` (trochoid fillet + involute).  A normal force F
acts at the contact point (x_c, y_c) on the flank along the line of action,
at the load angle β = α_c − ψ_c to the perpendicular of the centreline
(Yang & Lin 1987, J. Mech. Trans. Autom. Des. 109:189; Tian 2004, MSc thesis,
Univ. of Alberta; Chaari, Fakhfakh & Haddar 2009, Eur. J. Mech. A/Solids 28:461;
reviewed by Ma et al. 2015, Eng. Fail. Anal. 55:224):

    M(y) = F[(y_c − y) cos β − x_c sin β],   F_b = F cos β (shear),   F_a = F sin β (axial)

    1/k_b = ∫ [(y_c − y) cos β − x_c sin β]² / (E I(y)) dy
    1/k_s = ∫ 1.2 cos²β / (G A(y)) dy
    1/k_a = ∫ sin²β / (E A(y)) dy          (integrals from y_f to y_c)

E I, G A, E A are the composite (coated) section properties of
:func:`coatgear.stiffness.coating.composite_section`.  The integrals are
written through cumulative moments J_n(η) = ∫₀^η ξⁿ/(EI) dξ (η = y − y_f),
evaluated once per tooth, so every contact position costs a few
interpolations:  1/k_b = A² J0 − 2 A cos β J1 + cos² β J2 with A = η_c cos β − x_c sin β.

Fillet-foundation (gear body) compliance: Sainsot, Velex & Duverger 2004,
J. Mech. Des. 126:748,

    δ_f / F = (cos² β / (E L)) [L* (u_f/S_f)² + M* (u_f/S_f) + P* (1 + Q* tan² β)],

with u_f the distance along the centreline from the root circle to the point
where the load line crosses the centreline, S_f = 2 r_f θ_f, and
X* = A_i/θ_f² + B_i h_fi² + C_i h_fi/θ_f + D_i/θ_f + E_i h_fi + F_i,
h_fi = r_f / r_int (r_int = bore radius).  Coefficients: their Table 1 (as
reproduced by Chaari et al. 2009).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..tooth_profile import ToothOutline
from .coating import coating_slice_width_m, composite_section

#: Sainsot et al. (2004) polynomial coefficients (A_i, B_i, C_i, D_i, E_i, F_i) for L*, M*, P*, Q*.
SAINSOT_COEFFICIENTS = np.array(
    [
        [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],  # L*
        [60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086],  # M*
        [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],  # P*
        [-6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904],  # Q*
    ]
)


def sainsot_coefficients(h_fi: float, theta_f_rad: float) -> tuple[float, float, float, float]:
    """L*, M*, P*, Q* of Sainsot et al. (2004) for h_fi = r_f/r_int and root half-angle θ_f."""
    basis = np.array([1 / theta_f_rad**2, h_fi**2, h_fi / theta_f_rad, 1 / theta_f_rad, h_fi, 1.0])
    L, M, P, Q = SAINSOT_COEFFICIENTS @ basis
    return float(L), float(M), float(P), float(Q)


def _cumtrapz(f, x):
    out = np.empty_like(f)
    out[0] = 0.0
    np.cumsum(0.5 * (f[1:] + f[:-1]) * np.diff(x), out=out[1:])
    return out


@dataclass(frozen=True, eq=False)
class ToothBeam:
    """Cumulative energy integrals of one (possibly coated) tooth, ready for any contact point."""

    outline: ToothOutline
    eta_m: np.ndarray  # y − y_f on the outline grid
    J0: np.ndarray  # ∫ 1/EI
    J1: np.ndarray  # ∫ η/EI
    J2: np.ndarray  # ∫ η²/EI
    K_shear: np.ndarray  # ∫ 1/GA
    K_axial: np.ndarray  # ∫ 1/EA
    E_foundation_Pa: float  # substrate modulus (plane-corrected) for the Sainsot term
    face_width_m: float
    shear_factor: float
    sainsot: tuple[float, float, float, float]


def tooth_beam(
    outline: ToothOutline,
    face_width_m: float,
    E_s_Pa: float,
    G_s_Pa: float,
    E_c_Pa: float,
    G_c_Pa: float,
    coating_thickness_m: float,
    coat_fillet: bool = True,
    shear_factor: float = 1.2,
    foundation_coefficients: tuple[float, float, float, float] | None = None,
) -> ToothBeam:
    """Precompute the section integrals of a tooth (E values already plane-stress/strain corrected).

    ``foundation_coefficients``: (L*, M*, P*, Q*) of the foundation term; None = Sainsot's polynomials.
    """
    y, h = outline.y_m, outline.half_thickness_m
    mask = None
    if not coat_fillet:
        y_form = outline.outline_y_m[np.argmin(outline.outline_is_fillet)]
        mask = y >= y_form
    w = coating_slice_width_m(h, outline.slope, coating_thickness_m, mask)
    EI, EA, GA = composite_section(h, w, face_width_m, E_s_Pa, G_s_Pa, E_c_Pa, G_c_Pa)
    eta = y - y[0]
    return ToothBeam(
        outline=outline,
        eta_m=eta,
        J0=_cumtrapz(1.0 / EI, eta),
        J1=_cumtrapz(eta / EI, eta),
        J2=_cumtrapz(eta**2 / EI, eta),
        K_shear=_cumtrapz(1.0 / GA, eta),
        K_axial=_cumtrapz(1.0 / EA, eta),
        E_foundation_Pa=float(E_s_Pa),
        face_width_m=float(face_width_m),
        shear_factor=float(shear_factor),
        sainsot=(sainsot_coefficients(outline.h_fi, outline.root_half_angle_rad) if foundation_coefficients is None
                 else tuple(float(v) for v in foundation_coefficients)),
    )


@dataclass(frozen=True, eq=False)
class ContactGeometry:
    """Contact point on one tooth: radius, flank point, load angle, curvature radius."""

    radius_m: np.ndarray
    x_m: np.ndarray
    y_m: np.ndarray
    load_angle_rad: np.ndarray
    curvature_radius_m: np.ndarray  # involute radius of curvature (LOA distance from the tangency point)

    @property
    def depth_to_centreline_m(self) -> np.ndarray:
        """Distance from the contact point to the tooth centreline along the load line, x_c / cos β."""
        return self.x_m / np.cos(self.load_angle_rad)


def contact_geometry(outline: ToothOutline, roll_length_m) -> ContactGeometry:
    """Contact point at involute roll length ρ (= radius of curvature) on this tooth."""
    rho = np.asarray(roll_length_m, dtype=float)
    radius = np.hypot(outline.base_radius_m, rho)
    alpha_c = np.arctan2(rho, outline.base_radius_m)
    x_c, y_c, beta = outline.contact_point(radius, alpha_c)
    return ContactGeometry(radius, x_c, y_c, beta, rho)


def beam_compliances_m_per_N(beam: ToothBeam, cg: ContactGeometry) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Bending, shear and axial compliance (m/N) of the tooth for a unit normal force at cg."""
    eta_c = cg.y_m - beam.outline.y_root_m
    if np.any(eta_c < 0) or np.any(eta_c > beam.eta_m[-1] * (1 + 1e-12)):
        raise ValueError("contact point outside the tooth outline (below the root circle or above the tip)")
    J0, J1, J2, Ks, Ka = (np.interp(eta_c, beam.eta_m, J) for J in (beam.J0, beam.J1, beam.J2, beam.K_shear, beam.K_axial))
    c, s = np.cos(cg.load_angle_rad), np.sin(cg.load_angle_rad)
    A = eta_c * c - cg.x_m * s
    bending = A * A * J0 - 2.0 * A * c * J1 + c * c * J2
    shear = beam.shear_factor * c * c * Ks
    axial = s * s * Ka
    return bending, shear, axial


def load_line_height_m(beam: ToothBeam, cg: ContactGeometry) -> np.ndarray:
    """u_f: height above the root circle at which the load line crosses the tooth centreline."""
    y_cross = cg.y_m - cg.x_m * np.tan(cg.load_angle_rad)
    return y_cross - beam.outline.root_radius_m


def root_load_vector(beam: ToothBeam, cg: ContactGeometry) -> np.ndarray:
    """(3, n): the root's (radial force, tangential force, moment/r_f) per unit normal force, sign-free.

    The load F along the load line gives the root −F (sin β, cos β, u_f cos β); the deflection along
    the load line is the same projection of the root's motion (:mod:`.body_ring`).
    """
    beta = cg.load_angle_rad
    u = load_line_height_m(beam, cg) / beam.outline.root_radius_m
    return np.stack([np.sin(beta), np.cos(beta), u * np.cos(beta)])


def foundation_compliance_m_per_N(beam: ToothBeam, cg: ContactGeometry) -> np.ndarray:
    """Fillet-foundation compliance δ_f/F (m/N) in the form of Sainsot et al. (2004).

    The coefficients are Sainsot's polynomials or the clamped ring's exact ones
    (:func:`coatgear.stiffness.body_ring.ring_foundation_coefficients`), as the tooth was built.
    """
    o = beam.outline
    L_, M_, P_, Q_ = beam.sainsot
    beta = cg.load_angle_rad
    ratio = load_line_height_m(beam, cg) / o.root_thickness_arc_m
    return (np.cos(beta) ** 2 / (beam.E_foundation_Pa * beam.face_width_m)) * (
        L_ * ratio**2 + M_ * ratio + P_ * (1.0 + Q_ * np.tan(beta) ** 2)
    )
