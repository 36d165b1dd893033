reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
operating: {speed_pinion_rpm: 1.0e+6}
