"""From configuration units (mm, µm, GPa, deg, Hz) to the library's SI dataclasses.

The one place where config values are converted; everything past it is SI. The
dynamics-side conversions live in :mod:`.convert_dynamics` and the stiffness
models' settings in :mod:`.stiffness_models`, so that each stage's code hash
covers only the code it runs.
"""

from __future__ import annotations

import math


def gear_pair_spec(d: dict):
    """``gear_pair`` section → :class:`coatgear.geometry.GearPairSpec` (mm → m, deg → rad)."""
    from ..geometry import BasicRack, GearPairSpec

    return GearPairSpec(
        z_pinion=d["z_pinion"], z_gear=d["z_gear"], module_m=d["module_mm"] * 1e-3,
        pressure_angle_rad=math.radians(d["pressure_angle_deg"]), shift_pinion=d["shift_pinion"],
        shift_gear=d["shift_gear"], centre_distance_m=d["centre_distance_mm"] * 1e-3,
        tip_diameter_pinion_m=d["tip_diameter_pinion_mm"] * 1e-3, tip_diameter_gear_m=d["tip_diameter_gear_mm"] * 1e-3,
        face_width_m=d["face_width_mm"] * 1e-3, bore_diameter_pinion_m=d["bore_diameter_pinion_mm"] * 1e-3,
        bore_diameter_gear_m=d["bore_diameter_gear_mm"] * 1e-3,
        rack=BasicRack(d["rack_addendum_coeff"], d["rack_dedendum_coeff"], d["rack_tip_radius_coeff"]),
    )


def substrate_material(d: dict):
    """``substrate`` section → :class:`coatgear.stiffness.materials.Material` (GPa → Pa)."""
    from ..stiffness.materials import Material

    return Material(d["E_GPa"] * 1e9, d["poisson"])


def coating_layer(d: dict | None):
    """``coating`` section (None: uncoated) → :class:`coatgear.stiffness.materials.Coating` (µm → m, GPa → Pa)."""
    from ..stiffness.materials import Coating

    return None if d is None else Coating(d["thickness_um"] * 1e-6, d["E_GPa"] * 1e9, d["poisson"])


def speed_for_mesh_frequency(mesh_frequency_Hz: float, z_pinion: int) -> float:
    """Pinion speed (rad/s) that gives this mesh frequency: ω_p = 2π f_m / z_p."""
    return 2.0 * math.pi * mesh_frequency_Hz / z_pinion


def mesh_frequency_of(speed_pinion_rad_per_s: float, z_pinion: int) -> float:
    """Mesh frequency f_m = z_p ω_p / 2π (Hz)."""
    return speed_pinion_rad_per_s * z_pinion / (2.0 * math.pi)


def balanced_torque_gear_Nm(torque_pinion_Nm: float, gear_pair: dict) -> float:
    """The brake torque of steady running at constant speed: T_g = T_p z_g / z_p."""
    return torque_pinion_Nm * gear_pair["z_gear"] / gear_pair["z_pinion"]

