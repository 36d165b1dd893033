"""Involute spur-gear pair geometry: pressure angles, radii, line-of-action points.

Positions of a contact point are measured along the line of action (LOA) as
``s``: the distance from the pinion's tangency point N_p, which equals the
pinion's involute radius of curvature at the contact point (docs/model.md).
The gear's radius of curvature is ``N_pN_g - s``.  A tooth pair enters contact at
``s_start`` (gear tip on the LOA), leaves it at ``s_end`` (pinion tip), and the
pitch point is ``s_pitch = r_bp tan(alpha_w)``.

All lengths in metres, angles in radians, unless a name says otherwise.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


def involute(alpha_rad: float) -> float:
    """inv(α) = tan α − α."""
    return float(np.tan(alpha_rad) - alpha_rad)


def inverse_involute(inv_value: float) -> float:
    """α with inv(α) = inv_value (Newton iteration, inv_value ≥ 0)."""
    if inv_value < 0.0:
        raise ValueError(f"inverse_involute: negative argument {inv_value}")
    alpha = np.cbrt(3.0 * inv_value)  # inv α ≈ α³/3 for small α
    for _ in range(50):
        f = np.tan(alpha) - alpha - inv_value
        step = f / np.tan(alpha) ** 2
        alpha -= step
        if abs(step) < 1e-15:
            break
    return float(alpha)


@dataclass(frozen=True)
class BasicRack:
    """Basic rack profile in units of the module (ISO 53 profile A by default).

    Used to generate the trochoidal root fillet of each gear.
    """

    addendum_coeff: float = 1.0  # h_aP / m (cutter dedendum side: tooth addendum)
    dedendum_coeff: float = 1.25  # h_fP / m
    tip_radius_coeff: float = 0.38  # ρ_fP / m, the cutter tip radius


@dataclass(frozen=True)
class GearPairSpec:
    """What a user states about a spur gear pair (paper Table 1, SI units)."""

    z_pinion: int = 16
    z_gear: int = 24
    module_m: float = 4.5e-3
    pressure_angle_rad: float = float(np.deg2rad(20.0))
    shift_pinion: float = 0.853
    shift_gear: float = -0.5
    centre_distance_m: float = 91.5e-3
    tip_diameter_pinion_m: float = 88.77e-3
    tip_diameter_gear_m: float = 112.50e-3
    face_width_m: float = 20e-3
    bore_diameter_pinion_m: float = 45e-3
    bore_diameter_gear_m: float = 65e-3
    rack: BasicRack = field(default_factory=BasicRack)


@dataclass(frozen=True)
class MeshGeometry:
    """Derived geometry of a gear pair at its working centre distance."""

    spec: GearPairSpec
    working_pressure_angle_rad: float
    base_radius_pinion_m: float
    base_radius_gear_m: float
    reference_radius_pinion_m: float
    reference_radius_gear_m: float
    working_pitch_radius_pinion_m: float
    working_pitch_radius_gear_m: float
    tip_radius_pinion_m: float
    tip_radius_gear_m: float
    root_radius_pinion_m: float
    root_radius_gear_m: float
    base_pitch_m: float
    loa_length_m: float  # N_pN_g
    s_start_m: float  # gear tip on the LOA: contact begins
    s_end_m: float  # pinion tip on the LOA: contact ends
    s_pitch_m: float
    contact_ratio: float
    gear_ratio: float  # z_g / z_p

    @property
    def s_single_begin_m(self) -> float:
        """Lowest point of single-tooth contact (D_p in paper Fig. 1): s_end − p_b."""
        return self.s_end_m - self.base_pitch_m

    @property
    def s_single_end_m(self) -> float:
        """Highest point of single-tooth contact (D_g): s_start + p_b."""
        return self.s_start_m + self.base_pitch_m

    @property
    def mesh_angle_pinion_rad(self) -> float:
        """Pinion rotation of one mesh period, 2π/z_p."""
        return 2.0 * np.pi / self.spec.z_pinion

    def roll_radius_pinion_m(self, s_m):
        """Radius on the pinion of the contact point at LOA position s."""
        return np.hypot(self.base_radius_pinion_m, s_m)

    def roll_radius_gear_m(self, s_m):
        """Radius on the gear of the contact point at LOA position s."""
        return np.hypot(self.base_radius_gear_m, self.loa_length_m - np.asarray(s_m))

    def as_dict(self) -> dict:
        out = {k: getattr(self, k) for k in self.__dataclass_fields__ if k != "spec"}
        out["s_single_begin_m"] = self.s_single_begin_m
        out["s_single_end_m"] = self.s_single_end_m
        return out


class GeometryError(ValueError):
    """A gear pair that cannot mesh as specified (message names the field and value)."""


def mesh_geometry(spec: GearPairSpec) -> MeshGeometry:
    """Working geometry of the pair from the centre distance and tip diameters.

    The working pressure angle follows from the *given* centre distance,
    cos α_w = a₀ cos α₀ / a, with a₀ = m (z_p + z_g)/2 (any difference from the
    no-backlash value of the profile shifts is backlash). The contact ratio comes
    from the given tip diameters: ε_α = (s_end − s_start)/p_b.
    """
    m, alpha0 = spec.module_m, spec.pressure_angle_rad
    zp, zg = spec.z_pinion, spec.z_gear
    r_p, r_g = m * zp / 2.0, m * zg / 2.0
    rb_p, rb_g = r_p * np.cos(alpha0), r_g * np.cos(alpha0)
    a0 = r_p + r_g
    cos_aw = a0 * np.cos(alpha0) / spec.centre_distance_m
    if not 0.0 < cos_aw < 1.0:
        raise GeometryError(f"centre_distance_m={spec.centre_distance_m}: gives cos(alpha_w)={cos_aw:.4f}, not a meshing pair")
    alpha_w = float(np.arccos(cos_aw))
    ra_p, ra_g = spec.tip_diameter_pinion_m / 2.0, spec.tip_diameter_gear_m / 2.0
    for name, ra, rb in (("tip_diameter_pinion_m", ra_p, rb_p), ("tip_diameter_gear_m", ra_g, rb_g)):
        if ra <= rb:
            raise GeometryError(f"{name}={2 * ra}: tip circle inside the base circle (r_b={rb})")
    h_f = spec.rack.dedendum_coeff * m
    rf_p, rf_g = r_p - h_f + spec.shift_pinion * m, r_g - h_f + spec.shift_gear * m
    loa = spec.centre_distance_m * np.sin(alpha_w)
    s_end = float(np.sqrt(ra_p**2 - rb_p**2))
    s_start = float(loa - np.sqrt(ra_g**2 - rb_g**2))
    p_b = np.pi * m * np.cos(alpha0)
    if s_start < 0.0 or s_end > loa:
        raise GeometryError(
            f"tip diameters reach past the interference points (s_start={s_start:.6g} m, s_end={s_end:.6g} m, N_pN_g={loa:.6g} m)"
        )
    eps = (s_end - s_start) / p_b
    if not 1.0 <= eps < 2.0:
        raise GeometryError(f"contact ratio {eps:.4f} outside [1, 2): only spur pairs with 1 ≤ ε_α < 2 are supported")
    return MeshGeometry(
        spec=spec,
        working_pressure_angle_rad=alpha_w,
        base_radius_pinion_m=float(rb_p),
        base_radius_gear_m=float(rb_g),
        reference_radius_pinion_m=float(r_p),
        reference_radius_gear_m=float(r_g),
        working_pitch_radius_pinion_m=float(rb_p / cos_aw),
        working_pitch_radius_gear_m=float(rb_g / cos_aw),
        tip_radius_pinion_m=float(ra_p),
        tip_radius_gear_m=float(ra_g),
        root_radius_pinion_m=float(rf_p),
        root_radius_gear_m=float(rf_g),
        base_pitch_m=float(p_b),
        loa_length_m=float(loa),
        s_start_m=s_start,
        s_end_m=s_end,
        s_pitch_m=float(rb_p * np.tan(alpha_w)),
        contact_ratio=float(eps),
        gear_ratio=zg / zp,
    )
