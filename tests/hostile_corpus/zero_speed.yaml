reference_case: soft
cases:
  soft: {coating: {E_GPa: 105.0}}
operating: {speed_pinion_rad_per_s: 0}
