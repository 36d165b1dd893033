"""From the ``operating``, ``dynamics`` and ``solver`` sections to the dynamics dataclasses (SI)."""

from __future__ import annotations

import math


def dynamics_params(operating: dict, dyn: dict, gear_pair: dict | None = None):
    """→ :class:`coatgear.dynamics.params.DynamicsParams` (µm → m, deg → rad, total → half backlash).

    ``dynamics.mesh_model: per_pair`` takes the pair's separation from ``gear_pair.modifications``
    (absent: the sharp, unmodified pair); the paper model ignores them. The stage parameters of a
    per-pair case without the sine STE carry no STE keys (:func:`.keys.dynamics_params_of`): 0.
    """
    from ..dynamics.params import DynamicsParams

    mesh_model = dyn.get("mesh_model", "paper")
    extra = {}
    if dyn.get("friction") is not None:  # a lubricated model, as the planner resolved it (convert_friction)
        from .convert_friction import friction_settings

        extra = {"friction": friction_settings(dyn, coated=True),
                 "contact_modulus_Pa": dyn["friction"]["contact_modulus_GPa"] * 1e9}
    if mesh_model == "per_pair":
        from .convert_modifications import pair_modifications

        extra = {**extra, "mesh_model": mesh_model, "per_pair_sine_ste": bool(dyn.get("per_pair_sine_ste", False)),
                 "modifications": pair_modifications(gear_pair or {})}
    return DynamicsParams(**extra,
        mass_pinion_kg=dyn["mass_pinion_kg"], mass_gear_kg=dyn["mass_gear_kg"],
        inertia_pinion_kg_m2=dyn["inertia_pinion_kg_m2"], inertia_gear_kg_m2=dyn["inertia_gear_kg_m2"],
        speed_pinion_rad_per_s=operating["speed_pinion_rad_per_s"], torque_pinion_Nm=operating["torque_pinion_Nm"],
        torque_gear_Nm=operating["torque_gear_Nm"], support_stiffness_N_per_m=dyn["support_stiffness_N_per_m"],
        support_damping_N_s_per_m=dyn["support_damping_N_s_per_m"],
        ste_amplitude_m=dyn.get("ste_amplitude_um", 0.0) * 1e-6,
        ste_phase_rad=math.radians(dyn.get("ste_phase_deg", 0.0)),
        backlash_half_m=dyn["backlash_total_um"] * 0.5e-6,
        damping_ratio=dyn["damping_ratio"], friction_coefficient=dyn["friction_coefficient"],
        mesh_damping_mass=dyn["mesh_damping_mass"],
    )


def solver_settings(d: dict):
    """→ :class:`coatgear.dynamics.params.SolverSettings`."""
    from ..dynamics.params import SolverSettings

    return SolverSettings(rtol=d["rtol"], span_mesh_periods=d["span_mesh_periods"],
                          samples_per_mesh_period=d["samples_per_mesh_period"], initial_state=d["initial_state"],
                          max_steps=d["max_steps"], max_abs_delta_m=d["max_abs_delta_m"])
