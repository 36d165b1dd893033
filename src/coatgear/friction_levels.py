"""Friction levels from the paper and the literature that the friction sweeps' answers compare (docs/friction.md,
*Modulus or friction*). Plain numbers: the figure and report jobs read them without importing the kernels.
"""

#: The paper's constant Coulomb μ (Xiao et al., Coatings 2020, Table 3).
PAPER_FRICTION_COEFFICIENT = 0.067
#: Bobzin, Brögelmann, Kalscheuer, Thiex, Ebner, Lohner & Stahl (Lubrication Science 30(6):285-299, 2018):
#: a ZrCg (a-C:H:Zr) DLC on the gear flanks lowers the mean coefficient of friction on the FZG efficiency
#: test rig by up to 39 % against uncoated flanks.
DLC_SOURCE = ("Bobzin et al., Lubrication Science 30(6):285-299, 2018: a ZrCg (a-C:H:Zr) DLC on the gear flanks "
              "lowers the mean friction coefficient on the FZG efficiency rig by up to 39 % (0.067 → 0.041)")
#: The DLC-like constant μ: 0.067 lowered by 39 % is 0.041, the grid point 0.04.
DLC_FRICTION_COEFFICIENT = 0.04
#: The DLC-like coating factor of a lubricated model (μ of the coated pair over steel's): 1 − 0.39, the grid point 0.6.
DLC_COATING_FACTOR = 0.6
#: Per swept friction parameter: (the reference level, the DLC-like level).
FRICTION_LEVELS = {"friction_coefficient": (PAPER_FRICTION_COEFFICIENT, DLC_FRICTION_COEFFICIENT),
                   "friction_coating_factor": (1.0, DLC_COATING_FACTOR)}
