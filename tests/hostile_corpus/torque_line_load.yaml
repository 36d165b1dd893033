reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
operating: {torque_pinion_Nm: 6000.0}
