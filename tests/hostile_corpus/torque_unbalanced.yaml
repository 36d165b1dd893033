reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
operating: {torque_gear_Nm: 100.0}
