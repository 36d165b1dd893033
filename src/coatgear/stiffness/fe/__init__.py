"""2-D finite-element mesh stiffness of a (coated) spur gear pair (gmsh + scikit-fem + influence-matrix contact).

Public entry: :func:`fe_stiffness_table` (same table as the built-in model) with
:class:`FEStiffnessSettings`; errors are :class:`FEModelError` (a ValueError).  See docs/fe.md.
"""

from .model import check_fe_model, fe_refinement_uncertainty, fe_stiffness_and_stresses, fe_stiffness_table
from .settings import FEModelError, FEStiffnessSettings

__all__ = ["fe_stiffness_table", "fe_stiffness_and_stresses", "fe_refinement_uncertainty", "check_fe_model", "FEStiffnessSettings", "FEModelError"]
