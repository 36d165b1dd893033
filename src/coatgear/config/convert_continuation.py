"""From a continuation sweep's settings to :class:`coatgear.dynamics.continuation.ContinuationSettings`."""

from __future__ import annotations

#: Sweep key -> ContinuationSettings field (arclength steps are in the continuation's scaled units).
SETTINGS_FIELDS = {"arclength_step": "step", "arclength_step_min": "step_min", "arclength_step_max": "step_max",
                   "newton_tol": "newton_tol", "max_newton": "max_newton", "max_points": "max_points",
                   "branch_switch": "branch_switch", "max_period": "max_period"}


def continuation_settings(settings: dict):
    """→ :class:`coatgear.dynamics.continuation.ContinuationSettings` (the other fields at their defaults)."""
    from ..dynamics.continuation import ContinuationSettings

    return ContinuationSettings(**{field: settings[key] for key, field in SETTINGS_FIELDS.items()})
