"""coatgear: mesh stiffness and nonlinear dynamics of coated spur gear pairs.

Reproduces and extends Xiao, Fu, Luo, Shi, Kang, "Nonlinear Dynamic Characteristic
Analysis of a Coated Gear Transmission System", Coatings 10(1):39, 2020.
"""

from ._version import __version__

__all__ = ["__version__"]
