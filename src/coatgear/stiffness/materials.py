"""Elastic materials of the pair: the substrate and a bonded surface coating (SI units).

Shared by every stiffness model (built-in, FE) and by the configuration's unit conversion.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Material:
    """Isotropic linear-elastic substrate."""

    youngs_modulus_Pa: float
    poisson_ratio: float

    def __post_init__(self):
        _check_elastic("substrate", self.youngs_modulus_Pa, self.poisson_ratio)


@dataclass(frozen=True)
class Coating:
    """Perfectly bonded surface layer of uniform thickness (normal to the surface)."""

    thickness_m: float
    youngs_modulus_Pa: float
    poisson_ratio: float

    def __post_init__(self):
        if not (np.isfinite(self.thickness_m) and 0.0 <= self.thickness_m < 5e-3):
            raise ValueError(f"coating.thickness_m={self.thickness_m!r}: must be in [0, 5e-3) m")
        _check_elastic("coating", self.youngs_modulus_Pa, self.poisson_ratio)


def _check_elastic(name, E, nu):
    if not (np.isfinite(E) and E > 0):
        raise ValueError(f"{name}.youngs_modulus_Pa={E!r}: must be a positive finite number")
    if not (np.isfinite(nu) and 0.0 <= nu < 0.5):
        raise ValueError(f"{name}.poisson_ratio={nu!r}: must be in [0, 0.5)")


def check_model_inputs(geom, substrate, coating, torque_pinion_Nm: float, settings, settings_type: type,
                       error: type = ValueError) -> None:
    """The common argument checks of a stiffness model: one ``error`` naming the argument and its value."""
    from ..geometry import MeshGeometry

    if not isinstance(geom, MeshGeometry):
        raise error(f"geom={type(geom).__name__}: expected a coatgear.geometry.MeshGeometry (use mesh_geometry(spec))")
    if not isinstance(substrate, Material):
        raise error(f"substrate={substrate!r}: expected a Material")
    if coating is not None and not isinstance(coating, Coating):
        raise error(f"coating={coating!r}: expected a Coating or None")
    if not isinstance(settings, settings_type):
        raise error(f"settings={settings!r}: expected a {settings_type.__name__}")
    if not (np.isfinite(torque_pinion_Nm) and torque_pinion_Nm > 0):
        raise error(f"torque_pinion_Nm={torque_pinion_Nm!r}: must be a positive finite number")
